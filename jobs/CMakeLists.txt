# aerofit::jobs — the jobs (simulate, fit and what they write) as a library that the
# command (app/), the Python module (python/) and a user's own program all call:
# nothing here prints, exits or parses a command line (docs/library.md). The jobs are
# here; the writers of their summaries, tables and files in summaries/ (public
# headers include/aerofit/jobs/summaries/).
add_library(aerofit_jobs
  # the jobs: read their inputs, run, hand back a result
  campaign_job.cpp
  disperse_inputs.cpp
  disperse_job.cpp
  fit_inputs.cpp
  fit_job.cpp
  flight_data_job.cpp
  job_memory.cpp
  kinematic_job.cpp
  lintheory_job.cpp
  range_data_job.cpp
  reconstruct_inputs.cpp
  reconstruct_job.cpp
  replay_job.cpp
  report_job.cpp
  simulate_job.cpp
  validate_flight.cpp
  validate_job.cpp
  validate_range.cpp
  # the summary writers: what a result says in its files and on the screen (the
  # summaries' JSON, the tables, the trajectory files, the report's curves)
  summaries/disperse_summary.cpp
  summaries/fit_summary.cpp
  summaries/fit_trajectories.cpp
  summaries/flight_estimates_json.cpp
  summaries/group_table.cpp
  summaries/lintheory_table.cpp
  summaries/published_names.cpp
  summaries/reconstruct_summary.cpp
  summaries/reference_json.cpp
  summaries/report_curves.cpp
  summaries/sensor_summary.cpp
  summaries/simulate_summary.cpp
)
add_library(aerofit::jobs ALIAS aerofit_jobs)
if(AEROFIT_UNITY)
  set_target_properties(aerofit_jobs PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
# The public headers are include/aerofit/..., included as "aerofit/..." (installed at
# P/include); the internal ones are found from the project root, in the build only.
target_include_directories(aerofit_jobs PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(aerofit_jobs PUBLIC aerofit::data aerofit::dynamics aerofit::estimation)
# The report job runs app/report/aerofit_report.py: the installed copy beside the
# running program, else this source tree's, else the one at the install prefix
# (jobs/report_job.cpp, ReportScript; AEROFIT_REPORT_SCRIPT overrides them all).
# Its definitions are its own: it is compiled alone, not in a unity source.
set_source_files_properties(report_job.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON
  COMPILE_DEFINITIONS "AEROFIT_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";AEROFIT_INSTALL_REPORT_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/aerofit/report\"")

# Disperse across the ranks of an MPI launch (jobs/disperse_mpi.hpp): built only when
# CMake finds MPI (Debian's libopenmpi-dev), linked by the command alone, so that the
# libraries and the Python module never need an MPI runtime.
if(AEROFIT_MPI)
  # The C API from C++ (the project enables no C compiler); not the deprecated C++
  # bindings, which OpenMPI would otherwise pull in.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    add_library(aerofit_jobs_mpi STATIC disperse_mpi.cpp)
    target_link_libraries(aerofit_jobs_mpi PUBLIC aerofit_jobs MPI::MPI_CXX)
    target_compile_definitions(aerofit_jobs_mpi PUBLIC AEROFIT_HAVE_MPI=1)
    message(STATUS "aerofit: MPI found (${MPI_CXX_LIBRARIES}): aerofit disperse runs across ranks")
  else()
    message(STATUS "aerofit: MPI not found: aerofit disperse runs in one process")
  endif()
endif()
