#!/bin/bash
# The transcript of docs/security.md ("A secure run"): `hector security init`, the four services on
# secure-localhost.xml each with its own role identity (domain 69, namespace demo-sec), the PATM run
# by an operator, what an observer and a participant without an identity get.
# Usage: docs/examples/secure_transcript.sh [BUILD_DIR]   (from the repository root)
set -u
B=${1:-build}/bin
export HECTOR_DOMAIN_ID=69 HECTOR_NAMESPACE=demo-sec
T=$(mktemp -d /tmp/hector-secure-XXXXXX)
pids=()
trap 'kill -TERM "${pids[@]}" 2>/dev/null; wait 2>/dev/null' EXIT
SECURE=deploy/profiles/secure-localhost.xml
run() { echo "\$ $*"; "$@"; echo "[exit $?]"; }
run "$B/hector" security init "$T/sec" --domain-id 69
for r in trim engine emissions orchestrator; do
  extra=(); [ "$r" = orchestrator ] && extra=(--state-dir "$T/state")
  echo "\$ $B/hector-$r --profile $SECURE --identity $T/sec/$r ${extra[*]} &"
  HECTOR_PROFILE=$SECURE HECTOR_IDENTITY=$T/sec/$r "$B/hector-$r" "${extra[@]}" 2>"$T/$r.log" & pids+=($!)
done
echo "\$ export HECTOR_PROFILE=$SECURE HECTOR_IDENTITY=$T/sec/operator"
export HECTOR_PROFILE=$SECURE HECTOR_IDENTITY=$T/sec/operator
run "$B/hector" node list
run "$B/hector" run data/missions/patm.textproto --services existing --quiet --json "$T/patm.json"
python3 -c "import json; print('fuel_burn_kg', repr(json.load(open('$T/patm.json'))['fuel_burn_kg']))"
echo "\$ export HECTOR_IDENTITY=$T/sec/observer"
export HECTOR_IDENTITY=$T/sec/observer
run "$B/hector" status
JOB=$("$B/hector" status --json | python3 -c "import json,sys; print(json.load(sys.stdin)['jobs'][0]['job'])")
run "$B/hector" cancel "$JOB"
echo "\$ unset HECTOR_PROFILE HECTOR_IDENTITY   # the plain localhost profile, no identity"
unset HECTOR_PROFILE HECTOR_IDENTITY
run "$B/hector" topic list --timeout 3
run "$B/hector" submit data/missions/patm.textproto
