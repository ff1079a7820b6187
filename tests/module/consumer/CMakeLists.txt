# Configure-only checks of the installed CMake package, run by install_test.sh with
# -DCMAKE_PREFIX_PATH=PREFIX -DUAVSIM_EXPECTED_VERSION=X.Y.Z -DUAVSIM_PREFIX=PREFIX. No compiler needed.
cmake_minimum_required(VERSION 3.20)
project(uavsim_consumer_check LANGUAGES NONE)

# check(CONDITION MESSAGE): CONDITION is the text of an if() condition.
function(check condition message)
  cmake_language(EVAL CODE "if(NOT (${condition}))\n  message(SEND_ERROR \"FAIL: \${message}\")\nendif()")
endfunction()

# Every library a target links, transitively, as text.
function(link_closure target out)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue item)
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    if(TARGET ${item})
      get_target_property(links ${item} INTERFACE_LINK_LIBRARIES)
      if(links)
        list(APPEND queue ${links})
      endif()
    endif()
  endwhile()
  set(${out} "${seen}" PARENT_SCOPE)
endfunction()

string(REPLACE "." ";" version_parts ${UAVSIM_EXPECTED_VERSION})
list(GET version_parts 0 major)
list(GET version_parts 1 minor)
math(EXPR next_major "${major} + 1")
math(EXPR next_minor "${minor} + 1")

# Versions: SameMajorVersion. Refusals first, before any target exists.
find_package(uavsim ${next_major}.0 CONFIG QUIET)
check("NOT uavsim_FOUND" "find_package(uavsim ${next_major}.0) accepted ${UAVSIM_EXPECTED_VERSION}")
find_package(uavsim ${major}.${next_minor} CONFIG QUIET)
check("NOT uavsim_FOUND" "find_package(uavsim ${major}.${next_minor}) accepted ${UAVSIM_EXPECTED_VERSION}")
find_package(uavsim CONFIG QUIET COMPONENTS wings)
check("NOT uavsim_FOUND" "find_package(uavsim COMPONENTS wings) succeeded")

# The model alone: neither SimGrid nor the other components.
find_package(uavsim ${major}.${minor} CONFIG REQUIRED COMPONENTS model)
check("uavsim_VERSION STREQUAL UAVSIM_EXPECTED_VERSION" "version ${uavsim_VERSION}, expected ${UAVSIM_EXPECTED_VERSION}")
string(FIND "${uavsim_DIR}" "${UAVSIM_PREFIX}/" at)
check("at EQUAL 0" "uavsim_DIR ${uavsim_DIR} is not under the prefix ${UAVSIM_PREFIX}")
check("TARGET uavsim::model" "no uavsim::model")
check("NOT TARGET uavsim::sim AND NOT TARGET uavsim::io" "COMPONENTS model defined other components")
check("NOT TARGET PkgConfig::SimGrid AND NOT DEFINED SimGrid_FOUND" "COMPONENTS model looked for SimGrid")
link_closure(uavsim::model model_links)
string(TOLOWER "${model_links}" model_links_lower)
string(FIND "${model_links_lower}" "simgrid" at)
check("at EQUAL -1" "uavsim::model links ${model_links}")
get_target_property(model_includes uavsim::model INTERFACE_INCLUDE_DIRECTORIES)
check("model_includes MATCHES \"^${UAVSIM_PREFIX}/include\"" "uavsim::model includes ${model_includes}")
get_target_property(model_features uavsim::model INTERFACE_COMPILE_FEATURES)
check("\"cxx_std_20\" IN_LIST model_features" "uavsim::model does not ask for C++20: ${model_features}")

# The neural networks alone: Eigen, no SimGrid, no model.
find_package(uavsim ${major}.${minor} CONFIG REQUIRED COMPONENTS nn)
check("TARGET uavsim::nn" "no uavsim::nn")
link_closure(uavsim::nn nn_links)
string(TOLOWER "${nn_links}" nn_links_lower)
string(REGEX MATCH "simgrid|uavsim::model" leaked "${nn_links_lower}")
check("NOT leaked" "uavsim::nn links ${leaked}: ${nn_links}")

# Everything: sim brings SimGrid through pkg-config; io keeps Boost and nlohmann-json private.
find_package(uavsim ${major}.${minor} CONFIG REQUIRED)
check("TARGET uavsim::io AND TARGET uavsim::sim" "no uavsim::io or uavsim::sim")
link_closure(uavsim::sim sim_links)
check("\"PkgConfig::SimGrid\" IN_LIST sim_links" "uavsim::sim does not link SimGrid: ${sim_links}")
link_closure(uavsim::io io_links)
string(TOLOWER "${io_links}" io_links_lower)
string(REGEX MATCH "boost|nlohmann|simgrid" leaked "${io_links_lower}")
check("NOT leaked" "uavsim::io exposes ${leaked}: ${io_links}")
