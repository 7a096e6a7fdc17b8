# clearance/version.h, generated from project(VERSION) into the build tree.
set(CLEARANCE_GENERATED_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/include/clearance/version.h.in
  ${CLEARANCE_GENERATED_INCLUDE_DIR}/clearance/version.h @ONLY)

add_library(clearance_core
  src/geometry/shapes.cpp
  src/geometry/aabb.cpp
  src/geometry/bounding_sphere.cpp
  src/kernels/sphere_sphere.cpp
  src/kernels/sphere_capsule.cpp
  src/kernels/sphere_box.cpp
  src/kernels/sphere_halfspace.cpp
  src/kernels/capsule_capsule.cpp
  src/kernels/capsule_box.cpp
  src/kernels/capsule_halfspace.cpp
  src/kernels/box_box.cpp
  src/kernels/box_halfspace.cpp
  src/kernels/signed_distance.cpp
  src/kernels/batch.cpp
)
add_library(clearance::core ALIAS clearance_core)
# The kernels never read errno, and every square root they take is of a sum
# of squares (never negative): without errno, sqrt is one instruction and no
# call that blocks the scheduling around it. No value changes, nor the ABI.
set_source_files_properties(src/kernels/sphere_sphere.cpp src/kernels/sphere_capsule.cpp src/kernels/sphere_box.cpp
  src/kernels/capsule_capsule.cpp src/kernels/capsule_box.cpp src/kernels/box_box.cpp
  PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_include_directories(clearance_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CLEARANCE_GENERATED_INCLUDE_DIR}>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Highway is used through its headers only (batch.cpp; no libhwy.so).
target_link_libraries(clearance_core PUBLIC Eigen3::Eigen)
# Code generation chosen in the top-level CMakeLists.txt (CLEARANCE_AVX2),
# carried to everything that links the core, here and after installation.
target_compile_options(clearance_core INTERFACE ${CLEARANCE_CODEGEN_OPTIONS})
target_compile_definitions(clearance_core INTERFACE ${CLEARANCE_CODEGEN_DEFINITIONS})
set_target_properties(clearance_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)
include(${CMAKE_CURRENT_SOURCE_DIR}/robot.cmake)

# clearance::perception (point-cloud obstacle sets, sensors) and
# clearance::perception_io (PCD, PLY and OctoMap files).
include(${CMAKE_CURRENT_SOURCE_DIR}/perception.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/perception_io.cmake)

# clearance::monitor: the robot among obstacles (primitives, point clouds,
# shape sets), on clearance::urdf's model.
add_library(clearance_monitor src/monitor/aabb_tree.cpp src/monitor/shape_set.cpp src/monitor/monitor.cpp src/monitor/gradient.cpp)
add_library(clearance::monitor ALIAS clearance_monitor)
target_include_directories(clearance_monitor PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clearance_monitor PUBLIC clearance::urdf clearance::perception)
set_target_properties(clearance_monitor PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME monitor)

# clearance::motion: movement generation (DMPs, obstacle term) and
# controllers for arms and base, on the monitor's answers.
file(GLOB CLEARANCE_MOTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/motion/*.cpp)
add_library(clearance_motion ${CLEARANCE_MOTION_SOURCES})
add_library(clearance::motion ALIAS clearance_motion)
target_include_directories(clearance_motion PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clearance_motion PUBLIC clearance::monitor)
set_target_properties(clearance_motion PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME motion)

# clearance::simulation: scenario files (yaml-cpp) and the fixed-step
# simulator of arms, base and obstacles around the monitor.
find_package(yaml-cpp REQUIRED CONFIG)
file(GLOB CLEARANCE_SIMULATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/simulation/*.cpp)
add_library(clearance_simulation ${CLEARANCE_SIMULATION_SOURCES})
add_library(clearance::simulation ALIAS clearance_simulation)
target_include_directories(clearance_simulation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clearance_simulation PUBLIC clearance::motion PRIVATE yaml-cpp clearance::perception_io)
set_target_properties(clearance_simulation PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME simulation)

# Installed: the libraries (exported as clearance::<EXPORT_NAME>, see
# cmake/packaging.cmake), the public headers and the generated version.h.
install(TARGETS clearance_core clearance_robot clearance_perception clearance_perception_io clearance_monitor
  clearance_motion clearance_simulation
  EXPORT clearanceTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ ${CLEARANCE_GENERATED_INCLUDE_DIR}/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
