# rayfilm: the two commands a new user needs.
#   make demo   installs what is missing, builds (Release) and renders the teapot Cornell box to out/
#   make test   installs what is missing, builds and runs the tests (tiers quick and standard),
#               then the quick tier and the fuzz replays in a clang build with AddressSanitizer
#               and UBSan (build-san/): what CI runs (tests/README.md has the tiers)
BUILD ?= build
SAN_BUILD ?= build-san
JOBS ?= $(shell nproc)
DEMO_ARGS ?= --scene cornell-teapot --res 512x512 --spp 64 --max-depth 6

.PHONY: all deps build build-san demo test test-full test-quick test-release test-release-full test-sanitize \
        test-sanitize-full bench clean

all: build

deps:
	@bash scripts/install-deps.sh

# The Release build is compiled by clang where it is installed (scripts/install-deps.sh installs
# it for the sanitizer build): its code for the native device runs 3-10 % faster than GCC 12's
# (docs/devices.md, "Compiler"). The order-only deps: clang is there before the compiler is chosen.
# RAYFILM_PYTHON: the Python package assembled in the build tree for its tests (no second
# compile of the core), by the python3 on PATH that scripts/install-deps.sh gave nanobind.
$(BUILD)/CMakeCache.txt: | deps
	CC=$$(command -v clang || echo cc) CXX=$$(command -v clang++ || echo c++) \
	  cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DRAYFILM_PYTHON=ON -DPython_EXECUTABLE=$$(command -v python3)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@mkdir -p out
	$(BUILD)/rayfilm render $(DEMO_ARGS) -o out/cornell-teapot.exr --png out/cornell-teapot.png

# The tiers (tests/README.md): test-quick while working (seconds), test for every change and CI
# (under 15 minutes on 2 cores from a clean clone), test-full for a release or a change to the
# physics (everything, the converging renders on every device and under the sanitizers).
test: test-release test-sanitize
test-full: test-release-full test-sanitize-full

test-release: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L 'quick|standard'

test-release-full: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-quick: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L quick

$(SAN_BUILD)/CMakeCache.txt:
	CC=clang CXX=clang++ cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRAYFILM_SANITIZE=ON -DRAYFILM_FUZZ=ON

build-san: deps $(SAN_BUILD)/CMakeCache.txt
	cmake --build $(SAN_BUILD) -j $(JOBS)

# Under AddressSanitizer (leaks included; tests/fuzz/lsan.supp names the libraries' own) and
# UBSan: the quick tier with each fuzz target's regressions and seeds replayed (make test), or
# every tier with 30 s of fuzzing a target (make test-full).
SAN_CTEST = cd $(SAN_BUILD) && LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp \
  ASAN_OPTIONS=detect_leaks=1 ASAN_SYMBOLIZER_PATH=$$(command -v llvm-symbolizer-14 || true) \
  bash $(CURDIR)/tests/sanitize_ctest.sh --output-on-failure -j $(JOBS) --timeout 1800

test-sanitize: build-san
	$(SAN_CTEST) -L quick

test-sanitize-full: build-san
	$(SAN_CTEST)

bench: build
	bash bench/run.sh baselines 3 && bash bench/run.sh integrators 3 && $(BUILD)/rayfilm bench film
	PYTHONPATH=$(BUILD)/python python3 bench/equal_time.py --json $(BUILD)/equal_time.json

clean:
	rm -rf $(BUILD) $(SAN_BUILD)
