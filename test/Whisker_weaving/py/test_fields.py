#!/usr/bin/python3
"""Cell data ("fields") in every hex mesh output that can carry them, and the
Exodus II sets (issue 25), checked with independent readers.

* whisker_weave (WW_BIN_DIR) meshes data/corpus/good/box_2x2x2.off and
  bent_pipe.off into .vtu, .vtk, .msh and .exo. The VTK files are read with
  VTK's own readers (vtkXMLUnstructuredGridReader, vtkUnstructuredGridReader):
  the cell arrays scaled_jacobian, condition and origin must be there, one
  value per cell, scaled_jacobian equal to vtkMeshQuality's HexScaledJacobian
  and condition to its HexCondition (Verdict, as ParaView shows them), origin
  a Hex_origin value 1..6. The .msh is read with Gmsh's own Python API (one
  post-processing view per $ElementData, by element tag) and with meshio.
  The .exo is read with netCDF4: the side set "boundary" must be exactly the
  faces used by one element (found here from the connectivity, with the
  Exodus HEX8 side table), the node set "boundary" exactly their nodes, both
  as large as the boundary surface (--surface-out), and the element
  variables equal to vtkMeshQuality on the Exodus file's own elements;
  vtkExodusIIReader (ParaView's reader) must offer the variables and sets.
* Two blocks that share faces, written with VTK's own legacy writer (cell
  arrays block and origin) and converted by hex_mesh_convert (WW_BIN_DIR):
  the Exodus interface side set "interface_1_2", the origin element variable
  through the element number map, and the .msh/.vtu block and origin arrays.
* The same input gives the same bytes (.msh, .exo).

Every missing reader or program is a failure, not a skip. Run with Debian's
/usr/bin/python3 (python3-vtk9, python3-netcdf4, python3-meshio, python3-gmsh).
"""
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
    return cond


# Exodus II HEX8 sides, 1-based nodes (Exodus II manual): side s = nodes EXO_SIDES[s - 1]
EXO_SIDES = ((1, 2, 6, 5), (2, 3, 7, 6), (3, 4, 8, 7), (1, 5, 8, 4), (1, 4, 3, 2), (5, 6, 7, 8))


def run(exe, args, cwd, timeout=900):
    try:
        p = subprocess.run([exe] + list(args), cwd=cwd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, "timed out"
    return p.returncode, p.stdout + p.stderr


def read_off_counts(path):
    with open(path) as f:
        toks = f.read().split()
    assert toks[0] == "OFF"
    return int(toks[1]), int(toks[2])  # vertices, faces


def vtk_grid(path):
    import vtk
    r = vtk.vtkXMLUnstructuredGridReader() if path.endswith(".vtu") else vtk.vtkUnstructuredGridReader()
    r.SetFileName(path)
    if not path.endswith(".vtu"):
        r.ReadAllScalarsOn()
        r.ReadAllFieldsOn()
    r.Update()
    return r.GetOutput()


def cell_array(grid, name):
    from vtkmodules.util import numpy_support as ns
    a = grid.GetCellData().GetArray(name)
    return None if a is None else (ns.vtk_to_numpy(a).astype(np.float64), a.GetDataType())


def vtk_quality(P, H, measure):
    """vtkMeshQuality's hex `measure` ("ScaledJacobian", "Condition") of hexes H (n x 8, 0-based) on points P"""
    import vtk
    from vtkmodules.util import numpy_support as ns
    pts = vtk.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(P, dtype=np.float64), deep=True))
    g = vtk.vtkUnstructuredGrid()
    g.SetPoints(pts)
    for h in H:
        g.InsertNextCell(vtk.VTK_HEXAHEDRON, 8, [int(x) for x in h])
    q = vtk.vtkMeshQuality()
    q.SetInputData(g)
    getattr(q, "SetHexQualityMeasureTo" + measure)()
    q.Update()
    return ns.vtk_to_numpy(q.GetOutput().GetCellData().GetArray("Quality")).astype(np.float64)


def grid_arrays(grid):
    from vtkmodules.util import numpy_support as ns
    P = ns.vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    H = ns.vtk_to_numpy(grid.GetCells().GetData()).reshape(-1, 9)[:, 1:]
    return P, H


def check_vtk_fields(tag, path, expect_origin=True):
    """the cell arrays of a .vtk/.vtu against vtkMeshQuality; returns {name: values}"""
    import vtk
    g = vtk_grid(path)
    n = g.GetNumberOfCells()
    check(n > 0, "%s: %d cells" % (tag, n))
    P, H = grid_arrays(g)
    out = {}
    for name, vtype in (("scaled_jacobian", vtk.VTK_DOUBLE), ("condition", vtk.VTK_DOUBLE),
                        ("origin", vtk.VTK_UNSIGNED_CHAR)):
        a = cell_array(g, name)
        if name == "origin" and not expect_origin:
            check(a is None, "%s: no origin array" % tag)
            continue
        if not check(a is not None, "%s: cell array %s" % (tag, name)):
            continue
        check(len(a[0]) == n, "%s: %s has %d values for %d cells" % (tag, name, len(a[0]), n))
        check(a[1] == vtype, "%s: %s has VTK type %d (expected %d)" % (tag, name, a[1], vtype))
        out[name] = a[0]
    if "scaled_jacobian" in out:
        s = g.GetCellData().GetScalars()
        check(s is not None and s.GetName() == "scaled_jacobian", "%s: scaled_jacobian is the active scalars" % tag)
        ref = vtk_quality(P, H, "ScaledJacobian")
        d = np.abs(out["scaled_jacobian"] - ref).max()
        check(d <= 1e-12, "%s: scaled_jacobian = vtkMeshQuality HexScaledJacobian (max diff %.2e)" % (tag, d))
    if "condition" in out:
        ref = vtk_quality(P, H, "Condition")
        d = (np.abs(out["condition"] - ref) / np.maximum(1, np.abs(ref))).max()
        check(d <= 1e-12, "%s: condition = vtkMeshQuality HexCondition (max rel diff %.2e)" % (tag, d))
        check(np.all(np.isfinite(out["condition"])) and out["condition"].min() >= 1 - 1e-12,
              "%s: condition finite, >= 1 (min %.6g, max %.6g)" % (tag, out["condition"].min(),
                                                                  out["condition"].max()))
    if "origin" in out:
        o = out["origin"]
        check(set(np.unique(o).tolist()) <= {1, 2, 3, 4, 5, 6}, "%s: origin values %s in 1..6" % (tag, np.unique(o)))
    return out


def gmsh_views(path):
    """{view name: {element tag: value}} of a .msh, read by Gmsh's own API"""
    import gmsh
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(path)
        views = {}
        for t in gmsh.view.getTags():
            name = gmsh.option.getString("View[%d].Name" % gmsh.view.getIndex(t))
            dt, tags, data, time, ncomp = gmsh.view.getModelData(t, 0)
            check(dt == "ElementData" and ncomp == 1 and time == 0,
                  "%s: view %s is ElementData, 1 component, time 0" % (os.path.basename(path), name))
            views[name] = {int(a): float(b[0]) for a, b in zip(tags, data)}
        return views
    finally:
        gmsh.finalize()


def check_msh_fields(tag, path, expected):
    """the $ElementData of a .msh (by element tag = mesh index + 1) against `expected` {name: values by mesh index}"""
    views = gmsh_views(path)
    check(sorted(views) == sorted(expected), "%s: gmsh views %s = %s" % (tag, sorted(views), sorted(expected)))
    for name, vals in expected.items():
        v = views.get(name, {})
        got = np.array([v.get(i + 1, np.nan) for i in range(len(vals))])
        check(len(v) == len(vals) and np.array_equal(got, np.asarray(vals, dtype=np.float64)),
              "%s: gmsh view %s = the .vtu values (%d elements)" % (tag, name, len(v)))
    import meshio
    m = meshio.read(path, file_format="gmsh")
    for name, vals in expected.items():
        cd = m.cell_data.get(name)
        ok = cd is not None and len(np.concatenate(cd)) == len(vals)
        check(ok, "%s: meshio reads the cell data %s" % (tag, name))


def exodus_faces(conn):
    """{sorted node tuple: [(element 1-based, side)]} of HEX8 connectivity (n x 8, 1-based)"""
    faces = {}
    for e, c in enumerate(conn):
        for s, loc in enumerate(EXO_SIDES):
            k = tuple(sorted(int(c[i - 1]) for i in loc))
            faces.setdefault(k, []).append((e + 1, s + 1))
    return faces


def outward(P, c, s):
    """(face centre - element centre) . Newell normal of side s (1-based) of an element of nodes c (1-based)"""
    q = [P[int(c[i - 1]) - 1] for i in EXO_SIDES[s - 1]]
    n = np.zeros(3)
    for i in range(4):
        a, b = q[i], q[(i + 1) % 4]
        n += np.array([(a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1])])
    return float(np.dot(np.mean(q, axis=0) - P[np.asarray(c, dtype=int) - 1].mean(axis=0), n))


def read_exodus(path):
    import netCDF4
    from netCDF4 import chartostring
    r = {}
    with netCDF4.Dataset(path) as nc:
        v = nc.variables
        dims = nc.dimensions
        nb = len(dims["num_el_blk"])
        r["block_ids"] = [int(x) for x in v["eb_prop1"][:]]
        conn, blk = [], []
        for k in range(nb):
            c = np.asarray(v["connect%d" % (k + 1)][:], dtype=np.int64)
            conn.append(c)
            blk += [r["block_ids"][k]] * len(c)
        r["conn"] = np.vstack(conn)
        r["block_of"] = np.array(blk)
        r["points"] = np.stack([np.asarray(v["coord" + a][:], dtype=np.float64) for a in "xyz"], axis=1)
        r["map"] = np.asarray(v["elem_num_map"][:], dtype=np.int64) if "elem_num_map" in v else None
        nss = len(dims["num_side_sets"]) if "num_side_sets" in dims else 0
        nns = len(dims["num_node_sets"]) if "num_node_sets" in dims else 0
        r["ss_ids"] = [int(x) for x in v["ss_prop1"][:]] if nss else []
        r["ss_names"] = [str(s) for s in chartostring(v["ss_names"][:])] if nss else []
        r["ns_ids"] = [int(x) for x in v["ns_prop1"][:]] if nns else []
        r["ns_names"] = [str(s) for s in chartostring(v["ns_names"][:])] if nns else []
        r["sides"] = [list(zip(np.asarray(v["elem_ss%d" % (k + 1)][:]).tolist(),
                               np.asarray(v["side_ss%d" % (k + 1)][:]).tolist())) for k in range(nss)]
        r["nodes"] = [np.asarray(v["node_ns%d" % (k + 1)][:]).tolist() for k in range(nns)]
        nv = len(dims["num_elem_var"]) if "num_elem_var" in dims else 0
        r["vars"] = [str(s) for s in chartostring(v["name_elem_var"][:])] if nv else []
        r["times"] = np.asarray(v["time_whole"][:]).tolist() if "time_whole" in v else []
        r["values"] = {}
        for i, name in enumerate(r["vars"]):
            r["values"][name] = np.concatenate([np.asarray(v["vals_elem_var%deb%d" % (i + 1, k + 1)][:])[0]
                                                for k in range(nb)]).astype(np.float64)
    return r


def check_exodus(tag, path, surface_quads=None, surface_nodes=None, variables=("scaled_jacobian", "condition", "origin")):
    """the sets and variables of an Exodus file; `surface_quads`, `surface_nodes`: the size the boundary must have"""
    r = read_exodus(path)
    conn, P = r["conn"], r["points"]
    faces = exodus_faces(conn)
    once = {k: u[0] for k, u in faces.items() if len(u) == 1}
    check(r["ss_ids"][:1] == [1] and r["ss_names"][:1] == ["boundary"], "%s: side set 1 'boundary' (%s %s)"
          % (tag, r["ss_ids"], r["ss_names"]))
    check(r["ns_ids"] == [1] and r["ns_names"] == ["boundary"], "%s: node set 1 'boundary' (%s %s)"
          % (tag, r["ns_ids"], r["ns_names"]))
    if not r["sides"] or not r["nodes"]:
        return r
    ss = r["sides"][0]
    got = {}
    for e, s in ss:
        got[tuple(sorted(int(conn[e - 1][i - 1]) for i in EXO_SIDES[s - 1]))] = (e, s)
    check(len(got) == len(ss) and set(got) == set(once),
          "%s: side set 'boundary' = the %d faces used by one element (%d entries)" % (tag, len(once), len(ss)))
    check(all(got[k] == once[k] for k in got if k in once), "%s: boundary sides name the right element" % tag)
    check(all(outward(P, conn[e - 1], s) > 0 for e, s in ss), "%s: every boundary side faces outward" % tag)
    bnodes = sorted({n for k in once for n in k})
    check(r["nodes"][0] == bnodes, "%s: node set 'boundary' = the %d nodes of those faces" % (tag, len(bnodes)))
    if surface_quads is not None:
        check(len(ss) == surface_quads, "%s: %d boundary sides, expected %d (the boundary surface's quads)"
              % (tag, len(ss), surface_quads))
        check(len(bnodes) == surface_nodes, "%s: %d boundary nodes, expected %d (the boundary surface's nodes)"
              % (tag, len(bnodes), surface_nodes))
    check(r["vars"] == list(variables), "%s: element variables %s" % (tag, r["vars"]))
    check(r["times"] == ([0.0] if variables else []), "%s: time steps %s" % (tag, r["times"]))
    H = conn - 1
    if "scaled_jacobian" in r["values"]:
        d = np.abs(r["values"]["scaled_jacobian"] - vtk_quality(P, H, "ScaledJacobian")).max()
        check(d <= 1e-12, "%s: element variable scaled_jacobian = vtkMeshQuality (max diff %.2e)" % (tag, d))
    if "condition" in r["values"]:
        ref = vtk_quality(P, H, "Condition")
        d = (np.abs(r["values"]["condition"] - ref) / np.maximum(1, np.abs(ref))).max()
        check(d <= 1e-12, "%s: element variable condition = vtkMeshQuality (max rel diff %.2e)" % (tag, d))
    if "origin" in r["values"]:
        check(set(np.unique(r["values"]["origin"]).tolist()) <= {1, 2, 3, 4, 5, 6}, "%s: origin values 1..6" % tag)
    return r


def check_paraview_reader(tag, path, variables, side_sets):
    import vtk
    rd = vtk.vtkExodusIIReader()
    rd.SetFileName(path)
    rd.UpdateInformation()
    arrays = [rd.GetObjectArrayName(rd.ELEM_BLOCK, i) for i in range(rd.GetNumberOfObjectArrays(rd.ELEM_BLOCK))]
    check(arrays == list(variables), "%s: vtkExodusIIReader element variables %s" % (tag, arrays))
    sets = [rd.GetObjectName(rd.SIDE_SET, i) for i in range(rd.GetNumberOfObjects(rd.SIDE_SET))]
    check(sets == list(side_sets), "%s: vtkExodusIIReader side sets %s" % (tag, sets))
    nsets = [rd.GetObjectName(rd.NODE_SET, i) for i in range(rd.GetNumberOfObjects(rd.NODE_SET))]
    check(nsets == ["boundary"], "%s: vtkExodusIIReader node set %s" % (tag, nsets))
    # the arrays as ParaView colours by them: cell data of the element blocks at time 0
    for i in range(rd.GetNumberOfObjectArrays(rd.ELEM_BLOCK)):
        rd.SetObjectArrayStatus(rd.ELEM_BLOCK, i, 1)
    rd.Update()
    out = rd.GetOutput()
    it = out.NewIterator()
    it.InitTraversal()
    seen = set()
    while not it.IsDoneWithTraversal():
        cd = it.GetCurrentDataObject().GetCellData()
        for k in range(cd.GetNumberOfArrays()):
            seen.add(cd.GetArrayName(k))
        it.GoToNextItem()
    check(set(variables) <= seen, "%s: vtkExodusIIReader gives the cell arrays %s" % (tag, sorted(seen)))


def cli_checks(bin_dir, data, d):
    exe = os.path.join(bin_dir, "whisker_weave")
    if not check(os.path.isfile(exe), "whisker_weave exists in WW_BIN_DIR (%s)" % exe):
        return
    for name in ("box_2x2x2", "bent_pipe"):
        src = os.path.join(data, "corpus", "good", name + ".off")
        if not check(os.path.isfile(src), "input %s exists" % src):
            continue
        outs = {}
        for ext in ("vtu", "vtk", "msh", "exo"):
            o = os.path.join(d, "%s.%s" % (name, ext))
            s = os.path.join(d, "%s.%s.off" % (name, ext))
            rc, log = run(exe, [src, "-o", o, "--surface-out", s, "--quiet"], d)
            check(rc == 0 and os.path.isfile(o), "%s: whisker_weave -> .%s (rc %s)%s" % (name, ext, rc,
                                                                                       "" if rc == 0 else ": " + log))
            outs[ext] = (o, s)
        if not all(os.path.isfile(o) for o, _ in outs.values()):
            continue
        vtu = check_vtk_fields(name + ".vtu", outs["vtu"][0])
        vtkf = check_vtk_fields(name + ".vtk", outs["vtk"][0])
        for k in vtu:
            check(k in vtkf and np.array_equal(vtu[k], vtkf[k]), "%s: .vtk %s = .vtu %s" % (name, k, k))
        if name == "box_2x2x2":
            check(len(vtu.get("scaled_jacobian", [])) == 8 and np.all(vtu.get("origin", [0]) == 1),
                  "box: 8 hexes, all made by the weave (origin 1)")
            check(np.all(np.abs(vtu.get("condition", [0]) - 1) < 1e-12), "box: condition 1 everywhere")
        check_msh_fields(name + ".msh", outs["msh"][0], vtu)
        nv, nq = read_off_counts(outs["exo"][1])
        r = check_exodus(name + ".exo", outs["exo"][0], nq, nv)
        if name == "box_2x2x2":
            check(len(r["sides"][0]) == 24 if r["sides"] else False, "box: 24 boundary faces in the side set")
            check(len(r["nodes"][0]) == 26 if r["nodes"] else False, "box: 26 boundary nodes in the node set")
        # the Exodus variables are the .vtu arrays (the same mesh; Exodus numbering = mesh order without blocks)
        for k in ("scaled_jacobian", "origin"):
            if k in vtu and k in r["values"]:
                check(np.array_equal(r["values"][k], vtu[k]), "%s: Exodus %s = .vtu %s" % (name, k, k))
        check_paraview_reader(name + ".exo", outs["exo"][0], ("scaled_jacobian", "condition", "origin"), ["boundary"])
        if name == "box_2x2x2":  # same input, same bytes
            for ext in ("msh", "exo"):
                o2 = os.path.join(d, "again." + ext)
                rc, log = run(exe, [src, "-o", o2, "--quiet"], d)
                with open(outs[ext][0], "rb") as f1, open(o2, "rb") as f2:
                    check(rc == 0 and f1.read() == f2.read(), "box: the .%s is the same, byte for byte" % ext)


def two_block_mesh():
    """a 2 x 2 x 2 grid of unit hexes (x fastest), block 1 for x < 1 and 2 for x > 1, origins 1..5 in turn"""
    P = np.array([(i, j, k) for k in range(3) for j in range(3) for i in range(3)], dtype=np.float64)
    P[13] = (1.2, 0.9, 1.1)  # the centre node: different qualities
    n = lambda i, j, k: i + 3 * (j + 3 * k)  # noqa: E731
    H = np.array([(n(i, j, k), n(i + 1, j, k), n(i + 1, j + 1, k), n(i, j + 1, k), n(i, j, k + 1), n(i + 1, j, k + 1),
                   n(i + 1, j + 1, k + 1), n(i, j + 1, k + 1)) for k in range(2) for j in range(2) for i in range(2)])
    B = np.array([1 if i == 0 else 2 for k in range(2) for j in range(2) for i in range(2)], dtype=np.int32)
    O = np.array([h % 5 + 1 for h in range(8)], dtype=np.uint8)
    return P, H, B, O


def write_vtk_with_vtk(path, P, H, B, O):
    import vtk
    from vtkmodules.util import numpy_support as ns
    pts = vtk.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(P, deep=True))
    g = vtk.vtkUnstructuredGrid()
    g.SetPoints(pts)
    for h in H:
        g.InsertNextCell(vtk.VTK_HEXAHEDRON, 8, [int(x) for x in h])
    for name, a in (("block", B), ("origin", O)):
        arr = ns.numpy_to_vtk(a, deep=True)
        arr.SetName(name)
        g.GetCellData().AddArray(arr)
    w = vtk.vtkUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(g)
    w.SetFileTypeToASCII()
    w.Write()


def converter_checks(bin_dir, d):
    exe = os.path.join(bin_dir, "hex_mesh_convert")
    if not check(os.path.isfile(exe), "hex_mesh_convert exists in WW_BIN_DIR (%s)" % exe):
        return
    P, H, B, O = two_block_mesh()
    src = os.path.join(d, "two.vtk")
    write_vtk_with_vtk(src, P, H, B, O)
    out = {}
    for ext, extra in (("exo", []), ("msh", ["--with-sj"]), ("vtu", ["--with-sj"])):
        o = os.path.join(d, "two." + ext)
        rc, log = run(exe, [src, o] + extra, d)
        check(rc == 0 and os.path.isfile(o), "two blocks: hex_mesh_convert -> .%s (rc %s)%s"
              % (ext, rc, "" if rc == 0 else ": " + log))
        out[ext] = o
    if not all(os.path.isfile(o) for o in out.values()):
        return
    # Exodus: blocks 1 and 2, boundary (24 faces, 26 nodes) and the interface x = 1 (4 faces, from block 1)
    r = check_exodus("two.exo", out["exo"], 24, 26, variables=("origin",))
    check(r["block_ids"] == [1, 2], "two.exo: element blocks %s" % r["block_ids"])
    check(r["ss_names"] == ["boundary", "interface_1_2"] and r["ss_ids"] == [1, 2],
          "two.exo: side sets %s %s" % (r["ss_ids"], r["ss_names"]))
    if len(r["sides"]) == 2:
        conn = r["conn"]
        faces = exodus_faces(conn)
        iface = r["sides"][1]
        check(len(iface) == 4, "two.exo: interface_1_2 has %d faces (4)" % len(iface))
        ok = True
        for e, s in iface:
            k = tuple(sorted(int(conn[e - 1][i - 1]) for i in EXO_SIDES[s - 1]))
            users = faces.get(k, [])
            ok = ok and r["block_of"][e - 1] == 1 and len(users) == 2 and \
                sorted(int(r["block_of"][u[0] - 1]) for u in users) == [1, 2] and \
                outward(r["points"], conn[e - 1], s) > 0
        check(ok, "two.exo: each interface side is a face between blocks 1 and 2, outward from block 1")
        shared = [k for k, u in faces.items() if len(u) == 2 and len({int(r["block_of"][x[0] - 1]) for x in u}) == 2]
        check(len(shared) == 4, "two.exo: 4 faces between the blocks found from the connectivity")
    # origin through the element number map: file element e is hex map[e] - 1 of the mesh
    if r["map"] is not None and "origin" in r["values"]:
        check(np.array_equal(r["values"]["origin"], O[r["map"] - 1].astype(np.float64)),
              "two.exo: origin element variable = the VTK file's origin (through elem_num_map)")
    else:
        check(False, "two.exo: an element number map and an origin variable")
    check_paraview_reader("two.exo", out["exo"], ("origin",), ["boundary", "interface_1_2"])
    # .vtu: block Int32, origin UInt8, scaled_jacobian, all as written by VTK
    import vtk
    g = vtk_grid(out["vtu"])
    b, o, s = cell_array(g, "block"), cell_array(g, "origin"), cell_array(g, "scaled_jacobian")
    check(b is not None and np.array_equal(b[0], B) and b[1] == vtk.VTK_INT, "two.vtu: block Int32 = the input's")
    check(o is not None and np.array_equal(o[0], O) and o[1] == vtk.VTK_UNSIGNED_CHAR,
          "two.vtu: origin UInt8 = the input's")
    sj = vtk_quality(P, H, "ScaledJacobian")
    check(s is not None and np.abs(s[0] - sj).max() <= 1e-12, "two.vtu: scaled_jacobian = vtkMeshQuality")
    # .msh: Gmsh views block, origin and scaled_jacobian by element tag (= mesh index + 1)
    check_msh_fields("two.msh", out["msh"], {"scaled_jacobian": sj, "block": B, "origin": O})


def main():
    bin_dir = os.environ.get("WW_BIN_DIR")
    data = os.environ.get("WW_TEST_DATA")
    check(bin_dir is not None and data is not None, "WW_BIN_DIR and WW_TEST_DATA are set")
    if bin_dir is None or data is None:
        return 1
    for mod in ("vtk", "netCDF4", "meshio", "gmsh"):
        try:
            __import__(mod)
            check(True, "python module %s" % mod)
        except ImportError as e:
            check(False, "python module %s (%s)" % (mod, e))
            return 1
    with tempfile.TemporaryDirectory() as d:
        cli_checks(bin_dir, data, d)
        converter_checks(bin_dir, d)
    return 1 if FAILURES else 0


if __name__ == "__main__":
    rc = main()
    print("%d failure(s)" % len(FAILURES))
    sys.exit(rc)
