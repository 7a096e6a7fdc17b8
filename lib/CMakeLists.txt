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
)
add_library(clearance::core ALIAS clearance_core)
target_include_directories(clearance_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(clearance_core PUBLIC Eigen3::Eigen)
set_target_properties(clearance_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
include(${CMAKE_CURRENT_SOURCE_DIR}/robot.cmake)

# clearance::monitor: the robot among obstacles, on clearance::urdf's model.
add_library(clearance_monitor src/monitor/aabb_tree.cpp src/monitor/monitor.cpp)
add_library(clearance::monitor ALIAS clearance_monitor)
target_include_directories(clearance_monitor PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clearance_monitor PUBLIC clearance::urdf)
set_target_properties(clearance_monitor PROPERTIES POSITION_INDEPENDENT_CODE ON)

# clearance::motion: movement generation (DMPs, obstacle term) and
# controllers for arms and base, on the monitor's answers.
file(GLOB CLEARANCE_MOTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/motion/*.cpp)
add_library(clearance_motion ${CLEARANCE_MOTION_SOURCES})
add_library(clearance::motion ALIAS clearance_motion)
target_include_directories(clearance_motion PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clearance_motion PUBLIC clearance::monitor)
set_target_properties(clearance_motion PROPERTIES POSITION_INDEPENDENT_CODE ON)

# clearance::simulation: scenario files (yaml-cpp) and the fixed-step
# simulator of arms, base and obstacles around the monitor.
find_package(yaml-cpp REQUIRED CONFIG)
file(GLOB CLEARANCE_SIMULATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/simulation/*.cpp)
add_library(clearance_simulation ${CLEARANCE_SIMULATION_SOURCES})
add_library(clearance::simulation ALIAS clearance_simulation)
target_include_directories(clearance_simulation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(clearance_simulation PUBLIC clearance::motion PRIVATE yaml-cpp)
set_target_properties(clearance_simulation PROPERTIES POSITION_INDEPENDENT_CODE ON)
