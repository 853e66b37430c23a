#!/usr/bin/env bash
# End-to-end throughput of rayfilm against its baselines (docs/design.md section 7), as medians of
# repeated runs interleaved in one session (the machine is shared and noisy: compare ratios).
#   bench/run.sh baselines [REPEATS]    PT: host film vs copy queue, device film, discard, no Morton, ...
#   bench/run.sh integrators [REPEATS]  PT, LT, IBPT, each with --film host, device, discard
# SCENE_ARGS overrides the scene (default: teapot Cornell box, 512x512, 16 spp, depth 6).
# Writes a Markdown table to stdout; bench/results.md keeps the recorded runs.
set -euo pipefail
cd "$(dirname "$0")/.."
RF=${RF:-build/rayfilm}
MODE=${1:-baselines}
REPEATS=${2:-5}
SCENE_ARGS=${SCENE_ARGS:---scene cornell-teapot --res 512x512 --spp 16 --max-depth 6}

declare -A CONFIGS
ORDER=()
add() { CONFIGS[$1]=$2; ORDER+=("$1"); }
case "$MODE" in
  baselines)
    add host "--film host"
    add host-copy "--film host --transfer copy"
    add device "--film device"
    add discard "--film discard"
    add host-no-morton "--film host --no-morton"
    add host-random-image "--film host --image-sampler random"
    add host-4k-pages "--film host --no-huge-pages"
    ;;
  integrators)
    for i in pt lt ibpt; do
      for f in host device discard; do add "$i-$f" "--integrator $i --film $f"; done
    done
    ;;
  *) echo "usage: bench/run.sh baselines|integrators [REPEATS]" >&2; exit 2 ;;
esac

# Warm the kernel caches so that no run pays for compilation.
$RF render $SCENE_ARGS --no-output -q >/dev/null

declare -A RATES RECS SPLIT
for ((i = 0; i < REPEATS; i++)); do
  for name in "${ORDER[@]}"; do
    out=$($RF render $SCENE_ARGS ${CONFIGS[$name]} --no-output -q)
    RATES[$name]="${RATES[$name]:-} $(echo "$out" | sed -n 's/.*throughput *\([0-9.]*\) M samples.*/\1/p')"
    RECS[$name]="${RECS[$name]:-} $(echo "$out" | sed -n 's/.*samples\/s, *\([0-9.]*\) M records.*/\1/p')"
    [ "$i" -eq 0 ] && SPLIT[$name]=$(echo "$out" | sed -n 's/.*time split *//p')
  done
done

median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
echo "$(date -u +%F) $(nproc) cores, $($RF devices | head -1 | sed 's/^\[0\] (default) //'); $SCENE_ARGS; median of $REPEATS"
echo
echo "| configuration | M samples (paths)/s | M record slots/s | vs first of its group | time split (first run) |"
echo "|---|---|---|---|---|"
base=""
for name in "${ORDER[@]}"; do
  m=$(echo "${RATES[$name]}" | median)
  r=$(echo "${RECS[$name]}" | median)
  group=${name%%-*}
  if [ "$MODE" = baselines ]; then group=all; fi
  if [ "${last_group:-}" != "$group" ]; then base=$m; last_group=$group; fi
  echo "| $name | $m | $r | $(awk -v a="$m" -v b="$base" 'BEGIN{printf "%.3f", a/b}') | ${SPLIT[$name]} |"
done
