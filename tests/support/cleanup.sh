#!/usr/bin/env bash
# ctest clean-up fixture: kill the process groups of every child a test recorded (even when
# ctest killed the test on timeout), then remove shared-memory files left by killed processes.
dir="${1:?pid directory}"
if [[ -d "$dir" ]]; then
  for f in "$dir"/*; do
    [[ -f "$f" ]] || continue
    pid=$(basename "$f")
    kill -KILL -- "-$pid" 2>/dev/null || true
    kill -KILL "$pid" 2>/dev/null || true
    rm -f "$f"
  done
fi
"$(dirname "$0")/clean_shm.sh"
exit 0
