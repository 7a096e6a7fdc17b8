# Installation layout, the CMake package (find_package(clearance)) and the
# pkg-config file. Included from the top-level CMakeLists.txt after every
# target exists; the libraries and headers are installed by lib/ and
# adapters/, the program and its plotting scripts by tools/.
include(CMakePackageConfigHelpers)

set(CLEARANCE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/clearance)
set(CLEARANCE_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/clearance)
set(CLEARANCE_INSTALL_ROBOTSDIR ${CLEARANCE_INSTALL_DATADIR}/robots)

# Robot descriptions, scenarios and their READMEs, as laid out in the source
# tree (scenarios name their URDF relative to themselves).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots/ DESTINATION ${CLEARANCE_INSTALL_ROBOTSDIR})

# clearance::core, ::urdf, ::monitor, ::motion, ::simulation, ::fcl, ::ccd.
install(EXPORT clearanceTargets
  NAMESPACE clearance::
  FILE clearanceTargets.cmake
  DESTINATION ${CLEARANCE_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/clearanceConfig.cmake.in
  ${PROJECT_BINARY_DIR}/clearanceConfig.cmake
  INSTALL_DESTINATION ${CLEARANCE_INSTALL_CMAKEDIR}
  PATH_VARS CLEARANCE_INSTALL_DATADIR CLEARANCE_INSTALL_ROBOTSDIR CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/clearanceConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/clearanceConfig.cmake ${PROJECT_BINARY_DIR}/clearanceConfigVersion.cmake
  DESTINATION ${CLEARANCE_INSTALL_CMAKEDIR})

# clearance.pc. The prefix is found from the .pc file's own folder, so the
# file stays right under `cmake --install --prefix DIR` and after moving.
set(CLEARANCE_PC_FLAGS ${CLEARANCE_CODEGEN_OPTIONS})
foreach(definition IN LISTS CLEARANCE_CODEGEN_DEFINITIONS)
  list(APPEND CLEARANCE_PC_FLAGS -D${definition})
endforeach()
list(PREPEND CLEARANCE_PC_FLAGS "")  # a leading space when there are flags
list(JOIN CLEARANCE_PC_FLAGS " " CLEARANCE_PC_CFLAGS)
file(RELATIVE_PATH CLEARANCE_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" CLEARANCE_PC_TO_PREFIX "${CLEARANCE_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/clearance.pc.in ${PROJECT_BINARY_DIR}/clearance.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/clearance.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
