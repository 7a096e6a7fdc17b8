file(GLOB CLEARANCE_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(clearance ${CLEARANCE_TOOL_SOURCES})
# check-fit reads the URDF's visual meshes with urdfdom (lib/robot.cmake makes its targets global).
target_link_libraries(clearance PRIVATE clearance::validation clearance::urdf clearance::simulation CLI11::CLI11
  urdfdom::urdfdom_model clearance::viewer)
# Where `clearance bench` finds its plotting script when run from the build tree.
target_compile_definitions(clearance PRIVATE CLEARANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Installed: the program in bin/ and its plotting scripts in
# share/clearance/tools, where data_paths.cpp looks first (relative to the
# program's own folder, so the installed tree can move).
install(TARGETS clearance RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB CLEARANCE_TOOL_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.py)
install(FILES ${CLEARANCE_TOOL_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/clearance/tools)
file(RELATIVE_PATH CLEARANCE_TOOLS_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/clearance/tools)
target_compile_definitions(clearance PRIVATE CLEARANCE_TOOLS_FROM_BIN="${CLEARANCE_TOOLS_FROM_BIN}")
