# Talus: `make run` builds and runs the quickstart; `make test` builds and runs every test.
BUILD ?= build
JOBS  ?= $(shell nproc)

.PHONY: all deps configure build test run bench clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

run: build
	$(BUILD)/talus run scenarios/quickstart.lua --out out/quickstart

# Benchmarks (not part of test): timings, written to bench/results/.
bench: build
	@bash scripts/install-deps.sh lammps liggghts yade esys-particle openmpi-bin time
	$(BUILD)/talus run bench/run.lua
	$(BUILD)/talus run bench/granular_peers.lua
	$(BUILD)/talus run bench/bonded_peers.lua
	$(BUILD)/talus run bench/scaling.lua

clean:
	rm -rf $(BUILD)
