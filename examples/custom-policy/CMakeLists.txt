# A policy plugin for uavsim, built against an installed uavsim:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/uavsim/is/installed && cmake --build build
#   uavsim --plugin=build/priority_policies.so --policy=highest-priority-nearest,greedy
cmake_minimum_required(VERSION 3.20)
project(priority_policies LANGUAGES CXX)

# A policy needs the policy layer alone (with the model below it): no SimGrid, no Boost.
find_package(uavsim 0.2 CONFIG REQUIRED COMPONENTS policy)

# MODULE: a library to be dlopen'ed, not linked. uavsim::policy brings the headers and C++20.
add_library(priority_policies MODULE priority_policies.cpp)
target_link_libraries(priority_policies PRIVATE uavsim::policy)
set_target_properties(priority_policies PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
target_compile_options(priority_policies PRIVATE -Wall -Wextra -Wshadow)
