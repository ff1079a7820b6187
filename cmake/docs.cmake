# The API reference: Doxygen over include/uavsim (Doxyfile at the top of the source tree). The target
# `doc` writes build/doxygen/html; the test `doxygen` (tests/module) runs the same command and fails on
# any warning, an undocumented public member included.

find_program(UAVSIM_DOXYGEN doxygen DOC "Doxygen, for the API reference (Debian: doxygen)")
set(UAVSIM_DOXYGEN_COMMAND
  ${CMAKE_COMMAND} -E env
    UAVSIM_VERSION=${PROJECT_VERSION}
    UAVSIM_DOXYGEN_OUTPUT=${CMAKE_CURRENT_BINARY_DIR}/doxygen
    UAVSIM_GENERATED=${UAVSIM_GENERATED}
  ${UAVSIM_DOXYGEN} ${CMAKE_CURRENT_SOURCE_DIR}/Doxyfile)
if(UAVSIM_DOXYGEN)
  add_custom_target(doc COMMAND ${UAVSIM_DOXYGEN_COMMAND} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Doxygen: build/doxygen/html" VERBATIM)
endif()
