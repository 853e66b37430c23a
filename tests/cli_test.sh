#!/usr/bin/env bash
# The rayfilm command as a user meets it: help, devices, a small render to each format, and
# bad input, which must give exactly one line on stderr, a non-zero exit, no crash and no
# output file. Usage: cli_test.sh PATH_TO_rayfilm
set -u
RF=$1
source "$(dirname "$0")/harness.sh"

# expect_error NAME ARGS... : one stderr line starting "rayfilm: error:", exit in 1..125, no file in $T/out
expect_error() {
  local name=$1
  shift
  rm -rf "$T/out"
  mkdir -p "$T/out"
  "$RF" "$@" >"$T/stdout" 2>"$T/stderr"
  local rc=$?
  local lines
  lines=$(wc -l <"$T/stderr")
  if [ "$rc" -eq 0 ] || [ "$rc" -gt 125 ]; then bad "$name: exit code $rc"; return; fi
  if [ "$lines" -ne 1 ]; then bad "$name: $lines stderr lines:"; cat "$T/stderr"; return; fi
  if ! grep -q '^rayfilm: error: ' "$T/stderr"; then bad "$name: stderr is not an error line: $(cat "$T/stderr")"; return; fi
  if [ -n "$(ls -A "$T/out")" ]; then bad "$name: left files: $(ls "$T/out")"; return; fi
  ok
}

R="render --scene cornell-box --res 32x32 --spp 1 -q"
expect_error "missing scene file" render "$T/nope.xml" -o "$T/out/a.exr"
expect_error "unknown --scene" render --scene nosuch -o "$T/out/a.exr"
expect_error "--res 0x0" $R --res 0x0 -o "$T/out/a.exr"
expect_error "--res 70000x10" $R --res 70000x10 -o "$T/out/a.exr"
expect_error "--res 65536x1" $R --res 65536x1 -o "$T/out/a.exr"
expect_error "--res garbage" $R --res 12by5 -o "$T/out/a.exr"
expect_error "--res negative" $R --res -5x5 -o "$T/out/a.exr"
expect_error "--spp 0" $R --spp 0 -o "$T/out/a.exr"
expect_error "--samples 0" render --scene cornell-box --samples 0 -o "$T/out/a.exr"
expect_error "--spp and --samples" render --scene cornell-box --spp 1 --samples 10 -o "$T/out/a.exr"
expect_error "--spp not a number" $R --spp many -o "$T/out/a.exr"
expect_error "unknown device" $R --device 99 -o "$T/out/a.exr"
expect_error "unknown device name" $R --device no-such-gpu -o "$T/out/a.exr"
expect_error "output dir missing" $R -o "$T/out/missing/a.exr"
expect_error "png dir missing" $R -o "$T/out/a.exr" --png "$T/out/missing/a.png"
expect_error "unknown output format" $R -o "$T/out/a.tiff"
expect_error "unknown integrator" $R --integrator magic -o "$T/out/a.exr"
expect_error "unknown film" $R --film gpu -o "$T/out/a.exr"
expect_error "lt with --no-morton" $R --integrator lt --no-morton -o "$T/out/a.exr"
expect_error "lt with --image-sampler" $R --integrator lt --image-sampler random -o "$T/out/a.exr"
expect_error "discard with output" $R --film discard -o "$T/out/a.exr"
expect_error "max depth 0" $R --max-depth 0 -o "$T/out/a.exr"
expect_error "staging 0" $R --staging-buffers 0 -o "$T/out/a.exr"
expect_error "batch too large" $R --batch 100000000 -o "$T/out/a.exr"
expect_error "unknown flag" $R --frobnicate -o "$T/out/a.exr"
# numbers and values as a shell script can get them wrong (issue 12's catalog)
expect_error "--spp -1 (no wrap to 2^64-1)" $R --spp -1 -o "$T/out/a.exr"
expect_error "--samples -5" render --scene cornell-box --samples -5 -o "$T/out/a.exr"
expect_error "--spp 2^64" $R --spp 18446744073709551616 -o "$T/out/a.exr"
expect_error "--spp x W x H past 2^64" render --scene cornell-box --res 32x32 --spp 18014398509481984 -q -o "$T/out/a.exr"
expect_error "--spp in hex" $R --spp 0x4 -o "$T/out/a.exr"
expect_error "--seed 2^32" $R --seed 4294967296 -o "$T/out/a.exr"
expect_error "--max-depth -2" $R --max-depth -2 -o "$T/out/a.exr"
expect_error "--exposure nan" $R --exposure nan -o "$T/out/a.exr"
expect_error "--exposure inf" $R --exposure inf -o "$T/out/a.exr"
expect_error "--res empty" render --scene cornell-box --spp 1 -q --res "" -o "$T/out/a.exr"
expect_error "--device empty" $R --device "" -o "$T/out/a.exr"
expect_error "--device past 2^64" $R --device 99999999999999999999999 -o "$T/out/a.exr"
# files that are not files: a FIFO would block the reader forever, a directory said "does not exist"
mkfifo "$T/fifo.xml"
printf '<scene version="3.0.0">\n<include filename="fifo.xml"/>\n</scene>\n' > "$T/inc_fifo.xml"
mkdir -p "$T/dir_scene.xml"
for case in "$T/fifo.xml:is not a regular file" "$T/inc_fifo.xml:inc_fifo.xml:2: <include>: file fifo.xml is not a regular file" "$T/dir_scene.xml:is a directory"; do
  f=${case%%:*}
  want=${case#*:}
  timeout 20 "$RF" render "$f" -q --no-output >"$T/stdout" 2>"$T/stderr"
  rc=$?
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 124 ] && [ "$(wc -l <"$T/stderr")" -eq 1 ] && grep -qF "$want" "$T/stderr"; then ok; else
    bad "$(basename "$f"): exit $rc, stderr: $(cat "$T/stderr")"
  fi
done
# output paths that cannot be written are refused before the render
mkdir -p "$T/out/dir.exr"
expect_error_keep() {  # as expect_error, for cases that put their own files in $T/out first
  local name=$1
  shift
  "$RF" "$@" >"$T/stdout" 2>"$T/stderr"
  local rc=$?
  if [ "$rc" -eq 0 ] || [ "$rc" -gt 125 ]; then bad "$name: exit code $rc"; return; fi
  if [ "$(wc -l <"$T/stderr")" -ne 1 ] || ! grep -q '^rayfilm: error: ' "$T/stderr"; then
    bad "$name: stderr: $(cat "$T/stderr")"
    return
  fi
  ok
}
expect_error_keep "-o names a directory" $R -o "$T/out/dir.exr"
if [ "$(ls -A "$T/out")" = "dir.exr" ] && [ -z "$(ls -A "$T/out/dir.exr")" ]; then ok; else bad "-o directory: left $(ls -A "$T/out")"; fi
expect_error "-o in /proc" $R -o /proc/rayfilm-test.exr
expect_error "-o name past NAME_MAX" $R -o "$T/out/$(printf 'a%.0s' $(seq 1 252)).exr"
expect_error "--png in /proc after a good -o" $R -o "$T/out/a.exr" --png /proc/rayfilm-test.png
long="$T/out/$(printf 'b%.0s' $(seq 1 245)).exr"  # 249 bytes: fits, with no room for a suffix
if "$RF" $R -o "$long" >/dev/null 2>&1 && [ -f "$long" ] && [ "$(ls -A "$T/out" | wc -l)" -eq 1 ]; then ok; else
  bad "a name near NAME_MAX: $(ls -A "$T/out")"
fi
rm -rf "$T/out"
expect_error "no subcommand"
printf '<scene version="3.0.0">\n<shape type="hair"/>\n</scene>\n' > "$T/bad.xml"
expect_error "unsupported element in a scene file" render "$T/bad.xml" -o "$T/out/a.exr"
if grep -q "bad.xml:2:" "$T/stderr"; then ok; else bad "scene error lacks file:line: $(cat "$T/stderr")"; fi
expect_error "unknown scene file format" render "$T/stdout" -o "$T/out/a.exr"
expect_error "-D without name=value" render --scene cornell-box -D novalue -o "$T/out/a.exr"
expect_error "device film too large" render --scene cornell-box --res 65535x65535 --samples 10 --film device -q -o "$T/out/a.exr"

expect_error "unknown --filter" $R --filter mitchell -o "$T/out/a.exr"
expect_error "--max-depth -2" $R --max-depth -2 -o "$T/out/a.exr"
# Broken meshes, rendered directly and through a scene file: one located line, no crash.
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n' > "$T/bad.ply"
expect_error "mesh index out of range" render "$T/bad.ply" --res 8x8 --spp 1 -o "$T/out/a.exr"
if grep -q "bad.ply: mesh $T/bad.ply: face 0 has vertex index 9, out of range for 3 vertices" "$T/stderr"; then ok; else bad "mesh error: $(cat "$T/stderr")"; fi
head -c 200 "$T/bad.ply" > "$T/cut.ply"
printf '<scene version="3.0.0">\n<sensor type="perspective"/>\n<shape type="ply">\n<string name="filename" value="cut.ply"/>\n</shape>\n</scene>\n' > "$T/cutmesh.xml"
expect_error "truncated mesh in a scene" render "$T/cutmesh.xml" -o "$T/out/a.exr"
if grep -q "cutmesh.xml:3: mesh" "$T/stderr"; then ok; else bad "truncated mesh error lacks file:line: $(cat "$T/stderr")"; fi
printf '<scene version="3.0.0">\n<default name="spp" value="1"/>\n</scene>\n' > "$T/nodefine.xml"
expect_error "-D that the scene does not use" render "$T/nodefine.xml" -D sppp=3 -o "$T/out/a.exr"

# Without any OpenCL platform (ocl-icd reads its vendor list from OCL_ICD_VENDORS: an empty
# directory means none) the native CPU device is all there is, and renders.
mkdir -p "$T/novendors"
export OCL_ICD_VENDORS="$T/novendors"
if "$RF" devices >"$T/stdout" 2>"$T/stderr" && [ "$(grep -c '^\[' "$T/stdout")" -eq 1 ] && grep -q "(--device cpu)" "$T/stdout"; then ok; else bad "devices without OpenCL: $(cat "$T/stdout" "$T/stderr")"; fi
if "$RF" $R -o "$T/out/nocl.exr" >"$T/stdout" 2>"$T/stderr" && [ -s "$T/out/nocl.exr" ] && grep -q "device  *cpu: " "$T/stdout"; then ok; else bad "render without OpenCL: $(cat "$T/stderr")"; fi
expect_error "--device 1 without OpenCL" $R --device 1 -o "$T/out/a.exr"
unset OCL_ICD_VENDORS

# A good render writes each format, atomically (no partial files left beside them).
mkdir -p "$T/good"
if "$RF" $R -o "$T/good/a.exr" --png "$T/good/a.png" >"$T/stdout" 2>"$T/stderr" && [ -s "$T/good/a.exr" ] && [ -s "$T/good/a.png" ]; then ok; else bad "render to exr+png"; cat "$T/stderr"; fi
if "$RF" $R -o "$T/good/a.pfm" >/dev/null 2>&1 && head -c 2 "$T/good/a.pfm" | grep -q PF; then ok; else bad "render to pfm"; fi
SCN=$(cd "$(dirname "$0")/scenes" && pwd)
if "$RF" render "$SCN/cbox.xml" -D spp=1 -D res=16 -q -o "$T/good/cbox.exr" >/dev/null 2>"$T/stderr" && [ -s "$T/good/cbox.exr" ]; then ok; else bad "render a Mitsuba scene file"; cat "$T/stderr"; fi
if "$RF" render "$SCN/tetra.obj" --res 16x16 --spp 1 -q -o "$T/good/tetra.png" >/dev/null 2>"$T/stderr" && [ -s "$T/good/tetra.png" ]; then ok; else bad "render an OBJ directly"; cat "$T/stderr"; fi
for integ in lt ibpt; do
  if "$RF" $R --integrator $integ -o "$T/good/$integ.exr" >/dev/null 2>&1 && [ -s "$T/good/$integ.exr" ]; then ok; else bad "render with $integ"; fi
done
if [ "$(ls "$T/good" | grep -c partial)" -eq 0 ]; then ok; else bad "partial files left"; fi
if grep -q "M samples/s" "$T/stdout" && grep -q "time split" "$T/stdout" && grep -q "device memory" "$T/stdout"; then ok; else bad "summary lacks throughput/time split/memory"; cat "$T/stdout"; fi

# Warnings (a definition nothing uses) are printed, once, and the render goes on; unlimited
# depth and a filter on the command line are accepted.
printf '<scene version="2.1.0">\n<sensor type="perspective"/>\n<shape type="cube"/>\n<bsdf type="diffuse" id="spare"/>\n</scene>\n' > "$T/warn.xml"
if "$RF" render "$T/warn.xml" --res 8x8 --spp 1 --max-depth -1 --rr-depth 2 --filter tent -o "$T/good/warn.exr" >/dev/null 2>"$T/stderr" && [ -s "$T/good/warn.exr" ] \
   && [ "$(grep -c 'rayfilm: warning: .*warn.xml:4: <bsdf type="diffuse" id="spare">: skipped, nothing refers to it' "$T/stderr")" -eq 1 ]; then ok; else bad "warning line: $(cat "$T/stderr")"; fi

# Progress goes to stderr as plain lines when it is not a terminal.
"$RF" render --scene cornell-box --res 32x32 --spp 1 --no-output 2>"$T/stderr" >/dev/null
if grep -q "^progress: 100.0%" "$T/stderr"; then ok; else bad "no plain progress line"; cat "$T/stderr"; fi

# Help and devices.
if "$RF" --help | grep -q "render" && "$RF" render --help | grep -q -- "--film"; then ok; else bad "help"; fi
if "$RF" devices | grep -q "threads, .*Embree"; then ok; else bad "devices listing lacks the native device"; fi
if "$RF" devices | grep -q "compute units"; then ok; else bad "devices listing lacks the OpenCL device"; fi
# --threads: the native device's worker count, checked; refused for an OpenCL device.
if "$RF" $R --device cpu --threads 1 -o "$T/out/t1.exr" >"$T/stdout" 2>&1 && grep -q "device .*, 1 thread (" "$T/stdout"; then ok; else bad "--threads 1: $(cat "$T/stdout")"; fi
expect_error "--threads 0" $R --device cpu --threads 0 -o "$T/out/a.exr"
expect_error "--threads on OpenCL" $R --device 1 --threads 2 -o "$T/out/a.exr"
expect_error "--transfer on the native device" $R --device cpu --transfer map -o "$T/out/a.exr"
expect_error "--device with no match" $R --device nosuchdevice -o "$T/out/a.exr"

# The staging memory does not depend on the resolution, up to 16384x16384.
s1=$("$RF" render --scene cornell-box --res 512x512 --samples 1000000 --max-depth 1 --no-output -q | grep "device memory")
s2=$("$RF" render --scene cornell-box --res 16384x16384 --samples 1000000 --max-depth 1 --no-output -q | grep "device memory")
if [ -n "$s1" ] && [ "$s1" = "$s2" ]; then ok; else bad "staging memory differs: '$s1' vs '$s2'"; fi


# Out of core: a film larger than --film-memory renders from bands on disk, to the same image
# as in memory (bitwise: the same additions in the same order), in less memory than the film,
# and leaves nothing in --film-dir.
OOC="render --scene cornell-box --integrator lt --res 8192x4096 --samples 300000 -q"
mkdir -p "$T/films" "$T/ooc"
"$RF" $OOC -o "$T/ooc/mem.pfm" >"$T/stdout_mem" 2>"$T/stderr"
"$RF" $OOC --film-memory 4M --film-dir "$T/films" -o "$T/ooc/disk.pfm" >"$T/stdout_ooc" 2>>"$T/stderr"
if [ -s "$T/ooc/mem.pfm" ] && cmp -s "$T/ooc/mem.pfm" "$T/ooc/disk.pfm"; then ok; else bad "out-of-core image differs: $(cat "$T/stderr")"; fi
rm -f "$T/ooc/mem.pfm" "$T/ooc/disk.pfm"
peak() { sed -n 's/.*peak resident \([0-9]*\) MiB.*/\1/p' "$1"; }
if grep -q "film  *out of core" "$T/stdout_ooc" && grep -q "film  *in memory" "$T/stdout_mem" \
   && grep -q "MiB on disk at most" "$T/stdout_ooc" \
   && [ "$(peak "$T/stdout_ooc")" -lt 512 ] && [ "$(peak "$T/stdout_mem")" -gt 512 ]; then ok
else bad "out-of-core memory: in memory $(peak "$T/stdout_mem") MiB, out of core $(peak "$T/stdout_ooc") MiB for a 512 MiB film"; fi
if [ -z "$(ls -A "$T/films")" ]; then ok; else bad "band files left: $(ls -A "$T/films")"; fi
# A film that fits nowhere is refused before rendering, with what it needs and what there is.
if [ -d /dev/shm ] && [ "$(stat -f -c %T /dev/shm)" = tmpfs ]; then
  expect_error "out-of-core film on a tmpfs" render --scene cornell-box --res 8192x8192 --spp 1 --film-memory 16M --film-dir /dev/shm -o "$T/out/a.exr"
  if grep -q "needs 1.00 GiB in memory, more than the 16.0 MiB it may use (--film-memory).*tmpfs" "$T/stderr"; then ok; else bad "placement message: $(cat "$T/stderr")"; fi
fi
expect_error "--film-memory garbage" $R --film-memory lots -o "$T/out/a.exr"
expect_error "--film-dir missing" render --scene cornell-box --res 4096x4096 --spp 1 --film-memory 16M --film-dir "$T/nowhere" -o "$T/out/a.exr"
expect_error "--film-memory too small for a row" render --scene cornell-box --res 65535x64 --spp 1 --film-memory 64K --film-dir "$T/films" -o "$T/out/a.exr"
expect_error "--film-threads 0" $R --film-threads 0 -o "$T/out/a.exr"
if grep -q -- "--film-threads must be between 1 and 4096" "$T/stderr"; then ok; else bad "--film-threads message: $(cat "$T/stderr")"; fi
expect_error "--exr-compression unknown" $R --exr-compression lzma -o "$T/out/a.exr"
expect_error "--exr-half with a png" $R --exr-half -o "$T/out/a.png"
# A write that fails mid-render (a file-size limit stands in for a full disk; full_disk_test.sh
# fills a real one) stops with one line and leaves neither band files nor an image.
rm -rf "$T/out" && mkdir -p "$T/out"
( ulimit -f 4; exec "$RF" $OOC --film-memory 4M --film-dir "$T/films" -o "$T/out/a.exr" ) >"$T/stdout" 2>"$T/stderr"
rc=$?
if [ "$rc" -ne 0 ] && [ "$rc" -le 125 ] && [ "$(wc -l <"$T/stderr")" -eq 1 ] && grep -q "^rayfilm: error: out-of-core film in $T/films: writing records failed" "$T/stderr" \
   && [ -z "$(ls -A "$T/out" "$T/films" | grep -v ':$')" ]; then ok
else bad "failed band write: rc $rc, $(cat "$T/stderr"), left: $(ls -A "$T/out" "$T/films")"; fi
# EXR options: half and another compression are what the file says.
if "$RF" $R --exr-half --exr-compression piz -o "$T/good/h.exr" >/dev/null 2>&1 && [ -s "$T/good/h.exr" ]; then ok; else bad "--exr-half --exr-compression piz"; fi

# Markov chains: their options are checked before anything renders, the scene file's
# <integrator type="pssmlt|mmlt"> parameters are read, and the summary reports the chains.
expect_error "--chains with pt" $R --chains 64 -o "$T/out/a.exr"
expect_error "--large-step with ibpt" $R --integrator ibpt --large-step 0.5 -o "$T/out/a.exr"
expect_error "pssmlt with unlimited depth" $R --integrator pssmlt --max-depth -1 -o "$T/out/a.exr"
if grep -q -- "--max-depth must be at most 32" "$T/stderr"; then ok; else bad "pssmlt depth message: $(cat "$T/stderr")"; fi
expect_error "pssmlt with too many chains" $R --integrator pssmlt --chains 1000000 -o "$T/out/a.exr"
if grep -q "chains fit the 16 MiB staging limit" "$T/stderr"; then ok; else bad "--chains message: $(cat "$T/stderr")"; fi
expect_error "mmlt --large-step 2" $R --integrator mmlt --large-step 2 -o "$T/out/a.exr"
expect_error "mmlt --chains 0" $R --integrator mmlt --chains 0 -o "$T/out/a.exr"
expect_error "mmlt --bootstrap-samples too many" $R --integrator mmlt --bootstrap-samples 100000000000 -o "$T/out/a.exr"
expect_error "pssmlt --batch" $R --integrator pssmlt --batch 1024 -o "$T/out/a.exr"
expect_error "pssmlt --no-morton" $R --integrator pssmlt --no-morton -o "$T/out/a.exr"
printf '<scene version="3.0.0">\n<integrator type="mmlt">\n<float name="large_step_probability" value="1.5"/>\n</integrator>\n<shape type="cube"/>\n</scene>\n' > "$T/badmlt.xml"
expect_error "bad large_step_probability in a scene file" render "$T/badmlt.xml" -o "$T/out/a.exr"
if grep -q "badmlt.xml:2: .*large_step_probability must be between 0 and 1" "$T/stderr"; then ok; else bad "mlt scene error: $(cat "$T/stderr")"; fi
printf '<scene version="3.0.0">\n<integrator type="pssmlt">\n<integer name="max_depth" value="4"/>\n<float name="large_step_probability" value="0.5"/>\n<integer name="chains" value="64"/>\n<integer name="bootstrap_samples" value="1000"/>\n</integrator>\n<sensor type="perspective"><transform name="to_world"><lookat origin="0, 0, -4" target="0, 0, 0" up="0, 1, 0"/></transform></sensor>\n<shape type="sphere"><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>\n</scene>\n' > "$T/mlt.xml"
for dev in cpu 1; do
  if "$RF" render "$T/mlt.xml" --res 16x16 --spp 4 --device $dev -o "$T/good/mlt$dev.exr" >"$T/stdout" 2>"$T/stderr" && [ -s "$T/good/mlt$dev.exr" ] \
     && grep -q "integrator      pssmlt, max depth 4, .*large steps 0.50" "$T/stdout" && grep -q "chains          64 chains x 16 steps = 1024 mutations" "$T/stdout" \
     && grep -q "b = .*1000 bootstrap samples" "$T/stdout" && grep -q "acceptance      large steps" "$T/stdout" && grep -q "M mutations/s" "$T/stdout"; then ok
  else bad "pssmlt from a scene file on $dev: $(cat "$T/stdout" "$T/stderr")"; fi
done

# Nothing reaches the camera (inside the sphere, whose emitting side faces out): no chain can
# start, the render says so and writes its black image.
sed 's|<lookat origin="0, 0, -4"|<lookat origin="0, 0, -0.5"|' "$T/mlt.xml" > "$T/mltdark.xml"
if "$RF" render "$T/mltdark.xml" --res 16x16 --spp 4 --device cpu -o "$T/good/dark.exr" >"$T/stdout" 2>"$T/stderr" && [ -s "$T/good/dark.exr" ] \
   && grep -q "none started: no bootstrap sample reached the camera" "$T/stdout"; then ok; else bad "pssmlt in the dark: $(cat "$T/stdout" "$T/stderr")"; fi

# Interrupts and time budgets lose nothing: SIGINT and SIGTERM write the image of the batches done
# and exit 130 and 143; a second SIGINT aborts at once without leaving a partial file; --time and
# a scene's timeout stop with exit 0. Each signal is sent once the render has started (its
# "rendering" line, polled for, not slept for): the batches in flight then finish.
mkdir -p "$T/sig"
long="render --scene cornell-box --res 128x128 --spp 1000000 --device cpu"
# rendering PID FILE: waits (at most 60 s) until FILE, the render's stderr, says it renders
rendering() {
  for _ in $(seq 1200); do
    grep -q "^rayfilm: rendering" "$2" 2>/dev/null && return 0
    kill -0 "$1" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}
for sig in INT TERM; do
  "$RF" $long -o "$T/sig/$sig.exr" >"$T/stdout" 2>"$T/stderr" &
  pid=$!
  rendering $pid "$T/stderr"
  kill -$sig $pid
  wait $pid
  rc=$?
  want=$([ $sig = INT ] && echo 130 || echo 143)
  if [ "$rc" -eq "$want" ] && [ -s "$T/sig/$sig.exr" ] && grep -q "samples  " "$T/stdout" && grep -q "interrupted" "$T/stderr"; then ok; else
    bad "SIG$sig: exit $rc (want $want), files: $(ls -A "$T/sig"), stderr: $(cat "$T/stderr")"
  fi
done
"$RF" $long --png "$T/sig/twice.png" -o "$T/sig/twice.exr" >/dev/null 2>"$T/stderr" &
pid=$!
rendering $pid "$T/stderr"
kill -INT $pid
kill -INT $pid
wait $pid
rc=$?
if [ "$rc" -eq 130 ] && [ -z "$(ls -A "$T/sig" | grep -v -e '^INT.exr$' -e '^TERM.exr$' -e '^twice')" ] && [ -z "$(ls -A "$T/sig" | grep partial)" ]; then ok; else
  bad "a second SIGINT: exit $rc, files: $(ls -A "$T/sig")"
fi
if timeout 300 "$RF" $long --time 1.5 -o "$T/sig/time.exr" >"$T/stdout" 2>"$T/stderr" && [ -s "$T/sig/time.exr" ] \
   && grep -q "stopped by the time budget" "$T/stderr"; then ok; else bad "--time 1.5: $(cat "$T/stderr")"; fi
sed 's|<integer name="max_depth" value="4"/>|<integer name="max_depth" value="4"/><float name="timeout" value="1"/>|' "$T/mlt.xml" > "$T/timeout.xml"
if "$RF" render "$T/timeout.xml" --res 64x64 --spp 1000000 --device cpu -o "$T/sig/timeout.exr" >"$T/stdout" 2>"$T/stderr" && [ -s "$T/sig/timeout.exr" ] \
   && grep -q "stopped by the time budget" "$T/stderr"; then ok; else bad "a scene's timeout: $(cat "$T/stdout" "$T/stderr")"; fi
expect_error "--time 0" $R --time 0 -o "$T/out/a.exr"
expect_error "--time 5x" $R --time 5x -o "$T/out/a.exr"

# the image tools: diff of an image with itself is exact zeros, convert keeps EXR values and
# metadata, info shows rayfilm's attributes; bad input is one line
mkdir -p "$T/img"
"$RF" $R -o "$T/img/a.exr" >/dev/null && "$RF" $R --seed 3 -o "$T/img/b.exr" >/dev/null
"$RF" render --scene cornell-box --res 16x16 --spp 1 -q -o "$T/img/small.exr" >/dev/null
if "$RF" diff "$T/img/a.exr" "$T/img/a.exr" >"$T/stdout" && grep -q "mean absolute 0, RMSE 0, relative MSE 0" "$T/stdout" &&
  grep -q "differing       0 of 3072 values" "$T/stdout"; then ok; else bad "diff of an image with itself: $(cat "$T/stdout")"; fi
if "$RF" diff "$T/img/a.exr" "$T/img/b.exr" --error-image "$T/img/err.png" >"$T/stdout" && [ -s "$T/img/err.png" ] &&
  ! grep -q "relative MSE 0$" "$T/stdout"; then ok; else bad "diff of two seeds: $(cat "$T/stdout")"; fi
"$RF" diff "$T/img/a.exr" "$T/img/b.exr" --fail-above 1e-9 >/dev/null 2>&1 && bad "diff --fail-above passed two seeds" || ok
if "$RF" convert "$T/img/a.exr" "$T/img/c.pfm" && "$RF" convert "$T/img/c.pfm" "$T/img/c.exr" &&
  "$RF" diff "$T/img/c.exr" "$T/img/a.exr" | grep -q "differing       0 of"; then ok; else bad "convert exr -> pfm -> exr changed values"; fi
"$RF" convert "$T/img/a.exr" "$T/img/a.png" --exposure 1 && [ -s "$T/img/a.png" ] && ok || bad "convert to png"
if "$RF" info "$T/img/a.exr" >"$T/stdout" && grep -q "OpenEXR, 32x32" "$T/stdout" && grep -q "rayfilm:samples: 1024" "$T/stdout"
then ok; else bad "info: $(cat "$T/stdout")"; fi
expect_error "diff of different sizes" diff "$T/img/a.exr" "$T/img/small.exr"
expect_error "diff of a missing file" diff "$T/img/a.exr" "$T/img/none.exr"
printf 'PF\n4 4\n-1\nshort' >"$T/img/short.pfm"
expect_error "diff of a truncated PFM" diff "$T/img/a.exr" "$T/img/short.pfm"
expect_error "convert to an unknown format" convert "$T/img/a.exr" "$T/out/a.tiff"
expect_error "convert --exr-half to png" convert "$T/img/a.exr" "$T/out/a.png" --exr-half
expect_error "info of a missing file" info "$T/img/none.exr"
# fuzz_image's finding: a 4 KB EXR declaring 3014720x7937 pixels is refused from its header,
# before OpenEXR sizes its buffers by it (the fuzz input's first byte chooses the format)
tail -c +2 "$(dirname "$0")/fuzz/regressions/image/exr-3014720-wide" >"$T/img/wide.exr"
expect_error "info of an EXR declaring 3014720x7937 pixels" info "$T/img/wide.exr"
expect_error "merge of an EXR declaring 3014720x7937 pixels" merge "$T/img/wide.exr" -o "$T/out/m.exr"
grep -q "declares 3014720x7937 pixels" "$T/stderr" && ok || bad "the wide EXR's message: $(cat "$T/stderr")"

finish cli
