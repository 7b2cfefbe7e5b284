# The two commands of the README. Everything else is CMake's.
SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
BUILD_DIR ?= build
JOBS ?= $(shell nproc)

.PHONY: deps configure build demo test bench clean

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release 2>&1 | tee $(BUILD_DIR).configure.log
	@! grep -q "CMake Error" $(BUILD_DIR).configure.log || (echo "configure reported errors, see $(BUILD_DIR).configure.log" >&2; exit 1)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The demo needs the CLI only: the test suite is not built for it.
demo: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target volchange volchange-make-scene
	bash sample_data/run_demo.sh $(BUILD_DIR)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 900

# Benchmarks against the anchors (PCL, COLMAP): built on demand, run by hand (see bench/).
bench: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target benchmarks

clean:
	rm -rf $(BUILD_DIR) $(BUILD_DIR).configure.log
