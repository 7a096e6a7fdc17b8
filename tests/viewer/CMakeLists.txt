# The browser viewer (web/): its pages opened in headless Chromium, and its
# bad input on the command line.

# Bad input, no browser needed: exit status non-zero and the message.
set(CLEARANCE_VIEWER_WORK ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME view_run_without_trajectory
  COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && if out=$(\"$0\" view \"$1\" --out \"$1/scene.html\" 2>&1); then echo unexpected success; exit 1; fi; printf '%s\\n' \"$out\"; printf '%s\\n' \"$out\" | grep -q 'no trajectory.csv' && test ! -e \"$1/scene.html\""
          $<TARGET_FILE:clearance> ${CLEARANCE_VIEWER_WORK}/empty_run)
add_test(NAME view_run_with_garbled_trajectory
  COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && printf '{\"file\": \"x.yaml\"}' > \"$1/summary.json\" && printf 't,base_x\\n0,1\\n0.1,oops\\n' > \"$1/trajectory.csv\" && if out=$(\"$0\" view \"$1\" --scenario \"$2\" --out \"$1/scene.html\" 2>&1); then echo unexpected success; exit 1; fi; printf '%s\\n' \"$out\"; printf '%s\\n' \"$out\" | grep -q \"trajectory.csv:3: 'oops' is not a number\""
          $<TARGET_FILE:clearance> ${CLEARANCE_VIEWER_WORK}/garbled_run ${PROJECT_SOURCE_DIR}/robots/scenarios/single_arm_obstacles.yaml)
clearance_error_test(view_q_wrong_size "q: 2 values for robot 'mobile_manipulator' with 25 movable joints"
  view ${PROJECT_SOURCE_DIR}/robots/mobile_manipulator.urdf --q "0.1 0.2" --out ${CLEARANCE_VIEWER_WORK}/never.html)
clearance_error_test(view_q_not_a_number "--q: 'x' is not a finite number"
  view ${PROJECT_SOURCE_DIR}/robots/mobile_manipulator.urdf --q "0.1,x" --out ${CLEARANCE_VIEWER_WORK}/never.html)

# The pages in a real browser (tests/viewer/browser_test.mjs says what is checked).
find_program(CLEARANCE_CHROMIUM NAMES chromium chromium-browser)
if(CLEARANCE_VIEWER_BUNDLED AND CLEARANCE_CHROMIUM AND EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules/playwright-core)
  add_test(NAME viewer_browser
    COMMAND ${CLEARANCE_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs $<TARGET_FILE:clearance>
            ${PROJECT_SOURCE_DIR} ${CLEARANCE_VIEWER_WORK}/browser)
  set_tests_properties(viewer_browser PROPERTIES TIMEOUT 300 ENVIRONMENT "CHROMIUM=${CLEARANCE_CHROMIUM}")
elseif(CLEARANCE_VIEWER STREQUAL "ON")
  message(FATAL_ERROR "CLEARANCE_VIEWER=ON: the browser test needs chromium and web/node_modules/playwright-core "
                      "(scripts/install-deps.sh installs both)")
else()
  message(STATUS "viewer_browser test skipped: needs the viewer bundle, chromium and web/node_modules/playwright-core")
endif()
