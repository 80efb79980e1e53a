include(GoogleTest)

# One line per test program: aerofit_test(name source [LABEL label]).
function(aerofit_test name)
  cmake_parse_arguments(T "" "LABEL" "" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE aerofit::dynamics aerofit::data aerofit::estimation Ceres::ceres
                        GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    AEROFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AEROFIT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(T_LABEL)
    gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

file(GLOB AEROFIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${AEROFIT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "_long_test$")
    aerofit_test(${name} ${src} LABEL long)
  else()
    aerofit_test(${name} ${src})
  endif()
endforeach()
# The app tests run the built command.
if(TARGET app_simulate_test)
  add_dependencies(app_simulate_test aerofit)
endif()
add_dependencies(app_fit_test aerofit)
add_dependencies(basic_finner_case_test aerofit)
add_dependencies(report_test aerofit)
add_dependencies(app_reconstruct_long_test aerofit)
add_dependencies(app_flight_data_test aerofit)
add_dependencies(app_validate_test aerofit)
add_dependencies(app_validate_flight_long_test aerofit)
