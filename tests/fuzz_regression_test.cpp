// Every input the fuzzer ever found a bug with (tests/fuzz-regressions/), and its seeds, still end well:
// a scenario, or an InputError with one line that says where (fuzz/scenario_input.hpp). And the fuzzer's
// dictionary names every scenario key, so that it keeps reaching new ones.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../fuzz/scenario_input.hpp"
#include "uavsim/scenario/scenario_reader.hpp"

namespace {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int check_every_file_in(const std::filesystem::path& dir) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    EXPECT_EQ(uavsim::fuzz::check_scenario_input(read_file(entry.path())), "") << entry.path();
    ++checked;
  }
  return checked;
}

}  // namespace

TEST(FuzzRegressions, StoredInputsEndInAScenarioOrAOneLineError) {
  EXPECT_GT(check_every_file_in(UAVSIM_SOURCE_DIR "/tests/fuzz-regressions"), 0);
}

TEST(FuzzRegressions, SeedsAndShippedScenariosRead) {
  EXPECT_GT(check_every_file_in(UAVSIM_SOURCE_DIR "/fuzz/seeds"), 0);
  EXPECT_GT(check_every_file_in(UAVSIM_SOURCE_DIR "/scenarios"), 0);
}

TEST(FuzzRegressions, TheCheckFlagsBadMessages) {
  using uavsim::fuzz::check_error_message;
  EXPECT_EQ(check_error_message("fuzz.ini:2: uav.speed_mps = '0': must be > 0", {"fuzz.ini"}), "");
  EXPECT_NE(check_error_message("fuzz.ini:2: two\nlines", {"fuzz.ini"}), "");
  EXPECT_NE(check_error_message("uav.speed_mps = '0': must be > 0", {"fuzz.ini", "command line"}), "");
  EXPECT_NE(check_error_message("", {""}), "");
  // Bad input read through the whole check: fine, it is an InputError that says where.
  EXPECT_EQ(uavsim::fuzz::check_scenario_input("[uav]\nspeed_mps = -1\n[nodes]\nnode = 1 1 1\n"), "");
}

TEST(FuzzRegressions, DictionaryNamesEveryKey) {
  const std::string dictionary = read_file(UAVSIM_SOURCE_DIR "/fuzz/scenario.dict");
  std::istringstream help(uavsim::help_text());
  int keys = 0;
  for (std::string line; std::getline(help, line);) {
    if (line.rfind("    ", 0) != 0 || line.rfind("     ", 0) == 0) continue;  // "    key [default]" lines
    const std::string key = line.substr(4, line.find(' ', 4) - 4);
    EXPECT_NE(dictionary.find("\"--" + key + "=\""), std::string::npos) << key;
    const std::string in_file = key.substr(key.find('.') + 1) + " = ";
    EXPECT_NE(dictionary.find("\"" + in_file + "\""), std::string::npos) << key;
    ++keys;
  }
  EXPECT_GT(keys, 30);
}
