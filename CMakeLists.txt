cmake_minimum_required(VERSION 3.16)
project(clearance VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CLEARANCE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CLEARANCE_AVX2 "Compile with -mavx2 -mfma (never -march=native: libfcl is built without AVX)" OFF)
option(CLEARANCE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CLEARANCE_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)

# The one place that sets code generation for every target. Debian's libfcl is
# built for the default x86-64 target; Eigen objects shared with it must keep
# 16-byte static alignment, so a wider instruction set pins that alignment.
add_compile_options(-Wall -Wextra -Wpedantic)
if(CLEARANCE_AVX2)
  add_compile_options(-mavx2 -mfma)
  add_compile_definitions(EIGEN_MAX_STATIC_ALIGN_BYTES=16)
endif()
if(CLEARANCE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(ccd REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(lib)
add_subdirectory(adapters)
add_subdirectory(validation)
add_subdirectory(tools)

if(CLEARANCE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(CLEARANCE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
