# libFuzzer targets (UAVSIM_FUZZ=ON, clang). scripts/fuzz builds them into build-fuzz/ and runs them.
add_executable(scenario_fuzzer scenario_fuzzer.cpp scenario_input.cpp)
target_link_libraries(scenario_fuzzer PRIVATE uavsim_scenario uavsim_warnings)
target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
