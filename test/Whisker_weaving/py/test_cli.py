"""End-to-end tests of the whisker_weave program on the bundled corpus.

Every bad file exits 1 naming its defect and leaves no file behind; usage
errors exit 2; surfaces the program meshes give a mesh that an independent
reader (VTK) loads as hexahedra whose boundary is the input surface.
"""
import json
import os
import subprocess
import sys
import tempfile

import vtk

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshcheck import BAD_INPUT_NEEDLES as BAD, FAILURES, check, check_mesh, read_off, run_program  # noqa: E402  (shared with test_heldout.py)

BIN = os.path.join(os.environ["WW_BIN_DIR"], "whisker_weave")
DATA = os.path.join(os.environ["WW_TEST_DATA"], "corpus")
failures = FAILURES  # meshcheck.check() records them


def run(args, cwd, timeout=600):
    return run_program(BIN, args, cwd, timeout)



bad_dir = os.path.join(DATA, "bad")
check(sorted(os.listdir(bad_dir)) == sorted(list(BAD) + ["odd_quad_count.off"]),
      "the bad/ folder holds exactly the expected files")
for name, needle in BAD.items():
    with tempfile.TemporaryDirectory() as d:
        rc, out, err = run([os.path.join(bad_dir, name), "-o", "out.vtk", "--report", "r.json",
                            "--surface-out", "s.off"], d)
        check(rc == 1, f"{name}: exit 1 (got {rc})")
        check(needle.lower() in err.lower(), f"{name}: message names the defect ({needle!r} in {err.strip()!r})")
        check(os.listdir(d) == [], f"{name}: no file left behind ({os.listdir(d)})")

# odd quad count: rejected under --fixed-surface
with tempfile.TemporaryDirectory() as d:
    rc, out, err = run([os.path.join(bad_dir, "odd_quad_count.off"), "--fixed-surface", "-o", "o.vtk"], d)
    check(rc == 1, f"odd_quad_count --fixed-surface: exit 1 (got {rc})")
    check("odd" in err, f"odd_quad_count: message says odd ({err.strip()!r})")
    check(os.listdir(d) == [], "odd_quad_count: no file left behind")

# genus 1 with --fixed-surface: the cut solid's loops self-intersect (meshed
# without --fixed-surface in test_handles.py)
with tempfile.TemporaryDirectory() as d:
    rc, out, err = run([os.path.join(DATA, "genus", "torus.off"), "--fixed-surface", "-o", "o.vtk"], d)
    check(rc == 3 and "fixed surface" in err, f"torus --fixed-surface: exit 3 saying why (got {rc}, {err.strip()!r})")
    check(os.listdir(d) == [], "torus --fixed-surface: no file left behind")

# usage errors
with tempfile.TemporaryDirectory() as d:
    for args in ([], ["--bogus"], [os.path.join(DATA, "good", "box_1x1x1.off"), "--policy", "x"],
                 [os.path.join(DATA, "good", "box_1x1x1.off"), "--padding", "x"],
                 [os.path.join(DATA, "good", "box_1x1x1.off"), "--padding", "11"],
                 [os.path.join(DATA, "good", "box_1x1x1.off"), "--padding", "-1"],
                 [os.path.join(DATA, "good", "box_1x1x1.off"), "--plain-sweeps", "x"],
                 [os.path.join(DATA, "good", "box_1x1x1.off"), "--plain-sweeps", "10001"],
                 [os.path.join(DATA, "good", "box_1x1x1.off"), "-o", "out.xyz"],
                 [os.path.join(DATA, "good", "box_1x1x1.off"), "-o"]):
        rc, out, err = run(args, d)
        check(rc == 2, f"usage error {args}: exit 2 (got {rc})")
    check(os.listdir(d) == [], "usage errors leave nothing")
    rc, out, err = run(["--help"], d)
    check(rc == 0 and "--fixed-surface" in out and "--surface-out" in out, "--help documents the options")

# --fixed-surface on a surface whose one loop crosses itself in every quad:
# meshed through the layer of paired elements, the report says so
with tempfile.TemporaryDirectory() as d:
    rc, out, err = run([os.path.join(DATA, "small", "octagonal_spindle.off"), "--fixed-surface", "-o", "o.vtk",
                        "--report", "r.json"], d)
    check(rc == 0, f"spindle --fixed-surface: exit 0 (got {rc}: {err.strip()[-300:]})")
    check(os.path.exists(os.path.join(d, "o.vtk")), "spindle --fixed-surface: a mesh written")
    rep = json.load(open(os.path.join(d, "r.json"))) if os.path.exists(os.path.join(d, "r.json")) else {}
    check(rep.get("route") == "paired_elements", f"spindle --fixed-surface: route paired_elements ({rep.get('route')})")
    check(rep.get("paired_elements", {}).get("pairs") == 4, f"spindle: 4 pairs ({rep.get('paired_elements')})")
    check(rep.get("mesh", {}).get("valid") is True, "spindle --fixed-surface: the report says valid")

# --fixed-surface on a surface with a node in two quads (a cone's apex): exit 3, the node named, nothing written
with tempfile.TemporaryDirectory() as d:
    rc, out, err = run([os.path.join(os.environ["WW_TEST_DATA"], "heldout", "cone.off"), "--fixed-surface", "-o", "o.vtk"], d)
    check(rc == 3, f"cone --fixed-surface: exit 3 (got {rc})")
    check("only two quads" in err and "node 0" in err, f"cone --fixed-surface: the doublet is named ({err.strip()[:200]})")
    check(not os.path.exists(os.path.join(d, "o.vtk")), "cone --fixed-surface: no mesh written")


# surfaces that must mesh now: every regular box, and the tetrahedron split in 4
MUST = ["good/box_1x1x1.off", "good/box_2x2x2.off", "good/box_2x2x2_one_flipped.off", "good/box_3x4x5.off",
        "good/box_6x2x3.off", "good/box_10x10x10.off", "small/tetra_dice.off"]
# surfaces that mesh after loop simplification and degeneracy resolution (default mode only)
MUST_MODIFIED = ["small/eppstein.off", "small/fig10.off", "small/geode_template.off", "small/octagonal_spindle.off",
                 "small/schneiders_pyramid.off", "good/bent_pipe.off", "good/cylinder.off", "good/box_holes.off",
                 "good/l_bracket.off"]
EXPECT_HEXES = {"box_1x1x1": 1, "box_2x2x2": 8, "box_2x2x2_one_flipped": 8, "box_3x4x5": 60, "box_6x2x3": 36,
                "box_10x10x10": 1000, "small/tetra_dice": 4}
for rel in MUST:
    name = os.path.basename(rel)[:-4]
    for mode in ([], ["--fixed-surface"]):
        with tempfile.TemporaryDirectory() as d:
            rc, out, err = run([os.path.join(DATA, rel), "--report", "r.json", "--surface-out", "s.off"] + mode, d)
            check(rc == 0, f"{rel} {mode}: exit 0 (got {rc}: {err.strip()})")
            if rc != 0:
                continue
            check(os.path.exists(os.path.join(d, name + ".vtk")), f"{rel}: default output name {name}.vtk")
            rep = json.load(open(os.path.join(d, "r.json")))
            for k in ("input", "surface", "weave", "degeneracies", "mesh", "quality", "seconds"):
                check(k in rep, f"{rel}: report has {k}")
            check(rep["quality"]["inverted"] == 0, f"{rel}: no inverted hex")
            check(rep["quality"]["sj_min"] > 0.2, f"{rel}: min scaled Jacobian {rep['quality']['sj_min']}")
            hexes_ok, n, conform, _ = check_mesh(os.path.join(d, name + ".vtk"), os.path.join(DATA, rel))
            check(hexes_ok, f"{rel}: only hexahedra")
            check(conform, f"{rel}: the boundary is the input surface")
            exp = EXPECT_HEXES.get(name, EXPECT_HEXES.get("small/" + name))
            check(n == exp, f"{rel}: {exp} hexes (got {n})")

for rel in MUST_MODIFIED:
    name = os.path.basename(rel)[:-4]
    with tempfile.TemporaryDirectory() as d:
        rc, out, err = run([os.path.join(DATA, rel), "--report", "r.json", "--surface-out", "s.off"], d)
        check(rc == 0, f"{rel}: exit 0 (got {rc}: {err.strip()[:300]})")
        if rc != 0:
            continue
        rep = json.load(open(os.path.join(d, "r.json")))
        check(rep["quality"]["inverted"] == 0 and rep["quality"]["sj_min"] > 0, f"{rel}: no inverted hex")
        hexes_ok, n, conform, _ = check_mesh(os.path.join(d, name + ".vtk"), os.path.join(d, "s.off"))
        check(hexes_ok, f"{rel}: only hexahedra")
        check(conform, f"{rel}: the boundary is the --surface-out surface")
        check(n == rep["mesh"]["hexes"], f"{rel}: hex count as reported")
        print(f"{rel}: {n} hexes, sj min {rep['quality']['sj_min']:.3f} mean {rep['quality']['sj_mean']:.3f}")

# --plain-sweeps N: a valid mesh of a part that needs untangling, the same
# boundary; different interior positions than with 0 (never). The default
# (auto) smooths both ways when the guarded smoothing leaves hexes inverted
# and keeps the placement with fewer: on fig10 the sweeps (31 vs 11 inverted
# when measured), on octagonal_spindle the guarded one (3 vs 6); either way
# the mesh is the one the chosen explicit setting gives, and the report says
# which was kept with both counts.
with tempfile.TemporaryDirectory() as d:
    src = os.path.join(DATA, "small", "fig10.off")
    rc0, _, err0 = run([src, "-o", "a.vtk", "--surface-out", "s.off", "--plain-sweeps", "0"], d)
    rc1, _, err1 = run([src, "-o", "b.vtk", "--plain-sweeps", "200"], d)
    check(rc0 == 0 and rc1 == 0, f"--plain-sweeps 0 / 200 on fig10: exit 0 (got {rc0}, {rc1}: {err1.strip()[:300]})")
    if rc0 == 0 and rc1 == 0:
        hexes_ok, n, conform, _ = check_mesh(os.path.join(d, "b.vtk"), os.path.join(d, "s.off"))
        check(hexes_ok and conform, "--plain-sweeps 200 on fig10: valid, boundary = the surface")
        check(open(os.path.join(d, "a.vtk"), "rb").read() != open(os.path.join(d, "b.vtk"), "rb").read(),
              "--plain-sweeps 200 on fig10: the sweeps act (other interior positions than 0)")
for name, sweeps_kept in (("fig10", 200), ("octagonal_spindle", 0)):
    with tempfile.TemporaryDirectory() as d:
        src = os.path.join(DATA, "small", name + ".off")
        rca, _, erra = run([src, "-o", "auto.vtk", "--report", "r.json"], d)
        rce, _, erre = run([src, "-o", "explicit.vtk", "--plain-sweeps", str(sweeps_kept)], d)
        check(rca == 0 and rce == 0, f"{name} default / --plain-sweeps {sweeps_kept}: exit 0 (got {rca}, {rce})")
        if rca != 0 or rce != 0:
            continue
        fs = json.load(open(os.path.join(d, "r.json"))).get("first_smoothing", {})
        g, p = fs.get("inverted_after_guarded", 0), fs.get("inverted_after_plain", 0)
        check(g > 0 and fs.get("plain_sweeps") == (200 if p < g else 0),
              f"{name}: the default keeps the placement with fewer inverted hexes (report: {fs})")
        check(fs.get("plain_sweeps") == sweeps_kept, f"{name}: the default keeps {sweeps_kept} sweeps (report: {fs})")
        check(open(os.path.join(d, "auto.vtk"), "rb").read() == open(os.path.join(d, "explicit.vtk"), "rb").read(),
              f"{name}: the default mesh is the one --plain-sweeps {sweeps_kept} gives")
# padding: --padding N adds N sheets parallel to the surface (one hex per
# surface quad each) and keeps the boundary; auto pads a box (no degeneracy
# left by the weave) with nothing, and a part that needed resolution with two,
# or three when two miss the quality goals and three are better (fig10: mean
# 0.591 with two, 0.622 with three)
for rel, args, extra_layers in (("good/box_2x2x2.off", ["--padding", "2"], 2),
                                ("good/box_2x2x2.off", ["--padding", "0"], 0),
                                ("small/fig10.off", ["--padding", "0"], 0),
                                ("small/fig10.off", ["--padding", "1"], 1),
                                ("small/fig10.off", ["--padding", "2"], 2),
                                ("small/fig10.off", [], 3),
                                # fewest: fig10 misses the goals unpadded (as with auto:
                                # three layers); a box needs none either way
                                ("small/fig10.off", ["--padding", "fewest"], 3),
                                ("good/box_2x2x2.off", ["--padding", "fewest"], 0)):
    name = os.path.basename(rel)[:-4]
    with tempfile.TemporaryDirectory() as d:
        rc, out, err = run([os.path.join(DATA, rel), "--report", "r.json", "--surface-out", "s.off"] + args, d)
        check(rc == 0, f"{rel} {args}: exit 0 (got {rc}: {err.strip()[:300]})")
        if rc != 0:
            continue
        rep = json.load(open(os.path.join(d, "r.json")))
        pad = rep.get("padding", {})
        squads = len(read_off(os.path.join(d, "s.off"))[1])
        check(pad.get("layers") == extra_layers and pad.get("hexes_added") == extra_layers * squads,
              f"{rel} {args}: {extra_layers} padding layers of {squads} hexes each (report: {pad})")
        check(rep["degeneracies"]["hexes_before_resolve"] <= rep["mesh"]["hexes"] - pad.get("hexes_added", 0),
              f"{rel} {args}: padding hexes come on top of the resolved mesh")
        hexes_ok, n, conform, _ = check_mesh(os.path.join(d, name + ".vtk"), os.path.join(d, "s.off"))
        check(hexes_ok and conform and rep["quality"]["inverted"] == 0,
              f"{rel} {args}: hexahedra only, boundary = the surface, nothing inverted")
        if rel == "good/box_2x2x2.off" and extra_layers == 2:
            check(n == 8 + 2 * 24, f"box_2x2x2 --padding 2: 8 + 2 x 24 hexes (got {n})")

# every good/ and small/ surface is one of the above (a new file must be given its expectation)
for sub in ("good", "small"):
    for f in sorted(os.listdir(os.path.join(DATA, sub))):
        rel = sub + "/" + f
        check(rel in MUST or rel in MUST_MODIFIED, f"{rel}: listed in MUST or MUST_MODIFIED")

# untangle_mesh on a mesh no node motion can untangle: the l_bracket topology of
# an earlier version (6 hexes inverted around an interior edge of valence 15).
# Untangling alone leaves hexes inverted; with --split-edges the edge is split
# and nothing stays inverted (exit 0), which VTK's scaled Jacobian of the
# written file confirms.
TANGLED = os.path.join(os.environ["WW_TEST_DATA"], "l_bracket_tangled.vtk")
UNTANGLE = os.path.join(os.environ["WW_BIN_DIR"], "untangle_mesh")
with tempfile.TemporaryDirectory() as d:
    p = subprocess.run([UNTANGLE, TANGLED, os.path.join(d, "a.vtk")], capture_output=True, text=True, timeout=600)
    # (informational: today untangling alone leaves 3 hexes inverted, exit 1)
    print(f"untangle_mesh without --split-edges: exit {p.returncode}")
    p = subprocess.run([UNTANGLE, "--split-edges", TANGLED, os.path.join(d, "b.vtk")], capture_output=True, text=True,
                       timeout=600)
    check(p.returncode == 0, f"untangle_mesh --split-edges untangles it (exit 0, got {p.returncode}: {p.stdout[-300:]})")
    if p.returncode == 0:
        r = vtk.vtkUnstructuredGridReader()
        r.SetFileName(os.path.join(d, "b.vtk"))
        r.Update()
        g = r.GetOutput()
        q = vtk.vtkMeshQuality()
        q.SetInputData(g)
        q.SetHexQualityMeasureToScaledJacobian()
        q.Update()
        arr = q.GetOutput().GetCellData().GetArray("Quality")
        sj = [arr.GetValue(i) for i in range(arr.GetNumberOfTuples())]
        check(g.GetNumberOfCells() > 3239 and min(sj) > 0,
              f"split mesh: {g.GetNumberOfCells()} hexes (more than 3239), VTK scaled Jacobian min {min(sj):.3f} > 0")
        print(f"untangle_mesh --split-edges: {g.GetNumberOfCells()} hexes, sj min {min(sj):.3f}")

# a surface with reflex quad corners (make_random_simple_surface(140)): the
# report counts them, and as hexes stay inverted on such a quad the message
# names it (exit 3, no file). KNOWN GAP: no valid mesh of it yet; when one
# comes, this check fails and should then expect exit 0.
with tempfile.TemporaryDirectory() as d:
    src = os.path.join(os.environ["WW_TEST_DATA"], "random_pillowed_140.off")
    rc, out, err = run([src, "--report", "r.json"], d)
    rep = json.load(open(os.path.join(d, "r.json")))
    check(rep["surface"].get("reflex_corners", 0) == 3,
          f"random_pillowed_140: 3 reflex quad corners counted (report: {rep['surface'].get('reflex_corners')})")
    check(rc == 3, f"random_pillowed_140: exit 3, the known gap (got {rc}: {err.strip()[:200]})")
    if rc == 3:
        check("reflex corner" in err and "quad 23" in err and not os.path.exists(os.path.join(d, "random_pillowed_140.vtk")),
              f"random_pillowed_140: the message names the reflex quad, no file written ({err.strip()[-300:]})")
    print(f"random_pillowed_140: exit {rc}, reflex corners {rep['surface'].get('reflex_corners')}")

# --progress: progress lines on stderr although it is not a terminal here
with tempfile.TemporaryDirectory() as d:
    rc, out, err = run([os.path.join(DATA, "good", "box_2x2x2.off"), "--progress"], d)
    check(rc == 0 and "weaving" in err and "weave: 6/6 curves shrunk" in err and "\r" not in err,
          f"--progress: progress lines in a log ({err.strip()[:200]!r})")
    rc, out, err = run([os.path.join(DATA, "good", "box_2x2x2.off")], d)
    check(rc == 0 and "weaving" not in err, "no progress on a non-terminal without --progress")

print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)
