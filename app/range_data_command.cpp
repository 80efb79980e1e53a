#include "app/range_data_command.hpp"

#include "app/option_checks.hpp"

namespace aerofit::app {

void AddRangeDataOptions(CLI::App* cmd, RangeDataOptions* o) {
  CLI::Option* path =
      cmd->add_option("--range-data", o->path,
                      "Also write the station and time samples as range data (docs/range-data.md)")
          ->type_name("OUT.csv");
  cmd->add_option("--shot-id", o->shot_id, "Shot id in the range data (default: the case name)")
      ->type_name("ID")
      ->needs(path);
  cmd->add_option("--noise-seed", o->noise_seed, "Seed of the noise (std::mt19937_64; default 1)")
      ->type_name("S")
      ->check(UnsignedSeed())
      ->needs(path);
  cmd->add_option("--sigma-position-m", o->sigma_position_m,
                  "1-sigma Gaussian noise on x, y, z, m (default 0)")
      ->type_name("A")
      ->needs(path);
  cmd->add_option("--sigma-angle-deg", o->sigma_angle_deg,
                  "1-sigma Gaussian noise on phi, theta, psi, deg (default 0)")
      ->type_name("B")
      ->needs(path);
  cmd->add_option("--sigma-roll-deg", o->sigma_roll_deg,
                  "1-sigma Gaussian noise on phi alone, deg (default: --sigma-angle-deg)")
      ->type_name("C")
      ->needs(path);
  cmd->add_flag("--no-roll", o->no_roll, "Roll (phi) not measured: empty cells")->needs(path);
}

}  // namespace aerofit::app
