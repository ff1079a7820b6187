find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

# Unit tests of the model and the policies: no SimGrid engine.
add_executable(model_tests model_test.cpp policy_test.cpp fault_test.cpp dynamics_model_test.cpp ils_policy_test.cpp radio_test.cpp
  ddqn_test.cpp ddqn_search_test.cpp fleet_model_test.cpp)
target_link_libraries(model_tests PRIVATE uavsim_train GTest::gtest_main uavsim_warnings)
gtest_discover_tests(model_tests DISCOVERY_TIMEOUT 30)

# The neural networks and the Double DQN update (uavsim_nn, uavsim_learn): no model, no engine.
add_executable(nn_tests nn_test.cpp)
target_link_libraries(nn_tests PRIVATE uavsim_learn GTest::gtest_main uavsim_warnings)
gtest_discover_tests(nn_tests DISCOVERY_TIMEOUT 30)

# Whole-simulation tests: one SimGrid engine per test process; hand_values_test.cpp holds the simulation and
# the model world to numbers worked out by hand from the paper's formulas.
add_executable(sim_tests sim_test.cpp hand_values_test.cpp interrupt_test.cpp ${PROJECT_SOURCE_DIR}/src/cli/interrupt.cpp)
target_include_directories(sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
target_link_libraries(sim_tests PRIVATE uavsim_sim GTest::gtest_main uavsim_warnings)
target_compile_definitions(sim_tests PRIVATE UAVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 30)

# The scenario reader and the command line.
add_executable(scenario_tests scenario_test.cpp fuzz_regression_test.cpp ${PROJECT_SOURCE_DIR}/fuzz/scenario_input.cpp)
target_link_libraries(scenario_tests PRIVATE uavsim_scenario GTest::gtest_main uavsim_warnings)
target_compile_definitions(scenario_tests PRIVATE UAVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(scenario_tests DISCOVERY_TIMEOUT 30)

# The command end to end: outputs, reproducibility, exit statuses.
foreach(section basic determinism faults interrupt dynamics scale learned)
  add_test(NAME cli.${section}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:uavsim> ${PROJECT_SOURCE_DIR} ${section})
endforeach()

# The command at the edges (issue 27): special files, full disks (skipped without root), model files that
# overflow, errors, SIGINT during a plan, node_off, a fleet's records and memory, a fleet's ils plans and
# budget, the sweep's jobs.
foreach(section files full-disk models errors interrupt node-off fleet fleet-ils sweep)
  add_test(NAME reliability.${section}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability_test.sh $<TARGET_FILE:uavsim> ${PROJECT_SOURCE_DIR} ${section})
endforeach()
set_tests_properties(reliability.full-disk PROPERTIES SKIP_RETURN_CODE 77)

# [training] engine = model against engine = simulation on the paper's scenarios.
add_test(NAME training_engine
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/training_engine_test.sh $<TARGET_FILE:uavsim> ${PROJECT_SOURCE_DIR})

# uavsim as a module: plugins, the API reference, the installed package (tests/module).
add_subdirectory(module)

# The study tools without running anything: statistics, the sweep's plan, the generator, progress, monitors.
add_executable(study_tests study_test.cpp)
target_link_libraries(study_tests PRIVATE uavsim_cli uavsim_study GTest::gtest_main uavsim_warnings)
target_compile_definitions(study_tests PRIVATE UAVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(study_tests DISCOVERY_TIMEOUT 30)

# uavsim sweep through GNU parallel, and uavsim generate, end to end.
add_test(NAME sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:uavsim> ${PROJECT_SOURCE_DIR}
         $<TARGET_FILE:plugin-fixture-good>)

# scripts/reproduce-paper rerun in full, its data compared with docs/results/data, and the committed results
# in sync with their data.
add_test(NAME reproduce_paper COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_test.sh $<TARGET_FILE:uavsim> ${PROJECT_SOURCE_DIR})
# scripts/reproduce-dynamics, reduced; its deterministic cases and a same-seed subset of its learners rerun
# and compared with docs/dynamics/data; docs/dynamics.md in sync with its data.
add_test(NAME reproduce_dynamics COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_dynamics_test.sh $<TARGET_FILE:uavsim>
         ${PROJECT_SOURCE_DIR})

# scripts/reproduce-scaling, reduced, with the shipped model: its layouts and runs compared with
# docs/scaling/data; docs/scaling.md in sync with its data.
add_test(NAME reproduce_scaling COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_scaling_test.sh $<TARGET_FILE:uavsim>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(reproduce_scaling PROPERTIES TIMEOUT 600)

# Every sample output in README.md, docs/ and the examples' READMEs is what its command prints now
# (scripts/render-samples --check; docs/samples.md). The examples' samples need the examples built against
# an installed uavsim: the install test (tests/module) checks those.
add_test(NAME samples COMMAND ${PROJECT_SOURCE_DIR}/scripts/render-samples --check --skip-examples --jobs=2
         --uavsim=$<TARGET_FILE:uavsim>)

# The folders are layers (docs/module.md, "How the source is layered"): no include of a layer above.
add_test(NAME layering COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.py ${PROJECT_SOURCE_DIR})

# uavsim sweep --engine=slurm against a single-node Slurm that the test starts (skips without root or Slurm).
add_test(NAME slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:uavsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400)

# uavsim view: the replay page of a 2-UAV run in headless Chromium, against trajectory.csv (skips without
# chromium).
add_test(NAME view COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh $<TARGET_FILE:uavsim> ${PROJECT_SOURCE_DIR})
set_tests_properties(view PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# A node's data_bytes over its buffer_bytes: reported, not refused (docs/dynamics.md).
add_test(NAME data_over_buffer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/data_over_buffer_test.sh $<TARGET_FILE:uavsim>)

# Saving and loading learned tables.
add_executable(policy_file_tests policy_file_test.cpp)
target_link_libraries(policy_file_tests PRIVATE uavsim_persistence nlohmann_json::nlohmann_json GTest::gtest_main uavsim_warnings)
target_compile_definitions(policy_file_tests PRIVATE UAVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(policy_file_tests DISCOVERY_TIMEOUT 30)

# The dynamic system in the simulation: death, priorities from residual energy, rounds, battery, learning.
add_executable(dynamics_sim_tests dynamics_sim_test.cpp)
target_link_libraries(dynamics_sim_tests PRIVATE uavsim_sim GTest::gtest_main uavsim_warnings)
target_compile_definitions(dynamics_sim_tests PRIVATE UAVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      UAVSIM_BINARY="$<TARGET_FILE:uavsim>")
add_dependencies(dynamics_sim_tests uavsim)
gtest_discover_tests(dynamics_sim_tests DISCOVERY_TIMEOUT 30)

# The fleet, the a2g channel and the shared medium in the simulation: claims, partitions, rates, served
# sets and data against hand computations, the fleet's loop at K = 1 against the single UAV's.
add_executable(fleet_sim_tests fleet_sim_test.cpp)
target_link_libraries(fleet_sim_tests PRIVATE uavsim_sim GTest::gtest_main uavsim_warnings)
target_compile_definitions(fleet_sim_tests PRIVATE UAVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fleet_sim_tests DISCOVERY_TIMEOUT 30)

# The fleet, the a2g channel and the shared medium through the command: one UAV byte-identical to before,
# the issue's command lines, bad values refused.
add_test(NAME fleet COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fleet_test.sh $<TARGET_FILE:uavsim> ${PROJECT_SOURCE_DIR})
# scripts/reproduce-fleet --quick: its rows are docs/fleet/data's for the same runs (a few seconds).
add_test(NAME reproduce_fleet COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_fleet_test.sh $<TARGET_FILE:uavsim> ${PROJECT_SOURCE_DIR})
# scripts/reproduce-radio, reduced: its rows against docs/radio/data, and the trade-off the page reports.
add_test(NAME reproduce_radio COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_radio_test.sh $<TARGET_FILE:uavsim> ${PROJECT_SOURCE_DIR})

# The tour planner (uavsim_plan) alone: its evaluator, its neighbourhoods and ils against exact optima.
add_executable(plan_tests plan_test.cpp)
target_link_libraries(plan_tests PRIVATE uavsim_plan GTest::gtest_main uavsim_warnings)
gtest_discover_tests(plan_tests DISCOVERY_TIMEOUT 30)

# The Python module (python/) through pytest: run() against the command's own outputs, Env and VectorEnv
# against greedy's tour worked out independently, Python policies in the simulation, and the examples of
# examples/python/ reduced (tests/python).
if(UAVSIM_BUILD_PYTHON)
  add_test(NAME python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES TIMEOUT 300 ENVIRONMENT
    "UAVSIM_PYTHON_DIR=${PROJECT_BINARY_DIR}/python;UAVSIM_BINARY=$<TARGET_FILE:uavsim>;UAVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # pip install . into a fresh virtual environment, reusing this build (setup.py, pyproject.toml).
  add_test(NAME python_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_install_test.sh ${PROJECT_BINARY_DIR}
           ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_install PROPERTIES TIMEOUT 300)
endif()

# The set Q-network and its update against PyTorch as an independent implementation (needs bench_ddqn).
if(UAVSIM_BUILD_BENCHMARKS)
  add_test(NAME nn_torch COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/nn_torch_test.sh $<TARGET_FILE:bench_ddqn>
           ${PROJECT_SOURCE_DIR})
endif()

# The longest tests start first in a parallel ctest (COST orders a run without timings of its own, as on a
# clean clone): under the sanitizers fleet takes about 220 s and cli.learned about 80, and started last they
# ran alone at the end of the stage. The order changes no result.
set_tests_properties(fleet PROPERTIES COST 220)
set_tests_properties(cli.learned PROPERTIES COST 80)
set_tests_properties(training_engine PROPERTIES COST 65)
set_tests_properties(reproduce_paper cli.determinism reproduce_dynamics samples reproduce_scaling PROPERTIES COST 25)
