#!/usr/bin/env bash
# The three-host transcript of docs/operations.md: three network-namespace "hosts" on a bridge
# (multicast dropped), one launch document, the PATM from host 2, `node list` from host 3, stop.
# With SECURE=1: multicast discovery, the secure-lan profile and identities from
# `hector security init` (the launch gives each process its role's); the PATM runs as operator,
# `node list` as observer, and a participant without an identity looks on.
# Root only. usage: [SECURE=1] docs/examples/three_hosts_transcript.sh [BUILD_BIN_DIR]
set -uo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$(realpath "${1:-$src/build/bin}")"
work="$(mktemp -d /tmp/hector-three-hosts-XXXXXX)"
source "$src/tests/support/netns.sh"
trap 'netns_down; [[ -n "${KEEP:-}" ]] || rm -rf "$work"' EXIT
show() { echo "\$ $*"; }
if [[ -n "${SECURE:-}" ]]; then
  netns_up "$$" 3 || exit 1
  show "hector security init sec --domain-id 25 | tail -1"
  "$bin/hector" security init "$work/sec" --domain-id 25 | tail -1 | sed "s|$work|/tmp/hector-three-hosts-XXXX|g"
  bus_doc="profile: \"secure-lan\" security_dir: \"$work/sec\""
else
  netns_up "$$" 3 --no-multicast || exit 1
  bus_doc='profile: "lan" discovery_server { host: "h1" }'
fi
{
  cat <<EOF2
# proto-message: hector.doc.Launch
header { kind: "launch" name: "three-hosts" version: 1 provenance { source: "assumed" } }
$bus_doc
domain_id: 25
namespace: "site-a"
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
if [[ -n "${SECURE:-}" ]]; then
  bus=(--profile secure-lan --domain-id 25 --namespace site-a)
  echo; show "[host2] hector run data/missions/patm.textproto --services existing ${bus[*]} --identity sec/operator | head -4"
  on_host 2 "$bin/hector" run "$src/data/missions/patm.textproto" --services existing --quiet "${bus[@]}" \
    --identity "$work/sec/operator" 2>/dev/null | head -4
  echo; show "[host3] hector node list ${bus[*]} --identity sec/observer"
  on_host 3 "$bin/hector" node list "${bus[@]}" --identity "$work/sec/observer" 2>/dev/null
  echo; show "[host3] hector topic list --profile lan --domain-id 25 --namespace site-a --timeout 3   # no identity"
  on_host 3 "$bin/hector" topic list --profile lan --domain-id 25 --namespace site-a --timeout 3 2>&1 | grep -v warning
else
  bus=(--profile lan --discovery-server 10.203.0.1 --domain-id 25 --namespace site-a)
  echo; show "[host2] hector run data/missions/patm.textproto --services existing ${bus[*]} | head -4"
  on_host 2 "$bin/hector" run "$src/data/missions/patm.textproto" --services existing --quiet "${bus[@]}" 2>/dev/null | head -4
  echo; show "[host3] hector node list ${bus[*]}"
  on_host 3 "$bin/hector" node list "${bus[@]}" 2>/dev/null
fi
echo; show "kill -TERM <launch>"
kill -TERM "$pid"; wait "$pid"; echo "(launch exit $?)"
grep -E 'signal|stopped' "$work/launch.err"
