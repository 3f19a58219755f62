#!/usr/bin/python3
"""Fixed surface next to modified surface (issue 21): for each input, the
`whisker_weave` program with `--fixed-surface` and without it, one thread;
hexes, scaled Jacobian min / mean, exit status, seconds, the route that
meshed the part (`weave`: every loop was simple; `paired_elements`: the
layer of paired elements, paired_elements.h), and the independent checker's
verdict: `hexcheck.py MESH --surface INPUT` for the fixed surface (the
boundary must be the input, without --allow-modified-surface),
`--surface SURFACE_OUT` for the modified one. `bound` is the sine of the
input's largest quad corner angle: the scaled Jacobian of a hex on that
corner cannot be higher, whatever the mesh.

usage: fixed_surface_table.py BUILD_DIR HEXCHECK [--timeout S] [--fixed-only] -- INPUT.off ...
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time

PY = "/usr/bin/python3"


def read_off(path):
    tok = [l for l in open(path).read().split("\n") if l.strip() and not l.startswith("#")]
    nv, nf = map(int, tok[1].split()[:2])
    pts = [tuple(map(float, tok[2 + i].split()[:3])) for i in range(nv)]
    quads = [tuple(map(int, tok[2 + nv + i].split()[1:5])) for i in range(nf)]
    return pts, quads


def corner_bound(path):
    pts, quads = read_off(path)
    worst = 0.0
    for q in quads:
        for k in range(4):
            p = pts[q[k]]
            a = [pts[q[(k + 1) % 4]][i] - p[i] for i in range(3)]
            b = [pts[q[(k + 3) % 4]][i] - p[i] for i in range(3)]
            na, nb = math.sqrt(sum(x * x for x in a)), math.sqrt(sum(x * x for x in b))
            if na == 0 or nb == 0:
                continue
            c = max(-1.0, min(1.0, sum(a[i] * b[i] for i in range(3)) / (na * nb)))
            worst = max(worst, math.degrees(math.acos(c)))
    return worst, math.sin(math.radians(worst)) if worst > 90 else 1.0


def run(build, path, fixed, hexcheck, timeout, d):
    stem = os.path.splitext(os.path.basename(path))[0] + ("_fixed" if fixed else "_mod")
    out, rep, surf = os.path.join(d, stem + ".vtk"), os.path.join(d, stem + ".json"), os.path.join(d, stem + ".off")
    cmd = [os.path.join(build, "bin", "whisker_weave"), path, "-o", out, "--report", rep, "--surface-out", surf,
           "--threads", "1", "--quiet"] + (["--fixed-surface"] if fixed else [])
    t = time.time()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        rc, err = p.returncode, p.stderr
    except subprocess.TimeoutExpired:
        return {"exit": "timeout", "seconds": timeout}
    secs = time.time() - t
    r = json.load(open(rep)) if os.path.exists(rep) else {}
    row = {"exit": rc, "seconds": secs, "route": r.get("route", ""),
           "hexes": r.get("mesh", {}).get("hexes"), "sj_min": r.get("quality", {}).get("sj_min"),
           "sj_mean": r.get("quality", {}).get("sj_mean"), "why": err.strip().split("\n")[-1][:160] if rc else ""}
    if rc == 0:
        ref = path if fixed else surf
        h = subprocess.run([PY, hexcheck, out, "--surface", ref] + ([] if fixed else ["--allow-modified-surface"]),
                           capture_output=True, text=True)
        row["hexcheck"] = "exit %d" % h.returncode
    else:
        row["hexcheck"] = "-"
    return row


def fmt(x, f="%.3f"):
    return "" if x is None else (f % x if isinstance(x, float) else str(x))


def main():
    args = sys.argv[1:]
    if len(args) < 3 or "--" not in args:
        print(__doc__)
        return 2
    build, hexcheck = args[0], args[1]
    timeout = float(args[args.index("--timeout") + 1]) if "--timeout" in args else 1800.0
    fixed_only = "--fixed-only" in args
    inputs = args[args.index("--") + 1:]
    print("| input | quads | self-int quads | largest corner / bound | fixed: exit | route | hexes | sj min / mean "
          "| hexcheck --surface INPUT | seconds | modified: exit | hexes | sj min / mean | seconds |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as d:
        for path in inputs:
            pts, quads = read_off(path)
            worst, bound = corner_bound(path)
            f = run(build, path, True, hexcheck, timeout, d)
            m = {} if fixed_only else run(build, path, False, hexcheck, timeout, d)
            rep = json.load(open(os.path.join(d, os.path.splitext(os.path.basename(path))[0] + "_fixed.json"))) \
                if os.path.exists(os.path.join(d, os.path.splitext(os.path.basename(path))[0] + "_fixed.json")) else {}
            selfint = rep.get("input", {}).get("self_intersection_quads", "")
            fexit = str(f["exit"]) + ("" if not f.get("why") else " (" + f["why"] + ")")
            print("| %s | %d | %s | %.0f° / %.2f | %s | %s | %s | %s / %s | %s | %.0f | %s | %s | %s / %s | %s |" % (
                os.path.splitext(os.path.basename(path))[0], len(quads), selfint, worst, bound, fexit,
                f.get("route", ""), fmt(f.get("hexes")), fmt(f.get("sj_min")), fmt(f.get("sj_mean")),
                f.get("hexcheck", "-"), f["seconds"], m.get("exit", "-"), fmt(m.get("hexes")), fmt(m.get("sj_min")),
                fmt(m.get("sj_mean")), "%.0f" % m["seconds"] if "seconds" in m else "-"), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
