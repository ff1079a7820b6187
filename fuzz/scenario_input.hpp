#pragma once
// The property that the scenario fuzzer checks, shared with the regression tests (tests/fuzz/): reading
// any input either gives a scenario or ends in an InputError whose message is one non-empty line that says
// where (the file and line, or the command line). No other exception, no crash (the sanitizers watch), no
// hang (libFuzzer's -timeout watches).
//
// An input is the text of a scenario file, optionally preceded by command-line arguments, one per line,
// and a line "%%":
//
//   --revenue.w1=30000
//   --faults.silent=2
//   %%
//   [nodes]
//   node = 25 25 1
//
// The arguments go both to read_scenario() (as overrides of the text) and to parse_command_line() (with the
// embedded default scenario; arguments that would make it read a file are left out). A scenario that reads
// is also turned into its decision problem and, when small, its policies, which run two episodes in the
// model world with the scenario's faults.

#include <initializer_list>
#include <string>
#include <string_view>

namespace uavsim::fuzz {

/// What is wrong with how `input` was handled; empty if nothing.
std::string check_scenario_input(std::string_view input);

/// What is wrong with an error message: "" if it is one non-empty line that starts with one of `sources`.
std::string check_error_message(const std::string& message, std::initializer_list<std::string_view> sources);

}  // namespace uavsim::fuzz
