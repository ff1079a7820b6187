cmake_minimum_required(VERSION 3.20)
project(uavsim VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Discrete-event simulator of energy- and priority-aware UAV base station trajectories")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(UAVSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(UAVSIM_BUILD_BENCHMARKS "Build the benchmarks in bench/ (run by scripts/bench, not by ctest)" ON)
option(UAVSIM_BUILD_PYTHON "Build the Python module (python/: pybind11-dev, python3-dev)" ON)
option(UAVSIM_WERROR "Treat warnings as errors" OFF)
# Sanitizers for every target, for example -DUAVSIM_SANITIZE=address,undefined (scripts/check-sanitizers).
# An AddressSanitizer build runs SimGrid's actors on threads (src/sim/simulation.cpp says why).
set(UAVSIM_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for every target (empty: none)")
# The libFuzzer targets in fuzz/ (clang only; scripts/fuzz): the model and the input layer only, with
# coverage, AddressSanitizer and UndefinedBehaviorSanitizer; no SimGrid layer, no executable, no tests.
option(UAVSIM_FUZZ "Build the libFuzzer targets instead of the simulator" OFF)
# The command's libraries and executable compiled as unity sources, a few files each (CMake's UNITY_BUILD):
# a build from scratch parses the heavy headers (Eigen, SimGrid, nlohmann-json, Boost) a few times instead
# of once per file, but a change recompiles its whole batch. For one-shot builds: scripts/run
# (scripts/setup --command), the sanitizer and fuzz builds of CI. The tests, benchmarks and Python module are
# never unity builds.
option(UAVSIM_UNITY_BUILD "Compile the command's libraries as unity sources (faster from scratch)" OFF)
set(CMAKE_UNITY_BUILD ${UAVSIM_UNITY_BUILD})

find_package(PkgConfig REQUIRED)
pkg_check_modules(SimGrid REQUIRED IMPORTED_TARGET simgrid>=3.32)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(absl REQUIRED CONFIG)
find_package(Threads REQUIRED)

if(UAVSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UAVSIM_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  set(UAVSIM_SANITIZE "fuzzer-no-link,address,undefined")
endif()
if(UAVSIM_SANITIZE)
  add_compile_options(-fsanitize=${UAVSIM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${UAVSIM_SANITIZE})
endif()

# GCC's generic tuning zeroes a fixed-size object of a hundred bytes or so (the Visit that every decision
# builds) with `rep stosq`, whose start-up costs several times the stores it replaces (docs/performance.md,
# "The offline trainer's per-decision path"): 16-byte vector stores up to 256 bytes, the C library's memset
# above.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mmemset-strategy=vector_loop:256:noalign,libcall:-1:noalign" UAVSIM_HAS_MEMSET_STRATEGY)
if(UAVSIM_HAS_MEMSET_STRATEGY)
  add_compile_options(-mmemset-strategy=vector_loop:256:noalign,libcall:-1:noalign)
endif()

add_library(uavsim_warnings INTERFACE)
target_compile_options(uavsim_warnings INTERFACE -Wall -Wextra -Wshadow $<$<BOOL:${UAVSIM_WERROR}>:-Werror>)

# Generated headers: the version and the embedded default scenario.
set(UAVSIM_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(include/uavsim/version.hpp.in ${UAVSIM_GENERATED}/uavsim/version.hpp @ONLY)
file(READ scenarios/paper-scenario1.ini UAVSIM_DEFAULT_SCENARIO)
configure_file(cmake/default_scenario.hpp.in ${UAVSIM_GENERATED}/default_scenario.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS scenarios/paper-scenario1.ini)
file(READ src/cli/replay.html UAVSIM_REPLAY_PAGE)
configure_file(cmake/replay_page.hpp.in ${UAVSIM_GENERATED}/replay_page_template.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS src/cli/replay.html)

# One library per layer folder, named after it (uavsim_<folder> compiles src/<folder>/ and nothing else), each
# linking only layers below it: the layers of docs/module.md ("How the source is layered"), from the bottom
#   common < model, nn < learn, plan < policy < run < train, scenario < persistence < output < sim < study < cli
# tests/layering_test.py holds the includes and this file to them. Every header is under the one include/
# directory, which uavsim_common carries for all of them. All are shared and installed (find_package(uavsim
# COMPONENTS <layer>), cmake/install.cmake) but study and cli, the command's own (static, headers in src/).
include(GNUInstallDirs)
include(cmake/nn_simd.cmake)

# Errors, text, the random generator, hashing (header-only), the stop request polled by every long loop, and
# files written atomically (below both output and persistence, which write them).
add_library(uavsim_common SHARED src/common/stop_request.cpp src/common/atomic_file.cpp)
target_include_directories(uavsim_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${UAVSIM_GENERATED}>)
target_link_libraries(uavsim_common PRIVATE uavsim_warnings)

# Geometry, energy, radio, revenue and the decision problem: Eigen only.
add_library(uavsim_model SHARED
  src/model/propulsion.cpp src/model/decision_problem.cpp src/model/faults.cpp src/model/shared_medium.cpp
  src/model/random_channel.cpp src/model/in_flight.cpp src/model/partition.cpp)
target_link_libraries(uavsim_model PUBLIC uavsim_common Eigen3::Eigen PRIVATE uavsim_warnings)

# The neural networks (a set Q-network on Eigen, Adam, Huber): no SimGrid, nothing of the model but the
# random generator. Its own symbols only are exported (Eigen's stay inside), and uavsim_learn is compiled as
# it is (uavsim_nn_settings).
add_library(uavsim_nn SHARED src/nn/set_batch.cpp src/nn/set_q_network.cpp src/nn/optim.cpp src/nn/init.cpp
  src/nn/worker_pool.cpp src/nn/batch_runner.cpp)
target_link_libraries(uavsim_nn PUBLIC uavsim_common Eigen3::Eigen PRIVATE Threads::Threads uavsim_warnings)
function(uavsim_nn_settings target)
  target_compile_options(${target} PRIVATE ${UAVSIM_NN_SIMD_FLAGS})
  # Every product through Eigen's GEMM, whose rounding depends on indices only (its coefficient-based path
  # for small products depends on addresses): results independent of the thread count
  # (src/nn/set_q_network.cpp).
  target_compile_definitions(${target} PRIVATE EIGEN_MAX_ALIGN_BYTES=16 EIGEN_GEMM_TO_COEFFBASED_THRESHOLD=0)
  set_target_properties(${target} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()
uavsim_nn_settings(uavsim_nn)
# On its own in a unity build: its tape's Impl holds types of its anonymous namespace, which g++ takes for a
# header's (-Wsubobject-linkage) once the file is included into a unity source.
set_source_files_properties(src/nn/set_q_network.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# The Double DQN update on a batch, on uavsim_nn's networks (compiled with uavsim_nn's flags, as it was when
# it was part of it: the same SIMD code, the same results).
add_library(uavsim_learn SHARED src/learn/double_q_update.cpp)
target_link_libraries(uavsim_learn PUBLIC uavsim_nn PRIVATE uavsim_warnings)
uavsim_nn_settings(uavsim_learn)

# The tour planner: ils's iterated local search, on eq. 5 alone.
add_library(uavsim_plan SHARED src/plan/tour_problem.cpp src/plan/neighbourhoods.cpp src/plan/ils.cpp)
target_link_libraries(uavsim_plan PUBLIC uavsim_model PRIVATE uavsim_warnings)

# The policies and their registry, the plugin loader, ddqn on uavsim_learn (Abseil's flat_hash_map indexes
# hashed Q-tables and nlohmann-json reads ddqn's model files, both privately).
add_library(uavsim_policy SHARED
  src/policy/registry.cpp src/policy/q_table.cpp src/policy/greedy.cpp src/policy/random_policy.cpp
  src/policy/q_learning.cpp src/policy/double_q.cpp src/policy/optimal.cpp src/policy/plugin.cpp
  src/policy/ils_policy.cpp src/policy/tour_follower.cpp
  src/policy/ddqn/features.cpp src/policy/ddqn/ddqn_model.cpp src/policy/ddqn/learner.cpp
  src/policy/ddqn/ddqn_policy.cpp src/policy/ddqn/ddqn_search.cpp)
target_link_libraries(uavsim_policy PUBLIC uavsim_learn uavsim_plan
  PRIVATE ${CMAKE_DL_LIBS} absl::flat_hash_map nlohmann_json::nlohmann_json uavsim_warnings)
# Where ddqn finds the model shipped with uavsim ([ddqn] model = shipped): next to an installed command,
# else in this source tree, else in the install prefix it was configured for.
target_compile_definitions(uavsim_policy PRIVATE UAVSIM_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  UAVSIM_INSTALLED_MODELS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/uavsim/models")

# The episode loop, training and evaluation, the runs of a scenario's policies (on settings of run/'s own,
# RunSettings), the rounds mode, the engine-free model world.
add_library(uavsim_run SHARED src/run/episode.cpp src/run/training.cpp src/run/mission.cpp src/run/rounds.cpp
  src/run/fleet_episode.cpp)
target_link_libraries(uavsim_run PUBLIC uavsim_policy PRIVATE uavsim_warnings)

# The offline trainer of ddqn (uavsim train): episodes of run/ in the model world.
add_library(uavsim_train SHARED src/train/ddqn_trainer.cpp)
target_link_libraries(uavsim_train PUBLIC uavsim_run PRIVATE uavsim_warnings)

# The scenario as data (with run_settings(), what run/ takes of it), its reader from an INI file and the
# uavsim command line's (Boost.Program_options, privately; scenario_reader.hpp declares both, for library
# users, the sweep's check of its runs and the fuzz build), the settings schema, the embedded default.
add_library(uavsim_scenario SHARED src/scenario/scenario.cpp src/scenario/values.cpp src/scenario/settings_schema.cpp
  src/scenario/scenario_reader.cpp src/scenario/command_line.cpp)
target_include_directories(uavsim_scenario PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(uavsim_scenario PUBLIC uavsim_run PRIVATE Boost::program_options uavsim_warnings)

# The policy file: learned tables saved and loaded (nlohmann-json, privately).
add_library(uavsim_persistence SHARED src/persistence/policy_file.cpp)
target_link_libraries(uavsim_persistence PUBLIC uavsim_scenario PRIVATE nlohmann_json::nlohmann_json uavsim_warnings)

# The output writers: summary.json, episodes.csv, trajectory.csv, and uavsim train's files (nlohmann-json,
# privately).
add_library(uavsim_output SHARED src/output/outputs.cpp src/output/training_outputs.cpp)
target_link_libraries(uavsim_output PUBLIC uavsim_persistence uavsim_train PRIVATE nlohmann_json::nlohmann_json uavsim_warnings)

if(UAVSIM_FUZZ)
  set(CMAKE_UNITY_BUILD OFF)
  add_subdirectory(fuzz)
  return()
endif()

# The SimGrid layer: platform, sensor-node actors, the UAV's simulated world, the fleet, the simulation, the
# run of one invocation (the command's and the Python module's).
add_library(uavsim_sim SHARED src/sim/platform.cpp src/sim/sensor_node.cpp src/sim/fault_injector.cpp
  src/sim/simulated_world.cpp src/sim/uav.cpp src/sim/fleet.cpp src/sim/simulation.cpp src/sim/co_channel_medium.cpp
  src/sim/command_run.cpp)
target_link_libraries(uavsim_sim PUBLIC uavsim_output PkgConfig::SimGrid PRIVATE uavsim_warnings)
target_precompile_headers(uavsim_sim PRIVATE <simgrid/s4u.hpp>)

# Studies: sweeps over settings and seeds (GNU parallel, Slurm), the gathering of their results with
# confidence intervals (Boost.Math, header-only), the scenario generator. No SimGrid: every run is its own
# uavsim process. Part of the command, not of the installed API (its headers are in src/study).
add_library(uavsim_study STATIC src/study/statistics.cpp src/study/generator.cpp src/study/sweep.cpp
  src/study/gather.cpp src/study/engines.cpp)
target_include_directories(uavsim_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(uavsim_study PUBLIC uavsim_persistence PRIVATE Boost::headers nlohmann_json::nlohmann_json uavsim_warnings)

# The command line: --plugin loading, the subcommands (sweep, generate, train, view and its replay page), the
# progress display, the SIGINT/SIGTERM monitor. The command's own, with its main (the executable uavsim):
# cli/ is compiled into these two targets only.
add_library(uavsim_cli STATIC src/cli/commands.cpp src/cli/plugins.cpp src/cli/progress.cpp src/cli/interrupt.cpp
  src/cli/sweep_command.cpp src/cli/generate_command.cpp src/cli/train_command.cpp src/cli/view_command.cpp
  src/cli/replay_page.cpp)
target_include_directories(uavsim_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/cli)
target_link_libraries(uavsim_cli PUBLIC uavsim_study uavsim_output uavsim_sim uavsim_train Boost::program_options
  PRIVATE nlohmann_json::nlohmann_json uavsim_warnings)

add_executable(uavsim src/cli/main.cpp)
target_link_libraries(uavsim PRIVATE uavsim_cli uavsim_warnings)

# Installation (headers, libraries, the command, the CMake package, pkg-config files) and the API reference.
include(cmake/install.cmake)
include(cmake/docs.cmake)

set(CMAKE_UNITY_BUILD OFF)  # the command's libraries only (above)

# The Python module (python/): BUILD/python/uavsim, installed into PREFIX/lib/python3/dist-packages/uavsim.
if(UAVSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(UAVSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(UAVSIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
