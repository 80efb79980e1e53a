// The two kinds of the validate job, one file each (jobs/validate_range.cpp,
// jobs/validate_flight.cpp); Validate (jobs/validate_job.cpp) picks one.
#pragma once

#include "aerofit/jobs/validate_job.hpp"

namespace aerofit::jobs {

ValidateRun ValidateRange(const ValidateInputs& in, double tolerance_sigma);
ValidateRun ValidateFlight(const ValidateInputs& in, double tolerance_sigma);

}  // namespace aerofit::jobs
