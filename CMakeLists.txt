cmake_minimum_required(VERSION 3.25)
project(aerofit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AEROFIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AEROFIT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AEROFIT_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(AEROFIT_BUILD_LONG_TESTS "Build the tests labelled long (CI's sanitizer pass skips them)" ON)
option(AEROFIT_SANITIZER_SUBSET
       "Leave out the test programs CI's sanitizer pass does not run (tests/CMakeLists.txt)" OFF)
option(AEROFIT_NATIVE "Compile for this machine's CPU (-march=native): a local opt-in; the installed package is baseline x86-64" OFF)
option(AEROFIT_FUZZ "Build only the libFuzzer targets of the readers (fuzz/, clang)" OFF)
# The test programs precompile the system headers they all include (GoogleTest,
# Ceres, Eigen, the standard library): parsing them was about 40 % of each test's
# compile time (docs/performance.md, "Build time"). The libraries and the command do
# not: with a precompiled header GCC orders and inlines a unit's functions
# differently, and under -march=native's contracted multiply-adds the fitted numbers
# moved in their 12th digit (docs/decisions.md, "Precompiled headers: tests only").
option(AEROFIT_PCH "Precompile the test programs' common system headers" ON)
# The data and jobs libraries compile as unity sources of 8 files each: their files
# are small and spend most of their time in the same headers (docs/performance.md,
# "Unity sources for data/ and jobs/"). OFF compiles each file alone, as a developer
# editing one may prefer.
option(AEROFIT_UNITY "Compile the libraries, the command and the test programs as unity sources" ON)
# The fits' Jet files under GCC inlining limits of their own (estimation/CMakeLists.txt):
# the same results to the last bit, the fits 43 % faster, the build about 60 s longer
# on two cores (docs/performance.md). OFF for an edit-and-rebuild loop on those files.
option(AEROFIT_JET_INLINING "Compile the Jet files under their large inlining limits (fast fits)" ON)
option(AEROFIT_MPI "aerofit disperse across MPI ranks, when CMake finds MPI (jobs/disperse_mpi.hpp)" ON)
option(AEROFIT_BUILD_PYTHON "Build the Python module (pybind11) and its pytest suite" ON)

include(GNUInstallDirs)

# The fuzzing build is a separate, clang-only configuration (build-fuzz, .ci/fuzz):
# the readers and the headers they need, nothing else (docs/fuzzing.md).
if(AEROFIT_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

if(AEROFIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen allocates through its own 16-byte-offset "handmade" aligned malloc when
  # __SANITIZE_ADDRESS__ is defined, and through plain malloc otherwise (Memory.h).
  # Debian's libceres.a is not sanitized: where the linker lets Ceres' dense-SVD
  # covariance use an Eigen function emitted by our objects (VectorXd::resize), one
  # side allocates handmade and the other calls free, and ASan aborts ("attempting
  # free on address which was not malloc()-ed", BDCSVD; CI of e10cfd6, the 5-shot
  # fits). glibc's and ASan's malloc both return 16-byte-aligned blocks on x86-64,
  # what Eigen needs at baseline ISA: so our side uses plain malloc too.
  # (Every build now defines it, below, with EIGEN_MAX_ALIGN_BYTES=16.)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Each expression rounds as written: GCC contracts a * b + c into one fused
# multiply-add where it sees both in one function (-ffp-contract=fast, its default),
# so the last digits of a result depended on what it inlined where, and moving a
# function between files moved a fit's 9th-16th digits (docs/decisions.md,
# "Multiply-adds as written").
add_compile_options(-ffp-contract=off)
# One Eigen memory contract for our libraries, Debian's static Ceres and every program
# that links them (docs/decisions.md, "Baseline x86-64 and one Eigen contract"):
# 16-byte alignment for fixed-size objects and heap blocks alike, and plain malloc/free
# (glibc's blocks are 16-byte aligned on x86-64). Eigen otherwise derives its heap
# alignment from the instruction set: a library built with -march=native allocated
# through Eigen's own aligned malloc and a consumer at baseline freed those blocks with
# plain free ("double free or corruption" in ~FitResult, issue 25). aerofit_dynamics
# carries both definitions as INTERFACE definitions, so find_package(aerofit) gives
# them to every consumer whatever its flags.
set(AEROFIT_EIGEN_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=1)
add_compile_definitions(${AEROFIT_EIGEN_DEFINITIONS})
# The default build is baseline x86-64, as Debian's Ceres is. -DAEROFIT_NATIVE=ON
# (-march=native) is an opt-in for a local build: AVX2/AVX-512 make the fit's Jet
# arithmetic faster (docs/decisions.md, docs/performance.md); the memory contract
# above is the same either way.
if(AEROFIT_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native AEROFIT_HAS_MARCH_NATIVE)
  if(AEROFIT_HAS_MARCH_NATIVE)
    # GCC 12 warns "may be used uninitialized" inside its own avx512fintrin.h
    # when Eigen uses AVX-512 (a false positive in the compiler's header).
    add_compile_options(-march=native -Wno-maybe-uninitialized)
  endif()
endif()

if(AEROFIT_BUILD_PYTHON)
  # The Python module links the static libraries into a shared object. Without
  # semantic interposition -fPIC inlines as the default -fPIE does, so the command's
  # numbers are the same either way.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(netCDF REQUIRED)  # reanalysis files (data/reanalysis.cpp)

add_subdirectory(dynamics)
add_subdirectory(data)
add_subdirectory(estimation)
add_subdirectory(jobs)
add_subdirectory(app)

include(cmake/install.cmake)

if(AEROFIT_BUILD_TESTS)
  enable_testing()
endif()
if(AEROFIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(AEROFIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(AEROFIT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
