#!/usr/bin/env bash
# One render split every way rayfilm splits it gives the image of the render done whole
# (issue 13, docs/distributed.md): --part K/N merged, several devices in one process, and MPI
# ranks (mpirun -np 1, 2, 3; dynamic and static schedules), for pt, lt and ibpt. Bounds
# (tests/compare_images.py): the same device kind everywhere, only the order of the float
# additions differs: every pixel within 1e-5 relative (the sums of non-negative records cannot
# cancel; measured at most 3e-6). Devices of two kinds (native and PoCL) round each path
# differently: relative MSE at most 1e-5 (measured 1.5e-14 to 1.6e-7; another seed gives 4e-2).
# Also: the summary's samples add up to those asked, merge refuses films that do not belong
# together, and MPI refuses what it cannot split.
# Usage: split_test.sh PATH_TO_rayfilm
set -u
RF=$1
HERE=$(cd "$(dirname "$0")" && pwd)
source "$(dirname "$0")/harness.sh"
SCENE=(--scene cornell-box --res 96x64 --spp 16)
# mpirun for the tests. In the sanitizer build the ranks run with ASan and UBSan but without
# LeakSanitizer: Open MPI keeps allocations to the end in components it loads and unloads, whose
# frames LeakSanitizer cannot name to suppress; the rest of the suite checks for leaks.
MPIRUN=(mpirun --allow-run-as-root --oversubscribe -x "ASAN_OPTIONS=${ASAN_OPTIONS:-}:detect_leaks=0")
same() {  # NAME A B BOUND-OPTION VALUE
  local out
  if out=$(python3 "$HERE/compare_images.py" "$2" "$3" "$4" "$5"); then ok; else bad "$1: $out"; fi
}
# refused NAME MESSAGE-PART COMMAND...: exit 2 and one error line naming MESSAGE-PART
refused() {
  local name=$1 part=$2
  shift 2
  "$@" >"$T/out" 2>"$T/err"
  local rc=$?
  if [ $rc -ne 2 ] || ! grep -q -- "$part" "$T/err"; then bad "$name: exit $rc, $(cat "$T/err")"; else ok; fi
}

for integ in pt lt ibpt; do
  "$RF" render "${SCENE[@]}" --integrator "$integ" --device cpu -q -o "$T/whole-$integ.pfm" >/dev/null ||
    bad "$integ: the whole render failed"
  # --part: three parts merged
  for k in 1 2 3; do
    "$RF" render "${SCENE[@]}" --integrator "$integ" --device cpu --part "$k/3" -q -o "$T/p$k.exr" >"$T/s$k" ||
      bad "$integ: part $k/3 failed"
  done
  parts=$(awk '/^  samples/{s += $2} END {print s}' "$T/s1" "$T/s2" "$T/s3")
  [ "$parts" = $((96 * 64 * 16)) ] && ok || bad "$integ: the parts' samples add up to $parts"
  if "$RF" merge "$T/p1.exr" "$T/p3.exr" "$T/p2.exr" -o "$T/merged.pfm" -q >/dev/null 2>"$T/err"; then
    same "$integ: --part 1/3, 2/3, 3/3 merged" "$T/whole-$integ.pfm" "$T/merged.pfm" --max-rel 1e-5
  else
    bad "$integ: merge failed: $(cat "$T/err")"
  fi
  # two native devices sharing the cores
  "$RF" render "${SCENE[@]}" --integrator "$integ" --device cpu,cpu -q -o "$T/two.pfm" >"$T/s" ||
    bad "$integ: --device cpu,cpu failed"
  same "$integ: --device cpu,cpu" "$T/whole-$integ.pfm" "$T/two.pfm" --max-rel 1e-5
  grep -q "^  device 2 " "$T/s" && ok || bad "$integ: the summary has no line for the second device"
  # MPI ranks
  if command -v mpirun >/dev/null; then
    for np in 1 2 3; do
      for sched in dynamic static; do
        [ $np = 1 ] && [ $sched = static ] && continue
        if timeout 300 "${MPIRUN[@]}" -np $np "$RF" render "${SCENE[@]}" \
          --integrator "$integ" --device cpu --threads 1 --mpi-schedule $sched -q -o "$T/mpi.pfm" >"$T/s" 2>"$T/err"; then
          same "$integ: mpirun -np $np, $sched" "$T/whole-$integ.pfm" "$T/mpi.pfm" --max-rel 1e-5
          n=$(awk '/^  samples/{print $2}' "$T/s")
          [ "$n" = $((96 * 64 * 16)) ] && ok || bad "$integ: mpirun -np $np: the summary counts $n samples"
          if [ $np -gt 1 ]; then
            ranks=$(awk '/^  rank /{s += $6} END {print s}' "$T/s")
            [ "$ranks" = $((96 * 64 * 16)) ] && ok || bad "$integ: mpirun -np $np: the ranks' samples add up to $ranks"
          fi
        else
          bad "$integ: mpirun -np $np $sched failed: $(tail -3 "$T/err")"
        fi
      done
    done
  else
    bad "mpirun is not installed (scripts/install-deps.sh installs Open MPI)"
  fi
done

# PoCL: two queues on one OpenCL device, and PoCL with the native device
if "$RF" devices 2>/dev/null | grep -q '^\[1\]'; then
  "$RF" render "${SCENE[@]}" --integrator ibpt --device 1 -q -o "$T/cl.pfm" >/dev/null || bad "--device 1 failed"
  "$RF" render "${SCENE[@]}" --integrator ibpt --device 1,1 -q -o "$T/cl2.pfm" >/dev/null || bad "--device 1,1 failed"
  same "--device 1,1" "$T/cl.pfm" "$T/cl2.pfm" --max-rel 1e-5
  "$RF" render "${SCENE[@]}" --integrator ibpt --device cpu,1 -q -o "$T/mixed.pfm" >/dev/null ||
    bad "--device cpu,1 failed"
  same "--device cpu,1" "$T/whole-ibpt.pfm" "$T/mixed.pfm" --max-relmse 1e-5
else
  bad "no OpenCL device 1 (PoCL) for the two-device checks"
fi

# merge refuses what does not belong together, before writing anything
P=(render "${SCENE[@]}" --integrator pt --device cpu -q)
"$RF" "${P[@]}" --part 1/2 -o "$T/a.exr" >/dev/null
"$RF" "${P[@]}" --part 2/2 -o "$T/b.exr" >/dev/null
"$RF" "${P[@]}" --part 1/3 -o "$T/c.exr" >/dev/null
"$RF" "${P[@]}" --part 2/2 --seed 7 -o "$T/seed.exr" >/dev/null
"$RF" render --scene cornell-box --res 64x64 --spp 16 --integrator pt --device cpu -q --part 2/2 -o "$T/size.exr" >/dev/null
"$RF" render "${SCENE[@]}" --integrator lt --device cpu -q --part 2/2 -o "$T/lt.exr" >/dev/null
"$RF" "${P[@]}" --part 2/2 --exr-half -o "$T/half.exr" >/dev/null
"$RF" render "${SCENE[@]}" --integrator pssmlt --device cpu -q --chains 64 -o "$T/mlt.exr" >/dev/null
refused "overlapping parts" "hold the same samples" "$RF" merge "$T/a.exr" "$T/c.exr" -o "$T/m.exr"
refused "a film given twice" "given twice" "$RF" merge "$T/a.exr" "$T/a.exr" -o "$T/m.exr"
refused "another seed" "seed is 0 in" "$RF" merge "$T/a.exr" "$T/seed.exr" -o "$T/m.exr"
refused "another size" "is 64x64" "$RF" merge "$T/a.exr" "$T/size.exr" -o "$T/m.exr"
refused "another integrator" "integrator is pt" "$RF" merge "$T/a.exr" "$T/lt.exr" -o "$T/m.exr"
refused "a half-float film" "not float32" "$RF" merge "$T/a.exr" "$T/half.exr" -o "$T/m.exr"
refused "a Markov-chain render" "not a film rayfilm can merge" "$RF" merge "$T/a.exr" "$T/mlt.exr" -o "$T/m.exr"
refused "a missing film" "no such file" "$RF" merge "$T/a.exr" "$T/none.exr" -o "$T/m.exr"
printf 'not an image' >"$T/junk.exr"
refused "a file that is no EXR" "not a readable OpenEXR file" "$RF" merge "$T/a.exr" "$T/junk.exr" -o "$T/m.exr"
[ -e "$T/m.exr" ] && bad "a refused merge wrote its output" || ok
refused "--part 0/3" "K must be from 1 to N" "$RF" "${P[@]}" --part 0/3 -o "$T/x.exr"
refused "--part 3" "expected K/N" "$RF" "${P[@]}" --part 3 -o "$T/x.exr"
refused "--part of chains" "not split by sample index" "$RF" render "${SCENE[@]}" --integrator mmlt --part 1/2 -o "$T/x.exr"
refused "chains on two devices" "run on one device" "$RF" render "${SCENE[@]}" --integrator pssmlt --device cpu,cpu -o "$T/x.exr"
refused "checkpoints on two devices" "for renders on one device" "$RF" "${P[@]}" --device cpu,cpu --checkpoint "$T/ck" -o "$T/x.exr"
# a merge of merges, and a partial merge, say what they hold
"$RF" merge "$T/a.exr" -o "$T/m1.exr" -q >/dev/null && "$RF" merge "$T/m1.exr" "$T/b.exr" -o "$T/m2.pfm" -q >"$T/s" &&
  grep -q "in 1 range (0-98304)" "$T/s" && ok || bad "a merge of a merged film: $(cat "$T/s")"
"$RF" "${P[@]}" -o "$T/whole.pfm" >/dev/null
same "a merge of a merged film" "$T/whole.pfm" "$T/m2.pfm" --max-rel 1e-5

if command -v mpirun >/dev/null; then
  M=(timeout 120 "${MPIRUN[@]}" -np 2 "$RF")
  "${M[@]}" render "${SCENE[@]}" --integrator pt --checkpoint "$T/ck" -o "$T/x.exr" >/dev/null 2>"$T/err"
  [ $? -ne 0 ] && grep -q "not under MPI" "$T/err" && ok || bad "mpirun with --checkpoint: $(cat "$T/err")"
  "${M[@]}" render "${SCENE[@]}" --integrator mmlt -o "$T/x.exr" >/dev/null 2>"$T/err"
  [ $? -ne 0 ] && grep -q "not split over MPI ranks" "$T/err" && ok || bad "mpirun with mmlt: $(cat "$T/err")"
  [ -e "$T/x.exr" ] && bad "a refused MPI render wrote its output" || ok
  # a rank killed mid-render: mpirun names it, fails, and no image is written
  rm -f "$T/k.exr"
  timeout 120 "${MPIRUN[@]}" -np 2 "$RF" render --scene cornell-box --res 96x64 \
    --spp 100000 --integrator pt --device cpu --threads 1 -q -o "$T/k.exr" >/dev/null 2>"$T/err" &
  mp=$!
  victim=""
  for _ in $(seq 200); do  # the rank-1 process, once it runs
    for p in $(pgrep -f -- "--spp 100000 --integrator pt"); do
      tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1' && victim=$p
    done
    [ -n "$victim" ] && break
    sleep 0.05
  done
  sleep 1
  [ -n "$victim" ] && kill -9 "$victim"
  wait $mp
  rc=$?
  if [ -z "$victim" ]; then bad "no rank 1 to kill"
  elif [ $rc -eq 0 ] || ! grep -q "rank 1" "$T/err" || [ -e "$T/k.exr" ]; then
    bad "a killed rank: mpirun exit $rc, image $(ls "$T"/k.exr 2>/dev/null), $(grep rank "$T/err")"
  else ok; fi
  ls -a "$T" | grep -q rayfilm-partial && bad "a killed MPI render left a partial image" || ok
  # an error before the render, the same on every rank, is said once (mpirun --quiet: its own
  # lines about the exit status left out)
  printf '<scene version="3.0.0">\n<shape type="hair"/>\n</scene>\n' >"$T/hair.xml"
  timeout 120 mpirun --quiet --allow-run-as-root --oversubscribe -x "ASAN_OPTIONS=${ASAN_OPTIONS:-}:detect_leaks=0" \
    -np 2 "$RF" render "$T/hair.xml" -q --no-output >/dev/null 2>"$T/err"
  rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$T/err")" -eq 1 ] && grep -q "hair.xml:2: <shape type=\"hair\">" "$T/err"; then ok; else
    bad "a scene error under mpirun: exit $rc, $(wc -l <"$T/err") lines: $(head -5 "$T/err")"
  fi
  # kill -INT of rank 0, as rank 0 prints it: every rank ends at its next batch and the image
  # of what was done is written (mpirun's Ctrl-C kills the ranks a second later)
  rm -f "$T/i.exr"
  timeout 120 "${MPIRUN[@]}" -np 2 "$RF" render --scene cornell-box --res 96x64 --spp 100000 --integrator pt \
    --device cpu --threads 1 -o "$T/i.exr" >"$T/out" 2>"$T/err" &
  mp=$!
  root=""
  for _ in $(seq 400); do
    root=$(grep -o "kill -INT [0-9]*" "$T/err" | awk '{print $3}')
    [ -n "$root" ] && break
    sleep 0.05
  done
  sleep 1
  [ -n "$root" ] && kill -INT "$root"
  wait $mp
  rc=$?
  if [ -n "$root" ] && [ $rc -eq 130 ] && [ -s "$T/i.exr" ] && "$RF" info "$T/i.exr" | grep -q "rayfilm:stopped: by SIGINT"; then
    ok
  else
    bad "kill -INT of rank 0: exit $rc, pid '$root', image $(ls "$T"/i.exr 2>/dev/null): $(grep -v progress "$T/err" | tail -3)"
  fi
fi

finish split_test
