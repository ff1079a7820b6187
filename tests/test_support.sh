# Shared by the shell tests: `source` it after `set -uo pipefail`. Gives $work (a temporary directory,
# removed at exit unless the test replaces the EXIT trap), fail MESSAGE (counts a failure and goes on),
# expect_bad EXPECT OUTPUT COMMAND... (a refusal of bad input) and finish NAME (the verdict and the exit status).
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

# COMMAND is refused as bad input: exit status 2 and one line on stderr that holds EXPECT; OUTPUT (a path,
# or "" for none) is not created.
expect_bad() {
  local expect=$1 output=$2
  shift 2
  local err status
  err=$("$@" 2>&1 >/dev/null)
  status=$?
  [[ $status -eq 2 ]] || fail "$* exited $status, expected 2 ($err)"
  [[ $(wc -l <<<"$err") -eq 1 ]] || fail "$*: stderr is not one line: $err"
  grep -qF -- "$expect" <<<"$err" || fail "$*: '$err' lacks '$expect'"
  [[ -z $output || ! -e $output ]] || fail "$*: wrote $output"
}
