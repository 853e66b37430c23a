#!/usr/bin/env bash
# Splitting a render (docs/distributed.md), measured as docs/performance.md's "Splitting a render" table:
#   bench/split.sh scaling [ROUNDS]   one process against mpirun -np 2 (dynamic, static) and
#                                     device lists, pt and lt, interleaved rounds, medians
#   bench/split.sh reduce             the films' reduction to rank 0 at 512^2, 4096^2, 16384^2
#                                     (16384^2: 4 GiB a rank, 8 GiB for the two ranks)
# SCENE overrides the scene file (default: shared/peers' cornell.xml, copied by sidebyside.sh,
# else the built-in Cornell box).
set -uo pipefail
cd "$(dirname "$0")/.."
RF=${RF:-build/rayfilm}
MODE=${1:-scaling}
ROUNDS=${2:-3}
MP=(mpirun --allow-run-as-root --oversubscribe)
default=${XDG_CACHE_HOME:-$HOME/.cache}/rayfilm-peers/scenes/cornell.xml
if [ -n "${SCENE:-}" ]; then S=("$SCENE"); elif [ -f "$default" ]; then S=("$default"); else S=(--scene cornell-box); fi
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
rate() { awk '/throughput/{print $2}'; }
case "$MODE" in
  scaling)
    declare -A runs
    for r in $(seq "$ROUNDS"); do
      for i in pt lt; do
        A=(render "${S[@]}" --integrator "$i" --res 512x512 --spp 16 --max-depth 6)
        runs[$i,one]+=" $("$RF" "${A[@]}" --device cpu --no-output -q | rate)"
        runs[$i,np2dyn]+=" $("${MP[@]}" -np 2 "$RF" "${A[@]}" --device cpu --threads 1 -q -o "$T/x.exr" | rate)"
        runs[$i,np2static]+=" $("${MP[@]}" -np 2 "$RF" "${A[@]}" --device cpu --threads 1 --mpi-schedule static -q -o "$T/x.exr" | rate)"
        runs[$i,cpucpu]+=" $("$RF" "${A[@]}" --device cpu,cpu --no-output -q | rate)"
        runs[$i,cpupocl]+=" $("$RF" "${A[@]}" --device cpu,1 --no-output -q | rate)"
        runs[$i,pocl]+=" $("$RF" "${A[@]}" --device 1 --no-output -q | rate)"
      done
    done
    echo "| split | pt | lt |"
    echo "|---|---|---|"
    for c in one np2dyn np2static cpucpu cpupocl pocl; do
      med() { echo "$1" | tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
      echo "| $c | $(med "${runs[pt,$c]}") (${runs[pt,$c]# }) | $(med "${runs[lt,$c]}") (${runs[lt,$c]# }) |"
    done
    ;;
  reduce)
    for res in 512 4096 16384; do
      n=$((res * res))
      [ $res -gt 4096 ] && n=16777216  # enough samples to touch every page of the film
      for r in 1 2; do
        "${MP[@]}" -np 2 "$RF" render "${S[@]}" --integrator pt --res ${res}x${res} --samples $n --device cpu \
          --threads 1 -q -o "$T/x.exr" >"$T/out"
        echo "$res^2: $(grep '^  mpi' "$T/out" | sed 's/^ *//'); $(grep 'peak resident' "$T/out" | sed 's/^ *//')"
      done
    done
    ;;
  *) echo "usage: bench/split.sh scaling [ROUNDS] | reduce" >&2; exit 2 ;;
esac
