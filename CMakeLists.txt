cmake_minimum_required(VERSION 3.25)
project(coop_transport VERSION 0.1.0 LANGUAGES C CXX)

option(COOP_WERROR "Treat warnings as errors" OFF)
option(COOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COOP_BUILD_TESTS "Build tests and benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(COOP_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
# Robot-only build: behaviours, platform interfaces, Khepera backend and the robot program (C++14).
option(COOP_ROBOT_ONLY "Build only the robot-side code (for cross-compiling)" OFF)
# Golden-hash tests (label reference-platform): on by default only on the reference platform.
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(CoopReferencePlatform)
option(COOP_REFERENCE_TESTS "Register the golden-hash tests (hold on Debian 12 x86-64, Box2D 2.4.1)"
       ${COOP_ON_REFERENCE_PLATFORM})

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(CoopOptions)
include(CoopVersion)
include(CoopInstall)
coop_install(coop_options)

if(COOP_BUILD_TESTS)
  enable_testing()
  include(CoopTesting)
endif()

add_subdirectory(platform)
add_subdirectory(behaviors)
if(NOT COOP_ROBOT_ONLY)
  add_subdirectory(sim)
  add_subdirectory(observer)
endif()
add_subdirectory(tools)
if(COOP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
coop_install_package()
