# Google Benchmark programs, run by hand (e.g. build/bench/rhs_bench); they are not
# registered with CTest: timings are not pass/fail.
# One line per program: aerofit_bench(name source).
function(aerofit_bench name)
  add_executable(${name} ${ARGN})
  # tests/test_models.hpp (the capsule in code) is found through the project root,
  # which aerofit::dynamics puts on the include path.
  target_link_libraries(${name} PRIVATE aerofit::dynamics Ceres::ceres benchmark::benchmark)
endfunction()

aerofit_bench(rhs_bench rhs_bench.cpp)
aerofit_bench(shot_bench shot_bench.cpp)
# shot_bench also times the default case file itself, read from the source tree.
target_link_libraries(shot_bench PRIVATE aerofit::data)
target_compile_definitions(shot_bench PRIVATE AEROFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The 5-shot capsule multiple fit (a timed command).
add_executable(fit_bench fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE aerofit::jobs aerofit::estimation aerofit::dynamics Ceres::ceres)
target_compile_definitions(fit_bench PRIVATE AEROFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Flight reconstruction of a synthetic 60 s, 100 Hz entry flight (a timed command).
add_executable(reconstruct_bench reconstruct_bench.cpp)
target_link_libraries(reconstruct_bench PRIVATE aerofit::estimation aerofit::dynamics Ceres::ceres)
