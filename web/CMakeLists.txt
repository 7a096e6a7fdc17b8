# The browser viewer: clearance::viewer writes self-contained HTML pages
# (scene_page.h) whose script is web/src bundled with three.js by esbuild at
# build time (build.mjs, from the node_modules `npm ci` installs:
# scripts/install-deps.sh) and compiled into the library.
#
# CLEARANCE_VIEWER: AUTO builds the bundle when Node and web/node_modules are
# there and otherwise builds the library without it (its pages then refuse,
# saying why); ON requires them (CI); OFF never bundles.
set(CLEARANCE_VIEWER AUTO CACHE STRING "Bundle the browser viewer's script (AUTO, ON, OFF)")
set_property(CACHE CLEARANCE_VIEWER PROPERTY STRINGS AUTO ON OFF)

find_program(CLEARANCE_NODE_EXECUTABLE NAMES node nodejs)
set(CLEARANCE_WEB_MODULES ${CMAKE_CURRENT_SOURCE_DIR}/node_modules)
set(CLEARANCE_VIEWER_BUNDLED OFF)
if(NOT CLEARANCE_VIEWER STREQUAL "OFF")
  if(CLEARANCE_NODE_EXECUTABLE AND EXISTS ${CLEARANCE_WEB_MODULES}/esbuild AND EXISTS ${CLEARANCE_WEB_MODULES}/three)
    set(CLEARANCE_VIEWER_BUNDLED ON)
  elseif(CLEARANCE_VIEWER STREQUAL "ON")
    message(FATAL_ERROR "CLEARANCE_VIEWER=ON needs node and web/node_modules (scripts/install-deps.sh runs npm ci)")
  else()
    message(WARNING "The browser viewer is built without its script: node or web/node_modules is missing "
                    "(scripts/install-deps.sh installs them); `clearance view` will refuse")
  endif()
endif()
set(CLEARANCE_VIEWER_BUNDLED ${CLEARANCE_VIEWER_BUNDLED} PARENT_SCOPE)
set(CLEARANCE_NODE_EXECUTABLE ${CLEARANCE_NODE_EXECUTABLE} PARENT_SCOPE)

if(CLEARANCE_VIEWER_BUNDLED)
  set(CLEARANCE_BUNDLE_DIR ${CMAKE_CURRENT_BINARY_DIR}/bundle)
  file(GLOB CLEARANCE_WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
  add_custom_command(
    OUTPUT ${CLEARANCE_BUNDLE_DIR}/viewer_bundle.cpp ${CLEARANCE_BUNDLE_DIR}/viewer_bundle.js
    COMMAND ${CLEARANCE_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${CLEARANCE_BUNDLE_DIR}
    DEPENDS ${CLEARANCE_WEB_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Bundling the viewer's script (esbuild, three.js)"
    VERBATIM)
  set(CLEARANCE_BUNDLE_SOURCE ${CLEARANCE_BUNDLE_DIR}/viewer_bundle.cpp)
else()
  set(CLEARANCE_BUNDLE_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/viewer_bundle_missing.cpp)
endif()

add_library(clearance_viewer STATIC cpp/scene_page.cpp ${CLEARANCE_BUNDLE_SOURCE})
add_library(clearance::viewer ALIAS clearance_viewer)
target_include_directories(clearance_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
# The Python extension links it too.
set_target_properties(clearance_viewer PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(clearance_viewer
  PUBLIC clearance::monitor clearance::simulation nlohmann_json::nlohmann_json
  PRIVATE clearance::urdf urdfdom::urdfdom_model)
