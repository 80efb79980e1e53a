include(GoogleTest)

# Every test program is compiled with the same flags, so that all of them reuse one
# precompiled header, made once in aerofit_test_pch.
function(aerofit_test_settings name)
  target_link_libraries(${name} PRIVATE aerofit::jobs aerofit::dynamics aerofit::data aerofit::estimation Ceres::ceres
                        GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    AEROFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AEROFIT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # One setting for the programs and the object library that holds their header: an
  # object library would get -fPIC and a program -fPIE (with the Python module's
  # CMAKE_POSITION_INDEPENDENT_CODE), and GCC refuses a header made with the other.
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE OFF)
  # The tests' own code at -O1 in Release: their time is in the libraries, which stay
  # at -O3 as installed. Measured: the suite's ctest time the same (256 s against 260),
  # the tests' compile 90 s of CPU less (docs/performance.md). The IEEE arithmetic is
  # the same at any -O (-ffp-contract=off, no fast-math), so a model instantiated in a
  # test computes what the library's does.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
endfunction()
if(AEROFIT_PCH)
  add_library(aerofit_test_pch OBJECT test_pch.cpp)
  aerofit_test_settings(aerofit_test_pch)
  target_precompile_headers(aerofit_test_pch PRIVATE
    <gtest/gtest.h> <ceres/ceres.h> <Eigen/Dense> <algorithm> <cmath> <cstdio> <filesystem>
    <fstream> <functional> <map> <random> <sstream> <string> <vector>)
endif()

# The test programs: one per layer (below), each made of that layer's files, one idea
# per file (tests/<idea>_test.cpp). A program compiles as unity sources of up to 12 files
# each (AEROFIT_UNITY; docs/performance.md, "The tests as one program per layer"), so
# every file keeps its helpers in a namespace named after it (`namespace
# range_fit_test {`), not an anonymous one that the files of one source would share.
# ctest still sees each test by its own name (gtest_discover_tests) and runs it alone.
#   aerofit_test_program(name LABEL label FILES idea...)
function(aerofit_test_program name)
  cmake_parse_arguments(T "" "LABEL" "FILES" ${ARGN})
  set(sources "")
  foreach(idea ${T_FILES})
    if(AEROFIT_SANITIZER_SUBSET AND ${idea}_test IN_LIST AEROFIT_NOT_SANITIZED_TESTS)
      continue()
    endif()
    list(APPEND sources ${CMAKE_CURRENT_SOURCE_DIR}/${idea}_test.cpp)
  endforeach()
  add_executable(${name} ${sources})
  aerofit_test_settings(${name})
  if(AEROFIT_PCH)
    target_precompile_headers(${name} REUSE_FROM aerofit_test_pch)
  endif()
  if(AEROFIT_UNITY)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 12)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

# CI's sanitizer pass (-DAEROFIT_SANITIZER_SUBSET=ON, .ci/sanitize) leaves out these
# files, which the Release pass runs: their time under ASan is in Jets, in Python
# and in Chromium, not in code the rest of the suite leaves unexercised there.
#  - the report pages rendered in Chromium (report_*: 200 of the suite's 294 CPU s in
#    Release; the report command's own reading of a run is under ASan in
#    app_failed_numbers_test, which makes a report of failed and stopped runs);
#  - the Jacobian checks against finite differences (jacobian_test,
#    shot_residual_jacobian_test: Jet arithmetic, the same code every fit runs);
#  - statistics over many noisy fits (range_fit_noise_test; range_fit_test runs the
#    same paths once);
#  - physics against analytic truth in the forward model (trim, rigid body, vacuum
#    flight, spin, wind angles: fixed-size Eigen arithmetic, no buffers of ours).
set(AEROFIT_NOT_SANITIZED_TESTS
  report_test report_reconstruct_test report_validate_test
  jacobian_test shot_residual_jacobian_test range_fit_noise_test
  trim_test rigid_body_test vacuum_flight_test linear_theory_spin_test wind_angles_test)

# The forward model: the equations against analytic truth, conservation and NASA's
# check-cases; the integrators; the atmosphere, wind, motor and curves.
set(AEROFIT_DYNAMICS_TESTS angle_wrap atan_kernel atmosphere attitude_forms curve dop853
  integrators motor_dynamics nesc_checkcase non_rolling rigid_body rotation spin_stability
  trim vacuum_flight verner98 wind_angles wind)
# The data layer: the readers and writers, bad input and its catalogue.
set(AEROFIT_DATA_TESTS data_bad_input_catalogue data_bad_input data_campaign_inputs
  data_fit_case data_fitted_states data_flight_case data_flight_data data_range_data
  data_readers)
# The estimators: linear theory, the range fit, the reconstruction and its kinematic
# mode, the Monte Carlo engine, and their toolkit.
set(AEROFIT_ESTIMATION_TESTS estimation_toolkit group_drag jacobian_memo jacobian
  kinematic_altitude_air kinematic_boost kinematic_fit kinematic_rail linear_reduction_spin
  linear_reduction linear_start linear_theory_spin linear_theory memory_bounds
  models_out_of_range range_fit_angle_forms range_fit_noise range_fit range_fit_threads
  reconstruct_boost reconstruct shot_residual_jacobian disperse)
# The jobs and the command as a user runs it (these run the built aerofit), the report.
set(AEROFIT_COMMAND_TESTS app_boost_rocket app_command_phases app_failed_numbers app_fit
  app_flight_data app_kinematic_bad_input app_output_guard app_output_set app_simulate
  app_validate app_value_ranges jobs report report_reconstruct report_validate
  basic_finner_campaign basic_finner_case)
# The tests labelled long (whole campaigns, the real flight, statistics over many fits).
set(AEROFIT_LONG_TESTS app_memory_long app_reconstruct_long app_validate_flight_long
  basic_finner_mach_table_long hedy_boost_long hedy_kinematic_long m33_case_long
  range_fit_basin_long range_fit_coverage_long report_campaign_long
  segment_cost_jacobian_long)
# A program of its own: it replaces the global operator new to count the heap.
set(AEROFIT_ALONE_TESTS text_lines)

# Every test file is in one program: a file that is in none would never run.
file(GLOB AEROFIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${AEROFIT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_test$" "" idea ${name})
  set(found OFF)
  foreach(list DYNAMICS DATA ESTIMATION COMMAND LONG ALONE)
    if(idea IN_LIST AEROFIT_${list}_TESTS)
      set(found ON)
    endif()
  endforeach()
  if(NOT found)
    message(FATAL_ERROR "tests/${name}.cpp is in no test program: add '${idea}' to one of "
                        "the lists in tests/CMakeLists.txt")
  endif()
endforeach()

aerofit_test_program(aerofit_dynamics_tests LABEL unit FILES ${AEROFIT_DYNAMICS_TESTS})
# The reanalysis reader's tests write small netCDF files of their own.
target_link_libraries(aerofit_dynamics_tests PRIVATE netCDF::netcdf)
aerofit_test_program(aerofit_data_tests LABEL unit FILES ${AEROFIT_DATA_TESTS})
aerofit_test_program(aerofit_estimation_tests LABEL unit FILES ${AEROFIT_ESTIMATION_TESTS})
aerofit_test_program(aerofit_command_tests LABEL unit FILES ${AEROFIT_COMMAND_TESTS})
# The command skeleton is the program's own (app/), not a library's: its test builds it.
target_sources(aerofit_command_tests PRIVATE ${PROJECT_SOURCE_DIR}/app/command_phases.cpp)
set_source_files_properties(${PROJECT_SOURCE_DIR}/app/command_phases.cpp
  TARGET_DIRECTORY aerofit_command_tests PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_dependencies(aerofit_command_tests aerofit)
# The sanitizer pass of CI skips the long tests, so it need not build them.
if(AEROFIT_BUILD_LONG_TESTS)
  aerofit_test_program(aerofit_long_tests LABEL long FILES ${AEROFIT_LONG_TESTS})
  add_dependencies(aerofit_long_tests aerofit)
endif()
aerofit_test_program(text_lines_test LABEL unit FILES text_lines)

# The installed package's public headers include no internal one (docs/library.md).
add_test(NAME public_headers.closed
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/public_headers.cmake)
set_tests_properties(public_headers.closed PROPERTIES LABELS unit)

# aerofit disperse across MPI ranks (tests/disperse_mpi_test.sh), when the command
# was built with MPI (jobs/CMakeLists.txt).
if(TARGET aerofit_jobs_mpi)
  add_test(NAME disperse.mpi
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/disperse_mpi_test.sh $<TARGET_FILE:aerofit>
                   ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
  set_tests_properties(disperse.mpi PROPERTIES LABELS unit TIMEOUT 300)
endif()
