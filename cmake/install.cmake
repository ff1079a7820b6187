# uavsim as an installed library: `cmake --install BUILD --prefix PREFIX` puts
#   PREFIX/include/uavsim/...          the public headers, with the generated uavsim/version.hpp
#   PREFIX/lib/libuavsim_<layer>.so    one per layer folder (UAVSIM_COMPONENTS; SONAME .so.MAJOR.MINOR: the
#                                      plugin ABI, docs/module.md)
#   PREFIX/bin/uavsim                  the command, with an RPATH to ../lib
#   PREFIX/lib/cmake/uavsim/           find_package(uavsim CONFIG [COMPONENTS <layer> ...]): uavsim::<layer>
#                                      (with the layers below it), and uavsim::uavsim (all) without COMPONENTS
#   PREFIX/lib/pkgconfig/              uavsim-<layer>.pc, and uavsim.pc (all)
# Included from the top-level CMakeLists.txt after the targets are defined.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(UAVSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/uavsim)

# The installed layers, from the bottom (docs/module.md's layers without the command's own study and cli).
set(UAVSIM_COMPONENTS common model nn learn plan policy run train scenario persistence output sim)

# Consumers get the headers from the install tree and C++20 (the headers use <span>, <bit>, concepts), through
# the bottom layer, which every other links.
target_include_directories(uavsim_common PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(uavsim_common PUBLIC cxx_std_20)

# uavsim::uavsim: every layer, for a program that wants all of uavsim (and for those that linked the old
# uavsim::io or a uavsim::model that held the policies and the episode loop: docs/module.md, "Renames").
add_library(uavsim_all INTERFACE)
foreach(component ${UAVSIM_COMPONENTS})
  target_link_libraries(uavsim_all INTERFACE uavsim_${component})
endforeach()
set_target_properties(uavsim_all PROPERTIES EXPORT_NAME uavsim)

# Each component's uavsim layers (what it links directly) and other packages, for the package's
# configuration file and the pkg-config files.
set(UAVSIM_COMPONENT_REQUIRES "")
foreach(component ${UAVSIM_COMPONENTS})
  set_target_properties(uavsim_${component} PROPERTIES
    EXPORT_NAME ${component}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    INSTALL_RPATH "$ORIGIN")
  get_target_property(links uavsim_${component} INTERFACE_LINK_LIBRARIES)
  set(layers "")
  set(pc_requires "")
  foreach(link ${links})
    if(link MATCHES "^uavsim_(.+)$" AND NOT link STREQUAL "uavsim_warnings")
      list(APPEND layers ${CMAKE_MATCH_1})
      list(APPEND pc_requires "uavsim-${CMAKE_MATCH_1} = ${PROJECT_VERSION}")
    elseif(link STREQUAL "Eigen3::Eigen")
      list(APPEND pc_requires "eigen3 >= 3.4")
    elseif(link STREQUAL "PkgConfig::SimGrid")
      list(APPEND pc_requires "simgrid >= 3.32")
    endif()
  endforeach()
  string(APPEND UAVSIM_COMPONENT_REQUIRES "set(_uavsim_requires_${component} ${layers})\n")
  list(JOIN pc_requires ", " UAVSIM_PC_REQUIRES_${component})
endforeach()

# The installed command finds its libraries next to it, wherever the prefix is moved.
file(RELATIVE_PATH UAVSIM_BIN_TO_LIB /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(uavsim PROPERTIES INSTALL_RPATH "$ORIGIN/${UAVSIM_BIN_TO_LIB}")

# One export set per component, so that find_package(uavsim COMPONENTS model) reads no SimGrid at all.
foreach(component ${UAVSIM_COMPONENTS})
  install(TARGETS uavsim_${component} EXPORT uavsim-${component}-targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT uavsim-${component}-targets NAMESPACE uavsim:: DESTINATION ${UAVSIM_CMAKE_DIR})
endforeach()
install(TARGETS uavsim_all EXPORT uavsim-all-targets)
install(EXPORT uavsim-all-targets NAMESPACE uavsim:: DESTINATION ${UAVSIM_CMAKE_DIR})
install(TARGETS uavsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(DIRECTORY include/uavsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${UAVSIM_GENERATED}/uavsim/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/uavsim)

configure_package_config_file(cmake/uavsimConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/uavsimConfig.cmake
  INSTALL_DESTINATION ${UAVSIM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uavsimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uavsimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/uavsimConfigVersion.cmake
  DESTINATION ${UAVSIM_CMAKE_DIR})

# pkg-config files, relocatable: the prefix is found from where the .pc file is. One per layer from one
# template (its Requires: the layers it links, Eigen or SimGrid where its headers include them), and uavsim.pc
# for all of them.
file(RELATIVE_PATH UAVSIM_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" UAVSIM_PC_TO_PREFIX "${UAVSIM_PC_TO_PREFIX}")
set(UAVSIM_PC_DESCRIPTION_common "errors, text, the random generator, the stop request, atomic files")
set(UAVSIM_PC_DESCRIPTION_model "the engine-free model: geometry, energy, radio, revenue, the decision problem (no SimGrid)")
set(UAVSIM_PC_DESCRIPTION_nn "the set Q-network and Adam (no SimGrid, no model)")
set(UAVSIM_PC_DESCRIPTION_learn "the Double DQN update on the set Q-network")
set(UAVSIM_PC_DESCRIPTION_plan "the tour planner (ils)")
set(UAVSIM_PC_DESCRIPTION_policy "the policies, their registry and the plugin loader")
set(UAVSIM_PC_DESCRIPTION_run "the episode loop, training, evaluation, the rounds mode")
set(UAVSIM_PC_DESCRIPTION_train "the offline trainer of ddqn")
set(UAVSIM_PC_DESCRIPTION_scenario "the scenario, its reader and the uavsim command line's")
set(UAVSIM_PC_DESCRIPTION_persistence "the policy file: learned tables saved and loaded")
set(UAVSIM_PC_DESCRIPTION_output "the output writers")
set(UAVSIM_PC_DESCRIPTION_sim "the SimGrid layer: platform, sensor-node and UAV actors, the simulation")
foreach(component ${UAVSIM_COMPONENTS})
  set(UAVSIM_PC_NAME uavsim-${component})
  set(UAVSIM_PC_LIB uavsim_${component})
  set(UAVSIM_PC_DESCRIPTION "${UAVSIM_PC_DESCRIPTION_${component}}")
  set(UAVSIM_PC_REQUIRES "${UAVSIM_PC_REQUIRES_${component}}")
  configure_file(cmake/uavsim-layer.pc.in ${CMAKE_CURRENT_BINARY_DIR}/pkgconfig/uavsim-${component}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pkgconfig/uavsim-${component}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
set(pc_requires "")
foreach(component ${UAVSIM_COMPONENTS})
  list(APPEND pc_requires "uavsim-${component} = ${PROJECT_VERSION}")
endforeach()
list(JOIN pc_requires ", " UAVSIM_PC_REQUIRES_ALL)
configure_file(cmake/uavsim.pc.in ${CMAKE_CURRENT_BINARY_DIR}/pkgconfig/uavsim.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pkgconfig/uavsim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The ddqn model shipped with uavsim ([ddqn] model = shipped), with its training curve.
if(EXISTS ${PROJECT_SOURCE_DIR}/models/ddqn.json)
  install(FILES ${PROJECT_SOURCE_DIR}/models/ddqn.json DESTINATION ${CMAKE_INSTALL_DATADIR}/uavsim/models)
endif()
