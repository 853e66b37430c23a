# lib.sh: what the hostile-input suite's classes share (README.md here). Sourced by run.sh
# with RF (the rayfilm command) and CASES (a folder of inputs the class may use) set.
#
# Every case names what it expects: a refusal (one line "rayfilm: error: ...", an exit status
# from 1 to 125, no file created in $T/out, and the inputs under $T/in untouched), a located
# warning and a render, or a render. Every command runs under a time limit: a hang is a failure.
set -u
source "$(dirname "${BASH_SOURCE[0]}")/../harness.sh"
mkdir -p "$T/in" "$T/out"
LIMIT=${HOSTILE_LIMIT:-60}
R="--res 16x16 --spp 1 -q"

# The inputs' checksums, taken once they are all in $T/in; every refusal compares them after.
snapshot() { (cd "$T/in" && find . -type f -print0 | sort -z | xargs -0 -r md5sum) >"$T/inputs.md5"; }
inputs_intact() { (cd "$T/in" && md5sum --quiet -c "$T/inputs.md5" >/dev/null 2>&1); }

# run ARGS...: the command under the time limit (LIMIT seconds) and, where ULIMIT_V is set,
# that address-space limit in KB (as batch systems set), where ULIMIT_F is set, that limit on
# a file's size in KB (a full disk as a write sees it: EFBIG), from $T/in; its status in $rc, its
# streams in $T/stdout and $T/stderr. AddressSanitizer maps terabytes of shadow memory at
# start, so under it (SANITIZED=1) an address-space limit stops the sanitizer itself: there
# ULIMIT_V becomes RAYFILM_HOST_MEMORY of the same size, which bounds the scene's memory by the
# same code (film/placement.h), and the cases that need the limit itself (threads the system
# refuses) are the Release build's alone (faults.sh).
run() {
  if [ "${SANITIZED:-0}" = 1 ] && [ -n "${ULIMIT_V:-}" ]; then
    local RAYFILM_HOST_MEMORY="${ULIMIT_V}K"
    export RAYFILM_HOST_MEMORY
    local ULIMIT_V=""
  fi
  (cd "$T/in" && { [ -z "${ULIMIT_V:-}" ] || ulimit -v "$ULIMIT_V"; } && { [ -z "${ULIMIT_F:-}" ] || ulimit -f "$ULIMIT_F"; } &&
    timeout "$LIMIT" "$RF" "$@" >"$T/stdout" 2>"$T/stderr")
  rc=$?
}

# refused NAME TEXT ARGS...: a refusal whose line contains TEXT.
refused() {
  local name=$1 text=$2
  shift 2
  rm -rf "$T/out" && mkdir -p "$T/out"
  run "$@"
  local lines
  lines=$(wc -l <"$T/stderr")
  if [ "$rc" -eq 124 ]; then bad "$name: no answer within $LIMIT s"; return; fi
  if [ "$rc" -eq 0 ] || [ "$rc" -gt 125 ]; then bad "$name: exit status $rc (want a refusal): $(head -c 300 "$T/stderr")"; return; fi
  if [ "$lines" -ne 1 ] || ! grep -q '^rayfilm: error: ' "$T/stderr"; then bad "$name: not one error line: $(head -c 600 "$T/stderr")"; return; fi
  if ! grep -qF -- "$text" "$T/stderr"; then bad "$name: the error does not say '$text': $(cat "$T/stderr")"; return; fi
  if [ -n "$(ls -A "$T/out")" ]; then bad "$name: left files: $(ls -A "$T/out")"; return; fi
  if ! inputs_intact; then bad "$name: an input changed"; snapshot; return; fi
  ok
}

# warned NAME TEXT ARGS...: exit 0, and a line "rayfilm: warning: " containing TEXT.
warned() {
  local name=$1 text=$2
  shift 2
  run "$@"
  if [ "$rc" -ne 0 ]; then bad "$name: exit status $rc: $(head -c 600 "$T/stderr")"; return; fi
  if ! grep '^rayfilm: warning: ' "$T/stderr" | grep -qF -- "$text"; then bad "$name: no warning saying '$text': $(head -c 600 "$T/stderr")"; return; fi
  if ! inputs_intact; then bad "$name: an input changed"; snapshot; return; fi
  ok
}

# works NAME ARGS...: exit 0 with no error line.
works() {
  local name=$1
  shift
  run "$@"
  if [ "$rc" -ne 0 ] || grep -q '^rayfilm: error: ' "$T/stderr"; then bad "$name: exit status $rc: $(head -c 600 "$T/stderr")"; return; fi
  if ! inputs_intact; then bad "$name: an input changed"; snapshot; return; fi
  ok
}

# scene FILE BODY: a Mitsuba scene of a camera, the BODY's elements and (unless BODY has one) a
# quad lit by a constant environment, in $T/in/FILE.
scene() {
  local file=$1 body=$2
  {
    echo '<scene version="3.0.0">'
    echo '  <sensor type="perspective"><transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform></sensor>'
    echo "$body"
    case "$body" in *"<shape"*) ;; *) echo '  <shape type="rectangle"/>' ;; esac
    case "$body" in *"<emitter"*) ;; *) echo '  <emitter type="constant"/>' ;; esac
    echo '</scene>'
  } >"$T/in/$file"
}
