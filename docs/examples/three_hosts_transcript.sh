#!/usr/bin/env bash
# The three-host transcript of docs/operations.md: three network-namespace "hosts" on a bridge
# (multicast dropped), one launch document, the PATM from host 2, `node list` from host 3, stop.
# Root only. usage: docs/examples/three_hosts_transcript.sh [BUILD_BIN_DIR]
set -uo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$(realpath "${1:-$src/build/bin}")"
work="$(mktemp -d /tmp/hector-three-hosts-XXXXXX)"
source "$src/tests/support/netns.sh"
trap 'netns_down; [[ -n "${KEEP:-}" ]] || rm -rf "$work"' EXIT
netns_up "$$" 3 --no-multicast || exit 1
show() { echo "\$ $*"; }
{
  cat <<EOF2
# proto-message: hector.doc.Launch
header { kind: "launch" name: "three-hosts" version: 1 provenance { source: "assumed" } }
profile: "lan"
domain_id: 25
namespace: "site-a"
discovery_server { host: "h1" }
restart { mode: "on-failure" max_restarts: 5 backoff_initial_s: 1 }
EOF2
  for h in 1 2 3; do
    case $h in
      1) p='processes { role: "trim" }' ;;
      2) p='processes { role: "engine" }' ;;
      3) p="processes { role: \"emissions\" } processes { role: \"orchestrator\" args: [\"--state-dir\", \"$work/orch\"] }" ;;
    esac
    echo "hosts { name: \"h$h\" address: \"10.203.0.$h\" command_prefix: [$(host_prefix $h | sed 's/\([^ ]*\)/"\1",/g; s/,$//')] $p }"
  done
} > "$work/three-hosts.textproto"
show hector launch three-hosts.textproto
nsenter --target "${NETNS_HOLDER[1]}" --mount --uts --net -- "$bin/hector" launch "$work/three-hosts.textproto" \
  --log-dir "$work/logs" > "$work/launch.out" 2> "$work/launch.err" &
pid=$!
for _ in $(seq 1 200); do grep -q 'processes ready' "$work/launch.err" && break; sleep 0.3; done
cat "$work/launch.out"; grep -v warning "$work/launch.err"
bus=(--profile lan --discovery-server 10.203.0.1 --domain-id 25 --namespace site-a)
echo; show "[host2] hector run data/missions/patm.textproto --services existing --profile lan --discovery-server 10.203.0.1 --domain-id 25 --namespace site-a | head -4"
on_host 2 "$bin/hector" run "$src/data/missions/patm.textproto" --services existing --quiet "${bus[@]}" 2>/dev/null | head -4
echo; show "[host3] hector node list --profile lan --discovery-server 10.203.0.1 --domain-id 25 --namespace site-a"
on_host 3 "$bin/hector" node list "${bus[@]}" 2>/dev/null
echo; show "kill -TERM <launch>"
kill -TERM "$pid"; wait "$pid"; echo "(launch exit $?)"
grep -E 'signal|stopped' "$work/launch.err"
