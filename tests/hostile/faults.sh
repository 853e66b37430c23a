# Class: faults. A thread the system refuses is a one-line error, not an abort; a signal at any
# moment of a command that writes leaves no partial file; partial files that killed processes
# left (SIGKILL: no handler runs) are removed by the next command writing beside them.
host=$(hostname | tr '/-' '__')
(cd "$T/in" && "$RF" render --scene cornell-box --res 1200x1200 --spp 1 --part 1/2 -q -o p1.exr >/dev/null 2>&1 &&
  "$RF" render --scene cornell-box --res 1200x1200 --spp 1 --part 2/2 -q -o p2.exr >/dev/null 2>&1)
snapshot

if [ "$SANITIZED" != 1 ]; then  # (lib.sh: an address-space limit stops AddressSanitizer itself)
  ULIMIT_V=4000000 refused "--threads 1000 under an address-space limit" "cannot start thread" render --scene cornell-box $R --threads 1000 --no-output
  if grep -q "the native device's workers" "$T/stderr"; then ok; else bad "the thread error does not name the pool: $(cat "$T/stderr")"; fi
fi

# A disk that fills while the image or a checkpoint is written (a limit on a file's size, as
# a full disk answers a write): one line, no partial file, no output; a checkpoint that cannot
# be written is a warning, the render goes on, and the exit status says so at the end.
ULIMIT_F=64 refused "the image's write fails (the disk full)" "writing $T/out/big.exr failed" render --scene cornell-box --res 512x512 --spp 1 -q --exr-compression none -o "$T/out/big.exr"
ULIMIT_F=64 refused "merge's write fails (the disk full)" "failed" merge p1.exr p2.exr -o "$T/out/m.exr" --exr-compression none -q
rm -rf "$T/ckf" && mkdir -p "$T/ckf"
(cd "$T/in" && ulimit -f 256 && timeout "$LIMIT" "$RF" render --scene cornell-box --res 256x256 --spp 64 -q --device cpu \
  --checkpoint "$T/ckf/c.ck" --checkpoint-every 0.1 -o "$T/ckf/small.png" >"$T/stdout" 2>"$T/stderr")
rc=$?
if [ $rc -eq 1 ] && grep -q "^rayfilm: warning: checkpoint $T/ckf/c.ck: writing failed" "$T/stderr" &&
  grep -q "^rayfilm: error: the last checkpoint could not be written" "$T/stderr" && [ -s "$T/ckf/small.png" ] &&
  ! ls -A "$T/ckf" | grep -q "rayfilm-"; then ok; else
  bad "a checkpoint that cannot be written: exit $rc, $(ls -A "$T/ckf"): $(head -c 400 "$T/stderr")"
fi

# Stale partial files: this host's of a process that is gone are removed, a live one's kept,
# another host's left alone.
mkdir -p "$T/stale"
touch "$T/stale/.rayfilm-partial-$host-999999999.exr" "$T/stale/.rayfilm-partial-$host-$$.png" \
  "$T/stale/.rayfilm-partial-otherhost-999999999.exr"
works "a render beside stale partial files" render --scene cornell-box $R -o "$T/stale/x.exr"
if [ ! -e "$T/stale/.rayfilm-partial-$host-999999999.exr" ] && [ -e "$T/stale/.rayfilm-partial-$host-$$.png" ] &&
  [ -e "$T/stale/.rayfilm-partial-otherhost-999999999.exr" ]; then ok; else bad "stale partial files: $(ls -A "$T/stale")"; fi
rm -f "$T/stale"/.rayfilm-partial-*
touch "$T/stale/.rayfilm-partial-$host-999999999.pfm"
works "merge beside a stale partial file" merge p1.exr p2.exr -o "$T/stale/m.exr" -q
if [ ! -e "$T/stale/.rayfilm-partial-$host-999999999.pfm" ]; then ok; else bad "merge left a stale partial file"; fi

# merge, convert and a render interrupted at random moments (reading, adding, writing): no
# partial file is left, whatever the moment (SIGINT, SIGTERM, SIGHUP).
RANDOM=7
for k in 1 2 3 4 5 6; do
  rm -rf "$T/cut" && mkdir -p "$T/cut"
  sig=$(echo INT TERM HUP | cut -d' ' -f$((k % 3 + 1)))
  case $((k % 3)) in
    0) (cd "$T/in" && exec "$RF" merge p1.exr p2.exr -o "$T/cut/m.exr" -q) >/dev/null 2>&1 & ;;
    1) (cd "$T/in" && exec "$RF" convert p1.exr "$T/cut/c.png") >/dev/null 2>&1 & ;;
    2) (cd "$T/in" && exec "$RF" render --scene cornell-box --res 1200x1200 --spp 1 -q -o "$T/cut/r.exr") >/dev/null 2>&1 & ;;
  esac
  pid=$!
  sleep "0.$(printf '%03d' $((100 + RANDOM % 800)))"
  kill -"$sig" $pid 2>/dev/null
  wait $pid 2>/dev/null
  if ls -A "$T/cut" | grep -q "rayfilm-partial"; then bad "SIG$sig at a random moment (case $k) left $(ls -A "$T/cut")"; else ok; fi
done
