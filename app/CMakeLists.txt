# The aerofit command line program: wires data/, dynamics/ and estimation/ together.
add_executable(aerofit
  main.cpp
  command_line.cpp
  command_phases.cpp
  disperse_command.cpp
  fit_command.cpp
  group_fit.cpp
  lintheory_command.cpp
  reconstruct_command.cpp
  replay_command.cpp
  report_command.cpp
  simulate_command.cpp
  validate_command.cpp
)
set_target_properties(aerofit PROPERTIES OUTPUT_NAME aerofit)
# Unity sources of six files (AEROFIT_UNITY, docs/performance.md): the command files
# share the jobs' headers, and main.cpp and command_line.cpp, listed first, share CLI11.
if(AEROFIT_UNITY)
  set_target_properties(aerofit PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
endif()
target_include_directories(aerofit PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(aerofit PRIVATE aerofit::jobs aerofit::data aerofit::dynamics aerofit::estimation
                      CLI11::CLI11)
if(TARGET aerofit_jobs_mpi)
  target_link_libraries(aerofit PRIVATE aerofit_jobs_mpi)
endif()
