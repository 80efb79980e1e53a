// The range-data CSV (docs/range-data.md): reading (units, empty cells, sigma
// overrides, shots grouped), the exact write-read round trip, every bad input with
// the file, line and column it must name, and the documented example.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/data/range_data.hpp"
#include "tests/test_lines.hpp"

namespace aerofit {
namespace data_range_data_test {

namespace fs = std::filesystem;
using data::RangeShotData;
using data::RangeStation;

constexpr double kDeg = data::kRadPerDeg;

// Line numbers below refer to this text (1-based).
const std::vector<std::string> kCsv = {
    "# range test, two shots",                                                             // 1
    "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg,sigma_pos_m,sigma_theta_deg",  // 2
    "s1,1,0.0125,1,0.001,-1.5,3.5,0.25,1.2,,",                                             // 3
    "s1,2,0.025,2,0.002,-1.497,,-2,-0.5,,",                                                // 4
    "s1,3,0.0375,3,0.004,-1.493,4.5,0.02,-1.2,0.002,0.5",                                  // 5
    "s2,1,0.0125,1,,-1.5,3.5,-3.37,1.3,,",                                                 // 6
    "",                                                                                    // 7
    "s2,2,0.025,2,-0.002,-1.4969,4,-2.15,-2.02,,",                                         // 8
};

using aerofit::testing::Lines;

class RangeData : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("aerofit_range_data_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    csv_ = Lines{kCsv};
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return Path(name);
  }

  static data::InputError ErrorOf(const std::function<void()>& f) {
    try {
      f();
    } catch (const data::InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError thrown";
    return data::InputError("", -1, "", "");
  }

  /// Writes csv_ as range.csv and reads it; returns the error it must throw.
  data::InputError ReadError(const std::string& default_shot = "") {
    const std::string path = Write("range.csv", csv_.Text());
    return ErrorOf([&] { data::ReadRangeData(path, default_shot); });
  }

  void Expect(const data::InputError& e, int line, const std::string& key,
              const std::string& message_part, const std::string& file = "range.csv") const {
    EXPECT_EQ(e.file(), Path(file)) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(e.message().find(message_part), std::string::npos) << e.what();
    std::string prefix = Path(file) + (line > 0 ? ":" + std::to_string(line) : "") + ": ";
    if (!key.empty()) prefix += key + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }

  fs::path dir_;
  Lines csv_;
};

void ExpectSame(const std::vector<RangeShotData>& a, const std::vector<RangeShotData>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(a[i].shot);
    EXPECT_EQ(a[i].shot, b[i].shot);
    ASSERT_EQ(a[i].stations.size(), b[i].stations.size());
    for (std::size_t j = 0; j < a[i].stations.size(); ++j) {
      const RangeStation& x = a[i].stations[j];
      const RangeStation& y = b[i].stations[j];
      EXPECT_EQ(x.shot, y.shot);
      EXPECT_EQ(x.station, y.station);
      EXPECT_EQ(x.t_s, y.t_s);
      EXPECT_EQ(x.present, y.present);
      EXPECT_EQ(x.value, y.value);  // bit for bit
      EXPECT_EQ(x.sigma, y.sigma);
    }
  }
}

TEST_F(RangeData, ReadsShotsUnitsEmptyCellsAndSigmas) {
  const data::RangeFile f = data::ReadRangeFile(Write("range.csv", csv_.Text()), "");
  EXPECT_TRUE(f.has_shot_column);
  EXPECT_EQ(f.header_line, 2);
  ASSERT_EQ(f.shots.size(), 2u);
  const RangeShotData& s1 = f.shots[0];
  EXPECT_EQ(s1.shot, "s1");
  EXPECT_EQ(s1.file, Path("range.csv"));
  ASSERT_EQ(s1.stations.size(), 3u);
  const RangeStation& a = s1.stations[0];
  EXPECT_EQ(a.station, 1);
  EXPECT_EQ(a.line, 3);
  EXPECT_EQ(a.t_s, 0.0125);
  EXPECT_EQ(a.value[data::kRangeX], 1.0);
  EXPECT_EQ(a.value[data::kRangeZ], -1.5);
  EXPECT_EQ(a.value[data::kRangePhi], 3.5 * kDeg);
  EXPECT_EQ(a.value[data::kRangeTheta], 0.25 * kDeg);
  EXPECT_EQ(a.value[data::kRangePsi], 1.2 * kDeg);
  EXPECT_EQ(a.present, (std::array<bool, 6>{true, true, true, true, true, true}));
  EXPECT_EQ(a.sigma, (std::array<double, 6>{}));  // all defaults
  // Roll not measured at s1 station 2.
  EXPECT_FALSE(s1.stations[1].present[data::kRangePhi]);
  EXPECT_EQ(s1.stations[1].value[data::kRangePhi], 0.0);
  EXPECT_TRUE(s1.stations[1].present[data::kRangeTheta]);
  // Row sigmas: sigma_pos_m for x, y and z, sigma_theta_deg in radians.
  const RangeStation& c = s1.stations[2];
  EXPECT_EQ(c.sigma[data::kRangeX], 0.002);
  EXPECT_EQ(c.sigma[data::kRangeY], 0.002);
  EXPECT_EQ(c.sigma[data::kRangeZ], 0.002);
  EXPECT_EQ(c.sigma[data::kRangeTheta], 0.5 * kDeg);
  EXPECT_EQ(c.sigma[data::kRangePhi], 0.0);
  // s2: y not measured at station 1; the blank line is skipped.
  const RangeShotData& s2 = f.shots[1];
  ASSERT_EQ(s2.stations.size(), 2u);
  EXPECT_FALSE(s2.stations[0].present[data::kRangeY]);
  EXPECT_EQ(s2.stations[1].line, 8);
  EXPECT_EQ(f.ColumnKey("shot"), "shot (column 1)");
  EXPECT_EQ(f.ColumnKey("t_s"), "t_s (column 3)");
}

TEST_F(RangeData, ColumnsInAnyOrderRadiansAndNoShotColumn) {
  const std::string path = Write("one.csv",
                                 "psi_rad,t_s,station,theta_rad,x_m\n"
                                 "0.01,0.5,7,-0.02,10\n"
                                 "0.015,0.6,8,,11\n"
                                 "0.02,0.7,9,0.03,\n");
  const std::vector<RangeShotData> shots = data::ReadRangeData(path, "round3");
  ASSERT_EQ(shots.size(), 1u);
  EXPECT_EQ(shots[0].shot, "round3");
  ASSERT_EQ(shots[0].stations.size(), 3u);
  const RangeStation& s = shots[0].stations[0];
  EXPECT_EQ(s.shot, "round3");
  EXPECT_EQ(s.station, 7);
  EXPECT_EQ(s.value[data::kRangePsi], 0.01);
  EXPECT_EQ(s.value[data::kRangeTheta], -0.02);
  EXPECT_EQ(s.value[data::kRangeX], 10.0);
  // Columns left out are never measured.
  EXPECT_FALSE(s.present[data::kRangeY]);
  EXPECT_FALSE(s.present[data::kRangeZ]);
  EXPECT_FALSE(s.present[data::kRangePhi]);
  EXPECT_FALSE(shots[0].stations[1].present[data::kRangeTheta]);
  EXPECT_FALSE(shots[0].stations[2].present[data::kRangeX]);
}

TEST_F(RangeData, InterleavedShotsAreGroupedInOrderOfFirstRow) {
  const std::string path = Write("mixed.csv",
                                 "shot,station,t_s,x_m\n"
                                 "b,1,0.1,1\n"
                                 "a,1,0.1,1\n"
                                 "b,2,0.2,2\n"
                                 "a,2,0.2,2\n");
  const std::vector<RangeShotData> shots = data::ReadRangeData(path, "ignored");
  ASSERT_EQ(shots.size(), 2u);
  EXPECT_EQ(shots[0].shot, "b");
  EXPECT_EQ(shots[1].shot, "a");
  EXPECT_EQ(shots[0].stations[1].line, 4);
  EXPECT_EQ(shots[1].stations[1].line, 5);
}

// Read degrees -> write -> read: bit for bit, and the file written twice is the same.
TEST_F(RangeData, RoundTripIsExact) {
  // Numbers that need all 17 digits, an exponent, and angles at the range limits.
  const std::string path = Write("in.csv",
                                 "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg,"
                                 "sigma_pos_m,sigma_phi_deg,sigma_theta_deg,sigma_psi_deg\n"
                                 "a,1,0.30000000000000004,0.1,1e-300,-1.5,180,-90,-180,,,,\n"
                                 "a,2,0.33333333333333331,3.3333333333333335,,-1.4999,"
                                 "-179.99999999999997,89.999999999999986,0.1,5e-4,0.2,,\n"
                                 "b,5,1e-3,12345.678901234567,-2.5e-7,-1.49,,0.7853981633974483,"
                                 "33.333333333333336,,,1e-17,0.3\n"
                                 "b,6,2e-3,12346,-2.6e-7,-1.48,1.1,2.2,3.3,,,,\n");
  const std::vector<RangeShotData> first = data::ReadRangeData(path, "");
  data::WriteRangeData(Path("out.csv"), first);
  const std::vector<RangeShotData> second = data::ReadRangeData(Path("out.csv"), "");
  ExpectSame(first, second);
  data::WriteRangeData(Path("again.csv"), second);
  std::stringstream a, b;
  a << std::ifstream(Path("out.csv")).rdbuf();
  b << std::ifstream(Path("again.csv")).rdbuf();
  EXPECT_EQ(a.str(), b.str());
  EXPECT_NE(a.str().find("shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg,sigma_pos_m,"
                         "sigma_phi_deg,sigma_theta_deg,sigma_psi_deg\n"),
            std::string::npos)
      << a.str();
  EXPECT_FALSE(fs::exists(Path("out.csv.tmp")));
}

// Arbitrary radians (as a simulation makes them): exact with _rad columns, within
// 1 ulp in degrees.
TEST_F(RangeData, RoundTripOfArbitraryRadians) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-1.5, 1.5), pos(-100, 100);
  RangeShotData shot{"sim", "", {}};
  for (int i = 0; i < 200; ++i) {
    RangeStation s;
    s.shot = "sim";
    s.station = i;
    s.t_s = 0.001 * i + 1e-9 * angle(rng);
    for (int c = 0; c < 6; ++c) {
      const double v = c < 3 ? pos(rng) : angle(rng);
      s.present[c] = (i + c) % 7 != 0;
      s.value[c] = s.present[c] ? v : 0.0;  // a value not present is 0
    }
    s.sigma[data::kRangeTheta] = i % 3 == 0 ? 1e-3 * (1.5 + angle(rng)) : 0.0;
    shot.stations.push_back(s);
  }
  data::WriteRangeData(Path("rad.csv"), {shot}, {.angles_in_degrees = false});
  ExpectSame({shot}, data::ReadRangeData(Path("rad.csv"), ""));

  data::WriteRangeData(Path("deg.csv"), {shot});
  const std::vector<RangeShotData> back = data::ReadRangeData(Path("deg.csv"), "");
  ASSERT_EQ(back.size(), 1u);
  int exact = 0, angles = 0;
  for (std::size_t i = 0; i < shot.stations.size(); ++i)
    for (int c = 3; c < 6; ++c) {
      if (!shot.stations[i].present[c]) continue;
      const double x = shot.stations[i].value[c], y = back[0].stations[i].value[c];
      EXPECT_LE(std::fabs(x - y), std::fabs(x) * 2.3e-16) << i << " " << c;  // 1 ulp
      exact += x == y;
      ++angles;
    }
  EXPECT_GT(exact, angles / 2);  // most are exact
}

TEST_F(RangeData, WriterRefusesWhatTheReaderWould) {
  RangeShotData shot{"a", "", {}};
  for (int i = 0; i < 3; ++i) {
    RangeStation s;
    s.station = i;
    s.t_s = 0.1 * i;
    s.present.fill(true);
    shot.stations.push_back(s);
  }
  EXPECT_NO_THROW(data::WriteRangeData(Path("ok.csv"), {shot}));
  auto refused = [&](const std::function<void(RangeShotData*)>& edit) {
    RangeShotData bad = shot;
    edit(&bad);
    EXPECT_THROW(data::WriteRangeData(Path("bad.csv"), {bad}), std::invalid_argument);
    EXPECT_FALSE(fs::exists(Path("bad.csv")));
  };
  refused([](RangeShotData* s) { s->shot = "a b"; });
  refused([](RangeShotData* s) { s->stations[2].t_s = 0.1; });
  refused([](RangeShotData* s) { s->stations[2].station = 0; });
  refused([](RangeShotData* s) { s->stations[1].value[data::kRangeTheta] = 1.6; });
  refused([](RangeShotData* s) { s->stations[1].value[data::kRangeX] = NAN; });
  refused([](RangeShotData* s) { s->stations[1].sigma[data::kRangeX] = 0.001; });  // y, z 0
  refused([](RangeShotData* s) { s->stations[1].sigma[data::kRangePsi] = -1; });
  refused([](RangeShotData* s) { s->stations.clear(); });
  EXPECT_THROW(data::WriteRangeData(Path("none.csv"), {}), std::invalid_argument);
  EXPECT_THROW(data::WriteRangeData(Path("no/such/dir/x.csv"), {shot}), std::runtime_error);
}

// --- bad input: one error each, at the right line and column ---

TEST_F(RangeData, TooManyCells) {
  csv_.Set(4, "s1,2,0.025,2,0.002,-1.497,,-2,-0.5,,,7");
  Expect(ReadError(), 4, "column 12", "12 cells, but the header (line 2) names 11 columns");
}

TEST_F(RangeData, TooFewCells) {
  csv_.Set(5, "s1,3,0.0375,3,0.004,-1.493,4.5,0.02,-1.2");
  Expect(ReadError(), 5, "sigma_pos_m (column 10)", "9 cells");
}

TEST_F(RangeData, NonNumericCell) {
  csv_.Set(4, "s1,2,0.025,2,0.002,-1.497,,-2deg,-0.5,,");
  Expect(ReadError(), 4, "theta_deg (column 8)", "'-2deg' is not a number");
}

TEST_F(RangeData, NanCell) {
  csv_.Set(3, "s1,1,0.0125,NaN,0.001,-1.5,3.5,0.25,1.2,,");
  Expect(ReadError(), 3, "x_m (column 4)", "not a finite number");
}

TEST_F(RangeData, InfiniteCell) {
  csv_.Set(8, "s2,2,inf,2,-0.002,-1.4969,4,-2.15,-2.02,,");
  Expect(ReadError(), 8, "t_s (column 3)", "not a finite number");
}

TEST_F(RangeData, TimeNotIncreasingWithinAShot) {
  csv_.Set(5, "s1,3,0.025,3,0.004,-1.493,4.5,0.02,-1.2,,");
  Expect(ReadError(), 5, "t_s (column 3)", "not strictly increasing within shot s1");
}

TEST_F(RangeData, TimesOfDifferentShotsAreIndependent) {
  // s2 starts at the time s1 started: no error.
  EXPECT_NO_THROW(data::ReadRangeData(Write("range.csv", csv_.Text()), ""));
}

TEST_F(RangeData, StationRepeatedWithinAShot) {
  csv_.Set(5, "s1,2,0.0375,3,0.004,-1.493,4.5,0.02,-1.2,,");
  Expect(ReadError(), 5, "station (column 2)", "first at line 4");
}

TEST_F(RangeData, StationNotAWholeNumber) {
  csv_.Set(5, "s1,2.5,0.0375,3,0.004,-1.493,4.5,0.02,-1.2,,");
  Expect(ReadError(), 5, "station (column 2)", "whole number");
}

// Range readers give roll and yaw wrapped to (-180, 180], to [0, 360) or
// cumulative: any finite phi and psi is kept as given (the fit wraps differences).
TEST_F(RangeData, RollAndYawBeyondHalfATurnAreKeptAsGiven) {
  const std::string path = Write("turns.csv",
                                 "station,t_s,phi_deg,psi_rad\n"
                                 "1,0.1,180.25,3.2\n"
                                 "2,0.2,359.5,-7\n"
                                 "3,0.3,-1234.5,100\n");
  const std::vector<RangeShotData> shots = data::ReadRangeData(path, "x");
  ASSERT_EQ(shots.size(), 1u);
  const auto& st = shots[0].stations;
  ASSERT_EQ(st.size(), 3u);
  EXPECT_EQ(st[0].value[data::kRangePhi], 180.25 * kDeg);
  EXPECT_EQ(st[1].value[data::kRangePhi], 359.5 * kDeg);
  EXPECT_EQ(st[2].value[data::kRangePhi], -1234.5 * kDeg);
  EXPECT_EQ(st[1].value[data::kRangePsi], -7.0);
  EXPECT_EQ(st[2].value[data::kRangePsi], 100.0);
  // The writer writes them back as they are, and they read back exactly.
  const std::string again = (dir_ / "again.csv").string();
  data::WriteRangeData(again, shots);
  const std::vector<RangeShotData> back = data::ReadRangeData(again, "");
  for (std::size_t k = 0; k < st.size(); ++k)
    for (int c : {data::kRangePhi, data::kRangePsi})
      EXPECT_EQ(back[0].stations[k].value[c], st[k].value[c]) << k << " " << c;
}

TEST_F(RangeData, PitchOutOfRange) {
  csv_.Set(6, "s2,1,0.0125,1,,-1.5,3.5,-90.01,1.3,,");
  Expect(ReadError(), 6, "theta_deg (column 8)", "outside [-90, 90] deg");
}

TEST_F(RangeData, SigmaNotPositive) {
  csv_.Set(5, "s1,3,0.0375,3,0.004,-1.493,4.5,0.02,-1.2,0,0.5");
  Expect(ReadError(), 5, "sigma_pos_m (column 10)", "must be positive");
}

TEST_F(RangeData, NegativeAngleSigma) {
  csv_.Set(5, "s1,3,0.0375,3,0.004,-1.493,4.5,0.02,-1.2,,-0.5");
  Expect(ReadError(), 5, "sigma_theta_deg (column 11)", "must be positive");
}

TEST_F(RangeData, EmptyTimeCell) {
  csv_.Set(4, "s1,2,,2,0.002,-1.497,,-2,-0.5,,");
  Expect(ReadError(), 4, "t_s (column 3)", "empty cell");
}

TEST_F(RangeData, EmptyShotCell) {
  csv_.Set(4, ",2,0.025,2,0.002,-1.497,,-2,-0.5,,");
  Expect(ReadError(), 4, "shot (column 1)", "empty cell");
}

TEST_F(RangeData, ShotIdNotAPlainName) {
  csv_.Set(4, "s 1,2,0.025,2,0.002,-1.497,,-2,-0.5,,");
  Expect(ReadError(), 4, "shot (column 1)", "not a plain name");
}

TEST_F(RangeData, NoDataRows) {
  csv_.lines.resize(2);
  Expect(ReadError(), 2, "", "no data rows");
}

TEST_F(RangeData, EmptyFile) {
  csv_.lines = {"# nothing here", ""};
  Expect(ReadError(), 0, "", "empty file");
}

TEST_F(RangeData, UnreadableFile) {
  Expect(ErrorOf([&] { data::ReadRangeData(Path("missing.csv"), "a"); }), 0, "", "cannot read",
         "missing.csv");
}

TEST_F(RangeData, UnknownColumnWithoutUnit) {
  csv_.Set(2, "shot,station,t_s,x_m,y_m,z_m,phi,theta_deg,psi_deg,sigma_pos_m,sigma_theta_deg");
  Expect(ReadError(), 2, "phi (column 7)", "a unit is required, use phi_deg or phi_rad");
}

TEST_F(RangeData, UnknownColumn) {
  csv_.Set(2, "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg,sigma_pos_m,velocity_m_s");
  Expect(ReadError(), 2, "velocity_m_s (column 11)", "unknown column");
}

TEST_F(RangeData, BothUnitsOfAnAngle) {
  csv_.Set(2, "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg,sigma_pos_m,theta_rad");
  Expect(ReadError(), 2, "theta_rad (column 11)", "not both");
}

TEST_F(RangeData, RepeatedColumn) {
  csv_.Set(2, "shot,station,t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg,sigma_pos_m,x_m");
  Expect(ReadError(), 2, "x_m (column 11)", "repeated");
}

TEST_F(RangeData, MissingTimeColumn) {
  const std::string path = Write("range.csv", "station,x_m\n1,0\n");
  Expect(ErrorOf([&] { data::ReadRangeData(path, "a"); }), 1, "t_s", "missing column");
}

TEST_F(RangeData, NoShotColumnAndNoShotId) {
  const std::string path = Write("range.csv", "station,t_s,x_m\n1,0,0\n");
  Expect(ErrorOf([&] { data::ReadRangeData(path, ""); }), 1, "shot", "missing column");
}

// The example of docs/range-data.md is a real file.
TEST_F(RangeData, DocumentedExampleReads) {
  std::ifstream in(std::string(AEROFIT_SOURCE_DIR) + "/docs/range-data.md");
  ASSERT_TRUE(in);
  std::string line, name, body;
  bool in_block = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      if (in_block && !name.empty()) Write(name, body);
      in_block = !in_block;
      name.clear();
      body.clear();
    } else if (in_block) {
      if (body.empty() && line.rfind("# file: ", 0) == 0) name = line.substr(8);
      body += line + "\n";
    }
  }
  const std::vector<RangeShotData> shots =
      data::ReadRangeData(Path("capsule_range_stations.csv"), "");
  ASSERT_EQ(shots.size(), 2u);
  EXPECT_EQ(shots[0].shot, "shot1");
  EXPECT_EQ(shots[1].shot, "shot2");
  ASSERT_EQ(shots[0].stations.size(), 6u);
  ASSERT_EQ(shots[1].stations.size(), 6u);
  EXPECT_FALSE(shots[0].stations[2].present[data::kRangePhi]);
  EXPECT_FALSE(shots[1].stations[3].present[data::kRangeX]);
  EXPECT_EQ(shots[1].stations[4].sigma[data::kRangeZ], 0.002);
  EXPECT_EQ(shots[1].stations[4].sigma[data::kRangeTheta], 0.5 * kDeg);
  EXPECT_EQ(shots[0].stations[1].value[data::kRangeTheta], -2.0 * kDeg);
}

}  // namespace data_range_data_test
}  // namespace aerofit
