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
# io of uavsim 0.2 is scenario, persistence and output now: refused, and the message says so.
find_package(uavsim CONFIG QUIET COMPONENTS io)
check("NOT uavsim_FOUND AND uavsim_NOT_FOUND_MESSAGE MATCHES \"scenario, persistence and output\""
      "find_package(uavsim COMPONENTS io): ${uavsim_NOT_FOUND_MESSAGE}")

# The model alone: neither SimGrid nor the other components.
find_package(uavsim ${major}.${minor} CONFIG REQUIRED COMPONENTS model)
check("uavsim_VERSION STREQUAL UAVSIM_EXPECTED_VERSION" "version ${uavsim_VERSION}, expected ${UAVSIM_EXPECTED_VERSION}")
string(FIND "${uavsim_DIR}" "${UAVSIM_PREFIX}/" at)
check("at EQUAL 0" "uavsim_DIR ${uavsim_DIR} is not under the prefix ${UAVSIM_PREFIX}")
check("TARGET uavsim::model" "no uavsim::model")
check("TARGET uavsim::common" "COMPONENTS model did not bring uavsim::common, which it links")
check("NOT TARGET uavsim::sim AND NOT TARGET uavsim::policy AND NOT TARGET uavsim::nn"
      "COMPONENTS model defined layers above it or beside it")
check("NOT TARGET PkgConfig::SimGrid AND NOT DEFINED SimGrid_FOUND" "COMPONENTS model looked for SimGrid")
link_closure(uavsim::model model_links)
string(TOLOWER "${model_links}" model_links_lower)
string(FIND "${model_links_lower}" "simgrid" at)
check("at EQUAL -1" "uavsim::model links ${model_links}")
# The headers and C++20 come with uavsim::common, which every layer links.
get_target_property(common_includes uavsim::common INTERFACE_INCLUDE_DIRECTORIES)
check("common_includes MATCHES \"^${UAVSIM_PREFIX}/include\"" "uavsim::common includes ${common_includes}")
get_target_property(common_features uavsim::common INTERFACE_COMPILE_FEATURES)
check("\"cxx_std_20\" IN_LIST common_features" "uavsim::common does not ask for C++20: ${common_features}")

# The neural networks alone: Eigen, no SimGrid, no model.
find_package(uavsim ${major}.${minor} CONFIG REQUIRED COMPONENTS nn)
check("TARGET uavsim::nn" "no uavsim::nn")
link_closure(uavsim::nn nn_links)
string(TOLOWER "${nn_links}" nn_links_lower)
string(REGEX MATCH "simgrid|uavsim::model" leaked "${nn_links_lower}")
check("NOT leaked" "uavsim::nn links ${leaked}: ${nn_links}")

# A policy: the layers below it, none above (no run, no SimGrid).
find_package(uavsim ${major}.${minor} CONFIG REQUIRED COMPONENTS policy)
link_closure(uavsim::policy policy_links)
foreach(below common model nn learn plan)
  check("\"uavsim::${below}\" IN_LIST policy_links" "uavsim::policy does not link uavsim::${below}: ${policy_links}")
endforeach()
check("NOT TARGET uavsim::run" "COMPONENTS policy defined uavsim::run")
string(TOLOWER "${policy_links}" policy_links_lower)
string(REGEX MATCH "simgrid|absl|nlohmann" leaked "${policy_links_lower}")
check("NOT leaked" "uavsim::policy exposes ${leaked}: ${policy_links}")

# Everything: sim brings SimGrid through pkg-config; the input and output layers keep Boost and
# nlohmann-json private; uavsim::uavsim links every layer.
set(layers common model nn learn plan policy run train scenario persistence output sim)
find_package(uavsim ${major}.${minor} CONFIG REQUIRED)
link_closure(uavsim::uavsim all_links)
foreach(layer ${layers})
  check("TARGET uavsim::${layer}" "no uavsim::${layer}")
  check("\"uavsim::${layer}\" IN_LIST all_links" "uavsim::uavsim does not link uavsim::${layer}: ${all_links}")
endforeach()
link_closure(uavsim::sim sim_links)
check("\"PkgConfig::SimGrid\" IN_LIST sim_links" "uavsim::sim does not link SimGrid: ${sim_links}")
link_closure(uavsim::output io_links)
string(TOLOWER "${io_links}" io_links_lower)
string(REGEX MATCH "boost|nlohmann|simgrid" leaked "${io_links_lower}")
check("NOT leaked" "uavsim::output exposes ${leaked}: ${io_links}")
