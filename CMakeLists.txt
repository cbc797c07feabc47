cmake_minimum_required(VERSION 3.25)
project(gravitas VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable lands in build/<preset>/bin (the README and tests rely on it).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(GRAVITAS_WERROR "Treat warnings as errors (CI)" OFF)
option(GRAVITAS_BUILD_TESTS "Build the test suite" ON)
option(GRAVITAS_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(GRAVITAS_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; the `fuzz` preset)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GravitasWarnings)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

# Dependencies point one way: plant -> estimator -> diagnostics -> daemon.
add_subdirectory(plant)
add_subdirectory(estimator)
add_subdirectory(diagnostics)
add_subdirectory(daemon)
add_subdirectory(cmake/packaging)

if(GRAVITAS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRAVITAS_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
