"""The same input gives the same mesh, byte for byte, with any number of threads.

whisker_weave --threads 1, 2, 3 and 8 on real parts of the corpus (their
meshes go through the whole pipeline: loop simplification, the weave, the
section 5 resolution, padding, smoothing, untangling and the quality
optimisation, whose energies run on the threads) must write identical
files: the mesh (.vtk), the surface (.off) and the report's mesh and quality
sections. Before the energies were summed in fixed blocks, the bent pipe
moved 2,037 of its 2,561 nodes between 1 and 8 threads.
"""
import hashlib
import json
import os
import subprocess
import sys
import tempfile

BIN = os.path.join(os.environ["WW_BIN_DIR"], "whisker_weave")
DATA = os.path.join(os.environ["WW_TEST_DATA"], "corpus")
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


for part in ["good/bent_pipe.off", "good/cylinder.off", "small/fig10.off"]:
    seen = {}
    for threads in [1, 2, 3, 8]:
        with tempfile.TemporaryDirectory() as d:
            p = subprocess.run([BIN, os.path.join(DATA, part), "-o", "m.vtk", "--surface-out", "s.off",
                                "--report", "r.json", "--threads", str(threads), "--quiet"],
                               cwd=d, capture_output=True, text=True, timeout=900)
            check(p.returncode == 0, f"{part} --threads {threads}: exit 0 (got {p.returncode}: {p.stderr.strip()[-300:]})")
            if p.returncode != 0:
                continue
            with open(os.path.join(d, "r.json")) as f:
                rep = json.load(f)
            seen[threads] = (digest(os.path.join(d, "m.vtk")), digest(os.path.join(d, "s.off")),
                             json.dumps(rep["mesh"], sort_keys=True), json.dumps(rep["quality"], sort_keys=True))
            print(f"{part} --threads {threads}: {rep['mesh']['hexes']} hexes, sj min {rep['quality']['sj_min']:.4f} "
                  f"mean {rep['quality']['sj_mean']:.4f}, mesh sha256 {seen[threads][0][:16]}")
    check(len(seen) == 4, f"{part}: all four runs wrote a mesh")
    for t, v in seen.items():
        check(v == seen.get(1), f"{part}: --threads {t} gives the same mesh, surface and report as --threads 1")

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("all thread counts agree")
