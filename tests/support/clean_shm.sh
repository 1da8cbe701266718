#!/usr/bin/env bash
# Removes Fast DDS shared-memory files left by killed processes (fastdds-notes #16); leaves the
# ports of live processes alone.
if command -v fastdds >/dev/null 2>&1; then
  fastdds shm clean >/dev/null 2>&1 || true
fi
exit 0
