#!/usr/bin/python3
"""Make held-out genus-0 all-quad surface meshes of mechanical-looking CAD parts.

Gmsh (Debian's 4.8.4, OpenCASCADE kernel), meshing only dimension 2 with the
same recipe as the corpus: Frontal-Delaunay (Mesh.Algorithm=6), blossom
recombination, RecombineAll, one subdivision step (SubdivisionAlgorithm=1) so
every face is a quad.  The mesh size is picked from the surface area to aim at
~800 quads and then adjusted until the count is in [200, 1500].

Writes for each shape NAME: NAME.msh (Gmsh 2.2 ASCII, as written), NAME.off
(via quadsurf.py convert, a quad-surface tool kept outside this repository:
set QUADSURF to its path; quads only, oriented outward) and
NAME.info.json (quadsurf.py info).

Run:  QUADSURF=/path/to/quadsurf.py /usr/bin/python3 make_surfaces.py [NAME ...]
(needs Debian's python3-gmsh; the .off files here were made with it on
14 Dec 2026 and are what the tests read, so the tests do not need Gmsh)
"""
import json
import math
import os
import subprocess
import sys

import gmsh

OUT = os.path.dirname(os.path.abspath(__file__))
QUADSURF = os.environ.get("QUADSURF", "quadsurf.py")
TARGET = 800
occ = None


def sphere():
    occ.addSphere(0, 0, 0, 1.0)


def cone():
    occ.addCone(0, 0, 0, 0, 0, 2.0, 1.0, 0.0)


def truncated_cone():
    occ.addCone(0, 0, 0, 0, 0, 1.5, 1.0, 0.5)


def box_boss():
    b = occ.addBox(0, 0, 0, 3, 2, 1)
    c = occ.addCylinder(1.5, 1.0, 1.0, 0, 0, 0.8, 0.6)
    occ.fuse([(3, b)], [(3, c)])


def stepped_shaft():
    a = occ.addCylinder(0, 0, 0, 0, 0, 1.0, 0.5)
    b = occ.addCylinder(0, 0, 1.0, 0, 0, 2.0, 0.8)
    c = occ.addCylinder(0, 0, 3.0, 0, 0, 0.8, 0.35)
    occ.fuse([(3, a)], [(3, b), (3, c)])


def wedge():
    occ.addWedge(0, 0, 0, 2.0, 1.0, 3.0, ltx=0.0)


def box_pocket():
    b = occ.addBox(0, 0, 0, 3, 2, 1)
    p = occ.addBox(0.75, 0.5, 0.4, 1.5, 1.0, 1.0)  # open at the top, 0.6 deep
    occ.cut([(3, b)], [(3, p)])


def t_boxes():
    a = occ.addBox(-1.5, -0.4, 2.0, 3.0, 0.8, 0.6)  # cross bar
    b = occ.addBox(-0.4, -0.4, 0.0, 0.8, 0.8, 2.0)  # stem
    occ.fuse([(3, a)], [(3, b)])


def flange():
    p = occ.addBox(-1.2, -1.2, 0, 2.4, 2.4, 0.3)  # square flange plate
    c = occ.addCylinder(0, 0, 0.3, 0, 0, 1.5, 0.6)  # round stub
    occ.fuse([(3, p)], [(3, c)])


def capsule():
    c = occ.addCylinder(0, 0, 0, 0, 0, 2.0, 0.6)
    s1 = occ.addSphere(0, 0, 0, 0.6)
    s2 = occ.addSphere(0, 0, 2.0, 0.6)
    occ.fuse([(3, c)], [(3, s1), (3, s2)])


def hex_prism():
    r = 1.0
    pts = [occ.addPoint(r * math.cos(k * math.pi / 3), r * math.sin(k * math.pi / 3), 0)
           for k in range(6)]
    lines = [occ.addLine(pts[k], pts[(k + 1) % 6]) for k in range(6)]
    loop = occ.addCurveLoop(lines)
    s = occ.addPlaneSurface([loop])
    occ.extrude([(2, s)], 0, 0, 1.5)


def filleted_box():
    b = occ.addBox(0, 0, 0, 3, 2, 1)
    occ.synchronize()
    edges = [e[1] for e in gmsh.model.getEntities(1)]
    occ.fillet([b], edges, [0.25])


def chamfered_cylinder():
    # a shaft end: cylinder with both circular edges chamfered
    c = occ.addCylinder(0, 0, 0, 0, 0, 2.0, 0.7)
    occ.synchronize()
    curves = [e[1] for e in gmsh.model.getEntities(1)]
    circles = [t for t in curves if gmsh.model.getType(1, t) == "Circle"]
    surfs = [s[1] for s in gmsh.model.getBoundary([(3, c)], combined=False, oriented=False)]
    # chamfer needs, per edge, one adjacent face: the planar end caps
    planes = [s for s in surfs if gmsh.model.getType(2, s) == "Plane"]
    cap_of = []
    for e in circles:
        for s in planes:
            bnd = [b[1] for b in gmsh.model.getBoundary([(2, s)], oriented=False)]
            if e in bnd:
                cap_of.append(s)
                break
    occ.chamfer([c], circles, cap_of, [0.15] * len(circles))


SHAPES = [sphere, cone, truncated_cone, box_boss, stepped_shaft, wedge,
          box_pocket, t_boxes, flange, capsule, hex_prism, filleted_box,
          chamfered_cylinder]


def mesh_shape(fn, h, scale=1.0):
    global occ
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add(fn.__name__)
        occ = gmsh.model.occ
        fn()
        # (no removeAllDuplicates: it fails on a lone sphere; fuse already merges)
        occ.synchronize()
        vols = gmsh.model.getEntities(3)
        area = sum(occ.getMass(2, s[1]) for s in gmsh.model.getEntities(2))
        if h is None:
            h = scale * math.sqrt(4.0 * area / TARGET)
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
        return msh, h, len(vols), area
    finally:
        gmsh.finalize()


def quadsurf(*args):
    p = subprocess.run(["/usr/bin/python3", QUADSURF] + list(args),
                       capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def mesh_in_subprocess(name, h):
    """Gmsh 4.8.4 sometimes segfaults (e.g. the apex cone at some sizes):
    mesh in a child process; on a crash retry with a 3 % smaller size.
    h None: the size from the area formula (see mesh_shape)."""
    for k in range(8):
        f = 1.0 - 0.03 * k
        arg = ("auto*%r" % f) if h is None else repr(h * f)
        p = subprocess.run(["/usr/bin/python3", os.path.abspath(__file__), "--one", name, arg],
                           capture_output=True, text=True)
        if p.returncode == 0:
            r = json.loads(p.stdout.strip().splitlines()[-1])
            r["gmsh_crashes"] = k
            return r
        print("  gmsh child for %s (h=%s) died with status %d: %s; retrying"
              % (name, arg, p.returncode, (p.stderr.strip().splitlines() or [""])[-1]),
              flush=True)
    raise RuntimeError("gmsh kept failing on " + name)


def main():
    names = sys.argv[1:]
    summary = {}
    for fn in SHAPES:
        if names and fn.__name__ not in names:
            continue
        h = None
        crashes = 0
        for _ in range(6):
            r = mesh_in_subprocess(fn.__name__, h)
            msh, h, nvol, area = r["msh"], r["h"], r["vols"], r["area"]
            crashes += r["gmsh_crashes"]
            off = os.path.join(OUT, fn.__name__ + ".off")
            rc, out, err = quadsurf("convert", msh, off)
            if rc != 0:
                info = {"error": "convert failed: " + err.strip()}
                break
            rc, out, err = quadsurf("info", off)
            info = json.loads(out) if rc == 0 else {"error": err.strip()}
            q = info.get("quads", 0)
            if 200 <= q <= 1500 or q == 0:
                break
            h *= math.sqrt(q / float(TARGET))
        info["mesh_size"] = h
        info["volumes"] = nvol
        info["area"] = area
        info["gmsh_crashes_retried"] = crashes
        with open(os.path.join(OUT, fn.__name__ + ".info.json"), "w") as f:
            json.dump(info, f, indent=1)
        ok = ("error" not in info and info["non_quads"] == 0 and info["boundary_edges"] == 0
              and info["nonmanifold_edges"] == 0 and info["components"] == 1
              and info["genus"] == 0)
        summary[fn.__name__] = ok
        print("%-20s vols=%d h=%.4f quads=%s genus=%s bnd=%s nonman=%s comps=%s even=%s -> %s"
              % (fn.__name__, nvol, h, info.get("quads"), info.get("genus"),
                 info.get("boundary_edges"), info.get("nonmanifold_edges"),
                 info.get("components"), info.get("even_quad_count"),
                 "OK" if ok else "INVALID " + info.get("error", "")), flush=True)
    return summary


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--one":
        fn = {f.__name__: f for f in SHAPES}[sys.argv[2]]
        a = sys.argv[3]
        if a.startswith("auto*"):
            msh, h, nvol, area = mesh_shape(fn, None, float(a[5:]))
        else:
            msh, h, nvol, area = mesh_shape(fn, float(a))
        print(json.dumps({"msh": msh, "h": h, "vols": nvol, "area": area}))
    else:
        main()
