cmake_minimum_required(VERSION 3.22)
project(mcpl VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Monte-Carlo Perception Library: a KPN dataflow runtime for robot perception")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MCPL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MCPL_TSAN "Build with ThreadSanitizer" OFF)
option(MCPL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MCPL_BUILD_BENCH "Build the benchmarks" ON)
option(MCPL_BUILD_APPS "Build the mcpl command-line program" ON)
option(MCPL_RUNTIME_ONLY "Build only the runtime and its tests (the TSan job)" OFF)
# Unity builds compile a target's sources a few at a time in one translation unit: the headers
# (Eigen, OpenCV, nlohmann/json, CLI11) are parsed and their templates instantiated once per
# batch instead of once per file, which more than halves a fresh build (docs/testing.md). Off
# for quick incremental rebuilds of one file: -DMCPL_UNITY_BUILD=OFF.
option(MCPL_UNITY_BUILD "Build targets as unity (batched) translation units" ON)
if(MCPL_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 6)
endif()

if(MCPL_SANITIZE AND MCPL_TSAN)
  message(FATAL_ERROR "MCPL_SANITIZE and MCPL_TSAN cannot be combined: build them in separate trees")
endif()

include(cmake/Warnings.cmake)
include(cmake/Sanitizers.cmake)
include(cmake/Subdirectories.cmake)

find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)

add_subdirectory(runtime)
if(NOT MCPL_RUNTIME_ONLY)
  # The node library's dependencies (the design card).
  find_package(Eigen3 REQUIRED)
  find_package(urdfdom REQUIRED)
  find_package(assimp REQUIRED)
  find_package(meshoptimizer REQUIRED)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d flann calib3d videoio dnn objdetect video)
  find_package(yaml-cpp REQUIRED)
  find_package(CycloneDDS REQUIRED)  # the camera nodes and the master talk over it (docs/hpe.md)
  add_subdirectory(hw)
  add_subdirectory(nodes)
  add_subdirectory(data)
  add_subdirectory(graphs)
  if(MCPL_BUILD_APPS)
    find_package(CLI11 REQUIRED)
    add_subdirectory(apps)
  endif()
  if(MCPL_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
endif()

if(MCPL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
