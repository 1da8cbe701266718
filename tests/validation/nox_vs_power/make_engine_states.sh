#!/usr/bin/env bash
# Writes engine_states.csv beside this script: the combustor inlet states (P3, T3, liner air W3,
# fuel flow) and T4 of the Allison 250-C20B engine model at sea-level ISA static over 40-420 hp,
# from `hector engine --json --in-process`. Usage: make_engine_states.sh [path/to/hector]
# (default build/bin/hector). Re-run whenever the engine model or its calibration changes.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
hector="${1:-$root/build/bin/hector}"
powers="40,60,80,100,125,150,175,200,250,300,350,400,417,420"
json="$("$hector" engine --engine "$root/data/engines/allison-250-c20b.textproto" \
  --power-hp "$powers" --json --in-process)"
python3 - "$here/engine_states.csv" <<PY
import json, sys
d = json.loads('''$json''')
with open(sys.argv[1], "w") as f:
    f.write("power_hp,p3_Pa,t3_K,w3_kg_per_s,fuel_kg_per_s,t4_K\n")
    for p in d["points"]:
        if not p.get("converged", False):
            sys.exit("engine point %s hp did not converge" % p.get("shaft_power_hp"))
        f.write("%.6g,%.9g,%.9g,%.9g,%.9g,%.9g\n" % (p["shaft_power_hp"], p["p3_Pa"], p["t3_K"],
                p["w3_kg_per_s"], p["fuel_flow_kg_per_s"], p["t4_K"]))
print("wrote", sys.argv[1])
PY
