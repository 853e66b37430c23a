#!/usr/bin/env bash
# The Python package as a user installs it (`Python.PipInstall`, make test-full): `pip install`
# of this checkout into a fresh virtual environment, then every test of tests/python (the
# packaging's own, test_packaging.py, included) against the installed package. make test runs
# the same tests but the packaging's against the build tree's package (tests/CMakeLists.txt).
# Usage: run.sh BUILD_DIR RAYFILM_PROGRAM. The package's CMake build is kept in
# BUILD_DIR/python-build, so that a second run compiles only what changed.
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "$1" && pwd)
cli=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
env=$build/python-env
rm -rf "$env"
"${PYTHON:-python3}" -m venv "$env"
pip=("$env/bin/python" -m pip --disable-pip-version-check -q)
"${pip[@]}" install numpy pytest
# The package is compiled by the compiler that built the command it is compared with bit for
# bit (the Release build's, clang under `make`): another compiler contracts and orders float
# operations differently, and the native device's images then differ in their last bits.
cache_var() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
cc=$(cache_var CMAKE_C_COMPILER)
cc=${cc:-${CC:-cc}}
cxx=$(cache_var CMAKE_CXX_COMPILER)
cxx=${cxx:-${CXX:-c++}}
# a package build kept from a run with another compiler starts again (CMake keeps its first)
kept=$build/python-build/CMakeCache.txt
if [ -f "$kept" ] && ! grep -qx "CMAKE_CXX_COMPILER:[A-Z]*=$cxx" "$kept"; then rm -rf "$build/python-build"; fi
CC=$cc CXX=$cxx CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)} \
  "${pip[@]}" install --config-settings=build-dir="$build/python-build" "$src"
cd "$build"  # away from the source tree: the tests import the installed package
RAYFILM_CLI=$cli "$env/bin/python" -m pytest -q -p no:cacheprovider "$src/tests/python"
