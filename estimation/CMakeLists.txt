# aerofit::estimation — Ceres problems built on the forward model.
add_library(aerofit_estimation
  coloured_residuals.cpp
  flight_estimates.cpp
  flight_verdict.cpp
  gaussian_draws.cpp
  flight_evaluation.cpp
  flight_fit.cpp
  kinematic_fit.cpp
  job_control.cpp
  flight_problem.cpp
  segment_cost.cpp
  flight_trajectory.cpp
  flight_guess.cpp
  strapdown.cpp
  free_coefficients.cpp
  initial_state.cpp
  identifiability.cpp
  held_columns.cpp
  named_scalars.cpp
  range_continuation.cpp
  range_estimates.cpp
  range_evaluation.cpp
  range_fit.cpp
  range_start.cpp
  shot_cost.cpp
  shot_flight_body_axes.cpp
  shot_flight_non_rolling.cpp
  segment_sensitivities_40.cpp
  segment_sensitivities_72.cpp
  epicyclic.cpp
  tricyclic_fit.cpp
  linear_reduction.cpp
  linear_start.cpp
  normal_matrix.cpp
  memory_estimate.cpp
)
add_library(aerofit::estimation ALIAS aerofit_estimation)
# The translation units that instantiate the right-hand side in Jets (the fits'
# Jacobians): the right-hand side is one function (AEROFIT_ALWAYS_INLINE, dynamics/
# scalar.hpp), so large that GCC's growth limits for large functions left each Jet
# operation's Eigen vector loop (24 doubles) out of line, 40 % of the default range
# fit's time in calls. Past the limits they are inlined: the same arithmetic in the same
# order, so the same results to the last bit, in 43 % less CPU time (docs/performance.md,
# issue 24). The range fit's flights are instantiated in shot_flight_*.cpp alone
# (estimation/shot_flight.hpp); range_continuation.cpp, which held both frames' Jet
# flights under these limits, took 93 s and 1.4 GB; the reconstruction's segment cost
# (its Jet<40> autodiff) is segment_cost.cpp's alone. The kinematic fit's
# milder limits (inline-unit-growth=400, large-function-growth=1000,
# max-inline-insns-auto=100) take 29 s and leave the fit 12 % slower than these.
# Not in the sanitizer build: it checks memory, not speed, and CI waits for its build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT AEROFIT_SANITIZE)
  set_source_files_properties(shot_flight_body_axes.cpp shot_flight_non_rolling.cpp
    segment_cost.cpp segment_sensitivities_40.cpp segment_sensitivities_72.cpp
    PROPERTIES COMPILE_OPTIONS
    "--param=large-function-growth=2000;--param=large-function-insns=200000;--param=inline-unit-growth=2000")
endif()
target_link_libraries(aerofit_estimation PUBLIC aerofit::dynamics Ceres::ceres)
# The kinematic fit's cost is one functor over the whole path in ceres::Jet<double, 8>:
# GCC's default growth limits left the Jets' Eigen additions and products out of line
# there (a call per Jet operation, 27 % of the Hedy coast's time in those calls alone),
# and with larger limits they are inlined: the coast 0.70 s -> 0.44 s (docs/performance.md,
# "The Hedy coast in the kinematic mode"). The file compiles in 65 s instead of 50.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT AEROFIT_SANITIZE)
  set_source_files_properties(kinematic_fit.cpp PROPERTIES COMPILE_OPTIONS
    "--param=inline-unit-growth=400;--param=large-function-growth=1000;--param=max-inline-insns-auto=100")
endif()
