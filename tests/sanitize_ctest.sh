#!/usr/bin/env bash
# sanitize_ctest.sh CTEST-ARGS...: ctest for the sanitizer build (make test-sanitize), run in
# that build folder. LeakSanitizer's own stop-the-world tracer sometimes crashes at process
# exit ("Tracer caught signal 11", then "LeakSanitizer has encountered a fatal error": no leak
# report; a known flake of the runtime, google/sanitizers#1353), failing a test whose checks
# all passed: seen on 2 of 286 tests in one CI run (2026-12-22), never twice on one test. A
# test that failed only that way is run once more; any other failure, or the same crash
# again, fails the run.
set -uo pipefail
ctest "$@"
rc=$?
[ "$rc" -eq 0 ] && exit 0
failed=Testing/Temporary/LastTestsFailed.log
log=Testing/Temporary/LastTest.log
if [ ! -f "$failed" ] || [ ! -f "$log" ]; then exit "$rc"; fi
retry=()
while IFS=: read -r num name; do
  [ -n "$num" ] || continue
  # the test's section of the log, from its "N/M Test: NAME" line to its end time
  section=$(awk -v n="$name" 'index($0, " Test: " n) && substr($0, length($0) - length(n) + 1) == n {f = 1}
                              f {print}
                              f && index($0, "\"" n "\" end time") == 1 {exit}' "$log")
  if grep -q "LeakSanitizer has encountered a fatal error" <<<"$section" &&
     grep -q "Tracer caught signal" <<<"$section" && ! grep -q "\[  FAILED  \]" <<<"$section"; then
    retry+=("$num")
  else
    echo "sanitize_ctest: $name failed (not the LeakSanitizer tracer crash)" >&2
    exit "$rc"
  fi
done <"$failed"
[ "${#retry[@]}" -gt 0 ] || exit "$rc"
list=$(IFS=,; echo "${retry[*]}")
echo "sanitize_ctest: LeakSanitizer's tracer crashed at exit in test(s) $list; running them once more" >&2
# the same options, but only those tests (ctest -I Start,End,Stride,test#...: no range, the numbers)
args=()
skip=0
for a in "$@"; do
  if [ "$skip" -eq 1 ]; then skip=0; continue; fi
  case "$a" in -L|-LE|-R|-E|-I) skip=1; continue ;; esac
  args+=("$a")
done
ctest "${args[@]}" -I "0,0,0,$list"
