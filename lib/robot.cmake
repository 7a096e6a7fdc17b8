# clearance::urdf: robot model, kinematics and URDF loading. Kept out of
# clearance::core so that the core depends on Eigen only.
find_package(urdfdom REQUIRED CONFIG)
find_package(assimp REQUIRED CONFIG)
find_package(tinyxml2 REQUIRED CONFIG)

add_library(clearance_robot
  ${CMAKE_CURRENT_LIST_DIR}/src/robot/robot_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/robot/convex_hull.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/robot/robot_state.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/robot/kinematics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/robot/mesh_fit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/robot/mesh_loader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/robot/urdf_loader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/robot/srdf.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/robot/collision_matrix.cpp
)
add_library(clearance::urdf ALIAS clearance_robot)
target_include_directories(clearance_robot
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_LIST_DIR}/src)
# urdfdom, assimp and tinyxml2 stay private: no public header includes them.
target_link_libraries(clearance_robot
  PUBLIC clearance::core
  PRIVATE urdfdom::urdfdom_model assimp::assimp tinyxml2::tinyxml2)
# Exported as clearance::urdf, the name of the in-tree alias. Being static,
# its private dependencies appear in the export as $<LINK_ONLY:...>, so the
# package config finds urdfdom, assimp and tinyxml2 for consumers.
set_target_properties(clearance_robot PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME urdf)
# The robot tests parse URDFs with urdfdom directly (to build their KDL
# oracle), so its imported targets must be visible outside lib/.
set_target_properties(urdfdom::urdfdom_model urdfdom_headers::urdfdom_headers console_bridge::console_bridge
  PROPERTIES IMPORTED_GLOBAL TRUE)
