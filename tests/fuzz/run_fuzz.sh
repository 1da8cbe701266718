#!/usr/bin/env bash
# `make fuzz` (issue 17 item 4): builds the fuzz preset (clang-16, libFuzzer + ASan + UBSan) and
# runs every fuzz target of tests/fuzz for FUZZ_SECONDS (default 60) each. New inputs that add
# coverage are merged into tests/fuzz/corpus/<target>/ (minimised with -merge=1); a crash, leak,
# timeout or out-of-memory reproducer is saved under tests/fuzz/crashes/<target>/, where make test
# replays it (unit.FuzzReplay.<target>). One line per target: seconds, execs, exec/s, coverage
# (cov: edges, ft: features), corpus size, reproducers. Exit 1 when any target found something.
#
#   FUZZ_SECONDS=60 FUZZ_TARGETS="chunks documents" FUZZ_BUILD_JOBS=1 tests/fuzz/run_fuzz.sh
#   FUZZ_SKIP_BUILD=1   use build-fuzz as it is
#   FUZZ_TIMEOUT=25     seconds one input may take before it is a timeout finding (every hector
#                       input takes well under 1 s; on a machine loaded ~6x per core a 158-byte
#                       launch document once took 11 s inside ASan's allocator, 0.39 s when replayed)
set -uo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
seconds=${FUZZ_SECONDS:-60}
timeout_s=${FUZZ_TIMEOUT:-25}
targets=${FUZZ_TARGETS:-"chunks documents requests result_codec"}
build=build-fuzz
# The committed corpus stays small (make test replays it; the repository carries it): after the
# merge, at most this many KiB and files per target are kept, smallest inputs first (the merge already
# prefers the smaller of two inputs with the same features).
budget_kib=${FUZZ_CORPUS_KIB:-400}
budget_files=${FUZZ_CORPUS_FILES:-1000}

# Longest input per target: documents must fit the shipped aircraft (12 KB) untruncated; the
# binary targets need far less than libFuzzer's default of 4096 bytes only for chunks' round trip.
max_len() {
  case "$1" in
    documents) echo 16384 ;;
    *) echo 4096 ;;
  esac
}

if [[ -z "${FUZZ_SKIP_BUILD:-}" ]]; then
  ./deploy/install-deps.sh --fuzz || exit 1
  cmake --preset fuzz >/dev/null || exit 1
  jobs=()
  [[ -n "${FUZZ_BUILD_JOBS:-}" ]] && jobs=(-j "$FUZZ_BUILD_JOBS")
  cmake --build --preset fuzz "${jobs[@]}" || exit 1
fi

# Leaks are findings too; symbolized reports need llvm-symbolizer (llvm-16).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-/usr/lib/llvm-16/bin/llvm-symbolizer}

log_dir=$(mktemp -d /tmp/hector-fuzz-logs-XXXXXX)
found=0
summary=()
for t in $targets; do
  exe=$build/bin/fuzz_$t
  corpus=tests/fuzz/corpus/$t
  crashes=tests/fuzz/crashes/$t
  mkdir -p "$corpus" "$crashes"
  new=$(mktemp -d /tmp/hector-fuzz-new-XXXXXX)
  before=$(ls "$crashes" | wc -l)
  started=$SECONDS
  # New inputs go to $new (the first directory); the committed corpus is read only here.
  "$exe" -max_total_time="$seconds" -max_len="$(max_len "$t")" -timeout="$timeout_s" -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -print_final_stats=1 -artifact_prefix="$crashes/" "$new" "$corpus" >"$log_dir/$t.log" 2>&1
  rc=$?
  ran=$((SECONDS - started))  # shorter than asked when the target stopped at a finding
  # Minimise committed corpus + new inputs into a fresh directory, then replace the corpus.
  min=$(mktemp -d /tmp/hector-fuzz-min-XXXXXX)
  if "$exe" -merge=1 -max_len="$(max_len "$t")" -timeout="$timeout_s" -rss_limit_mb=2048 "$min" "$corpus" "$new" \
       >"$log_dir/$t.merge.log" 2>&1 && [[ $(ls "$min" | wc -l) -gt 0 ]]; then
    rm -f "$corpus"/*
    total=0
    kept=0
    while read -r size file; do
      (( total + size > budget_kib * 1024 || kept >= budget_files )) && break
      kept=$((kept + 1))
      cp "$min/$file" "$corpus/"
      total=$((total + size))
    done < <(cd "$min" && find . -type f -printf '%s %P\n' | sort -n)
  fi
  rm -rf "$new" "$min"
  after=$(ls "$crashes" | wc -l)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log_dir/$t.log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log_dir/$t.log" | tail -1)
  cov=$(grep -Eo 'cov: [0-9]+ ft: [0-9]+' "$log_dir/$t.log" | tail -1)
  line=$(printf '%-13s %4ss  execs %-9s %6s/s  %-22s corpus %3s files %6s KiB  reproducers +%s (rc %s)' \
    "$t" "$ran" "${execs:-?}" "${rate:-?}" "${cov:-cov: ?}" "$(ls "$corpus" | wc -l)" \
    "$(( $(du -sb "$corpus" | cut -f1) / 1024 ))" "$((after - before))" "$rc")
  summary+=("$line")
  echo "$line"
  if [[ $rc -ne 0 || $after -ne $before ]]; then
    found=1
    grep -m1 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|fuzz property violated' \
      "$log_dir/$t.log" | sed 's/^/    /'
  fi
done
echo
echo "fuzz: $seconds s per target, logs in $log_dir"
printf '%s\n' "${summary[@]}"
exit $found
