#!/usr/bin/env python3
"""Submit a sweep (or any missions and sweeps), follow its progress, print its totals as a table.

    PYTHONPATH=build/python python3 docs/examples/sweep_table.py [DOCUMENT ...] [--json FILE]

Every DOCUMENT (default: the PATM sweep, data/studies/patm-sweep.textproto: 3 payloads x 4 ISA
deviations) is submitted to the orchestrators of the namespace at once; the script then follows
each job's progress events (state changes and finished sweep points, on stderr), fetches its
result document (the one `hector results JOB --json` writes) and prints one row per sweep point,
or one row per mission, on stdout. --json also writes the rows with full
precision. The bus comes from HECTOR_DOMAIN_ID, HECTOR_NAMESPACE and HECTOR_PROFILE (as for the
`hector` command). Exit 0 when every job succeeded. Walk-through: docs/scripting.md.
"""
import argparse
import json
import os
import pathlib
import sys
import time

import hector

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_DOCUMENTS = [ROOT / "data" / "studies" / "patm-sweep.textproto"]
TOTALS = ["iterations", "fuel_burn_kg", "takeoff_fuel_kg", "time_s", "range_km", "co2_kg"]


def follow(job):
    """Prints the job's state changes, fuel iterations and finished points; returns its last event."""
    last = None
    shown = None
    for event in job.progress():
        last = event
        if event["event"] == "point":
            p = event["point"]
            print(f"{job.id} point {p['index']} {p['label']}: {p['status']}, "
                  f"{p['fuel_burn_kg']:.3f} kg", file=sys.stderr)
            continue
        key = (event["state"], event["stage"], event["iteration"])
        if key != shown:
            shown = key
            stage = "" if event["stage"] == event["state"] else f" {event['stage']}"
            iteration = f" iteration {event['iteration']}" if event["iteration"] else ""
            print(f"{job.id} {event['state']}{stage}{iteration}: {event['message']}", file=sys.stderr)
    return last


def rows_of(status, result):
    """One row per mission, or per point of a sweep (its `points`, each with the mission totals)."""
    if status["kind"] not in ("mission", "sweep"):
        raise SystemExit(f"{status['job']}: a {status['kind']} job has no mission totals to tabulate")
    points = result["points"] if status["kind"] == "sweep" else [result]
    rows = []
    for p in points:
        row = {"job": status["job"], "name": p.get("label") or p.get("mission") or status["name"],
               "status": p["status"]}
        row.update({k: p[k] for k in TOTALS})
        row.update({f"nox_{data_set}_kg": kg for data_set, kg in sorted(p["nox_kg"].items())})
        rows.append(row)
    return rows


def print_table(rows):
    if not rows:
        return
    columns = list(rows[0].keys())
    cells = [[c] for c in columns]
    for row in rows:
        for i, c in enumerate(columns):
            v = row.get(c, "")
            cells[i].append(f"{v:.3f}" if isinstance(v, float) else str(v))
    widths = [max(len(x) for x in col) for col in cells]
    for r in range(len(rows) + 1):
        print("  ".join(cells[i][r].rjust(widths[i]) if i > 1 else cells[i][r].ljust(widths[i])
                        for i in range(len(columns))).rstrip())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("documents", nargs="*", default=[str(p) for p in DEFAULT_DOCUMENTS],
                        help="mission or sweep documents (default: the PATM sweep)")
    parser.add_argument("--json", help="write the rows, full precision, to this file")
    args = parser.parse_args()

    client = hector.Client(domain_id=int(os.environ.get("HECTOR_DOMAIN_ID", "42")),
                           namespace=os.environ.get("HECTOR_NAMESPACE", "default"),
                           profile=os.environ.get("HECTOR_PROFILE", ""))
    started = time.monotonic()
    jobs = [client.submit(d) for d in args.documents]  # all queued before the first one ends
    for job, document in zip(jobs, args.documents):
        print(f"submitted {document} as {job.id}", file=sys.stderr)

    rows, failed = [], []
    for job in jobs:
        follow(job)
        status = job.status()
        if status["state"] != "succeeded":
            failed.append(f"{job.id} {status['state']}: {status['message']}")
        if status["has_result"]:
            rows.extend(rows_of(status, job.result()))

    print_table(rows)
    print(f"{len(jobs)} job(s), {len(rows)} row(s) in {time.monotonic() - started:.1f} s")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")
    for f in failed:
        print(f"not succeeded: {f}", file=sys.stderr)
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main())
