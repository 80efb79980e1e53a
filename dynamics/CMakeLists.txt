# aerofit::dynamics — the forward model. Header-only templates (so ceres::Jet flows
# through) plus the double-only SUNDIALS integrators.
add_library(aerofit_dynamics
  sundials_cvodes.cpp
  sundials_idas.cpp
  simulate.cpp
  simulation_settings.cpp
)
add_library(aerofit::dynamics ALIAS aerofit_dynamics)
# The public headers are include/aerofit/..., included as "aerofit/..." (installed at
# P/include); the internal ones are found from the project root, in the build only.
target_include_directories(aerofit_dynamics PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Every consumer compiles Eigen with the same memory contract as the libraries
# (CMakeLists.txt, AEROFIT_EIGEN_DEFINITIONS).
target_compile_definitions(aerofit_dynamics INTERFACE ${AEROFIT_EIGEN_DEFINITIONS})
target_link_libraries(aerofit_dynamics
  PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvodes_shared SUNDIALS::idas_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared)
