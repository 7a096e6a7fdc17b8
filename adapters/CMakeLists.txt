# FCL mirror of our shapes, of real meshes (fcl_mesh.h takes a TriangleMesh
# from clearance::urdf), and of a whole monitor scene (fcl_monitor.h).
add_library(clearance_fcl fcl/fcl_adapter.cpp fcl/fcl_mesh.cpp fcl/fcl_monitor.cpp)
add_library(clearance::fcl ALIAS clearance_fcl)
target_include_directories(clearance_fcl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/fcl/include>)
target_link_libraries(clearance_fcl PUBLIC clearance::core clearance::urdf clearance::monitor fcl)

# libccd support-function mirror of our shapes.
add_library(clearance_ccd ccd/ccd_adapter.cpp)
add_library(clearance::ccd ALIAS clearance_ccd)
target_include_directories(clearance_ccd PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/ccd/include>)
target_link_libraries(clearance_ccd PUBLIC clearance::core ccd)
