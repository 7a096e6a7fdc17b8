# libFuzzer harnesses, one <name>_fuzzer.cpp each (README's "Fuzzing").
# CLEARANCE_FUZZ=ON (clang; scripts/fuzz.sh): <name>_fuzzer, libFuzzer's main,
#   -fsanitize=fuzzer,address,undefined; the library is compiled with
#   -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt).
# Otherwise (the regular build, with the tests): <name>_fuzz_replay, the same
#   harness with replay_main.cpp, and a CTest case fuzz_replay_<name> that
#   replays corpus/<name>/ and that harness's reproducers in
#   tests/data/fuzz-findings/, each input within 5 s.
set(CLEARANCE_FINDINGS ${PROJECT_SOURCE_DIR}/tests/data/fuzz-findings)
# deep_chain_12000.urdf (2 MiB, no geometry) loads in minutes here, held up
# by RobotModel::find_adjacent_pairs (see its README; its test is disabled).
file(GLOB CLEARANCE_FUZZ_URDF_FINDINGS ${CLEARANCE_FINDINGS}/*.urdf)
list(REMOVE_ITEM CLEARANCE_FUZZ_URDF_FINDINGS ${CLEARANCE_FINDINGS}/deep_chain_12000.urdf)
file(GLOB CLEARANCE_FUZZ_SCENARIO_FINDINGS ${CLEARANCE_FINDINGS}/scen_*.yaml)
set(CLEARANCE_FUZZ_urdf_FINDINGS ${CLEARANCE_FUZZ_URDF_FINDINGS})
set(CLEARANCE_FUZZ_scenario_FINDINGS ${CLEARANCE_FUZZ_SCENARIO_FINDINGS})

set(CLEARANCE_FUZZ_urdf_LIBS clearance::monitor)
set(CLEARANCE_FUZZ_mesh_LIBS clearance::urdf)
set(CLEARANCE_FUZZ_scenario_LIBS clearance::simulation)
set(CLEARANCE_FUZZ_kernels_LIBS clearance::reference)
set(CLEARANCE_FUZZ_monitor_LIBS clearance::monitor)

foreach(name urdf mesh scenario kernels monitor)
  if(CLEARANCE_FUZZ)
    set(target ${name}_fuzzer)
    add_executable(${target} ${name}_fuzzer.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target ${name}_fuzz_replay)
    add_executable(${target} ${name}_fuzzer.cpp replay_main.cpp)
    add_test(NAME fuzz_replay_${name}
      COMMAND ${target} --max-seconds=5 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CLEARANCE_FUZZ_${name}_FINDINGS})
    # Leaks inside assimp itself are suppressed (lsan.supp says which).
    set_tests_properties(fuzz_replay_${name} PROPERTIES
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE ${CLEARANCE_FUZZ_${name}_LIBS})
  target_compile_definitions(${target} PRIVATE
    CLEARANCE_PROJECT_DIR="${PROJECT_SOURCE_DIR}"
    CLEARANCE_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots"
    CLEARANCE_DUAL_ARM_URDF="${PROJECT_SOURCE_DIR}/robots/dual_arm_box.urdf")
endforeach()
