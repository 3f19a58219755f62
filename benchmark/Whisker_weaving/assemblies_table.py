#!/usr/bin/python3
"""Table of assemblies (assemblies.h): the inputs of
test/Whisker_weaving/data/assemblies, two larger ones made here (a 4x4x4
stack of 64 cubes of 6x6x6 quads; eight 2x2x2-quad parts in a 10x10x10-quad
potting box) and, when python3-gmsh is there, unstructured ones made here
with Gmsh: four used in tuning (tuned_*: held out at first, until a table
run showed each one failing), three held out (held_*: no test or tuning
used them) and four of Gmsh's own multi-volume demos (demo_*, from
gmsh-doc); see gmsh_inputs(). Runs BUILD/bin/whisker_weave on each with --threads 1 and with
--threads 2 and prints, per input, the exit status, regions and interfaces,
hexes, the scaled Jacobian min / mean of the whole and of each region, the
seconds on one thread and on two and the speed-up; when BLOCKCHECK and
HEXCHECK (the independent checkers) are given, their verdicts (exit status;
blockcheck: the blocks against the --surface-out complex; hexcheck: the
whole mesh). Both runs must give the same mesh, byte for byte (column
"same").

usage: assemblies_table.py BUILD_DIR [BLOCKCHECK.py HEXCHECK.py]
"""
import filecmp
import json
import os
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
data = os.path.join(here, "..", "..", "test", "Whisker_weaving", "data", "assemblies")
sys.path.insert(0, data)
exe = os.path.join(sys.argv[1], "bin", "whisker_weave")
checkers = sys.argv[2:4] if len(sys.argv) >= 4 else None


def larger_inputs(folder):
    """Two assemblies larger than the test data, written into `folder`."""
    import make_assemblies as ma
    stack = os.path.join(folder, "stack64_6.off")
    ma.write(stack, [ma.box(6, 1.0, (i, j, k)) for i in range(4) for j in range(4) for k in range(4)])
    potting = os.path.join(folder, "potting8.off")
    parts = [ma.box(2, 2.0, (2 + 4 * i, 2 + 4 * j, 2 + 4 * k)) for i in range(2) for j in range(2) for k in range(2)]
    ma.write(potting, [ma.box(10, 10.0, (0, 0, 0))] + parts)
    return [stack, potting]


def gmsh_inputs(folder):
    """The assemblies of unstructured Gmsh quads (Frontal-Delaunay triangles
    recombined, one subdivision step), written into `folder`: tuned_* (used
    to build or tune the joint loop simplification) and held_* (not)."""
    try:
        import make_gmsh_assemblies as mg  # from the test data's folder; needs python3-gmsh
    except ImportError:
        missing.append("the Gmsh assemblies (python3-gmsh not installed)")
        return []
    demos = [mg.demo_surfaces("demo_" + name, geo, size, folder) for name, geo, size in mg.DEMOS]
    if None in demos:
        missing.append("Gmsh's demos (package gmsh-doc: not installed, not run)")
    return ([mg.unstructured_surfaces("tuned_" + name, make, size, folder) for name, make, size in mg.TUNED] +
            [mg.unstructured_surfaces("held_" + name, make, size, folder) for name, make, size in mg.HELD_OUT] +
            [d for d in demos if d])


missing = []  # inputs not made on this machine, said under the table


def run(path, d, threads):
    out = os.path.join(d, f"m{threads}.vtk")
    t0 = time.time()
    p = subprocess.run([exe, path, "-o", out, "--surface-out", os.path.join(d, "s.off"), "--report",
                        os.path.join(d, f"r{threads}.json"), "--quiet", "--threads", str(threads)],
                       capture_output=True, text=True)
    dt = time.time() - t0
    rp = os.path.join(d, f"r{threads}.json")
    return p, dt, (json.load(open(rp)) if os.path.exists(rp) else {}), out


with tempfile.TemporaryDirectory() as big:
    inputs = [os.path.join(data, f) for f in sorted(os.listdir(data)) if f.endswith((".off", ".msh"))]
    inputs += larger_inputs(big)
    inputs += gmsh_inputs(big)
    print("| input | exit | regions | interfaces | quads: input -> meshed (self-intersection quads) | hexes | sj min "
          "| sj mean | per region: hexes, sj min / mean | s (1 thread) | s (2 threads) | speed-up | same | blockcheck "
          "| hexcheck |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for path in inputs:
        with tempfile.TemporaryDirectory() as d:
            p1, t1, r1, m1 = run(path, d, 1)
            p2, t2, r2, m2 = run(path, d, 2)
            i, m, q = r2.get("input", {}), r2.get("mesh", {}), r2.get("quality", {})
            regions = r2.get("regions", [])
            shown = regions if len(regions) <= 4 else regions[:3]
            per = "; ".join(f"{r['block']}: {r['hexes']}, {r['sj_min']:.3f} / {r['sj_mean']:.3f}" for r in shown)
            if len(regions) > 4:
                per += f"; ... ({len(regions)} regions, sj min of the worst "
                per += f"{min(r['sj_min'] for r in regions):.3f})"
            if p2.returncode:  # the reason, without the program's name and the advice after it
                why = p2.stderr.strip().split("\n")[-1].replace("whisker_weave: ", "").split("; with --fixed-surface")[0]
                per = (why if len(why) <= 220 else why[:217] + "...").replace("|", "/")
            same = "-" if p1.returncode or p2.returncode else ("yes" if filecmp.cmp(m1, m2, shallow=False) else "NO")
            bc = hc = "-"
            if checkers and p2.returncode == 0:
                bc = "exit %d" % subprocess.run(["/usr/bin/python3", checkers[0], m2, os.path.join(d, "s.off")],
                                                capture_output=True).returncode
                hc = "exit %d" % subprocess.run(["/usr/bin/python3", checkers[1], m2], capture_output=True).returncode
            fmt = lambda x: "-" if x is None else (f"{x:.3f}" if isinstance(x, float) else str(x))
            sf = r2.get("surface")
            quads = "-" if not sf else (f"{i.get('quads')} -> {sf['quads']} ({sf['self_intersection_quads_before']})"
                                        if sf["modified"] else f"{i.get('quads')}, kept")
            print(f"| {os.path.basename(path)} | {p2.returncode} | {fmt(i.get('regions'))} | {fmt(i.get('interfaces'))} | "
                  f"{quads} | {fmt(m.get('hexes'))} | {fmt(q.get('sj_min'))} | {fmt(q.get('sj_mean'))} | {per} | {t1:.2f} | "
                  f"{t2:.2f} | {t1 / t2:.2f} | {same} | {bc} | {hc} |")
    for m in missing:
        print(f"\nNot run: {m}.")
