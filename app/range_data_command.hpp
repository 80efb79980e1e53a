// The options of `aerofit simulate CASE.yaml --range-data OUT.csv ...`: the range
// data made from the simulation (aerofit/jobs/range_data_job.hpp).
#pragma once

#include "aerofit/jobs/range_data_job.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace aerofit::app {

using jobs::RangeDataOptions;

/// Adds --range-data, --shot-id, --noise-seed, --sigma-position-m, --sigma-angle-deg,
/// --sigma-roll-deg and --no-roll to `cmd` (the others need --range-data).
void AddRangeDataOptions(CLI::App* cmd, RangeDataOptions* options);

}  // namespace aerofit::app
