#!/usr/bin/env bash
# uavsim view and --view (docs/view.md): the replay page of a 2-UAV fleet run, opened in headless Chromium at
# several instants (tests/view_check.py holds every UAV's position and every node's state to trajectory.csv);
# the page is self-contained; bad input is one line, exit status 2, nothing written.
# Usage: view_test.sh BUILD/uavsim SOURCE_DIR. Exit status 77 (skipped) without chromium (scripts/setup
# installs it for the tests).
set -uo pipefail
uavsim=$1
source_dir=$2
source "$(dirname "$0")/test_support.sh"

# Two UAVs from two bases, the shared medium (uploads in range), a battery that needs swaps.
cat >"$work/fleet2.ini" <<'EOF'
name = view-test-fleet
policy = greedy,ils
seed = 1

[uav]
start_m = 0 0
speed_mps = 5
battery_j = 50000
swap_time_s = 300
hover_timeout_s = 40

[fleet]
uavs = 2
base = 0 0
base = 300 300

[radio]
range_m = 80

[nodes]
data_bytes = 500000
node = 275 125 1
node = 225 225 2
node = 125 225 4
node = 275 25 4 data_bytes=1000000
node = 75 175 1
node = 25 275 3
node = 150 60 2
node = 40 40 3
EOF

# ---- the page: written by uavsim view and by --view alike, self-contained ------------------------------
"$uavsim" "$work/fleet2.ini" --quiet --output="$work/a" --view || fail "the fleet run with --view exited $?"
"$uavsim" "$work/fleet2.ini" --quiet --output="$work/a-plain" || fail "the fleet run exited $?"
for f in trajectory.csv episodes.csv; do
  cmp -s "$work/a/$f" "$work/a-plain/$f" || fail "--view changed $f"
done
"$uavsim" view "$work/a" --html="$work/pages/a.html" || fail "uavsim view exited $?"
cmp -s "$work/a/replay.html" "$work/pages/a.html" || fail "uavsim view and --view wrote different pages"
"$uavsim" view "$work/a" >/dev/null || fail "uavsim view without --html exited $?"
page=$work/a/replay.html
# Nothing fetched: no external script, style, image or link; the one URL is the SVG namespace (a name).
grep -Eo '(src|href)=|<link|@import|url\(' "$page" && fail "the page refers to other files"
[[ $(grep -Eo 'https?://[^"]*' "$page" | sort -u) == "http://www.w3.org/2000/svg" ]] ||
  fail "the page names URLs: $(grep -Eo 'https?://[^"]*' "$page" | sort -u | tr '\n' ' ')"
grep -q '"policy":"greedy"' "$page" && grep -q '"policy":"ils"' "$page" || fail "the page lacks a policy"

# A run with faults (failed visits), no shared medium: through uavsim view.
"$uavsim" "$work/fleet2.ini" --radio.range_m=0 --faults.silent=2 "--faults.node_off=7 0 100" --quiet \
  --output="$work/b" || fail "the faulty fleet run exited $?"
"$uavsim" view "$work/b" --html="$work/b.html" || fail "uavsim view of the faulty run exited $?"

# ---- bad input ------------------------------------------------------------------------------------------
expect_bad "no such directory" "$work/x.html" "$uavsim" view "$work/missing" --html="$work/x.html"
mkdir -p "$work/empty"
expect_bad "not a uavsim run's --output directory" "$work/x.html" "$uavsim" view "$work/empty" --html="$work/x.html"
mkdir -p "$work/broken" && cp "$work/a/summary.json" "$work/broken/"
sed -E '3s/^([^,]*,[^,]*,)[^,]*,/\1x,/' "$work/a/trajectory.csv" >"$work/broken/trajectory.csv"
expect_bad "trajectory.csv line 3: leg = 'x'" "$work/x.html" "$uavsim" view "$work/broken" --html="$work/x.html"
sed -E '2s/^(([^,]*,){4})[^,]*,/\199,/' "$work/a/trajectory.csv" >"$work/broken/trajectory.csv"
expect_bad "line 2: to = '99': not an integer in 1..8" "$work/x.html" "$uavsim" view "$work/broken" --html="$work/x.html"
echo '{"nodes": [' >"$work/broken/summary.json"
expect_bad "summary.json: not a uavsim run's summary.json" "$work/x.html" "$uavsim" view "$work/broken" --html="$work/x.html"
expect_bad "needs the run's output directory" "" "$uavsim" view
expect_bad "--view needs --output=DIR" "" "$uavsim" "$work/fleet2.ini" --view
expect_bad "'--colour=red': unknown option" "$work/x.html" "$uavsim" view "$work/a" --colour=red --html="$work/x.html"

# ---- in the browser -------------------------------------------------------------------------------------
if ! command -v chromium >/dev/null; then
  finish view
  echo "chromium not installed (scripts/setup installs it): the browser checks are skipped"
  exit 77
fi
/usr/bin/python3 "$source_dir/tests/view_check.py" "$work/a" "$page" 5 300 flight,hover,swap,range,late \
  waiting,serving,served || fail "the page of the fleet run in Chromium"
/usr/bin/python3 "$source_dir/tests/view_check.py" "$work/b" "$work/b.html" 5 300 failed,swap failed,served,waiting ||
  fail "the page of the faulty fleet run in Chromium"
finish view
