# `cmake --install build [--prefix P]` (docs/library.md, "Installed package"):
#   P/lib/libaerofit_{dynamics,data,estimation,jobs}.a
#   P/include/aerofit/{dynamics,data,estimation,jobs}/: the public headers only
#     (include/aerofit/ of the source tree), included as <aerofit/jobs/fit_job.hpp>
#   P/lib/cmake/aerofit/aerofitConfig.cmake (targets aerofit::jobs, ::data, ...)
#   P/bin/aerofit
#   P/share/aerofit/report/*.py (the report's scripts)
#   P/lib/python3.X/dist-packages/aerofit*.so (python/CMakeLists.txt)
include(CMakePackageConfigHelpers)

foreach(lib dynamics data estimation jobs)
  set_target_properties(aerofit_${lib} PROPERTIES EXPORT_NAME ${lib})
endforeach()
install(TARGETS aerofit_dynamics aerofit_data aerofit_estimation aerofit_jobs
        EXPORT aerofitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The public headers (cmake/public_headers.cmake): include/aerofit/ as it is, so that
# "aerofit/jobs/fit_job.hpp" is found through P/include. The internal headers stay out.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/aerofit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT aerofitTargets NAMESPACE aerofit::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerofit)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/aerofitConfig.cmake.in
  ${PROJECT_BINARY_DIR}/aerofitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerofit)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aerofitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/aerofitConfig.cmake
              ${PROJECT_BINARY_DIR}/aerofitConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerofit)
install(TARGETS aerofit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The report's scripts (aerofit report, jobs::Report): P/share/aerofit/report, found
# beside the installed command (BIN/../share/aerofit/report) or at the prefix.
file(GLOB AEROFIT_REPORT_SCRIPTS ${PROJECT_SOURCE_DIR}/app/report/*.py)
install(FILES ${AEROFIT_REPORT_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/aerofit/report)
