# Shared by the shell tests: `source` it after `set -uo pipefail`. Gives $work (a temporary directory,
# removed at exit unless the test replaces the EXIT trap), fail MESSAGE (counts a failure and goes on),
# and finish NAME (the verdict and the exit status).
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
finish() {
  if ((failures)); then
    echo "$failures failure(s)"
    exit 1
  fi
  echo "all $1 checks passed"
}
