// libFuzzer target: the scenario reader and the command line (scenario_input.hpp says what is checked).
// Built by scripts/fuzz with clang -fsanitize=fuzzer,address,undefined; see docs/reliability.md.

#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "scenario_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string problem =
      uavsim::fuzz::check_scenario_input(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!problem.empty()) {
    std::fprintf(stderr, "uavsim fuzz: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
