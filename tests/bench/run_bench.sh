#!/usr/bin/env bash
# `make bench` (issue 18 item 6): builds the bench preset (the dev flags plus the benchmark
# executables, in build-bench/) and prints ONE table, so a regression shows as a number against
# the previous row in docs/benchmarks.md:
#   - per model evaluation (trim warm/cold, engine warm/cold, equilibrium, reactor chain
#     warm/cold): median wall time over BENCH_REPEATS repetitions (hector-model-bench) and the
#     callgrind instruction count of one evaluation (collection on around the measured calls only:
#     a number that does not move with the machine's load);
#   - PATM and LEM: the orchestrator's run time (`provenance.wall_time_s`, median of
#     BENCH_MISSION_RUNS runs) in-process, through the services (sequential, 1 replica each) and
#     through the services in parallel (2 replicas each);
#   - the request/reply round trip (hector-rpc-bench: 1 request in flight, 1 point, median).
# Loopback only, DDS domain BENCH_DOMAIN (default 26), a fresh namespace per run (`--services
# private`). Not part of make test. Needs no network.
#
#   BENCH_REPEATS=20 BENCH_MISSION_RUNS=3 BENCH_SKIP_BUILD=1 BENCH_NO_CALLGRIND=1 tests/bench/run_bench.sh
set -uo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
repeats=${BENCH_REPEATS:-20}
runs=${BENCH_MISSION_RUNS:-3}
domain=${BENCH_DOMAIN:-26}
bin=$root/build-bench/bin

if [[ -z "${BENCH_SKIP_BUILD:-}" ]]; then
  ./deploy/install-deps.sh --bench || exit 1
  cmake --preset bench >/dev/null || exit 1
  # Only what the table runs (the tests are built by make test, in build/).
  cmake --build --preset bench --target hector-model-bench hector-rpc-bench hector-test-echo hector \
    hector-trim hector-engine hector-emissions hector-orchestrator || exit 1
fi
out=$(mktemp -d /tmp/hector-bench-XXXXXX)
rows=()
row() { rows+=("$(printf '| %s | %s | %s | %s |' "$1" "$2" "$3" "$4")"); }
failed=0

# --- per evaluation ---------------------------------------------------------------------------
"$bin/hector-model-bench" --repeats "$repeats" >"$out/models.txt" 2>&1 || failed=1
declare -A median_us
while read -r name _ median _; do
  median_us[$name]=$median
done < <(grep -E '^[a-z_]+ +median' "$out/models.txt")
declare -A ir
if [[ -z "${BENCH_NO_CALLGRIND:-}" ]] && command -v valgrind >/dev/null; then
  for c in "${!median_us[@]}"; do
    valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$out/cg.$c" \
      "$bin/hector-model-bench" --repeats 1 --case "$c" --callgrind >"$out/cg.$c.txt" 2>"$out/cg.$c.err" || {
        failed=1; continue; }
    evaluations=$(sed -n 's/.*evaluations *\([0-9]*\).*/\1/p' "$out/cg.$c.txt")
    total=$(sed -n 's/^summary: *\([0-9]*\).*/\1/p' "$out/cg.$c")
    [[ -n "$evaluations" && -n "$total" && "$evaluations" -gt 0 ]] && ir[$c]=$((total / evaluations))
  done
fi
for c in trim_warm trim_cold engine_warm engine_cold equilibrium chain_warm chain_cold; do
  [[ -n "${median_us[$c]:-}" ]] || continue
  row "$c" "${median_us[$c]} µs" "${ir[$c]:-—}" "hector-model-bench --repeats $repeats --case $c"
done

# --- missions ---------------------------------------------------------------------------------
median() { sort -g | awk '{v[NR]=$1} END {if (NR) print v[int((NR+1)/2)]; else print "—"}'; }
mission() {  # label file args...
  local label=$1 file=$2
  shift 2
  local times=() k
  for ((k = 0; k < runs; k++)); do
    if "$bin/hector" run "$file" --quiet --json "$out/m.json" "$@" >"$out/m.log" 2>&1; then
      times+=("$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["provenance"]["wall_time_s"])' "$out/m.json")")
    else
      failed=1
      echo "bench: $label failed: $(tail -3 "$out/m.log")" >&2
    fi
  done
  local m
  m=$(printf '%s\n' "${times[@]}" | grep -v '^$' | median)
  row "$label" "$(printf '%.3f s' "$m" 2>/dev/null || echo "$m")" "—" "hector run $(basename "$file") $*"
}
for name in patm lem; do
  f=data/missions/$name.textproto
  mission "${name^^} in-process" "$f" --in-process
  mission "${name^^} services, sequential" "$f" --services private --domain-id "$domain"
  mission "${name^^} services, parallel, 2 replicas" "$f" --services private --replicas 2 \
    --schedule parallel --domain-id "$domain"
done

# --- round trip -------------------------------------------------------------------------------
if "$bin/hector-rpc-bench" --domain-id "$domain" --round-trips 2000 >"$out/rpc.txt" 2>&1; then
  rt=$(awk -F'|' '$2+0 == 1 && $3+0 == 1 {gsub(/ /, "", $4); print $4; exit}' "$out/rpc.txt")
  row "round trip (1 in flight, 1 point)" "${rt:-?} µs" "—" "hector-rpc-bench --round-trips 2000"
else
  failed=1
fi

echo
echo "make bench, $(date -u +%Y-%m-%d) on $(nproc) cores, commit $(git rev-parse --short HEAD 2>/dev/null || echo ?)"
echo "| quantity | median | instructions (callgrind) | command |"
echo "|---|---|---|---|"
printf '%s\n' "${rows[@]}"
echo
echo "raw output in $out"
exit $failed
