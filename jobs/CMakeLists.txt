# aerofit::jobs — the jobs (simulate, fit and what they write) as a library that the
# command (app/), the Python module (python/) and a user's own program all call:
# nothing here prints, exits or parses a command line (docs/library.md).
add_library(aerofit_jobs
  disperse_inputs.cpp
  disperse_job.cpp
  disperse_summary.cpp
  fit_inputs.cpp
  fit_job.cpp
  fit_summary.cpp
  fit_trajectories.cpp
  flight_data_job.cpp
  flight_estimates_json.cpp
  campaign_job.cpp
  group_table.cpp
  published_names.cpp
  job_memory.cpp
  lintheory_job.cpp
  lintheory_table.cpp
  reconstruct_inputs.cpp
  reconstruct_job.cpp
  kinematic_job.cpp
  reconstruct_summary.cpp
  replay_job.cpp
  report_job.cpp
  range_data_job.cpp
  reference_json.cpp
  sensor_summary.cpp
  report_curves.cpp
  simulate_job.cpp
  simulate_summary.cpp
  validate_flight.cpp
  validate_job.cpp
  validate_range.cpp
)
add_library(aerofit::jobs ALIAS aerofit_jobs)
# The public headers are include/aerofit/..., included as "aerofit/..." (installed at
# P/include); the internal ones are found from the project root, in the build only.
target_include_directories(aerofit_jobs PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(aerofit_jobs PUBLIC aerofit::data aerofit::dynamics aerofit::estimation)
# The report job runs app/report/aerofit_report.py: the installed copy beside the
# running program, else this source tree's, else the one at the install prefix
# (jobs/report_job.cpp, ReportScript; AEROFIT_REPORT_SCRIPT overrides them all).
set_source_files_properties(report_job.cpp PROPERTIES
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
