#!/bin/bash
# docs/benchmarks.md "DDS Security": the four services on localhost.xml (plain) or
# secure-localhost.xml with their role identities (secure), domain 69; five fresh `hector node list`
# (discovery to ready) and three PATM runs through them as operator (wall time, and the job's
# started→finished from `hector status`).
# Usage: docs/examples/secure_bench.sh plain|secure [BUILD_DIR]   (from the repository root)
set -u
mode=$1; B=$(realpath "${2:-build}")/bin; PR=$PWD/deploy/profiles; S=/tmp/secbench-sec; D=69; NS=bench-$mode
[ -d $S ] || $B/hector security init $S --domain-id $D >/dev/null
if [ $mode = secure ]; then prof="--profile $PR/secure-localhost.xml"; id() { echo "--identity $S/$1"; }; else prof=""; id() { echo ""; }; fi
W=/tmp/secbench-$mode; rm -rf $W; mkdir -p $W; pids=()
for r in trim engine emissions orchestrator; do
  extra=""; [ $r = orchestrator ] && extra="--state-dir $W/state"
  $B/hector-$r --domain-id $D --namespace $NS $prof $(id $r) $extra 2>$W/$r.log & pids+=($!)
done
sleep 4
for i in 1 2 3 4 5; do
  /usr/bin/time -f "%e" -o $W/nl.$i $B/hector node list --domain-id $D --namespace $NS $prof $(id operator) --timeout 10 --json > $W/nl.$i.json 2>/dev/null
  echo "node-list $i $(cat $W/nl.$i) s, ready: $(grep -c '"state": "ready"' $W/nl.$i.json)"
done
for i in 1 2 3; do
  /usr/bin/time -f "%e" -o $W/run.$i $B/hector run $PWD/data/missions/patm.textproto --services existing --quiet --json $W/patm.$i.json --domain-id $D --namespace $NS $prof $(id operator) 2>$W/run.$i.err
  echo "patm $i $(cat $W/run.$i) s fuel $(python3 -c "import json;print(repr(json.load(open('$W/patm.$i.json'))['fuel_burn_kg']))")"
done
$B/hector status --json --domain-id $D --namespace $NS $prof $(id operator) 2>/dev/null | python3 -c "
import json,sys
for j in json.load(sys.stdin)['jobs']: import datetime as d; f=lambda s: d.datetime.fromisoformat(s.replace('Z','+00:00')); print('job', j['job'], 'run', (f(j['finished_at'])-f(j['started_at'])).total_seconds(), 's')
" 2>&1 | tail -3
kill -TERM "${pids[@]}"; wait
