# aerofit::estimation — Ceres problems built on the forward model, a folder per family
# (linear/, range/, flight/) and the Monte Carlo engine that carries their estimates
# into dispersions (dispersion/), beside the toolkit they share (toolkit/); their
# public headers are include/aerofit/estimation/<family>/.
add_library(aerofit_estimation
  # linear theory: the epicyclic system, the tricyclic fit, the per-shot reduction
  # (linear_reduction.cpp) and its steps (linear_steps.hpp)
  linear/epicyclic.cpp
  linear/linear_reduction.cpp
  linear/linear_start.cpp
  linear/moment_solve.cpp
  linear/shot_attitude.cpp
  linear/shot_spin.cpp
  linear/small_fit.cpp
  linear/swerve_fit.cpp
  linear/tricyclic_fit.cpp
  linear/velocity_decay.cpp
  linear/yaw_and_initial_state.cpp
  # the range multiple fit: the shots' residuals and flights, the arc continuation
  range/initial_state.cpp
  range/range_continuation.cpp
  range/range_estimates.cpp
  range/range_evaluation.cpp
  range/range_fit.cpp
  range/range_start.cpp
  range/shot_cost.cpp
  range/shot_flight_body_axes.cpp
  range/shot_flight_non_rolling.cpp
  # the flight reconstruction (multiple shooting) and its kinematic mode
  flight/coloured_residuals.cpp
  flight/flight_estimates.cpp
  flight/flight_evaluation.cpp
  flight/flight_fit.cpp
  flight/flight_guess.cpp
  flight/flight_problem.cpp
  flight/flight_trajectory.cpp
  flight/flight_verdict.cpp
  flight/held_columns.cpp
  flight/kinematic_fit.cpp
  flight/named_scalars.cpp
  flight/segment_cost.cpp
  flight/segment_sensitivities_40.cpp
  flight/segment_sensitivities_72.cpp
  flight/strapdown.cpp
  # the Monte Carlo engine: the draws, the samples' flights, their order statistics
  dispersion/monte_carlo.cpp
  dispersion/packed_samples.cpp
  dispersion/sample_statistics.cpp
  # the shared toolkit: free terms, identifiability, covariance, priors, threads
  toolkit/free_coefficients.cpp
  toolkit/gaussian_draws.cpp
  toolkit/identifiability.cpp
  toolkit/job_control.cpp
  toolkit/memory_estimate.cpp
  toolkit/normal_matrix.cpp
)
add_library(aerofit::estimation ALIAS aerofit_estimation)
# The files without Jets compile as unity sources (AEROFIT_UNITY, docs/performance.md):
# they are many and small and share Ceres' and Eigen's headers. The Jet files, each
# under inlining limits of its own (below), compile alone.
if(AEROFIT_UNITY)
  set_target_properties(aerofit_estimation PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  set_source_files_properties(range/shot_flight_body_axes.cpp range/shot_flight_non_rolling.cpp
    flight/segment_cost.cpp flight/segment_sensitivities_40.cpp flight/segment_sensitivities_72.cpp
    flight/kinematic_fit.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
# The translation units that instantiate the right-hand side in Jets (the fits'
# Jacobians): the right-hand side is one function (AEROFIT_ALWAYS_INLINE, dynamics/
# scalar.hpp), so large that GCC's growth limits for large functions left each Jet
# operation's Eigen vector loop (24 doubles) out of line, 40 % of the default range
# fit's time in calls. Past the limits they are inlined: the same arithmetic in the same
# order, so the same results to the last bit, in 43 % less CPU time (docs/performance.md,
# issue 24). The range fit's flights are instantiated in shot_flight_*.cpp alone
# (estimation/range/shot_flight.hpp); range/range_continuation.cpp, which held both frames' Jet
# flights under these limits, took 93 s and 1.4 GB; the reconstruction's segment cost
# (its Jet<40> autodiff) is flight/segment_cost.cpp's alone. The kinematic fit's
# milder limits (inline-unit-growth=400, large-function-growth=1000,
# max-inline-insns-auto=100) take 29 s and leave the fit 12 % slower than these.
# Not in the sanitizer build: it checks memory, not speed, and CI waits for its build;
# not with -DAEROFIT_JET_INLINING=OFF (segment_cost.cpp 50 s -> 16 s to compile).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT AEROFIT_SANITIZE AND AEROFIT_JET_INLINING)
  set_source_files_properties(range/shot_flight_body_axes.cpp range/shot_flight_non_rolling.cpp
    flight/segment_cost.cpp flight/segment_sensitivities_40.cpp flight/segment_sensitivities_72.cpp
    PROPERTIES COMPILE_OPTIONS
    "--param=large-function-growth=2000;--param=large-function-insns=200000;--param=inline-unit-growth=2000")
endif()
# The Monte Carlo engine's inputs are the case's dispersions and fitted states, structs
# of aerofit::data (whose headers include a few of estimation's, header-only).
target_link_libraries(aerofit_estimation PUBLIC aerofit::dynamics aerofit::data Ceres::ceres)
# The kinematic fit's cost is one functor over the whole path in ceres::Jet<double, 8>:
# GCC's default growth limits left the Jets' Eigen additions and products out of line
# there (a call per Jet operation, 27 % of the Hedy coast's time in those calls alone),
# and with larger limits they are inlined: the coast 0.70 s -> 0.44 s (docs/performance.md,
# "The Hedy coast in the kinematic mode"). The file compiles in 65 s instead of 50.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT AEROFIT_SANITIZE AND AEROFIT_JET_INLINING)
  set_source_files_properties(flight/kinematic_fit.cpp PROPERTIES COMPILE_OPTIONS
    "--param=inline-unit-growth=400;--param=large-function-growth=1000;--param=max-inline-insns-auto=100")
endif()
