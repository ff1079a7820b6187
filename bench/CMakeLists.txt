# Benchmarks (Google Benchmark): built with the project, never run as tests. scripts/bench runs them and
# prints the table; scripts/bench --scaling also writes the scaling curves of docs/performance.md.
find_package(benchmark 1.7 REQUIRED CONFIG)

# The engine-free model: offline training, the dense C++ floor it is compared with, QTable, optimal.
add_executable(bench_model model_bench.cpp)
target_link_libraries(bench_model PRIVATE uavsim_scenario benchmark::benchmark uavsim_warnings)
target_compile_definitions(bench_model PRIVATE UAVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The same floor as one process on any scenario, timed as uavsim times its training (scripts/bench --offline).
add_executable(bench_offline_floor offline_floor.cpp)
target_link_libraries(bench_offline_floor PRIVATE uavsim_scenario uavsim_warnings)

# Training in the simulation (uavsim's SimGrid actors), one engine per process.
add_executable(bench_simulation simulation_bench.cpp)
target_link_libraries(bench_simulation PRIVATE uavsim_sim benchmark::benchmark uavsim_warnings)
target_compile_definitions(bench_simulation PRIVATE UAVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The floor of the simulation: a bare SimGrid program doing one decision's activities.
add_executable(bench_simgrid_floor baselines/simgrid_floor.cpp)
target_link_libraries(bench_simgrid_floor PRIVATE PkgConfig::SimGrid benchmark::benchmark uavsim_warnings)

# A fleet training in the simulation, K = 1..4 UAVs, and its floor: a bare SimGrid program doing the same
# activities with K actors (bench_fleet --uavs=K and bench_fleet_floor --uavs=K, one process per K;
# scripts/reproduce-fleet runs them).
add_executable(bench_fleet fleet_bench.cpp)
target_link_libraries(bench_fleet PRIVATE uavsim_sim benchmark::benchmark uavsim_warnings)
add_executable(bench_fleet_floor baselines/fleet_floor.cpp)
target_link_libraries(bench_fleet_floor PRIVATE PkgConfig::SimGrid benchmark::benchmark uavsim_warnings)

# Time and memory against the number of nodes, one process per point (scripts/bench --scaling).
add_executable(bench_scaling scaling.cpp)
target_link_libraries(bench_scaling PRIVATE uavsim_run uavsim_warnings)

# Which hash map indexes hashed Q-tables (docs/performance.md).
add_executable(bench_hash_index hash_index_bench.cpp)
target_link_libraries(bench_hash_index PRIVATE uavsim_common absl::flat_hash_map benchmark::benchmark uavsim_warnings)

# The tour planner: ils's planning time at n = 20..200 (bench_plan), and its quality (bench_plan_quality: the
# gap to the exact optimum at n = 20 and to greedy nearest-neighbour at n = 50, 100; bench/README-plan.md).
add_executable(bench_plan plan_bench.cpp)
target_include_directories(bench_plan PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_plan PRIVATE uavsim_plan benchmark::benchmark uavsim_warnings)
add_executable(bench_plan_quality plan_quality.cpp)
target_include_directories(bench_plan_quality PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_plan_quality PRIVATE uavsim_plan uavsim_warnings)

# The Double DQN training step and the acting forward pass of uavsim_nn and uavsim_learn (scripts/bench --ddqn, against
# PyTorch in baselines/ddqn_torch.py).
add_executable(bench_ddqn ddqn_bench.cpp)
target_link_libraries(bench_ddqn PRIVATE uavsim_policy benchmark::benchmark nlohmann_json::nlohmann_json uavsim_warnings)

# The random channel's cost in the simulation against a bare SimGrid program making the same bandwidth
# changes (scripts/bench --radio; one process per mode).
add_executable(bench_radio radio_bench.cpp)
target_link_libraries(bench_radio PRIVATE uavsim_sim uavsim_warnings)
target_compile_definitions(bench_radio PRIVATE UAVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
