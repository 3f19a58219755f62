#!/usr/bin/python3
"""The Python module `whisker_weaving` (python/) against the whisker_weave program.

The module is the one built in WW_PYTHON_DIR (default: WW_BIN_DIR/../python,
where the CMake build puts it), never an installed copy: a missing module is a
failure (the CI installs pybind11-dev and python3-dev), not a skip.

* box_2x2x2, box_2x2x2_one_flipped (orientation repaired) and bent_pipe (loop
  simplification, the §5 resolution, padding): read with the module's
  read_surface() (checked against an independent OFF reader), meshed from those
  numpy arrays and from plain lists; the program meshes the same file, and its
  .vtk (read with VTK) must have the same nodes, hexes, blocks and origins, bit
  for bit, its --surface-out the same surface, its --report the same hex count
  and quality; VTK's Verdict scaled Jacobian agrees with the module's; the
  module's own .vtk passes the independent boundary check of meshcheck.py.
* Two disjoint boxes in one input: blocks 1 and 2, as the program writes them.
* The same input twice, and with 1 thread: the same arrays; the GIL is
  released while meshing (a Python thread runs meanwhile).
* Bad input: InvalidSurface (a ValueError) naming the defect (open surface,
  vertex index out of range, negative index, NaN, triangles, every file of
  corpus/bad through read_surface), ValueError for arrays of the wrong shape or
  type and bad options, FileNotFoundError for a missing file, CannotMesh (a
  RuntimeError) where the program exits 3 (fixed_surface on the cone, whose apex is in two quads).
* meshio in and out: mesh_meshio() on a meshio.Mesh of quads gives a
  meshio.Mesh of hexahedra with the same arrays and the cell data, which
  meshio writes and VTK reads back.
Run with Debian's /usr/bin/python3 (python3-numpy, python3-vtk9, python3-meshio).
"""
import glob
import json
import os
import sys
import tempfile
import threading
import time

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshcheck import BAD_INPUT_NEEDLES as BAD, FAILURES, check, check_mesh, read_off, run_program  # noqa: E402

BIN = os.path.join(os.environ["WW_BIN_DIR"], "whisker_weave")
DATA = os.path.join(os.environ["WW_TEST_DATA"], "corpus")
MODULE_DIR = os.environ.get("WW_PYTHON_DIR") or os.path.join(os.environ["WW_BIN_DIR"], os.pardir, "python")
MODULE_DIR = os.path.abspath(MODULE_DIR)


def finish():
    if FAILURES:
        print("%d FAILURES:" % len(FAILURES))
        for f in FAILURES:
            print("  " + f)
        sys.exit(1)
    print("all checks passed")
    sys.exit(0)


# ---------------------------------------------------------------- the module, as built
built = glob.glob(os.path.join(MODULE_DIR, "whisker_weaving*.so"))
if not check(len(built) == 1, "the module is built: one whisker_weaving*.so in %s (found %s); without it "
             "pybind11-dev or python3-dev was missing when CMake ran (WHISKER_WEAVING_WITH_PYTHON)" % (MODULE_DIR, built)):
    finish()
sys.path.insert(0, MODULE_DIR)
import whisker_weaving as ww  # noqa: E402

check(os.path.dirname(os.path.abspath(ww.__file__)) == MODULE_DIR,
      "the module imported is the built one (%s)" % ww.__file__)
check(issubclass(ww.InvalidSurface, ValueError), "InvalidSurface is a ValueError")
check(issubclass(ww.CannotMesh, RuntimeError), "CannotMesh is a RuntimeError")
check("meshio" not in sys.modules, "importing the module does not import meshio")


# ---------------------------------------------------------------- helpers
def read_vtk_mesh(path):
    """(points, hexes, {cell array name: values}) of a legacy VTK hex mesh, with VTK's reader."""
    r = vtk.vtkUnstructuredGridReader()
    r.SetFileName(path)
    r.ReadAllScalarsOn()
    r.ReadAllFieldsOn()
    r.Update()
    g = r.GetOutput()
    pts = ns.vtk_to_numpy(g.GetPoints().GetData()).astype(np.float64)
    types = {g.GetCellType(i) for i in range(g.GetNumberOfCells())}
    cells = ns.vtk_to_numpy(g.GetCells().GetData()).reshape(-1, 9)
    check(types == {12} and (cells[:, 0] == 8).all(), f"{path}: only VTK_HEXAHEDRON cells")
    arrays = {}
    cd = g.GetCellData()
    for i in range(cd.GetNumberOfArrays()):
        arrays[cd.GetArrayName(i)] = ns.vtk_to_numpy(cd.GetArray(i)).ravel()
    return pts, cells[:, 1:].astype(np.int64), arrays


def vtk_scaled_jacobian(points, hexes):
    """Verdict's hex scaled Jacobian (vtkMeshQuality) of the given arrays."""
    g = vtk.vtkUnstructuredGrid()
    p = vtk.vtkPoints()
    p.SetData(ns.numpy_to_vtk(np.ascontiguousarray(points), deep=1))
    g.SetPoints(p)
    for h in hexes:
        ids = vtk.vtkIdList()
        for v in h:
            ids.InsertNextId(int(v))
        g.InsertNextCell(12, ids)
    q = vtk.vtkMeshQuality()
    q.SetInputData(g)
    q.SetHexQualityMeasureToScaledJacobian()
    q.Update()
    return ns.vtk_to_numpy(q.GetOutput().GetCellData().GetArray("Quality")).astype(np.float64)


def same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and np.array_equal(a, b)


def expect_error(exc_type, needles, kind, fn, *args, **kw):
    """fn(*args, **kw) raises exc_type whose message contains every needle (case
    insensitive) and, when kind is given, whose `kind` attribute is kind."""
    what = "%s%s" % (getattr(fn, "__name__", "?"), "" if not kw else " " + repr(kw))
    try:
        fn(*args, **kw)
    except exc_type as e:
        msg = str(e)
        for n in needles:
            check(n.lower() in msg.lower(), f"{what}: the message names the defect ({n!r} in {msg!r})")
        if kind is not None:
            check(getattr(e, "kind", None) == kind, f"{what}: kind {getattr(e, 'kind', None)!r} == {kind!r}")
        return e
    except Exception as e:  # noqa: BLE001 (any other exception is a failure)
        check(False, f"{what}: raises {exc_type.__name__}, not {type(e).__name__}: {e}")
        return None
    check(False, f"{what}: raises {exc_type.__name__} (nothing raised)")
    return None


def program(path, d, extra=()):
    """Runs whisker_weave on path in folder d; (exit status, stderr, mesh, surface, report)."""
    rc, out, err = run_program(BIN, [path, "-o", "m.vtk", "--surface-out", "s.off", "--report", "r.json",
                                     "--quiet"] + list(extra), d)
    if rc != 0:
        return rc, err, None, None, None
    with open(os.path.join(d, "r.json")) as f:
        rep = json.load(f)
    return rc, err, read_vtk_mesh(os.path.join(d, "m.vtk")), read_off(os.path.join(d, "s.off")), rep


def compare_with_program(name, path, r, d):
    """The module's result r against the program's outputs on the same file (in folder d)."""
    rc, err, mesh, surf, rep = program(path, d)
    if not check(rc == 0, f"{name}: whisker_weave exits 0 (got {rc}: {err.strip()})"):
        return
    pts, hexes, arrays = mesh
    check(same(r.points, pts), f"{name}: the same nodes as the program, bit for bit ({r.points.shape} vs {pts.shape})")
    check(same(r.hexes, hexes), f"{name}: the same hexes as the program ({r.hexes.shape} vs {hexes.shape})")
    if "block" in arrays:
        check(same(r.block, arrays["block"].astype(np.int32)), f"{name}: the same blocks as the program")
    else:
        check(r.block.size == 0, f"{name}: no blocks, as the program writes none ({r.block.size})")
    # the program writes these three fields for every mesh
    for field in ("origin", "scaled_jacobian", "condition"):
        check(field in arrays, f"{name}: the program's file has the cell data {field}")
    if "origin" in arrays:
        check(same(r.origin, arrays["origin"].astype(np.uint8)), f"{name}: the same hex origins as the program")
    if "scaled_jacobian" in arrays:
        check(np.allclose(r.scaled_jacobian, arrays["scaled_jacobian"], rtol=0, atol=1e-9),
              f"{name}: the same scaled Jacobians as the program's file")
    if "condition" in arrays:
        check(r.condition.shape == (len(r.hexes),) and
              np.allclose(r.condition, arrays["condition"], rtol=1e-12, atol=0),
              f"{name}: the same condition numbers as the program's file")
    spts, squads = surf
    check(same(r.surface_points, spts), f"{name}: surface_points = the program's --surface-out, bit for bit")
    check(same(r.surface_quads, np.array(squads, dtype=np.int64).reshape(-1, 4)),
          f"{name}: surface_quads = the program's --surface-out")
    check(r.report["mesh"]["hexes"] == rep["mesh"]["hexes"] == len(r.hexes),
          f"{name}: report hex count {r.report['mesh']['hexes']} = the program's {rep['mesh']['hexes']} = {len(r.hexes)}")
    for k in ("sj_min", "sj_mean", "condition_max"):
        a, b = r.report["quality"][k], rep["quality"][k]
        check(abs(a - b) <= 1e-9 * max(1.0, abs(b)), f"{name}: report quality.{k} {a} = the program's {b}")
    check(r.report["quality"]["inverted"] == rep["quality"]["inverted"] == 0,
          f"{name}: no inverted hex in either report")
    check(r.report["mesh"]["euler_characteristic"] == rep["mesh"]["euler_characteristic"],
          f"{name}: the same Euler characteristic as the program's report")


def check_result(name, r, expect_blocks=0):
    """Shapes, types, validity and quality of a result, checked independently."""
    n, h = len(r.points), len(r.hexes)
    check(r.valid and r.report["mesh"]["valid"], f"{name}: a valid mesh")
    check(r.points.dtype == np.float64 and r.points.shape == (n, 3) and n > 0, f"{name}: points (N, 3) float64")
    check(r.hexes.dtype == np.int64 and r.hexes.shape == (h, 8) and h > 0, f"{name}: hexes (H, 8) int64")
    check(r.hexes.min() >= 0 and r.hexes.max() < n, f"{name}: hex node indices in range")
    check(len(np.unique(r.hexes)) == n, f"{name}: every node is used by a hex")
    check(all(len(set(x)) == 8 for x in r.hexes.tolist()), f"{name}: 8 distinct nodes per hex")
    check(r.block.size in (0, h), f"{name}: block empty or one per hex ({r.block.size})")
    if expect_blocks:
        check(sorted(set(r.block.tolist())) == list(range(1, expect_blocks + 1)),
              f"{name}: blocks 1..{expect_blocks} ({sorted(set(r.block.tolist()))})")
    else:
        check(r.block.size == 0, f"{name}: one ball, no blocks")
    check(r.origin.size in (0, h), f"{name}: origin empty or one per hex ({r.origin.size})")
    if r.origin.size:
        check(set(r.origin.tolist()) <= {1, 2, 3, 4, 5}, f"{name}: origins are Hex_origin values")
    check(r.scaled_jacobian.shape == (h,), f"{name}: one scaled Jacobian per hex")
    sj = vtk_scaled_jacobian(r.points, r.hexes)
    check(np.allclose(r.scaled_jacobian, sj, rtol=0, atol=1e-9),
          f"{name}: scaled_jacobian = VTK's Verdict (largest difference {np.abs(r.scaled_jacobian - sj).max()})")
    check(sj.min() > 0, f"{name}: no inverted hex (VTK's scaled Jacobian min {sj.min()})")
    check(abs(r.report["quality"]["sj_min"] - sj.min()) < 1e-6,
          f"{name}: report sj_min {r.report['quality']['sj_min']} = VTK's {sj.min()}")
    check(r.report["mesh"]["hexes"] == h and r.report["mesh"]["nodes"] == n, f"{name}: report hexes and nodes")
    for k in ("input", "mesh", "quality", "seconds", "notes"):
        check(k in r.report, f"{name}: report has {k!r}")
    check(r.report["seconds"]["total"] >= 0, f"{name}: report seconds.total")


# ---------------------------------------------------------------- the corpus surfaces
results = {}
for name in ("box_2x2x2", "box_2x2x2_one_flipped", "bent_pipe"):
    path = os.path.join(DATA, "good", name + ".off")
    if not check(os.path.isfile(path), f"{name}: {path} exists"):
        continue
    p, q = ww.read_surface(path)
    rp, rq = read_off(path)
    check(p.dtype == np.float64 and same(p, rp), f"{name}: read_surface's points are the file's (independent reader)")
    check(q.dtype == np.int64 and same(q, np.array(rq, dtype=np.int64)), f"{name}: read_surface's quads are the file's")
    t = time.time()
    r = ww.mesh(p, q)
    print(f"{name}: {len(r.hexes)} hexes in {time.time() - t:.2f} s")
    results[name] = (p, q, r)
    check_result(name, r)
    with tempfile.TemporaryDirectory() as d:
        compare_with_program(name, path, r, d)
        # the module's own writer, checked by the independent boundary check
        r.write(os.path.join(d, "py.vtk"))
        r.write_surface(os.path.join(d, "py.off"))
        only_hex, n, boundary_ok, sj_min = check_mesh(os.path.join(d, "py.vtk"), os.path.join(d, "py.off"))
        check(only_hex and n == len(r.hexes), f"{name}: HexMesh.write(): {n} hexahedra")
        check(boundary_ok, f"{name}: HexMesh.write(): the boundary is the surface of write_surface()")
        check(sj_min > 0, f"{name}: HexMesh.write(): nothing inverted ({sj_min})")
        wp, wh, warr = read_vtk_mesh(os.path.join(d, "py.vtk"))
        check(same(wp, r.points) and same(wh, r.hexes), f"{name}: HexMesh.write() writes the arrays")
        if "scaled_jacobian" in warr:
            check(np.allclose(warr["scaled_jacobian"], r.scaled_jacobian, rtol=0, atol=1e-12),
                  f"{name}: the written scaled_jacobian is the array's")

if "box_2x2x2" in results:
    p, q, r = results["box_2x2x2"]
    check(len(r.hexes) == 8 and np.allclose(r.scaled_jacobian, 1.0), "box_2x2x2: the regular 8 unit cubes")
    check(r.report["surface"]["modified"] is False, "box_2x2x2: the surface is not modified")
    check(same(r.surface_points, p) and same(r.surface_quads, q), "box_2x2x2: surface = the input")
    # the same surface as plain lists, as int32 and as uint16: the same arrays
    for label, pp, qq in (("lists", p.tolist(), q.tolist()), ("int32", p, q.astype(np.int32)),
                          ("uint16", p, q.astype(np.uint16)), ("Fortran order", np.asfortranarray(p),
                                                               np.asfortranarray(q))):
        r2 = ww.mesh(pp, qq)
        check(same(r2.points, r.points) and same(r2.hexes, r.hexes), f"box_2x2x2 given as {label}: the same mesh")
    rf = ww.mesh(p, q, fixed_surface=True, policy="none", padding=0, plain_sweeps=0, threads=1)
    check(same(rf.hexes, r.hexes), "box_2x2x2, fixed_surface, policy none, padding 0: the same regular mesh")
    rpad = ww.mesh(p, q, padding=1)
    check(rpad.valid and len(rpad.hexes) > len(r.hexes),
          f"box_2x2x2, padding=1: a valid mesh with more hexes ({len(rpad.hexes)})")
    if rpad.origin.size:
        check(3 in set(rpad.origin.tolist()), "box_2x2x2, padding=1: some hexes have origin 3 (padding)")
    rfew = ww.mesh(p, q, padding="fewest")
    check(same(rfew.hexes, r.hexes) and same(rfew.points, r.points),
          "box_2x2x2, padding='fewest': the default's regular mesh (no degeneracy, no padding)")

if "box_2x2x2_one_flipped" in results:
    p, q, r = results["box_2x2x2_one_flipped"]
    check(r.report["input"]["flipped_quads"] == 1, "box_2x2x2_one_flipped: the report says one quad was flipped")
    check(not same(r.surface_quads, q), "box_2x2x2_one_flipped: surface_quads are the repaired quads")

if "bent_pipe" in results:
    p, q, r = results["bent_pipe"]
    # determinism and the GIL: meshed again with 1 thread, in a Python thread,
    # while this thread counts (it runs only when the GIL is released)
    counter = [0]
    done = threading.Event()
    out = {}

    def work():
        try:
            out["r"] = ww.mesh(p, q, threads=1)
        finally:
            done.set()

    th = threading.Thread(target=work)
    th.start()
    while not done.is_set():
        counter[0] += 1
    th.join()
    r2 = out.get("r")
    check(r2 is not None and same(r2.points, r.points) and same(r2.hexes, r.hexes) and same(r2.origin, r.origin),
          "bent_pipe: threads=1 (in a Python thread) gives the same arrays as the default, bit for bit")
    check(counter[0] > 10000, f"bent_pipe: the main thread ran while meshing (the GIL is released; {counter[0]} loops)")
    check(r.report["surface"]["modified"] is True, "bent_pipe: loop simplification modified the surface")
    # a fixed surface no hex mesh can have (the cone's apex is in two quads):
    # the program exits 3 with --fixed-surface; the module raises CannotMesh
    cone = os.path.join(os.environ["WW_TEST_DATA"], "heldout", "cone.off")
    with tempfile.TemporaryDirectory() as d:
        rc, _, _, _, _ = program(cone, d, ["--fixed-surface"])
        check(rc == 3, f"cone --fixed-surface: the program exits 3 (got {rc})")
    pc, qc = ww.read_surface(cone)
    expect_error(ww.CannotMesh, ["fixed", "two quads"], "cannot_mesh", ww.mesh, pc, qc, fixed_surface=True)

# ---------------------------------------------------------------- two bodies: blocks
if "box_2x2x2" in results:
    p, q, r = results["box_2x2x2"]
    p2 = np.vstack([p, p + np.array([5.0, 0.25, 0.0])])
    q2 = np.vstack([q, q + len(p)])
    r2 = ww.mesh(p2, q2)
    check_result("two boxes", r2, expect_blocks=2)
    check(same(r2.block, np.repeat(np.array([1, 2], dtype=np.int32), 8)), "two boxes: blocks 1 then 2, 8 hexes each")
    check(r2.report["input"]["components"] == 2 and r2.report["input"]["solids"] == 2,
          "two boxes: the report has 2 components, 2 solids")
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "two_boxes.off")
        with open(path, "w") as f:
            f.write("OFF\n%d %d 0\n" % (len(p2), len(q2)))
            for x in p2:
                f.write("%r %r %r\n" % tuple(float(c) for c in x))
            for x in q2:
                f.write("4 %d %d %d %d\n" % tuple(int(c) for c in x))
        check(same(ww.read_surface(path)[1], q2), "two boxes: read_surface gives the written quads")
        compare_with_program("two boxes", path, r2, d)

# ---------------------------------------------------------------- an assembly: regions sharing a face
asm = os.path.join(DATA, "..", "assemblies", "l_blocks.off")
pa, qa = ww.read_surface(asm)
ra = ww.mesh(pa, qa, threads=2)
check_result("l_blocks (assembly)", ra, expect_blocks=3)
check(ra.report["input"]["regions"] == 3 and ra.report["input"]["interfaces"] == 2,
      f"l_blocks: the report has 3 regions, 2 interfaces ({ra.report['input']})")
check([x["hexes"] for x in ra.report["regions"]] == [8, 8, 8], "l_blocks: 8 hexes per region")
check(same(ra.surface_quads, qa), "l_blocks: surface_quads = the complex as given")
with tempfile.TemporaryDirectory() as d:
    compare_with_program("l_blocks (assembly)", asm, ra, d)

# ---------------------------------------------------------------- bad input
if "box_2x2x2" in results:
    p, q, r = results["box_2x2x2"]
    expect_error(ww.InvalidSurface, ["only one quad"], "open_boundary", ww.mesh, p, q[:-1])
    e = expect_error(ValueError, ["only one quad"], None, ww.mesh, p, q[:-1])
    bad = q.copy()
    bad[5, 2] = 1000
    expect_error(ww.InvalidSurface, ["face 5", "vertex 1000"], "index_out_of_range", ww.mesh, p, bad)
    bad = q.copy()
    bad[7, 1] = -3
    expect_error(ww.InvalidSurface, ["-3"], "index_out_of_range", ww.mesh, p, bad)
    bad = p.copy()
    bad[4, 1] = np.nan
    expect_error(ww.InvalidSurface, ["nan"], "non_finite_coordinate", ww.mesh, bad, q)
    expect_error(ValueError, ["(m, 4)", "(24, 3)"], None, ww.mesh, p, q[:, :3])
    expect_error(ValueError, ["(n, 3)", "(26, 2)"], None, ww.mesh, p[:, :2], q)
    expect_error(ValueError, ["integer", "float64"], None, ww.mesh, p, q.astype(np.float64))
    expect_error(ValueError, ["(n, 3)"], None, ww.mesh, "not an array", q)
    expect_error(ww.InvalidSurface, ["empty"], None, ww.mesh, [], [])
    expect_error(ValueError, ["policy", "bogus"], None, ww.mesh, p, q, policy="bogus")
    expect_error(ValueError, ["padding", "11"], None, ww.mesh, p, q, padding=11)
    expect_error(ValueError, ["padding", "lots", "fewest"], None, ww.mesh, p, q, padding="lots")
    expect_error(ValueError, ["plain_sweeps"], None, ww.mesh, p, q, plain_sweeps=-1)
    expect_error(ValueError, ["threads"], None, ww.mesh, p, q, threads=-1)
    # an odd quad count: rejected under fixed_surface, as by the program (exit 1)
    odd = os.path.join(DATA, "bad", "odd_quad_count.off")
    po, qo = ww.read_surface(odd)
    expect_error(ww.InvalidSurface, ["odd"], "odd_quad_count", ww.mesh, po, qo, fixed_surface=True)

# every file of corpus/bad through read_surface: the needles test_cli.py checks too (meshcheck.py)
bad_dir = os.path.join(DATA, "bad")
check(sorted(os.listdir(bad_dir)) == sorted(list(BAD) + ["odd_quad_count.off"]), "the bad/ folder holds the expected files")
for name, needle in BAD.items():
    expect_error(ww.InvalidSurface, [needle], None, ww.read_surface, os.path.join(bad_dir, name))
expect_error(FileNotFoundError, ["does_not_exist.off"], None, ww.read_surface, os.path.join(bad_dir, "does_not_exist.off"))
expect_error(ww.InvalidSurface, ["unsupported format"], "unsupported_format", ww.read_surface, __file__)

# ---------------------------------------------------------------- meshio in and out
import meshio  # noqa: E402

for name in ("box_2x2x2", "bent_pipe"):
    if name not in results:  # (its failure is recorded above)
        continue
    p, q, r = results[name]
    m = meshio.Mesh(p, [("vertex", np.arange(3).reshape(-1, 1)), ("quad", q)])
    out = ww.mesh_meshio(m)
    check(isinstance(out, meshio.Mesh), f"{name}: mesh_meshio gives a meshio.Mesh")
    check([c.type for c in out.cells] == ["hexahedron"], f"{name}: one hexahedron cell block")
    check(same(out.points, r.points) and same(out.cells[0].data, r.hexes), f"{name}: mesh_meshio = mesh(), bit for bit")
    check(same(out.cell_data["scaled_jacobian"][0], r.scaled_jacobian), f"{name}: cell_data scaled_jacobian")
    check(same(out.cell_data["condition"][0], r.condition), f"{name}: cell_data condition")
    check(("origin" in out.cell_data) == (r.origin.size > 0), f"{name}: cell_data origin when the mesh has it")
    if "origin" in out.cell_data:
        check(same(out.cell_data["origin"][0], r.origin), f"{name}: cell_data origin = HexMesh.origin")
    check("block" not in out.cell_data, f"{name}: no cell_data block for one ball")
    with tempfile.TemporaryDirectory() as d:
        f = os.path.join(d, "m.vtu")
        meshio.write(f, out)
        rd = vtk.vtkXMLUnstructuredGridReader()
        rd.SetFileName(f)
        rd.Update()
        g = rd.GetOutput()
        check(g.GetNumberOfCells() == len(r.hexes) and {g.GetCellType(i) for i in range(g.GetNumberOfCells())} == {12},
              f"{name}: meshio's .vtu of the result: {g.GetNumberOfCells()} VTK hexahedra")
        check(g.GetCellData().GetArray("scaled_jacobian") is not None, f"{name}: the .vtu has the scaled_jacobian")
        if name == "box_2x2x2":
            # a quad surface written by meshio and read back by meshio
            sf = os.path.join(d, "s.vtk")
            meshio.write(sf, meshio.Mesh(p, [("quad", q)]))
            out2 = ww.mesh_meshio(meshio.read(sf))
            check(same(out2.cells[0].data, r.hexes), f"{name}: from meshio.read() of a .vtk: the same hexes")

if "box_2x2x2" in results:
    p, q, r = results["box_2x2x2"]
    p2 = np.vstack([p, p + np.array([5.0, 0.25, 0.0])])
    out = ww.mesh_meshio(meshio.Mesh(p2, [("quad", q), ("quad", q + len(p))]))
    check("block" in out.cell_data and same(out.cell_data["block"][0], np.repeat(np.array([1, 2], dtype=np.int32), 8)),
          "two boxes in two quad blocks: cell_data block 1, 2")
    tri = np.array([[0, 1, 2]], dtype=np.int64)
    expect_error(ValueError, ["triangle"], None, ww.mesh_meshio, meshio.Mesh(p, [("quad", q), ("triangle", tri)]))
    expect_error(ValueError, ["triangle"], None, ww.mesh_meshio, meshio.Mesh(p, [("triangle", tri)]))
    expect_error(ValueError, ["no quad"], None, ww.mesh_meshio, meshio.Mesh(p, [("vertex", np.arange(4).reshape(-1, 1))]))
    expect_error(ww.InvalidSurface, ["only one quad"], "open_boundary", ww.mesh_meshio, meshio.Mesh(p, [("quad", q[:-1])]))
    expect_error(ValueError, ["meshio.Mesh"], None, ww.mesh_meshio, 42)

finish()
