#!/usr/bin/env bash
# Issue 18 item 2, by hand (not a ctest): the 12-mission PATM sweep (data/studies/patm-sweep.textproto)
# through one replica of each service started with --threads T, T = 1 and 2, two runs each, then
# in-process. Loopback, DDS domain 26 (BENCH_DOMAIN), a fresh namespace per run; prints the
# sweep's provenance.wall_time_s.   tests/bench/threads_sweep.sh [BIN_DIR]   (default build/bin)
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:-$root/build/bin}
domain=${BENCH_DOMAIN:-26}
cd "$root"
out=$(mktemp -d /tmp/hector-threads-sweep-XXXXXX)
wall() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["provenance"]["wall_time_s"])' "$1"; }
for t in 1 2; do
  for run in 1 2; do
    ns=threads-sweep-$t-$run-$$
    pids=()
    for role in trim engine emissions orchestrator; do
      extra=()
      [[ $role == orchestrator ]] && extra=(--state-dir "$out/state-$t-$run")
      "$bin/hector-$role" --domain-id "$domain" --namespace "$ns" --threads "$t" "${extra[@]}" \
        2>"$out/$role-$t-$run.log" &
      pids+=($!)
    done
    if "$bin/hector" sweep data/studies/patm-sweep.textproto --services existing --domain-id "$domain" \
        --namespace "$ns" --quiet --json "$out/sweep-$t-$run.json" >/dev/null 2>&1; then
      echo "threads $t run $run: sweep $(wall "$out/sweep-$t-$run.json") s"
    else
      echo "threads $t run $run: sweep failed (logs in $out)"
    fi
    kill -TERM "${pids[@]}"
    wait
  done
done
"$bin/hector" sweep data/studies/patm-sweep.textproto --in-process --quiet --json "$out/in.json" >/dev/null 2>&1 &&
  echo "in-process: sweep $(wall "$out/in.json") s"
rm -rf "$out"
