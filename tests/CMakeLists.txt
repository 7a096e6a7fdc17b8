include(GoogleTest)
# One executable per <unit>_test.cpp, in folders mirroring lib/, adapters/ and validation/.
file(GLOB CLEARANCE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cpp)
foreach(source ${CLEARANCE_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE clearance::validation GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

# Robot tests: clearance::urdf, KDL as the forward-kinematics oracle, and the
# shared robot descriptions as data.
foreach(robot_test kinematics_test urdf_loader_test)
  if(TARGET ${robot_test})
    target_link_libraries(${robot_test} PRIVATE clearance::urdf urdfdom::urdfdom_model orocos-kdl)
    target_compile_definitions(${robot_test} PRIVATE CLEARANCE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  endif()
endforeach()
