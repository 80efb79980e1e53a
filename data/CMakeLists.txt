# aerofit::data — the formats at the boundary: case files, aero databases, CSV tables,
# range data, fit cases, flight data, trajectory output. Every reader reports bad input as one
# InputError line (FILE:LINE: KEY: message); docs/case-format.md,
# docs/aero-database.md, docs/range-data.md, docs/fit-case.md and docs/flight-data.md
# describe the formats.
add_library(aerofit_data
  aero_database_io.cpp
  atomic_file.cpp
  case_file.cpp
  case_common.cpp
  database_check.cpp
  dispersions.cpp
  case_initial_state.cpp
  case_run.cpp
  case_vehicle.cpp
  created_directories.cpp
  csv_cells.cpp
  csv_table.cpp
  curve_io.cpp
  fit_case.cpp
  fitted_states.cpp
  imu_mounting.cpp
  fit_case_free.cpp
  fit_case_shots.cpp
  fit_case_spin.cpp
  file_identity.cpp
  flight_case.cpp
  flight_case_exclusions.cpp
  flight_case_priors.cpp
  flight_case_sensors.cpp
  flight_case_kinematic.cpp
  motor.cpp
  flight_data.cpp
  geodetic.cpp
  input_error.cpp
  input_record.cpp
  key_suggestion.cpp
  numbers.cpp
  output_guard.cpp
  range_data.cpp
  result_manifest.cpp
  reanalysis.cpp
  sensor_log.cpp
  settings_names.cpp
  text_file.cpp
  trajectory_writer.cpp
  yaml_map.cpp
  yaml_text.cpp
)
add_library(aerofit::data ALIAS aerofit_data)
if(AEROFIT_UNITY)
  set_target_properties(aerofit_data PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()
# The public headers are include/aerofit/..., included as "aerofit/..." (installed at
# P/include); the internal ones are found from the project root, in the build only.
target_include_directories(aerofit_data PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# yaml-cpp is PUBLIC because yaml_map.hpp (used by later readers in estimation/)
# exposes YAML::Node.
target_link_libraries(aerofit_data PUBLIC aerofit::dynamics yaml-cpp)
# Reanalysis files (ERA5 on pressure levels, data/reanalysis.cpp) are netCDF, read
# with Debian's libnetcdf-dev (found by the top level, and by fuzz/).
target_link_libraries(aerofit_data PRIVATE netCDF::netcdf)
