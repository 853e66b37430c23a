# rayfilm: the two commands a new user needs.
#   make demo   installs what is missing, builds (Release) and renders the teapot Cornell box to out/
#   make test   installs what is missing, builds and runs the whole test suite
BUILD ?= build
JOBS ?= $(shell nproc)
DEMO_ARGS ?= --scene cornell-teapot --res 512x512 --spp 64 --max-depth 6

.PHONY: all deps build demo test test-quick bench clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@mkdir -p out
	$(BUILD)/rayfilm render $(DEMO_ARGS) -o out/cornell-teapot.exr --png out/cornell-teapot.png

test: build
	cd $(BUILD) && ctest --output-on-failure -j 2

# The tests that run in seconds (label `quick`); `make test` runs these and the slow ones.
test-quick: build
	cd $(BUILD) && ctest --output-on-failure -j 2 -L quick

bench: build
	bash bench/run.sh baselines 3 && bash bench/run.sh integrators 3 && $(BUILD)/rayfilm bench film

clean:
	rm -rf $(BUILD)
