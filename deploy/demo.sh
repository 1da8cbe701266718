#!/usr/bin/env bash
# `make demo`: the PATM reference mission through the real services. `hector run --services
# private` starts hector-trim, hector-engine, hector-emissions and hector-orchestrator with the
# localhost profile in a fresh namespace, submits the mission, prints the summary (the paper's
# tables 2 and 3) and stops the services. Result files go to a temporary directory.
set -euo pipefail
build_dir="${1:-build}"
bin="$(cd "$build_dir/bin" && pwd)"
root="$(cd "$(dirname "$0")/.." && pwd)"
domain="${HECTOR_DOMAIN_ID:-42}"
out="$(mktemp -d /tmp/hector-demo-XXXXXX)"

echo "== hector run data/missions/patm.textproto --services private (domain $domain)"
"$bin/hector" run "$root/data/missions/patm.textproto" --services private --domain-id "$domain" \
  --json "$out/patm.json" --csv "$out/patm.csv"
echo "== result document: $out/patm.json, per-segment table: $out/patm.csv"
