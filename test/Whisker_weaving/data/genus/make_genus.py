#!/usr/bin/python3
"""Make all-quad surface meshes of solids that are not balls: through-holes
(genus 1, 2, 3, 5) and cavities (several closed components).

Same Gmsh recipe as ../heldout/make_surfaces.py (Debian's Gmsh 4.8.4,
OpenCASCADE kernel), meshing only dimension 2: Frontal-Delaunay
(Mesh.Algorithm=6), blossom recombination, RecombineAll, one subdivision step
(SubdivisionAlgorithm=1) so every face is a quad; one uniform mesh size per
shape (except inside the cavity of solid_in_cavity, see inner_size), picked
from the surface area and adjusted until the quad count is within 25 % of the
shape's target; then nudged by 1.5 % steps (a few tries) until the quad count
of every solid and of every component is even and no quad has a corner angle
over MAX_ANGLE or a fold (angle between its two triangles, best diagonal) over
MAX_FOLD; if none does, the best size tried is kept.  Exception: grille3 has
a fixed size (grille3.size, chosen for determinism, see there).

Writes for each shape NAME: NAME.off (via quadsurf.py convert: quads only,
each component oriented outward on its own, i.e. positive signed volume) and
NAME.info.json (quadsurf.py info on the whole surface, plus one quadsurf.py
info per connected component, its signed volume and nesting depth).  The
Gmsh .msh is written to a temporary folder and not kept.

Cavities: quadsurf.py convert orients EVERY component outward by itself
(positive enclosed volume), which is wrong for the boundary of a cavity.
This script therefore re-orients after convert: a component nested inside
an odd number of other components (a cavity wall) gets negative signed
volume, i.e. its normals point into the cavity (toward its centre), away
from the solid; a component at even depth (an outer boundary, or a ball
lying in a cavity) gets positive volume.  So do NOT run quadsurf.py convert
again on hollow_sphere.off, solid_in_cavity.off, box_cavity.off or
tank_two_cavities.off: it would flip the cavity walls back.

Run:  QUADSURF=/path/to/quadsurf.py /usr/bin/python3 make_genus.py [NAME ...]
(needs Debian's python3-gmsh; the tests read the .off files, not Gmsh)
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

OUT = os.path.dirname(os.path.abspath(__file__))
QUADSURF = os.environ.get("QUADSURF", "/work/shared/tools/quadsurf.py")
occ = None
gmsh = None


# ---------------------------------------------------------------- shapes
# Each shape: builds the OCC model; attributes: target (quads), genus
# (expected per component, listed outermost first), chi (expected Euler
# characteristic of a hex mesh of the solid(s)).

def block_hole():
    b = occ.addBox(0, 0, 0, 4, 3, 1.5)
    c = occ.addCylinder(2, 1.5, -0.5, 0, 0, 2.5, 0.7)
    occ.cut([(3, b)], [(3, c)])


def ring():
    a = occ.addCylinder(0, 0, 0, 0, 0, 0.8, 2.0)
    b = occ.addCylinder(0, 0, -0.5, 0, 0, 1.8, 1.2)
    occ.cut([(3, a)], [(3, b)])


def plate2():
    p = occ.addBox(0, 0, 0, 6, 3, 0.8)
    h = [occ.addCylinder(x, 1.5, -0.5, 0, 0, 1.8, 0.6) for x in (1.5, 4.5)]
    occ.cut([(3, p)], [(3, t) for t in h])


def plate5():
    # radius 0.6; material >= 0.9 to the edge, >= 1.16 between holes
    p = occ.addBox(0, 0, 0, 8, 5, 0.8)
    centres = [(1.5, 1.5), (4.0, 1.5), (6.5, 1.5), (2.75, 3.5), (5.25, 3.5)]
    h = [occ.addCylinder(x, y, -0.5, 0, 0, 1.8, 0.6) for x, y in centres]
    occ.cut([(3, p)], [(3, t) for t in h])


def bracket_holes():
    # L bracket: a base leg 4 x 3 x 0.6 on z = 0 and an upright leg
    # 0.6 x 3 x 4 at x = 0, one hole of radius 0.5 in each leg
    a = occ.addBox(0, 0, 0, 4, 3, 0.6)
    b = occ.addBox(0, 0, 0, 0.6, 3, 4)
    body, _ = occ.fuse([(3, a)], [(3, b)])
    h1 = occ.addCylinder(2.5, 1.5, -0.5, 0, 0, 1.6, 0.5)   # through the base
    h2 = occ.addCylinder(-0.5, 1.5, 2.5, 1.6, 0, 0, 0.5)   # through the upright
    occ.cut(body, [(3, h1), (3, h2)])


def hollow_sphere():
    a = occ.addSphere(0, 0, 0, 2.0)
    b = occ.addSphere(0, 0, 0, 1.2)
    occ.cut([(3, a)], [(3, b)])


def solid_in_cavity():
    a = occ.addSphere(0, 0, 0, 2.0)
    b = occ.addSphere(0, 0, 0, 1.2)
    occ.cut([(3, a)], [(3, b)])
    occ.addSphere(0, 0, 0, 0.6)   # a separate solid, not touching the shell


# the small ball (radius 0.6) would get only ~80 quads at the shell's size:
# mesh everything inside radius 0.9 (the ball, not the cavity wall at 1.2)
# at this fraction of the size
solid_in_cavity.inner_size = (0.9, 0.5)


block_hole.target, block_hole.genus, block_hole.chi = 1100, [1], 0
ring.target, ring.genus, ring.chi = 1000, [1], 0
plate2.target, plate2.genus, plate2.chi = 1200, [2], -1
plate5.target, plate5.genus, plate5.chi = 1800, [5], -4
bracket_holes.target, bracket_holes.genus, bracket_holes.chi = 1300, [2], -1
hollow_sphere.target, hollow_sphere.genus, hollow_sphere.chi = 1200, [0, 0], 2
solid_in_cavity.target, solid_in_cavity.genus, solid_in_cavity.chi = 1500, [0, 0, 0], 3

# ---- added 18 Dec 2026, HELD OUT (see README): flange4, grille3, tube_handle

def flange4():
    # round flange: disc r 3, thickness 0.7, central bore r 1, four bolt
    # holes r 0.35 on a pitch circle r 2.1 (at 45, 135, 225, 315 degrees)
    a = occ.addCylinder(0, 0, 0, 0, 0, 0.7, 3.0)
    h = [occ.addCylinder(0, 0, -0.5, 0, 0, 1.7, 1.0)]
    for k in range(4):
        t = math.radians(45 + 90 * k)
        h.append(occ.addCylinder(2.1 * math.cos(t), 2.1 * math.sin(t), -0.5,
                                 0, 0, 1.7, 0.35))
    occ.cut([(3, a)], [(3, t) for t in h])


def grille3():
    # block 6 x 2 x 1, three slots 1 x 1.2 in plan (vertical corners
    # filleted r 0.2) through the 1-thick (z) direction; 0.75 of material
    # between slots and at the ends, 0.4 along the long sides
    b = occ.addBox(0, 0, 0, 6, 2, 1)
    tools = []
    for xc in (1.25, 3.0, 4.75):
        r = occ.addRectangle(xc - 0.5, 0.4, -0.5, 1.0, 1.2, roundedRadius=0.2)
        tools += [d for d in occ.extrude([(2, r)], 0, 0, 2.0) if d[0] == 3]
    occ.cut([(3, b)], tools)


def tube_handle():
    # box 3 x 2 x 1.5 with a solid round handle fused on top: a segment of a
    # torus (centre-line radius 1, tube radius 0.3) in the plane y = 1,
    # centre (1.5, 1, 1.4), spanning -20..200 degrees so that both end discs
    # lie inside the box; one through-opening under the arch (genus 1)
    b = occ.addBox(0, 0, 0, 3, 2, 1.5)
    beta = math.radians(20)
    t = occ.addTorus(0, 0, 0, 1.0, 0.3, angle=math.pi + 2 * beta)
    occ.rotate([(3, t)], 0, 0, 0, 0, 0, 1, -beta)
    occ.rotate([(3, t)], 0, 0, 0, 1, 0, 0, math.pi / 2)   # xy plane -> xz plane
    occ.translate([(3, t)], 1.5, 1.0, 1.4)
    occ.fuse([(3, b)], [(3, t)])


# grille3: a fixed mesh size instead of the search.  Blossom recombination
# (Gmsh 4.8.4) is not deterministic on the small fillet faces (0.31 x 1) of
# the slots at most sizes (ties broken by memory addresses: different .msh
# from run to run at h = 0.5492, 0.545, 0.555, 0.6, 0.65, 0.7); at h = 0.55
# 20 runs with different environments gave the same .msh.  Below h = 0.5 the
# count jumps to ~2900 quads (over the 2500 wanted).
grille3.size = 0.55

flange4.target, flange4.genus, flange4.chi = 1500, [5], -4
grille3.target, grille3.genus, grille3.chi = 1500, [3], -2
tube_handle.target, tube_handle.genus, tube_handle.chi = 1800, [1], 0

# ---- added 24 Dec 2026, HELD OUT (see README): box_cavity, tank_two_cavities

def box_cavity():
    # box 4 x 3 x 2 with one box-shaped cavity 2 x 1.4 x 0.9 centred inside
    # (0.9, 0.8 and 0.55 of material on the x, y and z sides)
    a = occ.addBox(0, 0, 0, 4, 3, 2)
    b = occ.addBox(1.0, 0.8, 0.55, 2.0, 1.4, 0.9)
    occ.cut([(3, a)], [(3, b)])


def tank_two_cavities():
    # closed cylinder r 1.5, height 4, axis z, with two separate spherical
    # cavities r 0.6 centred on the axis at z = 1.1 and z = 2.9 (0.5 to the
    # end faces, 0.6 between the cavities, 0.9 to the side wall)
    a = occ.addCylinder(0, 0, 0, 0, 0, 4.0, 1.5)
    b = [occ.addSphere(0, 0, z, 0.6) for z in (1.1, 2.9)]
    occ.cut([(3, a)], [(3, t) for t in b])


box_cavity.target, box_cavity.genus, box_cavity.chi = 1500, [0, 0], 2
tank_two_cavities.target, tank_two_cavities.genus, tank_two_cavities.chi = 1500, [0, 0, 0], 3

SHAPES = [block_hole, ring, plate2, plate5, bracket_holes, hollow_sphere,
          solid_in_cavity, flange4, grille3, tube_handle, box_cavity,
          tank_two_cavities]


# ---------------------------------------------------------------- gmsh
def mesh_shape(fn, h, scale, msh):
    global occ, gmsh
    import gmsh as g
    gmsh = g
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add(fn.__name__)
        occ = gmsh.model.occ
        fn()
        occ.synchronize()
        vols = gmsh.model.getEntities(3)
        area = sum(occ.getMass(2, s[1]) for s in gmsh.model.getEntities(2))
        if h is None:
            h = scale * math.sqrt(4.0 * area / fn.target)
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        gmsh.option.setNumber("Mesh.RecombinationAlgorithm", 1)
        gmsh.option.setNumber("Mesh.RecombineAll", 1)
        gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 1)
        gmsh.option.setNumber("Mesh.MeshSizeMin", h)
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
        if getattr(fn, "inner_size", None):
            radius, frac = fn.inner_size
            f = gmsh.model.mesh.field.add("Ball")
            gmsh.model.mesh.field.setNumber(f, "Radius", radius)
            gmsh.model.mesh.field.setNumber(f, "VIn", frac * h)
            gmsh.model.mesh.field.setNumber(f, "VOut", h)
            gmsh.model.mesh.field.setAsBackgroundMesh(f)
            gmsh.option.setNumber("Mesh.MeshSizeMin", frac * h)
            gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
        gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
        gmsh.option.setNumber("Mesh.Binary", 0)
        gmsh.model.mesh.generate(2)
        gmsh.write(msh)
        return h, len(vols), area
    finally:
        gmsh.finalize()


def mesh_in_subprocess(name, h, msh):
    """Gmsh 4.8.4 sometimes segfaults: mesh in a child process; on a crash
    retry with a 3 % smaller size."""
    for k in range(8):
        f = 1.0 - 0.03 * k
        arg = ("auto*%r" % f) if h is None else repr(h * f)
        p = subprocess.run(["/usr/bin/python3", os.path.abspath(__file__),
                            "--one", name, arg, msh], capture_output=True, text=True)
        if p.returncode == 0:
            r = json.loads(p.stdout.strip().splitlines()[-1])
            r["gmsh_crashes"] = k
            return r
        print("  gmsh child for %s (h=%s) died with status %d: %s; retrying"
              % (name, arg, p.returncode, (p.stderr.strip().splitlines() or [""])[-1]),
              flush=True)
    raise RuntimeError("gmsh kept failing on " + name)


# ---------------------------------------------------------------- surfaces
def quadsurf(*args):
    p = subprocess.run(["/usr/bin/python3", QUADSURF] + list(args),
                       capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def read_off(path):
    toks = []
    for line in open(path):
        toks.extend(line.split("#", 1)[0].split())
    nv, nf = int(toks[1]), int(toks[2])
    i = 4
    pts = np.array(toks[i:i + 3 * nv], dtype=float).reshape(nv, 3)
    i += 3 * nv
    faces = []
    for _ in range(nf):
        k = int(toks[i])
        faces.append([int(x) for x in toks[i + 1:i + 1 + k]])
        i += 1 + k
    return pts, faces


def write_off(path, pts, faces):
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(pts), len(faces)))
        for p in pts:
            f.write("%.17g %.17g %.17g\n" % tuple(p))
        for q in faces:
            f.write("%d %s\n" % (len(q), " ".join(map(str, q))))


def components(faces):
    """Face index lists of the edge-connected components."""
    parent = list(range(len(faces)))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x
    first = {}
    for fi, f in enumerate(faces):
        for k in range(len(f)):
            e = frozenset((f[k], f[(k + 1) % len(f)]))
            if e in first:
                parent[find(fi)] = find(first[e])
            else:
                first[e] = fi
    comps = {}
    for fi in range(len(faces)):
        comps.setdefault(find(fi), []).append(fi)
    return sorted(comps.values(), key=len, reverse=True)


def tris(pts, faces):
    """(n, 3, 3) array of the triangles (fan) of the faces."""
    t = []
    for f in faces:
        for k in range(1, len(f) - 1):
            t.append((pts[f[0]], pts[f[k]], pts[f[k + 1]]))
    return np.array(t)


def signed_volume(pts, faces):
    t = tris(pts, faces)
    return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6.0)


def winding_number(pts, faces, q):
    """Generalized winding number of the closed surface about point q
    (about +-1 inside, 0 outside; sign from the orientation)."""
    t = tris(pts, faces) - q
    a, b, c = t[:, 0], t[:, 1], t[:, 2]
    la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
    num = np.einsum("ij,ij->i", a, np.cross(b, c))
    den = (la * lb * lc + np.einsum("ij,ij->i", a, b) * lc
           + np.einsum("ij,ij->i", b, c) * la + np.einsum("ij,ij->i", c, a) * lb)
    return float(2.0 * np.arctan2(num, den).sum() / (4.0 * math.pi))


def orient_nested(off):
    """Re-orient the components of OFF by nesting depth (see the docstring).
    Returns per component: faces, depth, signed volume after, flipped."""
    pts, faces = read_off(off)
    comps = components(faces)
    out = []
    for i, ci in enumerate(comps):
        cf = [faces[j] for j in ci]
        q = pts[cf[0][0]]
        depth = 0
        for k, ck in enumerate(comps):
            if k != i and abs(winding_number(pts, [faces[j] for j in ck], q)) > 0.5:
                depth += 1
        vol = signed_volume(pts, cf)
        flip = (vol > 0) != (depth % 2 == 0)
        if flip:
            for j in ci:
                faces[j] = faces[j][::-1]
        out.append({"faces": ci, "depth": depth, "flipped": flip})
    write_off(off, pts, faces)
    for c in out:
        c["signed_volume"] = signed_volume(pts, [faces[j] for j in c["faces"]])
    return pts, faces, out


def solids_of(comps, pts, faces):
    """Group components into solids: a component at even depth d bounds a
    solid together with the components at depth d+1 directly inside it."""
    solids = []
    for i, c in enumerate(comps):
        if c["depth"] % 2 == 0:
            members = [i]
            outer = [faces[j] for j in c["faces"]]
            for k, d in enumerate(comps):
                if d["depth"] == c["depth"] + 1 and \
                        abs(winding_number(pts, outer, pts[faces[d["faces"][0]][0]])) > 0.5:
                    members.append(k)
            solids.append(members)
    return solids


def describe(off, tmp):
    pts, faces, comps = orient_nested(off)
    rc, out, err = quadsurf("info", off)
    info = json.loads(out) if rc == 0 else {"error": err.strip()}
    per = []
    for i, c in enumerate(comps):
        cf = [faces[j] for j in c["faces"]]
        p = os.path.join(tmp, "comp%d.off" % i)
        write_off(p, pts, cf)
        rc, out, err = quadsurf("info", p)
        ci = json.loads(out) if rc == 0 else {"error": err.strip()}
        keep = {k: ci.get(k) for k in ("quads", "non_quads", "vertices", "edges",
                                       "boundary_edges", "nonmanifold_edges",
                                       "euler_characteristic", "genus",
                                       "even_quad_count", "self_intersection_quads")}
        keep.update(depth=c["depth"], signed_volume=c["signed_volume"],
                    flipped_after_convert=c["flipped"],
                    oriented=("outward (into the cavity)" if c["depth"] % 2
                              else "outward (away from the solid)"))
        per.append(keep)
    info["per_component"] = per
    sol = solids_of(comps, pts, faces)
    info["solids"] = [{"components": s, "quads": sum(per[k]["quads"] for k in s),
                       "even_quad_count": sum(per[k]["quads"] for k in s) % 2 == 0}
                      for s in sol]
    return info


MAX_ANGLE = 160.0   # wanted: largest quad corner angle (degrees)
MAX_FOLD = 40.0     # wanted: largest angle between the two triangles of a quad


def quality(pts, faces):
    P = pts[np.array(faces)]
    ang = []
    for k in range(4):
        a = P[:, (k - 1) % 4] - P[:, k]
        b = P[:, (k + 1) % 4] - P[:, k]
        c = np.einsum("ij,ij->i", a, b) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        ang.append(np.degrees(np.arccos(np.clip(c, -1, 1))))
    ang = np.array(ang)
    folds = []
    for d in (0, 1):   # both diagonals
        p0, p1, p2, p3 = (P[:, (d + k) % 4] for k in range(4))
        n1 = np.cross(p1 - p0, p2 - p0)
        n2 = np.cross(p2 - p0, p3 - p0)
        c = np.einsum("ij,ij->i", n1, n2) / np.linalg.norm(n1, axis=1) / np.linalg.norm(n2, axis=1)
        folds.append(np.degrees(np.arccos(np.clip(c, -1, 1))))
    fold = np.minimum(folds[0], folds[1])
    return {"min_angle": float(ang.min()), "max_angle": float(ang.max()),
            "max_fold": float(fold.max()),
            "quads_with_angle_outside_30_150": int(((ang.min(0) < 30) | (ang.max(0) > 150)).sum())}


def convert_describe(name, msh, off, tmp):
    rc, out, err = quadsurf("convert", msh, off)
    if rc != 0:
        raise RuntimeError("convert failed on %s: %s" % (name, err))
    info = describe(off, tmp)
    info["quality"] = quality(*read_off(off))
    return info


def main():
    names = sys.argv[1:]
    tmp = tempfile.mkdtemp(prefix="make_genus_")
    summary = {}
    try:
        for fn in SHAPES:
            if names and fn.__name__ not in names:
                continue
            name = fn.__name__
            msh = os.path.join(tmp, name + ".msh")
            off = os.path.join(OUT, name + ".off")
            fixed = getattr(fn, "size", None)   # grille3 only, see there
            h, crashes, cands = fixed, 0, []
            for it in range(16):
                r = mesh_in_subprocess(name, h, msh)
                h, nvol, area = r["h"], r["vols"], r["area"]
                crashes += r["gmsh_crashes"]
                info = convert_describe(name, msh, off, tmp)
                if fixed is not None:
                    break
                q = info.get("quads", 0)
                if abs(q - fn.target) <= 0.25 * fn.target:
                    even = (all(s["even_quad_count"] for s in info["solids"])
                            and all(c["even_quad_count"] for c in info["per_component"]))
                    good = (info["quality"]["max_angle"] <= MAX_ANGLE
                            and info["quality"]["max_fold"] <= MAX_FOLD)
                    cands.append(((even, good, -info["quality"]["max_angle"]), h))
                    if even and good:
                        break
                    h *= 0.985   # nudge the size, hoping for an even, better mesh
                else:
                    h *= math.sqrt(q / float(fn.target))
            else:
                if not cands:
                    raise RuntimeError("no mesh size for %s gave a quad count in range" % name)
                h = max(cands)[1]   # remesh the best in-range size
                r = mesh_in_subprocess(name, h, msh)
                info = convert_describe(name, msh, off, tmp)
            info["mesh_size"] = h
            info["volumes"] = nvol
            info["area"] = area
            info["gmsh_crashes_retried"] = crashes
            info["expected_genus_per_component"] = fn.genus
            info["expected_hex_mesh_euler_characteristic"] = fn.chi
            with open(os.path.join(OUT, name + ".info.json"), "w") as f:
                json.dump(info, f, indent=1)
            per = info["per_component"]
            ok = ("error" not in info and info["non_quads"] == 0
                  and info["boundary_edges"] == 0 and info["nonmanifold_edges"] == 0
                  and [c["genus"] for c in per] == fn.genus
                  and all(c["boundary_edges"] == 0 and c["nonmanifold_edges"] == 0
                          and c["even_quad_count"] for c in per)
                  and all((c["signed_volume"] < 0) == (c["depth"] % 2 == 1) for c in per))
            summary[name] = ok
            print("%-16s vols=%d h=%.4f quads=%s comps=%s genus=%s depth=%s vol=%s "
                  "flipped=%s even(solids)=%s selfint=%s angles=%.0f..%.0f fold=%.0f -> %s"
                  % (name, nvol, h, info.get("quads"), info.get("components"),
                     [c["genus"] for c in per], [c["depth"] for c in per],
                     ["%.3f" % c["signed_volume"] for c in per],
                     [c["flipped_after_convert"] for c in per],
                     [s["even_quad_count"] for s in info["solids"]],
                     [c["self_intersection_quads"] for c in per],
                     info["quality"]["min_angle"], info["quality"]["max_angle"],
                     info["quality"]["max_fold"],
                     "OK" if ok else "INVALID " + info.get("error", "")), flush=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return summary


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "--one":
        fn = {f.__name__: f for f in SHAPES}[sys.argv[2]]
        a = sys.argv[3]
        if a.startswith("auto*"):
            h, nvol, area = mesh_shape(fn, None, float(a[5:]), sys.argv[4])
        else:
            h, nvol, area = mesh_shape(fn, float(a), 1.0, sys.argv[4])
        print(json.dumps({"h": h, "vols": nvol, "area": area}))
    else:
        s = main()
        sys.exit(0 if all(s.values()) else 1)
