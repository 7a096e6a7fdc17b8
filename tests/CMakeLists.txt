include(GoogleTest)
# One executable per <unit>_test.cpp, in folders mirroring lib/, adapters/ and validation/.
file(GLOB CLEARANCE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cpp)
foreach(source ${CLEARANCE_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE clearance::validation clearance::monitor clearance::motion clearance::simulation GTest::gtest GTest::gtest_main)
  # Our robot descriptions (robots/) as data.
  target_compile_definitions(${name} PRIVATE CLEARANCE_PROJECT_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

# Robot tests: clearance::urdf, KDL as the forward-kinematics oracle, and the
# published robot descriptions (robots/published) as data.
foreach(robot_test kinematics_test urdf_loader_test srdf_test robot_descriptions_test fcl_mesh_test convex_hull_test mesh_fit_test)
  if(TARGET ${robot_test})
    target_link_libraries(${robot_test} PRIVATE clearance::urdf urdfdom::urdfdom_model orocos-kdl)
    target_compile_definitions(${robot_test} PRIVATE CLEARANCE_PUBLISHED_ROBOTS="${PROJECT_SOURCE_DIR}/robots/published")
  endif()
endforeach()

# Perception I/O tests: PCD, PLY and OctoMap files; liboctomap writes the maps.
if(TARGET perception_io_test)
  target_link_libraries(perception_io_test PRIVATE clearance::perception_io octomap)
endif()

# The OctoMap mirror in FCL, against our voxel boxes.
if(TARGET fcl_octree_test)
  target_link_libraries(fcl_octree_test PRIVATE clearance::fcl clearance::perception_io octomap)
endif()

# Perception tests: the point-cloud obstacle sets.
if(TARGET point_cloud_test)
  target_link_libraries(point_cloud_test PRIVATE clearance::perception)
endif()
# Perception tests: ray casts, the simulated sensors and the self filter.
foreach(perception_test ray_cast_test depth_sensor_test self_filter_test)
  if(TARGET ${perception_test})
    target_link_libraries(${perception_test} PRIVATE clearance::perception)
  endif()
endforeach()

# `clearance inspect` on real and our own robot descriptions: exit status 0
# and the expected text (a regex) in the output; sh keeps the status through &&.
set(CLEARANCE_PUBLISHED_ROBOTS ${PROJECT_SOURCE_DIR}/robots/published)
function(clearance_inspect_test name expect)
  add_test(NAME inspect_${name}
    COMMAND sh -c "out=$(\"$@\") && printf '%s\\n' \"$out\" | grep -Eq -- \"$0\"" "${expect}"
            $<TARGET_FILE:clearance> inspect ${ARGN} --package-path ${CLEARANCE_PUBLISHED_ROBOTS})
endfunction()
set(CLEARANCE_PANDA ${CLEARANCE_PUBLISHED_ROBOTS}/example-robot-data/robots/panda_description)
clearance_inspect_test(gen3 "half_arm_1_link"
  ${CLEARANCE_PUBLISHED_ROBOTS}/kortex_description/arms/gen3/7dof/urdf/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf)
clearance_inspect_test(panda_srdf "self-collision pairs checked: 20 "
  ${CLEARANCE_PANDA}/urdf/panda.urdf --srdf ${CLEARANCE_PANDA}/srdf/panda.srdf)
clearance_inspect_test(panda_collision "panda_link7 .*cylinder +capsule" ${CLEARANCE_PANDA}/urdf/panda_collision.urdf)
clearance_inspect_test(our_gen3 "bracelet_link" ${PROJECT_SOURCE_DIR}/robots/gen3.urdf)
clearance_inspect_test(mobile_manipulator "right_bracelet_link" ${PROJECT_SOURCE_DIR}/robots/mobile_manipulator.urdf)
clearance_inspect_test(mobile_manipulator_bodies
  "base: base_footprint, base_link, .*left_wheel_link.*torso_link, head_pan_link, head_tilt_link"
  ${PROJECT_SOURCE_DIR}/robots/mobile_manipulator.urdf --srdf ${PROJECT_SOURCE_DIR}/robots/mobile_manipulator.srdf)
clearance_inspect_test(mobile_manipulator_arms "arm 'right': right_base_link, right_shoulder_link"
  ${PROJECT_SOURCE_DIR}/robots/mobile_manipulator.urdf)
clearance_inspect_test(explicit_arm "arm 'wrist': right_spherical_wrist_1_link"
  ${PROJECT_SOURCE_DIR}/robots/mobile_manipulator.urdf --arm wrist=right_spherical_wrist_1_link)
# Bad input: exit status non-zero and the message (a regex) on stderr.
function(clearance_error_test name expect)
  add_test(NAME ${name}
    COMMAND sh -c "if out=$(\"$@\" 2>&1); then echo \"unexpected success\"; exit 1; fi; printf '%s\\n' \"$out\" | grep -Eq -- \"$0\""
            "${expect}" $<TARGET_FILE:clearance> ${ARGN})
endfunction()
clearance_error_test(inspect_arm_missing_link "--arm 'x=no_such_link': robot 'mobile_manipulator' has no link 'no_such_link'"
  inspect ${PROJECT_SOURCE_DIR}/robots/mobile_manipulator.urdf --arm x=no_such_link)
clearance_error_test(inspect_arm_malformed "--arm 'left': expected NAME=ROOT_LINK"
  inspect ${PROJECT_SOURCE_DIR}/robots/mobile_manipulator.urdf --arm left)
# collision-matrix end to end: the dual-arm robot's SRDF from 10,000 samples,
# read back by inspect.
set(CLEARANCE_MATRIX_OUT ${CMAKE_CURRENT_BINARY_DIR}/collision_matrix_mobile_manipulator.srdf)
add_test(NAME collision_matrix_mobile_manipulator
  COMMAND sh -c "\"$0\" collision-matrix \"$1\" --samples 10000 --out \"$2\" --quiet && \"$0\" inspect \"$1\" --srdf \"$2\" --strict-srdf | grep -q 'link pairs checked by the monitor'"
          $<TARGET_FILE:clearance> ${PROJECT_SOURCE_DIR}/robots/mobile_manipulator.urdf ${CLEARANCE_MATRIX_OUT})

# `clearance simulate` end to end on the default scenario: exit status 0, the
# trajectory, the summary and the four plots written.
set(CLEARANCE_SIMULATE_OUT ${CMAKE_CURRENT_BINARY_DIR}/simulate_mobile_manipulator)
add_test(NAME simulate_mobile_manipulator
  COMMAND sh -c "rm -rf \"$1\" && \"$0\" simulate \"$2\" --out \"$1\" --quiet && for f in trajectory.csv summary.json path.png clearance.png potential.png velocity.png; do test -s \"$1/$f\" || { echo missing $f; exit 1; }; done && grep -q '\"reached_goal\": true' \"$1/summary.json\""
          $<TARGET_FILE:clearance> ${CLEARANCE_SIMULATE_OUT} ${PROJECT_SOURCE_DIR}/robots/scenarios/mobile_manipulator.yaml)

# `clearance check-fit` on the real Gen3 and Panda meshes: exit status 0 (no
# configuration where the monitor says a pair is apart while FCL finds the
# meshes overlapping), and robot-internal pairs were in fact compared.
function(clearance_check_fit_test name)
  add_test(NAME check_fit_${name}
    COMMAND sh -c "out=$(\"$@\") && printf '%s\\n' \"$out\" | grep -Eq -- 'checked by the monitor, [1-9][0-9]* compared'"
            check_fit_${name} $<TARGET_FILE:clearance> check-fit ${ARGN} --package-path ${CLEARANCE_PUBLISHED_ROBOTS} --quiet)
endfunction()
clearance_check_fit_test(gen3
  ${CLEARANCE_PUBLISHED_ROBOTS}/kortex_description/arms/gen3/7dof/urdf/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf
  --samples 200 --obstacles 1)
clearance_check_fit_test(panda ${CLEARANCE_PANDA}/urdf/panda.urdf --srdf ${CLEARANCE_PANDA}/srdf/panda.srdf --samples 200)

# The browser viewer: pages in headless Chromium, bad input.
add_subdirectory(viewer)
