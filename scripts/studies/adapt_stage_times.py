#!/usr/bin/python3
"""Per-cycle figures and stage times of one `hymesh adapt` run, as a Markdown table.

Usage: /usr/bin/python3 scripts/studies/adapt_stage_times.py DIR [--md OUT.md]

DIR is the output of `hymesh adapt CASE -o DIR` (its report.json, or the cycle-K/report.json
files of a loop still running). Columns: cells, CL, CD, CM, iterations, residual drop (orders,
the transfer's share included), converged, then the seconds of each stage (mesh, transfer,
solve, metric, write) and of the whole cycle; a last row sums the times.
"""
import argparse
import json
import os


def cycles_of(d):
    if os.path.exists(os.path.join(d, "report.json")):
        return json.load(open(os.path.join(d, "report.json")))["cycles"]
    found = [json.load(open(os.path.join(d, n, "report.json"))) for n in os.listdir(d)
             if n.startswith("cycle-") and os.path.exists(os.path.join(d, n, "report.json"))]
    return sorted(found, key=lambda c: c["cycle"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--md")
    a = ap.parse_args()
    stages = ("mesh", "transfer", "solve", "metric", "write")
    lines = ["| cycle | cells | CL | CD | CM | iterations | drop (orders) | converged | "
             + " | ".join(f"{s} s" for s in stages) + " | cycle s |",
             "|" + "---|" * (9 + len(stages))]
    total = {s: 0.0 for s in stages}
    total_cycle = 0.0
    for c in cycles_of(a.dir):
        st = c["stage_time_s"]
        for s in stages:
            total[s] += st[s]
        total_cycle += c["time_s"]
        lines.append(f"| {c['cycle']} | {c['cells']} | {c['cl']:.5f} | {c['cd']:.6f} | {c['cm']:.5f} "
                     f"| {c['iterations']} | {c['residual_drop_orders']:.1f} | {c['converged']} | "
                     + " | ".join(f"{st[s]:.2f}" for s in stages) + f" | {c['time_s']:.1f} |")
    lines.append("| all | | | | | | | | " + " | ".join(f"{total[s]:.1f}" for s in stages)
                 + f" | {total_cycle:.1f} |")
    text = "\n".join(lines) + "\n"
    if a.md:
        with open(a.md, "w") as f:
            f.write(text)
    print(text)


if __name__ == "__main__":
    main()
