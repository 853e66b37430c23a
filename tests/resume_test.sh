#!/usr/bin/env bash
# Checkpoints and resume as a user meets them (issue 12): a render killed with SIGKILL at random
# points and resumed from its checkpoint each time gives the image of the uninterrupted render,
# bitwise (same device, same batches: docs/checkpoints.md); SIGINT and SIGTERM write the
# checkpoint and the image and exit 130 and 143; a render resumed with more samples equals one
# rendered with those from the start; damaged and foreign checkpoints are refused with one line.
# Images are compared as PFM files (no metadata): `cmp` is the test of bitwise equality.
# Usage: resume_test.sh PATH_TO_rayfilm
set -u
RF=$1
source "$(dirname "$0")/harness.sh"
RANDOM=12  # fixed kill points

# inode_of FILE: the checkpoint's inode (a new one at every checkpoint: each is renamed into place).
inode_of() { stat -c %i "$1" 2>/dev/null || echo none; }

# await_checkpoint PID OLD: waits until the checkpoint is another file than OLD (a new one was
# written) or PID has ended; at most 30 s. Then a random 0-150 ms more, so that the kill falls
# anywhere in the render's work.
await_checkpoint() {
  local pid=$1 old=$2 i=0
  while [ "$(inode_of "$T/ck")" = "$old" ] && [ $i -lt 1500 ] && kill -0 "$pid" 2>/dev/null; do
    sleep 0.02
    i=$((i + 1))
  done
  sleep "$(printf '0.%03d' $((RANDOM % 150)))"
}

# kill_and_resume NAME KILLS ARGS...: the render of ARGS, killed (SIGKILL) up to KILLS times at
# random points after a checkpoint (at least once) and resumed from it each time, to its end,
# against the render of ARGS without interruption.
kill_and_resume() {
  local name=$1 kills=$2
  shift 2
  rm -f "$T/full.pfm" "$T/part.pfm" "$T/ck"
  "$RF" render "$@" -q -o "$T/full.pfm" >/dev/null 2>"$T/err" || { bad "$name: the full render failed: $(cat "$T/err")"; return; }
  local k=0 done=0
  while [ $done -eq 0 ]; do
    local before
    before=$(inode_of "$T/ck")
    if [ -f "$T/ck" ]; then
      "$RF" render --resume "$T/ck" >"$T/out" 2>"$T/err" &
    else
      "$RF" render "$@" -q -o "$T/part.pfm" --checkpoint "$T/ck" --checkpoint-every 0.1 >"$T/out" 2>"$T/err" &
    fi
    local pid=$!
    if [ $k -lt "$kills" ]; then
      await_checkpoint $pid "$before"
      kill -9 $pid 2>/dev/null && k=$((k + 1))
    fi
    wait $pid 2>/dev/null && done=1
  done
  if [ $k -eq 0 ]; then bad "$name: the render ended before it could be killed (too short a render?)"; return; fi
  if cmp -s "$T/full.pfm" "$T/part.pfm"; then ok; else bad "$name: killed $k times, the resumed image differs"; fi
}

# Each about 2 s uninterrupted on a 2-core machine, on the native device (PoCL's below).
kill_and_resume "pt" 3 --scene cornell-box --res 128x128 --spp 96 --device cpu
kill_and_resume "ibpt" 2 --scene cornell-box --res 96x96 --spp 64 --integrator ibpt --device cpu
kill_and_resume "mmlt" 2 --scene cornell-box --res 128x128 --spp 64 --integrator mmlt --device cpu

# stopped_and_resumed NAME ARGS...: the render interrupted (SIGINT) once its first checkpoint is
# written, then resumed, against the uninterrupted one (the other integrators; PoCL's device).
stopped_and_resumed() {
  local name=$1
  shift
  rm -f "$T/full.pfm" "$T/part.pfm" "$T/ck"
  "$RF" render "$@" -q -o "$T/full.pfm" >/dev/null 2>&1
  "$RF" render "$@" -q -o "$T/part.pfm" --checkpoint "$T/ck" --checkpoint-every 0.1 >/dev/null 2>"$T/err" &
  local pid=$!
  await_checkpoint $pid none
  kill -INT $pid 2>/dev/null
  wait $pid
  "$RF" render --resume "$T/ck" >"$T/out" 2>&1
  if ! grep -q "resumed  *from.*[1-9][0-9]* samples done before, [1-9]" "$T/out"; then
    bad "$name: not stopped early enough to test a resume: $(grep resumed "$T/out")"
    return
  fi
  if cmp -s "$T/full.pfm" "$T/part.pfm"; then ok; else bad "$name: the resumed image differs"; fi
}
stopped_and_resumed "lt" --scene cornell-box --res 96x96 --spp 48 --integrator lt --device cpu
stopped_and_resumed "pssmlt" --scene cornell-box --res 96x96 --spp 48 --integrator pssmlt --device cpu
if "$RF" devices 2>/dev/null | grep -q '^\[1\]'; then
  stopped_and_resumed "ibpt on OpenCL device 1" --scene cornell-box --res 96x96 --spp 24 --integrator ibpt --device 1
fi

# More samples on resume: 16 spp, then resumed to 32, equals 32 from the start.
rm -f "$T/ck" "$T/a.pfm" "$T/b.pfm"
B="--scene cornell-box --res 64x64 --device cpu -q"
"$RF" render $B --spp 32 -o "$T/b.pfm" >/dev/null
"$RF" render $B --spp 16 -o "$T/a.pfm" --checkpoint "$T/ck" >/dev/null
"$RF" render --resume "$T/ck" --spp 32 >/dev/null 2>"$T/err"
if cmp -s "$T/a.pfm" "$T/b.pfm"; then ok; else bad "resumed to more samples: differs ($(cat "$T/err"))"; fi

# SIGINT and SIGTERM: the checkpoint and the image of what was done, exit 130 and 143; then
# the resume completes the render.
"$RF" render $B --res 128x128 --spp 64 -o "$T/full.pfm" >/dev/null
for sig in INT TERM; do
  rm -f "$T/ck" "$T/part.pfm"
  "$RF" render $B --res 128x128 --spp 64 -o "$T/part.pfm" --checkpoint "$T/ck" --checkpoint-every 0.1 >/dev/null 2>&1 &
  pid=$!
  await_checkpoint $pid none
  kill -$sig $pid
  wait $pid
  rc=$?
  want=$([ $sig = INT ] && echo 130 || echo 143)
  if [ $rc -ne "$want" ] || [ ! -f "$T/ck" ] || [ ! -f "$T/part.pfm" ]; then
    bad "SIG$sig: exit $rc (want $want), files: $(ls "$T")"
    continue
  fi
  "$RF" render --resume "$T/ck" >/dev/null 2>&1
  if cmp -s "$T/full.pfm" "$T/part.pfm"; then ok; else bad "SIG$sig then resume: differs"; fi
done

# A checkpoint's temporary file left by a killed process is removed by the next render that
# checkpoints there (those of live processes are not).
host=$(hostname | tr '/-' '__')
touch "$T/.rayfilm-checkpoint-$host-999999999.tmp" "$T/.rayfilm-checkpoint-$host-$$.tmp"
"$RF" render $B --spp 1 -o "$T/x.pfm" --checkpoint "$T/ck2" >/dev/null
if [ -e "$T/.rayfilm-checkpoint-$host-999999999.tmp" ] || [ ! -e "$T/.rayfilm-checkpoint-$host-$$.tmp" ]; then
  bad "stale temporary files: $(ls -A "$T")"
else
  ok
fi
rm -f "$T"/.rayfilm-checkpoint-*

# Refused checkpoints: one line, exit 2, nothing written.
expect_refused() {
  local name=$1 want=$2
  shift 2
  rm -rf "$T/out"
  mkdir -p "$T/out"
  "$RF" "$@" >/dev/null 2>"$T/stderr"
  local rc=$?
  if [ $rc -ne 2 ]; then bad "$name: exit $rc: $(cat "$T/stderr")"; return; fi
  if [ "$(wc -l <"$T/stderr")" -ne 1 ] || ! grep -q "^rayfilm: error: .*$want" "$T/stderr"; then
    bad "$name: stderr: $(cat "$T/stderr")"
    return
  fi
  if [ -n "$(ls -A "$T/out")" ]; then bad "$name: wrote $(ls -A "$T/out")"; return; fi
  ok
}
rm -f "$T/ck"
"$RF" render $B --spp 4 -o "$T/ck.pfm" --checkpoint "$T/ck" >/dev/null
size=$(stat -c %s "$T/ck")
head -c $((size - 1)) "$T/ck" >"$T/cut"
expect_refused "a truncated checkpoint" "truncated" render --resume "$T/cut" -o "$T/out/a.exr"
cp "$T/ck" "$T/flip"
printf '\x55' | dd of="$T/flip" bs=1 seek=$((size / 2)) conv=notrunc 2>/dev/null
expect_refused "a corrupt checkpoint" "checksum" render --resume "$T/flip" -o "$T/out/a.exr"
printf 'RFCHKPT\n' >"$T/short"
expect_refused "a cut header" "too short" render --resume "$T/short" -o "$T/out/a.exr"
expect_refused "not a checkpoint" "not a rayfilm checkpoint" render --resume "$RF" -o "$T/out/a.exr"
expect_refused "a directory" "is a directory" render --resume "$T" -o "$T/out/a.exr"
expect_refused "another max depth" "max_depth: the checkpoint has 6, this render 3" \
  render $B --spp 4 --max-depth 3 --resume "$T/ck" -o "$T/out/a.exr"
expect_refused "another scene" "scene: the checkpoint has" \
  render --scene cornell-teapot --res 64x64 --spp 4 -q --resume "$T/ck" -o "$T/out/a.exr"
expect_refused "fewer samples than it holds" "more than the" render --resume "$T/ck" --spp 2 -o "$T/out/a.exr"
LC_ALL=C sed 's/version 1$/version 9/' "$T/ck" >"$T/v9"
expect_refused "another format version" "another version of rayfilm" render --resume "$T/v9" -o "$T/out/a.exr"
expect_refused "--checkpoint-every without --checkpoint" "needs --checkpoint" \
  render $B --spp 4 --checkpoint-every 1m -o "$T/out/a.exr"
expect_refused "--checkpoint with the device film" "host film" \
  render $B --spp 4 --film device --checkpoint "$T/out/ck" -o "$T/out/a.exr"
expect_refused "--checkpoint in a missing directory" "does not exist" \
  render $B --spp 4 --checkpoint "$T/out/no/ck" -o "$T/out/a.exr"
expect_refused "--checkpoint-every 0" "more than 0" \
  render $B --spp 4 --checkpoint "$T/out/ck" --checkpoint-every 0 -o "$T/out/a.exr"

finish resume_test
