# rayfilm: the two commands a new user needs.
#   make demo   installs what is missing, builds (Release) and renders the teapot Cornell box to out/
#   make test   installs what is missing, builds and runs the whole test suite, then again in a
#               clang build with AddressSanitizer and UBSan (build-san/), with the fuzz targets
BUILD ?= build
SAN_BUILD ?= build-san
JOBS ?= $(shell nproc)
DEMO_ARGS ?= --scene cornell-teapot --res 512x512 --spp 64 --max-depth 6

.PHONY: all deps build build-san demo test test-release test-sanitize test-quick bench clean

all: build

deps:
	@bash scripts/install-deps.sh

# The Release build is compiled by clang where it is installed (scripts/install-deps.sh installs
# it for the sanitizer build): its code for the native device runs 3-10 % faster than GCC 12's
# (docs/devices.md, "Compiler"). The order-only deps: clang is there before the compiler is chosen.
$(BUILD)/CMakeCache.txt: | deps
	CC=$$(command -v clang || echo cc) CXX=$$(command -v clang++ || echo c++) \
	  cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@mkdir -p out
	$(BUILD)/rayfilm render $(DEMO_ARGS) -o out/cornell-teapot.exr --png out/cornell-teapot.png

test: test-release test-sanitize

test-release: build
	cd $(BUILD) && ctest --output-on-failure -j 2

$(SAN_BUILD)/CMakeCache.txt:
	CC=clang CXX=clang++ cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRAYFILM_SANITIZE=ON -DRAYFILM_FUZZ=ON

build-san: deps $(SAN_BUILD)/CMakeCache.txt
	cmake --build $(SAN_BUILD) -j $(JOBS)

# The suite under AddressSanitizer (leaks included; tests/fuzz/lsan.supp names the libraries'
# own) and UBSan, and each fuzz target for 30 s (label fuzz).
test-sanitize: build-san
	cd $(SAN_BUILD) && LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp \
	  ASAN_OPTIONS=detect_leaks=1 ASAN_SYMBOLIZER_PATH=$$(command -v llvm-symbolizer-14 || true) \
	  bash $(CURDIR)/tests/sanitize_ctest.sh --output-on-failure -j 2 --timeout 1800

# The tests that run in seconds (label `quick`); `make test` runs these and the slow ones.
test-quick: build
	cd $(BUILD) && ctest --output-on-failure -j 2 -L quick

bench: build
	bash bench/run.sh baselines 3 && bash bench/run.sh integrators 3 && $(BUILD)/rayfilm bench film

clean:
	rm -rf $(BUILD) $(SAN_BUILD)
