#!/usr/bin/env python3
"""Meshes a circle body of N segments with viscous layers (first height 1e-4, the far field a
circle of 20 radii) for each --points N with `hymesh mesh` on one thread, and writes the table of
docs/mesher.md between its <!-- large circles begin/end --> marks and tests/bench/baselines/large_input.json:
cells, the meshing stages' time and the whole process's (checks, HDF5 and the picture included),
the time per output cell, the peak resident memory (the report's and /usr/bin/time's), bytes per
cell, and the memory estimate the pipeline makes before the stitch (pipeline.hpp, MemoryEstimate).

Usage: /usr/bin/python3 scripts/studies/large_input.py WORK [--hymesh BIN] [--points N ...] [--no-docs]
WORK keeps each run's folder and large_input.json."""
import argparse
import json
import math
import os
import pathlib
import re
import subprocess
import time

from doc_marks import write_between_marks

ROOT = pathlib.Path(__file__).resolve().parents[2]


def circle_case(work, n):
    loop = work / f"circle_{n}.dat"
    if not loop.exists():
        with open(loop, "w") as f:
            for k in range(n):
                t = 2.0 * math.pi * k / n
                f.write(f"{0.5 * math.cos(t):.17g} {0.5 * math.sin(t):.17g}\n")
    case = work / f"circle_{n}.toml"
    case.write_text(f"""name = "circle_{n}"
[[body]]
file = "{loop.name}"
name = "cylinder"
boundary = "wall"
first_height = 1.0e-4
growth = 0.2
[outer]
type = "circle"
distance = 20.0
segments = 128
boundary = "farfield"
[mesh]
aspect_ratio_limit = 4
min_spacing = 1.0e-4
output = "polygon"
formats = ["h5"]
""")
    return case


def mesh(args, n):
    case = circle_case(args.work, n)
    d = args.work / f"mesh_{n}"
    if d.exists():
        subprocess.run(["rm", "-rf", str(d)], check=True)
    cmd = ["/usr/bin/time", "-f", "peak-kb %M", args.hymesh, "mesh", str(case), "-o", str(d), "-q"]
    t0 = time.monotonic()
    rc = subprocess.run(cmd, env=dict(os.environ, OMP_NUM_THREADS="1"), stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    if rc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)}: exit {rc.returncode}\n{rc.stderr}")
    r = json.load(open(d / "report.json"))
    cells = sum(r["cells_by_region"].values())
    stages = {t["stage"]: t["seconds"] for t in r["timings"]}
    peak = int(re.search(r"peak-kb (\d+)", rc.stderr).group(1)) * 1024
    return {"points": n, "cells": cells, "stitch_cells": r["cells_by_region"]["stitch"],
            "meshing_s": r["total_seconds"], "stitch_s": stages["carve_stitch"], "process_s": wall,
            "peak_bytes": peak, "report_peak_bytes": r["memory"]["peak_bytes"],
            "estimated_cells": r["memory"]["estimated_cells"], "estimated_bytes": r["memory"]["estimated_bytes"],
            "valid": r["valid"]}


def table(rows):
    base = rows[0]
    head = ["| segments | cells | meshing s | of it stitch s | whole process s | us per cell (process) | "
            "time vs first row (points ratio) | peak MiB | bytes per cell | estimated cells | estimated MiB |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    body = []
    for r in rows:
        body.append(f"| {r['points']:,} | {r['cells']:,} | {r['meshing_s']:.1f} | {r['stitch_s']:.1f} | "
                    f"{r['process_s']:.1f} | {1e6 * r['process_s'] / r['cells']:.1f} | "
                    f"{r['process_s'] / base['process_s']:.1f}x ({r['points'] / base['points']:.0f}x) | "
                    f"{r['peak_bytes'] / 2**20:.0f} | {r['peak_bytes'] / r['cells']:.0f} | "
                    f"{r['estimated_cells']:,} | {r['estimated_bytes'] / 2**20:.0f} |")
    return "\n".join(head + body)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("work", type=pathlib.Path)
    ap.add_argument("--hymesh", default=str(ROOT / "build/app/hymesh"))
    ap.add_argument("--points", type=int, nargs="*", default=[100000, 300000, 1000000])
    ap.add_argument("--no-docs", action="store_true")
    args = ap.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    rows = []
    for n in args.points:
        rows.append(mesh(args, n))
        print(json.dumps(rows[-1]), flush=True)
    json.dump(rows, open(args.work / "large_input.json", "w"), indent=1)
    text = table(rows)
    print(text)
    if not args.no_docs:
        write_between_marks(ROOT / "docs/mesher.md", "large", {"circles": text})
        out = ROOT / "tests/bench/baselines/large_input.json"
        json.dump({"command": "scripts/studies/large_input.py WORK", "threads": 1, "rows": rows}, open(out, "w"),
                  indent=1)


if __name__ == "__main__":
    main()
