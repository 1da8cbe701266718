# Sourced by the multi-host tests and benchmarks: N "hosts" as network namespaces on a bridge,
# each with its own /dev/shm and hostname (held by one process every command of the host joins:
# fastdds-notes, "Several hosts on one machine"), addresses 10.203.0.<i>/24 only, optionally with
# multicast dropped. Names start with hmh<tag> so tests/support/clean_netns.sh finds leftovers.
#
#   netns_up TAG COUNT [--no-multicast]   → sets NETNS_HOLDER[i] (i = 1..COUNT)
#   on_host I COMMAND…                    → runs COMMAND on host I (foreground)
#   host_prefix I                         → the argv prefix (for a launch document's command_prefix)
#   netns_down                            → kills everything in the namespaces and removes them
declare -A NETNS_HOLDER
NETNS_PREFIX=""
NETNS_BRIDGE=""
NETNS_COUNT=0

netns_up() {
  local tag="$1" count="$2" mcast="${3:-}"
  NETNS_PREFIX="hmh${tag}"
  NETNS_BRIDGE="hbr${tag}"
  NETNS_COUNT="$count"
  [[ $(id -u) -eq 0 ]] || { echo "needs root to create network namespaces (CI runs as root)" >&2; return 1; }
  local tool
  for tool in ip nft nsenter unshare; do
    command -v "$tool" >/dev/null || { echo "$tool is missing (deploy/install-deps.sh installs it)" >&2; return 1; }
  done
  ip link add "$NETNS_BRIDGE" type bridge || { echo "cannot create a bridge" >&2; return 1; }
  ip link set "$NETNS_BRIDGE" up
  local h ns
  for h in $(seq 1 "$count"); do
    ns="${NETNS_PREFIX}-${h}"
    ip netns add "$ns" || { echo "cannot create network namespace $ns" >&2; return 1; }
    ip link add "${NETNS_PREFIX}v${h}" type veth peer name "${NETNS_PREFIX}p${h}"
    ip link set "${NETNS_PREFIX}p${h}" netns "$ns"
    ip link set "${NETNS_PREFIX}v${h}" master "$NETNS_BRIDGE" up
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "10.203.0.${h}/24" dev "${NETNS_PREFIX}p${h}"
    ip -n "$ns" link set "${NETNS_PREFIX}p${h}" up
    if [[ "$mcast" == "--no-multicast" ]]; then
      ip netns exec "$ns" nft -f - <<'NFT' || { echo "nft rules in $ns" >&2; return 1; }
table inet hector_mcast {
  chain out { type filter hook output priority 0; ip daddr 224.0.0.0/4 drop; }
  chain in { type filter hook input priority 0; ip daddr 224.0.0.0/4 drop; }
}
NFT
    else
      ip -n "$ns" route add 224.0.0.0/4 dev "${NETNS_PREFIX}p${h}"
    fi
    ip netns exec "$ns" unshare --mount --uts --propagation private \
      sh -c "mount -t tmpfs tmpfs /dev/shm && hostname host${h} && exec sleep 100000" 2>/dev/null &
    NETNS_HOLDER[$h]=$!
    disown "${NETNS_HOLDER[$h]}"
  done
  sleep 0.5
  for h in $(seq 1 "$count"); do
    kill -0 "${NETNS_HOLDER[$h]}" 2>/dev/null || { echo "the namespace holder of host $h died" >&2; return 1; }
  done
}

host_prefix() { echo "nsenter --target ${NETNS_HOLDER[$1]} --mount --uts --net --"; }

on_host() { local h="$1"; shift; nsenter --target "${NETNS_HOLDER[$h]}" --mount --uts --net -- "$@"; }

netns_down() {
  local h ns p
  for h in $(seq 1 "$NETNS_COUNT"); do
    ns="${NETNS_PREFIX}-${h}"
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
    ip netns del "$ns" 2>/dev/null
    ip link del "${NETNS_PREFIX}v${h}" 2>/dev/null
  done
  [[ -n "$NETNS_BRIDGE" ]] && ip link del "$NETNS_BRIDGE" 2>/dev/null
  return 0
}
