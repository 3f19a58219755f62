"""Solids with a cavity (internal/cavity_cut.h) through whisker_weave.

A solid with one cavity is cut along a quad annulus into two balls, each
meshed with the annulus left as it is, and the two meshes are joined. For
each Gmsh part of data/genus (hollow_sphere, solid_in_cavity, cylinder_cavity: tuning parts;
the held-out ones are measured in benchmark/, not here): exit 0; the mesh
read by VTK has only hexahedra, none inverted; its boundary is the
--surface-out surface; its Euler characteristic, counted here from the
cells, is 2 per solid with a cavity plus 1 per ball; one block per solid;
the report gives the cavities and the annulus cut.
"""
import os
import sys
import tempfile


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshcheck import FAILURES, blocks_of, check, check_written_solid, run_program  # noqa: E402

BIN = os.path.join(os.environ["WW_BIN_DIR"], "whisker_weave")
DATA = os.environ["WW_TEST_DATA"]
failures = FAILURES  # meshcheck.check() records them


def run(args, cwd, timeout=1200):
    return run_program(BIN, args, cwd, timeout)


# (file, solids, cavities per solid, expected Euler characteristic)
# cylinder_cavity: of its first 26 planes, 20 leave a piece whose loops
# cannot be simplified with its annulus frozen, and only the 27th (the last)
# gives a valid mesh; with 9 planes it was refused
PARTS = [("genus/hollow_sphere.off", 1, [1], 2), ("genus/solid_in_cavity.off", 2, [1, 0], 3),
         ("genus/cylinder_cavity.off", 1, [1], 2)]
for rel, solids, cavities, chi in PARTS:
    with tempfile.TemporaryDirectory() as d:
        rc, out, err = run([os.path.join(DATA, rel), "-o", "m.vtk", "--surface-out", "s.off", "--report", "r.json",
                            "--quiet"], d)
        check(rc == 0, f"{rel}: exit 0 (got {rc}: {err.strip()[-400:]})")
        if rc != 0:
            continue
        n, sj_min, e, rep = check_written_solid(rel, d, chi)
        check(rep["input"]["solids"] == solids and rep["input"]["cavities"] == sum(cavities),
              f"{rel}: report: {solids} solids, {sum(cavities)} cavities ({rep['input']})")
        check([s["cavities"] for s in rep["solids"]] == cavities, f"{rel}: cavities per solid")
        for s, c in zip(rep["solids"], cavities):
            check(len(s["cuts"]) == c and all(x["loop_edges"] % 2 == 0 and x["disc_quads"] > 0 for x in s["cuts"]),
                  f"{rel}: block {s['block']}: one annulus per cavity, even loops ({s['cuts']})")
        check(rep["mesh"]["euler_characteristic"] == chi, f"{rel}: report's Euler characteristic")
        b = blocks_of(os.path.join(d, "m.vtk"))
        check(b is not None and sorted(set(b.tolist())) == list(range(1, solids + 1)), f"{rel}: blocks 1..{solids}")
        print(f"{rel}: {n} hexes, sj min {sj_min:.3f}, Euler {e}, cuts {[s['cuts'] for s in rep['solids']]}")

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("all passed")
