// `aerofit validate` on the flight case cases/capsule_descent: the truth database
// (truth/capsule_descent.aero.yaml) is consistent with the flight's data (exit 0);
// the same database with C_m(q+alpha_dot) of the wrong sign is not (exit 1, the
// worst channel listed); a database with another reference length is bad input
// (exit 2, nothing written). Labelled long (each validation reconstructs the 60 s
// flight with the database held, ~10 s in Release).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace aerofit {
namespace app_validate_flight_long_test {

namespace fs = std::filesystem;
const std::string kAerofit = AEROFIT_BINARY_DIR "/app/aerofit";
const fs::path kCase = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "capsule_descent";

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class AppValidateFlight : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aerofit_validate_flight_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "db");
    for (const auto& e : fs::directory_iterator(kCase / "truth"))
      if (e.path().filename().string().rfind("capsule_descent.", 0) == 0)
        fs::copy_file(e.path(), dir_ / "db" / e.path().filename());
  }
  void TearDown() override { fs::remove_all(dir_); }
  int Validate(const std::string& db, const std::string& out) {
    const std::string cmd =
        "'" + kAerofit + "' validate '" + (kCase / "capsule_descent.yaml").string() + "' --aero '" +
        (dir_ / "db" / db).string() + "' -o '" + (dir_ / out).string() + "' >'" +
        (dir_ / "stdout.txt").string() + "' 2>'" + (dir_ / "stderr.txt").string() + "'";
    const int raw = std::system(cmd.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  fs::path dir_;
};

TEST_F(AppValidateFlight, TruthDatabaseIsConsistent) {
  EXPECT_EQ(Validate("capsule_descent.aero.yaml", "truth"), 0)
      << Read(dir_ / "stdout.txt") << Read(dir_ / "stderr.txt");
  EXPECT_NE(Read(dir_ / "truth" / "validate_summary.json").find("\"consistent\": true"),
            std::string::npos);
}

TEST_F(AppValidateFlight, WrongSignPitchDampingIsNot) {
  // Negate the C_m(q+alpha_dot) table (also used for C_n(r-beta_dot)).
  const fs::path table = dir_ / "db" / "capsule_descent.C_m_q_plus_alpha_dot.csv";
  std::istringstream in(Read(table));
  std::ostringstream flipped;
  std::string line;
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    if (line.empty() || line[0] == '#' || comma == std::string::npos || line.find("mach") == 0) {
      flipped << line << "\n";
      continue;
    }
    flipped << line.substr(0, comma) << "," << -std::stod(line.substr(comma + 1)) << "\n";
  }
  std::ofstream(table) << flipped.str();
  EXPECT_EQ(Validate("capsule_descent.aero.yaml", "flipped"), 1)
      << Read(dir_ / "stdout.txt") << Read(dir_ / "stderr.txt");
  EXPECT_NE(Read(dir_ / "stdout.txt").find("NOT consistent"), std::string::npos)
      << Read(dir_ / "stdout.txt");
  EXPECT_NE(Read(dir_ / "flipped" / "validate_summary.json").find("\"consistent\": false"),
            std::string::npos);
}

TEST_F(AppValidateFlight, OtherReferenceLengthIsBadInput) {
  std::string text = Read(dir_ / "db" / "capsule_descent.aero.yaml");
  const std::string from = "length_m: 1.0";
  ASSERT_NE(text.find(from), std::string::npos);
  const int line =
      1 + static_cast<int>(std::count(text.begin(), text.begin() + text.find(from), '\n'));
  text.replace(text.find(from), from.size(), "length_m: 1.2");
  std::ofstream(dir_ / "db" / "capsule_descent.aero.yaml") << text;
  EXPECT_EQ(Validate("capsule_descent.aero.yaml", "bad"), 2) << Read(dir_ / "stderr.txt");
  // At the database's own key and line (it once said "reference_length_m" at line 0).
  EXPECT_NE(Read(dir_ / "stderr.txt")
                .find("capsule_descent.aero.yaml:" + std::to_string(line) +
                      ": reference.length_m: 1.2 differs from the reference length 1 of the "
                      "flight case"),
            std::string::npos)
      << Read(dir_ / "stderr.txt");
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

}  // namespace app_validate_flight_long_test
}  // namespace aerofit
