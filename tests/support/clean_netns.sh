#!/usr/bin/env bash
# ctest clean-up fixture of the multi-host tests: kills every process left in a test network
# namespace (hmh*, hsec*) and removes the namespaces and bridges, even when ctest killed the test
# on its timeout. Touches nothing else.
for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep -E '^(hmh|hsec)[0-9]' || true); do
  for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null || true; done
  ip netns del "$ns" 2>/dev/null || true
done
for link in $(ip -o link show 2>/dev/null | awk -F': ' '{print $2}' | cut -d@ -f1 | grep -E '^(hbr|hmh)[0-9]' || true); do
  ip link del "$link" 2>/dev/null || true
done
exit 0
