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
import collections, os, subprocess, sys, tempfile
import gmsh

here = os.path.dirname(os.path.abspath(__file__))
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

parent = list(range(len(points)))
def root(x):
    while parent[x] != x:
        parent[x] = parent[parent[x]]
        x = parent[x]
    return x
for q in quads:
    for v in q[1:]:
        parent[root(v)] = root(q[0])
components = collections.defaultdict(list)
for q in quads:
    components[root(q[0])].append(q)
assert len(components) == 2, "expected two closed components"
shells = sorted(components.values(), key=len)  # the cylinder first, then the box

def write_off(path, pts, faces):
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(pts), len(faces)))
        for p in pts:
            f.write("%.17g %.17g %.17g\n" % tuple(p))
        for q in faces:
            f.write("4 %s\n" % " ".join(str(v) for v in q))

def read_off(path):
    words = open(path).read().split()
    assert words[0] == "OFF"
    n, m = int(words[1]), int(words[2])
    pts = [tuple(float(x) for x in words[4 + 3 * i: 7 + 3 * i]) for i in range(n)]
    k = 4 + 3 * n
    faces = []
    for _ in range(m):
        c = int(words[k])
        faces.append([int(x) for x in words[k + 1: k + 1 + c]])
        k += 1 + c
    return pts, faces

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
write_off(os.path.join(here, "cylinder_cavity.off"), box_p + cyl_p, faces)
print("cylinder_cavity.off: %d nodes, %d quads (box %d, cylinder %d)" %
      (len(box_p) + len(cyl_p), len(faces), len(box_f), len(cyl_f)))
