#!/usr/bin/env bash
# Runs one fuzz target for a fixed time over its seed corpus and replays its regression inputs
# (README.md here). Usage: run.sh TARGET SECONDS BUILD_DIR [extra libFuzzer options]; SECONDS 0
# replays the regressions and the seeds only.
# Exit 0: no crash, no sanitizer report, no timeout, no memory blow-up. The inputs the fuzzer
# found go to a temporary corpus (printed) and are dropped; a crash's input is kept in
# BUILD_DIR/fuzz-artifacts/ for a regression file.
set -u
target=$1 seconds=$2 build=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
bin=$build/tests/fuzz/fuzz_$target
[ -x "$bin" ] || { echo "run.sh: no $bin (build with -DRAYFILM_FUZZ=ON -DRAYFILM_SANITIZE=ON and clang)"; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$build/fuzz-artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/lsan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# the regression inputs first: each once
if compgen -G "$here/regressions/$target/*" >/dev/null; then
  "$bin" -rss_limit_mb=2048 -timeout=20 "$here"/regressions/"$target"/* >"$work/replay.log" 2>&1 || {
    cat "$work/replay.log"
    echo "run.sh: $target: a regression input fails again"
    exit 1
  }
fi
# SECONDS 0: a replay, each seed of the corpus run once (the quick tier of make test)
if [ "$seconds" = 0 ]; then
  "$bin" -rss_limit_mb=2048 -timeout=20 -runs=0 "$@" "$here/corpus/$target" >"$work/fuzz.log" 2>&1 || {
    tail -60 "$work/fuzz.log"
    echo "run.sh: $target: a seed of the corpus fails"
    exit 1
  }
  echo "run.sh: $target: regressions and $(find "$here/corpus/$target" -type f | wc -l) seeds replayed, no finding"
  exit 0
fi
"$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 \
  -artifact_prefix="$build/fuzz-artifacts/$target-" "$@" "$work" "$here/corpus/$target" >"$work/fuzz.log" 2>&1
rc=$?
grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb" "$work/fuzz.log" | sed "s/^/$target: /"
if [ $rc -ne 0 ]; then
  tail -60 "$work/fuzz.log"
  echo "run.sh: $target: a finding (exit $rc); the input is in $build/fuzz-artifacts/"
  exit 1
fi
echo "run.sh: $target: $seconds s, no finding"
