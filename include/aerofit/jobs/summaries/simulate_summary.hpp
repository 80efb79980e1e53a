// OUT_DIR/simulate_summary.json: what was run and how it ended, for scripts and for
// the record (docs/case-format.md, "Output files").
#pragma once

#include <string>

#include "aerofit/data/case_file.hpp"
#include "aerofit/dynamics/simulation_result.hpp"

namespace aerofit::jobs {

/// \param[in] rows    trajectory rows written
/// \param[in] wall_s  wall time of the integration, s
/// Empty, or what the flight did outside its atmosphere's defined altitudes (US 1976:
/// -5 to 86 km; a table: its first to last node), where the model held its end values:
/// "the flight went down to h = -346 km, below the lowest altitude of the table
/// atmosphere (0 km); its end values were held there". From the trajectory's samples.
std::string AtmosphereRangeWarning(const data::CaseFile& c,
                                   const dynamics::SimulationResult& result);

std::string SimulateSummaryJson(const data::CaseFile& c, const dynamics::SimulationResult& result,
                                long rows, double wall_s);

}  // namespace aerofit::jobs
