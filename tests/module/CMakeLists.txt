# uavsim as a module: the UAV actor, plugins, the API reference, and the installed package as a consumer
# uses it.

# The reusable UAV actor on a platform of the test's own.
add_executable(uav_tests uav_test.cpp)
target_link_libraries(uav_tests PRIVATE uavsim_sim GTest::gtest_main uavsim_warnings)
gtest_discover_tests(uav_tests DISCOVERY_TIMEOUT 30)

# Plugins for the loader's tests: one good, one per way of being refused.
set(UAVSIM_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
foreach(fixture good clash bad-name empty other-abi no-entry no-symbols)
  string(TOUPPER ${fixture} macro)
  string(REPLACE "-" "_" macro ${macro})
  add_library(plugin-fixture-${fixture} MODULE plugin_fixture.cpp)
  target_compile_definitions(plugin-fixture-${fixture} PRIVATE UAVSIM_FIXTURE_${macro})
  target_link_libraries(plugin-fixture-${fixture} PRIVATE uavsim_policy uavsim_warnings)
  set_target_properties(plugin-fixture-${fixture} PROPERTIES PREFIX "" OUTPUT_NAME fixture-${fixture}
                        LIBRARY_OUTPUT_DIRECTORY ${UAVSIM_FIXTURE_DIR} CXX_VISIBILITY_PRESET hidden)
  list(APPEND UAVSIM_FIXTURES plugin-fixture-${fixture})
endforeach()

add_executable(plugin_loader_tests plugin_loader_test.cpp)
target_link_libraries(plugin_loader_tests PRIVATE uavsim_policy GTest::gtest_main uavsim_warnings)
target_compile_definitions(plugin_loader_tests PRIVATE UAVSIM_FIXTURE_DIR="${UAVSIM_FIXTURE_DIR}")
add_dependencies(plugin_loader_tests ${UAVSIM_FIXTURES})
gtest_discover_tests(plugin_loader_tests DISCOVERY_TIMEOUT 30)

add_test(NAME plugins COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.sh $<TARGET_FILE:uavsim> ${UAVSIM_FIXTURE_DIR}
         ${PROJECT_SOURCE_DIR})

# The API reference builds without a warning (an undocumented public member is one).
if(UAVSIM_DOXYGEN)
  add_test(NAME doxygen COMMAND ${UAVSIM_DOXYGEN_COMMAND} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME doxygen COMMAND ${CMAKE_COMMAND} -E echo "doxygen is not installed (Debian: doxygen; scripts/setup installs it)")
  set_tests_properties(doxygen PROPERTIES WILL_FAIL TRUE)
endif()

# Install into a temporary prefix, then use it as a consumer would: the CMake package, pkg-config, the
# installed command with a plugin built out of tree (examples/custom-policy), and a SimGrid program of
# its own (examples/embed).
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
         ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER} ${PROJECT_VERSION})
set_tests_properties(install PROPERTIES TIMEOUT 600)
