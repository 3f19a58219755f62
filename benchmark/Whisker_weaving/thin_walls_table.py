#!/usr/bin/python3
"""Thin walls (issue 24, item 5): the whisker_weave program on parts whose
walls are one or two quads thick (test/Whisker_weaving/data/thin, made by its
make_thin.py), with the default padding and with `--padding 0`, each mesh
checked by the independent hexcheck.py against the input.

usage: thin_walls_table.py BUILD_DIR HEXCHECK [--timeout S] -- SURFACE...
"""
import json
import os
import subprocess
import sys
import tempfile
import time

# wall thickness and quads across it, as make_thin.py builds the parts
WALLS = {"thin_plate": (0.2, 1), "cup": (0.2, 1), "thin_angle": (0.2, 1), "ribbed_plate": (0.3, 2),
         "bowl": (0.15, 1)}


def run(exe, hexcheck, surface, extra, timeout, d):
    out, rj = os.path.join(d, "o.vtk"), os.path.join(d, "r.json")
    for f in (out, rj):
        if os.path.exists(f):
            os.remove(f)
    t = time.perf_counter()
    try:
        p = subprocess.run([exe, surface, "-o", out, "--report", rj, "--quiet", "--threads", "1"] + extra,
                           capture_output=True, text=True, timeout=timeout)
        rc, err = p.returncode, (p.stderr.strip().splitlines() or [""])[-1]
    except subprocess.TimeoutExpired:
        rc, err = "timeout", f"stopped after {timeout:g} s"
    wall = time.perf_counter() - t
    try:
        r = json.load(open(rj))
    except (OSError, ValueError):
        r = {}
    check = "-"
    if rc == 0:
        c = subprocess.run(["/usr/bin/python3", hexcheck, out, "--surface", surface, "--allow-modified-surface"],
                           capture_output=True, text=True)
        check = f"exit {c.returncode}"
    return rc, err, wall, r, check


def cells(rc, err, wall, r, check):
    q, m = r.get("quality", {}), r.get("mesh", {})
    if rc != 0:
        return [str(rc), "-", "-", "-", "-", f"{wall:.0f}", "-"], err
    return [str(rc), str(m.get("hexes")), str(r.get("padding", {}).get("layers")),
            f"{q.get('sj_min'):.3f} / {q.get('sj_mean'):.3f}", str(q.get("inverted_pillowed")),
            f"{wall:.0f}", check], None


def main(argv):
    if "--" not in argv or len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    build, hexcheck = argv[0], argv[1]
    timeout = None
    if "--timeout" in argv[:argv.index("--")]:
        timeout = float(argv[argv.index("--timeout") + 1])
    surfaces = argv[argv.index("--") + 1:]
    exe = os.path.join(build, "bin", "whisker_weave")
    print("| part | quads | wall, quads across | default: exit | hexes | padding layers | sj min / mean | "
          "hexes pillowed around inverted | s | hexcheck | `--padding 0`: exit | hexes | sj min / mean | s | hexcheck |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    notes = []
    for s in surfaces:
        name = os.path.splitext(os.path.basename(s))[0]
        with tempfile.TemporaryDirectory() as d:
            a, ea = cells(*run(exe, hexcheck, s, [], timeout, d))
            b, eb = cells(*run(exe, hexcheck, s, ["--padding", "0"], timeout, d))
            quads = sum(1 for line in open(s).read().splitlines()[2:] if line.startswith("4 "))
        t, n = WALLS.get(name, ("?", "?"))
        print(f"| {name} | {quads} | {t}, {n} | " + " | ".join(a) + " | " + " | ".join([b[0], b[1], b[3], b[5], b[6]])
              + " |", flush=True)
        for what, e in (("default", ea), ("--padding 0", eb)):
            if e:
                notes.append(f"- {name}, {what}: {e}")
    if notes:
        print("\n" + "\n".join(notes))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
