# `cmake --install build [--prefix P]` (docs/library.md, "Installed package"):
#   P/lib/libaerofit_{dynamics,data,estimation,jobs}.a
#   P/include/aerofit/{dynamics,data,estimation,jobs}/: the public headers only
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
# The public headers (cmake/public_headers.cmake): what a library user includes and
# what those include in turn, each in its folder as in the source tree, so that
# "jobs/fit_job.hpp" is found through include/aerofit. The internal headers stay out.
include(${PROJECT_SOURCE_DIR}/cmake/public_headers.cmake)
foreach(header IN LISTS AEROFIT_PUBLIC_HEADERS)
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aerofit/${dir})
endforeach()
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
