#!/usr/bin/env python3
"""How sharp glint's tolerance is, per scene: the largest τ any pixel was given against the
largest error observed, from `glint check --json` reports (one per driver).

Issue 14's goal: on every catalogue scene τ ≤ max(20 × observed, 2e-5). A scene over it is
listed with its ratio; --fail makes that an exit status of 1.

    glint check scenes --json llvmpipe.json; glint check scenes --backend osmesa-softpipe --json softpipe.json
    tools/tau_ratio.py llvmpipe.json softpipe.json
"""
import argparse
import json
import sys

FACTOR, FLOOR = 20.0, 2e-5


def rows(path):
    with open(path) as f:
        report = json.load(f)
    for s in report["scenes"]:
        r = s.get("result")
        if not r or r.get("verdict") != "PASS":
            continue
        yield s["scene"], s["backend"], s["framebuffer"], float(r["tolerance"]), float(r["max_error"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reports", nargs="+")
    ap.add_argument("--all", action="store_true", help="list every scene, not only those over the goal")
    ap.add_argument("--fail", action="store_true", help="exit 1 when a scene is over the goal")
    a = ap.parse_args()
    over = 0
    for path in a.reports:
        total = worst = 0
        worstName = ""
        listed = []
        for scene, backend, fb, tau, err in rows(path):
            total += 1
            ratio = tau / err if err > 0 else float("inf")
            bad = tau > max(FACTOR * err, FLOOR)
            if bad:
                over += 1
            if bad and ratio > worst:
                worst, worstName = ratio, scene
            if bad or a.all:
                listed.append((ratio, scene, backend, fb, tau, err, bad))
        for ratio, scene, backend, fb, tau, err, bad in sorted(listed, reverse=True):
            print(f"{'OVER' if bad else 'ok  '} {backend:16} {fb:6} {scene:48} tau {tau:.3g} observed {err:.3g} ratio {ratio:.3g}")
        n = sum(1 for r in listed if r[6])
        print(f"{path}: {n} of {total} passing scenes over tau <= max({FACTOR:g} x observed, {FLOOR:g})"
              + (f"; worst {worstName} at {worst:.3g}x" if n else ""))
    return 1 if a.fail and over else 0


if __name__ == "__main__":
    sys.exit(main())
