# quadmpc — MPC locomotion controller for the Unitree A1 as a Fast DDS service.
# Layout and contracts: README.md. Build: ./quadmpc build (or cmake --preset default).
cmake_minimum_required(VERSION 3.25)
project(quadmpc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)            # Simbody 3.7's headers do not compile as C++20.
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(QUADMPC_NATIVE "Compile with -march=native (off for portable builds, e.g. container images)" ON)
option(QUADMPC_WITH_DDS "Build the DDS contract, participants and loopback tests" ON)
option(QUADMPC_WITH_SIM "Build the Simbody plant and simulator participant" ON)
option(QUADMPC_BUILD_TESTS "Build the test suite" ON)
option(QUADMPC_BUILD_BENCH "Build the Google Benchmark programs" ON)

include(cmake/QuadmpcCompiler.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# GCC 12 warns inside its own AVX-512 intrinsics wherever Eigen inlines its packet math
# (GCC bugs 105593 and 106247): cmake/gcc12_intrinsics_warnings.h turns those warnings
# off for the intrinsics headers only, in every translation unit that uses Eigen.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_property(TARGET Eigen3::Eigen APPEND PROPERTY INTERFACE_COMPILE_OPTIONS
    "$<$<COMPILE_LANGUAGE:CXX>:SHELL:-include ${PROJECT_SOURCE_DIR}/cmake/gcc12_intrinsics_warnings.h>")
endif()

if(QUADMPC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  include(cmake/QuadmpcTesting.cmake)
endif()

if(QUADMPC_WITH_DDS)
  add_subdirectory(idl)
endif()
add_subdirectory(service)
add_subdirectory(robot)
add_subdirectory(bridge)
if(QUADMPC_WITH_SIM)
  add_subdirectory(sim)
endif()
add_subdirectory(clients)
if(QUADMPC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(QUADMPC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
