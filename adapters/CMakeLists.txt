# FCL mirror of our shapes, of real meshes (fcl_mesh.h takes a TriangleMesh
# from clearance::urdf), and of a whole monitor scene (fcl_monitor.h).
add_library(clearance_fcl fcl/fcl_adapter.cpp fcl/fcl_mesh.cpp fcl/fcl_monitor.cpp)
add_library(clearance::fcl ALIAS clearance_fcl)
target_include_directories(clearance_fcl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/fcl/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clearance_fcl PUBLIC clearance::core clearance::urdf clearance::monitor fcl)
set_target_properties(clearance_fcl PROPERTIES EXPORT_NAME fcl)

# libccd support-function mirror of our shapes.
add_library(clearance_ccd ccd/ccd_adapter.cpp)
add_library(clearance::ccd ALIAS clearance_ccd)
target_include_directories(clearance_ccd PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/ccd/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(clearance_ccd PUBLIC clearance::core ccd)
set_target_properties(clearance_ccd PROPERTIES EXPORT_NAME ccd)

# Installed and exported as clearance::fcl and clearance::ccd (cmake/packaging.cmake).
install(TARGETS clearance_fcl clearance_ccd
  EXPORT clearanceTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/fcl/include/ ${CMAKE_CURRENT_SOURCE_DIR}/ccd/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
