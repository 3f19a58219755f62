#!/usr/bin/python3
# Makes cylinder_cavity.off: a box with a cylindrical cavity whose two shells
# are unstructured Gmsh quads with their loops already simple.
#
# The shells are the two closed components of
# ../assemblies/gmsh_cylinder_potting.msh (a 2x2x2 box and a cylinder of
# radius 0.4 and height 1 inside it, Frontal-Delaunay triangles recombined
# and subdivided by Gmsh 4.8.4). Each is given alone to whisker_weave, whose
# loop simplification (paper section 3) makes its loops simple; the surfaces
# it writes with --surface-out are joined, the cylinder's quads reversed so
# that it bounds a cavity of the box.
#
# usage: make_cylinder_cavity.py WHISKER_WEAVE   (written next to this script)
import os
import subprocess
import sys
import tempfile

import gmsh

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from make_genus import components, read_off, write_off  # noqa: E402

ww = sys.argv[1]
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.open(os.path.join(here, "..", "assemblies", "gmsh_cylinder_potting.msh"))
tags, coords, _ = gmsh.model.mesh.getNodes()
index = {int(t): i for i, t in enumerate(tags)}
points = coords.reshape(-1, 3)
quads = []
for dim, tag in gmsh.model.getEntities(2):
    types, _, nodes = gmsh.model.mesh.getElements(dim, tag)
    for t, n in zip(types, nodes):
        if t == 3:
            quads += [[index[int(x)] for x in q] for q in n.reshape(-1, 4)]
gmsh.finalize()

comps = components(quads)  # largest first
assert len(comps) == 2, "expected two closed components"
shells = [[quads[i] for i in c] for c in reversed(comps)]  # the cylinder first, then the box

simplified = []
with tempfile.TemporaryDirectory() as tmp:
    for i, shell in enumerate(shells):
        used = sorted({v for q in shell for v in q})
        local = {v: j for j, v in enumerate(used)}
        inp = os.path.join(tmp, "shell%d.off" % i)
        write_off(inp, [points[v] for v in used], [[local[v] for v in q] for q in shell])
        out = os.path.join(tmp, "shell%d_surface.off" % i)
        subprocess.run([ww, inp, "-o", os.path.join(tmp, "shell%d.vtk" % i), "--surface-out", out, "--quiet",
                        "--threads", "2"], check=True)
        simplified.append(read_off(out))

(cyl_p, cyl_f), (box_p, box_f) = simplified
faces = [q for q in box_f] + [[v + len(box_p) for v in reversed(q)] for q in cyl_f]
write_off(os.path.join(here, "cylinder_cavity.off"), list(box_p) + list(cyl_p), faces)
print("cylinder_cavity.off: %d nodes, %d quads (box %d, cylinder %d)" %
      (len(box_p) + len(cyl_p), len(faces), len(box_f), len(cyl_f)))
