#!/usr/bin/env bash
# Benchmark (issue 16): time from `hector launch` start to a ready set of 3 hosts × 4 processes
# (trim, engine, emissions, orchestrator on each), on network-namespace hosts on a bridge, with
#   multicast         lan profile, multicast discovery;
#   discovery-server  multicast dropped, fast-discovery-server on host 1 (--discovery-server);
#   secure            as multicast with the secure-lan profile and `hector security init`
#                     identities (the shipped fast-discovery-server is unsecured, so a launch
#                     document does not combine the two).
# Each mode runs RUNS times (default 3); prints every run and the median. Root only.
# usage: discovery_bench.sh BIN_DIR SOURCE_DIR [RUNS] [MODES…]
set -uo pipefail
bin="$(realpath "${1:?bin dir}")"
src="$(realpath "${2:?source dir}")"
runs="${3:-3}"
shift 3 2>/dev/null || shift $#
modes=("${@:-multicast discovery-server secure}")
read -r -a modes <<< "${modes[*]}"
domain=24
work="$(mktemp -d /tmp/hector-discovery-bench-XXXXXX)"
source "$src/tests/support/netns.sh"
trap 'netns_down; rm -rf "$work"' EXIT

run_once() {  # mode → seconds to ready (or "failed")
  local mode="$1" tag="$(( ($$ + RANDOM) % 100000 ))" profile="lan" extra="" h
  if [[ "$mode" == multicast || "$mode" == secure ]]; then
    netns_up "$tag" 3 || return 1
  else
    netns_up "$tag" 3 --no-multicast || return 1
    extra='discovery_server { host: "h1" port: 11824 }'
  fi
  if [[ "$mode" == secure ]]; then
    profile="secure-lan"
    "$bin/hector" security init "$work/sec-$tag" --domain-id "$domain" >/dev/null 2>&1 || { echo "no-security"; netns_down; return 0; }
    extra="security_dir: \"$work/sec-$tag\""
  fi
  {
    echo '# proto-message: hector.doc.Launch'
    echo 'header { kind: "launch" name: "bench" version: 1 provenance { source: "assumed" } }'
    echo "profile: \"$profile\" domain_id: $domain namespace: \"bench-$tag\" ready_timeout_s: 120 $extra"
    for h in 1 2 3; do
      echo "hosts { name: \"h$h\" address: \"10.203.0.$h\" command_prefix: [$(host_prefix $h | sed 's/\([^ ]*\)/"\1",/g; s/,$//')]"
      echo "  processes { role: \"trim\" } processes { role: \"engine\" } processes { role: \"emissions\" }"
      echo "  processes { role: \"orchestrator\" args: [\"--state-dir\", \"$work/orch-$tag-$h\"] } }"
    done
  } > "$work/bench-$tag.textproto"
  nsenter --target "${NETNS_HOLDER[1]}" --mount --uts --net -- "$bin/hector" launch "$work/bench-$tag.textproto" \
    --log-dir "$work/logs-$tag" > /dev/null 2> "$work/launch-$tag.err" &
  local pid=$!
  for _ in $(seq 1 300); do
    grep -q -e 'processes ready' -e 'not ready' "$work/launch-$tag.err" && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.2
  done
  local t
  t=$(sed -n 's/.*processes ready in \([0-9.]*\) s.*/\1/p' "$work/launch-$tag.err")
  kill -TERM "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  netns_down
  [[ -n "$t" ]] || { echo "$mode: $(grep -v warning "$work/launch-$tag.err" | tail -3)" >&2; }
  echo "${t:-failed}"
}

for mode in "${modes[@]}"; do
  values=()
  for r in $(seq 1 "$runs"); do
    v=$(run_once "$mode" | tail -1)
    echo "$mode run $r: $v s"
    values+=("$v")
  done
  printf '%s\n' "${values[@]}" | grep -E '^[0-9.]+$' | sort -n | awk -v m="$mode" '{a[NR]=$1} END {if (NR) printf "%s: median %.2f s of %d runs (min %.2f, max %.2f)\n", m, a[int((NR+1)/2)], NR, a[1], a[NR]; else print m ": no successful run"}'
done
