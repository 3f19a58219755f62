#!/usr/bin/python3
"""Table of the inputs that are not one ball: by default the several-body
inputs (test/Whisker_weaving/data/multi/*.off; an inclusion is an assembly:
its blocks are the regions), or the files given after
--inputs (solids with through-holes: benchmark/Whisker_weaving/handles.md).
Runs BUILD/bin/whisker_weave on each and prints, per input, the exit
status, the components / solids / cavities, the genus and cuts (loop edges /
disc quads) of each solid, per block the hexes and scaled Jacobian, with the
whole run's seconds and peak memory. When HEXCHECK (the independent checker)
is given, its verdict on the mesh against the written surface and its Euler
characteristic are added.

usage: solids_table.py BUILD_DIR [HEXCHECK.py] [--inputs FILE.off ...] [-- WHISKER_WEAVE_OPTIONS...]
"""
import json
import os
import subprocess
import sys
import tempfile
import time

args = sys.argv[1:]
extra = args[args.index("--") + 1:] if "--" in args else []
args = args[:args.index("--")] if "--" in args else args
inputs = args[args.index("--inputs") + 1:] if "--inputs" in args else []
args = args[:args.index("--inputs")] if "--inputs" in args else args
exe = os.path.join(args[0], "bin", "whisker_weave")
hexcheck = args[1] if len(args) > 1 else None
multi = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "test", "Whisker_weaving", "data", "multi")
if not inputs:
    inputs = [os.path.join(multi, x) for x in sorted(os.listdir(multi)) if x.endswith(".off")]

print("| input | exit | components | solids | cavities | genus | cuts: loop edges / disc quads | "
      "block: hexes, sj min / mean, inverted | hexes | sj min | sj mean | hexcheck --surface | Euler | seconds | peak MB |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for path in inputs:
    f = os.path.basename(path)
    with tempfile.TemporaryDirectory() as d:
        t0 = time.time()
        p = subprocess.run([exe, path, "-o", os.path.join(d, "m.vtk"), "--surface-out",
                            os.path.join(d, "s.off"), "--report", os.path.join(d, "r.json"), "--quiet"] + extra,
                           capture_output=True, text=True)
        dt = time.time() - t0
        r = json.load(open(os.path.join(d, "r.json"))) if os.path.exists(os.path.join(d, "r.json")) else {}
        i, m, q = r.get("input", {}), r.get("mesh", {}), r.get("quality", {})
        blocks = "; ".join(f"{s['block']}: {s['hexes']}, {s['sj_min']:.3f} / {s['sj_mean']:.3f}, {s['inverted']}"
                           for s in r.get("solids", r.get("regions", []))) or (p.stderr.strip().split("\n")[-1][:120] if p.returncode else "")
        check, euler = "-", "-"
        if hexcheck and p.returncode == 0:
            # an assembly's --surface-out is its complex (interfaces included),
            # not the mesh's boundary: the whole mesh alone, then
            assembly = "regions" in r
            c = subprocess.run(["/usr/bin/python3", hexcheck, os.path.join(d, "m.vtk")] +
                               ([] if assembly else ["--surface", os.path.join(d, "s.off")]),
                               capture_output=True, text=True)
            check = f"exit {c.returncode}" + (" (an assembly: without --surface)" if assembly else "")
            try:
                euler = json.loads(c.stdout)["euler_characteristic"]
            except (ValueError, KeyError):
                pass
        fmt = lambda x: "-" if x is None else (f"{x:.3f}" if isinstance(x, float) else str(x))
        genus = ", ".join(str(g) for g in i.get("genus", [])) or "-"
        cuts = "; ".join(", ".join(f"{c['loop_edges']} / {c['disc_quads']}" for c in s.get("cuts", []))
                         for s in r.get("solids", []) if s.get("cuts")) or "-"
        print(f"| {f[:-4]} | {p.returncode} | {i.get('components', '-')} | {i.get('solids', '-')} | {i.get('cavities', '-')} | "
              f"{genus} | {cuts} | {blocks} | {m.get('hexes', '-')} | {fmt(q.get('sj_min'))} | {fmt(q.get('sj_mean'))} | {check} | {euler} | "
              f"{dt:.0f} | {r.get('peak_memory_mb', '-')} |")
