#!/usr/bin/env bash
# ctest clean-up fixture: kill the process groups of every child a test recorded (even when
# ctest killed the test on timeout), then remove shared-memory files left by killed processes.
# A file holds "child-pid test-pid": the children of a test still running (a test outside the
# fixture, running beside this clean-up) are that test's to stop, and are left alone.
dir="${1:?pid directory}"
if [[ -d "$dir" ]]; then
  for f in "$dir"/*; do
    [[ -f "$f" ]] || continue
    pid=$(basename "$f")
    read -r _ owner < "$f" || true
    if [[ -n "${owner:-}" && "$owner" != "$pid" ]] && kill -0 "$owner" 2>/dev/null; then
      continue
    fi
    kill -KILL -- "-$pid" 2>/dev/null || true
    kill -KILL "$pid" 2>/dev/null || true
    rm -f "$f"
  done
fi
"$(dirname "$0")/clean_shm.sh"
exit 0
