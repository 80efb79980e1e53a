// `aerofit disperse` across the processes of an MPI launch (issue 13, item 5;
// docs/disperse.md, "On a cluster"). Every rank reads the case and the fit, the ranks
// check that they read the same bytes, each flies a contiguous index range of the
// samples (sample i's numbers depend on (seed, i) alone, aerofit/jobs/disperse_job.hpp), and
// rank 0 gathers the ranges in order (MPI_Gatherv) into the study one process would
// have made, digit for digit, and writes it. Built only when CMake finds MPI
// (AEROFIT_HAVE_MPI); the command, not the Python module, links it.
#pragma once

#include <functional>
#include <ostream>
#include <string>

#include "aerofit/jobs/disperse_job.hpp"

namespace aerofit::jobs {

/// True when an MPI launcher (mpirun, mpiexec, srun) started this process: it set
/// OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK.
bool LaunchedByMpi();

/// Runs the study on MPI_COMM_WORLD (MPI_Init and MPI_Finalize inside). `prepare`
/// runs on every rank after reading (the output guard: it throws data::InputError or
/// JobError for bad input); `finish` on rank 0 with the whole study (writes and
/// prints it; returns the exit status). Any error on any rank (bad input, ranks that
/// read different inputs, a failed nominal flight) is printed to `err` by every rank
/// as the same line, and every rank returns the same exit status: 0 ok, 1 failed,
/// 2 bad input.
int DisperseOverMpi(const std::string& case_path, const std::string& from_dir,
                    const DisperseOptions& options,
                    const std::function<void(const DisperseInputs&)>& prepare,
                    const std::function<int(const DisperseRun&)>& finish, std::ostream& err);

}  // namespace aerofit::jobs
