#!/usr/bin/python3
"""Speed of the whole pipeline (issue 23): whisker_weave against Gmsh's all-hex
subdivision (tets, then Mesh.SubdivisionAlgorithm = 2) on the same surfaces.

usage: speed_table.py BUILD_DIR [--sizes 1k,6k,25k,50k] [--parts FILE...]
                      [--threads N] [--no-gmsh] [--no-title] [--gmsh-max-gb G]
                      [--gmsh-timeout S] > speed.md

For each part -- the Gmsh unit spheres of about the given numbers of quads
(made on the fly into a temporary folder with the make_sphere.py recipe;
`--sizes none` for no sphere, `--sizes h=0.07` for an explicit mesh size) and
every --parts file (.off/.obj/.vtk/.msh) -- it runs BUILD_DIR/bin/whisker_weave
with --report under /usr/bin/time (wall seconds, peak RSS), then, in a
separate process of its own (this script with --gmsh-child), loads the same
quad surface into Gmsh as a discrete surface, bounds a volume by it, meshes
it in 3D (Delaunay tets) with Mesh.SubdivisionAlgorithm = 2 and measures the
generate(3) seconds and the peak RSS of that process right after meshing;
the scaled Jacobian of Gmsh's hexes (Verdict's / VTK's HexScaledJacobian,
computed with numpy) is computed after that, in the same process, after the
Gmsh model is freed. Needs Debian's python3-gmsh (4.8) and numpy.

--gmsh-max-gb bounds the address space of the Gmsh process (default 16 GB):
Gmsh makes about 400 hexes per input quad on these surfaces, so a 50k quad
surface asks for about 20M hexes; past the bound it fails and is printed as
a failure instead of taking the machine's memory. --gmsh-timeout stops the
Gmsh process (and its process group) after S seconds of wall time: on the 25k
sphere its generate(3) ran for more than 12 minutes at 4 GB and growing.
"""
import datetime
import json
import math
import os
import resource
import shlex
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
# mesh sizes of make_sphere.py for the default sizes (quads measured with Gmsh 4.8.4)
SPHERE_SIZES = {"1k": 0.26, "6k": 0.1, "25k": 0.05, "50k": 0.034}  # 1232, 6.2k, 24.6k, ~51k quads


# ---------------------------------------------------------------------------------------------
# the Gmsh part, run in a child process of its own (--gmsh-child IN OUT.json THREADS)

def read_quad_surface(path):
    """(xyz: list of floats, 3 per node, quads: list of 0-based node indices, 4 per quad)"""
    ext = os.path.splitext(path)[1].lower()
    if ext == ".msh":
        import gmsh
        gmsh.open(path)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        index = {int(t): i for i, t in enumerate(tags)}
        quads, other = [], 0
        for t, _, nodes in zip(*gmsh.model.mesh.getElements(2)):
            if t == 3:
                quads += [index[int(n)] for n in nodes]
            else:
                other += len(nodes)
        if other:
            raise ValueError(f"{path}: the surface has faces that are not quadrilaterals")
        gmsh.model.remove()
        return list(coords), quads
    if ext in (".off", ".obj"):
        xyz, quads = [], []
        with open(path) as f:
            if ext == ".off":
                words = [w for line in f for w in line.split("#")[0].split()]
                if not words[0].upper().endswith("OFF"):
                    raise ValueError(f"{path}: not an OFF file")
                nv, nf = int(words[1]), int(words[2])
                k = 4
                xyz = [float(w) for w in words[k:k + 3 * nv]]
                k += 3 * nv
                for _ in range(nf):
                    n = int(words[k])
                    if n != 4:
                        raise ValueError(f"{path}: a face with {n} corners")
                    quads += [int(w) for w in words[k + 1:k + 5]]
                    k += 1 + n
            else:
                for line in f:
                    w = line.split()
                    if not w:
                        continue
                    if w[0] == "v":
                        xyz += [float(x) for x in w[1:4]]
                    elif w[0] == "f":
                        if len(w) != 5:
                            raise ValueError(f"{path}: a face with {len(w) - 1} corners")
                        quads += [int(x.split("/")[0]) - 1 for x in w[1:]]
        return xyz, quads
    if ext == ".vtk":
        import vtk
        r = vtk.vtkDataSetReader()
        r.SetFileName(path)
        r.Update()
        d = r.GetOutput()
        xyz = [c for i in range(d.GetNumberOfPoints()) for c in d.GetPoint(i)]
        quads = []
        for c in range(d.GetNumberOfCells()):
            cell = d.GetCell(c)
            if cell.GetNumberOfPoints() != 4:
                raise ValueError(f"{path}: a cell with {cell.GetNumberOfPoints()} points")
            quads += [cell.GetPointId(i) for i in range(4)]
        return xyz, quads
    raise ValueError(f"{path}: unknown surface format")


def hex_scaled_jacobian(xyz, hexes):
    """Verdict's hex scaled Jacobian (= VTK's HexScaledJacobian): the minimum of the
    normalised Jacobian at the 8 corners and at the centre. xyz (n, 3), hexes (m, 8)
    in VTK / Gmsh order. Returns (min, mean, number below 0) over the hexes."""
    import numpy as np
    corners = ((0, 1, 3, 4), (1, 2, 0, 5), (2, 3, 1, 6), (3, 0, 2, 7),
               (4, 7, 5, 0), (5, 4, 6, 1), (6, 5, 7, 2), (7, 6, 4, 3))
    tiny = sys.float_info.min
    lo, total, negative = math.inf, 0.0, 0
    chunk = 1 << 20
    for s in range(0, len(hexes), chunk):
        p = xyz[hexes[s:s + chunk]]  # (c, 8, 3)

        def normalised_det(a, b, c):
            la, lb, lc = (np.einsum("ij,ij->i", v, v) for v in (a, b, c))
            det = np.einsum("ij,ij->i", a, np.cross(b, c))
            bad = (la < tiny) | (lb < tiny) | (lc < tiny)
            with np.errstate(divide="ignore", invalid="ignore"):
                out = det / np.sqrt(la * lb * lc)
            return out, bad

        e1 = (p[:, 1] - p[:, 0]) + (p[:, 2] - p[:, 3]) + (p[:, 5] - p[:, 4]) + (p[:, 6] - p[:, 7])
        e2 = (p[:, 3] - p[:, 0]) + (p[:, 2] - p[:, 1]) + (p[:, 7] - p[:, 4]) + (p[:, 6] - p[:, 5])
        e3 = (p[:, 4] - p[:, 0]) + (p[:, 5] - p[:, 1]) + (p[:, 6] - p[:, 2]) + (p[:, 7] - p[:, 3])
        sj, bad = normalised_det(e1, e2, e3)
        for c, a, b, d in corners:
            j, b2 = normalised_det(p[:, a] - p[:, c], p[:, b] - p[:, c], p[:, d] - p[:, c])
            sj = np.minimum(sj, j)
            bad |= b2
        sj = np.where(bad, 0.0, sj)
        lo = min(lo, float(sj.min()))
        total += float(sj.sum())
        negative += int((sj < 0).sum())
    return lo, total / max(len(hexes), 1), negative


def gmsh_child(path, out, threads):
    import gmsh
    import numpy as np
    t_start = time.perf_counter()
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.NumThreads", threads)
    xyz, quads = read_quad_surface(path)
    gmsh.model.add("speed")
    s = gmsh.model.addDiscreteEntity(2)
    nn = len(xyz) // 3
    gmsh.model.mesh.addNodes(2, s, list(range(1, nn + 1)), xyz)
    gmsh.model.mesh.addElementsByType(s, 3, [], [q + 1 for q in quads])
    gmsh.model.geo.synchronize()
    loop = gmsh.model.geo.addSurfaceLoop([s])
    gmsh.model.geo.addVolume([loop])
    gmsh.model.geo.synchronize()
    gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 2)
    t_load = time.perf_counter()
    gmsh.model.mesh.generate(3)
    t_mesh = time.perf_counter()
    peak_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # kB on Linux
    # what a timeout during the rest (the scaled Jacobian of millions of hexes) leaves to the table
    json.dump({"mesh_seconds": t_mesh - t_load, "peak_mb_after_mesh": peak_kb / 1024.0, "partial": True},
              open(out, "w"))
    boundary = sum(len(n) // gmsh.model.mesh.getElementProperties(t)[3]
                   for t, _, n in zip(*gmsh.model.mesh.getElements(2)))
    other = {}
    for t in gmsh.model.mesh.getElementTypes(3):
        if t != 5:
            name = gmsh.model.mesh.getElementProperties(t)[0]
            other[name] = len(gmsh.model.mesh.getElementsByType(t)[0])
    tags, coords, _ = gmsh.model.mesh.getNodes()
    tags = np.asarray(tags, dtype=np.int64)  # (uint64 + int is float64 in numpy)
    coords = np.asarray(coords).reshape(-1, 3)
    nodes = gmsh.model.mesh.getElementsByType(5)[1] if 5 in gmsh.model.mesh.getElementTypes(3) else []
    hexes = np.asarray(nodes, dtype=np.int64).reshape(-1, 8) if len(nodes) else None
    del nodes
    gmsh.finalize()
    r = {"input_quads": len(quads) // 4, "boundary_faces": boundary, "load_seconds": t_load - t_start,
         "mesh_seconds": t_mesh - t_load, "peak_mb_after_mesh": peak_kb / 1024.0, "other_elements": other,
         "hexes": 0 if hexes is None else len(hexes)}
    if hexes is not None and len(hexes):
        where = np.zeros(int(tags.max()) + 1, dtype=np.int64)
        where[tags] = np.arange(len(tags))
        hexes = where[hexes]
        del where, tags
        r["sj_min"], r["sj_mean"], r["inverted"] = hex_scaled_jacobian(coords, hexes)
    json.dump(r, open(out, "w"))


# ---------------------------------------------------------------------------------------------
# the table

def timed(cmd, limit_bytes=None, timeout=None):
    """(returncode, wall seconds, peak RSS MB, stderr tail) of cmd run under /usr/bin/time; returncode
    "timeout" when it ran longer than `timeout` seconds (then its whole process group is killed)."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as tf:
        def pre():
            os.setsid()  # a process group of its own: a timeout kills /usr/bin/time and its child
            if limit_bytes:
                resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))
        p = subprocess.Popen(["/usr/bin/time", "-o", tf.name, "-f", "%e %M"] + cmd, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, preexec_fn=pre)
        try:
            _, stderr = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, 9)
            p.communicate()
            return "timeout", timeout, None, f"stopped after {timeout:g} s (--gmsh-timeout)"
        last = [l for l in open(tf.name).read().splitlines() if l.strip()]
        try:
            wall, kb = last[-1].split()
            wall, mb = float(wall), float(kb) / 1024.0
        except (IndexError, ValueError):
            wall, mb = None, None
        err = " ".join((stderr or "").strip().splitlines()[-2:])
        return p.returncode, wall, mb, err


def sphere(size, folder):
    if size.startswith("h="):
        h = float(size[2:])
    elif size in SPHERE_SIZES:
        h = SPHERE_SIZES[size]
    else:  # about N quads: 24.6k quads at h = 0.05, quads ~ 1/h^2
        n = float(size.lower().rstrip("k")) * (1000 if size.lower().endswith("k") else 1)
        h = 0.05 * math.sqrt(24600.0 / n)
    out = os.path.join(folder, f"sphere_{size.replace('=', '')}.msh")
    subprocess.run([sys.executable, os.path.join(HERE, "make_sphere.py"), str(h), out], check=True)
    return (f"sphere h {h:g}" if size.startswith("h=") else f"sphere {size} (h {h:g})"), out


def fmt(x, digits=3):
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.{digits}f}"
    return str(x)


def main(argv):
    if argv and argv[0] == "--gmsh-child":
        gmsh_child(argv[1], argv[2], int(argv[3]))
        return 0
    if not argv or argv[0].startswith("-"):
        print(__doc__, file=sys.stderr)
        return 2
    build, sizes, parts, threads, gmsh_on, max_gb = argv[0], ["1k", "6k", "25k", "50k"], [], 1, True, 16.0
    title = True
    gmsh_timeout = None
    i = 1
    while i < len(argv):
        a = argv[i]
        if a == "--sizes":
            sizes = [] if argv[i + 1] in ("", "none") else argv[i + 1].split(",")
            i += 2
        elif a == "--parts":
            i += 1
            while i < len(argv) and not argv[i].startswith("--"):
                parts.append(argv[i])
                i += 1
        elif a == "--threads":
            threads = int(argv[i + 1])
            i += 2
        elif a == "--no-title":  # make_tables.py writes the title and the command
            title = False
            i += 1
            continue
        elif a == "--no-gmsh":
            gmsh_on = False
            i += 1
        elif a == "--gmsh-max-gb":
            max_gb = float(argv[i + 1])
            i += 2
        elif a == "--gmsh-timeout":
            gmsh_timeout = float(argv[i + 1])
            i += 2
        else:
            print(f"unknown option {a}\n{__doc__}", file=sys.stderr)
            return 2
    exe = os.path.join(build, "bin", "whisker_weave")

    cpu = "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        rev = subprocess.run(["git", "-C", HERE, "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", HERE, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        rev = (rev + (" + uncommitted changes" if dirty else "")) if rev else "?"
    except OSError:
        rev = "?"
    try:
        import gmsh
        gmsh.initialize()
        gver = gmsh.option.getString("General.Version")
        gmsh.finalize()
    except ImportError:
        gver = None
    cmd = " ".join(shlex.quote(x) for x in [sys.executable] + [os.path.relpath(sys.argv[0])] + argv)

    if title:
        print("# Speed of the whole pipeline (issue 23)\n")
        print(f"`{cmd} > benchmark/Whisker_weaving/speed.md`\n")
    print(f"- date: {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}")
    print(f"- machine: nproc {os.cpu_count()}, CPU {cpu}, "
          f"memory {os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES') / 2**30:.1f} GB")
    print(f"- whisker_weave: {exe} --threads {threads} (commit {rev}); Gmsh {gver}, "
          f"General.NumThreads {threads}" + ("" if gmsh_on else " (not run: --no-gmsh)"))
    print("- ours: `whisker_weave IN -o OUT.vtk --report R.json --quiet --threads N`; stage seconds, hexes and "
          "scaled Jacobian from R.json; wall s and peak MB (max RSS) from `/usr/bin/time -f '%e %M'`; "
          "hexes/s = hexes / wall s; bytes/hex = peak RSS / hexes.")
    print("- Gmsh: a process of its own loads the same quads as a discrete surface, "
          "`geo.addSurfaceLoop` + `geo.addVolume`, `Mesh.SubdivisionAlgorithm = 2`, `generate(3)` (default "
          "Delaunay tets, pyramids on the quads, then every element split into hexes). **Its boundary is not "
          "the input**: each input quad is split into 4, and the volume has about 4 hexes per tet. Gmsh s = "
          "generate(3) only; Gmsh wall s = the whole process under /usr/bin/time (Python start, import, load, "
          "mesh, scaled Jacobian, about 0.3 s of Python start and import); Gmsh peak MB = that process' max RSS right after generate(3) (includes "
          "Python and the gmsh module, about 80 MB). Scaled Jacobian: Verdict's hex scaled Jacobian (VTK "
          "HexScaledJacobian, checked equal to vtkMeshQuality to 1e-15) computed with numpy on Gmsh's hexes; inverted = hexes with scaled Jacobian < 0 (ours: R.json `quality.inverted`). ratio = our total s / Gmsh s (our total includes reading the surface, validating and writing the mesh, about 0.02 s at 1k quads; Gmsh s includes neither loading nor the scaled Jacobian).")
    print("- Gmsh's tets are sized by the boundary edges and each gives 4 hexes, so from the same surface it "
          "makes far more hexes than we do (about 400 per input quad on the 1k sphere, we about 6): compare "
          "the µs per hex as well as the seconds.")
    print(f"- the Gmsh process' address space is limited to {max_gb:g} GB (--gmsh-max-gb); past it, it fails."
          + (f" It is stopped after {gmsh_timeout:g} s of wall time (--gmsh-timeout); then its columns say so, and "
             f"the ratio is a bound: our total s / {gmsh_timeout:g} s, Gmsh's generate(3) having taken longer "
             f"than that" if gmsh_timeout else "") + "\n")
    sys.stdout.flush()

    rows = []
    with tempfile.TemporaryDirectory() as d:
        items = [sphere(s, d) for s in sizes] + [(os.path.splitext(os.path.basename(p))[0], p) for p in parts]
        head = ("| part | quads | exit | our hexes | simplify s | weave s | resolve s | padding s | smooth s | "
                "untangle s | edge split s | inv. pillows s | polish s | validate+write s | total s | wall s | "
                "hexes/s | peak MB | bytes/hex | sj min | sj mean | inverted | Gmsh hexes | Gmsh s | Gmsh wall s | "
                "Gmsh peak MB | Gmsh sj min | Gmsh sj mean | Gmsh inverted | ratio ours/Gmsh |")
        table = [head, "|" + "---|" * head.count(" | ") + "---|"]
        notes = []
        for name, path in items:
            rj, out = os.path.join(d, "r.json"), os.path.join(d, "o.vtk")
            for f in (rj, out):
                if os.path.exists(f):
                    os.remove(f)
            rc, wall, mb, err = timed([exe, path, "-o", out, "--report", rj, "--quiet", "--threads", str(threads)])
            try:
                r = json.load(open(rj))
            except (OSError, ValueError):
                r = {}
            sec, m, q = r.get("seconds", {}), r.get("mesh", {}), r.get("quality", {})
            hexes = m.get("hexes") if rc == 0 else None
            quads = r.get("input", {}).get("quads")
            if rc != 0:
                notes.append(f"- {name}: **whisker_weave failed, exit status {rc}** ({err or 'no message'})")
            vw = sum(x for x in (sec.get("validate"), sec.get("write")) if x is not None) if sec else None
            g = {}
            if gmsh_on:
                gj = os.path.join(d, "g.json")
                if os.path.exists(gj):
                    os.remove(gj)
                grc, gwall, gmb, gerr = timed([sys.executable, os.path.abspath(__file__), "--gmsh-child", path, gj,
                                               str(threads)], int(max_gb * 2**30), gmsh_timeout)
                try:
                    g = json.load(open(gj))
                except (OSError, ValueError):
                    g = {}
                if grc == "timeout" and g.get("partial"):
                    notes.append(f"- {name}: Gmsh's generate(3) took {g['mesh_seconds']:.0f} s; the process was "
                                 f"stopped at {gmsh_timeout:g} s (--gmsh-timeout) before its hexes were counted and "
                                 "their scaled Jacobian computed")
                    g = {"mesh_seconds": g["mesh_seconds"], "peak_mb_after_mesh": g["peak_mb_after_mesh"],
                         "wall": None}
                elif grc == "timeout":
                    notes.append(f"- {name}: **Gmsh did not finish in {gmsh_timeout:g} s** and was stopped "
                                 "(--gmsh-timeout)")
                    g = {"timeout": gmsh_timeout}
                elif grc != 0 or not g or g.get("partial"):
                    notes.append(f"- {name}: **Gmsh failed, exit status {grc}** ({gerr or 'no message'})")
                    g = {"failed": grc}
                else:
                    g["wall"] = gwall
                    if quads is None:
                        quads = g.get("input_quads")
                    if g.get("other_elements"):
                        notes.append(f"- {name}: Gmsh also left {g['other_elements']}")
            ok = rc == 0 and hexes
            row = [name, fmt(quads), str(rc), fmt(hexes)]
            row += [fmt(sec.get(k)) for k in ("simplify", "weave", "resolve", "padding", "smooth", "untangle",
                                               "edge_split", "inverted_pillows", "polish")]
            row += [fmt(vw), fmt(sec.get("total")), fmt(wall, 2),
                    fmt(hexes / wall, 0) if ok and wall else "-", fmt(mb, 0),
                    fmt(mb * 2**20 / hexes, 0) if ok and mb else "-",
                    fmt(q.get("sj_min")) if ok else "-", fmt(q.get("sj_mean")) if ok else "-",
                    fmt(q.get("inverted")) if ok else "-"]
            if not gmsh_on:
                row += ["not run"] * 7 + ["-"]
            elif "failed" in g:
                row += [f"failed (exit {g['failed']})"] + ["-"] * 7
            elif "timeout" in g:
                row += ["-", f"> {g['timeout']:g}", f"> {g['timeout']:g}"] + ["-"] * 4
                row += [f"< {sec['total'] / g['timeout']:.2f}" if ok and sec.get("total") else "-"]
            else:
                row += [fmt(g.get("hexes")), fmt(g.get("mesh_seconds"), 2), fmt(g.get("wall"), 2),
                        fmt(g.get("peak_mb_after_mesh"), 0), fmt(g.get("sj_min")), fmt(g.get("sj_mean")),
                        fmt(g.get("inverted")),
                        fmt(sec["total"] / g["mesh_seconds"], 2) if ok and sec.get("total") and g.get("mesh_seconds") else "-"]
            table.append("| " + " | ".join(row) + " |")
            rows.append((name, hexes if ok else None, sec.get("total") if ok else None, wall if ok else None,
                         g.get("hexes"), g.get("mesh_seconds")))
            print(f"done {name}", file=sys.stderr)
        print("\n".join(table))
        if notes:
            print("\n" + "\n".join(notes))

    print("\n## Time per hex against hexes (ours sorted by hexes)\n")
    print("growth exponent = d log(total s) / d log(hexes) against the previous sphere row (1 = linear; "
          "only the spheres are one family of surfaces, so the other parts get none).\n")
    print("| part | our hexes | our total s | our µs/hex | growth exponent | Gmsh hexes | Gmsh s | Gmsh µs/hex |")
    print("|---|---|---|---|---|---|---|---|")
    prev = None
    for name, h, t, w, gh, gt in sorted(rows, key=lambda x: (x[1] is None, x[1] or 0)):
        exp = "-"
        sphere_row = name.startswith("sphere ")
        if sphere_row and h and t and prev and h != prev[0] and t > 0 and prev[1] > 0:
            exp = f"{math.log(t / prev[1]) / math.log(h / prev[0]):.2f}"
        print(f"| {name} | {fmt(h)} | {fmt(t)} | {fmt(t * 1e6 / h, 1) if h and t else '-'} | {exp} | {fmt(gh)} | "
              f"{fmt(gt, 2)} | {fmt(gt * 1e6 / gh, 2) if gh and gt else '-'} |")
        if sphere_row and h and t:
            prev = (h, t)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
