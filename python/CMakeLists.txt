# Python bindings: `import clearance` (pybind11 + NumPy).
#
# The extension _clearance and the package's __init__.py land in
# <build>/python/clearance, so that
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import clearance"
# works from the build tree. The tests (python/tests, pytest) run from CTest
# as `python_tests`.

# Debian's interpreter has numpy and pytest; the pyenv python3 first in PATH
# does not, so it is the default unless the caller sets Python3_EXECUTABLE.
if(EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the bindings and their tests")
endif()
find_package(Python3 COMPONENTS Interpreter Development REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# The extension is a shared object: every static library it links must be
# position-independent. lib/ sets this on its own targets; the adapter and the
# reference do not, so it is set here for them.
set_target_properties(clearance_fcl clearance_reference PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(CLEARANCE_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/clearance)

# NO_EXTRAS: no -flto (the libraries are not built with it, and GCC's LTO
# link warns about serial compilation) and no stripping.
pybind11_add_module(_clearance NO_EXTRAS
  src/module.cpp
  src/shapes.cpp
  src/batch.cpp
  src/robot.cpp
  src/monitor.cpp
  src/motion.cpp
  src/checks.cpp
  src/view.cpp
)
target_link_libraries(_clearance PRIVATE
  clearance::core clearance::urdf clearance::monitor clearance::motion clearance::simulation
  clearance::fcl clearance::reference clearance::viewer)
set_target_properties(_clearance PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CLEARANCE_PYTHON_PACKAGE_DIR}
  # Multi-config generators: the same folder for every configuration.
  LIBRARY_OUTPUT_DIRECTORY_DEBUG ${CLEARANCE_PYTHON_PACKAGE_DIR}
  LIBRARY_OUTPUT_DIRECTORY_RELEASE ${CLEARANCE_PYTHON_PACKAGE_DIR})

# The pure-Python part of the package, copied next to the extension.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/clearance/__init__.py ${CLEARANCE_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

# Installed: the package in <prefix>/CLEARANCE_PYTHON_INSTALL_DIR/clearance, so that
#   PYTHONPATH=<prefix>/lib/python3/dist-packages python3 -c "import clearance"
# works (Debian's layout; scripts/consumer.sh checks it from the installed prefix).
set(CLEARANCE_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the Python package, relative to the prefix (or absolute)")
install(TARGETS _clearance LIBRARY DESTINATION ${CLEARANCE_PYTHON_INSTALL_DIR}/clearance)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/clearance/__init__.py DESTINATION ${CLEARANCE_PYTHON_INSTALL_DIR}/clearance)

if(CLEARANCE_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};CLEARANCE_PROJECT_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300)
endif()
