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
target_include_directories(aerofit PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(aerofit PRIVATE aerofit::jobs aerofit::data aerofit::dynamics aerofit::estimation
                      CLI11::CLI11)
if(TARGET aerofit_jobs_mpi)
  target_link_libraries(aerofit PRIVATE aerofit_jobs_mpi)
endif()
