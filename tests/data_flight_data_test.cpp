// The flight-data CSV (docs/flight-data.md): reading (units, channels at different
// rates, per-row sigmas), the exact write-read round trip, the channel list against
// the estimator's, and every bad input with the file, line and column it must name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "aerofit/data/flight_data.hpp"
#include "aerofit/data/geodetic.hpp"
#include "aerofit/data/input_error.hpp"
#include "aerofit/data/numbers.hpp"
#include "aerofit/estimation/flight/flight_measurements.hpp"
#include "tests/test_lines.hpp"

namespace aerofit {
namespace data_flight_data_test {

namespace fs = std::filesystem;
using data::FlightData;
using data::FlightDataRow;

constexpr double kDeg = data::kRadPerDeg;

// Line numbers below refer to this text (1-based): a 10 Hz IMU with position at
// every other row and altitude at the last.
const std::vector<std::string> kCsv = {
    "# a short descent",                                                            // 1
    "t_s,x_m,y_m,z_m,h_m,p_deg_s,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,sigma_x_m",  // 2
    "0.0,10,-2,-3000,,1.5,0.01,-0.5,-12.5,,",                                       // 3
    "0.1,,,,,1.6,0.02,-0.4,-12.4,0.1,",                                             // 4
    "",                                                                             // 5
    "0.2,30,-2.5,-2990,,1.7,0.03,-0.3,-12.3,,4",                                    // 6
    "0.3,,,,,1.8,0.04,-0.2,-12.2,,",                                                // 7
    "0.4,50,-3,-2980,2980.5,1.9,0.05,-0.1,-12.1,,",                                 // 8
};

using aerofit::testing::Lines;

class FlightDataTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("aerofit_flight_data_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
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

  /// Writes csv_ as flight.csv and reads it; returns the error it must throw.
  data::InputError ReadError() {
    const std::string path = Write("flight.csv", csv_.Text());
    try {
      data::ReadFlightData(path);
    } catch (const data::InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no InputError thrown";
    return data::InputError("", -1, "", "");
  }

  void Expect(const data::InputError& e, int line, const std::string& key,
              const std::string& message_part) const {
    EXPECT_EQ(e.file(), Path("flight.csv")) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(e.message().find(message_part), std::string::npos) << e.what();
    std::string prefix = Path("flight.csv") + (line > 0 ? ":" + std::to_string(line) : "") + ": ";
    if (!key.empty()) prefix += key + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }

  fs::path dir_;
  Lines csv_;
};

TEST_F(FlightDataTest, EveryChannelIsReadUnderItsSiName) {
  // One channel enum for the reader and the estimators
  // (aerofit/dynamics/measured_channels.hpp): each SI name is a column the reader takes,
  // first of the channel's names, read back to that channel without conversion.
  for (int c = 0; c < data::kFlightChannels; ++c) {
    EXPECT_EQ(data::FlightChannelColumnNames(c).front(), data::kFlightChannelSiNames[c]);
    int channel = -1;
    double to_si = 0.0;
    ASSERT_TRUE(data::FlightChannelFromName(data::kFlightChannelSiNames[c], &channel, &to_si))
        << data::kFlightChannelSiNames[c];
    EXPECT_EQ(channel, c);
    EXPECT_EQ(to_si, 1.0);
  }
  int channel = -1;
  double to_si = 0.0;
  ASSERT_TRUE(data::FlightChannelFromName("q_deg_s", &channel, &to_si));
  EXPECT_EQ(channel, data::kFlightQ);
  EXPECT_EQ(to_si, kDeg);
  EXPECT_FALSE(data::FlightChannelFromName("q", &channel, &to_si));
  EXPECT_FALSE(data::FlightChannelFromName("h_deg", &channel, &to_si));
}

TEST_F(FlightDataTest, ReadsUnitsRatesAndSigmas) {
  const FlightData f = data::ReadFlightData(Write("flight.csv", csv_.Text()));
  EXPECT_EQ(f.header_line, 2);
  ASSERT_EQ(f.rows.size(), 5u);
  EXPECT_EQ(f.column[data::kFlightX], 1);
  EXPECT_EQ(f.column[data::kFlightPhi], -1);
  EXPECT_EQ(f.ColumnKey(data::kFlightQ), "q_rad_s (column 7)");
  EXPECT_EQ(f.ColumnKey(data::kFlightPhi), "phi_rad");
  EXPECT_EQ(f.Count(data::kFlightX), 3);
  EXPECT_EQ(f.Count(data::kFlightAltitude), 1);
  EXPECT_EQ(f.Count(data::kFlightP), 5);
  EXPECT_EQ(f.Count(data::kFlightAy), 0);

  const FlightDataRow& a = f.rows[0];
  EXPECT_EQ(a.line, 3);
  EXPECT_EQ(a.t_s, 0.0);
  EXPECT_EQ(a.value[data::kFlightX], 10.0);
  EXPECT_EQ(a.value[data::kFlightZ], -3000.0);
  EXPECT_FALSE(a.present[data::kFlightAltitude]);
  EXPECT_EQ(a.value[data::kFlightP], 1.5 * kDeg);  // converted from deg/s
  EXPECT_EQ(a.value[data::kFlightQ], 0.01);        // rad/s as given
  EXPECT_EQ(a.value[data::kFlightAx], -12.5);
  EXPECT_EQ(a.sigma[data::kFlightP], 0.0);  // the case's default

  const FlightDataRow& b = f.rows[1];
  EXPECT_EQ(b.line, 4);
  EXPECT_FALSE(b.present[data::kFlightX]);
  EXPECT_EQ(b.value[data::kFlightX], 0.0);
  EXPECT_EQ(b.sigma[data::kFlightP], 0.1 * kDeg);  // row sigma, in the channel's unit
  EXPECT_EQ(f.rows[2].line, 6);                    // the blank line 5 skipped
  EXPECT_EQ(f.rows[2].sigma[data::kFlightX], 4.0);
  EXPECT_TRUE(f.rows[4].present[data::kFlightAltitude]);
  EXPECT_EQ(f.rows[4].value[data::kFlightAltitude], 2980.5);
}

TEST_F(FlightDataTest, AcceptsEveryChannelInEveryUnit) {
  for (int c = 0; c < data::kFlightChannels; ++c)
    for (const std::string& name : data::FlightChannelColumnNames(c)) {
      SCOPED_TRACE(name);
      if (c >= data::kFlightGnssNorth) continue;  // from lat_deg, lon_deg (GnssFixColumns)
      const FlightData f = data::ReadFlightData(
          Write("one.csv", "t_s," + name + ",sigma_" + name + "\n0,0.5,0.1\n1,0.25,\n"));
      ASSERT_EQ(f.rows.size(), 2u);
      const double to_si = name.ends_with("_deg") || name.ends_with("_deg_s") ? kDeg
                           : name.ends_with("_hpa")                           ? 100.0
                                                                              : 1.0;
      EXPECT_EQ(f.rows[1].value[c], 0.25 * to_si);
      EXPECT_EQ(f.rows[0].sigma[c], 0.1 * to_si);
    }
}

TEST_F(FlightDataTest, IrregularStepsWithinTenTimesTheMedianAreNotGaps) {
  // Steps of 1/64 s (x8) and one of 10/64 s: exactly 10 times the median, allowed.
  std::string text = "t_s,p_rad_s\n";
  for (int k = 0; k <= 8; ++k) text += data::FormatExact(k / 64.0) + ",0.1\n";
  text += data::FormatExact(18 / 64.0) + ",0.1\n";
  EXPECT_NO_THROW(data::ReadFlightData(Write("irregular.csv", text)));
}

TEST_F(FlightDataTest, WriteReadRoundTripIsExact) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FlightData d;
  for (int i = 0; i < 200; ++i) {
    FlightDataRow r;
    r.t_s = 12.5 + 0.01 * i;
    for (int c = 0; c < data::kFlightChannels; ++c) {
      // Each channel at its own rate: channel c every (c % 4 + 1)-th row; the gnss_*
      // channels are written as the fix they came from (below), never as columns.
      if (i % (c % 4 + 1) != 0 || c >= data::kFlightGnssNorth) continue;
      r.present[c] = true;
      r.value[c] = u(rng) * (c == data::kFlightTheta || c == data::kFlightBeta ? 1.5 : 3.0);
      if (c == data::kFlightAirspeed) r.value[c] = 300.0 + 100.0 * u(rng);
      if (c == data::kFlightX) r.value[c] = 1e4 * u(rng);
      if (c == data::kFlightStaticPressure) r.value[c] = 5e4 + 4e4 * u(rng);
      if (i % 7 == 0 && c % 3 == 0) r.sigma[c] = 0.01 + 0.001 * std::fabs(u(rng));
    }
    if (i % 3 == 0) {  // a GNSS fix every third row, a height and a count on some
      r.gnss.present = true;
      r.gnss.latitude_rad = 1.5 * u(rng);
      r.gnss.longitude_rad = 3.0 * u(rng);
      r.gnss.has_height = i % 2 == 0;
      r.gnss.height_m = r.gnss.has_height ? 3e4 * u(rng) : 0.0;
      r.gnss.satellites = i % 4 == 0 ? i % 13 : -1;
    }
    d.rows.push_back(r);
  }
  d.rows[3].present[data::kFlightTheta] = true;
  d.rows[3].value[data::kFlightTheta] = data::kPi / 2;  // at the limit, stays in range
  for (const bool degrees : {true, false}) {
    SCOPED_TRACE(degrees ? "degrees" : "radians");
    const std::string path = Path("round_trip.csv");
    data::WriteFlightData(path, d,
                          {.angles_in_degrees = degrees, .comment = "made in a test\nline 2"});
    EXPECT_FALSE(fs::exists(path + ".tmp"));
    const FlightData back = data::ReadFlightData(path);
    EXPECT_EQ(back.header_line, 3);  // after the two comment lines
    ASSERT_EQ(back.rows.size(), d.rows.size());
    for (std::size_t i = 0; i < d.rows.size(); ++i) {
      const FlightDataRow& x = d.rows[i];
      const FlightDataRow& y = back.rows[i];
      EXPECT_EQ(x.t_s, y.t_s);
      EXPECT_EQ(x.present, y.present);
      EXPECT_EQ(x.gnss.present, y.gnss.present);
      EXPECT_EQ(x.gnss.has_height, y.gnss.has_height);
      EXPECT_EQ(x.gnss.height_m, y.gnss.height_m);
      EXPECT_EQ(x.gnss.satellites, y.gnss.satellites);
      // Degrees: exact where a decimal reads back exactly, else 1 ulp.
      EXPECT_LE(std::fabs(x.gnss.latitude_rad - y.gnss.latitude_rad),
                4e-16 * std::fabs(x.gnss.latitude_rad));
      EXPECT_LE(std::fabs(x.gnss.longitude_rad - y.gnss.longitude_rad),
                4e-16 * std::fabs(x.gnss.longitude_rad));
      for (int c = 0; c < data::kFlightChannels; ++c) {
        if (c == data::kFlightTheta && i == 3 && degrees) {
          EXPECT_LE(std::fabs(y.value[c]), data::kPi / 2);
          EXPECT_NEAR(y.value[c], x.value[c], 1e-15);
          continue;
        }
        const bool angular = (c >= data::kFlightPhi && c <= data::kFlightR) ||
                             c == data::kFlightAlpha || c == data::kFlightBeta;
        if (!degrees || !angular)
          EXPECT_EQ(x.value[c], y.value[c]) << data::kFlightChannelSiNames[c];
        else  // exact where a decimal degree value reads back exactly, else 1 ulp
          EXPECT_LE(std::fabs(x.value[c] - y.value[c]), 4e-16 * std::fabs(x.value[c]) + 1e-300);
        EXPECT_NEAR(x.sigma[c], y.sigma[c], 1e-17);
      }
    }
  }
  // The file names the channels in degrees, and no column for a channel never present.
  std::ifstream in(Path("round_trip.csv"));
  std::string l1, l2, header;
  std::getline(in, l1);
  std::getline(in, l2);
  std::getline(in, header);
  EXPECT_EQ(l1, "# made in a test");
  EXPECT_EQ(header.rfind("t_s,x_m,y_m,z_m,h_m,vx_m_s", 0), 0u);
  EXPECT_NE(header.find(",phi_rad,"), std::string::npos);  // the last write: radians
  EXPECT_NE(header.find("sigma_x_m"), std::string::npos);
  EXPECT_EQ(header.find("sigma_y_m"), std::string::npos);
}

TEST_F(FlightDataTest, WriterRefusesWhatTheReaderWouldRefuse) {
  FlightData d;
  EXPECT_THROW(data::WriteFlightData(Path("w.csv"), d), std::invalid_argument);  // no rows
  for (int i = 0; i < 4; ++i) {
    FlightDataRow r;
    r.t_s = 0.1 * i;
    r.present[data::kFlightP] = true;
    r.value[data::kFlightP] = 0.1;
    d.rows.push_back(r);
  }
  auto refused = [&](const std::function<void(FlightData*)>& edit) {
    FlightData e = d;
    edit(&e);
    try {
      data::WriteFlightData(Path("w.csv"), e);
    } catch (const std::invalid_argument&) {
      return !fs::exists(Path("w.csv"));
    }
    return false;
  };
  EXPECT_TRUE(refused([](FlightData* e) { e->rows[2].t_s = e->rows[1].t_s; }));
  EXPECT_TRUE(refused([](FlightData* e) { e->rows[3].t_s = 5.0; }));  // a gap
  EXPECT_TRUE(refused([](FlightData* e) { e->rows[1].present[data::kFlightP] = false; }));
  EXPECT_TRUE(refused([](FlightData* e) { e->rows[1].value[data::kFlightP] = NAN; }));
  EXPECT_TRUE(refused([](FlightData* e) {
    e->rows[1].present[data::kFlightTheta] = true;
    e->rows[1].value[data::kFlightTheta] = 1.6;
  }));
  EXPECT_TRUE(refused([](FlightData* e) {
    e->rows[1].present[data::kFlightAirspeed] = true;
    e->rows[1].value[data::kFlightAirspeed] = -1.0;
  }));
  EXPECT_TRUE(refused([](FlightData* e) { e->rows[0].sigma[data::kFlightP] = -0.1; }));
  EXPECT_NO_THROW(data::WriteFlightData(Path("w.csv"), d));
}

// --- bad input: one line each, naming the file, the line and the column ----------

TEST_F(FlightDataTest, RowWithTooFewOrTooManyCells) {
  csv_.Set(4, "0.1,,,,,1.6,0.02,-0.4,-12.4,0.1");
  Expect(ReadError(), 4, "sigma_x_m (column 11)", "10 cells, but the header (line 2) names 11");
  csv_ = Lines{kCsv};
  csv_.Set(7, "0.3,,,,,1.8,0.04,-0.2,-12.2,,,");
  Expect(ReadError(), 7, "column 12", "12 cells");
}

TEST_F(FlightDataTest, NonNumericCell) {
  csv_.Set(6, "0.2,30,-2.5,-2990,,1.7,abc,-0.3,-12.3,,4");
  Expect(ReadError(), 6, "q_rad_s (column 7)", "'abc' is not a number");
}

TEST_F(FlightDataTest, NanAndInfinity) {
  csv_.Set(4, "0.1,,,,,nan,0.02,-0.4,-12.4,0.1,");
  Expect(ReadError(), 4, "p_deg_s (column 6)", "'nan' is not a finite number");
  csv_ = Lines{kCsv};
  csv_.Set(7, "0.3,,,,,1.8,0.04,-0.2,-inf,,");
  Expect(ReadError(), 7, "ax_m_s2 (column 9)", "'-inf' is not a finite number");
}

TEST_F(FlightDataTest, EmptyTime) {
  csv_.Set(7, ",,,,,1.8,0.04,-0.2,-12.2,,");
  Expect(ReadError(), 7, "t_s (column 1)", "every row needs its time");
}

TEST_F(FlightDataTest, TimeNotStrictlyIncreasing) {
  csv_.Set(7, "0.2,,,,,1.8,0.04,-0.2,-12.2,,");
  Expect(ReadError(), 7, "t_s (column 1)", "0.2 follows 0.2 (line 6)");
}

TEST_F(FlightDataTest, UnknownColumn) {
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,p_deg_s,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,mach");
  Expect(ReadError(), 2, "mach (column 11)", "unknown column");
}

TEST_F(FlightDataTest, ChannelWithoutItsUnit) {
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,p,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,sigma_x_m");
  // (p_ is the roll rate or, with a pressure unit, the static pressure.)
  Expect(ReadError(), 2, "p (column 6)", "a unit is required, use p_deg_s, p_rad_s or p_pa");
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,phi,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,sigma_x_m");
  Expect(ReadError(), 2, "phi (column 6)", "a unit is required, use phi_deg or phi_rad");
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,p_deg_s,q_rad_s,r_deg_s,ax,sigma_p_deg_s,sigma_x_m");
  Expect(ReadError(), 2, "ax (column 9)", "use ax_m_s2");
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,p_deg_s,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,sigma_x");
  Expect(ReadError(), 2, "sigma_x (column 11)", "use sigma_x_m");
  csv_.Set(2, "t,x_m,y_m,z_m,h_m,p_deg_s,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,sigma_x_m");
  Expect(ReadError(), 2, "t (column 1)", "use t_s");
}

TEST_F(FlightDataTest, WrongUnit) {
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,p_deg,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,sigma_x_m");
  Expect(ReadError(), 2, "p_deg (column 6)", "unit not accepted here, use p_deg_s or p_rad_s");
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_ft,p_deg_s,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,sigma_x_m");
  Expect(ReadError(), 2, "h_ft (column 5)", "unit not accepted here, use h_m");
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,p_deg_s,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg,sigma_x_m");
  Expect(ReadError(), 2, "sigma_p_deg (column 10)", "use sigma_p_deg_s or sigma_p_rad_s");
}

TEST_F(FlightDataTest, OneChannelInTwoUnits) {
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,p_deg_s,q_rad_s,p_rad_s,ax_m_s2,sigma_p_deg_s,sigma_x_m");
  Expect(ReadError(), 2, "p_rad_s (column 8)", "give p_deg_s or p_rad_s, not both");
}

TEST_F(FlightDataTest, SigmaInAnotherUnitOrWithoutItsChannel) {
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,p_deg_s,q_rad_s,r_deg_s,ax_m_s2,sigma_p_rad_s,sigma_x_m");
  Expect(ReadError(), 2, "sigma_p_rad_s (column 10)", "use sigma_p_deg_s");
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,p_deg_s,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,sigma_vx_m_s");
  Expect(ReadError(), 2, "sigma_vx_m_s (column 11)", "without its channel's column vx_m_s");
}

TEST_F(FlightDataTest, RepeatedOrEmptyColumnName) {
  csv_.Set(2, "t_s,x_m,y_m,z_m,h_m,p_deg_s,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,x_m");
  Expect(ReadError(), 2, "x_m (column 11)", "repeated");
  csv_.Set(2, "t_s,x_m,y_m,,h_m,p_deg_s,q_rad_s,r_deg_s,ax_m_s2,sigma_p_deg_s,sigma_x_m");
  Expect(ReadError(), 2, "column 4", "empty column name");
}

TEST_F(FlightDataTest, NoTimeOrNoChannelColumn) {
  csv_ = Lines{{"x_m,y_m", "1,2", "2,3"}};
  Expect(ReadError(), 1, "t_s", "missing column");
  csv_ = Lines{{"t_s", "1", "2"}};
  Expect(ReadError(), 1, "", "no channel columns");
}

TEST_F(FlightDataTest, Gap) {
  // Steps of 0.1 s, then 1.1 s: more than 10 times the median.
  csv_.Set(8, "1.4,50,-3,-2980,2980.5,1.9,0.05,-0.1,-12.1,,");
  Expect(ReadError(), 8, "t_s (column 1)",
         "s after t = 0.3 s (line 7) is more than 10 times the median step 0.1 s");
}

TEST_F(FlightDataTest, NoDataRowsOrEmptyFile) {
  csv_ = Lines{{"# nothing", "t_s,p_deg_s", "# still nothing"}};
  Expect(ReadError(), 2, "", "no data rows");
  csv_ = Lines{{"# only a comment"}};
  Expect(ReadError(), 0, "", "empty file");
}

TEST_F(FlightDataTest, RowWithoutAnyValue) {
  csv_.Set(7, "0.3,,,,,,,,,,");
  Expect(ReadError(), 7, "t_s (column 1)", "no value in this row");
}

TEST_F(FlightDataTest, AngleOutOfRange) {
  // phi and psi: any finite number (wrapped anyhow, or cumulative), kept as given.
  csv_ = Lines{{"t_s,phi_deg,theta_deg,psi_rad,alpha_deg,beta_rad", "0,360,-90,6.28,180,1.5",
                "1,-725.5,0,-13,0,0"}};
  const FlightData kept = data::ReadFlightData(Write("flight.csv", csv_.Text()));
  ASSERT_EQ(kept.rows.size(), 2u);
  EXPECT_EQ(kept.rows[1].value[data::kFlightPhi], -725.5 * kDeg);
  EXPECT_EQ(kept.rows[1].value[data::kFlightPsi], -13.0);
  csv_.Set(3, "1,0,90.5,0,0,0");
  Expect(ReadError(), 3, "theta_deg (column 3)", "90.5 is outside [-90, 90] deg");
  csv_.Set(3, "1,0,0,0,-181,0");
  Expect(ReadError(), 3, "alpha_deg (column 5)", "outside [-180, 180] deg");
  csv_.Set(3, "1,0,0,0,0,1.6");
  Expect(ReadError(), 3, "beta_rad (column 6)", "outside [-pi/2, pi/2] rad");
}

TEST_F(FlightDataTest, NegativeAirspeedOrSigma) {
  csv_ = Lines{{"t_s,airspeed_m_s,sigma_airspeed_m_s", "0,300,1", "1,-1,"}};
  Expect(ReadError(), 3, "airspeed_m_s (column 2)", "must not be negative");
  csv_.Set(3, "1,299,0");
  Expect(ReadError(), 3, "sigma_airspeed_m_s (column 3)", "must be positive");
}

TEST_F(FlightDataTest, DocumentedExampleReads) {
  std::ifstream doc(fs::path(AEROFIT_SOURCE_DIR) / "docs/flight-data.md");
  std::string line, csv;
  bool in_block = false;
  while (std::getline(doc, line)) {
    if (line == "```csv") {
      in_block = true;
      continue;
    }
    if (in_block && line == "```") break;
    if (in_block) csv += line + "\n";
  }
  ASSERT_FALSE(csv.empty()) << "no csv block in docs/flight-data.md";
  const FlightData f = data::ReadFlightData(Write("example.csv", csv));
  ASSERT_EQ(f.rows.size(), 11u);
  EXPECT_EQ(f.Count(data::kFlightX), 2);
  EXPECT_EQ(f.Count(data::kFlightAz), 11);
  EXPECT_EQ(f.rows[2].sigma[data::kFlightQ], 0.5 * kDeg);
  EXPECT_EQ(f.rows[10].value[data::kFlightZ], -47949.9);
}

TEST_F(FlightDataTest, UnreadableFile) {
  try {
    data::ReadFlightData(Path("missing.csv"));
    ADD_FAILURE() << "no error";
  } catch (const data::InputError& e) {
    EXPECT_EQ(e.file(), Path("missing.csv"));
    EXPECT_NE(e.message().find("cannot read file"), std::string::npos);
  }
}

}  // namespace data_flight_data_test
}  // namespace aerofit

namespace aerofit {
namespace data_flight_data_test {

// --- static pressure and GNSS fixes -----------------------------------------------

TEST_F(FlightDataTest, StaticPressureInPaOrHpa) {
  FlightData f = data::ReadFlightData(Write("p.csv", "t_s,p_hpa\n0,1013.25\n0.1,1013.2\n"));
  EXPECT_EQ(f.rows[0].value[data::kFlightStaticPressure], 101325.0);
  EXPECT_EQ(f.ColumnKey(data::kFlightStaticPressure), "p_hpa (column 2)");
  f = data::ReadFlightData(Write("p.csv", "t_s,p_pa,p_deg_s\n0,101325,1\n0.1,101320,2\n"));
  EXPECT_EQ(f.rows[1].value[data::kFlightStaticPressure], 101320.0);
  EXPECT_EQ(f.rows[1].value[data::kFlightP], 2.0 * kDeg);  // p_ the roll rate, by unit
}

TEST_F(FlightDataTest, PressureNotPositive) {
  csv_.Set(2, "t_s,p_pa");
  csv_.Set(3, "0.0,101325");
  csv_.Set(4, "0.1,0");
  csv_.Set(6, "0.2,101300");
  csv_.Set(7, "0.3,101290");
  csv_.Set(8, "0.4,101280");
  Expect(ReadError(), 4, "p_pa (column 2)", "must be positive");
  csv_.Set(4, "0.1,-3");
  Expect(ReadError(), 4, "p_pa (column 2)", "must be positive");
  csv_.Set(2, "t_s,p_psi");
  Expect(ReadError(), 2, "p_psi (column 2)", "p_hpa or p_pa");
}

TEST_F(FlightDataTest, GnssFixColumns) {
  const FlightData f =
      data::ReadFlightData(Write("g.csv",
                                 "t_s,lat_deg,lon_deg,gnss_h_m,gnss_satellites,q_deg_s\n"
                                 "0,39.39,-75.5,120.5,9,1\n0.1,,,,,2\n0.2,-90,359.5,,4,3\n"));
  EXPECT_EQ(f.gnss_column[0], 1);
  EXPECT_TRUE(f.rows[0].gnss.present);
  EXPECT_EQ(f.rows[0].gnss.latitude_rad, 39.39 * kDeg);
  EXPECT_EQ(f.rows[0].gnss.longitude_rad, -75.5 * kDeg);
  EXPECT_TRUE(f.rows[0].gnss.has_height);
  EXPECT_EQ(f.rows[0].gnss.height_m, 120.5);
  EXPECT_EQ(f.rows[0].gnss.satellites, 9);
  EXPECT_FALSE(f.rows[1].gnss.present);
  EXPECT_FALSE(f.rows[2].gnss.has_height);
  EXPECT_EQ(f.rows[2].gnss.satellites, 4);
  // The gnss_* channels are the flight case's to fill (it knows the site).
  EXPECT_EQ(f.Count(data::kFlightGnssNorth), 0);
}

TEST_F(FlightDataTest, GnssBadInput) {
  csv_.Set(2, "t_s,lat_deg,lon_deg,gnss_satellites");
  csv_.Set(3, "0.0,39,-75,8");
  csv_.Set(4, "0.1,90.5,-75,8");
  csv_.Set(6, "0.2,39.1,-75,8");
  csv_.Set(7, "0.3,39.2,-75,8");
  csv_.Set(8, "0.4,39.3,-75,8");
  Expect(ReadError(), 4, "lat_deg (column 2)", "outside [-90, 90] deg");
  csv_.Set(4, "0.1,-91,-75,8");
  Expect(ReadError(), 4, "lat_deg (column 2)", "outside [-90, 90] deg");
  csv_.Set(4, "0.1,39,-181,8");
  Expect(ReadError(), 4, "lon_deg (column 3)", "outside [-180, 360] deg");
  csv_.Set(4, "0.1,39,,8");
  Expect(ReadError(), 4, "lon_deg (column 3)", "lat_deg and lon_deg are given together");
  csv_.Set(4, "0.1,,,8");
  Expect(ReadError(), 4, "lat_deg (column 2)", "lat_deg and lon_deg are given together");
  csv_.Set(4, "0.1,39,-75,7.5");
  Expect(ReadError(), 4, "gnss_satellites (column 4)", "whole number");
  csv_.Set(2, "t_s,lat_deg,gnss_h_m,gnss_satellites");
  Expect(ReadError(), 2, "lon_deg", "a GNSS fix has lat_deg and lon_deg");
  csv_.Set(2, "t_s,gnss_n_m,lon_deg,gnss_satellites");
  Expect(ReadError(), 2, "gnss_n_m (column 2)", "given as lat_deg, lon_deg");
}

// WGS-84 geodetic -> NED against a hand computation: one arc-minute of latitude
// north of 39.39 N at height 0 is the meridian arc M(phi) dphi, M = a (1 - e^2) /
// (1 - e^2 sin^2 phi)^1.5 at the mid latitude (the error of the midpoint rule,
// M'' dphi^3 / 24, is below 1e-9 m): M = 6361163 m, 1850.39 m (not 1852: the
// nautical mile is the arc-minute near 45 deg, where M = 6367381 m). In the site's NED frame its
// north is that arc less the chord's sag (arc dphi^2 / 6 = 2.6e-5 m, plus the ellipse's change of
// curvature along 1', 1e-5 m), its down the drop of the surface below the tangent plane, arc^2 / (2
// M) = 0.27 m: both to 1e-3 m.
TEST(Geodetic, OneArcMinuteOfLatitudeAtTheSite) {
  using data::wgs84::kEccentricitySquared;
  using data::wgs84::kSemiMajorAxis_m;
  const double phi0 = 39.39 * kDeg, dphi = kDeg / 60.0, mid = phi0 + dphi / 2;
  const double s = std::sin(mid);
  const double m = kSemiMajorAxis_m * (1 - kEccentricitySquared) /
                   std::pow(1 - kEccentricitySquared * s * s, 1.5);
  const double arc = m * dphi;
  EXPECT_NEAR(arc, 1850.39, 0.01);
  const data::Geodetic site{phi0, -75.0 * kDeg, 0.0};
  const auto ned = data::GeodeticToNed({phi0 + dphi, -75.0 * kDeg, 0.0}, site);
  EXPECT_NEAR(ned[0], arc, 1e-3);
  EXPECT_NEAR(ned[1], 0.0, 1e-9);
  EXPECT_NEAR(ned[2], arc * arc / (2 * m), 1e-3);
  // Straight up by 1000 m: down -1000 m exactly (the normal is the down axis).
  const auto up = data::GeodeticToNed({phi0, -75.0 * kDeg, 1000.0}, site);
  EXPECT_NEAR(up[0], 0.0, 1e-9);
  EXPECT_NEAR(up[1], 0.0, 1e-9);
  EXPECT_NEAR(up[2], -1000.0, 1e-9);
  // East along the parallel: 1' of longitude is N cos(phi) dlambda of arc.
  const double n =
      kSemiMajorAxis_m / std::sqrt(1 - kEccentricitySquared * std::sin(phi0) * std::sin(phi0));
  const auto east = data::GeodeticToNed({phi0, -75.0 * kDeg + dphi, 0.0}, site);
  EXPECT_NEAR(east[1], n * std::cos(phi0) * dphi, 1e-3);
}

// NED -> geodetic -> NED is the identity to 1e-6 m for points up to 300 km from the
// site and 100 km up (the ECEF rounding of 6.4e6 m is 1e-9 m; the geodetic
// iteration converges to 1e-14 rad = 6e-8 m).
TEST(Geodetic, RoundTrip) {
  for (const double lat : {-89.0, -33.9, 0.0, 39.39, 67.0, 89.9}) {
    const data::Geodetic site{lat * kDeg, 151.2 * kDeg, 35.0};
    for (const auto& p : std::vector<std::array<double, 3>>{
             {0, 0, 0}, {1000, -2000, -500}, {3e5, 2e5, -1e5}, {-2e5, 3e5, 2000}}) {
      const data::Geodetic g = data::NedToGeodetic(p, site);
      const auto back = data::GeodeticToNed(g, site);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], p[i], 1e-6) << lat << " " << i;
    }
  }
}

}  // namespace data_flight_data_test
}  // namespace aerofit
