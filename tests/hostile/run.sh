#!/usr/bin/env bash
# The hostile-input suite (README.md here): run.sh RAYFILM CLASS [SANITIZED] runs the cases of
# CLASS.sh; SANITIZED 1 for a build under AddressSanitizer (lib.sh says what changes).
set -u
RF=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
CLASS=$2
SANITIZED=${3:-0}
HERE=$(cd "$(dirname "$0")" && pwd)
SCENES=$(cd "$HERE/../scenes" && pwd)
source "$HERE/lib.sh"
source "$HERE/$CLASS.sh"
finish "hostile $CLASS"
