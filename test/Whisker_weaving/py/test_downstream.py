#!/usr/bin/python3
"""Installs the package and builds a downstream project against it.

1. `cmake --install <build> --prefix <tmp>/prefix`, where <build> is the
   parent of WW_BIN_DIR (= <build>/bin, set by ctest);
2. checks that the headers and the CMake package files were installed;
3. configures test/Whisker_weaving/downstream with
   -DCMAKE_PREFIX_PATH=<tmp>/prefix (find_package(Whisker_weaving REQUIRED),
   target CGAL::Whisker_weaving) and checks that the package was found in
   the prefix, not in the source or build tree;
4. builds it and runs it: it weaves a 3x2x2 box and checks the hex count,
   then runs the README's library example (make_hex_mesh) on the bundled
   bent pipe and the written mesh is checked with VTK (meshcheck.py).

Every failing step is a failure, never a skip. The install needs every
installed target built (the whisker_weave program): build the project first.
"""
import glob
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", "downstream"))
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
TIMEOUT = 600


def fail(msg, out=None):
    print("FAIL " + msg)
    if out:
        print(out[-6000:])
    sys.exit(1)


def run(cmd, what, cwd=None):
    print("$ " + " ".join(cmd), flush=True)
    try:
        p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True, timeout=TIMEOUT)
    except (OSError, subprocess.TimeoutExpired) as e:
        fail("%s: %s" % (what, e))
    if p.returncode != 0:
        fail("%s (exit status %d)" % (what, p.returncode), p.stdout)
    print("ok   " + what)
    return p.stdout


def cache_value(cache_file, name):
    with open(cache_file) as f:
        for line in f:
            m = re.match(r"^%s:[A-Z]+=(.*)$" % re.escape(name), line.rstrip("\n"))
            if m:
                return m.group(1)
    return None


def under(path, root):
    path, root = os.path.realpath(path), os.path.realpath(root)
    return os.path.commonpath([path, root]) == root


def main():
    bin_dir = os.environ.get("WW_BIN_DIR")
    if not bin_dir:
        fail("WW_BIN_DIR is not set (the build's bin folder; ctest sets it)")
    build = os.path.dirname(os.path.abspath(bin_dir.rstrip("/")))
    cache = os.path.join(build, "CMakeCache.txt")
    if not os.path.isfile(cache):
        fail("no CMakeCache.txt in %s (WW_BIN_DIR=%s)" % (build, bin_dir))
    if not os.path.isfile(os.path.join(SOURCE, "CMakeLists.txt")):
        fail("the downstream project is missing: " + SOURCE)
    generator = cache_value(cache, "CMAKE_GENERATOR")
    compiler = cache_value(cache, "CMAKE_CXX_COMPILER")

    with tempfile.TemporaryDirectory(prefix="ww_downstream_") as tmp:
        prefix = os.path.join(tmp, "prefix")
        dbuild = os.path.join(tmp, "build")

        # 1. install
        run(["cmake", "--install", build, "--prefix", prefix], "cmake --install " + build)

        # 2. what was installed
        for rel in ["include/CGAL/Whisker_weaving.h", "include/CGAL/Whisker_weaving/weave.h",
                    "include/CGAL/Whisker_weaving/Hex_mesh.h", "include/CGAL/Whisker_weaving/generators.h"]:
            if not os.path.isfile(os.path.join(prefix, rel)):
                fail("not installed: " + rel)
        configs = glob.glob(os.path.join(prefix, "lib*", "**", "Whisker_weavingConfig.cmake"), recursive=True)
        if not configs:
            fail("not installed: <libdir>/cmake/Whisker_weaving/Whisker_weavingConfig.cmake")
        config_dir = os.path.dirname(configs[0])
        for f in ["Whisker_weavingConfigVersion.cmake", "Whisker_weavingTargets.cmake"]:
            if not os.path.isfile(os.path.join(config_dir, f)):
                fail("not installed: " + os.path.join(config_dir, f))
        print("ok   headers and package files installed in " + prefix)

        # 3. configure the downstream project against the prefix only
        cmd = ["cmake", "-S", SOURCE, "-B", dbuild, "-DCMAKE_PREFIX_PATH=" + prefix,
               "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"]
        if generator:
            cmd += ["-G", generator]
        if compiler:
            cmd += ["-DCMAKE_CXX_COMPILER=" + compiler]
        out = run(cmd, "configure the downstream project")
        found = cache_value(os.path.join(dbuild, "CMakeCache.txt"), "Whisker_weaving_DIR")
        if not found or not under(found, prefix):
            fail("Whisker_weaving was found in %r, not in the install prefix %s" % (found, prefix), out)
        m = re.search(r"CGAL::Whisker_weaving include directories: (.*)", out)
        if not m:
            fail("the downstream project did not report the include directories", out)
        incs = [d for d in m.group(1).strip().split(";") if d]
        if not incs or not all(under(d, prefix) for d in incs):
            fail("CGAL::Whisker_weaving includes %r: expected only folders of %s" % (incs, prefix), out)
        if any(under(d, REPO) for d in incs):
            fail("CGAL::Whisker_weaving points into the source tree: %r" % incs, out)
        print("ok   found the installed package: " + found)

        # 4. build and run
        run(["cmake", "--build", dbuild, "-j2"], "build the downstream project")
        exe = os.path.join(dbuild, "downstream")
        part = os.path.join(REPO, "examples", "Whisker_weaving", "data", "bent_pipe.off")
        out = run([exe, part], "run the downstream program", cwd=dbuild)
        print(out.strip())
        if "downstream: ok" not in out or "hexes=12" not in out or "inverted=0" not in out:
            fail("unexpected output of the downstream program", out)
        # the README's example wrote a mesh and its surface: an independent reader checks them
        sys.path.insert(0, HERE)
        from meshcheck import check_mesh
        hexes_only, n, conform, sj_min = check_mesh(os.path.join(dbuild, "part.vtk"),
                                                    os.path.join(dbuild, "part_surface.off"))
        if not (hexes_only and conform and sj_min > 0):
            fail("the README example's mesh: hexes only %s, conforming %s, VTK sj min %s" % (hexes_only, conform, sj_min))
        print("ok   the README example meshed bent_pipe: %d hexes, VTK sj min %.3f" % (n, sj_min))
    print("all ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
