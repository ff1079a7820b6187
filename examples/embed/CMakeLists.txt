# A SimGrid program of one's own with uavsim's UAV and sensor-node actors in it, built against an
# installed uavsim:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/uavsim/is/installed && cmake --build build
#   build/embed [POLICY [EPISODES]] [--cfg=...] [--log=...]
cmake_minimum_required(VERSION 3.20)
project(uavsim_embed LANGUAGES CXX)

# uavsim::sim brings the layers below it (the scenario, the runs, the policies, the model), SimGrid (found through pkg-config by uavsim's package) and C++20.
find_package(uavsim 0.2 CONFIG REQUIRED COMPONENTS sim)

add_executable(embed embed.cpp)
target_link_libraries(embed PRIVATE uavsim::sim)
target_compile_options(embed PRIVATE -Wall -Wextra -Wshadow)
