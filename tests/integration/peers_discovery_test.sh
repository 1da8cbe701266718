#!/usr/bin/env bash
# Issue 16, discovery that scales: in a network namespace with multicast dropped, five hector
# services on one host discover each other and a sixth participant (`node list`) through
# deploy/profiles/peers.xml's initial peers alone — its maxInitialPeersRange 32 reaches
# participant ids beyond the default 4. Control: the same profile with the range cut to 4 misses
# at least one of them (the test means something).
#
# usage: peers_discovery_test.sh BIN_DIR SOURCE_DIR [DOMAIN]
set -uo pipefail
bin="${1:?bin dir}"
src="${2:?source dir}"
domain="${3:-23}"
tag="$(( $$ % 100000 ))"
ns="hmh${tag}-peers"
work="$(mktemp -d /tmp/hector-peers-XXXXXX)"
fail() { echo "FAIL: $*" >&2; exit 1; }
cleanup() {
  set +e
  for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
  ip netns del "$ns" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
[[ $(id -u) -eq 0 ]] || fail "needs root to create a network namespace (CI runs as root)"
ip netns add "$ns" || fail "cannot create network namespace $ns"
ip -n "$ns" link set lo up
ip netns exec "$ns" nft -f - <<EOF2 || fail "nft rules"
table inet hector_mcast {
  chain out { type filter hook output priority 0; ip daddr 224.0.0.0/4 drop; }
  chain in { type filter hook input priority 0; ip daddr 224.0.0.0/4 drop; }
}
EOF2
sed 's|<maxInitialPeersRange>32</maxInitialPeersRange>|<maxInitialPeersRange>4</maxInitialPeersRange>|' \
  "$src/deploy/profiles/peers.xml" > "$work/peers-range4.xml"
grep -q '<maxInitialPeersRange>4<' "$work/peers-range4.xml" || fail "could not derive the range-4 control profile"

count_nodes() {  # profile → number of ready services node list sees from a sixth participant
  local profile="$1" name="$2" pids=() i=0
  for role in trim trim engine engine emissions; do
    i=$((i + 1))
    ip netns exec "$ns" "$bin/hector-$role" --profile "$profile" --domain-id "$domain" \
      --namespace "peers-$tag" --instance-name "$role-$name-$i" 2> "$work/$name-$i.log" &
    pids+=($!)
  done
  # Until all five are seen (services start slowly on a loaded machine), at most 5 listings;
  # the range-4 control can never see the fifth: it and the sixth participant never contact
  # each other (both have participant ids >= 4).
  local seen=0 try
  for try in 1 2 3 4 5; do
    sleep 1
    ip netns exec "$ns" "$bin/hector" node list --json --timeout 4 --profile "$profile" \
      --domain-id "$domain" --namespace "peers-$tag" > "$work/$name.json" 2>/dev/null
    seen=$(python3 -c 'import json,sys; print(sum(1 for n in json.load(open(sys.argv[1]))["nodes"] if n["state"]=="ready" and not n["stale"]))' "$work/$name.json" 2>/dev/null || echo 0)
    [[ "$seen" -ge 5 ]] && break
  done
  kill -TERM "${pids[@]}" 2>/dev/null
  wait "${pids[@]}" 2>/dev/null
  echo "$seen"
}

n32=$(count_nodes "$src/deploy/profiles/peers.xml" range32)
n4=$(count_nodes "$work/peers-range4.xml" range4)
echo "peers: range 32 sees $n32 of 5 services, range 4 sees $n4" >&2
[[ "$n32" -eq 5 ]] || fail "with maxInitialPeersRange 32, node list saw $n32 of 5 services"
[[ "$n4" -lt 5 ]] || fail "the range-4 control saw all 5 services: the test does not exercise the range"
echo PASS
