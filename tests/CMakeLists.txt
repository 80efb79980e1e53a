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
endfunction()
if(AEROFIT_PCH)
  add_library(aerofit_test_pch OBJECT test_pch.cpp)
  aerofit_test_settings(aerofit_test_pch)
  target_precompile_headers(aerofit_test_pch PRIVATE
    <gtest/gtest.h> <ceres/ceres.h> <Eigen/Dense> <algorithm> <cmath> <cstdio> <filesystem>
    <fstream> <functional> <map> <random> <sstream> <string> <vector>)
endif()

# One line per test program: aerofit_test(name source [LABEL label]).
function(aerofit_test name)
  cmake_parse_arguments(T "" "LABEL" "" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  aerofit_test_settings(${name})
  if(AEROFIT_PCH)
    target_precompile_headers(${name} REUSE_FROM aerofit_test_pch)
  endif()
  if(T_LABEL)
    gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# CI's sanitizer pass (-DAEROFIT_SANITIZER_SUBSET=ON, .ci/run) leaves out these
# programs, which the Release pass runs: their time under ASan is in Jets, in Python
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

file(GLOB AEROFIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${AEROFIT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(AEROFIT_SANITIZER_SUBSET AND name IN_LIST AEROFIT_NOT_SANITIZED_TESTS)
    continue()
  endif()
  if(name MATCHES "_long_test$")
    # The sanitizer pass of CI skips the long tests, so it need not build them.
    if(AEROFIT_BUILD_LONG_TESTS)
      aerofit_test(${name} ${src} LABEL long)
    endif()
  else()
    aerofit_test(${name} ${src})
  endif()
endforeach()
# The reanalysis reader's tests write small netCDF files of their own.
if(TARGET atmosphere_test)
  target_link_libraries(atmosphere_test PRIVATE netCDF::netcdf)
endif()
# The app tests run the built command.
if(TARGET app_simulate_test)
  add_dependencies(app_simulate_test aerofit)
endif()
if(TARGET app_fit_test)
  add_dependencies(app_fit_test aerofit)
endif()
if(TARGET app_kinematic_bad_input_test)
  add_dependencies(app_kinematic_bad_input_test aerofit)
endif()
if(TARGET basic_finner_case_test)
  add_dependencies(basic_finner_case_test aerofit)
endif()
if(TARGET basic_finner_campaign_test)
  add_dependencies(basic_finner_campaign_test aerofit)
endif()
if(TARGET m33_case_long_test)
  add_dependencies(m33_case_long_test aerofit)
endif()
if(TARGET basic_finner_mach_table_long_test)
  add_dependencies(basic_finner_mach_table_long_test aerofit)
endif()
if(TARGET report_campaign_long_test)
  add_dependencies(report_campaign_long_test aerofit)
endif()
if(TARGET report_test)
  add_dependencies(report_test aerofit)
endif()
if(TARGET report_reconstruct_test)
  add_dependencies(report_reconstruct_test aerofit)
endif()
if(TARGET report_validate_test)
  add_dependencies(report_validate_test aerofit)
endif()
if(TARGET app_reconstruct_long_test)
  add_dependencies(app_reconstruct_long_test aerofit)
endif()
if(TARGET app_flight_data_test)
  add_dependencies(app_flight_data_test aerofit)
endif()
if(TARGET app_validate_test)
  add_dependencies(app_validate_test aerofit)
endif()
if(TARGET app_validate_flight_long_test)
  add_dependencies(app_validate_flight_long_test aerofit)
endif()
if(TARGET app_output_guard_test)
  add_dependencies(app_output_guard_test aerofit)
endif()
if(TARGET app_failed_numbers_test)
  add_dependencies(app_failed_numbers_test aerofit)
endif()
if(TARGET data_bad_input_catalogue_test)
  add_dependencies(data_bad_input_catalogue_test aerofit)
endif()
if(TARGET jobs_test)
  add_dependencies(jobs_test aerofit)
endif()
if(TARGET app_memory_long_test)
  add_dependencies(app_memory_long_test aerofit)
endif()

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
if(TARGET app_output_set_test)
  add_dependencies(app_output_set_test aerofit)
endif()
if(TARGET app_value_ranges_test)
  add_dependencies(app_value_ranges_test aerofit)
endif()

# The command skeleton is the program's own (app/), not a library's: its test builds it.
if(TARGET app_command_phases_test)
  target_sources(app_command_phases_test PRIVATE ${PROJECT_SOURCE_DIR}/app/command_phases.cpp)
endif()
