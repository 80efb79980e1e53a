# A program of a user's own, built against an installed aerofit (CI, .ci/run:
# `cmake --install build --prefix P`, then this with -DCMAKE_PREFIX_PATH=P): proves
# that find_package(aerofit) gives the jobs library with its headers and dependencies.
cmake_minimum_required(VERSION 3.25)
project(aerofit_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(aerofit 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE aerofit::jobs)
