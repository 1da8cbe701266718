#!/usr/bin/env bash
# hector launch on this machine (issue 16 item 1), the paths the multi-host test does not take:
#  1. a process that cannot start (a bad flag) fails the launch at once, naming it, its exit
#     status and its log, and nothing is left running;
#  2. the restart policy's maximum: max_restarts 1 restarts a SIGKILLed trim once, and after the
#     second kill says it will not restart it again; the rest keeps running;
#  3. replicas with given instance names all report ready; SIGINT stops everything, exit 1
#     because a process had failed (not a clean stop of every process).
# usage: launch_local_test.sh BIN_DIR [DOMAIN]
set -uo pipefail
bin="${1:?bin dir}"
domain="${2:-27}"
ns="launch-local-$$"
work="$(mktemp -d /tmp/hector-launch-local-XXXXXX)"
fail() { echo "FAIL: $*" >&2; exit 1; }
cleanup() {
  [[ -n "${pid:-}" ]] && kill -KILL "$pid" 2>/dev/null
  pkill -KILL -f -- "--namespace ${ns}" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
doc() {  # name, trim process fields
  cat > "$work/$1.textproto" <<DOC
# proto-message: hector.doc.Launch
header { kind: "launch" name: "$1" version: 1 provenance { source: "assumed" } }
domain_id: $domain
namespace: "$ns"
restart { mode: "on-failure" max_restarts: 1 backoff_initial_s: 0.2 }
ready_timeout_s: 60
hosts { name: "local" processes { role: "trim" $2 } processes { role: "engine" } }
DOC
}
wait_for() {  # pattern, file, seconds
  for _ in $(seq 1 $(( $3 * 5 ))); do grep -q -- "$1" "$2" && return 0; sleep 0.2; done
  return 1
}

# 1. A process that cannot start.
doc bad 'args: ["--no-such-flag"]'
"$bin/hector" launch "$work/bad.textproto" --log-dir "$work/logs-bad" > "$work/bad.out" 2> "$work/bad.err"
rc=$?
[[ $rc -eq 1 ]] || fail "a process that cannot start: launch exit $rc, expected 1: $(cat "$work/bad.err")"
grep -q 'trim-local on local ended while starting (exit 2); its log .*local-trim-local.log' "$work/bad.err" \
  || fail "the failure does not name the process, its exit and its log: $(cat "$work/bad.err")"
grep -q 'no-such-flag' "$work/bad.err" || fail "the log tail is not shown: $(cat "$work/bad.err")"
pgrep -f -- "--namespace ${ns}" >/dev/null && fail "processes left after a failed launch"

# 2. and 3. Two named trim replicas and an engine; kill one replica twice.
doc good 'replicas: 2 instance_names: ["trim-a", "trim-b"]'
"$bin/hector" launch "$work/good.textproto" --log-dir "$work/logs-good" > "$work/good.out" 2> "$work/good.err" &
pid=$!
wait_for 'processes ready' "$work/good.err" 60 || fail "not ready: $(cat "$work/good.err")"
for name in trim-a trim-b engine-local; do
  grep -E -q "^$name +[a-z]+ +local +[^ ]+ +[0-9]+ ready " "$work/good.out" || fail "$name not ready in the table: $(cat "$work/good.out")"
done
victim=$(pgrep -f -- "--instance-name trim-a") || fail "no trim-a process"
kill -KILL "$victim"
wait_for 'trim-a on local ready again' "$work/good.err" 30 || fail "trim-a not restarted: $(cat "$work/good.err")"
victim=$(pgrep -f -- "--instance-name trim-a") || fail "no restarted trim-a process"
kill -KILL "$victim"
wait_for 'trim-a: not restarted again (1 restarts, the policy' "$work/good.err" 30 \
  || fail "the policy's maximum is not applied: $(cat "$work/good.err")"
pgrep -f -- "--instance-name trim-b" >/dev/null || fail "trim-b stopped with trim-a"
kill -INT "$pid"
wait "$pid"; rc=$?; pid=""
[[ $rc -eq 1 ]] || fail "launch exit $rc after a process failed for good, expected 1: $(tail "$work/good.err")"
grep -q 'stopped trim-b on local (exit 0)' "$work/good.err" || fail "trim-b not stopped cleanly: $(cat "$work/good.err")"
pgrep -f -- "--namespace ${ns}" >/dev/null && fail "processes left after launch stopped"
echo PASS
