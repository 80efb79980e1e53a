// SegmentSensitivitiesN<72> (estimation/flight/segment_sensitivities.hpp).
#include "estimation/flight/segment_sensitivities_impl.hpp"

namespace aerofit::estimation {

AEROFIT_SEGMENT_SENSITIVITIES(, 72)

}  // namespace aerofit::estimation
