#!/usr/bin/env bash
# Regenerates the mission results shown in the docs: for PATM and LEM, the result document
# (JSON), the time history (CSV), the summary (the paper's tables 2 and 3) and the time-history
# plots (the paper's figures 12-17 style: power & fuel flow, power & NOx rate, CO2 rate, TET & SFC
# versus time, P3 and T3 versus NOx rate in the climb). Everything is written by hector's one
# result writer (orchestrator/report) through `hector run`; plots need gnuplot (gnuplot-nox,
# installed by deploy/install-deps.sh).
#
# usage: docs/tools/mission_plots.sh [BUILD_DIR] [OUT_DIR] [RUN_FLAGS...]
#   BUILD_DIR  default build          (hector is BUILD_DIR/bin/hector)
#   OUT_DIR    default docs/results   (OUT_DIR/<mission>/{result.json,segments.csv,summary.txt,plots/})
#   RUN_FLAGS  default --in-process   (e.g. --services private --schedule parallel)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
out=${2:-$root/docs/results}
shift $(( $# > 2 ? 2 : $# )) || true
flags=("$@")
[[ ${#flags[@]} -eq 0 ]] && flags=(--in-process)
hector=$build/bin/hector
[[ -x $hector ]] || { echo "mission_plots: $hector not built" >&2; exit 2; }
command -v gnuplot >/dev/null || { echo "mission_plots: gnuplot missing (apt-get install gnuplot-nox)" >&2; exit 2; }
for mission in patm lem; do
  dir=$out/$mission
  mkdir -p "$dir/plots"
  echo "mission_plots: $mission ${flags[*]}" >&2
  "$hector" run "$root/data/missions/$mission.textproto" "${flags[@]}" \
    --json "$dir/result.json" --csv "$dir/segments.csv" --plots "$dir/plots" > "$dir/summary.txt"
done
echo "mission_plots: written under $out" >&2
