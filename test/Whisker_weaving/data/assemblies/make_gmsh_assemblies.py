#!/usr/bin/python3
"""Assemblies meshed by Gmsh (python3-gmsh, OpenCASCADE): several volumes
made conformal by BooleanFragments, their surfaces meshed as one quad
surface complex (each shared face once) and written as Gmsh 4.1 .msh.

  gmsh_two_boxes.msh    two boxes sharing a face (transfinite: structured quads)
  gmsh_box_row.msh      three boxes of different sizes in a row (transfinite)
  gmsh_plate_pin.msh    a cylinder through a plate (4 volumes: the plate and
                        the pin's three pieces), unstructured quads whose
                        loops self-intersect
  gmsh_cylinder_potting.msh
                        a cylinder inside a potting box (2 volumes; the
                        cylinder's surface is the potting's cavity wall),
                        unstructured quads whose loops self-intersect
  gmsh_two_boxes_free.msh
                        two boxes sharing a face, unstructured quads whose
                        loops self-intersect (on the interface too)
  gmsh_box_cylinder.msh a cylinder standing on a box (its base disc is part
                        of the box's top face), unstructured quads
  gmsh_box_cut.msh, gmsh_box_cut_binary.msh
                        a box cut in two by a larger rectangle, ASCII and
                        binary: the rectangle's frame outside the box bounds
                        no volume (left out by the readers, from $Entities)
  gmsh_l_pair.msh       a box standing on one end of a longer box, flush on
                        three sides, unstructured quads: every
                        self-intersection is on the interface, and only a
                        collapse away from it, merging two loops there,
                        lets the collapses that follow split them apart
"""
import os
import gmsh

here = os.path.dirname(os.path.abspath(__file__))

def mesh_surfaces(path, structured, size=0.25):
    """transfinite curves and surfaces (structured quads) when `structured`"""
    m = gmsh.model
    m.occ.synchronize()
    if structured:
        for dim, tag in m.getEntities(1):
            lo = m.getBoundingBox(dim, tag)
            length = max(abs(lo[3] - lo[0]), abs(lo[4] - lo[1]), abs(lo[5] - lo[2]))
            m.mesh.setTransfiniteCurve(tag, max(2, int(round(length / size)) + 1))
        for dim, tag in m.getEntities(2):
            m.mesh.setTransfiniteSurface(tag)
    gmsh.option.setNumber("Mesh.RecombineAll", 1)
    gmsh.option.setNumber("Mesh.Algorithm", 8)  # Frontal-Delaunay for quads
    gmsh.option.setNumber("Mesh.MeshSizeMax", size)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.SaveAll", 1)
    m.mesh.generate(2)
    gmsh.write(path)

def build(name, make, structured):
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add(name)
    make(gmsh.model.occ)
    mesh_surfaces(os.path.join(here, name + ".msh"), structured)
    gmsh.finalize()

def two_boxes(occ):
    a = occ.addBox(0, 0, 0, 1, 1, 1)
    b = occ.addBox(1, 0, 0, 1, 1, 1)
    occ.fragment([(3, a)], [(3, b)])

def box_row(occ):
    a = occ.addBox(0, 0, 0, 1, 1, 0.5)
    b = occ.addBox(1, 0, 0, 0.5, 1, 0.5)
    c = occ.addBox(1.5, 0, 0, 1, 1, 0.5)
    occ.fragment([(3, a)], [(3, b), (3, c)])

def plate_pin(occ):
    plate = occ.addBox(-1, -1, 0, 2, 2, 0.4)
    pin = occ.addCylinder(0, 0, -0.5, 0, 0, 1.4, 0.3)
    occ.fragment([(3, plate)], [(3, pin)])

def cylinder_potting(occ):
    box = occ.addBox(-1, -1, -1, 2, 2, 2)
    pin = occ.addCylinder(0, 0, -0.5, 0, 0, 1.0, 0.4)
    occ.fragment([(3, box)], [(3, pin)])

def unstructured_surfaces(name, make, size, folder=here):
    """The surfaces of the volumes `make` builds, as NAME.msh in `folder`
    (returned): Frontal-Delaunay triangles recombined, then one subdivision
    step, all quads (Gmsh 4.8.4's Frontal-Delaunay for quads, algorithm 8,
    crashes on the plate and pin). benchmark/Whisker_weaving/
    assemblies_table.py makes its held-out assemblies with it."""
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add(name)
    make(gmsh.model.occ)
    gmsh.model.occ.synchronize()
    return write_unstructured_quads(os.path.join(folder, name + ".msh"), {"Mesh.MeshSizeMax": size})

def write_unstructured_quads(path, options):
    """Meshes the surfaces of the open Gmsh model (Frontal-Delaunay
    triangles recombined, one subdivision step, with `options` on top),
    writes them to `path` (Gmsh 4.1) and closes Gmsh; returns `path`."""
    for name, value in [("Mesh.RecombineAll", 1), ("Mesh.Algorithm", 6), ("Mesh.SubdivisionAlgorithm", 1),
                        ("Mesh.MshFileVersion", 4.1)] + list(options.items()):
        gmsh.option.setNumber(name, value)
    gmsh.model.mesh.generate(2)
    gmsh.write(path)
    gmsh.finalize()
    return path

def box_cylinder(occ):
    box = occ.addBox(-1, -1, 0, 2, 2, 0.6)
    pin = occ.addCylinder(0, 0, 0.6, 0, 0, 0.8, 0.5)
    occ.fragment([(3, box)], [(3, pin)])

def box_cut(binary):
    """A box cut in two by a rectangle larger than it (BooleanFragments of a
    volume and a surface): the rectangle's frame outside the box stays, a
    surface bounding no volume (the readers leave it out, by $Entities);
    transfinite quads on the box, unstructured ones on the frame. ASCII
    gmsh_box_cut.msh, binary gmsh_box_cut_binary.msh."""
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("box_cut")
    occ = gmsh.model.occ
    box = occ.addBox(0, 0, 0, 2, 1, 1)
    cut = occ.addRectangle(-0.5, -0.5, 0.5, 3, 2)
    occ.fragment([(3, box)], [(2, cut)])
    occ.synchronize()
    m = gmsh.model
    for dim, tag in m.getEntities(1):
        lo = m.getBoundingBox(dim, tag)
        length = max(abs(lo[3] - lo[0]), abs(lo[4] - lo[1]), abs(lo[5] - lo[2]))
        m.mesh.setTransfiniteCurve(tag, max(2, int(round(length / 0.25)) + 1))
    for dim, tag in m.getEntities(2):
        if len(m.getBoundary([(dim, tag)], oriented=False)) == 4:
            m.mesh.setTransfiniteSurface(tag)
    gmsh.option.setNumber("Mesh.RecombineAll", 1)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.Binary", 1 if binary else 0)
    gmsh.model.mesh.generate(2)
    gmsh.write(os.path.join(here, "gmsh_box_cut" + ("_binary" if binary else "") + ".msh"))
    gmsh.finalize()


# Made by benchmark/Whisker_weaving/assemblies_table.py at each run: TUNED
# (held out at first; a table run showed each one failing, and the change
# that meshes it was found on it) and HELD_OUT (no test or tuning used them)
def cyl_stack(occ):
    a = occ.addCylinder(0, 0, 0, 0, 0, 1, 1.0)
    b = occ.addCylinder(0, 0, 1, 0, 0, 0.8, 0.6)
    occ.fragment([(3, a)], [(3, b)])

def box_tower(occ):
    a = occ.addBox(0, 0, 0, 2, 2, 0.5)
    b = occ.addBox(0, 0, 0.5, 2, 2, 0.5)
    c = occ.addBox(0, 0, 1.0, 2, 2, 0.7)
    occ.fragment([(3, a)], [(3, b), (3, c)])

def box_boss(occ):
    a = occ.addBox(0, 0, 0, 2, 1.5, 0.6)
    b = occ.addBox(0.5, 0.4, 0.6, 0.8, 0.7, 0.7)
    occ.fragment([(3, a)], [(3, b)])

def l_pair(occ):
    a = occ.addBox(0, 0, 0, 2, 0.8, 0.8)
    b = occ.addBox(0, 0, 0.8, 0.8, 0.8, 1.5)
    occ.fragment([(3, a)], [(3, b)])

def sphere_cap(occ):
    s = occ.addSphere(0, 0, 0, 1)
    b = occ.addBox(-2, -2, -2, 4, 4, 2.5)
    occ.fragment([(3, s)], [(3, b)])
    occ.synchronize()
    for dim, tag in occ.getEntities(3):
        if occ.getBoundingBox(dim, tag)[3] > 1.5:  # the box around the sphere
            occ.remove([(dim, tag)], recursive=True)


def blind_pin(occ):
    box = occ.addBox(-1, -1, 0, 2, 2, 0.8)
    pin = occ.addCylinder(0, 0, 0.4, 0, 0, 0.9, 0.3)
    occ.fragment([(3, box)], [(3, pin)])

def t_joint(occ):
    a = occ.addBox(0, 0, 0, 3, 1, 0.6)
    b = occ.addBox(1, 0, 0.6, 1, 1, 1.2)
    occ.fragment([(3, a)], [(3, b)])

def plate_on_blocks(occ):
    a = occ.addBox(0, 0, 0, 0.8, 1.2, 0.7)
    b = occ.addBox(1.7, 0, 0, 0.8, 1.2, 0.7)
    c = occ.addBox(-0.2, -0.2, 0.7, 2.9, 1.6, 0.4)
    occ.fragment([(3, c)], [(3, a), (3, b)])


# Used to build the joint simplification (a table run showed each failing;
# the step that meshes it was found on it)
# (l_pair too: it is gmsh_l_pair.msh of the test data)
TUNED = [("cyl_stack", cyl_stack, 0.3), ("box_tower", box_tower, 0.35), ("box_boss", box_boss, 0.25),
         ("sphere_cap", sphere_cap, 0.3)]
# Held out: made at each table run, looked at by no one before it
HELD_OUT = [("blind_pin", blind_pin, 0.3), ("t_joint", t_joint, 0.3), ("plate_on_blocks", plate_on_blocks, 0.3)]


# Gmsh's own multi-volume demos (package gmsh-doc), when installed
GMSH_DOC = "/usr/share/doc/gmsh-doc/doc/gmsh"
DEMOS = [("compsolid", "demos/boolean/compsolid.geo", 0.2), ("compsolid2", "demos/boolean/compsolid2.geo", 0.2),
         ("simple5", "demos/boolean/simple5.geo", 0.12), ("t16", "tutorial/t16.geo", 0.1)]

def demo_surfaces(name, geo, size, folder=here):
    """The surfaces of Gmsh demo `geo` (a path under GMSH_DOC) meshed as
    unstructured_surfaces() does but with Gmsh's simple recombination, every
    mesh size set to `size` (the demos' own point sizes ignored), as NAME.msh in `folder` (returned); None when
    gmsh-doc is not installed."""
    path = os.path.join(GMSH_DOC, geo)
    if not os.path.exists(path):
        return None
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.open(path)
    return write_unstructured_quads(os.path.join(folder, name + ".msh"), {
        "Mesh.MeshSizeFromPoints": 0, "Mesh.MeshSizeExtendFromBoundary": 0, "Mesh.MeshSizeMin": size,
        "Mesh.MeshSizeMax": size,
        "Mesh.SaveAll": 1,  # the demos' physical groups would keep only volumes
        "Mesh.RecombinationAlgorithm": 0})  # Blossom fails on t16's small spheres


def main():
    import sys
    which = sys.argv[1:] or ["two_boxes", "box_row", "plate_pin", "cylinder_potting", "two_boxes_free", "box_cylinder",
                             "l_pair", "box_cut"]
    if "two_boxes" in which: build("gmsh_two_boxes", two_boxes, True)
    if "box_row" in which: build("gmsh_box_row", box_row, True)
    if "plate_pin" in which: unstructured_surfaces("gmsh_plate_pin", plate_pin, 0.25)
    if "cylinder_potting" in which: unstructured_surfaces("gmsh_cylinder_potting", cylinder_potting, 0.4)
    if "two_boxes_free" in which: unstructured_surfaces("gmsh_two_boxes_free", two_boxes, 0.45)
    if "box_cylinder" in which: unstructured_surfaces("gmsh_box_cylinder", box_cylinder, 0.45)
    if "l_pair" in which: unstructured_surfaces("gmsh_l_pair", l_pair, 0.3)
    if "box_cut" in which:
        box_cut(False)
        box_cut(True)


if __name__ == "__main__":
    main()
