#!/bin/bash
# The transcript of docs/scripting.md ("Jobs survive a kill -9"): services on this machine (loopback,
# domain 94, namespace demo-jobs), a sweep and the PATM submitted from one shell, the sweep watched
# from a second (here: a background process writing watch.out), the orchestrator killed with
# SIGKILL mid-sweep and restarted on the same store, both results collected.
# Usage: docs/examples/restart_transcript.sh [BUILD_DIR]   (from the repository root)
set -u
B=${1:-build}/bin
export HECTOR_DOMAIN_ID=94 HECTOR_NAMESPACE=demo-jobs
T=$(mktemp -d /tmp/hector-transcript-XXXXXX)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null' EXIT
for r in trim engine emissions; do "$B/hector-$r" --log-level error 2>"$T/$r.log" & done
"$B/hector-orchestrator" --state-dir "$T/state" --log-level error 2>"$T/orch1.log" & ORCH=$!
sleep 2
echo '$ hector submit data/studies/patm-sweep.textproto'
SWEEP=$("$B/hector" submit data/studies/patm-sweep.textproto --log-level error); echo "$SWEEP"
echo '$ hector submit data/missions/patm.textproto'
PATM=$("$B/hector" submit data/missions/patm.textproto --log-level error); echo "$PATM"
( "$B/hector" watch "$SWEEP" --log-level error > "$T/watch.out" 2>&1; echo "[second shell: hector watch exited $?]" >> "$T/watch.out" ) &
until grep -qs " point " "$T/watch.out"; do sleep 0.1; done   # the first points are stored
echo '$ hector status'
"$B/hector" status --log-level error
echo '$ kill -9 <hector-orchestrator>        # mid-sweep'
kill -9 "$ORCH"; wait "$ORCH" 2>/dev/null
echo '$ hector-orchestrator --state-dir STATE &   # restarted on the same store'
"$B/hector-orchestrator" --state-dir "$T/state" --log-level info 2>"$T/orch2.log" & ORCH=$!
sleep 1; head -1 "$T/orch2.log"
echo "\$ hector watch $PATM"
"$B/hector" watch "$PATM" --log-level error | tail -1
while ! grep -qs "hector watch exited" "$T/watch.out"; do sleep 0.5; done
echo '--- the second shell: hector watch of the sweep ---'
grep -E "point|queued|succeeded|exited" "$T/watch.out"
echo '$ hector status'
"$B/hector" status --log-level error
echo "\$ hector results $SWEEP --json sweep.json"
"$B/hector" results "$SWEEP" --json "$T/sweep.json" --log-level error
echo "\$ hector results $PATM --json patm.json | head -6"
"$B/hector" results "$PATM" --json "$T/patm.json" --log-level error | head -6
grep -h "recovered" "$T/orch2.log" | sed 's/^.*\] //'
