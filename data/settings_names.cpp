#include "data/settings_names.hpp"

namespace aerofit::data {

using dynamics::AttitudeForm;
using dynamics::Formulation;
using dynamics::IntegratorKind;
using dynamics::RateNondim;
using dynamics::StaticModel;

const NameTable<AttitudeForm>& AttitudeNames() {
  static const NameTable<AttitudeForm> t = {{"quaternion", AttitudeForm::kQuaternion},
                                            {"euler", AttitudeForm::kEuler}};
  return t;
}

const NameTable<Formulation>& FormulationNames() {
  static const NameTable<Formulation> t = {{"exact", Formulation::kExact},
                                           {"implicit", Formulation::kImplicit},
                                           {"pseudo_explicit", Formulation::kPseudoExplicit}};
  return t;
}

const NameTable<IntegratorKind>& IntegratorNames() {
  static const NameTable<IntegratorKind> t = {{"dopri5", IntegratorKind::kDormandPrince},
                                              {"dop853", IntegratorKind::kDop853},
                                              {"vern9", IntegratorKind::kVerner98},
                                              {"rk4", IntegratorKind::kRk4},
                                              {"cvodes_bdf", IntegratorKind::kCvodesBdf},
                                              {"cvodes_adams", IntegratorKind::kCvodesAdams},
                                              {"idas", IntegratorKind::kIdas}};
  return t;
}

const NameTable<RateNondim>& RateNondimNames() {
  static const NameTable<RateNondim> t = {{"D/2V", RateNondim::kHalfLengthOverSpeed},
                                          {"D/V", RateNondim::kLengthOverSpeed}};
  return t;
}

const NameTable<dynamics::DampingRates>& DampingRatesNames() {
  static const NameTable<dynamics::DampingRates> t = {
      {"non_rolling", dynamics::DampingRates::kNonRolling},
      {"body_axes", dynamics::DampingRates::kBodyAxes},
      {"aeroballistic", dynamics::DampingRates::kAeroballistic}};
  return t;
}

const NameTable<StaticModel>& StaticModelNames() {
  static const NameTable<StaticModel> t = {{"axisymmetric", StaticModel::kAxisymmetric},
                                           {"body_axes", StaticModel::kBodyAxes}};
  return t;
}

}  // namespace aerofit::data
