# A program outside clearance's build that uses an installed clearance:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-consumer && build-consumer/consumer
# scripts/consumer.sh builds and runs it against a fresh install.
cmake_minimum_required(VERSION 3.16)
project(clearance_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(clearance 0.1 CONFIG REQUIRED)
message(STATUS "clearance ${clearance_VERSION} from ${clearance_DIR}, robots in ${clearance_ROBOTS_DIR}")

add_executable(consumer main.cpp)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(consumer PRIVATE clearance::monitor)
# Where the default robot lies, from the package config.
target_compile_definitions(consumer PRIVATE CLEARANCE_ROBOTS_DIR="${clearance_ROBOTS_DIR}")
