cmake_minimum_required(VERSION 3.22)
project(marssim VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the simulator is performance-critical and benchmarks must
# measure optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(MARSSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MARSSIM_BUILD_TESTS "Build the unit and scenario tests" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(MARSSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(MARSSIM_SANITIZE)
endif()
# Coverage for libFuzzer in every library a fuzz target links (clang only; see tests/CMakeLists.txt).
option(MARSSIM_LIBFUZZER "Build the fuzz targets with libFuzzer (clang)" OFF)
if(MARSSIM_LIBFUZZER)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(cmake/Dependencies.cmake)
include(cmake/Module.cmake)

add_subdirectory(core)
add_subdirectory(comm)
add_subdirectory(terrain)
add_subdirectory(sensors)
add_subdirectory(vehicles)
add_subdirectory(estimation)
add_subdirectory(app)

include(cmake/CheckEstimationDependencies.cmake)

if(MARSSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
