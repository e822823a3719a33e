# SPDX-License-Identifier: MIT
# slr: a cross-checked SIMD reference test harness for the textbook illumination models.
cmake_minimum_required(VERSION 3.20)
project(slr VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SLR_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(SLR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SLR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SLR_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)
option(SLR_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)

include(cmake/SlrDependencies.cmake)
include(cmake/SlrCompileOptions.cmake)

add_subdirectory(core)
add_subdirectory(reference)
add_subdirectory(simd)
add_subdirectory(oracle)
add_subdirectory(harness)
if(SLR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SLR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
