"""End-to-end test on the held-out parts (data/heldout: Gmsh CAD surfaces that
were not used to tune anything).

Each part is meshed with default options. A part counts as meshed when the
program exits 0 and the written file, read by VTK, holds only hexahedra,
none inverted (VTK's Verdict scaled Jacobian > 0), whose boundary quads are
exactly the quads of the --surface-out surface.

KNOWN_FAILURES are parts the program does not mesh yet (kept, not deleted:
they are what the next work must fix). For them the test only checks that
the failure is clean: exit 3, a message, no mesh file left behind. Should one
of them start to mesh, the test says so (XPASS) without failing. Every other
part must be meshed.
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshcheck import FAILURES, check, check_mesh  # noqa: E402  (shared with test_cli.py)

BIN = os.path.join(os.environ["WW_BIN_DIR"], "whisker_weave")
DATA = os.path.join(os.environ["WW_TEST_DATA"], "heldout")
KNOWN_FAILURES = {}
failures = FAILURES  # meshcheck.check() records them


names = sorted(f[:-4] for f in os.listdir(DATA) if f.endswith(".off"))
check(len(names) == 13, f"13 held-out parts (found {len(names)})")
meshed = 0
for name in names:
    with tempfile.TemporaryDirectory() as d:
        p = subprocess.run([BIN, os.path.join(DATA, name + ".off"), "-o", "o.vtk", "--surface-out", "s.off",
                            "--report", "r.json", "--quiet"], cwd=d, capture_output=True, text=True, timeout=900)
        rep = json.load(open(os.path.join(d, "r.json")))
        secs = rep.get("seconds", {}).get("total", 0)
        if name in KNOWN_FAILURES:
            if p.returncode == 0:
                print(f"XPASS {name}: meshed although listed as a known failure ({KNOWN_FAILURES[name]})")
                meshed += 1
            else:
                check(p.returncode == 3 and p.stderr.strip() != "", f"{name}: a clean failure (exit 3 with a message)")
                check(not os.path.exists(os.path.join(d, "o.vtk")), f"{name}: no mesh left behind")
                print(f"XFAIL {name} (known: {KNOWN_FAILURES[name]}): {p.stderr.strip()[:200]}")
            continue
        check(p.returncode == 0, f"{name}: exit 0 (got {p.returncode}: {p.stderr.strip()[:300]})")
        if p.returncode != 0:
            continue
        hexes_only, n, conform, sj_min = check_mesh(os.path.join(d, "o.vtk"), os.path.join(d, "s.off"))
        check(hexes_only, f"{name}: only hexahedra")
        check(sj_min > 0, f"{name}: no inverted hex (VTK sj min {sj_min})")
        check(conform, f"{name}: the boundary is the --surface-out surface")
        meshed += 1
        print(f"ok {name}: {n} hexes, VTK sj min {sj_min:.3f}, mean {rep['quality']['sj_mean']:.3f}, {secs:.1f} s")

print(f"{meshed} of {len(names)} held-out parts meshed; {len(failures)} failures")
sys.exit(1 if failures else 0)
