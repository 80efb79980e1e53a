// `aerofit fit` on a case whose shots carry a `group` (docs/fit-case.md, "Groups"):
// the campaign job (aerofit/jobs/campaign_job.hpp), each group's files in
// OUT_DIR/group_<name>/ and the campaign table OUT_DIR/groups.csv, groups.json.
#pragma once

#include <ostream>

#include "aerofit/data/fit_case.hpp"
#include "app/fit_command.hpp"

namespace aerofit::app {

/// Runs every group's fit and writes the files. `dir` is the output folder and
/// `inputs` the files the run read (no output replaces one). Exit status: 0 every
/// group converged; 1 a group did not (its row says so; the others are written), or
/// an output could not be written; 2 an output would replace an input.
int RunGroupFits(const data::FitCase& c, const std::string& dir,
                 const std::vector<std::string>& inputs, const FitCommandOptions& options,
                 std::ostream& out, std::ostream& err);

}  // namespace aerofit::app
