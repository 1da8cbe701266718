#!/usr/bin/env python3
"""Writes docs/engine_part_power.svg: fuel flow and SFC versus shaft power of the 250-C20B model
(417 -> 40 hp, SLS ISA) from the JSON of
`hector engine --engine data/engines/allison-250-c20b.textproto --power-hp LIST --json --in-process`,
with the methodology §3.2 SFC/SFC_DP band drawn at 70, 50, 30 and 10 % power. Standard library only.

usage: engine_part_power_svg.py points.json docs/engine_part_power.svg
"""
import json
import sys

W, H = 900, 330
ML, MR, MT, MB = 80, 30, 40, 50
BAND = [(0.7, 1.07, 1.17), (0.5, 1.19, 1.44), (0.3, 1.48, 2.01), (0.1, 2.5, 3.6)]


def axes(out, y0, title, p_max, y_max, y_step, y_label, fmt):
    pw, ph = W - ML - MR, H - MT - MB
    x = lambda p: ML + pw * p / p_max
    y = lambda v: y0 + MT + ph * (1 - v / y_max)
    out.append(f'<text x="{W/2}" y="{y0 + 22}" text-anchor="middle" font-size="15">{title}</text>')
    out.append(f'<rect x="{ML}" y="{y0 + MT}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>')
    p = 0
    while p <= p_max + 1e-9:
        out.append(f'<line x1="{x(p):.1f}" y1="{y0+MT+ph}" x2="{x(p):.1f}" y2="{y0+MT+ph+5}" stroke="#444"/>'
                   f'<text x="{x(p):.1f}" y="{y0+MT+ph+18}" text-anchor="middle" font-size="11">{p:.0f}</text>')
        p += 50
    out.append(f'<text x="{ML + pw/2}" y="{y0+MT+ph+38}" text-anchor="middle" font-size="12">shaft power, hp</text>')
    v = 0.0
    while v <= y_max + 1e-12:
        out.append(f'<line x1="{ML-5}" y1="{y(v):.1f}" x2="{ML}" y2="{y(v):.1f}" stroke="#444"/>'
                   f'<text x="{ML-8}" y="{y(v)+4:.1f}" text-anchor="end" font-size="11">{fmt.format(v)}</text>')
        v += y_step
    out.append(f'<text x="18" y="{y0+MT+ph/2}" text-anchor="middle" font-size="12" '
               f'transform="rotate(-90 18 {y0+MT+ph/2})">{y_label}</text>')
    return x, y


def main():
    pts = json.load(open(sys.argv[1]))["points"]
    pts = [p for p in pts if p["converged"]]
    p_dp = max(p["shaft_power_hp"] for p in pts)
    sfc_dp = [p for p in pts if p["shaft_power_hp"] == p_dp][0]["sfc_ug_per_J"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{2*H}" font-family="sans-serif">',
           f'<rect width="{W}" height="{2*H}" fill="white"/>']
    x, y = axes(out, 0, "250-C20B model, SLS ISA: fuel flow vs shaft power", 450, 0.04, 0.005,
                "fuel flow, kg/s", "{:.3f}")
    line = " ".join(f'{x(p["shaft_power_hp"]):.1f},{y(p["fuel_flow_kg_per_s"]):.1f}' for p in pts)
    out.append(f'<polyline points="{line}" fill="none" stroke="#1f5fa8" stroke-width="2"/>')
    for p in pts:
        out.append(f'<circle cx="{x(p["shaft_power_hp"]):.1f}" cy="{y(p["fuel_flow_kg_per_s"]):.1f}" r="3" fill="#1f5fa8"/>')
    x, y = axes(out, H, "SFC vs shaft power (grey bars: methodology band of SFC/SFC_DP)", 450, 450, 50,
                "SFC, ug/J", "{:.0f}")
    for frac, lo, hi in BAND:
        px = x(frac * p_dp)
        out.append(f'<line x1="{px:.1f}" y1="{y(lo*sfc_dp):.1f}" x2="{px:.1f}" y2="{y(hi*sfc_dp):.1f}" '
                   f'stroke="#999" stroke-width="8" opacity="0.6"/>')
    line = " ".join(f'{x(p["shaft_power_hp"]):.1f},{y(p["sfc_ug_per_J"]):.1f}' for p in pts)
    out.append(f'<polyline points="{line}" fill="none" stroke="#b5401f" stroke-width="2"/>')
    for p in pts:
        out.append(f'<circle cx="{x(p["shaft_power_hp"]):.1f}" cy="{y(p["sfc_ug_per_J"]):.1f}" r="3" fill="#b5401f"/>')
    out.append("</svg>")
    with open(sys.argv[2], "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
