#!/usr/bin/env bash
# `make lint`: clang-format and clang-tidy (bugprone-*, performance-*) on the C++ files changed
# against origin/main (or HEAD~1). Not part of `make test`: too slow for CI on 2 cores.
set -uo pipefail
cd "$(dirname "$0")/.."
base="$(git merge-base HEAD origin/main 2>/dev/null || git rev-parse HEAD~1 2>/dev/null || true)"
if [[ -n "$base" ]]; then
  files=$(git diff --name-only --diff-filter=ACM "$base" -- '*.cpp' '*.hpp' '*.h' | grep -v '^tests/data/' || true)
else
  files=$(git ls-files '*.cpp' '*.hpp' | grep -v '^tests/data/')
fi
files="$files $(git ls-files --others --exclude-standard -- '*.cpp' '*.hpp')"
[[ -z "${files// /}" ]] && { echo "lint: no changed C++ files"; exit 0; }
status=0
clang-format --dry-run --Werror $files || status=1
if [[ -f build/compile_commands.json ]]; then
  for f in $files; do
    [[ $f == *.cpp ]] || continue
    clang-tidy -p build --quiet --checks='-*,bugprone-*,performance-*,-bugprone-easily-swappable-parameters' "$f" || status=1
  done
else
  echo "lint: build/compile_commands.json missing (run make build) — clang-tidy skipped" >&2
fi
exit $status
