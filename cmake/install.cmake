# `cmake --install build [--prefix P]` (docs/library.md, "Installed package"):
#   P/lib/libaerofit_{dynamics,data,estimation,jobs}.a
#   P/include/aerofit/{dynamics,data,estimation,jobs}/*.hpp
#   P/lib/cmake/aerofit/aerofitConfig.cmake (targets aerofit::jobs, ::data, ...)
#   P/bin/aerofit
#   P/lib/python3.X/dist-packages/aerofit*.so (python/CMakeLists.txt)
include(CMakePackageConfigHelpers)

foreach(lib dynamics data estimation jobs)
  set_target_properties(aerofit_${lib} PROPERTIES EXPORT_NAME ${lib})
endforeach()
install(TARGETS aerofit_dynamics aerofit_data aerofit_estimation aerofit_jobs
        EXPORT aerofitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The headers a library user includes, and those they include in turn (the layers
# below jobs/ are needed by its headers): each folder as it is in the source tree,
# so that "jobs/fit_job.hpp" is found through include/aerofit.
foreach(dir dynamics data estimation jobs)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aerofit/${dir}
          FILES_MATCHING PATTERN "*.hpp")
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
