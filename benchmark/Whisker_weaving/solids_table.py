#!/usr/bin/python3
"""Table of the several-body inputs (test/Whisker_weaving/data/multi): runs
BUILD/bin/whisker_weave on each and prints, per input, the exit status, the
components / solids / cavities, and per block the hexes and scaled Jacobian,
with the whole run's seconds and peak memory. When HEXCHECK (the independent
checker) is given, its verdict on the mesh against the written surface and
its Euler characteristic are added.

usage: solids_table.py BUILD_DIR [HEXCHECK.py] [-- WHISKER_WEAVE_OPTIONS...]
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
exe = os.path.join(args[0], "bin", "whisker_weave")
hexcheck = args[1] if len(args) > 1 else None
multi = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "test", "Whisker_weaving", "data", "multi")

print("| input | exit | components | solids | cavities | block: hexes, sj min / mean, inverted | hexes | sj min | sj mean | "
      "hexcheck --surface | Euler | seconds | peak MB |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for f in sorted(x for x in os.listdir(multi) if x.endswith(".off")):
    with tempfile.TemporaryDirectory() as d:
        t0 = time.time()
        p = subprocess.run([exe, os.path.join(multi, f), "-o", os.path.join(d, "m.vtk"), "--surface-out",
                            os.path.join(d, "s.off"), "--report", os.path.join(d, "r.json"), "--quiet"] + extra,
                           capture_output=True, text=True)
        dt = time.time() - t0
        r = json.load(open(os.path.join(d, "r.json"))) if os.path.exists(os.path.join(d, "r.json")) else {}
        i, m, q = r.get("input", {}), r.get("mesh", {}), r.get("quality", {})
        blocks = "; ".join(f"{s['block']}: {s['hexes']}, {s['sj_min']:.3f} / {s['sj_mean']:.3f}, {s['inverted']}"
                           for s in r.get("solids", [])) or (p.stderr.strip().split("\n")[-1][:120] if p.returncode else "")
        check, euler = "-", "-"
        if hexcheck and p.returncode == 0:
            c = subprocess.run(["/usr/bin/python3", hexcheck, os.path.join(d, "m.vtk"), "--surface", os.path.join(d, "s.off")],
                               capture_output=True, text=True)
            check = f"exit {c.returncode}"
            try:
                euler = json.loads(c.stdout)["euler_characteristic"]
            except (ValueError, KeyError):
                pass
        fmt = lambda x: "-" if x is None else (f"{x:.3f}" if isinstance(x, float) else str(x))
        print(f"| {f[:-4]} | {p.returncode} | {i.get('components', '-')} | {i.get('solids', '-')} | {i.get('cavities', '-')} | "
              f"{blocks} | {m.get('hexes', '-')} | {fmt(q.get('sj_min'))} | {fmt(q.get('sj_mean'))} | {check} | {euler} | "
              f"{dt:.0f} | {r.get('peak_memory_mb', '-')} |")
