#!/usr/bin/env bash
# End-to-end throughput of rayfilm against its baselines (DESIGN section 7), as medians of
# repeated runs interleaved in one session (the machine is shared and noisy: compare ratios).
#   bench/run.sh [REPEATS] [extra render args...]
# Writes a Markdown table to stdout; bench/results.md keeps the recorded runs.
set -euo pipefail
cd "$(dirname "$0")/.."
RF=${RF:-build/rayfilm}
REPEATS=${1:-5}
shift || true
SCENE_ARGS=${SCENE_ARGS:---scene cornell-teapot --res 512x512 --spp 16 --max-depth 6}
EXTRA="$*"

declare -A CONFIGS=(
  [host]="--film host"
  [host-copy]="--film host --transfer copy"
  [device]="--film device"
  [discard]="--film discard"
  [host-no-morton]="--film host --no-morton"
  [host-random-image]="--film host --image-sampler random"
  [host-4k-pages]="--film host --no-huge-pages"
)
ORDER=(host host-copy device discard host-no-morton host-random-image host-4k-pages)

# Warm the kernel caches so that no run pays for compilation.
$RF render $SCENE_ARGS --no-output -q $EXTRA >/dev/null

declare -A RESULTS
for ((i = 0; i < REPEATS; i++)); do
  for name in "${ORDER[@]}"; do
    out=$($RF render $SCENE_ARGS ${CONFIGS[$name]} --no-output -q $EXTRA)
    rate=$(echo "$out" | sed -n 's/.*throughput *\([0-9.]*\) M samples.*/\1/p')
    split=$(echo "$out" | sed -n 's/.*time split *//p')
    RESULTS[$name]="${RESULTS[$name]:-} $rate"
    [ "$i" -eq 0 ] && RESULTS[$name.split]="$split"
  done
done

median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
base=$(echo "${RESULTS[host]}" | median)
echo "| configuration | M samples/s (median of $REPEATS) | vs host | time split (first run) |"
echo "|---|---|---|---|"
for name in "${ORDER[@]}"; do
  m=$(echo "${RESULTS[$name]}" | median)
  echo "| $name | $m | $(awk -v a="$m" -v b="$base" 'BEGIN{printf "%.3f", a/b}') | ${RESULTS[$name.split]} |"
done
