# aerofit::estimation — Ceres problems built on the forward model.
add_library(aerofit_estimation
  flight_fit.cpp
  flight_guess.cpp
  free_coefficients.cpp
  initial_state.cpp
  range_fit.cpp
)
add_library(aerofit::estimation ALIAS aerofit_estimation)
target_link_libraries(aerofit_estimation PUBLIC aerofit::dynamics Ceres::ceres)
