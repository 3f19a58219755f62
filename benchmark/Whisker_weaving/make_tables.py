#!/usr/bin/python3
"""Regenerates every table of benchmark/Whisker_weaving/*.md: runs the
command that makes each one and writes the file with a header (what it
measures, the command, the date, the commit, the machine and its load).
Each file holds today's numbers only; earlier numbers are in git's history.

usage: make_tables.py BUILD_DIR [--only NAME[,NAME...]] [--list] [--shared DIR]

BUILD_DIR   a Release build with BUILD_TESTING=ON (bin/whisker_weave and
            bench_bin/bench_*: `cmake --build BUILD_DIR`)
--only      regenerate these tables only (names: --list)
--shared    the folder with tools/hexcheck.py and tools/blockcheck.py, the
            independent checkers (default ../shared, next to the clone);
            without it the tables that use them are skipped
Run from anywhere; paths are taken relative to the repository root.
"""
import datetime
import os
import shlex
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
PY = "/usr/bin/python3"
DATA = "test/Whisker_weaving/data"
HELDOUT = sorted(os.path.join(DATA, "heldout", f) for f in os.listdir(os.path.join(ROOT, DATA, "heldout"))
                 if f.endswith(".off"))
GENUS = [f"{DATA}/corpus/genus/torus.off"] + [f"{DATA}/genus/{n}.off" for n in (
    "ring", "block_hole", "plate2", "plate5", "bracket_holes", "tube_handle", "grille3", "flange4",
    "hollow_sphere", "solid_in_cavity", "box_cavity", "tank_two_cavities", "cylinder_cavity")]

# name: (file, title, what it measures, command (BUILD and SHARED substituted), needs the checkers)
TABLES = {
    "quality": ("quality.md", "End to end over the corpus: hexes and quality",
                "The `whisker_weave` program with default options (one thread) on every surface of the "
                "corpus' good/ and small/ folders: loop simplification, weave, paper §5 resolution, "
                "padding, smoothing, untangling, quality optimisation, validity check. Scaled Jacobian as "
                "Verdict defines it. Exit 0 = a valid mesh was written; 3 = no valid mesh. Seconds per "
                "stage from the program's `--report`.",
                [PY, "benchmark/Whisker_weaving/corpus_quality.py", "BUILD", "--", "--threads", "1"], False),
    "heldout": ("heldout.md", "Held-out parts: end to end on surfaces nothing was tuned on",
                "The same table as quality.md on `test/Whisker_weaving/data/heldout` (Gmsh 4.8.4 / "
                "OpenCASCADE CAD parts; no setting of the program was tuned on them).",
                [PY, "benchmark/Whisker_weaving/corpus_quality.py", "BUILD", DATA + "/heldout", "--", "--threads",
                 "1"], False),
    "speed": ("speed.md", "Speed of the whole pipeline (issue 23)",
              "Per part: seconds per stage, hexes per second, peak memory and quality, next to Gmsh's all-hex "
              "subdivision of the same surface in the same run (the column definitions follow the table "
              "script's own notes below).",
              [PY, "benchmark/Whisker_weaving/speed_table.py", "BUILD", "--no-title", "--sizes", "1k,6k,25k,50k",
               "--threads", "2", "--gmsh-timeout", "300", "--parts"] + HELDOUT, False),
    "fixed_surface": ("fixed_surface.md", "A fixed surface: the paired-element route next to the modified surface (issue 21)",
                      "The `whisker_weave` program on each input with `--fixed-surface` (the surface kept bit for "
                      "bit; loops crossing themselves go through the layer of paired elements, paired_elements.h) "
                      "and without it (loop simplification may change the surface), one thread. `hexcheck "
                      "--surface INPUT` = the independent checker against the input itself, without "
                      "`--allow-modified-surface`. Bound = the sine of the input's largest quad corner angle, "
                      "above which no hex on that corner can be. The real parts are few: each takes minutes "
                      "on this route. filleted_box is a held-out part.",
                      [PY, "benchmark/Whisker_weaving/fixed_surface_table.py", "BUILD", "SHARED/tools/hexcheck.py",
                       "--timeout", "1200", "--"] + [f"{DATA}/corpus/small/{n}.off" for n in (
                           "eppstein", "fig10", "geode_template", "octagonal_spindle", "schneiders_pyramid",
                           "tetra_dice")] + [f"{DATA}/corpus/good/box_3x4x5.off", f"{DATA}/corpus/good/bent_pipe.off",
                                             f"{DATA}/heldout/filleted_box.off"], True),
    "solids": ("solids.md", "Several bodies in one input (solids.h)",
               "Inputs of several closed components (`test/Whisker_weaving/data/multi`, made by its "
               "`make_multi.py`): the components validated one by one, told apart by containment and "
               "orientation, every solid meshed on its share of the threads; a `block` per solid (an "
               "inclusion is an assembly: its blocks are its regions). `hexcheck` = the independent "
               "checker on the mesh and the written surface.",
               [PY, "benchmark/Whisker_weaving/solids_table.py", "BUILD", "SHARED/tools/hexcheck.py"], True),
    "handles": ("handles.md", "Solids that are not one ball: through-holes and cavities",
                "Solids of genus g > 0 (the corpus torus and the Gmsh parts of `test/Whisker_weaving/data/genus`, "
                "made by its `make_genus.py`) are cut along g quad discs into a ball (handles.h); solids "
                "with cavities are cut into balls by planes along quad annuli (internal/cavity_cut.h). "
                "Euler characteristic of a valid mesh: 1 - g for a handlebody, 1 + cavities for a ball "
                "with cavities. Held out of all tuning: grille3, flange4, box_cavity, tank_two_cavities.",
                [PY, "benchmark/Whisker_weaving/solids_table.py", "BUILD", "SHARED/tools/hexcheck.py",
                 "--inputs"] + GENUS, True),
    "assemblies": ("assemblies.md", "Assemblies: regions sharing interface quads (assemblies.h)",
                   "The regions' loops of a quad surface complex made simple together (each interface changed "
                   "alike for its two regions: `simplify_assembly_loops()`; column quads), then every region "
                   "meshed with that surface fixed, the regions side by side on the threads, the meshes joined "
                   "on the complex's vertices (a `block` per region); 1 and 2 threads; `blockcheck` and "
                   "`hexcheck` = the independent checkers. Inputs: `test/Whisker_weaving/data/assemblies`, two "
                   "larger ones the script makes and unstructured ones it makes with Gmsh: tuned_* (held out "
                   "at first; each failed in a table run and was then used to build the simplification) and "
                   "held_* (not used to build or tune it), and Gmsh's multi-volume demos (demo_*: gmsh-doc's "
                   "boolean/compsolid.geo, compsolid2.geo, simple5.geo and tutorial/t16.geo, every mesh size "
                   "set by the script).",
                   [PY, "benchmark/Whisker_weaving/assemblies_table.py", "BUILD", "SHARED/tools/blockcheck.py",
                    "SHARED/tools/hexcheck.py"], True),
    "padding": ("padding.md", "Padding: the default next to the fewest layers that meet the goals (issue 24)",
                "The `whisker_weave` program with `--padding auto` (the default: two padding layers after a "
                "weave with degeneracies, a third when the goals are missed) and with `--padding fewest` (first "
                "no padding, then one layer, the first kept that is valid with scaled Jacobian min >= 0.2 and "
                "mean > 0.7; else the default's attempts, the better mesh kept), one thread, on the corpus' real and small parts and the "
                "held-out parts. Max hexes/node = the most hexes at one node of the mesh.",
                [PY, "benchmark/Whisker_weaving/padding_table.py", "BUILD"] + [
                    f"{DATA}/corpus/good/{n}.off" for n in ("bent_pipe", "box_holes", "cylinder", "l_bracket")] + [
                    f"{DATA}/corpus/small/{n}.off" for n in ("eppstein", "fig10", "geode_template",
                                                              "octagonal_spindle", "schneiders_pyramid")] + HELDOUT,
                False),
    "thin_walls": ("thin_walls.md", "Thin walls: parts whose walls are one or two quads thick (issue 24)",
                   "The `whisker_weave` program, one thread, with the default padding and with `--padding 0`, on "
                   "the parts of `test/Whisker_weaving/data/thin` (made by its make_thin.py; nothing was tuned on "
                   "them); hexcheck = the independent checker on the written mesh against the input "
                   "(`--allow-modified-surface`: loop simplification changes the surface). Hexes pillowed "
                   "around inverted = the hexes of the pillows around hexes the untangling left inverted "
                   "(`pillow_inverted_hexes()`).",
                   [PY, "benchmark/Whisker_weaving/thin_walls_table.py", "BUILD", "SHARED/tools/hexcheck.py",
                    "--timeout", "1200", "--"] + [f"{DATA}/thin/{n}.off" for n in (
                        "thin_plate", "cup", "thin_angle", "ribbed_plate", "bowl")], True),
    "weave": ("weave.md", "The weave alone: speed, memory, growth",
              "`weave()` on regular box surfaces of n x n x n quads per side (each yields exactly n³ hexes): "
              "building the front, curve weights, shrinking every curve, extracting the mesh and counting "
              "degeneracies; each size in its own process, single-threaded, the fastest of the repeats.",
              ["BUILD/bench_bin/bench_weave", "--repeat", "5", "10", "22", "47", "100"], False),
    "simplify_loops": ("simplify_loops.md", "Loop simplification (paper §3)",
                       "`simplify_loops()` with default options on the corpus (good/, small/ and "
                       "bad/odd_quad_count.off): quads, self-intersections and loops before and after, "
                       "collapses and pillows, quad corner angles (degrees; `mean min` = the mean over quads "
                       "of each quad's smallest corner angle), seconds.",
                       ["BUILD/bench_bin/bench_simplify_loops"], False),
    "resolve": ("resolve.md", "From hex complex to hex mesh (paper §5): degeneracies before and after",
                "The weave with the default policy, then `resolve_degeneracies()`. Counts are those of the "
                "detectors of resolve_degeneracies.h (pairs of hexes); `valid (topology)` is "
                "`check_hex_mesh(mesh, &surface, true)`, as `hexcheck.py --topology-only`.",
                ["BUILD/bench_bin/bench_resolve"], False),
    "policy": ("policy.md", "Local rules: default policy against none (paper §4.2)",
               "The weave on the corpus (loop-simplified first where needed) with the default policy, with "
               "`none` (the pure algorithm) and with variants: rule relaxations (rule sets switched off by "
               "the engine's restarts), degeneracies left for paper §5, highest node valence, seconds.",
               ["BUILD/bench_bin/bench_policy"], False),
    "untangle": ("untangle.md", "Untangling and smoothing",
                 "Structured block meshes of four shapes (unit box; quarter cylinder shell; spherical shell "
                 "sector; box twisted by 60 degrees) up to 99 452 hexes, every interior node moved by a random "
                 "vector (amplitude times its shortest edge) so that many hexes invert, surface nodes fixed; "
                 "`untangle()` alone and after `smooth()`. SJ = scaled Jacobian; inverted = SJ <= 0.",
                 ["BUILD/bench_bin/bench_untangle"], False),
}


def git(*a):
    try:
        return subprocess.run(["git", "-C", ROOT] + list(a), capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


def machine():
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return f"nproc {os.cpu_count()}, {cpu}, {mem:.1f} GB"


def main(argv):
    if not argv or argv[0].startswith("-"):
        print(__doc__)
        return 2
    build, only, shared = os.path.abspath(argv[0]), list(TABLES), os.path.normpath(os.path.join(ROOT, "..", "shared"))
    i = 1
    while i < len(argv):
        if argv[i] == "--only" and i + 1 < len(argv):
            only = argv[i + 1].split(",")
            i += 2
        elif argv[i] == "--shared" and i + 1 < len(argv):
            shared = os.path.abspath(argv[i + 1])
            i += 2
        elif argv[i] == "--list":
            for k, t in TABLES.items():
                print(f"{k:16s} {t[0]}")
            return 0
        else:
            print(f"make_tables.py: unknown argument {argv[i]}", file=sys.stderr)
            return 2
    for name in only:
        if name not in TABLES:
            print(f"make_tables.py: no table named {name} (--list)", file=sys.stderr)
            return 2
    have_checkers = os.path.isfile(os.path.join(shared, "tools", "hexcheck.py"))
    status = 0
    for name in only:
        fname, title, what, cmd, checkers = TABLES[name]
        if checkers and not have_checkers:
            print(f"make_tables.py: {name}: skipped (no checkers in {shared}/tools)", file=sys.stderr)
            status = 1
            continue
        argv_run = [a.replace("BUILD", build).replace("SHARED", shared) for a in cmd]
        shown = " ".join(shlex.quote(a.replace(build, os.path.relpath(build, ROOT)).replace(
            shared, os.path.relpath(shared, ROOT))) for a in argv_run)
        print(f"make_tables.py: {name}: {shown}", file=sys.stderr)
        load = os.getloadavg()
        t0 = time.time()
        p = subprocess.run(argv_run, cwd=ROOT, capture_output=True, text=True)
        seconds = time.time() - t0
        if p.returncode != 0 and not p.stdout.strip():
            print(f"make_tables.py: {name}: the command failed (exit {p.returncode}):\n{p.stderr}", file=sys.stderr)
            status = 1
            continue
        commit = git("rev-parse", "--short", "HEAD") + (" + uncommitted changes" if git("status", "--porcelain",
                                                                                         "--untracked-files=no") else "")
        head = [f"# {title}", "", what, "",
                f"Made by `{PY} benchmark/Whisker_weaving/make_tables.py {os.path.relpath(build, ROOT)} --only {name}`, "
                "which ran:", "", "```sh", shown, "```", "",
                f"- date: {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')}; commit {commit}",
                f"- machine: {machine()}; load average before the run {load[0]:.2f}, {load[1]:.2f}, {load[2]:.2f} "
                f"(other processes share the 2 cores: seconds are noisy, counts and quality are not)",
                f"- the command took {seconds:.0f} s" + (f" and exited {p.returncode}" if p.returncode else ""), ""]
        with open(os.path.join(HERE, fname), "w") as f:
            f.write("\n".join(head) + "\n" + p.stdout.rstrip() + "\n")
        print(f"make_tables.py: {name}: wrote benchmark/Whisker_weaving/{fname} ({seconds:.0f} s)", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
