file(GLOB CLEARANCE_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(clearance ${CLEARANCE_TOOL_SOURCES})
target_link_libraries(clearance PRIVATE clearance::validation clearance::urdf clearance::simulation CLI11::CLI11)
# Where `clearance bench` finds its plotting script when run from the build tree.
target_compile_definitions(clearance PRIVATE CLEARANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
