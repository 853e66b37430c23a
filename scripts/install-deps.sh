#!/usr/bin/env bash
# Installs everything rayfilm needs to build, render and test on Debian 12.
# One list, one place: the Makefile's `demo` and `test` targets and .ci/run call this.
set -euo pipefail

DEBIAN_PACKAGES=(
  build-essential cmake pkg-config
  ocl-icd-opencl-dev opencl-headers opencl-clhpp-headers clinfo pocl-opencl-icd
  libopenexr-dev libimath-dev libpng-dev zlib1g-dev libopenimageio-dev
  libcli11-dev libgtest-dev libbenchmark-dev
  libtinyxml2-dev
  libembree-dev
  python3 python3-pip python3-venv python3-dev
  clang libclang-rt-14-dev llvm-14
  libopenmpi-dev openmpi-bin
)
# clang, its sanitizer and libFuzzer runtimes and llvm-symbolizer: the sanitizer build and the
# fuzz targets that `make test` runs (build-san/, tests/fuzz/). Open MPI: `mpirun rayfilm render`
# (docs/distributed.md). python3-venv and python3-dev: the Python package, built by pip in a
# virtual environment (tests/python/run.sh; scikit-build-core and nanobind come from PyPI).
# Python packages for the tests and table generation (SciPy's Sobol is the oracle), and for the
# Python extension the build tree assembles for its tests (nanobind, pytest; `pip install .`
# gets its own build requirements from PyPI).
PYTHON_PACKAGES=(numpy scipy "nanobind>=2.2" pytest)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-deps: not root and no sudo; install these Debian packages by hand: ${DEBIAN_PACKAGES[*]}" >&2
    exit 1
  fi
fi

missing=()
for p in "${DEBIAN_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

PY=${PYTHON:-python3}
if ! "$PY" -c "import numpy, scipy.stats, nanobind, pytest" >/dev/null 2>&1; then
  echo "install-deps: installing Python packages ${PYTHON_PACKAGES[*]}"
  "$PY" -m pip install -q "${PYTHON_PACKAGES[@]}" 2>/dev/null \
    || "$PY" -m pip install -q --break-system-packages "${PYTHON_PACKAGES[@]}"
fi
