# Thin wrapper: the build lives in CMake (CMakePresets.json). Every target installs missing
# Debian packages first, so `make test` and `make demo` work as the only command on a fresh machine.
PRESET ?= dev
BUILD_DIR := build
CTEST_ARGS ?=

.PHONY: deps build test demo lint clean package fuzz soak sanitize bench bench-hosts

deps:
	./deploy/install-deps.sh

build: deps
	cmake --preset $(PRESET)
	cmake --build --preset $(PRESET)

# -j3 with the dds_processes resource (tests/CMakeLists.txt): two multi-process tests at once
# (they mostly wait) beside one single-process test.
TEST_JOBS ?= 3
test: build
	./tests/support/clean_shm.sh
	cd $(BUILD_DIR) && ctest --no-tests=error --output-on-failure -j$(TEST_JOBS) \
	  --resource-spec-file ctest-resources.json -L 'unit|integration|validation' $(CTEST_ARGS)

# The .deb is built from the release preset: no tests, no fault-injection flags (HECTOR_TEST_HOOKS).
package: deps
	cmake --preset release
	cmake --build --preset release --target package

demo: build
	./deploy/demo.sh $(BUILD_DIR)

lint:
	./deploy/lint.sh

# libFuzzer targets (tests/fuzz, issue 17 item 4): installs clang-16 (install-deps.sh --fuzz),
# builds build-fuzz and runs each target FUZZ_SECONDS (60) s. Not part of make test, which only
# replays the committed corpus and reproducers (unit.FuzzReplay.*).
FUZZ_SECONDS ?= 60
fuzz:
	FUZZ_SECONDS=$(FUZZ_SECONDS) ./tests/fuzz/run_fuzz.sh

# The soak (issue 17 item 5, tests/soak/soak.cpp): SOAK_JOBS jobs (missions, sweeps, charts) through 2
# replicas of each service and the orchestrator on loopback (DDS domain 95), replicas and the
# orchestrator SIGKILLed and restarted at random (SOAK_SEED; 0 = a random seed, printed); every
# result must equal the in-process one, and nothing may be left afterwards. SOAK_SECONDS bounds the
# whole run; `timeout` backs the soak's own bound up. Not part of make test.
SOAK_JOBS ?= 200
SOAK_SECONDS ?= 1500
SOAK_SEED ?= 0
SOAK_ARGS ?=
soak: build
	cmake --build --preset $(PRESET) --target hector-soak
	timeout --signal=TERM --kill-after=30 $$(( $(SOAK_SECONDS) + 120 )) \
	  $(BUILD_DIR)/bin/hector-soak --jobs $(SOAK_JOBS) --seconds $(SOAK_SECONDS) --seed $(SOAK_SEED) $(SOAK_ARGS)

# Sanitizers (issue 17 item 6): builds the asan (ASan + UBSan + LSan) and tsan presets in build-asan
# and build-tsan and runs the unit and integration tests under each, the options and the commented
# suppressions of tests/sanitize/ in the environment (children inherit them); one summary line per
# preset. Not part of make test. SANITIZE_PRESETS="asan" for one.
sanitize: deps
	./tests/sanitize/run_sanitize.sh

# One table of the numbers issue 18 is judged by (tests/bench/run_bench.sh): per-evaluation times
# and callgrind instruction counts of every model, PATM/LEM in-process and through the services,
# the round trip. Builds build-bench (bench preset: dev flags + HECTOR_BUILD_BENCHMARKS). Loopback,
# DDS domain 26. Not part of make test.
BENCH_REPEATS ?= 20
BENCH_MISSION_RUNS ?= 3
bench:
	BENCH_REPEATS=$(BENCH_REPEATS) BENCH_MISSION_RUNS=$(BENCH_MISSION_RUNS) ./tests/bench/run_bench.sh

# The 200-mission PATM sweep with 1 and 2 replicas of each service on network-namespace hosts
# (tests/bench/hosts_sweep.sh; needs root). Builds the default tree first. Not part of make test.
bench-hosts: build
	./tests/bench/hosts_sweep.sh $(BUILD_DIR)/bin

clean:
	rm -rf $(BUILD_DIR) build-asan build-tsan build-release build-fuzz build-bench
