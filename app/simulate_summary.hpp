// OUT_DIR/simulate_summary.json: what was run and how it ended, for scripts and for
// the record (docs/case-format.md, "Output files").
#pragma once

#include <string>

#include "data/case_file.hpp"
#include "dynamics/simulate.hpp"

namespace aerofit::app {

/// \param[in] rows    trajectory rows written
/// \param[in] wall_s  wall time of the integration, s
std::string SimulateSummaryJson(const data::CaseFile& c, const dynamics::SimulationResult& result,
                                long rows, double wall_s);

}  // namespace aerofit::app
