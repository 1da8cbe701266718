#!/usr/bin/env bash
# `make demo`. Until the orchestrator issue lands there is no mission result to show: this starts
# the four services with the localhost profile in a private namespace, lists them with
# `hector node list`, stops them with SIGTERM and says plainly what is not built yet.
set -euo pipefail
build_dir="${1:-build}"
bin="$(cd "$build_dir/bin" && pwd)"
domain="${HECTOR_DOMAIN_ID:-42}"
ns="demo-$$"
logdir="$(mktemp -d /tmp/hector-demo-XXXXXX)"
pids=()

cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

echo "== hector demo: starting trim, engine, emissions and orchestrator (domain $domain, namespace $ns)"
for role in trim engine emissions orchestrator; do
  "$bin/hector-$role" --domain-id "$domain" --namespace "$ns" 2>"$logdir/$role.log" &
  pids+=($!)
done

echo "== hector node list"
for _ in $(seq 1 10); do
  out="$("$bin/hector" node list --domain-id "$domain" --namespace "$ns" --timeout 2 2>/dev/null)"
  if [[ $(grep -c ' ready ' <<<"$out") -ge 4 ]]; then break; fi
done
echo "$out"
if [[ $(grep -c ' ready ' <<<"$out") -lt 4 ]]; then
  echo "demo: not every service reported ready; logs in $logdir" >&2
  exit 1
fi

echo "== stopping the services (SIGTERM)"
status=0
for i in "${!pids[@]}"; do kill -TERM "${pids[$i]}"; done
for i in "${!pids[@]}"; do
  if wait "${pids[$i]}"; then :; else status=1; echo "demo: a service exited with an error; logs in $logdir" >&2; fi
done
pids=()
[[ $status -eq 0 ]] && echo "all four services stopped cleanly (exit 0)"

cat <<'TXT'

== not built yet
The PATM reference mission cannot run yet: the engine (issue 6) and emissions (issue 7: the
equilibrium solver exists, the NOx kinetics and reactor chain do not) models and the
orchestrator's mission loop (issue 8) are not implemented. hector-trim serves real Bo 105 trims
(try: build/bin/hector trim --aircraft data/aircraft/bo105.textproto --speed-kt 0,60,100
--in-process); hector-engine, hector-emissions and hector-orchestrator answer computation
requests with kUnavailable. No mission summary is printed because none was computed.
TXT
exit $status
