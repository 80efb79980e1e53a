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
  epicyclic.cpp
  tricyclic_fit.cpp
  linear_reduction.cpp
  linear_start.cpp
  normal_matrix.cpp
  memory_estimate.cpp
)
add_library(aerofit::estimation ALIAS aerofit_estimation)
target_link_libraries(aerofit_estimation PUBLIC aerofit::dynamics Ceres::ceres)
