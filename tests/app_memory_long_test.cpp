// Issue 14, "bounded resources", end to end: a one-shot fit of 10,000 stations (the
// default range's shot 1 with a station every 2 cm) is estimated before it runs, the
// estimate in fit_summary.json bounds the process's measured peak (getrusage of the
// finished child) from above, by less than a factor 2; and with a limit one byte
// below the estimate the same fit is refused, exit 2, with the figure and the
// setting, before anything is written. Long: the fit takes 8 s (Release) and its
// peak is meaningless under a sanitizer's shadow memory.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <fstream>
#include <regex>

#include "tests/app_run.hpp"

namespace aerofit::testing {
namespace app_memory_long_test {

namespace fs = std::filesystem;

class AppMemory : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = FreshTempDir("aerofit_app_memory");
    const fs::path src = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "capsule_range";
    fs::copy_file(src / "truth" / "capsule.aero.yaml", dir_ / "capsule.aero.yaml");
    fs::copy_file(src / "start.aero.yaml", dir_ / "start.aero.yaml");
    std::ifstream truth(src / "truth" / "shot1.yaml");
    std::ofstream shot(dir_ / "shot1.yaml");
    for (std::string line; std::getline(truth, line);) {
      if (line.rfind("  stations_x_m:", 0) == 0) {
        line = "  stations_x_m: [";
        for (int k = 0; k < kStations; ++k)
          line += (k ? ", " : "") + std::to_string(200.0 * k / (kStations - 1));
        line += "]";
      }
      shot << line << "\n";
    }
    shot.close();
    std::ifstream fit_in(src / "capsule_range.yaml");
    std::ofstream fit(dir_ / "fit.yaml");
    for (std::string line; std::getline(fit_in, line);)
      if (line.find("{id: shot") == std::string::npos || line.find("shot1") != std::string::npos)
        fit << line << "\n";
    fit.close();
    const RunResult sim = RunAerofit(dir_,
                                     "simulate shot1.yaml -o sim --range-data shot1.csv "
                                     "--shot-id shot1 --noise-seed 101 "
                                     "--sigma-position-m 0.0005 --sigma-angle-deg 0.1");
    ASSERT_EQ(sim.status, 0) << sim.err;
  }
  // The folder holds 50 MB of stations and fits: gone after, unless a test failed.
  static void TearDownTestSuite() {
    if (!::testing::UnitTest::GetInstance()->failed_test_count()) fs::remove_all(dir_);
  }
  static constexpr int kStations = 10000;
  static fs::path dir_;
};
fs::path AppMemory::dir_;

TEST_F(AppMemory, EstimateBoundsTheMeasuredPeakAndALowerLimitRefuses) {
  const RunResult fit = RunAerofit(dir_, "fit fit.yaml -o fitted --quiet");
  ASSERT_EQ(fit.status, 0) << fit.err;
  rusage usage{};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
  const double peak_bytes = 1024.0 * static_cast<double>(usage.ru_maxrss);  // kB on Linux
  const std::string summary = Read(dir_ / "fitted" / "fit_summary.json");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(summary, m, std::regex("\"memory_estimate_bytes\": ([0-9]+)")))
      << summary;
  const double estimate = std::stod(m[1]);
  // An upper bound by construction (it counts every matrix alive at the peak), and
  // not a loose one: 212 MiB against 142 measured (bench/station_memory.sh).
  EXPECT_GE(estimate, peak_bytes);
  EXPECT_LT(estimate, 2.0 * peak_bytes);

  const std::string limit = std::to_string(static_cast<long long>(estimate) - 1);
  const RunResult refused =
      RunAerofit(dir_, "fit fit.yaml -o refused --quiet", "AEROFIT_MAX_MEMORY_BYTES=" + limit);
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("fit.yaml: the fit needs about"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("60,000 residuals x 19 parameters"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--max-memory-bytes"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir_ / "refused"));
}

}  // namespace app_memory_long_test
}  // namespace aerofit::testing
