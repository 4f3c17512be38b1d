cmake_minimum_required(VERSION 3.25)
project(robopack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROBOPACK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ROBOPACK_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(ROBOPACK_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(ROBOPACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(cmake/RobopackWarnings.cmake)
include(cmake/RobopackInstall.cmake)  # the installable package, docs/build.md

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

# Library modules, lowest first. A module links only modules listed before it.
add_subdirectory(src/core)
add_subdirectory(src/rules)
add_subdirectory(src/arrange)
add_subdirectory(src/io)
add_subdirectory(src/robot)
add_subdirectory(src/motion)
add_subdirectory(src/sim)
add_subdirectory(src/report)
add_subdirectory(src/pack)
add_subdirectory(src/serve)

add_subdirectory(apps/robopack)

if(ROBOPACK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(ROBOPACK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The Python package robopack (python/, docs/python.md): ON when pybind11 and Python's headers are found.
add_subdirectory(python)
