# famvr: two commands for a newcomer (see README.md).
#   make reproduce   install missing Debian packages, build (Release), regenerate every figure and table
#   make test        install missing Debian packages, build, run all tests

BUILD_DIR ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

# Debian packages the build and the tests need, and the one the plots need (optional:
# without it `make reproduce` still writes every JSON/CSV file and the report).
# The Python module and its tests (issue 16): pybind11-dev python3-dev python3-numpy, run by
# python3-pytest; python3-scipy reads the MAT-files of famvr export --mat (libmatio-dev) back.
# `pip install .` (pyproject.toml + setup.py, offline: issue 27) and its test: python3-pip python3-venv
# python3-build python3-wheel python3-setuptools; the notebooks of examples/notebooks/, executed by
# `make test`: python3-nbconvert python3-ipykernel.
DEBIAN_PACKAGES = build-essential cmake libeigen3-dev libnlopt-cxx-dev libceres-dev \
  nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev libopenmpi-dev openmpi-bin \
  libboost-dev \
  pkg-config libmatio-dev pybind11-dev python3-dev python3-numpy python3-pytest python3-scipy \
  python3 python3-jsonschema \
  python3-pip python3-venv python3-build python3-wheel python3-setuptools python3-nbconvert python3-ipykernel
PLOT_PACKAGES = python3-matplotlib

# reproduce: output folder, and Debian's python3 (python3-matplotlib is installed for it,
# not for a pyenv / virtualenv python3 that may come first on PATH).
OUT ?= reports/out
PLOT_PYTHON ?= /usr/bin/python3
# The three figures shown in README.md (refreshed by `make figures`).
README_FIGURES = fig7_control_map_orderly.png fig10_batch.png fig11_surfaces.png

# Sanitizers (make test-sanitize) and fuzzing (make fuzz): own build folders.
SANITIZE_DIR ?= build-sanitize
TSAN_DIR ?= build-tsan
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
# Open MPI's own leaks at exit are suppressed by name (tools/sanitizers/lsan.supp); famvr's never.
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tools/sanitizers/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

.PHONY: docs all deps build test test-sanitize test-tsan fuzz install reproduce plots bench figures format clean

all: build

# docs/input_ranges.md's section "Command options", generated from the commands' option tables.
docs: $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS) --target famvr_option_docs
	$(BUILD_DIR)/studies/commands/famvr_option_docs docs/input_ranges.md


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

# PREV_FAMVR: the previous main's famvr for the side-by-side fig11 benchmark (issue 12);
# empty: bench/compare_previous_main.py builds it from commit 4a1833d in a temporary worktree.
PREV_FAMVR ?=

# The whole C++ suite built with -fsanitize=address,undefined (UBSan fails the test) in
# $(SANITIZE_DIR): lean for CI (-O1, no benchmarks, no Python module: see docs/decisions.md).
SANITIZE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" \
  -DFAMVR_BUILD_BENCHMARKS=OFF -DFAMVR_WITH_PYTHON=OFF
test-sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) $(SANITIZE_FLAGS) -DFAMVR_SANITIZE=address,undefined
	cmake --build $(SANITIZE_DIR) -j $(JOBS)
	cd $(SANITIZE_DIR) && $(SANITIZE_ENV) ctest --output-on-failure -j $(JOBS)

# ThreadSanitizer on the suites that run OpenMP threads through the library (the sweep's
# SimulateAll, the work queue's lanes, the Sobol' bootstrap) in $(TSAN_DIR). Not in CI:
# Debian's libgomp has no TSan annotations, so its barriers read as races (docs/decisions.md).
TSAN_TESTS ?= test_point_evaluation test_work_queue test_gsa_estimators
test-tsan: deps
	cmake -S . -B $(TSAN_DIR) $(SANITIZE_FLAGS) -DFAMVR_WITH_MPI=OFF -DFAMVR_SANITIZE=thread
	cmake --build $(TSAN_DIR) -j $(JOBS) --target $(TSAN_TESTS)
	cd $(TSAN_DIR) && TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 OMP_NUM_THREADS=2 \
	  ctest --output-on-failure -j $(JOBS) -R '^(PointEvaluation|WorkQueue|SobolEstimators)\.'

# libFuzzer targets (fuzz/) built with clang++ at -O1 (as the sanitizer build) in $(FUZZ_DIR),
# each run FUZZ_SECONDS.
fuzz:
	cmake -S . -B $(FUZZ_DIR) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
	  "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -DNDEBUG" -DFAMVR_FUZZ=ON
	cmake --build $(FUZZ_DIR) -j $(JOBS)
	sh tools/run_fuzz.sh $(FUZZ_DIR) $(FUZZ_SECONDS)

# make install PREFIX=/opt/famvr: famvr, its data, studies, report scripts, docs, the physics headers and
# library with a CMake package (find_package(famvr) -> famvr::core), and the Python module when built.
PREFIX ?= /usr/local
install: build
	cmake --install $(BUILD_DIR) --prefix $(PREFIX)

bench: build
	$(BUILD_DIR)/bench/famvr_bench
	$(BUILD_DIR)/bench/famvr_sweep_bench
	$(PLOT_PYTHON) bench/compare_previous_main.py --famvr $(BUILD_DIR)/famvr --build-dir $(abspath $(BUILD_DIR)) \
	  $(if $(PREV_FAMVR),--previous $(PREV_FAMVR))

# Only the famvr program is needed (the tests and benchmarks are built by `make test` / `make bench`).
reproduce: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS) --target famvr
	$(BUILD_DIR)/famvr reproduce --out $(OUT) >/dev/null
	$(BUILD_DIR)/famvr anti-chatter --study studies-data/anti_chatter.json --out $(OUT)/anti_chatter >/dev/null
	$(BUILD_DIR)/famvr sweep --study studies-data/fig11_air.json --out $(OUT)/fig11_air --resume >/dev/null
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
	rm -rf $(BUILD_DIR) $(SANITIZE_DIR) $(TSAN_DIR) $(FUZZ_DIR)
