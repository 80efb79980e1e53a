// The bad-input catalogue (issue 14, item 7): each entry breaks one good input (a
// case, its aero database and table, a fit case with its range data) in one way and
// asserts, both through the reader and through the aerofit command:
//   - the reader throws one InputError at the exact file, line and key, its message
//     holding the expected words (and not the words it must not hold), one line,
//     short, and with no raw control byte;
//   - aerofit exits 2 with that same line on stderr (and nothing on it besides);
//   - nothing was written: no output folder, no new file beside the inputs.
// The defects of issue 14 are entries here: a FIFO, a device or a directory given as
// an input, the size limit, a 10 MB cell, control bytes, and the five misleading
// messages of item 5. (tests/data_bad_input_test.cpp and the readers' own tests hold
// the earlier cases; none is repeated here.) python/tests/bad_input_catalogue.py holds
// a copy of the catalogue for the Python module's test: keep the two in step.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "aerofit/data/case_file.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/input_error.hpp"
#include "data/text_file.hpp"
#include "tests/app_run.hpp"
#include "tests/test_lines.hpp"

namespace aerofit {
namespace data_bad_input_catalogue_test {

namespace fs = std::filesystem;
using aerofit::testing::Lines;

// Line numbers in the entries refer to these texts (1-based).
const std::vector<std::string> kCase = {
    "name: catalogue",                                                           // 1
    "vehicle:",                                                                  // 2
    "  mass_kg: 2",                                                              // 3
    "  ixx_kg_m2: 0.01",                                                         // 4
    "  iyy_kg_m2: 0.02",                                                         // 5
    "  izz_kg_m2: 0.02",                                                         // 6
    "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}",                        // 7
    "environment:",                                                              // 8
    "  gravity: {preset: earth}",                                                // 9
    "  atmosphere: {model: constant, rho_kg_m3: 1.2, speed_of_sound_m_s: 340}",  // 10
    "aero: aero.yaml",                                                           // 11
    "initial_state:",                                                            // 12
    "  position_m: {x_m: 0, y_m: 0, altitude_m: 100}",                           // 13
    "  speed_m_s: 50",                                                           // 14
    "  alpha_deg: 2",                                                            // 15
    "  psi_deg: 0",                                                              // 16
    "  theta_deg: 0",                                                            // 17
    "  phi_deg: 0",                                                              // 18
    "  p_deg_s: 0",                                                              // 19
    "  q_deg_s: 0",                                                              // 20
    "  r_deg_s: 0",                                                              // 21
    "output:",                                                                   // 22
    "  t_end_s: 1",                                                              // 23
    "  times_s: [0.25, 0.5, 1]",                                                 // 24
    "settings:",                                                                 // 25
    "  integrator: dopri5",                                                      // 26
    "  max_steps: 100000",                                                       // 27
};
const std::vector<std::string> kAero = {
    "reference:",                                          // 1
    "  length_m: 0.1",                                     // 2
    "  area_m2: 0.01",                                     // 3
    "  rate_nondim: D/2V",                                 // 4
    "  centre_of_mass_m: {xi_m: 0, eta_m: 0, zeta_m: 0}",  // 5
    "static_model: axisymmetric",                          // 6
    "static:",                                             // 7
    "  C_A_T: {table: ca.csv}",                            // 8
    "dynamic:",                                            // 9
    "  C_lp: {constant: -0.1}",                            // 10
};
const std::vector<std::string> kTable = {
    "alpha_t_deg,value",  // 1
    "0,1.0",              // 2
    "10,1.1",             // 3
    "20,1.3",             // 4
};
const std::vector<std::string> kAtmosphere = {
    "h_m,rho_kg_m3,a_m_s",  // 1
    "0,1.225,340.3",        // 2
    "1000,1.112,336.4",     // 3
    "2000,1.007,332.5",     // 4
};
const std::vector<std::string> kFit = {
    "name: catalogue-fit",                                                       // 1
    "vehicle:",                                                                  // 2
    "  mass_kg: 2",                                                              // 3
    "  ixx_kg_m2: 0.01",                                                         // 4
    "  iyy_kg_m2: 0.02",                                                         // 5
    "  izz_kg_m2: 0.02",                                                         // 6
    "  centre_of_mass_m: {xi_m: 0.1, eta_m: 0, zeta_m: 0}",                      // 7
    "environment:",                                                              // 8
    "  gravity: {preset: earth}",                                                // 9
    "  atmosphere: {model: constant, rho_kg_m3: 1.2, speed_of_sound_m_s: 340}",  // 10
    "aero: fit_aero.yaml",                                                       // 11
    "free:",                                                                     // 12
    "  - coefficient: C_m_q_plus_alpha_dot",                                     // 13
    "    terms: [0]",                                                            // 14
    "  - coefficient: C_m0_T",                                                   // 15
    "    terms: [2, 1]",                                                         // 16
    "sigmas:",                                                                   // 17
    "  position_m: 0.001",                                                       // 18
    "  phi_deg: 0.5",                                                            // 19
    "  theta_deg: 0.2",                                                          // 20
    "  psi_deg: 0.2",                                                            // 21
    "loss: {type: huber, scale: 2}",                                             // 22
    "settings:",                                                                 // 23
    "  integrator: dop853",                                                      // 24
    "  max_iterations: 20",                                                      // 25
    "  max_steps: 100000",                                                       // 26
    "shots:",                                                                    // 27
    "  - id: A",                                                                 // 28
    "    data: range.csv",                                                       // 29
    "  - id: B",                                                                 // 30
    "    data: range.csv",                                                       // 31
    "    conditions:",                                                           // 32
    "      mass_kg: 2.1",                                                        // 33
    "      iyy_kg_m2: 0.021",                                                    // 34
};
const std::vector<std::string> kFitAero = {
    "reference:",                                                                // 1
    "  length_m: 0.1",                                                           // 2
    "  area_m2: 0.01",                                                           // 3
    "  rate_nondim: D/2V",                                                       // 4
    "  centre_of_mass_m: {xi_m: 0.1, eta_m: 0, zeta_m: 0}",                      // 5
    "static_model: axisymmetric",                                                // 6
    "static:",                                                                   // 7
    "  C_A_T: {constant: 1.2}",                                                  // 8
    "  C_N_T: {polynomial_rad: [0, 2.5], argument: alpha_t}",                    // 9
    "  C_m0_T: {table: cm.csv}",                                                 // 10
    "dynamic:",                                                                  // 11
    "  C_lp: {constant: -0.1}",                                                  // 12
    "  C_m_q_plus_alpha_dot: {polynomial_rad: [0.3, 0, -25], argument: alpha}",  // 13
};
const std::vector<std::string> kCm = {
    "alpha_t_deg,value",  // 1
    "0,0",                // 2
    "5,-0.05",            // 3
    "10,-0.1",            // 4
    "20,-0.2",            // 5
};
const std::vector<std::string> kRange = {
    "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg",  // 1
    "A,1,0.00,0,0,-10,0,1,0",                                  // 2
    "A,2,0.01,1,0,-10,1,2,0.5",                                // 3
    "A,3,0.02,2,0,-10,1,3,1",                                  // 4
    "A,4,0.03,3,0,-10,1,2,1",                                  // 5
    "B,1,0.00,0,0,-20,0,-1,0",                                 // 6
    "B,2,0.01,1,0,-20,0,-2,0",                                 // 7
    "B,3,0.02,2,0,-20,0,-3,0",                                 // 8
    "B,4,0.03,3,0,-20,0,-2,0",                                 // 9
};

/// The good inputs, which an entry breaks.
struct Inputs {
  Lines case_{kCase}, aero{kAero}, table{kTable}, atmosphere{kAtmosphere};
  Lines fit{kFit}, fit_aero{kFitAero}, cm{kCm}, range{kRange};
  std::vector<std::string> fifos;    // files replaced by a FIFO
  std::vector<std::string> folders;  // files replaced by a folder
};

enum class Command {
  kSimulate,  // aerofit simulate case.yaml; reader data::ReadCase
  kFit,       // aerofit fit fit.yaml; reader data::ReadFitCase
};

struct Entry {
  std::string name;
  Command command;
  std::function<void(Inputs&)> breaks;
  std::string file;  // the file the error names: in the test folder, or absolute
  int line;
  std::string key;
  std::vector<std::string> says = {};      // parts the message holds
  std::vector<std::string> not_says = {};  // parts it must not hold
  std::string extra_args = "";             // more arguments to the command
  std::uintmax_t size_limit = 0;           // a lower input size limit (0: the default)
  std::string input = "";                  // the case the command reads, if not the usual one
};

const std::string kTenMegabytes(10'000'000, 'x');

// One entry a line or a few, as a table reads (clang-format would put every field of
// every entry on its own line).
// clang-format off
std::vector<Entry> Catalogue() {
  const auto S = Command::kSimulate;
  const auto F = Command::kFit;
  return {
      // --- files that are not regular, or too large (item 3) ---------------------
      {"CaseIsAFifo", S, [](Inputs& in) { in.fifos.push_back("case.yaml"); }, "case.yaml", 0, "",
       {"cannot read file", "FIFO", "not a regular file"}},
      {"CaseIsADevice", S, [](Inputs&) {}, "/dev/zero", 0, "", {"device", "not a regular file"},
       {}, "", 0, "/dev/zero"},
      {"CaseIsAFolder", S, [](Inputs& in) { in.folders.push_back("case.yaml"); }, "case.yaml", 0,
       "", {"directory", "not a regular file"}},
      {"AeroDatabaseIsAFifo", S, [](Inputs& in) { in.fifos.push_back("aero.yaml"); }, "aero.yaml",
       0, "", {"FIFO"}},
      {"AeroTableIsAFolder", S, [](Inputs& in) { in.folders.push_back("ca.csv"); }, "ca.csv", 0, "",
       {"directory"}},
      {"AtmosphereTableIsADevice", S,
       [](Inputs& in) { in.case_.Set(10, "  atmosphere: {model: table, file: /dev/zero}"); },
       "/dev/zero", 0, "", {"device"}},
      {"RangeDataIsAFifo", F, [](Inputs& in) { in.fifos.push_back("range.csv"); }, "range.csv", 0,
       "", {"FIFO"}},
      {"RangeDataIsADevice", F, [](Inputs& in) { in.fit.Set(29, "    data: /dev/null"); },
       "/dev/null", 0, "", {"device"}},
      {"RangeDataIsAFolder", F, [](Inputs& in) { in.folders.push_back("range.csv"); }, "range.csv",
       0, "", {"directory"}},
      {"CaseLargerThanTheLimit", S, [](Inputs&) {}, "case.yaml", 0, "",
       {"more than the input limit of 100 bytes", "--max-input-bytes"}, {}, "", 100},
      {"TableLargerThanTheLimit", S,
       [](Inputs& in) {
         for (int i = 0; i < 100; ++i) in.table.Insert(2, "# a comment line, about 40 bytes");
       },
       "ca.csv", 0, "", {"more than the input limit of 2000 bytes"}, {}, "", 2000},
      {"RangeDataLargerThanTheLimit", F,
       [](Inputs& in) {
         for (int i = 0; i < 100; ++i) in.range.Insert(2, "# a comment line, about 40 bytes");
       },
       "range.csv", 0, "", {"limit of 3000 bytes", "AEROFIT_MAX_INPUT_BYTES"}, {}, "", 3000},

      // --- echoed text cut and escaped (item 3) ----------------------------------
      {"TenMegabyteCellIsCut", S, [](Inputs& in) { in.table.Set(3, "10," + kTenMegabytes); },
       "ca.csv", 3, "value (column 2)",
       {"'" + std::string(80, 'x') + "... (10000000 bytes in all)' is not a number"}},
      {"TenMegabyteYamlValueIsCut", S,
       [](Inputs& in) { in.case_.Set(14, "  speed_m_s: " + kTenMegabytes); }, "case.yaml", 14,
       "initial_state.speed_m_s", {"... (10000000 bytes in all)"}},
      {"TenMegabyteRangeCellIsCut", F,
       [](Inputs& in) { in.range.Set(3, "A,2,0.01," + kTenMegabytes + ",0,-10,1,2,0.5"); },
       "range.csv", 3, "x_m (column 4)", {"(10000000 bytes in all)"}},
      {"LongUnknownKeyIsCut", S,
       [](Inputs& in) { in.case_.Insert(4, "  " + std::string(1000, 'k') + ": 1"); }, "case.yaml",
       4, "vehicle." + std::string(80, 'k') + "... (1000 bytes in all)", {"unknown key"}},
      {"LongColumnNameIsCutInTheKey", S,
       [](Inputs& in) { in.table.Set(1, "alpha_t_deg,value," + std::string(500, 'c')); },
       "ca.csv", 2, std::string(80, 'c') + "... (500 bytes in all) (column 3)", {"2 cells"}},
      {"LongCoefficientNameIsCut", F,
       [](Inputs& in) { in.fit.Set(15, "  - coefficient: C_" + std::string(300, 'm')); },
       "fit.yaml", 15, "free[1].coefficient", {"... (302 bytes in all)' is not a coefficient"}},
      {"EscapeSequenceInACellIsEscaped", S,
       [](Inputs& in) { in.table.Set(3, "10,\x1b[2J\x1b[31mred"); }, "ca.csv", 3,
       "value (column 2)", {"'\\x1b[2J\\x1b[31mred' is not a number"}},
      {"EscapeSequenceInAYamlValueIsEscaped", S,
       [](Inputs& in) { in.case_.Set(14, "  speed_m_s: \"\\e[31mfast\\a\""); }, "case.yaml", 14,
       "initial_state.speed_m_s", {"'\\x1b[31mfast\\x07'"}},
      {"ControlByteInAKeyIsEscaped", S,
       [](Inputs& in) { in.case_.Insert(4, "  \"mass\\u007f_kg\": 2"); }, "case.yaml", 4,
       "vehicle.mass\\x7f_kg", {"unknown key"}},
      {"DeleteAndBellInARangeCellAreEscaped", F,
       [](Inputs& in) { in.range.Set(4, "A,3,0.02,2\x07\x7f,0,-10,1,3,1"); }, "range.csv", 4,
       "x_m (column 4)", {"'2\\x07\\x7f' is not a number"}},
      {"EscapeInAShotIdIsEscaped", F,
       [](Inputs& in) { in.range.Set(9, "B\x1b]0;title\x07,4,0.03,3,0,-20,0,-2,0"); }, "range.csv",
       9, "shot (column 1)", {"shot id 'B\\x1b]0;title\\x07'"}},
      {"EscapeInAChoiceIsEscaped", S,
       [](Inputs& in) { in.case_.Set(26, "  integrator: \"rk\\e[5m4\""); }, "case.yaml", 26,
       "settings.integrator", {"'rk\\x1b[5m4' is not one of"}},
      {"ShotIdWithAControlByte", F, [](Inputs& in) { in.fit.Set(28, "  - id: \"A\\e\""); },
       "fit.yaml", 28, "shots[0].id", {"letters, digits"}},

      // --- the messages of item 5 ------------------------------------------------
      {"AeroTableRowWithTooFewCells", S, [](Inputs& in) { in.table.Set(3, "10"); }, "ca.csv", 3,
       "value (column 2)", {"1 cells, but the header (line 1) names 2 columns"}},
      {"AtmosphereTableRowWithAnExtraCell", S,
       [](Inputs& in) {
         in.case_.Set(10, "  atmosphere: {model: table, file: air.csv}");
         in.atmosphere.Set(3, "1000,1.112,336.4,9");
       },
       "air.csv", 3, "column 4", {"4 cells, but the header (line 1) names 3 columns"}},
      {"FitTableRowWithAnExtraCell", F, [](Inputs& in) { in.cm.Set(4, "10,-0.1,0"); }, "cm.csv", 4,
       "column 3", {"3 cells"}},
      {"ProductIxzBreaksTheInertia", S, [](Inputs& in) { in.case_.Insert(7, "  ixz_kg_m2: 0.02"); },
       "case.yaml", 7, "vehicle.ixz_kg_m2",
       {"0.02 makes the inertia tensor not positive definite", "ixx izz - ixz^2"}},
      {"ProductIyzBreaksTheInertia", S,
       [](Inputs& in) { in.case_.Insert(7, "  iyz_kg_m2: -0.03"); }, "case.yaml", 7,
       "vehicle.iyz_kg_m2", {"iyy izz - iyz^2"}},
      {"ProductsTogetherBreakTheInertia", S,
       [](Inputs& in) {
         // Each 2x2 minor positive, the determinant negative; ixy weighs most.
         in.case_.Insert(7, "  ixy_kg_m2: 0.0125");
         in.case_.Insert(8, "  ixz_kg_m2: 0.0125");
         in.case_.Insert(9, "  iyz_kg_m2: 0.015");
       },
       "case.yaml", 7, "vehicle.ixy_kg_m2", {"determinant"}},
      {"MomentOfInertiaNotPositive", S, [](Inputs& in) { in.case_.Set(5, "  iyy_kg_m2: -0.02"); },
       "case.yaml", 5, "vehicle.iyy_kg_m2", {"must be positive"}},
      {"ShotConditionsProductBreaksTheInertia", F,
       [](Inputs& in) { in.fit.Insert(35, "      ixz_kg_m2: 0.05"); }, "fit.yaml", 35,
       "shots[1].conditions.ixz_kg_m2", {"not positive definite"}},
      {"IdasInAFitNamesOnlyWhatAFitAccepts", F,
       [](Inputs& in) { in.fit.Set(24, "  integrator: idas"); }, "fit.yaml", 24,
       "settings.integrator", {"dop853"}, {"dopri5", "rk4", "cvodes", "vern9"}},
      {"MaxStepsTooLarge", S, [](Inputs& in) { in.case_.Set(27, "  max_steps: 1e30"); },
       "case.yaml", 27, "settings.max_steps", {"1e+30 is too large: at most 1000000000000"},
       {"whole number"}},
      {"MaxStepsTooLargeInAFit", F, [](Inputs& in) { in.fit.Set(26, "  max_steps: 1e30"); },
       "fit.yaml", 26, "settings.max_steps", {"too large"}, {"whole number"}},
      {"MaxStepsNotWhole", S, [](Inputs& in) { in.case_.Set(27, "  max_steps: 2.5"); },
       "case.yaml", 27, "settings.max_steps", {"whole number"}},
      {"MaxStepsZero", S, [](Inputs& in) { in.case_.Set(27, "  max_steps: 0"); }, "case.yaml", 27,
       "settings.max_steps", {"must be positive"}},
      {"MaxIterationsBeyondALong", F, [](Inputs& in) { in.fit.Set(25, "  max_iterations: 1e300"); },
       "fit.yaml", 25, "settings.max_iterations", {"too large"}, {"whole number"}},
      {"RangeStationBeyondAnyWholeNumber", F,
       [](Inputs& in) { in.range.Set(5, "A,1e30,0.03,3,0,-10,1,2,1"); }, "range.csv", 5,
       "station (column 2)", {"'1e30' is too large for a station number"}},
      {"RangeDataOntoTheTrajectory", S, [](Inputs&) {}, "out/trajectory.csv", 0, "--range-data",
       {"out/trajectory.csv (-o), another output"}, {"cannot rename"},
       "--range-data {dir}/out/trajectory.csv --shot-id s1"},
      {"RangeDataOntoTheSummary", S, [](Inputs&) {}, "out/simulate_summary.json", 0,
       "--range-data", {"out/simulate_summary.json (-o), another output"}, {},
       "--range-data {dir}/out/simulate_summary.json --shot-id s1"},

      // --- more malformed cases -------------------------------------------------
      {"EndTimeNotPositive", S, [](Inputs& in) { in.case_.Set(23, "  t_end_s: -1"); }, "case.yaml",
       23, "output.t_end_s", {}},
      {"SampleTimesNotAList", S, [](Inputs& in) { in.case_.Set(24, "  times_s: 0.5"); },
       "case.yaml", 24, "output.times_s", {"list"}},
      {"SampleTimeNotFinite", S, [](Inputs& in) { in.case_.Set(24, "  times_s: [0.25, .nan, 1]"); },
       "case.yaml", 24, "output.times_s[1]", {"finite"}},
      {"GravityGivenTwice", S,
       [](Inputs& in) { in.case_.Set(9, "  gravity: {preset: earth, g_m_s2: 9.8}"); }, "case.yaml",
       9, "environment.gravity", {"either preset or g_m_s2"}},
      {"GravityNegative", S, [](Inputs& in) { in.case_.Set(9, "  gravity: {g_m_s2: -9.8}"); },
       "case.yaml", 9, "environment.gravity.g_m_s2", {"negative"}},
      {"UnknownGravityPreset", S, [](Inputs& in) { in.case_.Set(9, "  gravity: {preset: venus}"); },
       "case.yaml", 9, "environment.gravity.preset", {"'venus' is not one of: earth, mars"}},
      {"UnknownAtmosphereModel", S,
       [](Inputs& in) { in.case_.Set(10, "  atmosphere: {model: isa}"); }, "case.yaml", 10,
       "environment.atmosphere.model", {"'isa' is not one of"}},
      {"ScaleHeightZero", S,
       [](Inputs& in) {
         in.case_.Set(10, "  atmosphere: {model: exponential, rho0_kg_m3: 1.2, scale_height_m: 0, "
                          "speed_of_sound_m_s: 340}");
       },
       "case.yaml", 10, "environment.atmosphere.scale_height_m", {"must be positive"}},
      {"AtmosphereTableDensityNegative", S,
       [](Inputs& in) {
         in.case_.Set(10, "  atmosphere: {model: table, file: air.csv}");
         in.atmosphere.Set(4, "2000,-1.007,332.5");
       },
       "air.csv", 4, "rho_kg_m3 (column 2)", {"density must be positive"}},
      {"AtmosphereTableOfOneRow", S,
       [](Inputs& in) {
         in.case_.Set(10, "  atmosphere: {model: table, file: air.csv}");
         in.atmosphere.Erase(4).Erase(3);
       },
       "air.csv", 2, "", {"at least 2 rows"}},
      {"RelativeToleranceZero", S,
       [](Inputs& in) { in.case_.Insert(27, "  relative_tolerance: 0"); }, "case.yaml", 27,
       "settings.relative_tolerance", {"must be positive"}},
      {"AbsoluteToleranceNegative", S,
       [](Inputs& in) { in.case_.Insert(27, "  absolute_tolerance: -1e-9"); }, "case.yaml", 27,
       "settings.absolute_tolerance", {"must not be negative"}},
      {"CentreOfMassWithoutZeta", S,
       [](Inputs& in) { in.case_.Set(7, "  centre_of_mass_m: {xi_m: 0, eta_m: 0}"); }, "case.yaml",
       7, "vehicle.centre_of_mass_m.zeta_m", {"missing"}},
      {"AeroDatabaseOfAnUnknownVersion", S, [](Inputs& in) { in.aero.Insert(1, "version: 2"); },
       "aero.yaml", 1, "version", {"only version 1"}},
      {"ReferenceLengthNegative", S, [](Inputs& in) { in.aero.Set(2, "  length_m: -0.1"); },
       "aero.yaml", 2, "reference.length_m", {"positive"}},
      {"UnknownStaticCoefficient", S, [](Inputs& in) { in.aero.Insert(9, "  C_X: {constant: 1}"); },
       "aero.yaml", 9, "static.C_X", {"unknown key"}},
      {"ConstantNotANumber", S, [](Inputs& in) { in.aero.Set(10, "  C_lp: {constant: low}"); },
       "aero.yaml", 10, "dynamic.C_lp.constant", {"'low'"}},
      {"AeroTableOfOneRow", S, [](Inputs& in) { in.table.Erase(4).Erase(3); }, "ca.csv", 2, "",
       {"at least 2 rows"}},
      {"AeroTableWithAnEmptyColumnName", S,
       [](Inputs& in) { in.table.Set(1, "alpha_t_deg,"); }, "ca.csv", 1, "column 2",
       {"empty column name"}},
      {"AeroTableWithARepeatedColumn", S,
       [](Inputs& in) { in.table.Set(1, "alpha_t_deg,alpha_t_deg"); }, "ca.csv", 1,
       "alpha_t_deg (column 2)", {"repeated"}},
      // --- spin (issue 24): a twist of zero or of the wrong sign, a prior not positive
      {"TwistOfZero", F, [](Inputs& in) { in.fit.Insert(35, "spin: {twist_calibres_per_turn: 0}"); },
       "fit.yaml", 35, "spin.twist_calibres_per_turn", {"must not be zero"}},
      {"TwistOfTheWrongSign", F,
       [](Inputs& in) { in.fit.Insert(35, "spin: {twist_m_per_turn: -0.38, direction: right}"); },
       "fit.yaml", 35, "spin.twist_m_per_turn", {"wrong sign", "right"}},
      {"SpinPriorNotPositive", F,
       [](Inputs& in) { in.fit.Insert(35, "spin: {p0_rad_s: 900, sigma_percent: -1}"); },
       "fit.yaml", 35, "spin.sigma_percent", {"must be positive"}},
      {"MaxIterationsZero", F, [](Inputs& in) { in.fit.Set(25, "  max_iterations: 0"); },
       "fit.yaml", 25, "settings.max_iterations", {"from 1 to"}},
      {"ThreadsTooMany", F, [](Inputs& in) { in.fit.Insert(27, "  threads: 5000"); }, "fit.yaml",
       27, "settings.threads", {"from 0"}},
      {"InitialStateUnknown", F, [](Inputs& in) { in.fit.Insert(27, "  initial_state: guess"); },
       "fit.yaml", 27, "settings.initial_state", {"linear_theory"}},
      {"FunctionToleranceNegative", F,
       [](Inputs& in) { in.fit.Insert(27, "  function_tolerance: -1"); }, "fit.yaml", 27,
       "settings.function_tolerance", {"must not be negative"}},
  };
}
// clang-format on

class BadInputCatalogue : public ::testing::TestWithParam<Entry> {
 protected:
  void SetUp() override {
    dir_ = aerofit::testing::FreshTempDir("aerofit_catalogue_" + GetParam().name);
  }
  void TearDown() override {
    data::SetInputSizeLimit(data::kDefaultInputSizeLimitBytes);
    fs::remove_all(dir_);
  }

  std::string Path(const std::string& name) const {
    return name.starts_with("/") ? name : (dir_ / name).string();
  }

  void WriteInputs(const Inputs& in) const {
    const std::pair<const char*, const Lines*> files[] = {
        {"case.yaml", &in.case_},    {"aero.yaml", &in.aero}, {"ca.csv", &in.table},
        {"air.csv", &in.atmosphere}, {"fit.yaml", &in.fit},   {"fit_aero.yaml", &in.fit_aero},
        {"cm.csv", &in.cm},          {"range.csv", &in.range}};
    for (const auto& [name, lines] : files) std::ofstream(dir_ / name) << lines->Text();
    for (const std::string& name : in.fifos) {
      fs::remove(dir_ / name);
      ASSERT_EQ(::mkfifo((dir_ / name).c_str(), 0600), 0) << name;
    }
    for (const std::string& name : in.folders) {
      fs::remove(dir_ / name);
      fs::create_directory(dir_ / name);
    }
  }

  /// Every path under the test folder.
  std::set<std::string> Listing() const {
    std::set<std::string> all;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) all.insert(e.path().string());
    return all;
  }

  std::string Input(const Entry& e) const {
    if (!e.input.empty()) return e.input;
    return Path(e.command == Command::kSimulate ? "case.yaml" : "fit.yaml");
  }

  fs::path dir_;
};

/// What the message must begin with: FILE:LINE: KEY: (the one-line form).
std::string Prefix(const std::string& file, int line, const std::string& key) {
  std::string p = file + (line > 0 ? ":" + std::to_string(line) : "") + ": ";
  if (!key.empty()) p += key + ": ";
  return p;
}

bool HasRawControlByte(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return (c < 0x20 && c != '\t') || c == 0x7f;
  });
}

TEST_P(BadInputCatalogue, ReaderAndCommandRefuseAtTheLineAndWriteNothing) {
  const Entry& entry = GetParam();
  Inputs in;
  entry.breaks(in);
  WriteInputs(in);
  const std::string file = Path(entry.file);
  std::string expected_line;  // the reader's message, which the command must print

  // The reader (the command-line checks of --range-data have none).
  if (entry.extra_args.empty()) {
    if (entry.size_limit > 0) data::SetInputSizeLimit(entry.size_limit);
    bool thrown = false;
    try {
      if (entry.command == Command::kSimulate)
        data::ReadCase(Input(entry));
      else
        data::ReadFitCase(Input(entry));
    } catch (const data::InputError& e) {
      thrown = true;
      expected_line = e.what();
      EXPECT_EQ(e.file(), file) << e.what();
      EXPECT_EQ(e.line(), entry.line) << e.what();
      EXPECT_EQ(e.key(), entry.key) << e.what();
      for (const std::string& part : entry.says)
        EXPECT_NE(e.message().find(part), std::string::npos) << part << "\n" << e.what();
      for (const std::string& part : entry.not_says)
        EXPECT_EQ(e.message().find(part), std::string::npos) << part << "\n" << e.what();
      EXPECT_EQ(expected_line.rfind(Prefix(file, entry.line, entry.key), 0), 0u) << e.what();
      EXPECT_FALSE(HasRawControlByte(expected_line)) << e.what();
      EXPECT_LT(expected_line.size(), 1200u) << "an echoed value is not cut";
    }
    data::SetInputSizeLimit(data::kDefaultInputSizeLimitBytes);
    ASSERT_TRUE(thrown) << "no InputError";
  }

  // The command: exit 2, that one line, nothing written.
  const std::set<std::string> before = Listing();
  std::string args = entry.command == Command::kSimulate ? "simulate " : "fit --quiet ";
  args += "'" + Input(entry) + "' -o '" + Path("out") + "'";
  if (!entry.extra_args.empty()) {
    std::string extra = entry.extra_args;
    for (std::size_t at; (at = extra.find("{dir}")) != std::string::npos;)
      extra.replace(at, 5, dir_.string());
    args += " " + extra;
  }
  if (entry.size_limit > 0) args += " --max-input-bytes " + std::to_string(entry.size_limit);
  // A reader that opened a FIFO would wait forever: `timeout` ends it (status 124).
  const aerofit::testing::RunResult r = aerofit::testing::RunAerofit(dir_, args, "timeout 60");
  EXPECT_EQ(r.status, 2) << r.err;
  const std::string shown = "aerofit: error: ";
  if (!expected_line.empty()) {
    EXPECT_EQ(r.err, shown + expected_line + "\n");
  } else {
    EXPECT_EQ(r.err.rfind(shown + Prefix(file, entry.line, entry.key), 0), 0u) << r.err;
    for (const std::string& part : entry.says)
      EXPECT_NE(r.err.find(part), std::string::npos) << part << "\n" << r.err;
    for (const std::string& part : entry.not_says)
      EXPECT_EQ(r.err.find(part), std::string::npos) << part << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(HasRawControlByte(r.err.substr(0, r.err.size() - 1))) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  EXPECT_EQ(Listing(), before) << "a file was written or removed beside the inputs";
}

INSTANTIATE_TEST_SUITE_P(Issue14, BadInputCatalogue, ::testing::ValuesIn(Catalogue()),
                         [](const ::testing::TestParamInfo<Entry>& info) {
                           return info.param.name;
                         });

// The good inputs the entries break are good: each reads.
TEST(BadInputCatalogueInputs, TheUnbrokenInputsRead) {
  const fs::path dir = aerofit::testing::FreshTempDir("aerofit_catalogue_good");
  const Inputs in;
  const std::pair<const char*, const Lines*> files[] = {
      {"case.yaml", &in.case_}, {"aero.yaml", &in.aero},         {"ca.csv", &in.table},
      {"fit.yaml", &in.fit},    {"fit_aero.yaml", &in.fit_aero}, {"cm.csv", &in.cm},
      {"range.csv", &in.range}};
  for (const auto& [name, lines] : files) std::ofstream(dir / name) << lines->Text();
  EXPECT_NO_THROW(data::ReadCase((dir / "case.yaml").string()));
  EXPECT_NO_THROW(data::ReadFitCase((dir / "fit.yaml").string()));
  Lines air_case{kCase};
  air_case.Set(10, "  atmosphere: {model: table, file: air.csv}");
  std::ofstream(dir / "air_case.yaml") << air_case.Text();
  std::ofstream(dir / "air.csv") << in.atmosphere.Text();
  EXPECT_NO_THROW(data::ReadCase((dir / "air_case.yaml").string()));
  fs::remove_all(dir);
}

// A limit raised above a file's size reads it; the default is 1 GiB.
TEST(BadInputCatalogueInputs, TheSizeLimitCanBeRaised) {
  EXPECT_EQ(data::InputSizeLimit(), std::uintmax_t{1} << 30);
  const fs::path dir = aerofit::testing::FreshTempDir("aerofit_catalogue_limit");
  std::ofstream(dir / "t.txt") << std::string(500, 'a');
  data::SetInputSizeLimit(499);
  EXPECT_THROW(data::ReadTextFile((dir / "t.txt").string()), data::InputError);
  data::SetInputSizeLimit(500);
  EXPECT_EQ(data::ReadTextFile((dir / "t.txt").string()).size(), 500u);
  data::SetInputSizeLimit(data::kDefaultInputSizeLimitBytes);
  fs::remove_all(dir);
}

// The limit through the environment, and a limit that is not a byte count (exit 2,
// nothing written).
TEST(BadInputCatalogueInputs, TheLimitFromTheEnvironmentAndABadLimit) {
  const fs::path dir = aerofit::testing::FreshTempDir("aerofit_catalogue_env");
  std::ofstream(dir / "case.yaml") << Lines{kCase}.Text();
  const std::string args =
      "simulate '" + (dir / "case.yaml").string() + "' -o '" + (dir / "out").string() + "'";
  aerofit::testing::RunResult r =
      aerofit::testing::RunAerofit(dir, args, "AEROFIT_MAX_INPUT_BYTES=64");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(
      r.err.rfind("aerofit: error: " + (dir / "case.yaml").string() + ": cannot read file", 0), 0u)
      << r.err;
  EXPECT_NE(r.err.find("input limit of 64 bytes"), std::string::npos) << r.err;
  r = aerofit::testing::RunAerofit(dir, "--max-input-bytes 1e9 " + args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err,
            "aerofit: error: --max-input-bytes: '1e9' is not a byte count (a whole number "
            "from 1)\n");
  r = aerofit::testing::RunAerofit(dir, args, "AEROFIT_MAX_INPUT_BYTES=-5");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("AEROFIT_MAX_INPUT_BYTES: '-5' is not a byte count"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

}  // namespace data_bad_input_catalogue_test
}  // namespace aerofit
