#!/usr/bin/env python3
"""Writes docs/trim_vs_speed.svg (Bo 105 trim versus airspeed: model, flight test, Helisim) and
prints the markdown comparison table of docs/models/trim.md. Standard library only.

Inputs: the methodology's data file (flight test and Helisim, airspeed in km/h) and the JSON of
`hector trim --json --in-process`: the full model (skewed inflow) and, optionally, the same with
`--inflow uniform` (shown dashed on the lateral-cyclic panel: no low-speed hump).

usage:
  hector trim --aircraft data/aircraft/bo105.textproto --speed-kt 0,5,...,110 --json --in-process > full.json
  hector trim ... --inflow uniform --json --in-process > uniform.json
  trim_vs_speed_svg.py tests/validation/bo105_trim/trim_vs_speed.csv full.json [uniform.json] \
      docs/trim_vs_speed.svg > table.md
"""
import csv
import json
import sys

KMH_PER_KT = 1.852
W, H = 440, 250  # one panel
ML, MR, MT, MB = 58, 14, 30, 36
COLS = 2

# (panel title, CSV quantity, model JSON key, y range)
PANELS = [
    ("Total shaft power, kW", "power_kW", "total_power_kW", (150, 450)),
    ("Collective θ0, deg", "collective_theta0_deg", "theta0_deg", (9, 16)),
    ("Longitudinal cyclic θ1s, deg", "longitudinal_cyclic_theta1s_deg", "theta1s_deg", (-4, 2)),
    ("Lateral cyclic θ1c, deg", "lateral_cyclic_theta1c_deg", "theta1c_deg", (-1, 4)),
    ("Tail-rotor collective θ0T, deg", "tail_rotor_collective_deg", "theta0_tail_deg", (0, 14)),
]
STYLE = {
    "model": 'stroke="#c0392b" stroke-width="2" fill="none"',
    "uniform": 'stroke="#c0392b" stroke-width="1.5" stroke-dasharray="6,4" fill="none"',
    "mr": 'stroke="#e67e22" stroke-width="1.5" fill="none"',
    "helisim": 'stroke="#2471a3" stroke-width="1.5" stroke-dasharray="2,3" fill="none"',
}


def read_csv(path):
    series = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            kt = float(r["airspeed_km_per_h"]) / KMH_PER_KT
            series.setdefault((r["source"], r["quantity"]), []).append((kt, float(r["value"])))
    for v in series.values():
        v.sort()
    return series


def read_json(path):
    with open(path) as f:
        points = json.load(f)["points"]
    return [p for p in points if p.get("converged")]


def interp(pts, x):
    """Linear interpolation inside the data only (None outside)."""
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if x0 <= x <= x1:
            return y0 if x1 == x0 else y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    return None


def panel(out, k, title, ft, hs, model, uniform, mr, yr, x_max):
    ox, oy = (k % COLS) * W, (k // COLS) * H
    pw, ph = W - ML - MR, H - MT - MB
    sx = lambda v: ox + ML + pw * v / x_max
    sy = lambda v: oy + MT + ph * (1 - (v - yr[0]) / (yr[1] - yr[0]))
    out.append(f'<text x="{ox + ML}" y="{oy + 20}" font-size="13" font-weight="bold">{title}</text>')
    out.append(f'<rect x="{ox + ML}" y="{oy + MT}" width="{pw}" height="{ph}" fill="none" '
               'stroke="#888"/>')
    step = (yr[1] - yr[0]) / 5
    for i in range(6):
        v = yr[0] + i * step
        out.append(f'<line x1="{ox + ML}" x2="{ox + ML + pw}" y1="{sy(v):.1f}" y2="{sy(v):.1f}" '
                   'stroke="#eee"/>')
        out.append(f'<text x="{ox + ML - 6}" y="{sy(v) + 4:.1f}" font-size="10" '
                   f'text-anchor="end">{v:g}</text>')
    for v in range(0, int(x_max) + 1, 20):
        out.append(f'<text x="{sx(v):.1f}" y="{oy + MT + ph + 14}" font-size="10" '
                   f'text-anchor="middle">{v}</text>')
    out.append(f'<text x="{ox + ML + pw / 2}" y="{oy + H - 6}" font-size="10" '
               'text-anchor="middle">true airspeed, kt</text>')

    def line(pts, style):
        pts = [(x, y) for x, y in pts if x <= x_max]
        if len(pts) > 1:
            d = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in pts)
            out.append(f'<polyline points="{d}" {STYLE[style]}/>')

    line(hs, "helisim")
    if mr:
        line(mr, "mr")
    if uniform:
        line(uniform, "uniform")
    line(model, "model")
    for x, y in ft:
        if x <= x_max:
            out.append(f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="3.2" fill="#222"/>')


def main(argv):
    if len(argv) not in (4, 5):
        sys.exit(__doc__)
    data = read_csv(argv[1])
    full = read_json(argv[2])
    uni = read_json(argv[3]) if len(argv) == 5 else []
    svg_path = argv[-1]
    x_max = 110.0
    out = []
    rows = (len(PANELS) + 1 + COLS - 1) // COLS
    width, height = COLS * W, rows * H
    out.append(f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
               f'viewBox="0 0 {width} {height}" font-family="sans-serif">')
    out.append(f'<rect width="{width}" height="{height}" fill="white"/>')
    for k, (title, q, key, yr) in enumerate(PANELS):
        model = [(p["airspeed_kt"], p[key]) for p in full]
        uniform = [(p["airspeed_kt"], p[key]) for p in uni] if q.startswith("lateral") else None
        mr = ([(p["airspeed_kt"], p["main_rotor_power_kW"]) for p in full]
              if key == "total_power_kW" else None)
        panel(out, k, title, data.get(("flight_test", q), []), data.get(("helisim", q), []),
              model, uniform, mr, yr, x_max)
    # Legend in the free panel.
    k = len(PANELS)
    ox, oy = (k % COLS) * W + ML, (k // COLS) * H + MT
    legend = [("model (full: skewed inflow, Δf calibrated)", "model"),
              ("model, uniform inflow (θ1c panel)", "uniform"),
              ("model main-rotor power (power panel)", "mr"),
              ("Helisim (Padfield; power = main rotor)", "helisim")]
    for i, (label, style) in enumerate(legend):
        y = oy + 20 + 24 * i
        out.append(f'<line x1="{ox}" x2="{ox + 40}" y1="{y}" y2="{y}" {STYLE[style]}/>')
        out.append(f'<text x="{ox + 50}" y="{y + 4}" font-size="12">{label}</text>')
    y = oy + 20 + 24 * len(legend)
    out.append(f'<circle cx="{ox + 20}" cy="{y}" r="3.2" fill="#222"/>')
    out.append(f'<text x="{ox + 50}" y="{y + 4}" font-size="12">flight test (Bo 105, ~2200 kg, '
               'sea level)</text>')
    out.append(f'<text x="{ox}" y="{y + 34}" font-size="11" fill="#555">hector trim --json '
               '--in-process; data: methodology §2.3</text>')
    out.append("</svg>")
    with open(svg_path, "w") as f:
        f.write("\n".join(out) + "\n")

    # Markdown table: model at each requested speed; flight test and Helisim interpolated
    # linearly between their own points (blank outside them).
    def fmt(v, nd):
        return "" if v is None else f"{v:.{nd}f}"

    print("| V kt | P total kW model | P flight test | P Helisim (MR) | P MR model | "
          "θ0 model | θ0 FT | θ0 Helisim | θ1s model | θ1s FT | θ1s Helisim | "
          "θ1c model | θ1c FT | θ1c Helisim | θ0T model | θ0T FT | θ0T Helisim |")
    print("|" + "---|" * 17)
    for p in full:
        v = p["airspeed_kt"]
        if v > 105.0 + 1e-9:
            continue
        cells = [f"{v:g}"]
        cells += [fmt(p["total_power_kW"], 1),
                  fmt(interp(data.get(("flight_test", "power_kW"), []), v), 1),
                  fmt(interp(data.get(("helisim", "power_kW"), []), v), 1),
                  fmt(p["main_rotor_power_kW"], 1)]
        for q, key in [("collective_theta0_deg", "theta0_deg"),
                       ("longitudinal_cyclic_theta1s_deg", "theta1s_deg"),
                       ("lateral_cyclic_theta1c_deg", "theta1c_deg"),
                       ("tail_rotor_collective_deg", "theta0_tail_deg")]:
            cells += [fmt(p[key], 2), fmt(interp(data.get(("flight_test", q), []), v), 2),
                      fmt(interp(data.get(("helisim", q), []), v), 2)]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv)
