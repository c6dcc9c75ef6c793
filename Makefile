# Thin wrapper over CMake: `make demo`, `make test`, `make bench`.
# Each target first makes sure the Debian packages are there: installed with apt-get when run as
# root, otherwise the exact apt-get line is printed and make stops.

BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
# CI (CI=true in the environment) builds with warnings as errors.
WERROR ?= $(if $(CI),ON,OFF)
CMAKE_FLAGS ?=

PACKAGES := cmake g++ make pkg-config libembree-dev libeigen3-dev libopenexr-dev catch2 \
	libcli11-dev nlohmann-json3-dev libtinyobjloader-dev librandom123-dev libcerf-dev \
	libbenchmark-dev libpng-dev libcmark-gfm-dev libcmark-gfm-extensions-dev libcgal-dev gnuplot-nox libopenmpi-dev openmpi-bin \
	pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib \
	python3-pip python3-venv dpkg-dev file

.PHONY: all deps configure build python install package demo docs-figures model-errors test test-fast test-sanitize fuzz \
	bench speed-table format format-check clean

all: build

deps:
	@missing=""; for p in $(PACKAGES); do \
	  dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "Installing Debian packages:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null || exit 1; \
	  else \
	    echo "sssval needs these Debian packages. Run:"; \
	    echo "  sudo apt-get install -y$$missing"; \
	    echo "then run make again."; \
	    exit 1; \
	  fi; \
	fi

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DSSSVAL_WERROR=$(WERROR) $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The Python module alone: build/python/sssval*.so (import with PYTHONPATH=build/python).
python: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target sssval_python

# `make install PREFIX=P` (default /usr/local): the program, its data, the libraries with their
# headers, CMake and pkg-config files, and the Python module (docs/guide/install.md).
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD_DIR) --prefix $(PREFIX)

# A Debian package in build/: sssval_VERSION_ARCH.deb.
package: build
	cd $(BUILD_DIR) && cpack -G DEB

# The main job on a built-in default.
demo: build
	@bash scripts/demo.sh $(BUILD_DIR)

# The guide's two comparison plots (docs/compare_*_skin1_R.png), from the demo's MC cache.
docs-figures: build
	@bash scripts/docs_figures.sh $(BUILD_DIR)

# data/model_errors.json, the error table behind `sssval profile --model auto` (a sweep with fresh
# Monte Carlo, about 6 minutes of CPU; see data/README.md).
model-errors: build
	@bash scripts/model_errors.sh $(BUILD_DIR)

# The whole suite: fast and slow labels.
test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

test-fast: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) -L fast

# The fast tests again under AddressSanitizer + UndefinedBehaviorSanitizer, in their own build
# directory (any report fails the run: -fno-sanitize-recover=all, halt_on_error).
SANITIZE_BUILD_DIR ?= build-asan
test-sanitize:
	$(MAKE) BUILD_DIR=$(SANITIZE_BUILD_DIR) \
	  CMAKE_FLAGS="-DSSSVAL_SANITIZE=ON -DSSSVAL_BUILD_BENCH=OFF $(CMAKE_FLAGS)" build
	cd $(SANITIZE_BUILD_DIR) && \
	  ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:strict_string_checks=1 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -L fast

# libFuzzer over every parser (fuzz/fuzz_target.h), FUZZ_SECONDS per target, FUZZ_JOBS targets
# at a time (FUZZ_TARGETS="ply stl" runs only those; empty runs every one), in its own clang build directory (the gcc build is untouched). The corpora also run
# in every `make test` (tests/fuzz, through the normal build).
FUZZ_BUILD_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_JOBS ?= 1
FUZZ_TARGETS ?=
fuzz: deps
	cmake -S . -B $(FUZZ_BUILD_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DSSSVAL_FUZZ=ON -DSSSVAL_BUILD_TESTS=OFF -DSSSVAL_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD_DIR) -j $(JOBS) --target fuzz_targets
	@bash scripts/fuzz.sh $(FUZZ_BUILD_DIR) $(FUZZ_SECONDS) $(FUZZ_JOBS) $(FUZZ_TARGETS)

bench: build
	@bash scripts/bench.sh $(BUILD_DIR)

# Issue 28's speed table in docs/guide/speed.md and docs/guide/speed_table.json: sssval against
# MCML 1.2.2 (SSSVAL_MCML=path, built by hand), Blender's Cycles, its own plane kernel and one
# process, 3 alternating rounds (about 6 minutes on 2 idle cores); SPEED_TABLE_FLAGS=--quick for
# a smoke run that leaves docs/ alone. Debian's python3, for which the Python module is built.
SPEED_TABLE_PYTHON ?= /usr/bin/python3
SPEED_TABLE_FLAGS ?=
speed-table: build
	$(SPEED_TABLE_PYTHON) scripts/speed_table.py --build $(BUILD_DIR) $(SPEED_TABLE_FLAGS)

FORMAT_SOURCES = $(shell git ls-files '*.cpp' '*.h')
format:
	clang-format -i $(FORMAT_SOURCES)
format-check:
	clang-format --dry-run --Werror $(FORMAT_SOURCES)

clean:
	rm -rf $(BUILD_DIR)
