// The kinematic fit's functions of the altitude (estimation/flight/kinematic_model.hpp,
// AirAtAltitude and PressureAtAltitude): evaluated in double with their slopes and
// carried into the fit's Jets by the chain rule, they must give the values and the
// derivatives of the model's own Jet evaluation (the atmosphere on the Jet, the wind
// with its nodes cast to Jets, as the fit did before), and the slopes must be those
// of central differences of the double functions.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimation/flight/kinematic_model.hpp"

namespace aerofit {
namespace kinematic_altitude_air_test {

using J = ceres::Jet<double, 3>;

dynamics::Wind<double> ShearedWind() {
  dynamics::Wind<double> w;
  w.altitude_m = {0, 500, 1500, 3000, 6000};
  w.north_m_s = {1.0, 3.5, 6.0, 4.0, 12.0};
  w.east_m_s = {-2.0, -1.0, 2.5, 7.0, 9.0};
  w.down_m_s = {0.0, 0.1, -0.2, 0.05, 0.0};
  return w;
}

std::vector<dynamics::Atmosphere> Atmospheres() {
  // A table without a pressure column (the hydrostatic integral), one with it, the
  // standard and the exponential.
  const std::vector<double> h = {0, 1000, 2500, 4000, 7000};
  dynamics::Atmosphere table = dynamics::Atmosphere::Table(h, {1.225, 1.112, 0.957, 0.819, 0.590},
                                                           {340, 336, 331, 324, 312});
  dynamics::Atmosphere with_pressure = table;
  with_pressure.table_log_pressure = {std::log(101325.0), std::log(89875.0), std::log(74690.0),
                                      std::log(61640.0), std::log(41105.0)};
  return {table, with_pressure, dynamics::Atmosphere::Us1976(),
          dynamics::Atmosphere::Exponential(1.2, 7400.0, 338.0)};
}

// An altitude Jet whose derivatives are those of three parameters of a fit.
J Altitude(double h_m) {
  J h(h_m);
  h.v << 1.0, -0.37, 2.5;
  return h;
}

void ExpectJetNear(const J& got, const J& want, const char* what, double h_m) {
  const double scale = std::max(1.0, std::abs(want.a));
  EXPECT_NEAR(got.a, want.a, 1e-13 * scale) << what << " at " << h_m << " m";
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(got.v[i], want.v[i], 1e-12 * std::max(1.0, std::abs(want.v[i])))
        << what << "'s derivative " << i << " at " << h_m << " m";
}

TEST(KinematicAltitudeAir, TheChainRuleGivesTheModelsOwnJets) {
  const dynamics::Wind<double> wind = ShearedWind();
  const dynamics::Wind<J> wind_jets = wind.cast<J>();
  for (const dynamics::Atmosphere& atm : Atmospheres()) {
    // Inside the tables, on a node, and beyond both ends (the end values held).
    for (double h_m : {-200.0, 0.0, 321.0, 1500.0, 2222.0, 5100.0, 6500.0, 9000.0}) {
      const J h = Altitude(h_m);
      const estimation::KinematicAltitudeAir<J> got = estimation::AirAtAltitude(atm, wind, h);
      const dynamics::AtmosphereSample<J> want = atm.Evaluate(h);
      ExpectJetNear(got.density_kg_m3, want.density_kg_m3, "density", h_m);
      ExpectJetNear(got.speed_of_sound_m_s, want.speed_of_sound_m_s, "speed of sound", h_m);
      const dynamics::WindSample<J> w = wind_jets.Evaluate(h);
      for (int i = 0; i < 3; ++i)
        ExpectJetNear(got.wind_planet_m_s[i], w.velocity_planet_m_s[i], "wind", h_m);
      ExpectJetNear(estimation::PressureAtAltitude(atm, h), atm.Pressure(h), "pressure", h_m);
      // In double: the model's own values.
      const estimation::KinematicAltitudeAir<double> plain =
          estimation::AirAtAltitude(atm, wind, h_m);
      EXPECT_EQ(plain.density_kg_m3, atm.Evaluate(h_m).density_kg_m3);
      EXPECT_EQ(plain.wind_planet_m_s[0], wind.Evaluate(h_m).velocity_planet_m_s[0]);
      EXPECT_EQ(estimation::PressureAtAltitude(atm, h_m), atm.Pressure(h_m));
    }
  }
}

TEST(KinematicAltitudeAir, SlopesAreThoseOfCentralDifferences) {
  const dynamics::Wind<double> wind = ShearedWind();
  const double step_m = 1e-3;
  for (const dynamics::Atmosphere& atm : Atmospheres()) {
    for (double h_m : {321.0, 2222.0, 5100.0}) {
      J h(h_m);
      h.v << 1.0, 0.0, 0.0;
      const estimation::KinematicAltitudeAir<J> got = estimation::AirAtAltitude(atm, wind, h);
      const auto up = estimation::AirAtAltitude(atm, wind, h_m + step_m);
      const auto down = estimation::AirAtAltitude(atm, wind, h_m - step_m);
      const double d_rho = (up.density_kg_m3 - down.density_kg_m3) / (2 * step_m);
      const double d_a = (up.speed_of_sound_m_s - down.speed_of_sound_m_s) / (2 * step_m);
      EXPECT_NEAR(got.density_kg_m3.v[0], d_rho, 1e-6 * std::abs(d_rho) + 1e-12) << h_m;
      EXPECT_NEAR(got.speed_of_sound_m_s.v[0], d_a, 1e-6 * std::abs(d_a) + 1e-12) << h_m;
      for (int i = 0; i < 3; ++i) {
        const double d_w = (up.wind_planet_m_s[i] - down.wind_planet_m_s[i]) / (2 * step_m);
        EXPECT_NEAR(got.wind_planet_m_s[i].v[0], d_w, 1e-6 * std::abs(d_w) + 1e-9) << h_m;
      }
      const double d_p = (estimation::PressureAtAltitude(atm, h_m + step_m) -
                          estimation::PressureAtAltitude(atm, h_m - step_m)) /
                         (2 * step_m);
      EXPECT_NEAR(estimation::PressureAtAltitude(atm, h).v[0], d_p, 1e-6 * std::abs(d_p)) << h_m;
    }
  }
}

}  // namespace kinematic_altitude_air_test
}  // namespace aerofit
