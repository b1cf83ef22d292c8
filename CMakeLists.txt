cmake_minimum_required(VERSION 3.16)
project(headway VERSION 0.1.0 LANGUAGES C CXX)

# Release unless the caller chose a build type.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HEADWAY_BUILD_TESTS "Build the unit and regression tests" ON)
option(HEADWAY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEADWAY_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; implies sanitizers)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
if(HEADWAY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HEADWAY_FUZZ needs clang (CXX=clang++-14); scripts/fuzz.sh sets it")
  endif()
  set(HEADWAY_SANITIZE ON)
  # Coverage instrumentation for libFuzzer in every library the harnesses link.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
include(HeadwayHelpers)
include(Dependencies)

add_subdirectory(lib)
add_subdirectory(apps)

if(HEADWAY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(HEADWAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
