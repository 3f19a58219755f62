"""Assemblies (assemblies.h) through whisker_weave: regions sharing interface
quads, given as one quad surface complex (test/Whisker_weaving/data/assemblies,
made by its make_assemblies.py and, with Gmsh, make_gmsh_assemblies.py).

The regions' loops are first made simple together (each interface changed
alike for its two regions), then each region is meshed with that surface
kept and the meshes are joined on the complex's nodes: the mesh read by VTK
has only hexahedra, none inverted, a `block` per region; every quad of the
complex written by --surface-out is a face of one block (outside) or of two
(an interface), every boundary face of a block is a quad of the complex; the
report gives the regions, interfaces and quality per region. What cannot be
meshed yet (loops that cannot be made simple together, a potting region's
cut pieces, potting one element thick) exits 3 with the reason, no file.
"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshcheck import FAILURES, check, check_blocks, check_mesh, run_program  # noqa: E402

BIN = os.path.join(os.environ["WW_BIN_DIR"], "whisker_weave")
DATA = os.environ["WW_TEST_DATA"]
ASM = os.path.join(DATA, "assemblies")

# name, regions, interfaces, hexes (None: not fixed by the input)
MESHED = [
    ("two_boxes.off", 2, 1, 16),
    ("l_blocks.off", 3, 2, 24),
    ("stack27.off", 27, 54, 27),
    ("potting.off", 2, 1, None),
    ("gmsh_two_boxes.msh", 2, 1, 128),
    ("gmsh_box_row.msh", 3, 2, 80),
    ("gmsh_box_cut.msh", 2, 1, 128),  # the cutting rectangle outside the box bounds no volume: left out
    ("gmsh_box_cut_binary.msh", 2, 1, 128),  # the same, binary
    ("gmsh_two_boxes_free.msh", 2, 1, None),  # unstructured: its loops made simple first
    ("gmsh_box_cylinder.msh", 2, 1, None),  # the same (a collapse on the interface, then others, searched)
    ("gmsh_l_pair.msh", 2, 1, None),  # the same (a collapse away from the interface, then others, searched)
    (os.path.join("..", "multi", "inclusion.off"), 2, 1, None),
]
for name, regions, interfaces, hexes in MESHED:
    with tempfile.TemporaryDirectory() as d:
        rc, out, err = run_program(BIN, [os.path.join(ASM, name), "-o", "m.vtk", "--surface-out", "s.off",
                                         "--report", "r.json", "--threads", "2"], d, 900)
        check(rc == 0, f"{name}: exit 0 (got {rc}: {err.strip()[-400:]})")
        if rc != 0:
            continue
        rep = json.load(open(os.path.join(d, "r.json")))
        check(rep["input"]["regions"] == regions and rep["input"]["interfaces"] == interfaces,
              f"{name}: report: {regions} regions, {interfaces} interfaces ({rep['input']})")
        check(rep["mesh"]["valid"] and rep["mesh"]["blocks"] == regions, f"{name}: report: valid, {regions} blocks")
        check(len(rep["regions"]) == regions and all(r["valid"] for r in rep["regions"]),
              f"{name}: report: every region valid")
        check(sum(r["hexes"] for r in rep["regions"]) == rep["mesh"]["hexes"], f"{name}: region hexes add up")
        if hexes is not None:
            check(rep["mesh"]["hexes"] == hexes, f"{name}: {hexes} hexes (got {rep['mesh']['hexes']})")
        # structured inputs stay as given; the unstructured one is simplified
        check(rep["surface"]["modified"] == (name.startswith("gmsh_") and hexes is None),
              f"{name}: report: surface modified {rep['surface']}")
        only_hexes, cells, _, sj_min = check_mesh(os.path.join(d, "m.vtk"), os.path.join(d, "s.off"))
        check(only_hexes and cells == rep["mesh"]["hexes"], f"{name}: hexahedra only, as many as reported")
        check(sj_min > 0, f"{name}: no inverted hex (VTK sj min {sj_min})")
        blocks, problems = check_blocks(os.path.join(d, "m.vtk"), os.path.join(d, "s.off"))
        check(blocks == regions, f"{name}: {regions} blocks in the file (got {blocks})")
        check(not problems, f"{name}: the blocks conform to the complex ({problems})")
        print(f"{name}: {cells} hexes in {blocks} blocks, sj min {sj_min:.3f}, per region "
              f"{[(r['hexes'], round(r['sj_min'], 3)) for r in rep['regions']]}")

# not meshed yet: exit 3 with the reason, nothing written (the plate and
# pin: the loops are made simple, but the plate, a solid with a hole, is
# cut into a ball whose loops cross themselves; the cylinder in potting: the
# same with the potting, a solid with a cavity, cut into pieces)
for name, needles in [("gmsh_plate_pin.msh", ["region 1", "fixed surface", "cut solid"]),
                      ("gmsh_cylinder_potting.msh", ["region 2", "fixed surface", "cavit"]),
                      ("potting_tight.off", ["region 1"])]:
    with tempfile.TemporaryDirectory() as d:
        rc, out, err = run_program(BIN, [os.path.join(ASM, name), "-o", "m.vtk", "--threads", "2"], d, 900)
        check(rc == 3, f"{name}: exit 3 (got {rc}: {err.strip()[-300:]})")
        for n in needles:
            check(n in err, f"{name}: the message says {n!r} ({err.strip()[-300:]!r})")
        check(os.listdir(d) == [], f"{name}: no file written ({os.listdir(d)})")

# a hole in the complex is named (exit 1, no file)
with tempfile.TemporaryDirectory() as d:
    src = open(os.path.join(ASM, "two_boxes.off")).read().split("\n")
    nv, nf = int(src[1].split()[0]), int(src[1].split()[1])
    lines = src[:1] + [f"{nv} {nf - 1} 0"] + src[2:2 + nv] + src[2 + nv:1 + nv + nf]
    open(os.path.join(d, "holed.off"), "w").write("\n".join(lines) + "\n")
    rc, out, err = run_program(BIN, ["holed.off", "-o", "m.vtk"], d, 300)
    check(rc == 1 and "face" in err, f"holed assembly: exit 1 naming the face (got {rc}: {err.strip()[-300:]})")
    check(sorted(os.listdir(d)) == ["holed.off"], f"holed assembly: no file written ({os.listdir(d)})")

if FAILURES:
    print(f"{len(FAILURES)} failure(s)")
    sys.exit(1)
print("all assembly checks passed")
