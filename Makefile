# famvr: two commands for a newcomer (see README.md).
#   make reproduce   install missing Debian packages, build (Release), regenerate every figure and table
#   make test        install missing Debian packages, build, run all tests

BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

# Debian packages the build, the tests and the plots need.
DEBIAN_PACKAGES = build-essential cmake libeigen3-dev libnlopt-cxx-dev libceres-dev \
  nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev python3-matplotlib \
  libopenmpi-dev openmpi-bin

.PHONY: all deps build test reproduce bench figures format clean

all: build

deps:
	@sh tools/install_deps.sh $(DEBIAN_PACKAGES)

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) $(CMAKE_FLAGS)

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/bench/famvr_bench
	$(BUILD_DIR)/bench/famvr_sweep_bench

reproduce: build
	@echo "famvr: reproduce is added by the reproduce issue; the build is ready in $(BUILD_DIR)/"

format:
	clang-format -i $$(git ls-files '*.h' '*.cpp')

clean:
	rm -rf $(BUILD_DIR)
