#!/usr/bin/env bash
# The hostile-input suite (README.md here): run.sh RAYFILM CLASS runs the cases of CLASS.sh.
set -u
RF=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
CLASS=$2
HERE=$(cd "$(dirname "$0")" && pwd)
SCENES=$(cd "$HERE/../scenes" && pwd)
source "$HERE/lib.sh"
source "$HERE/$CLASS.sh"
finish "hostile $CLASS"
