# aerofit fuzzing (docs/fuzzing.md): one libFuzzer target per reader, built with
# clang (-fsanitize=fuzzer,address,undefined). Configured from the top level with
# -DAEROFIT_FUZZ=ON, which builds only this: aerofit::data and the dynamics headers
# it includes (no SUNDIALS, Ceres, estimation or app), to keep the clang build short.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AEROFIT_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ (Debian 12: apt-get install clang)")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(netCDF REQUIRED)

# Every object, aerofit::data included, is instrumented for coverage and checked by
# ASan and UBSan; assertions stay on (an internal assertion is a finding too).
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -O1 -gline-tables-only -UNDEBUG
                    -Wall -Wextra -Wno-unused-parameter)
add_link_options(-fsanitize=address,undefined)

# The readers use the dynamics headers (models, curves, settings) and the settings'
# check, so the dynamics library's other sources (SUNDIALS integrators, Simulate)
# are not built here.
add_library(aerofit_dynamics STATIC ${PROJECT_SOURCE_DIR}/dynamics/simulation_settings.cpp)
add_library(aerofit::dynamics ALIAS aerofit_dynamics)
target_include_directories(aerofit_dynamics PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR})
target_link_libraries(aerofit_dynamics PUBLIC Eigen3::Eigen)
add_subdirectory(${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/data)

add_library(aerofit_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(aerofit_fuzz_support PUBLIC aerofit::data)
target_compile_definitions(aerofit_fuzz_support
  PRIVATE AEROFIT_FUZZ_DEFAULT_CASES="${PROJECT_SOURCE_DIR}/cases")

# aerofit_fuzz_target(NAME INPUT FILE [FOLDERS F...] SEEDS GLOB...) builds fuzz_NAME
# from fuzz_NAME.cpp. Each process copies the case folders FOLDERS (relative to cases/)
# to its temporary folder, F to F with '/' as '_', and writes each input to
# FILE in the first of them (or at its top when there are none), so that an input's
# references (aero:, data:, table:) reach valid seed files.
#
# The seed corpus, made at configure time from the files in cases/ matching SEEDS
# (never copied into the repository): corpus/NAME/<folder>_<file>. A seed from a
# folder other than the first has its references written as ../<folder>/FILE. A seed
# over 32 KiB (the capsule descent's 6000-row flight data) is cut at a line end to
# its first 32 KiB.
set(AEROFIT_FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/corpus)
function(aerofit_fuzz_target name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "INPUT" "FOLDERS;SEEDS")
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE aerofit_fuzz_support)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  list(JOIN arg_FOLDERS "," folders)
  target_compile_definitions(fuzz_${name} PRIVATE AEROFIT_FUZZ_INPUT="${arg_INPUT}"
                                                  AEROFIT_FUZZ_FOLDERS="${folders}")
  set(home "")
  if(arg_FOLDERS)
    list(GET arg_FOLDERS 0 home)
  endif()
  set(dir ${AEROFIT_FUZZ_CORPUS}/${name})
  file(REMOVE_RECURSE ${dir})
  file(MAKE_DIRECTORY ${dir})
  list(TRANSFORM arg_SEEDS PREPEND ${PROJECT_SOURCE_DIR}/cases/)
  file(GLOB seeds CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/cases ${arg_SEEDS})
  if(NOT seeds)
    message(FATAL_ERROR "fuzz_${name}: no seed files in cases/ match ${arg_SEEDS}")
  endif()
  foreach(seed IN LISTS seeds)
    string(REPLACE "/" "_" flat ${seed})
    get_filename_component(folder ${seed} DIRECTORY)
    file(SIZE ${PROJECT_SOURCE_DIR}/cases/${seed} bytes)
    # (file(READ ... LIMIT) can end its text with a newline that is not in the
    # file, so the line end is looked for within the first 32767 characters)
    file(READ ${PROJECT_SOURCE_DIR}/cases/${seed} text LIMIT 32768)
    if(bytes GREATER 32768)
      string(SUBSTRING "${text}" 0 32767 text)
      string(FIND "${text}" "\n" last_newline REVERSE)
      math(EXPR keep "${last_newline} + 1")
      string(SUBSTRING "${text}" 0 ${keep} text)
      file(WRITE ${dir}/${flat} "${text}")
    elseif(NOT folder STREQUAL home AND seed MATCHES "\\.yaml$")
      string(REPLACE "/" "_" folder_flat "${folder}")
      string(REGEX REPLACE "(aero|data|table): *([A-Za-z0-9_.-]+)" "\\1: ../${folder_flat}/\\2"
             text "${text}")
      file(WRITE ${dir}/${flat} "${text}")
    else()
      configure_file(${PROJECT_SOURCE_DIR}/cases/${seed} ${dir}/${flat} COPYONLY)
    endif()
  endforeach()
endfunction()

aerofit_fuzz_target(case INPUT fuzz.yaml FOLDERS capsule nesc02 nesc03
                    SEEDS capsule/capsule.yaml nesc02/nesc02.yaml nesc03/nesc03.yaml)
aerofit_fuzz_target(aero_database INPUT fuzz.aero.yaml
                    FOLDERS capsule_descent capsule_descent/truth
                    SEEDS */*.aero.yaml */truth/*.aero.yaml)
aerofit_fuzz_target(range_data INPUT fuzz.csv
                    SEEDS capsule_range/shot*.csv basic_finner/shot*.csv
                          basic_finner_campaign/DA*.csv)
aerofit_fuzz_target(flight_data INPUT fuzz.csv SEEDS capsule_descent/descent.csv)
aerofit_fuzz_target(fit_case INPUT fuzz.yaml
                    FOLDERS capsule_range basic_finner basic_finner_campaign
                    SEEDS capsule_range/capsule_range.yaml basic_finner/basic_finner.yaml
                          basic_finner_campaign/basic_finner_campaign.yaml)
aerofit_fuzz_target(flight_case INPUT fuzz.yaml FOLDERS capsule_descent capsule_descent_wind
                    SEEDS capsule_descent/capsule_descent.yaml
                          capsule_descent_wind/capsule_descent_wind.yaml)

# The data layer's own tests, in the same clang ASan + UBSan build (.ci/fuzz runs them
# before fuzzing): the readers' and writers' tests, which link aerofit::data alone.
# CI's sanitizer pass over the code that takes a user's files, now that the suite's
# whole sanitizer pass is .ci/sanitize (docs/decisions.md, "CI in 25 minutes").
find_package(GTest QUIET)
if(GTest_FOUND)
  set(AEROFIT_DATA_LAYER_TESTS data_bad_input data_campaign_inputs data_fit_case
      data_range_data data_readers text_lines curve)
  set(sources "")
  foreach(t IN LISTS AEROFIT_DATA_LAYER_TESTS)
    list(APPEND sources ${PROJECT_SOURCE_DIR}/tests/${t}_test.cpp)
  endforeach()
  add_executable(data_layer_sanitized_test ${sources})
  target_link_libraries(data_layer_sanitized_test PRIVATE aerofit::data GTest::gtest_main)
  target_compile_definitions(data_layer_sanitized_test PRIVATE
    AEROFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AEROFIT_BINARY_DIR="${PROJECT_BINARY_DIR}")
endif()
