#!/usr/bin/env python3
"""How sharp glint's tolerance is, per scene: the largest τ any pixel was given against the
largest error observed, from `glint check --json` reports (one per driver).

Issue 14's goal: on every catalogue scene τ ≤ max(20 × observed, 2e-5). A scene over it is
listed with its ratio; --fail makes that an exit status of 1.

    glint check scenes --json llvmpipe.json; glint check scenes --backend osmesa-softpipe --json softpipe.json
    tools/tau_ratio.py llvmpipe.json softpipe.json

With --glint GLINT the script runs the check itself (`GLINT check SCENES --backend B --json …`,
which must exit 0: a failing catalogue is no measure of sharpness). --known FILE names the scenes
still over the goal, one `backend scene` per line (# starts a comment): with --fail, a scene over
the goal that FILE does not name fails the run, and so does one FILE names that is no longer over
(a stale entry, as an XPASS is), so that the list can only shrink.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

FACTOR, FLOOR = 20.0, 2e-5


def rows(path):
    with open(path) as f:
        report = json.load(f)
    for s in report["scenes"]:
        r = s.get("result")
        if not r or r.get("verdict") != "PASS":
            continue
        yield s["scene"], s["backend"], s["framebuffer"], float(r["tolerance"]), float(r["max_error"])


def known_entries(path):
    known = set()
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.split("#", 1)[0].split()
            if not line:
                continue
            if len(line) != 2:
                sys.exit(f"{path}:{n}: expected `backend scene`")
            known.add((line[0], line[1]))
    return known


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reports", nargs="*", help="glint check --json files (or, with --glint, scene paths)")
    ap.add_argument("--all", action="store_true", help="list every scene, not only those over the goal")
    ap.add_argument("--fail", action="store_true", help="exit 1 when a scene is over the goal")
    ap.add_argument("--glint", help="run GLINT check on the given scenes first (default: scenes/)")
    ap.add_argument("--backend", default="osmesa", help="with --glint: the backend")
    ap.add_argument("--known", help="the scenes known to be over the goal (see above)")
    a = ap.parse_args()
    known = known_entries(a.known) if a.known else None
    tmp = None
    if a.glint:
        tmp = tempfile.NamedTemporaryFile(suffix=".json", delete=False)
        tmp.close()
        cmd = [a.glint, "check", *(a.reports or ["scenes"]), "--backend", a.backend, "--json", tmp.name]
        run = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if run.returncode != 0:
            print(run.stdout)
            print(f"{' '.join(cmd)}: exit {run.returncode}")
            os.unlink(tmp.name)
            return run.returncode if run.returncode in (1, 2, 3) else 2
        a.reports = [tmp.name]
    over = 0
    problems = []
    try:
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
                if known is not None and fb == "float":
                    if bad and (backend, scene) not in known:
                        problems.append(f"{backend} {scene}: tau {tau:.3g} over max({FACTOR:g} x observed {err:.3g}, "
                                        f"{FLOOR:g}) and not in {a.known}")
                    if not bad and (backend, scene) in known:
                        problems.append(f"{backend} {scene}: in {a.known} but now within the goal "
                                        f"(tau {tau:.3g}, observed {err:.3g}): remove the entry")
            for ratio, scene, backend, fb, tau, err, bad in sorted(listed, reverse=True):
                print(f"{'OVER' if bad else 'ok  '} {backend:16} {fb:6} {scene:48} tau {tau:.3g} observed {err:.3g} ratio {ratio:.3g}")
            n = sum(1 for r in listed if r[6])
            print(f"{path if not tmp else a.backend}: {n} of {total} passing scenes over tau <= max({FACTOR:g} x observed, {FLOOR:g})"
                  + (f"; worst {worstName} at {worst:.3g}x" if n else ""))
    finally:
        if tmp:
            os.unlink(tmp.name)
    for p in problems:
        print("FAIL " + p)
    if known is not None:
        return 1 if a.fail and problems else 0
    return 1 if a.fail and over else 0


if __name__ == "__main__":
    sys.exit(main())
