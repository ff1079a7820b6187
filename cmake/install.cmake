# uavsim as an installed library: `cmake --install BUILD --prefix PREFIX` puts
#   PREFIX/include/uavsim/...          the public headers, with the generated uavsim/version.hpp
#   PREFIX/lib/libuavsim_{model,io,sim,nn}.so (SONAME .so.MAJOR.MINOR: the plugin ABI, docs/module.md)
#   PREFIX/bin/uavsim                  the command, with an RPATH to ../lib
#   PREFIX/lib/cmake/uavsim/           find_package(uavsim CONFIG [COMPONENTS model io sim nn]):
#                                      uavsim::model, uavsim::io, uavsim::sim, uavsim::nn
#   PREFIX/lib/pkgconfig/              uavsim-model.pc, uavsim-io.pc, uavsim-sim.pc, uavsim-nn.pc,
#                                      uavsim.pc (model, io and sim)
# Included from the top-level CMakeLists.txt after the targets are defined.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(UAVSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/uavsim)

# Consumers get the headers from the install tree and C++20 (the headers use <span>, <bit>, concepts).
target_include_directories(uavsim_model PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(uavsim_model PUBLIC cxx_std_20)
target_include_directories(uavsim_nn PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(uavsim_nn PUBLIC cxx_std_20)

foreach(component model io sim nn)
  set_target_properties(uavsim_${component} PROPERTIES
    EXPORT_NAME ${component}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    INSTALL_RPATH "$ORIGIN")
endforeach()

# The installed command finds its libraries next to it, wherever the prefix is moved.
file(RELATIVE_PATH UAVSIM_BIN_TO_LIB /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(uavsim PROPERTIES INSTALL_RPATH "$ORIGIN/${UAVSIM_BIN_TO_LIB}")

# One export set per component, so that find_package(uavsim COMPONENTS model) reads no SimGrid at all.
foreach(component model io sim nn)
  install(TARGETS uavsim_${component} EXPORT uavsim-${component}-targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT uavsim-${component}-targets NAMESPACE uavsim:: DESTINATION ${UAVSIM_CMAKE_DIR})
endforeach()
install(TARGETS uavsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(DIRECTORY include/uavsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${UAVSIM_GENERATED}/uavsim/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/uavsim)

configure_package_config_file(cmake/uavsimConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/uavsimConfig.cmake
  INSTALL_DESTINATION ${UAVSIM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uavsimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uavsimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/uavsimConfigVersion.cmake
  DESTINATION ${UAVSIM_CMAKE_DIR})

# pkg-config files, relocatable: the prefix is found from where the .pc file is.
file(RELATIVE_PATH UAVSIM_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" UAVSIM_PC_TO_PREFIX "${UAVSIM_PC_TO_PREFIX}")
foreach(pc uavsim-model uavsim-io uavsim-sim uavsim-nn uavsim)
  configure_file(cmake/${pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/pkgconfig/${pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pkgconfig/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()

# The ddqn model shipped with uavsim ([ddqn] model = shipped), with its training curve.
if(EXISTS ${PROJECT_SOURCE_DIR}/models/ddqn.json)
  install(FILES ${PROJECT_SOURCE_DIR}/models/ddqn.json DESTINATION ${CMAKE_INSTALL_DATADIR}/uavsim/models)
endif()
