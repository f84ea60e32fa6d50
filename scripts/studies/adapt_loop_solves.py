#!/usr/bin/env python3
"""The solver inside the shipped adaptation loops, one preconditioner against another.

Runs `hymesh adapt` on the main job (cases/naca0012, 3 cycles) and on cases/ramp30 (its own
cycles), one thread per run, once per preconditioner, each from a flow file that is the case's
with `preconditioner` set, and writes a table of every cycle's cells, nonlinear and linear
iterations, convergence and solve time, and each run's whole time, into solver/README.md
between its <!-- adapt loops begin/end --> marks.

Usage: /usr/bin/python3 scripts/studies/adapt_loop_solves.py WORK [--preconditioners auto ilu]
       [--jobs N] [--no-readme]
"""
import argparse
import concurrent.futures
import json
import pathlib
import re
import subprocess
import sys

from doc_marks import write_between_marks
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
HYMESH = ROOT / "build/app/hymesh"
LOOPS = [("naca0012", 3), ("ramp30", None)]  # (case, cycles: None for the case's [adapt] cycles)


def flow_file(case, preconditioner, work):
    """The case's case.toml with [flow] preconditioner set (an existing key replaced)."""
    text = (ROOT / "cases" / case / "case.toml").read_text()
    text = re.sub(r"(?m)^preconditioner\s*=.*\n", "", text)
    if not re.search(r"(?m)^\[flow\]\s*$", text):
        sys.exit(f"cases/{case}/case.toml: no [flow] table")
    text = re.sub(r"(?m)^\[flow\]\s*$", f'[flow]\npreconditioner = "{preconditioner}"', text, count=1)
    path = work / f"{case}-{preconditioner}.toml"
    path.write_text(text)
    return path


def run(case, cycles, preconditioner, work):
    out = work / f"{case}-{preconditioner}"
    cmd = [str(HYMESH), "adapt", str(ROOT / "cases" / case), "-o", str(out), "--threads", "1",
           "--flow", str(flow_file(case, preconditioner, work)), "--no-pictures", "-q"]
    if cycles:
        cmd += ["--cycles", str(cycles)]
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode not in (0, 3):  # 3: some cycle did not converge, which the table shows
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr}")
    report = json.loads((out / "report.json").read_text())
    return case, preconditioner, wall, report["cycles"]


def table(runs):
    lines = ["| case | preconditioner | cycle | cells | iterations | linear its | converged | solve s | run s |",
             "|---|---|---|---|---|---|---|---|---|"]
    for case, pc, wall, cycles in runs:
        for k, c in enumerate(cycles):
            whole = f"{wall:.1f}" if k == len(cycles) - 1 else ""  # the run's time, on its last row
            lines.append(f"| {case} | {pc} | {c['cycle']} | {c['cells']:,} | {c['iterations']} | "
                         f"{c['linear_iterations']:,} | {'yes' if c['converged'] else '**no**'} | "
                         f"{c['time_s']:.1f} | {whole} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("work", type=pathlib.Path)
    ap.add_argument("--preconditioners", nargs="+", default=["auto", "ilu"])
    ap.add_argument("--jobs", type=int, default=1, help="runs at a time (each one thread)")
    ap.add_argument("--no-readme", action="store_true", help="print the table only")
    a = ap.parse_args()
    if not HYMESH.exists():
        sys.exit(f"{HYMESH}: not built (scripts/build)")
    a.work.mkdir(parents=True, exist_ok=True)
    jobs = [(case, cycles, pc) for case, cycles in LOOPS for pc in a.preconditioners]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        runs = list(ex.map(lambda j: run(*j, a.work), jobs))
    text = table(runs)
    print(text)
    if a.no_readme:
        return
    write_between_marks(ROOT / "solver/README.md", "adapt", {"loops": text})


if __name__ == "__main__":
    main()
