#!/usr/bin/env bash
# `make sanitize` (issue 17 item 6): configures and builds the asan (AddressSanitizer + UBSan, with
# LeakSanitizer) and tsan (ThreadSanitizer) presets, each in its own directory (build-asan,
# build-tsan), and runs the unit and integration tests under each. The sanitizer options travel in
# the environment, so every child a test spawns (services, the hector CLI, the echo service)
# runs with them too. TMPDIR points into the preset's log directory, so the temporary directories
# the tests give their children's stderr (tests/support/process.cpp) land there; the reports are
# counted over ctest's output and that whole directory (and TSan's log_path files). With halt_on_error
# a report also ends the process, so the test that started it fails. The suppression files
# (tests/sanitize/*.supp) name only frames inside third-party libraries, each with its reason.
# One line per preset: build time, tests run / failed, test wall time, sanitizer reports.
# Exit 1 when a build failed, a test failed or any report was written.
#
#   SANITIZE_PRESETS="asan tsan"   which presets (default both)
#   SANITIZE_BUILD_JOBS=1          build parallelism (default: Ninja's)
#   SANITIZE_CTEST_ARGS="-j1 -E X" extra ctest arguments (default -j2)
#   SANITIZE_SKIP_BUILD=1          use the build directories as they are
#   SANITIZE_EXCLUDE=REGEX         more tests to leave out (ctest -E), e.g. 'MultiHost|SecureWire|netns'
#                                  on a machine shared with other test runs (those create network
#                                  namespaces and the netns fixture removes every hmh*/hsec* one)
#   HECTOR_TEST_TIME_SCALE         how much longer the tests' own waits are (default 4 asan, 8 tsan)
#   HECTOR_REQUEST_TIMEOUT         the orchestrators' per-request limit, s (default 120 asan, 240
#                                  tsan; 30 in production: a Debug instrumented emissions service
#                                  answers a mission's batch of reactor-chain points in more than 30 s)
set -uo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
presets=${SANITIZE_PRESETS:-"asan tsan"}
supp=$root/tests/sanitize
read -r -a ctest_args <<<"${SANITIZE_CTEST_ARGS:--j2}"

# Per-preset environment. halt_on_error (ASan, UBSan): the first report ends the process with a
# non-zero status, so the test that started it fails besides the report being counted.
sanitizer_env() {
  local preset=$1 log=$2
  echo "TMPDIR=$log/tmp"
  case "$preset" in
    asan)
      # new_delete_type_mismatch=0: see asan.supp (Fast DDS 2.9 RTPSReader::~RTPSReader); GCC 12's
      # libasan has no suppression type for this report, so the flag is the only off switch.
      # No log_path here: with gcc, libasan and libubsan are two runtimes sharing the report file's
      # state, and with log_path set the reports end up split between stderr and the wrong file.
      echo "ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:suppressions=$supp/asan.supp"
      echo "LSAN_OPTIONS=suppressions=$supp/lsan.supp:print_suppressions=0"
      echo "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
      echo "HECTOR_TEST_TIME_SCALE=${HECTOR_TEST_TIME_SCALE:-4}"
      echo "HECTOR_REQUEST_TIMEOUT=${HECTOR_REQUEST_TIMEOUT:-120}"
      ;;
    tsan)
      echo "TSAN_OPTIONS=suppressions=$supp/tsan.supp:second_deadlock_stack=1:halt_on_error=0:log_path=$log/report"
      echo "HECTOR_TEST_TIME_SCALE=${HECTOR_TEST_TIME_SCALE:-8}"
      echo "HECTOR_REQUEST_TIMEOUT=${HECTOR_REQUEST_TIMEOUT:-240}"
      ;;
  esac
}

# Tests left out of the sanitizer runs, by ctest name, each with its reason.
excluded=(
  # Timing-bound on the hector CLI's own discovery windows, which no environment variable scales:
  # `--services existing` gives the roles 2 s to be ready and the observer's read-only `status`
  # reads the progress history ~2 s after matching; with DDS Security under ASan the handshakes take
  # longer, and the run failed at a different one of these each time (2026-12-22: "not ready and
  # compatible: hector-engine", then an observer listing 0 jobs).
  'integration\.SecureBus\.RolesDecideWhoSeesSubmitsAndCancelsAndTheMissionEqualsThePlainRun'
)
exclude_regex=$(IFS='|'; echo "${excluded[*]}")
if [[ -n "${SANITIZE_EXCLUDE:-}" ]]; then
  exclude_regex=${exclude_regex:+$exclude_regex|}$SANITIZE_EXCLUDE
fi

failed_any=0
summary=()
for preset in $presets; do
  build=build-$preset
  log_dir=$(mktemp -d "/tmp/hector-sanitize-$preset-XXXXXX")
  build_s=0
  if [[ -z "${SANITIZE_SKIP_BUILD:-}" ]]; then
    started=$SECONDS
    jobs=()
    [[ -n "${SANITIZE_BUILD_JOBS:-}" ]] && jobs=(-j "$SANITIZE_BUILD_JOBS")
    if ! cmake --preset "$preset" >"$log_dir/configure.log" 2>&1 ||
       ! cmake --build --preset "$preset" "${jobs[@]}" >"$log_dir/build.log" 2>&1; then
      tail -30 "$log_dir/build.log" "$log_dir/configure.log" 2>/dev/null
      summary+=("$(printf '%-5s build FAILED (logs in %s)' "$preset" "$log_dir")")
      failed_any=1
      continue
    fi
    build_s=$((SECONDS - started))
  fi
  env_list=()
  while read -r kv; do env_list+=("$kv"); done < <(sanitizer_env "$preset" "$log_dir")
  excl=()
  [[ -n "$exclude_regex" ]] && excl=(-E "$exclude_regex")
  mkdir -p "$log_dir/tmp"
  ./tests/support/clean_shm.sh
  started=$SECONDS
  (cd "$build" && env "${env_list[@]}" ctest --no-tests=error --output-on-failure -L 'unit|integration' \
      "${excl[@]}" "${ctest_args[@]}") >"$log_dir/ctest.log" 2>&1
  rc=$?
  test_s=$((SECONDS - started))
  ./tests/support/cleanup.sh "$root/$build/test-pids"
  # "100% tests passed, 0 tests failed out of 412"
  counts=$(grep -Eo '[0-9]+ tests failed out of [0-9]+' "$log_dir/ctest.log" | tail -1)
  n_failed=$(awk '{print $1}' <<<"${counts:-? x x x x ?}")
  n_run=$(awk '{print $NF}' <<<"${counts:-? x x x x ?}")
  # Report headers anywhere in ctest's output, the children's logs under TMPDIR and TSan's files.
  header='ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:|WARNING: ThreadSanitizer'
  grep -rIE --exclude=reports.txt -e "$header" "$log_dir" >"$log_dir/reports.txt" 2>/dev/null
  reports=$(wc -l <"$log_dir/reports.txt")
  line=$(printf '%-5s build %5ss  tests %4s run, %4s failed  %6ss  sanitizer reports %3s  (ctest rc %s; logs %s)' \
    "$preset" "$build_s" "$n_run" "$n_failed" "$test_s" "$reports" "$rc" "$log_dir")
  summary+=("$line")
  echo "$line"
  if [[ $rc -ne 0 || $reports -ne 0 ]]; then
    failed_any=1
    sed -n '/^The following tests FAILED:/,/^Errors while running/p' "$log_dir/ctest.log" | sed 's/^/    /'
    # The first 20 report lines (file: header); each full report is in its file.
    head -20 "$log_dir/reports.txt" | sed 's/^/    /'
  fi
done
echo
echo "sanitize:"
printf '%s\n' "${summary[@]}"
exit $failed_any
