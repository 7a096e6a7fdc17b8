# Exact reference, written independently of lib/ (long double, brute force).
file(GLOB CLEARANCE_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
add_library(clearance_reference ${CLEARANCE_REFERENCE_SOURCES})
add_library(clearance::reference ALIAS clearance_reference)
target_include_directories(clearance_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(clearance_reference PUBLIC clearance::core)

# Generators, the child-process pool (FCL, libccd, Bullet) and the validation runner.
file(GLOB CLEARANCE_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(clearance_validation ${CLEARANCE_VALIDATION_SOURCES})
add_library(clearance::validation ALIAS clearance_validation)
target_include_directories(clearance_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(clearance_validation PUBLIC clearance::reference clearance::fcl clearance::ccd clearance::bullet
  nlohmann_json::nlohmann_json)
