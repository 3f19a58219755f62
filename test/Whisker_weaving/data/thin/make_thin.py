#!/usr/bin/python3
"""Make thin-walled genus-0 all-quad surfaces (issue 24, item 5): walls about
one or two quads thick.

The held-out recipe (make_surfaces.py there): Gmsh 4.8.4 with OpenCASCADE,
dimension 2 only, Frontal-Delaunay (Mesh.Algorithm=6), blossom recombination,
RecombineAll and one subdivision step (every face a quad, about half the size
h). Here h is twice the wall thickness t, so that a wall is about one quad
thick (two for the parts with a `thick` factor of 2 below).

Writes NAME.msh (Gmsh 2.2) and NAME.off (via quadsurf.py convert, a tool kept
outside this repository: set QUADSURF to its path) for each shape.

Run:  QUADSURF=/path/to/quadsurf.py /usr/bin/python3 make_thin.py [NAME ...]
(the .off files here were made with it on 25 Dec 2026 and are what the tests
and tables read, so they do not need Gmsh)
"""
import os
import subprocess
import sys

import gmsh

OUT = os.path.dirname(os.path.abspath(__file__))
QUADSURF = os.environ.get("QUADSURF", "quadsurf.py")


def thin_plate(occ):  # a plate 0.2 thick: one quad across
    occ.addBox(0, 0, 0, 3, 2, 0.2)
    return 0.2, 1


def cup(occ):  # an open box, walls and bottom 0.2 thick
    a = occ.addBox(0, 0, 0, 2, 2, 1.5)
    b = occ.addBox(0.2, 0.2, 0.2, 1.6, 1.6, 1.5)
    occ.cut([(3, a)], [(3, b)])
    return 0.2, 1


def thin_angle(occ):  # an angle bracket of two plates 0.2 thick
    a = occ.addBox(0, 0, 0, 2, 1.5, 0.2)
    b = occ.addBox(0, 0, 0, 0.2, 1.5, 1.5)
    occ.fuse([(3, a)], [(3, b)])
    return 0.2, 1


def ribbed_plate(occ):  # a plate 0.3 thick with two ribs 0.3 wide: two quads across each
    a = occ.addBox(0, 0, 0, 3, 2, 0.3)
    r1 = occ.addBox(0.8, 0, 0.3, 0.3, 2, 0.6)
    r2 = occ.addBox(1.9, 0, 0.3, 0.3, 2, 0.6)
    occ.fuse([(3, a)], [(3, r1), (3, r2)])
    return 0.3, 2


def bowl(occ):  # half of a spherical shell 0.15 thick (a curved thin wall)
    a = occ.addSphere(0, 0, 0, 1.0)
    b = occ.addSphere(0, 0, 0, 0.85)
    c = occ.addBox(-2, -2, 0, 4, 4, 2)
    occ.cut([(3, a)], [(3, b), (3, c)])
    return 0.15, 1


SHAPES = [thin_plate, cup, thin_angle, ribbed_plate, bowl]


def mesh(fn):
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add(fn.__name__)
        t, across = fn(gmsh.model.occ)
        gmsh.model.occ.synchronize()
        h = 2.0 * t / across
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        gmsh.option.setNumber("Mesh.RecombinationAlgorithm", 1)
        gmsh.option.setNumber("Mesh.RecombineAll", 1)
        gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 1)
        gmsh.option.setNumber("Mesh.MeshSizeMin", h)
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
        gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
        gmsh.option.setNumber("Mesh.Binary", 0)
        gmsh.model.mesh.generate(2)
        msh = os.path.join(OUT, fn.__name__ + ".msh")
        gmsh.write(msh)
        return msh, t, h
    finally:
        gmsh.finalize()


def main():
    names = sys.argv[1:]
    for fn in SHAPES:
        if names and fn.__name__ not in names:
            continue
        msh, t, h = mesh(fn)
        off = os.path.join(OUT, fn.__name__ + ".off")
        p = subprocess.run(["/usr/bin/python3", QUADSURF, "convert", msh, off], capture_output=True, text=True)
        if p.returncode != 0:
            print(f"{fn.__name__}: quadsurf convert failed: {p.stderr.strip()}", file=sys.stderr)
            return 1
        os.remove(msh)
        quads = sum(1 for line in open(off).read().splitlines()[2:] if line.startswith("4 "))
        print(f"{fn.__name__}: wall {t}, h {h:g}, {quads} quads -> {os.path.basename(off)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
