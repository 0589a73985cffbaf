# famvr: two commands for a newcomer (see README.md).
#   make reproduce   install missing Debian packages, build (Release), regenerate every figure and table
#   make test        install missing Debian packages, build, run all tests

BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

# Debian packages the build and the tests need, and the one the plots need (optional:
# without it `make reproduce` still writes every JSON/CSV file and the report).
DEBIAN_PACKAGES = build-essential cmake libeigen3-dev libnlopt-cxx-dev libceres-dev \
  nlohmann-json3-dev libcli11-dev libboost-dev libgtest-dev libbenchmark-dev libopenmpi-dev openmpi-bin
PLOT_PACKAGES = python3-matplotlib

# reproduce: output folder, and Debian's python3 (python3-matplotlib is installed for it,
# not for a pyenv / virtualenv python3 that may come first on PATH).
OUT ?= reports/out
PLOT_PYTHON ?= /usr/bin/python3
# The three figures shown in README.md (refreshed by `make figures`).
README_FIGURES = fig7_control_map_orderly.png fig10_batch.png fig11_surfaces.png

.PHONY: all deps build test reproduce plots bench figures format clean

all: build

deps:
	@sh tools/install_deps.sh $(DEBIAN_PACKAGES)
	@sh tools/install_deps.sh $(PLOT_PACKAGES) || \
	  echo "famvr: python3-matplotlib is not installed: plots will be skipped (JSON/CSV and the report are still written)"

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) $(CMAKE_FLAGS)

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	$(BUILD_DIR)/bench/famvr_bench
	$(BUILD_DIR)/bench/famvr_sweep_bench

# Only the famvr program is needed (the tests and benchmarks are built by `make test` / `make bench`).
reproduce: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS) --target famvr
	$(BUILD_DIR)/famvr reproduce --out $(OUT) >/dev/null
	@$(MAKE) --no-print-directory plots OUT=$(OUT)

# PNGs (if matplotlib is there) and REPORT.md from the files in $(OUT).
plots:
	@if $(PLOT_PYTHON) -c 'import matplotlib' >/dev/null 2>&1; then \
	  $(PLOT_PYTHON) reports/plot.py $(OUT); \
	else \
	  echo "famvr: no matplotlib for $(PLOT_PYTHON): skipped the PNGs; every JSON/CSV file is in $(OUT)/."; \
	  echo "famvr: for the plots: sudo apt-get install python3-matplotlib (or make deps), then make plots"; \
	fi
	@$(PLOT_PYTHON) reports/report.py $(OUT) >/dev/null
	@echo "famvr: report: $(OUT)/REPORT.md (figures in $(OUT)/figures/, data files listed in $(OUT)/manifest.json)"

# Refreshes the PNGs committed under reports/figures/ (shown in README.md) from a full run.
figures: reproduce
	@mkdir -p reports/figures
	@for f in $(README_FIGURES); do cp $(OUT)/figures/$$f reports/figures/$$f && echo "famvr: reports/figures/$$f"; done

format:
	clang-format -i $$(git ls-files '*.h' '*.cpp')

clean:
	rm -rf $(BUILD_DIR)
