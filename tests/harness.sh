# harness.sh: what the shell tests share (sourced after RF is set): a temporary folder $T removed
# at the end (with any background job), the counters ok and bad, and `finish NAME`, which prints
# the counts and fails when any check did.
T=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null; rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
finish() {
  echo "$1: $pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
