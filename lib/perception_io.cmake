# clearance::perception_io: point clouds (PCD, PLY) and OctoMaps (.bt, .ot)
# read from files. Kept out of clearance::core so that the core depends on
# Eigen only.
find_package(octomap REQUIRED CONFIG)

add_library(clearance_perception_io
  ${CMAKE_CURRENT_LIST_DIR}/src/perception_io/file_reading.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/perception_io/point_cloud_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/perception_io/octomap_file.cpp
)
add_library(clearance::perception_io ALIAS clearance_perception_io)
target_include_directories(clearance_perception_io
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_LIST_DIR}/src)
# liboctomap stays private: only octomap_tree.h includes it, and a consumer
# that includes octomap_tree.h holds an octomap::OcTree and so links it.
target_link_libraries(clearance_perception_io
  PUBLIC clearance::core
  PRIVATE octomap)
set_target_properties(clearance_perception_io PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME perception_io)
