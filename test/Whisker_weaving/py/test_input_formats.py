#!/usr/bin/python3
"""The binary and XML input formats of whisker_weave, against independent writers.

Bundled quad surfaces (a box and the bent pipe, .off) are written here by
independent programs:
  * Debian's VTK: vtkXMLUnstructuredGridWriter / vtkXMLPolyDataWriter in their
    default mode (appended, base64, zlib) and in ascii, binary and appended
    (raw and base64) modes, with and without compression, UInt32 and UInt64
    headers; vtkUnstructuredGridWriter / vtkPolyDataWriter with
    SetFileTypeToBinary (legacy, big-endian);
  * meshio: Gmsh 2.2 binary, Gmsh 4.1 binary, binary MEDIT .meshb;
  * Gmsh itself (python3-gmsh, Mesh.Binary = 1): MSH 2.2 and 4.1.
Each file is meshed by whisker_weave (WW_BIN_DIR), which must give exactly
the mesh (same bytes) and the --surface-out surface it gives for the .off.
Points are written in double precision so that the comparison is exact;
one Float32 file is compared with a tolerance.

Then bad binary input: files truncated at several offsets, a count made too
large, the endianness flag changed, an unknown encoding, broken base64, broken
zlib data: each must exit 1 with a message naming the defect (and the
place) and leave no file behind.

Every missing writer is a failure, not a skip. Run with /usr/bin/python3
(python3-vtk9, python3-meshio, python3-gmsh).
"""
import base64
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshcheck import FAILURES, check, read_off, run_program  # noqa: E402

BIN = os.path.join(os.environ["WW_BIN_DIR"], "whisker_weave")
GOOD = os.path.join(os.environ["WW_TEST_DATA"], "corpus", "good")
SURFACES = ["box_2x2x2.off", "bent_pipe.off"]


def run(args, cwd):
    return run_program(BIN, args, cwd, timeout=600)


# ------------------------------------------------------------------ writers

def vtk_points(P, double=True):
    import vtk
    from vtkmodules.util import numpy_support as ns
    pts = vtk.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(P, dtype=np.float64 if double else np.float32), deep=True))
    return pts


def vtk_cells(Q):
    import vtk
    from vtkmodules.util import numpy_support as ns
    ca = vtk.vtkCellArray()
    conn = np.hstack([np.full((len(Q), 1), 4, dtype=np.int64), np.array(Q, dtype=np.int64)]).ravel()
    ca.SetCells(len(Q), ns.numpy_to_vtkIdTypeArray(conn, deep=True))
    return ca


def vtk_ugrid(P, Q, double=True):
    import vtk
    ug = vtk.vtkUnstructuredGrid()
    ug.SetPoints(vtk_points(P, double))
    ug.SetCells(9, vtk_cells(Q))  # VTK_QUAD
    return ug


def vtk_polydata(P, Q, double=True):
    import vtk
    pd = vtk.vtkPolyData()
    pd.SetPoints(vtk_points(P, double))
    pd.SetPolys(vtk_cells(Q))
    return pd


# XML writer modes: name -> function(writer) (None: the writer's defaults)
def xml_modes():
    def mode(data, compress, encode=True, header64=False):
        def f(w):
            {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary,
             "appended": w.SetDataModeToAppended}[data]()
            if compress:
                w.SetCompressorTypeToZLib()
            else:
                w.SetCompressorTypeToNone()
            w.SetEncodeAppendedData(1 if encode else 0)
            if header64:
                w.SetHeaderTypeToUInt64()
            else:
                w.SetHeaderTypeToUInt32()
        return f
    return {
        "default": None,
        "ascii": mode("ascii", False),
        "binary": mode("binary", False),
        "binary_zlib": mode("binary", True),
        "binary_zlib_uint64": mode("binary", True, header64=True),
        "appended_base64": mode("appended", False),
        "appended_raw": mode("appended", False, encode=False),
        "appended_raw_zlib": mode("appended", True, encode=False),
        "appended_raw_zlib_uint64": mode("appended", True, encode=False, header64=True),
        "appended_base64_uint64": mode("appended", False, header64=True),
    }


def write_vtk_xml(path, P, Q, polydata, setup, double=True):
    import vtk
    w = vtk.vtkXMLPolyDataWriter() if polydata else vtk.vtkXMLUnstructuredGridWriter()
    w.SetInputData(vtk_polydata(P, Q, double) if polydata else vtk_ugrid(P, Q, double))
    if setup is not None:
        setup(w)
    w.SetFileName(path)
    return w.Write() == 1


def write_vtk_legacy_binary(path, P, Q, polydata):
    import vtk
    w = vtk.vtkPolyDataWriter() if polydata else vtk.vtkUnstructuredGridWriter()
    w.SetInputData(vtk_polydata(P, Q) if polydata else vtk_ugrid(P, Q))
    w.SetFileTypeToBinary()
    w.SetFileName(path)
    return w.Write() == 1


def write_meshio(path, P, Q, fmt, binary=True):
    import meshio
    m = meshio.Mesh(np.asarray(P, dtype=np.float64), [("quad", np.array(Q, dtype=np.int32 if fmt == "medit" else np.int64))])
    if fmt == "medit":
        meshio.write(path, m, file_format="medit")  # .meshb: binary
    else:
        meshio.write(path, m, file_format=fmt, binary=binary)
    return os.path.exists(path)


def write_gmsh(path, P, Q, version):
    import gmsh
    gmsh.initialize(["gmsh", "-v", "0"])
    try:
        gmsh.model.add("s")
        tag = gmsh.model.addDiscreteEntity(2)
        gmsh.model.mesh.addNodes(2, tag, list(range(1, len(P) + 1)), np.asarray(P, dtype=float).ravel().tolist())
        gmsh.model.mesh.addElementsByType(tag, 3, list(range(1, len(Q) + 1)),
                                          (np.array(Q, dtype=np.int64) + 1).ravel().tolist())
        gmsh.option.setNumber("Mesh.Binary", 1)
        gmsh.option.setNumber("Mesh.MshFileVersion", version)
        gmsh.option.setNumber("Mesh.SaveAll", 1)
        gmsh.write(path)
    finally:
        gmsh.finalize()
    return os.path.exists(path)


def writers():
    """name -> (extension, function(path, P, Q) -> bool, exact coordinates)"""
    w = {}
    for name, setup in xml_modes().items():
        w["vtu_" + name] = (".vtu", lambda p, P, Q, s=setup: write_vtk_xml(p, P, Q, False, s), True)
        w["vtp_" + name] = (".vtp", lambda p, P, Q, s=setup: write_vtk_xml(p, P, Q, True, s), True)
    w["vtu_float32"] = (".vtu", lambda p, P, Q: write_vtk_xml(p, P, Q, False, None, double=False), False)
    w["vtk_ugrid_binary"] = (".vtk", lambda p, P, Q: write_vtk_legacy_binary(p, P, Q, False), True)
    w["vtk_polydata_binary"] = (".vtk", lambda p, P, Q: write_vtk_legacy_binary(p, P, Q, True), True)
    w["meshio_gmsh22_binary"] = (".msh", lambda p, P, Q: write_meshio(p, P, Q, "gmsh22"), True)
    w["meshio_gmsh41_binary"] = (".msh", lambda p, P, Q: write_meshio(p, P, Q, "gmsh"), True)
    w["meshio_meshb"] = (".meshb", lambda p, P, Q: write_meshio(p, P, Q, "medit"), True)
    w["gmsh_22_binary"] = (".msh", lambda p, P, Q: write_gmsh(p, P, Q, 2.2), True)
    w["gmsh_41_binary"] = (".msh", lambda p, P, Q: write_gmsh(p, P, Q, 4.1), True)
    return w


def file_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def hex_count(vtk_path):
    import vtk
    r = vtk.vtkUnstructuredGridReader()
    r.SetFileName(vtk_path)
    r.Update()
    return r.GetOutput().GetNumberOfCells()


# ------------------------------------------------------------------ round trips

ALL = writers()
# the bent pipe (a few seconds a run) in each format, the box in every mode of every writer
PIPE_WRITERS = {"vtu_default", "vtp_default", "vtu_ascii", "vtu_binary_zlib_uint64", "vtp_appended_raw",
                "vtu_float32", "vtk_ugrid_binary", "vtk_polydata_binary", "meshio_gmsh22_binary",
                "meshio_gmsh41_binary", "meshio_meshb", "gmsh_22_binary", "gmsh_41_binary"}
check(PIPE_WRITERS <= set(ALL), "the bent pipe writers exist")
reference = {}  # surface -> (mesh bytes, surface-out bytes, hex count)
with tempfile.TemporaryDirectory() as d:
    for surf in SURFACES:
        src = os.path.join(GOOD, surf)
        check(os.path.isfile(src), f"{surf}: bundled surface present")
        P, Q = read_off(src)
        check(len(Q) > 0 and all(len(q) == 4 for q in Q), f"{surf}: read as quads")
        rc, out, err = run([src, "-o", "ref.vtk", "--surface-out", "ref.off", "--quiet"], d)
        check(rc == 0, f"{surf}: the .off meshes (exit {rc}: {err.strip()[-300:]})")
        if rc != 0:
            continue
        ref_mesh, ref_surf = file_bytes(os.path.join(d, "ref.vtk")), file_bytes(os.path.join(d, "ref.off"))
        n_ref = hex_count(os.path.join(d, "ref.vtk"))
        check(n_ref > 0, f"{surf}: {n_ref} hexes from the .off")
        for name, (ext, write, exact) in ALL.items():
            if surf != SURFACES[0] and name not in PIPE_WRITERS:
                continue
            stem = os.path.splitext(surf)[0] + "_" + name
            path = os.path.join(d, stem + ext)
            try:
                ok = write(path, P, Q)
            except Exception as e:  # a missing writer is a failure
                ok = False
                print(f"{name}: writer failed: {e!r}")
            if not check(ok and os.path.isfile(path), f"{surf} {name}: written by the independent writer"):
                continue
            for f in ("o.vtk", "o.off"):
                if os.path.exists(os.path.join(d, f)):
                    os.remove(os.path.join(d, f))
            rc, out, err = run([path, "-o", "o.vtk", "--surface-out", "o.off", "--quiet"], d)
            if not check(rc == 0, f"{surf} {name}: whisker_weave meshes it (exit {rc}: {err.strip()[-300:]})"):
                continue
            n = hex_count(os.path.join(d, "o.vtk"))
            check(n == n_ref, f"{surf} {name}: {n} hexes, as from the .off ({n_ref})")
            if exact:
                check(file_bytes(os.path.join(d, "o.off")) == ref_surf,
                      f"{surf} {name}: --surface-out equals the one from the .off")
                check(file_bytes(os.path.join(d, "o.vtk")) == ref_mesh,
                      f"{surf} {name}: the mesh equals the one from the .off, byte for byte")
            elif surf == SURFACES[0]:
                # the box is not modified: its surface is the input, rounded to float. (The bent pipe's
                # loops are simplified from its coordinates: rounding may change that surface; its hex
                # count is compared above.)
                p2, q2 = read_off(os.path.join(d, "o.off"))
                p1, q1 = read_off(os.path.join(d, "ref.off"))
                check(q1 == q2 and np.allclose(p1, p2, rtol=1e-6, atol=1e-6 * np.abs(p1).max()),
                      f"{surf} {name}: --surface-out equals the .off's up to float precision")
            os.remove(path)
        reference[surf] = (ref_mesh, ref_surf, n_ref)

# ------------------------------------------------------------------ bad input


def expect_rejected(d, data, ext, needles, what):
    """writes `data` as bad<ext>, runs whisker_weave on it: exit 1, each needle (regex) in the message, no output"""
    path = os.path.join(d, "in", "bad" + ext)
    with open(path, "wb") as f:
        f.write(data)
    work = os.path.join(d, "work")
    for f in os.listdir(work):
        os.remove(os.path.join(work, f))
    rc, out, err = run([path, "-o", "o.vtk", "--surface-out", "o.off", "--report", "r.json", "--quiet"], work)
    msg = err.strip()
    check(rc == 1, f"{what}: exit 1 (got {rc}: {msg[-300:]})")
    for n in needles:
        check(re.search(n, msg, re.I) is not None, f"{what}: the message matches {n!r} ({msg[-300:]!r})")
    check("bad" + ext in msg, f"{what}: the message names the file")
    check(os.listdir(work) == [], f"{what}: no file left behind ({os.listdir(work)})")


with tempfile.TemporaryDirectory() as d:
    os.mkdir(os.path.join(d, "in"))
    os.mkdir(os.path.join(d, "work"))
    P, Q = read_off(os.path.join(GOOD, "box_2x2x2.off"))
    samples = {}
    for name in ("vtk_ugrid_binary", "meshio_gmsh22_binary", "meshio_gmsh41_binary", "meshio_meshb", "gmsh_41_binary",
                 "vtu_appended_raw", "vtu_appended_raw_zlib", "vtu_binary", "vtp_default"):
        ext, write, _ = ALL[name]
        path = os.path.join(d, "in", name + ext)
        if check(write(path, P, Q), f"{name}: sample written"):
            samples[name] = (ext, file_bytes(path))
            os.remove(path)

    # truncation at several offsets: never accepted, always a clear message
    for name, (ext, data) in samples.items():
        n = len(data)
        for frac in (0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95):
            cut = int(n * frac)
            expect_rejected(d, data[:cut], ext, [r"truncated|ends|no \$|lacks|expected|beyond|holds"],
                            f"{name} truncated at byte {cut} of {n}")
        body = data.rstrip(b" \r\n")  # the final newline is optional
        expect_rejected(d, body[:-1], ext, [r"truncated|ends|expected|beyond|holds"],
                        f"{name} without its last byte (not counting a final newline)")

    # a count made too large: the message says the count cannot fit
    if "meshio_gmsh22_binary" in samples:
        ext, data = samples["meshio_gmsh22_binary"]
        bad = data.replace(b"$Nodes\n%d\n" % len(P), b"$Nodes\n%d\n" % (len(P) * 1000), 1)
        check(bad != data, "gmsh22: node count found")
        expect_rejected(d, bad, ext, [r"declares %d nodes" % (len(P) * 1000), r"byte \d+"], "gmsh22 node count too large")
    if "meshio_gmsh41_binary" in samples:
        ext, data = samples["meshio_gmsh41_binary"]
        i = data.index(b"$Elements\n") + len(b"$Elements\n")
        bad = data[:i + 8] + (10 ** 12).to_bytes(8, "little") + data[i + 16:]  # numElements
        expect_rejected(d, bad, ext, [r"declares 1000000000000 elements", r"byte \d+"], "gmsh41 element count too large")
        # the endianness flag: neither 1 nor a swapped 1
        j = data.index(b"4.1 1 8\n") + len(b"4.1 1 8\n")
        bad = data[:j] + (256).to_bytes(4, "little") + data[j + 4:]
        expect_rejected(d, bad, ext, [r"endianness", r"256"], "gmsh41 endianness flag 256")
        # a swapped 1 (a big-endian file): its counts do not fit
        bad = data[:j] + (1).to_bytes(4, "big") + data[j + 4:]
        expect_rejected(d, bad, ext, [r"declares \d+", r"byte \d+"], "gmsh41 endianness flag of a big-endian file")
    if "meshio_meshb" in samples:
        ext, data = samples["meshio_meshb"]
        expect_rejected(d, (7).to_bytes(4, "little") + data[4:], ext, [r"code 1", r"byte 0"], "meshb bad code")
        expect_rejected(d, data[:4] + (9).to_bytes(4, "little") + data[8:], ext, [r"version 9"], "meshb version 9")
        # Vertices count (after kw 4 and its 8-byte position, version 3 or 4)
        ver = int.from_bytes(data[4:8], "little")
        isz = 8 if ver == 4 else 4
        psz = 8 if ver >= 3 else 4
        check(int.from_bytes(data[8:12], "little") == 3, "meshb: Dimension comes first")
        k = 8 + 4 + psz + 4  # after Dimension: code, position, the dimension
        check(int.from_bytes(data[k:k + 4], "little") == 4, "meshb: then Vertices")
        c = k + 4 + psz
        bad = data[:c] + (10 ** 9).to_bytes(isz, "little") + data[c + isz:]
        expect_rejected(d, bad, ext, [r"Vertices declares 1000000000 vertices", r"byte \d+"], "meshb vertex count too large")
        bad = data[:k + 4] + (10 ** 9).to_bytes(psz, "little") + data[k + 4 + psz:]
        expect_rejected(d, bad, ext, [r"next-keyword position 1000000000", r"beyond"], "meshb next position beyond the end")
    if "vtk_ugrid_binary" in samples:
        ext, data = samples["vtk_ugrid_binary"]
        bad = data.replace(b"POINTS %d " % len(P), b"POINTS %d " % (len(P) * 100), 1)
        expect_rejected(d, bad, ext, [r"POINTS declares %d points" % (len(P) * 100), r"byte \d+"], "legacy vtk POINTS too large")
        bad = data.replace(b"CELL_TYPES %d" % len(Q), b"CELL_TYPES %d" % (len(Q) * 100), 1)
        expect_rejected(d, bad, ext, [r"CELL_TYPES declares", r"byte \d+"], "legacy vtk CELL_TYPES too large")
    if "vtu_appended_raw" in samples:
        ext, data = samples["vtu_appended_raw"]
        a = data.index(b"_", data.index(b"<AppendedData"))
        bad = data[:a + 1] + (10 ** 9).to_bytes(4, "little") + data[a + 5:]  # the first array's byte count
        expect_rejected(d, bad, ext, [r"declares 1000000000 bytes", r"byte \d+", r"Points"], "vtu raw header too large")
        bad = data.replace(b'byte_order="LittleEndian"', b'byte_order="MiddleEndian"')
        expect_rejected(d, bad, ext, [r"byte_order 'MiddleEndian'"], "vtu unknown byte order")
        bad = data.replace(b'encoding="raw"', b'encoding="base85"')
        expect_rejected(d, bad, ext, [r"encoding 'base85'"], "vtu unknown appended encoding")
        bad = data.replace(b'format="appended"', b'format="hex"', 1)
        expect_rejected(d, bad, ext, [r"format 'hex'"], "vtu unknown DataArray format")
        bad = data.replace(b'byte_order="LittleEndian"', b'byte_order="BigEndian"')
        expect_rejected(d, bad, ext, [r"declares \d+ bytes|holds|expected"], "vtu raw data read with the wrong byte order")
    if "vtu_binary" in samples:
        ext, data = samples["vtu_binary"]
        i = data.index(b'format="binary"')
        j = data.index(b">", i) + 1
        while data[j:j + 1] in (b" ", b"\n"):
            j += 1
        bad = data[:j + 5] + b"*" + data[j + 6:]
        expect_rejected(d, bad, ext, [r"invalid character '\*' in base64", r"line \d+"], "vtu malformed base64")
    if "vtu_appended_raw_zlib" in samples:
        ext, data = samples["vtu_appended_raw_zlib"]
        a = data.index(b"_", data.index(b"<AppendedData")) + 1
        # first array: [1][block size][last][compressed size] (UInt32), then the zlib stream: break its body
        csize = int.from_bytes(data[a + 12:a + 16], "little")
        z = a + 16
        bad = data[:z + 2] + bytes(b ^ 0x5A for b in data[z + 2:z + csize]) + data[z + csize:]
        expect_rejected(d, bad, ext, [r"does not decompress", r"byte \d+"], "vtu broken zlib data")
        bad = data.replace(b'compressor="vtkZLibDataCompressor"', b'compressor="vtkLZ4DataCompressor"')
        expect_rejected(d, bad, ext, [r"compressor 'vtkLZ4DataCompressor' is not supported"], "vtu LZ4 compressor")
    if "vtp_default" in samples:
        ext, data = samples["vtp_default"]
        bad = data.replace(b"</PolyData>", b"</PolyDta>")
        expect_rejected(d, bad, ext, [r"closes <PolyData>", r"line \d+"], "vtp mismatched XML end tag")

print(f"{len(FAILURES)} failures")
sys.exit(1 if FAILURES else 0)
