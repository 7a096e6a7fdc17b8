# FCL mirror of our shapes, of real meshes (fcl_mesh.h takes a TriangleMesh
# from clearance::urdf), of a whole monitor scene (fcl_monitor.h) and of an
# OctoMap (fcl_octree.h; libfcl links liboctomap).
add_library(clearance_fcl fcl/fcl_adapter.cpp fcl/fcl_mesh.cpp fcl/fcl_monitor.cpp fcl/fcl_octree.cpp)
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

# Bullet 3 mirror of our shapes (GJK/EPA), a second peer for the validation
# and kernel_bench. Debian's double-precision build: its flags
# (BT_USE_DOUBLE_PRECISION) come from pkg-config and stay PRIVATE, as Bullet
# headers stay out of bullet_adapter.h; not installed (a test peer only).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
add_library(clearance_bullet bullet/bullet_adapter.cpp)
add_library(clearance::bullet ALIAS clearance_bullet)
target_include_directories(clearance_bullet PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/bullet/include>)
target_link_libraries(clearance_bullet PUBLIC clearance::core PRIVATE PkgConfig::BULLET)
