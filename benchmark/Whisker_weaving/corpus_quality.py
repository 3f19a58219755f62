#!/usr/bin/python3
"""End-to-end table over the corpus: runs build/bin/whisker_weave on every
good/ and small/ surface and prints hexes, quality and per-stage seconds.

usage: corpus_quality.py BUILD_DIR [CORPUS_DIR | FOLDER] [-- WHISKER_WEAVE_OPTIONS...]
(FOLDER: a folder of surfaces, e.g. test/Whisker_weaving/data/heldout)
(e.g. `-- --padding 0` for the table without padding layers)
"""
import json
import os
import subprocess
import sys
import tempfile

args = sys.argv[1:]
extra = args[args.index("--") + 1:] if "--" in args else []
args = args[:args.index("--")] if "--" in args else args
build = args[0]
corpus = args[1] if len(args) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "test",
                                                            "Whisker_weaving", "data", "corpus")
exe = os.path.join(build, "bin", "whisker_weave")
print("| surface | exit | hexes | sj min | sj mean | condition max | < 0.2 | < 0.5 | inverted | max hexes/node | "
      "edge splits | hexes pillowed around inverted | padding layers | first smoothing: sweeps kept (inverted without / with) | simplify s | weave s | resolve s | padding s | smooth s | untangle s | edge split s | inverted pillows s | polish s | total s | peak MB |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
subs = [s for s in ("good", "small") if os.path.isdir(os.path.join(corpus, s))] or ["."]
for sub in subs:  # the corpus' good/ and small/, or a folder of surfaces (data/heldout)
    for f in sorted(x for x in os.listdir(os.path.join(corpus, sub)) if x.endswith((".off", ".obj", ".vtk", ".msh"))):
        with tempfile.TemporaryDirectory() as d:
            p = subprocess.run([exe, os.path.join(corpus, sub, f), "-o", os.path.join(d, "o.vtk"), "--report",
                                os.path.join(d, "r.json"), "--quiet"] + extra, capture_output=True, text=True)
            r = json.load(open(os.path.join(d, "r.json")))
            q, m, s = r.get("quality", {}), r.get("mesh", {}), r.get("seconds", {})
            fs = r.get("first_smoothing", {})
            first = (f"{fs.get('plain_sweeps')} ({fs.get('inverted_after_guarded')} / {fs.get('inverted_after_plain')})"
                     if fs.get("inverted_after_guarded") else (str(fs["plain_sweeps"]) if fs else "-"))
            fmt = lambda x: "-" if x is None else (f"{x:.3f}" if isinstance(x, float) else str(x))
            print(f"| {f[:-4]} | {p.returncode} | {m.get('hexes')} | {fmt(q.get('sj_min'))} | {fmt(q.get('sj_mean'))} | {fmt(q.get('condition_max'))} | "
                  f"{q.get('below_0_2')} | {q.get('below_0_5')} | {q.get('inverted')} | {m.get('max_hexes_per_node')} | "
                  f"{q.get('edge_splits')} | {q.get('inverted_pillowed')} | {r.get('padding', {}).get('layers')} | {first} | {fmt(s.get('simplify'))} | {fmt(s.get('weave'))} | "
                  f"{fmt(s.get('resolve'))} | {fmt(s.get('padding'))} | {fmt(s.get('smooth'))} | "
                  f"{fmt(s.get('untangle'))} | {fmt(s.get('edge_split'))} | {fmt(s.get('inverted_pillows'))} | {fmt(s.get('polish'))} | {fmt(s.get('total'))} | {r.get('peak_memory_mb')} |")
            sys.stdout.flush()
