# The Python module `aerofit` (docs/python.md): pybind11 over aerofit::jobs, built
# for Debian's /usr/bin/python3, whose numpy (python3-numpy) and pytest
# (python3-pytest) the tests use. build/python/ is what PYTHONPATH names.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

pybind11_add_module(aerofit_python aerofit_module.cpp file_argument.cpp)
target_include_directories(aerofit_python PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(aerofit_python PRIVATE AEROFIT_VERSION="${PROJECT_VERSION}")
set_target_properties(aerofit_python PROPERTIES OUTPUT_NAME aerofit
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(aerofit_python PRIVATE aerofit::jobs aerofit::data aerofit::dynamics
                      aerofit::estimation)

# The type stubs (aerofit.pyi) beside the module, in the build folder as where it is
# installed, so that an editor or mypy given either finds them.
configure_file(aerofit.pyi ${CMAKE_CURRENT_BINARY_DIR}/aerofit.pyi COPYONLY)

# Installed where Debian's python3 looks under the prefix (/usr/local/lib/python3.11/
# dist-packages for the default prefix).
set(AEROFIT_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
install(TARGETS aerofit_python LIBRARY DESTINATION ${AEROFIT_PYTHON_INSTALL_DIR})
install(FILES aerofit.pyi DESTINATION ${AEROFIT_PYTHON_INSTALL_DIR})

if(AEROFIT_BUILD_TESTS)
  # The pytest suite, run by ctest like every other test: one ctest test per file
  # (python.<file>), so that `ctest -j` runs them side by side with the C++ programs
  # (as one test the suite was the second-longest of the Release pass, 120 s in a row).
  file(GLOB AEROFIT_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${AEROFIT_PYTEST_FILES})
    get_filename_component(test_name ${test_file} NAME_WE)
    string(REGEX REPLACE "^test_" "" test_name ${test_name})
    add_test(NAME python.${test_name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(python.${test_name} PROPERTIES
      LABELS unit
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};AEROFIT_SOURCE_DIR=${PROJECT_SOURCE_DIR};AEROFIT_BINARY_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
