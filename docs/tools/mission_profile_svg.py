#!/usr/bin/env python3
"""Writes docs/mission_profiles.svg: AGL altitude and airspeed versus time of PATM and LEM
(the paper's figures 10b/11b) from `hector mission show FILE --csv OUT` files. Standard library
only (no matplotlib on the build machines).

usage: mission_profile_svg.py patm.csv lem.csv docs/mission_profiles.svg
"""
import csv
import sys

W, H = 900, 330  # one panel
ML, MR, MT, MB = 70, 70, 40, 45


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    pts = []
    for r in rows:
        pts.append((float(r["t_start_s"]), float(r["t_end_s"]), float(r["altitude_agl_m"]),
                    float(r["airspeed_m_per_s"])))
    return pts


def panel(title, pts, y0):
    t_max = pts[-1][1]
    alt_max = 500.0
    v_max = 70.0
    pw, ph = W - ML - MR, H - MT - MB
    x = lambda t: ML + pw * t / t_max
    ya = lambda a: y0 + MT + ph * (1 - a / alt_max)
    yv = lambda v: y0 + MT + ph * (1 - v / v_max)
    out = [f'<text x="{W/2}" y="{y0 + 22}" text-anchor="middle" font-size="15">{title}</text>',
           f'<rect x="{ML}" y="{y0 + MT}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>']
    step = 200 if t_max < 2500 else 500
    t = 0
    while t <= t_max:
        out.append(f'<line x1="{x(t):.1f}" y1="{y0+MT+ph}" x2="{x(t):.1f}" y2="{y0+MT+ph+5}" stroke="#444"/>'
                   f'<text x="{x(t):.1f}" y="{y0+MT+ph+18}" text-anchor="middle" font-size="11">{t}</text>')
        t += step
    out.append(f'<text x="{ML+pw/2}" y="{y0+H-8}" text-anchor="middle" font-size="12">time [s]</text>')
    for a in range(0, 501, 100):
        out.append(f'<line x1="{ML-5}" y1="{ya(a):.1f}" x2="{ML}" y2="{ya(a):.1f}" stroke="#1f5fbf"/>'
                   f'<text x="{ML-8}" y="{ya(a)+4:.1f}" text-anchor="end" font-size="11" fill="#1f5fbf">{a}</text>'
                   f'<line x1="{ML}" y1="{ya(a):.1f}" x2="{ML+pw}" y2="{ya(a):.1f}" stroke="#ddd"/>')
    for v in range(0, 71, 10):
        out.append(f'<line x1="{ML+pw}" y1="{yv(v):.1f}" x2="{ML+pw+5}" y2="{yv(v):.1f}" stroke="#c0392b"/>'
                   f'<text x="{ML+pw+8}" y="{yv(v)+4:.1f}" font-size="11" fill="#c0392b">{v}</text>')
    out.append(f'<text transform="translate({18},{y0+MT+ph/2}) rotate(-90)" text-anchor="middle" '
               f'font-size="12" fill="#1f5fbf">altitude AGL [m]</text>')
    out.append(f'<text transform="translate({W-16},{y0+MT+ph/2}) rotate(90)" text-anchor="middle" '
               f'font-size="12" fill="#c0392b">true airspeed [m/s]</text>')
    # Altitude: linear between segment midpoints; airspeed: constant per segment (steps).
    alt = " ".join(f"{x((a+b)/2):.1f},{ya(h):.1f}" for a, b, h, _ in pts)
    vel = " ".join(f"{x(a):.1f},{yv(v):.1f} {x(b):.1f},{yv(v):.1f}" for a, b, _, v in pts)
    out.append(f'<polyline points="{alt}" fill="none" stroke="#1f5fbf" stroke-width="1.6"/>')
    out.append(f'<polyline points="{vel}" fill="none" stroke="#c0392b" stroke-width="1.2"/>')
    return out


def main():
    patm, lem, out_path = sys.argv[1:4]
    body = panel("PATM (Hannover): AGL altitude and airspeed, hector mission show, dt = 5 s",
                 read(patm), 0)
    body += panel("LEM (Stockholm): AGL altitude and airspeed, hector mission show, dt = 5 s",
                  read(lem), H)
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{2*H}" '
           f'font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>'] + body + ["</svg>"]
    with open(out_path, "w") as f:
        f.write("\n".join(svg) + "\n")


if __name__ == "__main__":
    main()
