// aerofit/data/fitted_states.hpp and data/database_check.hpp (issue 12, "one of each"):
//  - fitted_states.yaml round-trips every number exactly (FormatExact), so a replay
//    flies the fitted state and not a rounding of it;
//  - its bad inputs are refused at the file, line and key;
//  - a database of another reference is refused at its own key and line (the flight
//    validation once said "reference_length_m" at line 0).
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "aerofit/data/aero_database_io.hpp"
#include "aerofit/data/fit_case.hpp"
#include "aerofit/data/fitted_states.hpp"
#include "aerofit/data/input_error.hpp"
#include "data/database_check.hpp"
#include "tests/app_run.hpp"

namespace aerofit::data {
namespace data_fitted_states_test {

namespace fs = std::filesystem;

const fs::path kCase = fs::path(AEROFIT_SOURCE_DIR) / "cases" / "capsule_range";

int LineOf(const std::string& text, const std::string& what) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + text.find(what), '\n'));
}

class FittedStates : public ::testing::Test {
 protected:
  void SetUp() override {
    c_ = ReadFitCase((kCase / "capsule_range.yaml").string());
    dir_ = fs::temp_directory_path() / ("aerofit_fitted_states_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (const FitShot& s : c_.shots) {
      FittedShotState st;
      st.id = s.id;
      st.t0_s = s.data.stations.front().t_s;
      for (int i = 0; i < 9; ++i) st.x[i] = u(rng) * std::pow(10.0, i % 4);
      Eigen::Vector4d q(u(rng), u(rng), u(rng), u(rng));
      q.normalize();
      for (int i = 0; i < 4; ++i) st.x[9 + i] = q[i];
      states_.push_back(st);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& text) {
    const fs::path p = dir_ / "fitted_states.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  // The InputError of reading `text`; fails the test when it is accepted.
  InputError Refused(const std::string& text) {
    try {
      ReadFittedStates(Write(text), c_);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return InputError("", 0, "", "");
  }
  FitCase c_;
  fs::path dir_;
  std::vector<FittedShotState> states_;
};

TEST_F(FittedStates, RoundTripIsExact) {
  const auto read = ReadFittedStates(Write(FittedStatesYaml(c_.name, states_)), c_);
  ASSERT_EQ(read.size(), states_.size());
  for (const FittedShotState& s : states_) {
    const FittedShotState& r = read.at(s.id);
    EXPECT_EQ(r.t0_s, s.t0_s);
    for (int i = 0; i < 9; ++i) EXPECT_EQ(r.x[i], s.x[i]) << s.id << " " << i;
    // Divided by its norm on reading: exact to the last bit or two.
    for (int i = 9; i < 13; ++i) EXPECT_NEAR(r.x[i], s.x[i], 4e-16) << s.id << " " << i;
  }
}

TEST_F(FittedStates, BadInputIsRefusedAtItsLineAndKey) {
  const std::string good = FittedStatesYaml(c_.name, states_);
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  {
    const InputError e = Refused(edited("aerofit-fitted-states", "aerofit-fit"));
    EXPECT_EQ(e.key(), "format");
    EXPECT_EQ(e.line(), LineOf(good, "format:"));
  }
  {
    const InputError e = Refused(edited("id: \"shot2\"", "id: \"shot9\""));
    EXPECT_EQ(e.key(), "shots[1].id") << e.what();
    EXPECT_EQ(e.line(), LineOf(good, "id: \"shot2\"")) << e.what();
    EXPECT_NE(e.message().find("shot9 is not a shot of the fit case"), std::string::npos);
  }
  {
    const std::string q = "    quaternion: [";
    std::string t = good;
    const std::size_t at = t.find(q) + q.size();
    t.insert(at, "2, ");
    const InputError e = Refused(t);  // five numbers
    EXPECT_EQ(e.key(), "shots[0].quaternion") << e.what();
    EXPECT_EQ(e.line(), LineOf(good, q)) << e.what();
  }
  {
    // Another first-station time: the data changed since the fit.
    const std::string t0 = "    t0_s: ";
    std::string t = good;
    const std::size_t at = t.find(t0) + t0.size();
    t.replace(at, t.find('\n', at) - at, "0.5");
    const InputError e = Refused(t);
    EXPECT_EQ(e.key(), "shots[0].t0_s") << e.what();
    EXPECT_NE(e.message().find("the data changed since the fit"), std::string::npos);
  }
  {
    // A shot of the case missing.
    std::vector<FittedShotState> four(states_.begin(), states_.end() - 1);
    const InputError e = Refused(FittedStatesYaml(c_.name, four));
    EXPECT_EQ(e.key(), "shots") << e.what();
    EXPECT_NE(e.message().find("no fitted state for shot " + states_.back().id), std::string::npos);
  }
}

TEST(DatabaseCheck, AnotherReferenceIsRefusedAtTheDatabasesOwnKey) {
  const FitCase c = ReadFitCase((kCase / "capsule_range.yaml").string());
  const fs::path dir =
      fs::temp_directory_path() / ("aerofit_db_check_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string text = testing::Read(kCase / "start.aero.yaml");
  const CaseReference ref = ReferenceOf(c);
  const std::string path = (dir / "db.aero.yaml").string();
  std::ofstream(path) << text;
  EXPECT_NO_THROW(CheckDatabaseAgainstCase(ReadAeroDatabaseFile(path), path, ref));
  // Each key of the reference, its value changed: refused at that key's line.
  for (const std::string key : {"area_m2", "length_m"}) {
    const std::size_t at = text.find(key + ": ");
    ASSERT_NE(at, std::string::npos) << key;
    std::string t = text;
    const std::size_t value = at + key.size() + 2;
    t.replace(value, t.find_first_of(",}\n", value) - value, "7");
    std::ofstream(path) << t;
    try {
      CheckDatabaseAgainstCase(ReadAeroDatabaseFile(path), path, ref);
      ADD_FAILURE() << key << " 7 accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "reference." + key) << e.what();
      EXPECT_EQ(e.line(), LineOf(text, key + ": ")) << e.what();
      EXPECT_NE(e.message().find("7 differs from the reference"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

}  // namespace data_fitted_states_test
}  // namespace aerofit::data
