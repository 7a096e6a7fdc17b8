# `docs` target: the API reference (Doxygen HTML) of the public headers into
# <build>/docs/html. Defined only when Doxygen is found; it runs every time it
# is built, and any Doxygen warning fails it (WARN_AS_ERROR in docs/Doxyfile.in).
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(CLEARANCE_DOCS_HEADER_DIRS
    ${PROJECT_SOURCE_DIR}/lib/include
    ${PROJECT_BINARY_DIR}/lib/include  # the generated clearance/version.h
    ${PROJECT_SOURCE_DIR}/adapters/fcl/include
    ${PROJECT_SOURCE_DIR}/adapters/ccd/include)
  list(JOIN CLEARANCE_DOCS_HEADER_DIRS " " CLEARANCE_DOCS_INPUT)
  set(CLEARANCE_DOCS_OUTPUT ${PROJECT_BINARY_DIR}/docs)
  configure_file(${PROJECT_SOURCE_DIR}/docs/Doxyfile.in ${CLEARANCE_DOCS_OUTPUT}/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${CLEARANCE_DOCS_OUTPUT}/html
    COMMAND Doxygen::doxygen ${CLEARANCE_DOCS_OUTPUT}/Doxyfile
    COMMAND ${CMAKE_COMMAND} -E echo "API reference: ${CLEARANCE_DOCS_OUTPUT}/html/index.html"
    WORKING_DIRECTORY ${CLEARANCE_DOCS_OUTPUT}
    COMMENT "Doxygen: public headers"
    VERBATIM)
endif()
