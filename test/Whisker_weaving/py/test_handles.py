"""Solids with through-holes (handles.h) through whisker_weave.

A solid of genus g is cut along g quad discs into a ball, meshed, and glued
back. For each part: exit 0; the mesh read by VTK has only hexahedra, none
inverted (VTK's scaled Jacobian > 0); its boundary is the --surface-out
surface; its Euler characteristic V - E + F - H, counted here from the
cells, is 1 - g; the report gives the genus, one cut per handle and the
mesh's Euler characteristic.
"""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshcheck import FAILURES, check, check_written_solid, run_program  # noqa: E402

BIN = os.path.join(os.environ["WW_BIN_DIR"], "whisker_weave")
DATA = os.environ["WW_TEST_DATA"]
failures = FAILURES  # meshcheck.check() records them


def run(args, cwd, timeout=1200):
    return run_program(BIN, args, cwd, timeout)


PARTS = [("genus/ring.off", 1), ("corpus/genus/torus.off", 1), ("genus/plate2.off", 2), ("genus/plate5.off", 5)]
for rel, genus in PARTS:
    with tempfile.TemporaryDirectory() as d:
        rc, out, err = run([os.path.join(DATA, rel), "-o", "m.vtk", "--surface-out", "s.off", "--report", "r.json",
                            "--quiet"], d)
        check(rc == 0, f"{rel}: exit 0 (got {rc}: {err.strip()[-400:]})")
        if rc != 0:
            continue
        n, sj_min, e, rep = check_written_solid(rel, d, 1 - genus)
        check(rep["input"]["genus"] == [genus], f"{rel}: report input.genus {rep['input']['genus']}")
        check(len(rep["solids"][0]["cuts"]) == genus, f"{rel}: one cut per handle ({rep['solids'][0]['cuts']})")
        check(all(c["loop_edges"] % 2 == 0 and c["disc_quads"] > 0 for c in rep["solids"][0]["cuts"]),
              f"{rel}: even loops, non-empty discs")
        check(rep["mesh"]["euler_characteristic"] == 1 - genus, f"{rel}: report's Euler characteristic")
        check(rep["exit_status"] == 0, f"{rel}: report exit status 0")
        print(f"{rel}: {n} hexes, sj min {sj_min:.3f}, Euler {e}, cuts {rep['solids'][0]['cuts']}")

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("all handle checks passed")
