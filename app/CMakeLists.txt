# The aerofit command line program: wires data/ and dynamics/ together.
add_executable(aerofit
  main.cpp
  simulate_command.cpp
  simulate_summary.cpp
)
set_target_properties(aerofit PROPERTIES OUTPUT_NAME aerofit)
target_include_directories(aerofit PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(aerofit PRIVATE aerofit::data aerofit::dynamics CLI11::CLI11)
