# clearance::perception: point-cloud obstacle sets (PointCloud and its
# bounding-volume tree), ray casts, simulated depth sensors and the self
# filter. Kept out of clearance::core; depends on it only.
add_library(clearance_perception
  ${CMAKE_CURRENT_LIST_DIR}/src/perception/point_cloud.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/perception/ray_cast.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/perception/depth_sensor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/perception/self_filter.cpp
)
add_library(clearance::perception ALIAS clearance_perception)
target_include_directories(clearance_perception
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_LIST_DIR}/src)
target_link_libraries(clearance_perception PUBLIC clearance::core)
set_target_properties(clearance_perception PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME perception)
