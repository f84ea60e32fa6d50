#!/usr/bin/env python3
"""Measures the solver over MPI ranks on NACA 0012 O-grids (cases/naca0012/flow_m08.toml's
[flow.mesh] at other sizes: 2 N^2 cells for N points per side) and writes the tables of
docs/parallel.md (between its <!-- parallel NAME begin/end --> marks):

  strong    each --strong-sizes mesh solved on each --strong-ranks count: wall time, speed-up,
            efficiency, communication time, iterations. Meshes of more than --full-limit cells
            run --capped-iterations iterations only (the same work on every rank count), the
            others to convergence.
  growth    the --growth-size mesh on --growth-ranks ranks (oversubscribed past the cores):
            how the nonlinear and Krylov iterations grow with the part count.
  partition the --partition-size mesh cut into --partition-parts parts (hymesh partition):
            edge cut, imbalance, halo cells per rank and bytes per halo exchange.

Usage: /usr/bin/python3 scripts/studies/parallel_scaling.py WORK [--hymesh BIN] [--only TABLE ...]
       [--no-docs] [size and rank options, see --help]
Each rank runs one thread. WORK keeps every run's folder and parallel.json."""
import argparse
import json
import os
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
ENV = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def ogrid_case(work, n):
    """A copy of the M 0.8 O-grid case with N points per side and N radial cells."""
    text = (ROOT / "cases/naca0012/flow_m08.toml").read_text()
    text = re.sub(r"(?m)^points_per_side = .*$", f"points_per_side = {n}", text)
    text = re.sub(r"(?m)^radial_cells = .*$", f"radial_cells = {n}", text)
    path = work / f"ogrid_{n}.toml"
    path.write_text(text)
    return path


def solve(args, case, ranks, tag, iterations=None):
    d = args.work / tag
    cmd = ["mpirun", "--oversubscribe", "-np", str(ranks), args.hymesh, "solve", str(case), "-o", str(d),
           "--no-plots", "-q", "--threads", "1"]
    if iterations:
        cmd += ["--iterations", str(iterations)]
    if (d / "report.json").exists():
        d.rename(d.with_name(d.name + ".old"))
    rc = subprocess.run(cmd, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if not (d / "report.json").exists():
        raise SystemExit(f"{' '.join(cmd)}: exit {rc.returncode}, no report\n{rc.stderr}")
    r = json.load(open(d / "report.json"))
    r["exit"] = rc.returncode
    return r


def strong(args):
    rows = []
    for n in args.strong_sizes:
        case = ogrid_case(args.work, n)
        capped = 2 * n * n > args.full_limit
        base = None
        for p in args.strong_ranks:
            r = solve(args, case, p, f"strong_{n}_{p}", args.capped_iterations if capped else None)
            base = base or r
            rows.append({"cells": r["cells"], "ranks": p, "capped": capped, "iterations": r["iterations"],
                         "linear_iterations": r["linear_iterations"], "converged": r["converged"],
                         "drop": r["residual_drop_orders"], "time_s": r["time_s"],
                         "speedup": base["time_s"] / r["time_s"],
                         "efficiency": base["time_s"] / r["time_s"] / (p / args.strong_ranks[0]),
                         "communication_s": r["ranks"]["communication_s"],
                         "halo_cells_max": r["ranks"]["halo_cells_max"], "cl": r["cl"]})
    head = ["| cells | ranks | iterations | Krylov its | residual drop | wall s | speed-up | efficiency | "
            "communication s | halo cells (max) | CL |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    body = [f"| {r['cells']:,} | {r['ranks']} | {r['iterations']}{' (capped)' if r['capped'] else ''} | "
            f"{r['linear_iterations']:,} | {r['drop']:.2f} | {r['time_s']:.1f} | {r['speedup']:.2f} | "
            f"{r['efficiency']:.2f} | {r['communication_s']:.1f} | {r['halo_cells_max']:,} | {r['cl']:.8f} |"
            for r in rows]
    return rows, "\n".join(head + body)


def growth(args):
    case = ogrid_case(args.work, args.growth_size)
    rows = []
    for p in args.growth_ranks:
        r = solve(args, case, p, f"growth_{p}")
        rows.append({"cells": r["cells"], "ranks": p, "iterations": r["iterations"], "converged": r["converged"],
                     "linear_iterations": r["linear_iterations"], "edge_cut": r["ranks"]["edge_cut"],
                     "halo_cells_max": r["ranks"]["halo_cells_max"]})
    one = rows[0]
    head = ["| ranks | cells | nonlinear its | Krylov its | Krylov its / 1 rank's | edge cut | halo cells (max) |",
            "|---|---|---|---|---|---|---|"]
    body = [f"| {r['ranks']} | {r['cells']:,} | {r['iterations']} | {r['linear_iterations']:,} | "
            f"{r['linear_iterations'] / one['linear_iterations']:.2f} | {r['edge_cut']:,} | {r['halo_cells_max']:,} |"
            for r in rows]
    return rows, "\n".join(head + body)


def partition(args):
    case = ogrid_case(args.work, args.partition_size)
    out = args.work / "partition.json"
    cmd = [args.hymesh, "partition", str(case), "--parts", *map(str, args.partition_parts), "--json", str(out)]
    subprocess.run(cmd, env=ENV, check=True, stdout=subprocess.DEVNULL)
    j = json.load(open(out))
    head = [f"| parts | cells per part | edge cut | imbalance | halo cells (max) | halo / own cells | "
            f"bytes per exchange (max) | METIS s |", "|---|---|---|---|---|---|---|---|"]
    body = [f"| {p['parts']} | {j['cells'] // p['parts']:,} | {p['edge_cut']:,} | {p['imbalance']:.3f} | "
            f"{p['halo_cells_max']:,} | {p['halo_fraction_mean']:.3f} | {p['exchange_bytes_max']:,} | "
            f"{p['partition_s']:.1f} |" for p in j["partitions"]]
    return j, "\n".join([f"{j['cells']:,} cells:", ""] + head + body)


def write_docs(tables):
    doc = ROOT / "docs/parallel.md"
    s = doc.read_text()
    for name, text in tables.items():
        a, b = f"<!-- parallel {name} begin -->", f"<!-- parallel {name} end -->"
        if a not in s or b not in s:
            print(f"{doc}: no {a} ... {b} marks; table not written there", file=sys.stderr)
            continue
        s = s[: s.index(a) + len(a)] + "\n" + text + "\n" + s[s.index(b):]
    doc.write_text(s)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("work", type=pathlib.Path)
    ap.add_argument("--hymesh", default=str(ROOT / "build/app/hymesh"))
    ap.add_argument("--only", nargs="*", default=["strong", "growth", "partition"])
    ap.add_argument("--strong-sizes", type=int, nargs="*", default=[224, 708])
    ap.add_argument("--strong-ranks", type=int, nargs="*", default=[1, 2])
    ap.add_argument("--full-limit", type=int, default=200000)
    ap.add_argument("--capped-iterations", type=int, default=12)
    ap.add_argument("--growth-size", type=int, default=224)
    ap.add_argument("--growth-ranks", type=int, nargs="*", default=[1, 2, 4, 8])
    ap.add_argument("--partition-size", type=int, default=1416)
    ap.add_argument("--partition-parts", type=int, nargs="*", default=[16, 64, 256])
    ap.add_argument("--no-docs", action="store_true")
    args = ap.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    results, tables = {}, {}
    for name, fn in [("strong", strong), ("growth", growth), ("partition", partition)]:
        if name in args.only:
            results[name], tables[name] = fn(args)
            print(tables[name], "\n", flush=True)
    old = json.load(open(args.work / "parallel.json")) if (args.work / "parallel.json").exists() else {}
    old.update(results)
    (args.work / "parallel.json").write_text(json.dumps(old, indent=2) + "\n")
    if not args.no_docs:
        write_docs(tables)
    return 0


if __name__ == "__main__":
    sys.exit(main())
