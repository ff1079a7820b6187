# uavsim as a module: the UAV actor, plugins, the API reference, and the installed package as a consumer
# uses it.

# The reusable UAV actor on a platform of the test's own.
add_executable(uav_tests uav_test.cpp)
target_link_libraries(uav_tests PRIVATE uavsim_sim GTest::gtest_main uavsim_warnings)
gtest_discover_tests(uav_tests DISCOVERY_TIMEOUT 30)
