#!/usr/bin/env bash
# Issue 18 item 4, measured (`make bench-hosts`; never a ctest): a 200-mission PATM sweep
# (10 initial payloads x 20 ISA deviations, concurrency 8, sequential schedule) over "hosts" that
# are network namespaces on a bridge (tests/support/netns.sh: own /dev/shm and hostname,
# addresses 10.203.0.<i> only, the lan profile's multicast discovery on the bridge):
#   - host 1: hector-orchestrator and the `hector sweep` client;
#   - hosts 2 and 3: one replica each of trim, engine and emissions, --threads 1, host 2 pinned
#     to CPU 0 and host 3 to CPU 1 (taskset): two one-core hosts on this two-core machine.
# Run "1 replica": host 2 only. Run "2 replicas": hosts 2 and 3 (the orchestrator expects 2 of
# each). Each run twice; prints the sweep's provenance.wall_time_s, each process's CPU seconds and
# the speed-up of the medians.
#
#   tests/bench/hosts_sweep.sh [BIN_DIR]      (default build/bin; BENCH_DOMAIN default 25,
#                                              HOSTS_SWEEP_RUNS default 2, HOSTS_SWEEP_SCHEDULE
#                                              sequential (default) | parallel: each mission's)
# Needs root (network namespaces), like the multi-host tests.
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:-$root/build/bin}
# Absolute: the hosts' processes start through nsenter, whose working directory may differ.
bin=$(cd "$bin" && pwd) || { echo "hosts_sweep: no binary directory ${1:-}" >&2; exit 1; }
failed=0
domain=${BENCH_DOMAIN:-25}
runs=${HOSTS_SWEEP_RUNS:-2}
schedule=${HOSTS_SWEEP_SCHEDULE:-sequential}
tag="bs$(( $$ % 10000 ))"
work=$(mktemp -d /tmp/hector-hosts-sweep-XXXXXX)
# shellcheck source=../support/netns.sh
source "$root/tests/support/netns.sh"
pids=()
labels=()
cpu_report=""
stop_all() {  # records each process's CPU seconds (utime + stime) before it stops
  local p i tck
  tck=$(getconf CLK_TCK)
  cpu_report=""
  for i in "${!pids[@]}"; do
    p=${pids[$i]}
    [[ -r /proc/$p/stat ]] || continue
    cpu_report+=" ${labels[$i]} $(awk -v t="$tck" '{printf "%.1f", ($14 + $15) / t}' "/proc/$p/stat") s,"
  done
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  pids=()
  labels=()
}
cleanup() { set +e; stop_all; netns_down; rm -rf "$work"; }
trap cleanup EXIT
netns_up "$tag" 3 || { echo "hosts_sweep: cannot create the hosts (needs root and iproute2)" >&2; exit 1; }

# The sweep: 10 payloads (0…72 kg, inside MTOW after the 160 kg pick-up) x 20 ISA deviations
# (-18…+20 K, inside the power available: patm-sweep.textproto's reasoning).
cat > "$work/sweep200.textproto" <<EOF
# proto-message: hector.doc.SweepStudy
header { kind: "sweep-study" name: "patm-sweep-200" version: 1
         provenance { source: "assumed" notes: "tests/bench/hosts_sweep.sh: 10 payloads x 20 ISA deviations" } }
mission: "$root/data/missions/patm.textproto"
axes { name: "payload_kg" grid { min: 0 step: 8 max: 72 } }
axes { name: "isa_dev_K" grid { min: -18 step: 2 max: 20 } }
concurrency: 8
EOF
"$bin/hector" validate "$work/sweep200.textproto" >/dev/null || { echo "hosts_sweep: the sweep document is invalid" >&2; exit 1; }

bus() { echo --profile lan --domain-id "$domain" --namespace "$1"; }
start() {  # host cpu ns role args…
  local h=$1 cpu=$2 ns=$3 role=$4
  shift 4
  local pin=()
  [[ -n "$cpu" ]] && pin=(taskset -c "$cpu")
  nsenter --target "${NETNS_HOLDER[$h]}" --mount --uts --net -- "${pin[@]}" "$bin/hector-$role" \
    $(bus "$ns") "$@" 2>"$work/$ns-$role-h$h.log" &
  pids+=($!)
  labels+=("$role@host$h")
}
wall() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["provenance"]["wall_time_s"])' "$1"; }
median() { sort -g | awk '{v[NR]=$1} END {if (NR) print v[int((NR+1)/2)]}'; }

declare -A med
for replicas in 1 2; do
  times=()
  for run in $(seq 1 "$runs"); do
    ns="hs-$tag-$replicas-$run"
    start 1 "" "$ns" orchestrator --state-dir "$work/state-$ns" --expect-replicas "$replicas"
    for h in $(seq 2 $((replicas + 1))); do
      for role in trim engine emissions; do start "$h" $((h - 2)) "$ns" "$role" --threads 1; done
    done
    if nsenter --target "${NETNS_HOLDER[1]}" --mount --uts --net -- "$bin/hector" sweep "$work/sweep200.textproto" \
        --services existing --schedule "$schedule" $(bus "$ns") --quiet --json "$work/$ns.json" >"$work/$ns.out" 2>&1; then
      t=$(wall "$work/$ns.json")
      times+=("$t")
      echo "$replicas replica(s), $schedule schedule, run $run: 200 missions in $t s"
    else
      echo "$replicas replica(s), run $run: the sweep failed: $(tail -3 "$work/$ns.out")" >&2
      failed=1
    fi
    stop_all
    echo "  CPU:${cpu_report%,}"
  done
  med[$replicas]=$(printf '%s\n' "${times[@]}" | median)
done
echo "medians: 1 replica ${med[1]:-?} s, 2 replicas ${med[2]:-?} s"
python3 -c 'import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); print(f"speed-up {a / b:.2f}x")' \
  "${med[1]:-0}" "${med[2]:-1}" 2>/dev/null || true
exit $failed
