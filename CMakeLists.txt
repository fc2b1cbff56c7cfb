cmake_minimum_required(VERSION 3.22)

# The version lives in include/activesense/version.hpp; read it from there.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/activesense/version.hpp" _activesense_version_lines
     REGEX "#define ACTIVESENSE_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*#define ACTIVESENSE_VERSION_${_part} ([0-9]+).*" "\\1" _activesense_${_part}
                       "${_activesense_version_lines}")
endforeach()

project(ActiveSense
  VERSION ${_activesense_MAJOR}.${_activesense_MINOR}.${_activesense_PATCH}
  DESCRIPTION "Active vision for mobile robots: tracking, stereo EKF, zoom planning, grip learning"
  LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)

option(ACTIVESENSE_BUILD_TESTS "Build the unit and integration tests" ${PROJECT_IS_TOP_LEVEL})
option(ACTIVESENSE_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(ACTIVESENSE_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ${PROJECT_IS_TOP_LEVEL})
option(ACTIVESENSE_BUILD_ADAPTERS "Build the device adapters (each a CMake component)" ${PROJECT_IS_TOP_LEVEL})
option(ACTIVESENSE_INSTALL "Generate the install rules and the package config" ${PROJECT_IS_TOP_LEVEL})
option(ACTIVESENSE_WARNINGS_AS_ERRORS "Treat warnings in the project's own targets as errors" OFF)
option(ACTIVESENSE_SANITIZE "Build the project's own targets with AddressSanitizer and UBSan" OFF)
# libFuzzer targets of every parser (tests/fuzz), built when the compiler is clang.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(_activesense_fuzz_default ON)
else()
  set(_activesense_fuzz_default OFF)
endif()
option(ACTIVESENSE_BUILD_FUZZERS "Build the libFuzzer targets (tests/fuzz; needs clang), ctest label fuzz"
       ${_activesense_fuzz_default})
if(ACTIVESENSE_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ACTIVESENSE_BUILD_FUZZERS needs clang's libFuzzer; the compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()

# The real data beside the project (../shared/data); tests that need it are registered only
# when it is found.
set(_activesense_default_data "")
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data")
  get_filename_component(_activesense_default_data "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" ABSOLUTE)
endif()
set(ACTIVESENSE_DATA_DIR "${_activesense_default_data}" CACHE PATH
    "Folder with the real data sets (coil20, visp-mire2, ...); empty to skip data-driven tests")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Boost 1.71 REQUIRED)  # header-only: Boost.Math (chi-square quantiles)
find_package(yaml-cpp 0.7 REQUIRED)  # the project's YAML files (core/yaml_file.hpp)

# --- the header-only library --------------------------------------------------------------
add_library(activesense INTERFACE)
add_library(ActiveSense::activesense ALIAS activesense)
target_include_directories(activesense INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(activesense INTERFACE cxx_std_17)
target_link_libraries(activesense INTERFACE Eigen3::Eigen Boost::headers opencv_core opencv_imgproc
                                            opencv_imgcodecs yaml-cpp)
set_target_properties(activesense PROPERTIES EXPORT_NAME activesense)

include(ActiveSenseProjectOptions)  # activesense_project_options: warnings and sanitizers

set(ACTIVESENSE_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/ActiveSense" CACHE STRING
    "Where the package config is installed, relative to the install prefix")

# Components (adapters) register themselves here: activesense_add_component(<name> ...).
set_property(GLOBAL PROPERTY ACTIVESENSE_COMPONENTS "")
if(ACTIVESENSE_BUILD_ADAPTERS)
  add_subdirectory(adapters)
endif()

if(ACTIVESENSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ACTIVESENSE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ACTIVESENSE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(ACTIVESENSE_INSTALL)
  include(ActiveSenseInstall)
endif()
