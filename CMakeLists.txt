cmake_minimum_required(VERSION 3.25)
project(sigtrack VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SIGTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SIGTRACK_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(SIGTRACK_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SIGTRACK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SigtrackWarnings)
include(SigtrackSanitizers)
include(SigtrackDeps)
include(SigtrackLibrary)

if(SIGTRACK_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(common)
add_subdirectory(sim)
# The modules (DESIGN.md, "Layout"): each folder builds once it has a CMakeLists.txt.
foreach(module audition vision stereo speaker association attention motor viewer launch)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(SIGTRACK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SIGTRACK_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SIGTRACK_FUZZ)
  add_subdirectory(fuzz)
endif()

# Install rules and the Debian package (cpack -G DEB).
include(SigtrackPackaging)
