#!/usr/bin/env bash
# sanitize_ctest.sh CTEST-ARGS...: ctest for the sanitizer build (make test-sanitize), run in
# that build folder. LeakSanitizer's own stop-the-world tracer sometimes crashes at process
# exit ("Tracer caught signal 11", then "LeakSanitizer has encountered a fatal error": no leak
# report; a known flake of the runtime, google/sanitizers#1353), failing a test whose checks
# all passed: seen on 2 of 286 tests in one CI run (2026-12-22), never twice on one test. A
# test that failed only that way is run once more, and if the tracer crashes again, once more
# without leak detection (below); any other failure fails the run.
set -uo pipefail
ctest "$@"
rc=$?
[ "$rc" -eq 0 ] && exit 0
failed=Testing/Temporary/LastTestsFailed.log
log=Testing/Temporary/LastTest.log
if [ ! -f "$failed" ] || [ ! -f "$log" ]; then exit "$rc"; fi
# tracer_only: the numbers of the failed tests whose only failure is the tracer crash, or
# nothing (and a message) when another failure is among them
tracer_only() {
  local nums=()
  while IFS=: read -r num name; do
    [ -n "$num" ] || continue
    # the test's section of the log, from its "N/M Test: NAME" line to its end time
    section=$(awk -v n="$name" 'index($0, " Test: " n) && substr($0, length($0) - length(n) + 1) == n {f = 1}
                                f {print}
                                f && index($0, "\"" n "\" end time") == 1 {exit}' "$log")
    if grep -q "LeakSanitizer has encountered a fatal error" <<<"$section" &&
       grep -q "Tracer caught signal" <<<"$section" && ! grep -q "\[  FAILED  \]" <<<"$section"; then
      nums+=("$num")
    else
      echo "sanitize_ctest: $name failed (not the LeakSanitizer tracer crash)" >&2
      return 1
    fi
  done <"$failed"
  (IFS=,; echo "${nums[*]}")
}
list=$(tracer_only) || exit "$rc"
[ -n "$list" ] || exit "$rc"
echo "sanitize_ctest: LeakSanitizer's tracer crashed at exit in test(s) $list; running them once more" >&2
# the same options, but only those tests (ctest -I Start,End,Stride,test#...: no range, the numbers)
args=()
skip=0
for a in "$@"; do
  if [ "$skip" -eq 1 ]; then skip=0; continue; fi
  case "$a" in -L|-LE|-R|-E|-I) skip=1; continue ;; esac
  args+=("$a")
done
ctest "${args[@]}" -I "0,0,0,$list" && exit 0
rc=$?
# The same crash twice: since 2026-12-24 deterministic on the three textured-scene parity tests
# (the process has loaded OpenImageIO's libraries; LSAN_OPTIONS=use_tls=0 avoids the crash, so
# it happens while the tracer reads the threads' TLS). Those tests run a last time with leak
# detection off, AddressSanitizer and UBSan still on: their checks and memory errors count,
# their leaks are not checked, and this says so.
list=$(tracer_only) || exit "$rc"
[ -n "$list" ] || exit "$rc"
echo "sanitize_ctest: WARNING: the tracer crashed again in test(s) $list; running them with detect_leaks=0 (no leak check for them)" >&2
ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0" ctest "${args[@]}" -I "0,0,0,$list"
