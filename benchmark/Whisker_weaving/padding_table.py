#!/usr/bin/python3
"""The padding of the default (`--padding auto`) next to `--padding fewest`
(no padding first, then one layer, the first kept that meets the quality
goals), per part: padding
layers, hexes, the largest number of hexes at a node, scaled Jacobian min /
mean, seconds; one thread, the runs one after the other.

usage: padding_table.py BUILD_DIR SURFACE...
"""
import json
import os
import subprocess
import sys
import tempfile

GOAL_MIN, GOAL_MEAN = 0.2, 0.7


def run(exe, surface, mode):
    with tempfile.TemporaryDirectory() as d:
        p = subprocess.run([exe, surface, "-o", os.path.join(d, "o.vtk"), "--report", os.path.join(d, "r.json"),
                            "--quiet", "--threads", "1", "--padding", mode], capture_output=True, text=True)
        r = json.load(open(os.path.join(d, "r.json")))
    q, m = r.get("quality", {}), r.get("mesh", {})
    return {"exit": p.returncode, "layers": r.get("padding", {}).get("layers"), "hexes": m.get("hexes"),
            "valence": m.get("max_hexes_per_node"), "min": q.get("sj_min"), "mean": q.get("sj_mean"),
            "s": r.get("seconds", {}).get("total", 0.0)}


def cell(x):
    if x["exit"] != 0:
        return f"exit {x['exit']}"
    return f"{x['layers']}, {x['hexes']}, {x['valence']}, {x['min']:.3f} / {x['mean']:.3f}, {x['s']:.1f}"


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    exe = os.path.join(argv[0], "bin", "whisker_weave")
    print("| part | auto: layers, hexes, max hexes/node, sj min / mean, s | fewest: the same | hexes fewest/auto | "
          "mean fewest - auto | seconds fewest/auto | fewest meets the goals with fewer layers than auto |")
    print("|---|---|---|---|---|---|---|")
    total = {"auto": 0.0, "fewest": 0.0}
    unpadded_goal = fewer_goal = parts = 0
    for surface in argv[1:]:
        a, f = run(exe, surface, "auto"), run(exe, surface, "fewest")
        total["auto"] += a["s"]
        total["fewest"] += f["s"]
        parts += 1
        ok = f["exit"] == 0 and a["exit"] == 0
        goals = ok and f["min"] >= GOAL_MIN and f["mean"] > GOAL_MEAN
        met = goals and f["layers"] < a["layers"]
        unpadded_goal += goals and f["layers"] == 0
        fewer_goal += met
        name = os.path.splitext(os.path.basename(surface))[0]
        ratios = (f"{f['hexes'] / a['hexes']:.2f} | {f['mean'] - a['mean']:+.3f} | {f['s'] / max(a['s'], 1e-3):.2f}"
                  if ok else "- | - | -")
        print(f"| {name} | {cell(a)} | {cell(f)} | {ratios} | {('yes, ' + str(f['layers'])) if met else 'no'} |")
        sys.stdout.flush()
    print()
    print(f"- parts meshed without padding by `fewest`, meeting min >= {GOAL_MIN} and mean > {GOAL_MEAN}: "
          f"{unpadded_goal} of {parts}")
    print(f"- parts meshed by `fewest` with fewer layers than `auto`, meeting the goals: {fewer_goal} of {parts}")
    print(f"- seconds, all parts: auto {total['auto']:.1f}, fewest {total['fewest']:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
