add_executable(kernel_bench kernel_bench.cpp kernel_batch_bench.cpp)
target_link_libraries(kernel_bench PRIVATE clearance::validation benchmark::benchmark)
# Recorded in the benchmark context so a report says what was timed.
target_compile_definitions(kernel_bench PRIVATE CLEARANCE_BUILD_TYPE="$<IF:$<CONFIG:>,none,$<CONFIG>>")

add_executable(monitor_bench monitor_bench.cpp monitor_perception_bench.cpp)
target_link_libraries(monitor_bench PRIVATE clearance::fcl clearance::monitor clearance::perception_io clearance::validation octomap
  benchmark::benchmark)
target_compile_definitions(monitor_bench PRIVATE CLEARANCE_BUILD_TYPE="$<IF:$<CONFIG:>,none,$<CONFIG>>"
                                                 CLEARANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(perception_bench perception_bench.cpp)
target_link_libraries(perception_bench PRIVATE clearance::perception benchmark::benchmark)
target_compile_definitions(perception_bench PRIVATE CLEARANCE_BUILD_TYPE="$<IF:$<CONFIG:>,none,$<CONFIG>>")
