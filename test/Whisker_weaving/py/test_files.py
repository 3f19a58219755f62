"""The files of the whisker_weave program (issue 26, "Files") and --threads.

Every output path (-o, --surface-out, --report) is checked before meshing: a
missing folder, an unknown extension, a name too long, an output that is the
input or another output are usage errors (exit 2) and nothing is written or
removed. The outputs are written to temporaries and renamed together, so a
failing write leaves files of those names untouched. A 250-character output
name works. SIGINT / SIGTERM / SIGHUP leave no `.ww-tmp-*` file. An input that
is not a regular file (FIFO, character device, directory) is rejected at once
(exit 1). `--threads N` takes 1..1024.
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshcheck import FAILURES, check, run_program  # noqa: E402

BIN = os.path.join(os.environ["WW_BIN_DIR"], "whisker_weave")
DATA = os.path.join(os.environ["WW_TEST_DATA"], "corpus")
BOX = os.path.join(DATA, "good", "box_3x4x5.off")          # 60 hexes, a few ms
BIG_BOX = os.path.join(DATA, "good", "box_10x10x10.off")   # with --padding 10: 7000 hexes, seconds
BRACKET = os.path.join(DATA, "good", "l_bracket.off")      # about a minute
OTHER_BOX = os.path.join(DATA, "good", "box_2x2x2.off")     # the "existing" output: another mesh
failures = FAILURES  # meshcheck.check() records them


def run(args, cwd, timeout=600):
    return run_program(BIN, args, cwd, timeout)


def temporaries(d):
    return [os.path.join(r, f) for r, _, fs in os.walk(d) for f in fs if ".ww-tmp-" in f or f.endswith(".tmp")]


def contents(d):
    """name -> bytes of every file under d (symbolic links and special files: their kind)"""
    out = {}
    for r, dirs, fs in os.walk(d):
        for f in fs + [x for x in dirs if os.path.islink(os.path.join(r, x))]:
            p = os.path.join(r, f)
            rel = os.path.relpath(p, d)
            if os.path.islink(p):
                out[rel] = "link -> " + os.readlink(p)
            elif os.path.isfile(p):
                with open(p, "rb") as fh:
                    out[rel] = fh.read()
            else:
                out[rel] = "special"
    return out


def read(p):
    """the bytes of p, None when it does not exist"""
    try:
        with open(p, "rb") as fh:
            return fh.read()
    except FileNotFoundError:
        return None


def fresh_mesh(d, name="out.vtk"):
    """an existing out.vtk in d, another mesh than any this test makes"""
    rc, _, err = run([OTHER_BOX, "-o", name, "--quiet"], d)
    assert rc == 0, err
    return read(os.path.join(d, name))


# ------------------------------------------------------------------ 1. outputs checked before meshing
with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
    fresh_mesh(d)
    with open(os.path.join(d, "r.json"), "w") as fh:
        fh.write("an old report\n")
    os.mkdir(os.path.join(d, "folder.vtk"))
    os.mkfifo(os.path.join(d, "fifo.json"))
    long_name = "b" * 252 + ".off"  # 256 characters: more than NAME_MAX
    cases = [
        (["--surface-out", "nodir/s.off"], "does not exist"),
        (["--surface-out", "s.xyz"], "surface format"),
        (["--surface-out", "s"], "surface format"),
        (["--surface-out", "out.ply"], "surface format"),
        (["--surface-out", long_name], "too long"),
        (["--report", "nodir/r.json"], "does not exist"),
        (["--report", "out.vtk/r.json"], "not a directory"),
        (["--report", "folder.vtk"], "directory"),
        (["-o", "nodir/out.vtk", "--surface-out", "s.off"], "does not exist"),
        (["-o", "folder.vtk"], "directory"),
        (["-o", "out.stl"], "output format"),
        (["-o", "/dev/null"], "output format"),
        (["--report", "fifo.json"], "is a FIFO"),
        (["--report", ""], "needs a file name"),
    ]
    for extra, needle in cases:
        before = contents(d)
        args = [BOX] + extra
        if "-o" not in extra:
            args += ["-o", "out.vtk"]
        if "--report" not in extra:
            args += ["--report", "r.json"]
        rc, _, err = run(args, d)
        check(rc == 2, f"{extra}: usage error, exit 2 (got {rc}: {err.strip()})")
        check(needle in err, f"{extra}: the message says {needle!r} ({err.strip()!r})")
        after = contents(d)
        check(after == before, f"{extra}: nothing written, changed or removed "
                               f"(changed: {sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))})")
    check(not temporaries(d), f"bad outputs: no temporaries ({temporaries(d)})")

# a write that fails after the checks (the surface's folder removed while
# meshing): exit 4, nothing committed, the earlier mesh of that name intact
with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
    old = fresh_mesh(d)
    os.mkdir(os.path.join(d, "sub"))
    p = subprocess.Popen([BIN, BIG_BOX, "--padding", "10", "-o", "out.vtk", "--surface-out", "sub/s.off",
                          "--report", "r.json", "--progress"], cwd=d, stderr=subprocess.PIPE, text=True)
    seen = []
    for line in p.stderr:
        seen.append(line)
        if "weaving" in line:
            shutil.rmtree(os.path.join(d, "sub"))
            break
    rest = p.stderr.read()
    rc = p.wait(timeout=600)
    err = "".join(seen) + rest
    check(rc == 4, f"surface folder removed mid-run: exit 4 (got {rc}: {err.strip()[-300:]})")
    check("cannot write the surface" in err, f"surface folder removed: the message says so ({err.strip()[-300:]!r})")
    check(read(os.path.join(d, "out.vtk")) == old, "surface write failed: the existing out.vtk is untouched")
    check(not temporaries(d), f"surface write failed: no temporaries ({temporaries(d)})")
    check(sorted(os.listdir(d)) == ["out.vtk", "r.json"], f"surface write failed: only out.vtk and the report "
                                                           f"({sorted(os.listdir(d))})")
    rep = json.load(open(os.path.join(d, "r.json"))) if os.path.isfile(os.path.join(d, "r.json")) else {}
    check(rep.get("exit_status") == 4 and "surface" in rep.get("message", ""),
          f"surface write failed: the report says exit 4 and why ({rep.get('exit_status')}, {rep.get('message')!r})")

# ------------------------------------------------------------------ 2. an output that is the input or another output
with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
    sub = os.path.basename(d)
    rc, _, err = run([BOX, "-o", "m.vtk", "--surface-out", "in.vtk", "--quiet"], d)
    assert rc == 0, err
    shutil.copy(BOX, os.path.join(d, "in.off"))
    os.link(os.path.join(d, "in.vtk"), os.path.join(d, "hard.vtk"))
    os.symlink("in.vtk", os.path.join(d, "soft.vtk"))
    os.mkdir(os.path.join(d, "x"))
    cases = [
        (["in.vtk", "-o", "in.vtk"], "is the input"),
        (["in.vtk"], "give -o"),                               # the default output, INPUT's stem + .vtk
        (["./in.vtk", "-o", "in.vtk"], "is the input"),
        (["in.vtk", "-o", "./x/../in.vtk"], "is the input"),
        (["in.vtk", "-o", f"../{sub}/in.vtk"], "is the input"),
        (["in.vtk", "-o", os.path.join(d, "in.vtk")], "is the input"),
        (["in.vtk", "-o", "hard.vtk"], "is the input"),          # a hard link: the same inode
        (["in.vtk", "-o", "soft.vtk"], "is the input"),          # a symbolic link to the input
        (["in.off", "-o", "o.vtk", "--surface-out", "in.off"], "is the input"),
        (["in.off", "-o", "o.vtk", "--report", "./in.off"], "is the input"),
        (["in.off", "-o", "m.vtk", "--report", "m.vtk"], "same file"),       # existing
        (["in.off", "-o", "./m.vtk", "--report", "m.vtk"], "same file"),
        (["in.off", "-o", "new.vtk", "--report", "./new.vtk"], "same file"),  # not existing yet
        (["in.off", "-o", "new.vtk", "--surface-out", "x/../new.vtk"], "same file"),
        (["in.off", "-o", "new.vtk", "--surface-out", "s.off", "--report", "./s.off"], "same file"),
    ]
    for args, needle in cases:
        before = contents(d)
        rc, _, err = run(args, d)
        check(rc == 2, f"{args}: refused, exit 2 (got {rc}: {err.strip()})")
        check(needle in err, f"{args}: the message says {needle!r} ({err.strip()!r})")
        check(contents(d) == before, f"{args}: nothing written or changed (the input is intact)")
    check(not temporaries(d), "aliasing: no temporaries")

# ------------------------------------------------------------------ 3. long names
with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
    mesh = "m" * 246 + ".vtk"
    surf = "s" * 246 + ".off"
    rep = "r" * 245 + ".json"
    check(len(mesh) == 250 and len(surf) == 250 and len(rep) == 250, "the long names have 250 characters")
    rc, _, err = run([BOX, "-o", mesh, "--surface-out", surf, "--report", rep, "--quiet"], d)
    check(rc == 0, f"250-character output names: exit 0 (got {rc}: {err.strip()})")
    check(sorted(os.listdir(d)) == sorted([mesh, surf, rep]),
          f"250-character names: the three files, nothing else ({[n[:12] + '...' for n in os.listdir(d)]})")
    check(os.path.isfile(os.path.join(d, mesh)) and os.path.getsize(os.path.join(d, mesh)) > 100,
          "250-character name: the mesh is written")
    # 255, the longest a name can be on the usual file systems, and a replacement
    mesh255 = "n" * 251 + ".vtk"
    for i in range(2):
        rc, _, err = run([BOX, "-o", mesh255, "--quiet"], d)
        check(rc == 0, f"255-character output name (run {i + 1}): exit 0 (got {rc}: {err.strip()})")
    check(os.path.isfile(os.path.join(d, mesh255)), "255-character name: written")
    check(not temporaries(d), f"long names: no temporaries ({temporaries(d)})")
    rc, _, err = run([BOX, "-o", "n" * 252 + ".vtk"], d)
    check(rc == 2 and "too long" in err, f"256-character name: usage error naming the length (got {rc}: {err.strip()})")

# ------------------------------------------------------------------ 4. signals
SIGNAL_ARGS = ["-o", "out.vtk", "--surface-out", "s.off", "--report", "r.json"]


def after_signal(d, old, what, rc, sig):
    """no temporaries; either nothing of this run committed (the old out.vtk) or everything"""
    check(not temporaries(d), f"{what}: no temporaries left ({temporaries(d)})")
    names = sorted(os.listdir(d))
    untouched = names == ["out.vtk"] and read(os.path.join(d, "out.vtk")) == old
    complete = names == ["out.vtk", "r.json", "s.off"] and read(os.path.join(d, "out.vtk")) != old
    check(untouched or complete, f"{what}: all outputs or none (files {names}, rc {rc})")
    if rc != 0:
        check(rc == -sig, f"{what}: the exit status is the signal's ({rc}, expected {-sig})")
    return untouched


# (a) mid-run on a larger part, after a progress line
for sig, part, extra, when in [(signal.SIGINT, BRACKET, [], "smoothing"),
                               (signal.SIGTERM, BIG_BOX, ["--padding", "10"], "weaving"),
                               (signal.SIGHUP, BIG_BOX, ["--padding", "10"], "weaving")]:
    with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
        old = fresh_mesh(d)
        p = subprocess.Popen([BIN, part, "--progress"] + extra + SIGNAL_ARGS, cwd=d, stderr=subprocess.PIPE, text=True)
        got = False
        for line in p.stderr:
            if when in line:
                p.send_signal(sig)
                got = True
                break
        p.stderr.read()
        rc = p.wait(timeout=600)
        what = f"{signal.Signals(sig).name} after '{when}' on {os.path.basename(part)}"
        check(got, f"{what}: the progress line came")
        check(rc == -sig, f"{what}: killed by the signal (rc {rc})")
        check(after_signal(d, old, what, rc, sig), f"{what}: the existing out.vtk is untouched")

# (b) while the outputs are being written: the run is stopped as soon as a
# temporary appears, signalled, and resumed
caught = 0
for attempt in range(4):
    if caught:
        break
    with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
        old = fresh_mesh(d)
        p = subprocess.Popen([BIN, BIG_BOX, "--padding", "10", "--quiet"] + SIGNAL_ARGS, cwd=d)
        seen = False
        while p.poll() is None:
            if any(".ww-tmp-" in n for n in os.listdir(d)):
                p.send_signal(signal.SIGSTOP)
                seen = any(".ww-tmp-" in n for n in os.listdir(d))
                p.send_signal(signal.SIGTERM)
                p.send_signal(signal.SIGCONT)
                break
        rc = p.wait(timeout=600)
        if seen:
            caught += 1
            check(rc == -signal.SIGTERM, f"SIGTERM while writing: killed by the signal (rc {rc})")
        after_signal(d, old, f"SIGTERM while writing (attempt {attempt + 1})", rc, signal.SIGTERM)
check(caught > 0, "SIGTERM while writing: the signal came while a temporary existed in one of 4 attempts")

# (c) at any point of short runs
for i in range(24):
    sig = [signal.SIGINT, signal.SIGTERM, signal.SIGHUP][i % 3]
    with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
        old = fresh_mesh(d)
        p = subprocess.Popen([BIN, BOX, "--quiet"] + SIGNAL_ARGS, cwd=d)
        time.sleep(0.004 * i)
        p.send_signal(sig)
        rc = p.wait(timeout=60)
        after_signal(d, old, f"{signal.Signals(sig).name} after {4 * i} ms", rc, sig)

# ------------------------------------------------------------------ 5. inputs that are not regular files
with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
    os.mkfifo(os.path.join(d, "fifo.off"))
    os.symlink("/dev/zero", os.path.join(d, "zero.off"))
    os.mkdir(os.path.join(d, "folder.off"))
    for src, needle in [("fifo.off", "is a FIFO"), ("/dev/zero", "is a character device"),
                        ("zero.off", "is a character device"), ("folder.off", "is a directory")]:
        t0 = time.time()
        rc, _, err = run([src, "-o", "o.vtk", "--report", "r.json"], d, timeout=30)
        check(rc == 1, f"input {src}: rejected, exit 1 (got {rc}: {err.strip()})")
        check(needle in err and src in err, f"input {src}: the message names it and says {needle!r} ({err.strip()!r})")
        check(time.time() - t0 < 10, f"input {src}: promptly ({time.time() - t0:.1f} s)")
    check(sorted(os.listdir(d)) == ["fifo.off", "folder.off", "zero.off"], f"special inputs: nothing written ({os.listdir(d)})")

# ------------------------------------------------------------------ 6. --threads
with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
    for v in (["0"], ["abc"], ["1025"], ["-2"], ["1.5"], [""], []):
        rc, _, err = run([BOX, "--threads"] + v, d)
        check(rc == 2, f"--threads {v}: usage error, exit 2 (got {rc}: {err.strip()})")
        check("--threads" in err, f"--threads {v}: the message names the option ({err.strip()!r})")
    check(os.listdir(d) == [], "--threads usage errors: nothing written")
    meshes = {}
    for n in ("1", "2", "1024"):
        rc, _, err = run([BOX, "--threads", n, "-o", f"t{n}.vtk", "--quiet"], d)
        check(rc == 0, f"--threads {n}: exit 0 (got {rc}: {err.strip()})")
        meshes[n] = read(os.path.join(d, f"t{n}.vtk")) if rc == 0 else None
    check(meshes["1"] is not None and meshes["1"] == meshes["2"] == meshes["1024"],
          "--threads 1, 2 and 1024 give the same mesh")
    rc, out, _ = run(["--help"], d)
    check(rc == 0 and "--threads N" in out, "--help documents --threads")

# ------------------------------------------------------------------ 7. hostile numbers (data/hostile)
# overflowing indices, declared counts the file cannot hold, a coordinate
# of 1e150 and a flat surface: exit 1 at once, naming the real defect
HOSTILE = {
    "flat_surface.off": "encloses no volume",
    "huge_coordinate.off": "vertex 6 at (1, 1, 1e+150)",
    "huge_nodes.msh": "declares 999999999999 nodes",
    "huge_points.vtk": "POINTS declares 999999999999 points",
    "huge_vertex_count.off": "declares 1000000000000 vertices",
    "huge_vertices.mesh": "Vertices declares 999999999999 vertices",
    "max_cell_size.vtk": "cell 0 of polygons has 9223372036854775807 vertices",
    "min_face_index.obj": "relative vertex index -9223372036854775808",
    "min_vertex_index.mesh": "is -9223372036854775808 (MEDIT indices start at 1)",
}
hostile_dir = os.path.join(os.environ["WW_TEST_DATA"], "hostile")
check(sorted(os.listdir(hostile_dir)) == sorted(HOSTILE), "data/hostile holds exactly the expected files")
for name, needle in HOSTILE.items():
    with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
        t0 = time.time()
        rc, _, err = run([os.path.join(hostile_dir, name), "-o", "o.vtk", "--report", "r.json"], d, timeout=60)
        check(rc == 1, f"hostile {name}: exit 1 (got {rc}: {err.strip()[-300:]})")
        check(needle in err, f"hostile {name}: the message names the defect ({needle!r} in {err.strip()[-300:]!r})")
        check(time.time() - t0 < 10, f"hostile {name}: at once ({time.time() - t0:.1f} s)")
        check(os.listdir(d) == [], f"hostile {name}: nothing written ({os.listdir(d)})")

# ------------------------------------------------------------------ 8. the report of an exit-3 path
# it was written before the status was set: "exit_status": 0, "message": ""
with tempfile.TemporaryDirectory(prefix="ww-files-") as d:
    cone = os.path.join(os.environ["WW_TEST_DATA"], "heldout", "cone.off")  # its apex is in two quads only
    rc, _, err = run([cone, "--fixed-surface", "-o", "c.vtk", "--report", "r.json"], d)
    check(rc == 3, f"cone --fixed-surface: exit 3 (got {rc}: {err.strip()})")
    rep = json.load(open(os.path.join(d, "r.json"))) if os.path.exists(os.path.join(d, "r.json")) else {}
    check(rep.get("exit_status") == 3, f"cone --fixed-surface: the report says exit 3 ({rep.get('exit_status')})")
    check("only two quads" in rep.get("message", ""), f"cone --fixed-surface: the report says why ({rep.get('message')!r})")
    check(not os.path.exists(os.path.join(d, "c.vtk")), "cone --fixed-surface: no mesh written")

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("all file checks passed")
