# FCL mirror of our shapes, and of real meshes (fcl_mesh.h takes a TriangleMesh
# from clearance::urdf).
add_library(clearance_fcl fcl/fcl_adapter.cpp fcl/fcl_mesh.cpp)
add_library(clearance::fcl ALIAS clearance_fcl)
target_include_directories(clearance_fcl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/fcl/include>)
target_link_libraries(clearance_fcl PUBLIC clearance::core clearance::urdf fcl)

# libccd support-function mirror of our shapes.
add_library(clearance_ccd ccd/ccd_adapter.cpp)
add_library(clearance::ccd ALIAS clearance_ccd)
target_include_directories(clearance_ccd PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/ccd/include>)
target_link_libraries(clearance_ccd PUBLIC clearance::core ccd)
