#!/usr/bin/python3
"""Round trip of the hex mesh writers through independent readers, and the
C++ scaled Jacobian against VTK's vtkMeshQuality (Verdict).

A randomly distorted block mesh (with inverted hexes and hexes with a
zero-length edge) is written here as legacy VTK, converted by the example
program hex_mesh_convert (from WW_BIN_DIR) to every format, read back with
VTK (vtkUnstructuredGridReader, vtkXMLUnstructuredGridReader) and meshio
(medit, gmsh, exodus; vtkExodusIIReader if meshio cannot read Exodus), and
compared exactly. Every missing reader or program is a failure, not a skip.

Blocks (Hex_mesh::block): a mesh of two disjoint blocks with the cell array
"block" (1, 2) is written by VTK's own writer, converted by hex_mesh_convert
(which keeps the blocks it reads) to every format, and the blocks are read
back independently: VTK's readers (the cell array "block" of .vtk and .vtu),
meshio (Gmsh physical tags and names, MEDIT references, Exodus element
blocks), netCDF4 (the Exodus file's num_el_blk, ids and names) and
vtkExodusIIReader.
Run with Debian's /usr/bin/python3 (python3-vtk9, python3-meshio, python3-netcdf4).
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

FAILURES = []


def check(cond, msg):
    if cond:
        print("ok   " + msg)
    else:
        print("FAIL " + msg)
        FAILURES.append(msg)


def block(nx, ny, nz):
    idx = lambda i, j, k: i + (nx + 1) * (j + (ny + 1) * k)
    pts = np.array([[i, j, k] for k in range(nz + 1) for j in range(ny + 1)
                    for i in range(nx + 1)], dtype=np.float64)
    hexes = []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                hexes.append([idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k),
                              idx(i, j + 1, k), idx(i, j, k + 1), idx(i + 1, j, k + 1),
                              idx(i + 1, j + 1, k + 1), idx(i, j + 1, k + 1)])
    surf = np.array([1 if (i in (0, nx) or j in (0, ny) or k in (0, nz)) else 0
                     for k in range(nz + 1) for j in range(ny + 1) for i in range(nx + 1)])
    return pts, np.array(hexes, dtype=np.int64), surf, idx


def distorted_mesh(seed=20260):
    rng = np.random.default_rng(seed)
    nx, ny, nz = 6, 5, 4
    P, H, S, idx = block(nx, ny, nz)
    scale = np.array([1.3, 0.7, 2.1])
    P = P * scale + rng.uniform(-0.35, 0.35, size=P.shape) * scale
    P += np.array([-3.25, 1e-3, 17.0])            # offsets, non-round digits
    P[idx(2, 2, 2)] = P[idx(4, 3, 3)] + [0.1, -0.2, 0.05]   # strongly inverted hexes
    P[idx(5, 1, 1)] = P[idx(5, 1, 2)]               # zero-length edge (Verdict: 1e30)
    P[idx(1, 4, 3)] *= 1.0 + 1e-13                  # tiny perturbation, many digits
    return P, H, S


def write_legacy_vtk(path, P, H, S):
    with open(path, "w") as f:
        f.write("# vtk DataFile Version 3.0\nroundtrip input\nASCII\nDATASET UNSTRUCTURED_GRID\n")
        f.write("POINTS %d double\n" % len(P))
        for p in P:
            f.write("%r %r %r\n" % (float(p[0]), float(p[1]), float(p[2])))
        f.write("CELLS %d %d\n" % (len(H), 9 * len(H)))
        for h in H:
            f.write("8 " + " ".join(str(int(v)) for v in h) + "\n")
        f.write("CELL_TYPES %d\n" % len(H))
        f.write("12\n" * len(H))
        f.write("POINT_DATA %d\nSCALARS on_surface int 1\nLOOKUP_TABLE default\n" % len(P))
        f.write("".join("%d\n" % s for s in S))


def vtk_grid(P, H):
    import vtk
    from vtkmodules.util import numpy_support as ns
    ug = vtk.vtkUnstructuredGrid()
    pts = vtk.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(P), deep=True))
    ug.SetPoints(pts)
    cells = vtk.vtkCellArray()
    conn = np.hstack([np.full((len(H), 1), 8, dtype=np.int64), H]).ravel()
    cells.SetCells(len(H), ns.numpy_to_vtkIdTypeArray(conn, deep=True))
    ug.SetCells(12, cells)
    return ug


def vtk_scaled_jacobian(P, H):
    import vtk
    from vtkmodules.util import numpy_support as ns
    q = vtk.vtkMeshQuality()
    q.SetInputData(vtk_grid(P, H))
    q.SetHexQualityMeasureToScaledJacobian()
    q.Update()
    return ns.vtk_to_numpy(q.GetOutput().GetCellData().GetArray("Quality")).astype(np.float64)


def ug_arrays(ug):
    from vtkmodules.util import numpy_support as ns
    pts = ns.vtk_to_numpy(ug.GetPoints().GetData()).astype(np.float64)
    types = [ug.GetCellType(c) for c in range(ug.GetNumberOfCells())]
    cells = np.array([[ug.GetCell(c).GetPointIds().GetId(i) for i in range(8)]
                      for c in range(ug.GetNumberOfCells())], dtype=np.int64)
    return pts, cells, types


def read_vtk_legacy(path):
    import vtk
    r = vtk.vtkUnstructuredGridReader()
    r.SetFileName(path)
    r.ReadAllScalarsOn()
    r.Update()
    ug = r.GetOutput()
    pts, cells, types = ug_arrays(ug)
    arr = ug.GetPointData().GetArray("on_surface")
    surf = None
    if arr is not None:
        surf = np.array([arr.GetValue(i) for i in range(arr.GetNumberOfTuples())])
    return pts, cells, types, surf


def read_vtu(path):
    import vtk
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    ug = r.GetOutput()
    pts, cells, types = ug_arrays(ug)
    arr = ug.GetPointData().GetArray("on_surface")
    surf = None if arr is None else np.array([arr.GetValue(i) for i in range(arr.GetNumberOfTuples())])
    return pts, cells, types, surf


def read_meshio(path, fmt):
    import meshio
    m = meshio.read(path, file_format=fmt)
    hexes = [c.data for c in m.cells if c.type == "hexahedron"]
    other = [c.type for c in m.cells if c.type != "hexahedron"]
    cells = np.vstack(hexes).astype(np.int64) if hexes else np.zeros((0, 8), np.int64)
    return np.asarray(m.points, dtype=np.float64), cells, other


def read_exodus(path):
    try:
        return read_meshio(path, "exodus") + ("meshio",)
    except Exception as e:  # fall back on VTK's reader
        print("meshio cannot read Exodus (%s), using vtkExodusIIReader" % e)
    return read_exodus_vtk(path)


def read_exodus_vtk(path):
    import vtk
    r = vtk.vtkExodusIIReader()
    r.SetFileName(path)
    r.UpdateInformation()
    r.SetAllArrayStatus(vtk.vtkExodusIIReader.ELEM_BLOCK, 1)
    r.GenerateGlobalNodeIdArrayOn()
    r.Update()
    mb = r.GetOutput()
    it = mb.NewIterator()
    it.InitTraversal()
    ug = it.GetCurrentDataObject()
    pts, cells, types = ug_arrays(ug)
    # the reader keeps only the nodes used by the block, renumbered: map back
    # through the (1-based) global node ids
    gid = ug.GetPointData().GetArray("GlobalNodeId")
    orig = np.array([gid.GetValue(i) - 1 for i in range(gid.GetNumberOfTuples())], dtype=np.int64)
    full = np.full((orig.max() + 1, 3), np.nan)
    full[orig] = pts
    return full, orig[cells], [t for t in types if t != 12], "vtkExodusIIReader"


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def two_block_mesh():
    """two disjoint blocks of short-decimal coordinates (exact in VTK's ASCII
    writer too): hexes of block 1 first, then those of block 2"""
    P1, H1, S1, _ = block(3, 2, 2)
    P2, H2, S2, _ = block(2, 1, 3)
    P1 = P1 * np.array([0.5, 0.25, 1.0]) + np.array([-2.5, 10.0, 0.125])
    P2 = P2 * np.array([0.75, 1.5, 0.5]) + np.array([4.0, -1.0, 2.0])
    P = np.vstack([P1, P2])
    H = np.vstack([H1, H2 + len(P1)])
    S = np.concatenate([S1, S2])
    B = np.array([1] * len(H1) + [2] * len(H2), dtype=np.int32)
    return P, H, S, B


def cell_array(ug, name):
    arr = ug.GetCellData().GetArray(name)
    if arr is None:
        return None
    return np.array([arr.GetValue(i) for i in range(arr.GetNumberOfTuples())])


def check_blocks(exe, d):
    """hex_mesh_convert keeps the blocks of a VTK-written .vtk, and every
    output carries them where independent readers find them"""
    import vtk
    import meshio
    from vtkmodules.util import numpy_support as ns
    P, H, S, B = two_block_mesh()
    ug = vtk_grid(P, H)
    arr = ns.numpy_to_vtk(B, deep=True)
    arr.SetName("block")
    ug.GetCellData().AddArray(arr)  # not the active scalars: VTK writes it as a FIELD array
    surf = ns.numpy_to_vtk(S.astype(np.int32), deep=True)
    surf.SetName("on_surface")
    ug.GetPointData().SetScalars(surf)
    src = os.path.join(d, "two_blocks.vtk")
    w = vtk.vtkUnstructuredGridWriter()
    w.SetFileName(src)
    w.SetInputData(ug)
    w.SetFileTypeToASCII()
    w.Write()
    # the same with `block` as the active cell scalars (SCALARS block int)
    ug2 = vtk_grid(P, H)
    arr2 = ns.numpy_to_vtk(B, deep=True)
    arr2.SetName("block")
    ug2.GetCellData().SetScalars(arr2)
    src2 = os.path.join(d, "two_blocks_scalars.vtk")
    w.SetFileName(src2)
    w.SetInputData(ug2)
    w.Write()
    with open(src) as f:
        check("FIELD" in f.read(), "VTK wrote the block array as a FIELD array")
    with open(src2) as f:
        check("SCALARS block" in f.read(), "VTK wrote the active block array as SCALARS")

    out = {}
    for name, source, extra in (("vtk", src, []), ("vtu", src, []), ("mesh", src, []), ("msh", src, []),
                                ("exo", src, []), ("sj.vtk", src, ["--with-sj"]), ("sj.vtu", src, ["--with-sj"]),
                                ("scalars.mesh", src2, [])):
        o = os.path.join(d, "two_blocks_out." + name)
        rc, log = run([exe, source, o] + extra)
        check(rc == 0 and os.path.isfile(o), "blocks: hex_mesh_convert -> .%s (rc %d)%s"
              % (name, rc, "" if rc == 0 else ": " + log.strip()))
        check("2 blocks: 1 (%d hexes) 2 (%d hexes)" % ((B == 1).sum(), (B == 2).sum()) in log,
              "blocks: hex_mesh_convert read 2 blocks from %s" % os.path.basename(source))
        out[name] = o
    if FAILURES:
        return

    def same(name, pts, cells):
        check(pts.shape == P.shape and np.array_equal(pts, P), "blocks: %s: points identical" % name)
        check(cells.shape == H.shape and np.array_equal(cells, H), "blocks: %s: hexes identical" % name)

    # VTK: the cell array `block` of .vtk and .vtu (with and without scaled_jacobian)
    for name in ("vtk", "sj.vtk", "vtu", "sj.vtu"):
        if name.endswith("vtk"):
            r = vtk.vtkUnstructuredGridReader()
            r.ReadAllScalarsOn()
        else:
            r = vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(out[name])
        r.Update()
        g = r.GetOutput()
        pts, cells, _ = ug_arrays(g)
        same(name, pts, cells)
        blk = cell_array(g, "block")
        check(blk is not None and np.array_equal(blk, B), "blocks: %s: VTK reads the cell array block" % name)
        if blk is not None:
            check(g.GetCellData().GetArray("block").GetDataType() == vtk.VTK_INT,
                  "blocks: %s: block is an int array" % name)
        sj = cell_array(g, "scaled_jacobian")
        check((sj is not None) == name.startswith("sj."), "blocks: %s: scaled_jacobian %s" % (
            name, "kept beside block" if name.startswith("sj.") else "absent"))
        if sj is not None:
            check(np.allclose(sj, vtk_scaled_jacobian(P, H), rtol=0, atol=1e-12),
                  "blocks: %s: scaled_jacobian values" % name)
        on = g.GetPointData().GetArray("on_surface")
        check(on is not None and np.array_equal(
            np.array([on.GetValue(i) for i in range(on.GetNumberOfTuples())]), S),
            "blocks: %s: on_surface kept" % name)

    # meshio: MEDIT references, Gmsh physical tags and names
    for name in ("mesh", "scalars.mesh"):
        m = meshio.read(out[name], file_format="medit")
        cells = np.vstack([c.data for c in m.cells if c.type == "hexahedron"]).astype(np.int64)
        same(name + " (meshio)", np.asarray(m.points, dtype=np.float64), cells)
        refs = m.cell_data.get("medit:ref")
        refs = None if refs is None else np.concatenate(
            [r for r, c in zip(refs, m.cells) if c.type == "hexahedron"])
        check(refs is not None and np.array_equal(refs, B), "blocks: %s: meshio reads the references = blocks" % name)
    m = meshio.read(out["msh"], file_format="gmsh")
    hexes = [(c.data, ph) for c, ph in zip(m.cells, m.cell_data.get("gmsh:physical", [])) if c.type == "hexahedron"]
    check(len(hexes) == 2, "blocks: msh: meshio finds 2 hexahedron blocks (%d)" % len(hexes))
    if hexes:
        cells = np.vstack([h[0] for h in hexes]).astype(np.int64)
        phys = np.concatenate([h[1] for h in hexes])
        same("msh (meshio)", np.asarray(m.points, dtype=np.float64), cells)
        check(np.array_equal(phys, B), "blocks: msh: gmsh:physical = blocks")
        geo = np.concatenate(m.cell_data.get("gmsh:geometrical", [np.array([])]))
        check(np.array_equal(geo, B), "blocks: msh: gmsh:geometrical (entity tags) = blocks")
    fd = {k: [int(x) for x in v] for k, v in m.field_data.items()}
    check(fd == {"block_1": [1, 3], "block_2": [2, 3]}, "blocks: msh: physical names %s" % fd)

    # Exodus: 2 element blocks (netCDF4, meshio, vtkExodusIIReader)
    import netCDF4
    with netCDF4.Dataset(out["exo"]) as nc:
        nblk = len(nc.dimensions["num_el_blk"])
        check(nblk == 2, "blocks: exo: num_el_blk = %d (netCDF4)" % nblk)
        ids = [int(x) for x in nc.variables["eb_prop1"][:]]
        check(ids == [1, 2], "blocks: exo: element block ids %s" % ids)
        names = ["".join(c.decode() for c in row if c) for row in nc.variables["eb_names"][:]]
        check(names == ["block_1", "block_2"], "blocks: exo: element block names %s" % names)
        sizes = [len(nc.dimensions["num_el_in_blk%d" % (i + 1)]) for i in range(nblk)]
        check(sizes == [int((B == 1).sum()), int((B == 2).sum())], "blocks: exo: block sizes %s" % sizes)
        emap = np.asarray(nc.variables["elem_num_map"][:]) if "elem_num_map" in nc.variables else None
        check(emap is not None and np.array_equal(emap, np.arange(1, len(H) + 1)),
              "blocks: exo: elem_num_map gives the mesh order")
    em = meshio.read(out["exo"], file_format="exodus")
    eh = [c.data for c in em.cells if c.type == "hexahedron"]
    check([len(c) for c in eh] == sizes, "blocks: exo: meshio reads 2 hexahedron blocks %s" % [len(c) for c in eh])
    if eh:
        same("exo (meshio)", np.asarray(em.points, dtype=np.float64), np.vstack(eh).astype(np.int64))
    r = vtk.vtkExodusIIReader()
    r.SetFileName(out["exo"])
    r.UpdateInformation()
    nb = r.GetNumberOfObjects(vtk.vtkExodusIIReader.ELEM_BLOCK)
    vnames = [r.GetObjectName(vtk.vtkExodusIIReader.ELEM_BLOCK, i) for i in range(nb)]
    vids = [r.GetObjectId(vtk.vtkExodusIIReader.ELEM_BLOCK, i) for i in range(nb)]
    check(nb == 2 and vids == [1, 2] and vnames == ["block_1", "block_2"],
          "blocks: exo: vtkExodusIIReader finds blocks %s named %s" % (vids, vnames))


def main():
    bin_dir = os.environ.get("WW_BIN_DIR")
    check(bin_dir is not None, "WW_BIN_DIR is set")
    if bin_dir is None:
        return 1
    exe = os.path.join(bin_dir, "hex_mesh_convert")
    check(os.path.isfile(exe), "hex_mesh_convert exists in WW_BIN_DIR (" + exe + ")")
    if FAILURES:
        return 1
    for mod in ("vtk", "meshio"):
        try:
            __import__(mod)
            check(True, "python module %s" % mod)
        except ImportError as e:
            check(False, "python module %s: %s" % (mod, e))
    if FAILURES:
        return 1

    P, H, S = distorted_mesh()
    with tempfile.TemporaryDirectory(prefix="ww-roundtrip-") as d:
        src = os.path.join(d, "distorted.vtk")
        write_legacy_vtk(src, P, H, S)
        qjson = os.path.join(d, "quality.json")
        outputs = {}
        for ext in ("vtk", "vtu", "mesh", "msh", "exo"):
            out = os.path.join(d, "out." + ext)
            args = [exe, src, out] + (["--quality-json", qjson] if ext == "vtk" else [])
            rc, log = run(args)
            check(rc == 0 and os.path.isfile(out), "hex_mesh_convert -> .%s (rc %d)%s"
                  % (ext, rc, "" if rc == 0 else ": " + log.strip()))
            outputs[ext] = out
        left = [f for f in os.listdir(d) if ".ww-tmp-" in f]
        check(not left, "no temporary files left behind: %s" % left)
        if FAILURES:
            return 1

        def same(name, pts, cells, ref=P):
            check(pts.shape == ref.shape and np.array_equal(pts, ref),
                  "%s: points identical (max diff %s)" % (
                      name, np.abs(pts - ref).max() if pts.shape == ref.shape else pts.shape))
            check(cells.shape == H.shape and np.array_equal(cells, H), "%s: hexes identical" % name)

        pts, cells, types, surf = read_vtk_legacy(outputs["vtk"])
        same("vtk (vtkUnstructuredGridReader)", pts, cells)
        check(set(types) == {12}, "vtk: all cells VTK_HEXAHEDRON")
        check(surf is not None and np.array_equal(surf, S), "vtk: on_surface point data kept")
        pts, cells, types, surf = read_vtu(outputs["vtu"])
        same("vtu (vtkXMLUnstructuredGridReader)", pts, cells)
        check(set(types) == {12}, "vtu: all cells VTK_HEXAHEDRON")
        check(surf is not None and np.array_equal(surf, S), "vtu: on_surface point data kept")
        pts, cells, other = read_meshio(outputs["mesh"], "medit")
        same("mesh (meshio medit)", pts, cells)
        check(not other, "mesh: only hexahedra")
        pts, cells, other = read_meshio(outputs["msh"], "gmsh")
        same("msh (meshio gmsh 4.1)", pts, cells)
        check(not other, "msh: only hexahedra")
        pts, cells, other, how = read_exodus(outputs["exo"])
        same("exo (%s)" % how, pts, cells)
        check(not other, "exo: only hexahedra")
        # VTK 9.1's Exodus reader returns float32 points although the file
        # holds doubles (meshio above checks the doubles exactly)
        pts, cells, other, how = read_exodus_vtk(outputs["exo"])
        same("exo (%s, float32 points)" % how, pts, cells,
             ref=P.astype(np.float32).astype(np.float64))

        # C++ reader on a file written by VTK's own writer (file version 5.1)
        import vtk
        w = vtk.vtkUnstructuredGridWriter()
        vsrc = os.path.join(d, "by_vtk.vtk")
        w.SetFileName(vsrc)
        w.SetInputData(vtk_grid(P, H))
        w.SetFileTypeToASCII()
        w.Write()
        vout = os.path.join(d, "by_vtk_out.vtu")
        rc, log = run([exe, vsrc, vout])
        check(rc == 0, "hex_mesh_convert reads a VTK-9-written legacy file" + ("" if rc == 0 else ": " + log))
        if rc == 0:
            pts, cells, _, _ = read_vtu(vout)
            # VTK's ASCII writer prints with limited precision: compare to it, not to P
            vpts, vcells, _, _ = read_vtk_legacy(vsrc)
            check(np.array_equal(pts, vpts) and np.array_equal(cells, vcells),
                  "VTK-written file converted exactly")

        # scaled Jacobian: C++ (JSON) vs vtkMeshQuality
        with open(qjson) as f:
            q = json.load(f)
        sj_cpp = np.array(q["sj"], dtype=np.float64)
        sj_vtk = vtk_scaled_jacobian(P, H)
        check(len(sj_cpp) == len(H), "one scaled Jacobian per hex in the JSON")
        if len(sj_cpp) == len(H):
            diff = np.abs(sj_cpp - sj_vtk)
            print("max |C++ sj - VTK sj| = %.3e over %d hexes (%d with sj < 0, %d degenerate = 1e30)"
                  % (diff.max(), len(H), int((sj_vtk < 0).sum()), int((sj_vtk >= 1e29).sum())))
            check(diff.max() <= 1e-12, "C++ scaled Jacobian agrees with vtkMeshQuality to 1e-12")
            check((sj_vtk < 0).sum() >= 3, "the test mesh has inverted hexes")
            check((sj_vtk >= 1e29).sum() >= 1, "the test mesh has hexes with a zero-length edge")
            check((sj_vtk > 0.3).sum() >= len(H) // 2, "the test mesh has many fair hexes")
            check(q["sj_min"] == sj_vtk.min(), "sj_min agrees")
            # inverted = a corner Jacobian <= 0 or sj <= 0 (hexcheck's criterion)
            X = P[H]
            corners = ((0, 1, 3, 4), (1, 2, 0, 5), (2, 3, 1, 6), (3, 0, 2, 7),
                       (4, 7, 5, 0), (5, 4, 6, 1), (6, 5, 7, 2), (7, 6, 4, 3))
            det = np.stack([np.einsum("ij,ij->i", np.cross(X[:, a] - X[:, c], X[:, b] - X[:, c]),
                                      X[:, e] - X[:, c]) for c, a, b, e in corners], axis=1)
            inv = int(((det.min(axis=1) <= 0) | (sj_vtk <= 0)).sum())
            check(q["inverted"] == inv, "inverted count %d agrees with numpy/VTK (%d)" % (q["inverted"], inv))
        # many independent hexes with random corners (most of them tangled)
        rng = np.random.default_rng(7)
        base = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                         [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=np.float64)
        n = 2000
        amp = rng.uniform(0.0, 0.9, size=(n, 1, 1))
        RP = (base[None] + amp * rng.uniform(-1, 1, size=(n, 8, 3))) * rng.uniform(1e-3, 1e3, size=(n, 1, 1))
        RP = RP.reshape(-1, 3)
        RH = np.arange(8 * n, dtype=np.int64).reshape(n, 8)
        rsrc = os.path.join(d, "random.vtk")
        write_legacy_vtk(rsrc, RP, RH, np.zeros(len(RP), dtype=int))
        rjson = os.path.join(d, "random.json")
        rc, log = run([exe, rsrc, os.path.join(d, "random.mesh"), "--quality-json", rjson])
        check(rc == 0, "hex_mesh_convert on random hexes" + ("" if rc == 0 else ": " + log))
        if rc == 0:
            with open(rjson) as f:
                rq = json.load(f)
            r_cpp = np.array(rq["sj"], dtype=np.float64)
            r_vtk = vtk_scaled_jacobian(RP, RH)
            rdiff = np.abs(r_cpp - r_vtk).max()
            print("random hexes: max |C++ sj - VTK sj| = %.3e over %d hexes (%d with sj < 0)"
                  % (rdiff, n, int((r_vtk < 0).sum())))
            check(rdiff <= 1e-12, "random hexes: C++ scaled Jacobian agrees with vtkMeshQuality to 1e-12")
            check((r_vtk < 0).sum() > n // 10, "random hexes: many are inverted")
        # one block: no block array anywhere (the files are what they were before blocks)
        for ext in ("vtk", "vtu", "msh"):
            with open(outputs[ext]) as f:
                check("block" not in f.read(), "one block: no 'block' in the .%s output" % ext)
        with open(outputs["mesh"]) as f:
            lines = f.read().split("Hexahedra\n", 1)[1].splitlines()[1:1 + len(H)]
        check(all(l.split()[-1] == "0" for l in lines), "one block: MEDIT hexahedron references 0")
        import netCDF4
        with netCDF4.Dataset(outputs["exo"]) as nc:
            check(len(nc.dimensions["num_el_blk"]) == 1 and int(nc.variables["eb_prop1"][0]) == 1
                  and "elem_num_map" not in nc.variables, "one block: one Exodus element block of id 1, no map")
        check_blocks(exe, d)
    return 1 if FAILURES else 0


if __name__ == "__main__":
    rc = main()
    print("%d failure(s)" % len(FAILURES))
    sys.exit(rc)
