#!/usr/bin/env bash
# Issue 16, multi-host: three network namespaces on a bridge, multicast dropped in each, every
# "host" with its own /dev/shm and hostname. One launch document puts fast-discovery-server and
# trim on host 1, engine on host 2, emissions and the orchestrator on host 3; `hector launch`
# runs on host 1. A client on host 2 runs the PATM: bit-identical to --in-process. SIGKILL the
# engine: launch restarts it and a second PATM still matches. `node list` from host 3 shows every
# process with its host. Stopping launch leaves no process and no shared-memory segment.
#
# usage: multihost_test.sh BIN_DIR SOURCE_DIR [DOMAIN]
# Needs root (network namespaces); where it cannot create them it says so and fails.
set -uo pipefail
bin="${1:?bin dir}"
src="${2:?source dir}"
domain="${3:-22}"
tag="$(( $$ % 100000 ))"
ns_name="mh-${tag}"
port=$(( 11800 + domain ))
work="$(mktemp -d /tmp/hector-multihost-XXXXXX)"
hosts=(1 2 3)
# shellcheck source=../support/netns.sh
source "$src/tests/support/netns.sh"

fail() { echo "FAIL: $*" >&2; exit 1; }
log() { echo "multihost: $*" >&2; }

cleanup() {
  set +e
  if [[ -n "${launch_pid:-}" ]] && kill -0 "$launch_pid" 2>/dev/null; then
    kill -TERM "$launch_pid"; sleep 2; kill -KILL "$launch_pid" 2>/dev/null
  fi
  netns_down
  [[ "${keep:-0}" == 1 ]] || rm -rf "$work"
}
trap cleanup EXIT

netns_up "$tag" 3 --no-multicast || fail "cannot set up three hosts on a bridge (see above)"
on_host 2 hostname | grep -qx host2 || fail "host 2 does not have its own hostname"

# ---------------------------------------------------------------- the launch document
cat > "$work/three.textproto" <<EOF
# proto-message: hector.doc.Launch
header { kind: "launch" name: "three-hosts" version: 1 provenance { source: "assumed" notes: "multihost_test.sh" } }
profile: "lan"
domain_id: ${domain}
namespace: "${ns_name}"
discovery_server { host: "h1" port: ${port} }
restart { mode: "on-failure" max_restarts: 3 backoff_initial_s: 0.5 backoff_max_s: 2 }
ready_timeout_s: 90
EOF
for h in "${hosts[@]}"; do
  case $h in
    1) procs='processes { role: "trim" }' ;;
    2) procs='processes { role: "engine" }' ;;
    3) procs='processes { role: "emissions" } processes { role: "orchestrator" args: ["--state-dir", "'"$work"'/orch-state"] }' ;;
  esac
  cat >> "$work/three.textproto" <<EOF
hosts {
  name: "h${h}" address: "10.203.0.${h}"
  command_prefix: ["nsenter", "--target", "${NETNS_HOLDER[$h]}", "--mount", "--uts", "--net", "--"]
  ${procs}
}
EOF
done
"$bin/hector" launch --check "$work/three.textproto" > "$work/plan.txt" || fail "launch --check: $(cat "$work/plan.txt")"
grep -q 'fast-discovery-server' "$work/plan.txt" || fail "the plan has no discovery server"

# Not through on_host: a backgrounded function is a subshell, and $! must be launch itself.
nsenter --target "${NETNS_HOLDER[1]}" --mount --uts --net -- "$bin/hector" launch "$work/three.textproto" \
  --log-dir "$work/logs" > "$work/launch.out" 2> "$work/launch.err" &
launch_pid=$!
for _ in $(seq 1 240); do
  grep -q "processes ready" "$work/launch.err" && break
  kill -0 "$launch_pid" 2>/dev/null || { keep=1; fail "launch ended: $(cat "$work/launch.err")"; }
  sleep 0.5
done
grep -q "processes ready" "$work/launch.err" || { keep=1; fail "not ready in 120 s: $(cat "$work/launch.err")"; }
log "ready: $(grep -c ' ready ' "$work/launch.out") rows"

bus=(--profile lan --discovery-server "0@10.203.0.1:${port}" --domain-id "$domain" --namespace "$ns_name")
mission="$src/data/missions/patm.textproto"
"$bin/hector" run "$mission" --in-process --quiet --json "$work/in.json" || fail "in-process PATM"

same_totals() {  # the mission totals of two result files, bit for bit
  python3 - "$1" "$2" <<'EOF'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
def totals(r):
    # Everything but where it was computed: provenance and each segment's serving instances.
    out = {k: v for k, v in r.items() if k != "provenance"}
    out["segments"] = [{k: v for k, v in s.items() if "instance" not in k} for s in r["segments"]]
    return out
ta, tb = totals(a), totals(b)
diff = [k for k in sorted(set(ta) | set(tb)) if ta.get(k) != tb.get(k)]
if diff:
    print("differs in:", diff[:10]); sys.exit(1)
EOF
}

on_host 2 "$bin/hector" run "$mission" --services existing --quiet --json "$work/svc1.json" "${bus[@]}" \
  2> "$work/run1.err" || { keep=1; fail "PATM from host 2: $(cat "$work/run1.err")"; }
same_totals "$work/in.json" "$work/svc1.json" || fail "PATM through three hosts differs from --in-process"
log "PATM 1 from host 2 equals --in-process"

# ---------------------------------------------------------------- node list from host 3
on_host 3 "$bin/hector" node list --json --timeout 5 "${bus[@]}" > "$work/nodes.json" || fail "node list"
python3 - "$work/nodes.json" <<'EOF' || fail "node list from host 3: $(cat "$work/nodes.json")"
import json, sys
nodes = {n["role"]: n for n in json.load(open(sys.argv[1]))["nodes"]}
want = {"trim": "host1", "engine": "host2", "emissions": "host3", "orchestrator": "host3"}
for role, host in want.items():
    n = nodes.get(role)
    assert n is not None, f"no {role} in the node list"
    assert n["host"] == host, f"{role} on {n['host']}, not {host}"
    assert n["state"] == "ready" and not n["stale"], f"{role} is {n['state']} stale={n['stale']}"
EOF
engine_pid=$(python3 -c 'import json,sys; print([n["pid"] for n in json.load(open(sys.argv[1]))["nodes"] if n["role"]=="engine"][0])' "$work/nodes.json")
log "node list from host 3 shows every process with its host; engine pid $engine_pid"

# ---------------------------------------------------------------- SIGKILL the engine on host 2
kill -KILL "$engine_pid" || fail "cannot kill the engine ($engine_pid)"
for _ in $(seq 1 120); do
  grep -q 'engine-h2 on h2 ready again' "$work/launch.err" && break
  sleep 0.5
done
grep -q 'engine-h2 on h2 ready again' "$work/launch.err" || { keep=1; fail "the engine was not restarted: $(cat "$work/launch.err"; echo "launch $launch_pid: $(cat /proc/$launch_pid/wchan 2>/dev/null)"; ps -o pid,stat,wchan:20,args --ppid "$launch_pid")"; }
log "launch restarted the engine"
on_host 2 "$bin/hector" run "$mission" --services existing --quiet --json "$work/svc2.json" "${bus[@]}" \
  2> "$work/run2.err" || { rc2=$?; keep=1; fail "PATM after the restart (exit $rc2, work $work): $(cat "$work/run2.err")"; }
same_totals "$work/in.json" "$work/svc2.json" || fail "PATM after the engine restart differs from --in-process"
log "PATM 2 after the restart equals --in-process"

# ---------------------------------------------------------------- stop everything
kill -TERM "$launch_pid"
for _ in $(seq 1 120); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.5; done
kill -0 "$launch_pid" 2>/dev/null && { keep=1; fail "launch did not stop within 60 s"; }
wait "$launch_pid"; rc=$?
launch_pid=""
[[ $rc -eq 0 ]] || { keep=1; fail "launch exited $rc: $(tail -20 "$work/launch.err")"; }
left=$(pgrep -f -- "--namespace ${ns_name}" || true)
[[ -z "$left" ]] || fail "processes left after launch stopped: $(ps -o pid,args -p $left)"
pgrep -f "fast-discovery-server .* -p ${port}" >/dev/null && fail "the discovery server was left running"
for h in "${hosts[@]}"; do
  segs=$(on_host "$h" sh -c 'ls /dev/shm' | grep -c fastrtps || true)
  [[ "$segs" -eq 0 ]] || keep=1 fail "host $h: $segs Fast DDS shared-memory files left: $(on_host "$h" ls -la --time-style=full-iso /dev/shm; date +%T.%N; grep -h 'guid\|pid' "$work"/logs/h${h}-*.log | head -5)"
done
log "launch stopped everything; no process or shared-memory segment left"
echo "PASS"
