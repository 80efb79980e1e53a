// ReduceShot as the sequence of its steps (estimation/linear/linear_steps.hpp).
#include "aerofit/estimation/linear/linear_reduction.hpp"

#include "estimation/linear/linear_steps.hpp"

namespace aerofit::estimation {
namespace {

// The air at the shot's mean altitude (z down) and the body's scales.
ShotConstants ConstantsOf(const ShotMeasurements& shot, double mean_z) {
  const auto& model = shot.model;
  const auto& db = model.aero;
  const auto air = model.atmosphere.Evaluate(-mean_z);
  ShotConstants c;
  c.density_kg_m3 = air.density_kg_m3 * (model.scale_density ? model.density_scale : 1.0);
  c.speed_of_sound_m_s = air.speed_of_sound_m_s;
  c.mass_kg = model.body.properties.mass_kg;
  c.area_m2 = db.reference_area_m2;
  c.length_m = db.reference_length_m;
  c.k_per_cd_per_m = c.density_kg_m3 * c.area_m2 / (2 * c.mass_kg);
  return c;
}

}  // namespace

const char* SpinSourceName(SpinSource s) {
  switch (s) {
    case SpinSource::kRoll:
      return "roll";
    case SpinSource::kTwist:
      return "twist";
    case SpinSource::kP0:
      return "p0";
    case SpinSource::kArms:
      return "arms";
    default:
      return "none";
  }
}

const char* SpinCheckName(SpinCheck c) {
  switch (c) {
    case SpinCheck::kArmsSameWayOnStableBody:
      return "arms_same_way_stable";
    case SpinCheck::kArmsContradictSpin:
      return "arms_contradict_spin";
    case SpinCheck::kRollContradictsTwist:
      return "roll_contradicts_twist";
    default:
      return "ok";
  }
}

LinearReduction ReduceShot(const ShotMeasurements& shot, const LinearReductionOptions& o) {
  LinearReduction out;
  out.shot = shot.id;
  const auto& st = shot.stations;
  if (shot.model.aero.static_model != dynamics::StaticModel::kAxisymmetric) {
    out.notes.push_back("linear theory needs an axisymmetric database");
    return out;
  }
  int with_x = 0;
  double mean_z = 0.0;
  int with_z = 0;
  for (const auto& m : st) {
    with_x += m.present[kRangeX] ? 1 : 0;
    if (m.present[kRangeZ]) {
      mean_z += m.value[kRangeZ];
      ++with_z;
    }
  }
  if (with_x < 4) {
    out.notes.push_back("fewer than 4 stations measure x: no velocity decay");
    return out;
  }
  mean_z = with_z ? mean_z / with_z : 0.0;
  const ShotConstants constants = ConstantsOf(shot, mean_z);
  out.density_kg_m3 = constants.density_kg_m3;
  out.t0_s = st.front().t_s;

  // 1. Velocity decay: x(t), started from a quadratic.
  const VelocityDecay decay = FitVelocityDecay(st, with_x, constants, &out);
  if (!decay.ok) {
    out.notes.push_back("the velocity-decay fit failed: " + decay.failure);
    return out;
  }

  // 2. Attitude: the tricyclic fit in s. psi unwrapped into one continuous trace.
  const AttitudeTrace att = TraceAttitude(st, decay);
  out.arc_m = att.samples.back().s_m - att.samples.front().s_m;
  out.tricyclic = FitTricyclic(att.samples, o.tricyclic);
  out.ok = true;
  if (!out.tricyclic.ok) {
    out.notes.push_back("no tricyclic fit: " + out.tricyclic.why);
    return out;
  }
  CheckEpicyclicMotion(att.angle_sigma_rad, o, &out);

  // 3. Spin: from the roll where phi is measured, else from the twist or a stated p0,
  // else from the arms; then the spin the moment coefficients are solved with.
  const SpinEstimate spin = EstimateSpin(shot, constants, decay, att.samples, &out);
  const MomentSpin moment_spin = ChooseMomentSpin(spin, out);

  // 4. Swerve: C_L_alpha from the lateral positions.
  const SwerveFit swerve = FitSwerve(shot, constants, decay, att.samples, &out);

  // 5. The moment coefficients from the arms, with sigmas by first-order propagation.
  SolveMomentCoefficients(shot, constants, decay, spin, moment_spin, swerve, o, &out);

  // 6. Mean squared yaw and the yaw of repose.
  const YawArms arms = YawArmsOf(out.tricyclic, constants, swerve.c_l_alpha);
  ReduceYaw(arms, decay, swerve, spin.s_mid_m, &out);

  // 7. The initial state at the first station.
  InitialStateAtFirstStation(shot, att.samples, arms, decay, swerve, spin, &out);
  return out;
}

}  // namespace aerofit::estimation
