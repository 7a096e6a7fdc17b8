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
option(CLEARANCE_TSAN "Build with ThreadSanitizer (scripts/tsan.sh: the tests that use threads)" OFF)
option(CLEARANCE_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; scripts/fuzz.sh)" OFF)
option(CLEARANCE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CLEARANCE_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
# An ASan-instrumented extension cannot load into an uninstrumented Python.
if(CLEARANCE_SANITIZE OR CLEARANCE_TSAN OR CLEARANCE_FUZZ)
  set(CLEARANCE_PYTHON_DEFAULT OFF)
else()
  set(CLEARANCE_PYTHON_DEFAULT ON)
endif()
option(CLEARANCE_BUILD_PYTHON "Build the Python module (pybind11)" ${CLEARANCE_PYTHON_DEFAULT})

# The one place that sets code generation for every target. Debian's libfcl is
# built for the default x86-64 target; Eigen objects shared with it must keep
# 16-byte static alignment, so a wider instruction set pins that alignment.
# The same two lists become INTERFACE requirements of clearance::core
# (lib/CMakeLists.txt), so every target here and every consumer of the
# installed package (CMake and pkg-config) compiles with the same layout.
add_compile_options(-Wall -Wextra -Wpedantic)
set(CLEARANCE_CODEGEN_OPTIONS "")
set(CLEARANCE_CODEGEN_DEFINITIONS "")
if(CLEARANCE_AVX2)
  set(CLEARANCE_CODEGEN_OPTIONS -mavx2 -mfma)
  set(CLEARANCE_CODEGEN_DEFINITIONS EIGEN_MAX_STATIC_ALIGN_BYTES=16)
endif()
add_compile_options(${CLEARANCE_CODEGEN_OPTIONS})
add_compile_definitions(${CLEARANCE_CODEGEN_DEFINITIONS})
if((CLEARANCE_SANITIZE AND CLEARANCE_TSAN) OR (CLEARANCE_FUZZ AND CLEARANCE_TSAN))
  message(FATAL_ERROR "CLEARANCE_TSAN cannot be combined with CLEARANCE_SANITIZE or CLEARANCE_FUZZ")
endif()
if(CLEARANCE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(CLEARANCE_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# Fuzzing: coverage instrumentation for libFuzzer plus ASan and UBSan in every
# library; the harnesses add libFuzzer's main (fuzz/CMakeLists.txt).
if(CLEARANCE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CLEARANCE_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(ccd REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
# Google Highway's headers: the batched kernels (lib/src/kernels/batch.cpp)
# are compiled for every x86 instruction set there and dispatched at run time.
find_package(hwy 1.0 REQUIRED CONFIG)

include(GNUInstallDirs)
add_subdirectory(lib)
add_subdirectory(adapters)
add_subdirectory(validation)
# The browser viewer (clearance::viewer): pages for `clearance view` and `simulate`.
add_subdirectory(web)
add_subdirectory(tools)

if(CLEARANCE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The fuzz harnesses: libFuzzer executables with CLEARANCE_FUZZ, else replay
# runners on their seed corpora and reproducers (CTest, with the tests).
if(CLEARANCE_FUZZ OR CLEARANCE_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
if(CLEARANCE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
  # `clearance bench` runs these from its own folder.
  install(TARGETS kernel_bench monitor_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(CLEARANCE_BUILD_PYTHON AND EXISTS ${PROJECT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

# Install and export: find_package(clearance), clearance.pc, the API reference.
include(cmake/packaging.cmake)
include(cmake/docs.cmake)
