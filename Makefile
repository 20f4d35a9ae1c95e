# cablenav — `make demo` and `make test` each do all their own set-up on a fresh Debian 12 machine (as root):
# Debian packages, a Python environment in .venv with the package installed, the C++ build.
# Every step is idempotent and skipped when already done.

SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(VENV)/bin/pip
BUILD := build/cpp
JOBS ?= $(shell nproc)

APT_PACKAGES := libompl-dev libeigen3-dev libboost-serialization-dev libboost-filesystem-dev \
                libboost-system-dev libboost-program-options-dev libgtest-dev cmake ninja-build g++ \
                python3-dev python3-venv libflint-arb-dev libflint-dev libfcl-dev libassimp-dev ffmpeg
PY_PACKAGES := nanobind scikit-build-core numpy matplotlib pillow pytest hypothesis ompl==2.0.1

.PHONY: demo test system venv cpp python bench table1 table1-quick table1-full table1-full-sampling \
        table1-full-continuation table1-full-report clean asan test-sanitize fuzz stress-sanitize

# --- set-up -------------------------------------------------------------------------------------------------
system:
	@missing=$$(for p in $(APT_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "make: installing Debian packages:" $$missing; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi

# re-run when this file changes (the package lists above); pip skips what is installed
$(VENV)/.deps: Makefile | system
	$(PYTHON) -m venv $(VENV)
	$(PIP) install -q --upgrade pip
	$(PIP) install -q $(PY_PACKAGES)
	touch $@

venv: $(VENV)/.deps

cpp: system
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCABLENAV_BUILD_TESTS=ON
	cmake --build $(BUILD) -j $(JOBS)

python: venv
	$(PIP) install -q --no-build-isolation .

# --- the two commands of the README ---------------------------------------------------------------------------
test: cpp python
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	$(PY) -m pytest -q

demo: python
	@mkdir -p demo
	printf 'x,y,z,phi,theta,sigma\n0,0,350,-2.3,1.6,0.593411945678\n0,0,350,1.7,1.7,0.593411945678\n' > demo/robot1_start_goal.csv
	$(VENV)/bin/cablenav evaluate benchmarks/problems/robot1_qs_qg.cfg --poses demo/robot1_start_goal.csv --output demo/robot1_start_goal_evaluated.csv
	$(VENV)/bin/cablenav slice benchmarks/problems/robot1_qs_qg.cfg --vary phi theta --output demo/robot1_slice.png
	$(VENV)/bin/cablenav plan benchmarks/problems/robot1_qs_qg.cfg --planner atlas-astar --seed 1 \
	  --output demo/robot1_path.csv --atlas-output demo/robot1_atlas.csv > demo/robot1_plan.json
	@cat demo/robot1_plan.json
	$(VENV)/bin/cablenav verify benchmarks/problems/robot1_qs_qg.cfg demo/robot1_path.csv > demo/robot1_verify.json
	$(VENV)/bin/cablenav plot benchmarks/problems/robot1_qs_qg.cfg demo/robot1_path.csv --atlas demo/robot1_atlas.csv --output demo/robot1_atlas.png
	$(VENV)/bin/cablenav plot benchmarks/problems/robot1_qs_qg.cfg demo/robot1_path.csv --atlas demo/robot1_atlas.csv --polar --output demo/robot1_atlas_polar.png
	$(VENV)/bin/cablenav plan benchmarks/problems/robot1_box_blocked.cfg --planner atlas-astar --seed 1 \
	  --output demo/robot1_box_path.csv > demo/robot1_box_plan.json
	$(VENV)/bin/cablenav show benchmarks/problems/robot1_box_blocked.cfg demo/robot1_box_path.csv \
	  --output demo/robot1_box_3d.png --animate demo/robot1_box_3d.gif
	@echo "demo: wrote demo/robot1_path.csv (verified: demo/robot1_verify.json), demo/robot1_atlas.png (Fig. 10 with the tension envelope), demo/robot1_atlas_polar.png (Fig. 11), demo/robot1_slice.png (Fig. 9)"
	@echo "demo: wrote demo/robot1_box_path.csv (planned around an obstacle: demo/robot1_box_plan.json), demo/robot1_box_3d.png and demo/robot1_box_3d.gif (3-D view and animation)"

# the paper's Table 1 with every planner (about an hour here), and its quick variant (run_count 2, 3 s limits)
table1: python
	$(VENV)/bin/cablenav bench benchmarks/table1/*.cfg --output benchmarks/results/table1 \
	  --db benchmarks/results/table1.db --report benchmarks/results/table1-report --paper

table1-quick: python
	$(VENV)/bin/cablenav bench benchmarks/table1/*.cfg --output benchmarks/results/quick --run-count 2 --time-limit 3 \
	  --db benchmarks/results/quick.db --report benchmarks/results/quick-report --paper

# the full Table 1 re-run of issue 10 (benchmarks/table1/full/, 13 rows, 10 runs of 20 s per planner) in two parts
# with their own logs: OMPL's sampling planners and the pose-space baselines (full/sampling/, 8 planners) and the
# continuation planner (full/continuation/, atlas-astar and atlas-gbf); one database and one report of both.
# Every part runs with --resume: an interrupted run (Ctrl-C saves the finished runs) continues where it stopped, and
# table1-full runs only what the logs still miss, then writes the database and the report.
T1FULL := benchmarks/results/table1-full
T1FULL_SAMPLING_LOGS ?= $(T1FULL)/sampling
T1FULL_CONTINUATION_LOGS ?= $(T1FULL)/continuation
# A run still in its planner 120 s past its time limit (OMPL's BIT* sampler once ran 13 min over) is recorded as
# "Overrun" and the process exits 3 (benchmark.overrun_limit); RESUME_LOOP runs the command again until it ends
# otherwise, so that a soak finishes unattended.
RESUME_LOOP = while true; do "$$@"; rc=$$?; [ $$rc -eq 3 ] || exit $$rc; echo "make: a run overran; resuming"; done
table1-full: python
	@set -- $(VENV)/bin/cablenav bench benchmarks/table1/full/sampling/*.cfg benchmarks/table1/full/continuation/*.cfg \
	  --resume; $(RESUME_LOOP)
	$(VENV)/bin/cablenav bench benchmarks/table1/full/sampling/*.cfg benchmarks/table1/full/continuation/*.cfg \
	  --resume --db $(T1FULL).db --report $(T1FULL)-report --paper

table1-full-sampling: python
	@set -- $(VENV)/bin/cablenav bench benchmarks/table1/full/sampling/*.cfg --resume; $(RESUME_LOOP)

table1-full-continuation: python
	@set -- $(VENV)/bin/cablenav bench benchmarks/table1/full/continuation/*.cfg --resume; $(RESUME_LOOP)

# the database and the report of the logs as they are (no runs): T1FULL_SAMPLING_LOGS=DIR takes the sampling logs
# from another folder (e.g. the committed ones, benchmarks/table1-results/full/sampling)
table1-full-report: python
	$(PY) -c 'import glob; from cablenav.report import make_database; \
	  logs = sorted(glob.glob("$(T1FULL_SAMPLING_LOGS)/*.log")) + sorted(glob.glob("$(T1FULL_CONTINUATION_LOGS)/*.log")); \
	  print(*("log: " + f for f in logs), sep="\n"); print("database:", make_database(logs, "$(T1FULL).db"))'
	$(VENV)/bin/cablenav report $(T1FULL).db --output $(T1FULL)-report --paper

bench: python cpp
	$(PY) benchmarks/bench_evaluate.py
	$(BUILD)/benchmarks/bench_constraint
	$(PY) benchmarks/bench_constraint.py

# --- reliability (README: Reliability) -------------------------------------------------------------------------
# the C++ library, its tests and the benchmark runner under AddressSanitizer + UBSan (build/asan, -O1), then one
# short run of every planner (benchmarks/sanitize/every_planner.cfg); any report ends the run with an error.
# Not in CI (measured on 2 shared cores: build about 24 min, ctest 648 s, every_planner 189 s; README: Reliability)
ASAN_BUILD := build/asan
SANITIZE := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
SANITIZE_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1 \
                UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
                LSAN_OPTIONS=suppressions=$(CURDIR)/benchmarks/sanitize/lsan.supp:print_suppressions=0

asan: system
	cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g -DNDEBUG" \
	  "-DCMAKE_CXX_FLAGS=$(SANITIZE)" "-DCMAKE_EXE_LINKER_FLAGS=$(SANITIZE)" "-DCMAKE_SHARED_LINKER_FLAGS=$(SANITIZE)" \
	  -DCABLENAV_BUILD_TESTS=ON
	cmake --build $(ASAN_BUILD) -j $(JOBS)

test-sanitize: asan
	$(SANITIZE_ENV) ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS)
	rm -rf $(ASAN_BUILD)/every_planner
	$(SANITIZE_ENV) $(ASAN_BUILD)/benchmarks/cablenav_benchmark benchmarks/sanitize/every_planner.cfg \
	  --output $(ASAN_BUILD)/every_planner

# repeated consecutive runs of every Table 1 row and planner under the sanitizers (STRESS_RUNS runs of
# STRESS_LIMIT s each), logs in build/asan/stress. Measured (README: Reliability): 50 runs of 0.3 s of each of the
# 13 rows x 10 planners (6,500 runs, 87 min of wall time with the last rows in parallel processes): one crash, in
# BIT*'s progress thread (fixed in src/problem/Benchmark.cpp), otherwise no ASan, UBSan or LSan report
STRESS_RUNS ?= 50
STRESS_LIMIT ?= 0.3
stress-sanitize: asan
	rm -rf $(ASAN_BUILD)/stress
	$(SANITIZE_ENV) $(ASAN_BUILD)/benchmarks/cablenav_benchmark benchmarks/table1/*.cfg --output $(ASAN_BUILD)/stress \
	  --run-count $(STRESS_RUNS) --time-limit $(STRESS_LIMIT)

# the fuzz tests of `make test` with 20 times the inputs and a fresh seed (printed; CABLENAV_FUZZ_SEED=N repeats)
FUZZ_SEED ?= $(shell date +%s)
fuzz: python
	@echo "fuzz: seed $(FUZZ_SEED)"
	CABLENAV_FUZZ_SCALE=20 CABLENAV_FUZZ_SEED=$(FUZZ_SEED) $(PY) -m pytest -q tests/python/test_fuzz_inputs.py

clean:
	rm -rf build demo
