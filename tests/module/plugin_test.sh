#!/usr/bin/env bash
# uavsim --plugin=PATH.so end to end: a plugin's policy runs, its options are scenario keys (command line
# and INI), --policy=help and --help list them; every way a plugin can be refused is one line on stderr,
# exit status 2 and nothing written. Usage: plugin_test.sh BUILD/uavsim FIXTURE_DIR SOURCE_DIR
set -uo pipefail
uavsim=$1
fixtures=$2
source_dir=$3
source "$(dirname "$0")/../test_support.sh"
good=$fixtures/fixture-good.so

# The order of a policy's evaluation round in a summary.json, as "1 2 3".
order_of() {
  /usr/bin/python3 -c 'import json, sys
for run in json.load(open(sys.argv[1]))["runs"]:
    if run["policy"] == sys.argv[2]: print(*run["evaluation"]["order"])' "$1" "$2"
}

# Listed once loaded, unknown otherwise.
help=$("$uavsim" --plugin="$good" --policy=help) || fail "--policy=help with the plugin exited $?"
grep -qx 'fixture-index' <<<"$help" || fail "--policy=help lacks fixture-index: $help"
grep -q '\[fixture_index\] order = descending' <<<"$help" || fail "--policy=help lacks the plugin's option"
grep -qx 'greedy' <<<"$help" || fail "--policy=help lost the built-in policies"
help_text=$("$uavsim" --plugin="$good" --help) || fail "--help with the plugin exited $?"  # captured: no SIGPIPE
grep -q 'fixture_index.order \[descending\]' <<<"$help_text" || fail "--help lacks fixture_index.order"
err=$("$uavsim" --policy=fixture-index 2>&1 >/dev/null)
[[ $? -eq 2 ]] && grep -q "unknown policy 'fixture-index'" <<<"$err" || fail "without the plugin: $err"


# The stdout table keeps its columns when a plugin's name is longer than the built-ins' (13 characters).
table=$("$uavsim" --plugin="$good" --policy=greedy,fixture-index) || fail "table run exited $?"
revenue_end=$(sed -n 2p <<<"$table" | awk '{print index($0, "revenue") + 5}')  # 0-based, last character
while read -r row; do
  [[ ${row:revenue_end:1} =~ [0-9] && ${row:revenue_end+1:1} == " " ]] || fail "column 'revenue' misaligned in: $row"
done < <(tail -n +3 <<<"$table")
# It runs, and its option is a key on the command line (both --plugin forms) and in a scenario file.
"$uavsim" --plugin="$good" --policy=greedy,fixture-index --output="$work/default" || fail "run exited $?"
[[ $(order_of "$work/default/summary.json" fixture-index) == "6 5 4 3 2 1" ]] ||
  fail "fixture-index (descending) served $(order_of "$work/default/summary.json" fixture-index)"
"$uavsim" --plugin "$good" --policy=fixture-index --fixture_index.order=ascending --output="$work/cli" ||
  fail "run with --fixture_index.order exited $?"
[[ $(order_of "$work/cli/summary.json" fixture-index) == "1 2 3 4 5 6" ]] || fail "--fixture_index.order=ascending ignored"
{ cat "$source_dir/scenarios/paper-scenario1.ini"; printf '\n[fixture_index]\norder = ascending\n'; } > "$work/s.ini"
"$uavsim" "$work/s.ini" --plugin="$good" --policy=fixture-index --output="$work/ini" || fail "INI run exited $?"
[[ $(order_of "$work/ini/summary.json" fixture-index) == "1 2 3 4 5 6" ]] || fail "[fixture_index] order in the INI ignored"
err=$("$uavsim" --plugin="$good" --policy=fixture-index --fixture_index.order=sideways 2>&1 >/dev/null)
[[ $? -eq 2 ]] && grep -q "fixture_index.order = 'sideways': must be one of ascending, descending" <<<"$err" ||
  fail "bad plugin option: $err"

# A scenario file names its plugin itself (relative to the file): its policy and keys work in the file,
# on the command line and in a sweep, and a missing plugin is one line naming the file and line.
mkdir -p "$work/study/lib"
cp "$good" "$work/study/lib/fixture.so"
{ echo "plugin = lib/fixture.so"; sed 's/^policy = .*/policy = greedy,fixture-index/' "$source_dir/scenarios/paper-scenario1.ini"
  printf '\n[fixture_index]\norder = ascending\n'; } > "$work/study/s.ini"
(cd / && "$uavsim" "$work/study/s.ini" --training.episodes=0 --output="$work/ini-plugin") || fail "plugin = in the INI: exited $?"
[[ $(order_of "$work/ini-plugin/summary.json" fixture-index) == "1 2 3 4 5 6" ]] || fail "plugin = in the INI: wrong order"
"$uavsim" "$work/study/s.ini" --training.episodes=0 --fixture_index.order=descending --output="$work/ini-plugin-cli" ||
  fail "plugin = in the INI with its key on the command line: exited $?"
[[ $(order_of "$work/ini-plugin-cli/summary.json" fixture-index) == "6 5 4 3 2 1" ]] || fail "the command line lost to the INI"
"$uavsim" sweep "$work/study/s.ini" --output="$work/ini-sweep" --seeds 1-2 --jobs 2 --training.episodes=0 \
  --vary fixture_index.order=ascending,descending >/dev/null 2>"$work/err.txt" || fail "sweep of an INI with a plugin: $(cat "$work/err.txt")"
[[ $(grep -c ',fixture-index,' "$work/ini-sweep/runs.csv") -eq 4 ]] || fail "sweep of an INI with a plugin: runs.csv"
sed 's#lib/fixture.so#lib/none.so#' "$work/study/s.ini" > "$work/study/missing.ini"
expect_bad "$work/study/missing.ini:1: plugin '$work/study/lib/none.so': no such file" "$work/bad" \
  "$uavsim" "$work/study/missing.ini" --output="$work/bad"

# The same file twice is loaded once; two files with the same policy clash.
"$uavsim" --plugin="$good" --plugin="$good" --policy=fixture-index --training.episodes=0 >/dev/null ||
  fail "the same plugin twice exited $?"
cp "$good" "$work/copy.so"

check_bad() {
  local expect=$1
  shift
  expect_bad "$expect" "$work/bad" "$uavsim" "$@" --policy=greedy --output="$work/bad"
}
echo 'not a library' > "$work/text.so"
check_bad "plugin '$work/none.so': no such file" --plugin="$work/none.so"
check_bad "plugin '$work/text.so': cannot load:" --plugin="$work/text.so"
check_bad "not a uavsim plugin (no symbol uavsim_plugin_abi_version" --plugin="$fixtures/fixture-no-symbols.so"
check_bad "no symbol uavsim_register_policies" --plugin="$fixtures/fixture-no-entry.so"
check_bad "built for uavsim 0.999, this is uavsim" --plugin="$fixtures/fixture-other-abi.so"
check_bad "policy 'greedy' is already registered" --plugin="$fixtures/fixture-clash.so"
check_bad "policy 'fixture-index' is already registered" --plugin="$good" --plugin="$work/copy.so"
check_bad "policy name 'Fixture Index' is not valid" --plugin="$fixtures/fixture-bad-name.so"
check_bad "registers no policy" --plugin="$fixtures/fixture-empty.so"
check_bad "--plugin needs a path" --plugin=
check_bad "--plugin needs a path" --plugin

finish "plugin"
