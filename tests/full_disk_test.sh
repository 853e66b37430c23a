#!/usr/bin/env bash
# An out-of-core render whose disk fills up while it runs stops with one line, exit status
# non-zero, and leaves neither band files nor an image. The disk is a small ext4 file system
# mounted from a file (needs root and loop devices; where it cannot be mounted the test
# reports itself skipped, exit 77, never passed). Usage: full_disk_test.sh PATH_TO_rayfilm
set -u
RF=$1
T=$(mktemp -d)
M="$T/disk"
cleanup() { umount "$M" 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
mkdir -p "$M"
truncate -s 160M "$T/disk.img"
if ! mkfs.ext4 -q -F "$T/disk.img" >/dev/null 2>&1 || ! mount -o loop "$T/disk.img" "$M" 2>/dev/null; then
  echo "SKIP: cannot mount a loop file system here (needs root and /dev/loop*)"
  exit 77
fi
mkdir -p "$M/films" "$M/out" "$M/fill"
"$RF" render --scene cornell-box --integrator lt --res 8192x4096 --samples 1000000 --film-memory 4M \
  --film-dir "$M/films" -o "$M/out/a.exr" >"$T/stdout" 2>"$T/stderr" &
pid=$!
# The film is placed (the disk had room) before "rendering" is printed; then the disk fills.
for _ in $(seq 200); do grep -q "^rayfilm: rendering" "$T/stderr" && break; sleep 0.05; done
dd if=/dev/zero of="$M/fill/x" bs=1M >/dev/null 2>&1
wait $pid
rc=$?
errors=$(grep -c "^rayfilm: error: " "$T/stderr")
if [ "$rc" -ne 0 ] && [ "$rc" -le 125 ] && [ "$errors" -eq 1 ] && [ "$(grep -vc '^progress\|^rayfilm: rendering' "$T/stderr")" -eq 1 ] \
   && grep -q "^rayfilm: error: out-of-core film in $M/films: .*No space left on device" "$T/stderr" \
   && [ -z "$(ls -A "$M/films" "$M/out" | grep -v ':$')" ]; then
  echo "full disk: ok ($(grep error "$T/stderr"))"
  exit 0
fi
echo "FAIL: full disk: rc $rc"; cat "$T/stderr"; ls -la "$M/films" "$M/out"
exit 1
