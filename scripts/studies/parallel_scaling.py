#!/usr/bin/env python3
"""Measures the solver over MPI ranks on NACA 0012 O-grids (cases/naca0012/flow_m08.toml's
[flow.mesh] at other sizes, 2 N^2 cells for N points per side, and at M 0.5, where the solve
converges on the large O-grids within its 400 iterations) and writes the tables of
docs/parallel.md (between its <!-- parallel NAME begin/end --> marks):

  strong    each --strong-sizes mesh solved on each --strong-ranks count: wall time, speed-up,
            efficiency, communication time, iterations. Meshes of more than --full-limit cells
            run --capped-iterations iterations only (the same work on every rank count), the
            others to convergence.
  growth    the --growth-size mesh on --growth-ranks ranks (oversubscribed past the cores):
            how the nonlinear and Krylov iterations grow with the part count.
  partition the --partition-size mesh cut into --partition-parts parts (hymesh partition):
            edge cut, imbalance, halo cells per rank and bytes per halo exchange.
  model     the time per Krylov iteration at 64 and 1024 ranks of 4M and 16.8M cells, from the
            three tables above (function model).

Usage: /usr/bin/python3 scripts/studies/parallel_scaling.py WORK [--hymesh BIN] [--only TABLE ...]
       [--no-docs] [size and rank options, see --help]
Each rank runs one thread. WORK keeps every run's folder and parallel.json."""
import argparse
import json
import math
import os
import pathlib
import re
import subprocess
import sys

from doc_marks import write_between_marks

ROOT = pathlib.Path(__file__).resolve().parents[2]
ENV = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def ogrid_case(work, n):
    """A copy of the O-grid case at M 0.5 with N points per side and N radial cells."""
    text = (ROOT / "cases/naca0012/flow_m08.toml").read_text()
    text = re.sub(r"(?m)^mach = .*$", "mach = 0.5", text)
    text = re.sub(r"(?m)^iterations = .*$", "iterations = 400", text)
    text = re.sub(r"(?m)^points_per_side = .*$", f"points_per_side = {n}", text)
    text = re.sub(r"(?m)^radial_cells = .*$", f"radial_cells = {n}", text)
    path = work / f"ogrid_{n}.toml"
    path.write_text(text)
    return path


def solve(args, case, ranks, tag, iterations=None):
    d = args.work / tag
    # /usr/bin/time (Debian time) under each rank gives the rank's peak resident memory.
    cmd = ["mpirun", "--oversubscribe", "-np", str(ranks), "/usr/bin/time", "-f", "rank-peak-kb %M", args.hymesh,
           "solve", str(case), "-o", str(d), "--no-plots", "-q", "--threads", "1"]
    if iterations:
        cmd += ["--iterations", str(iterations)]
    if (d / "report.json").exists():
        d.rename(d.with_name(d.name + ".old"))
    rc = subprocess.run(cmd, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if not (d / "report.json").exists():
        raise SystemExit(f"{' '.join(cmd)}: exit {rc.returncode}, no report\n{rc.stderr}")
    r = json.load(open(d / "report.json"))
    r["exit"] = rc.returncode
    peaks = [int(m) for m in re.findall(r"rank-peak-kb (\d+)", rc.stderr)]
    r["rank_peak_mib"] = max(peaks) / 1024.0 if peaks else float("nan")
    return r


def strong(args, earlier):
    """Runs the --strong-sizes meshes; the rows of other sizes in `earlier` (WORK's last
    parallel.json) stay in the table."""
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
                         "halo_cells_max": r["ranks"]["halo_cells_max"], "cl": r["cl"],
                         "rank_peak_mib": r["rank_peak_mib"],
                         "bytes_per_cell": r["rank_peak_mib"] * 2**20 * p / r["cells"]})
    sizes = {r["cells"] for r in rows}
    rows = sorted([r for r in earlier if r["cells"] not in sizes] + rows, key=lambda r: (r["cells"], r["ranks"]))
    head = ["| cells | ranks | iterations | Krylov its | residual drop | wall s | speed-up | efficiency | "
            "communication s | halo cells (max) | peak MiB per rank | bytes per cell (all ranks) | CL |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    body = [f"| {r['cells']:,} | {r['ranks']} | {r['iterations']}{' (capped)' if r['capped'] else ''} | "
            f"{r['linear_iterations']:,} | {r['drop']:.2f} | {r['time_s']:.1f} | {r['speedup']:.2f} | "
            f"{r['efficiency']:.2f} | {r['communication_s']:.1f} | {r['halo_cells_max']:,} | "
            f"{r['rank_peak_mib']:.0f} | {r['bytes_per_cell']:,.0f} | {r['cl']:.8f} |"
            for r in rows]
    return rows, "\n".join(head + body)


def growth(args):
    case = ogrid_case(args.work, args.growth_size)
    rows = []
    for p in args.growth_ranks:
        r = solve(args, case, p, f"growth_{p}")
        rows.append({"cells": r["cells"], "ranks": p, "iterations": r["iterations"], "converged": r["converged"],
                     "drop": r["residual_drop_orders"], "linear_iterations": r["linear_iterations"], "edge_cut": r["ranks"]["edge_cut"],
                     "halo_cells_max": r["ranks"]["halo_cells_max"]})
    one = rows[0]
    head = ["| ranks | cells | nonlinear its | residual drop | Krylov its | Krylov its / 1 rank's | edge cut | "
            "halo cells (max) |", "|---|---|---|---|---|---|---|---|"]
    body = [f"| {r['ranks']} | {r['cells']:,} | {r['iterations']} | {r['drop']:.2f} | {r['linear_iterations']:,} | "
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


def model(args, results):
    """Time per Krylov iteration at P ranks from the measured quantities (docs/parallel.md says
    which are measured and which assumed): the one-rank cost per cell and Krylov iteration, the
    halo fraction of a part as a function of its size (fitted as c / sqrt(cells per part) to the
    measured partitions), the Krylov iteration growth with the part count, and a network of
    latency --latency-us and bandwidth --bandwidth-gbs (assumed, not measured here)."""
    strong_rows = results["strong"]
    one = min((r for r in strong_rows if r["ranks"] == 1 and not r["capped"]), key=lambda r: r["cells"])
    per_cell = one["time_s"] / (one["cells"] * one["linear_iterations"])
    parts = results["partition"]["partitions"]
    cells = results["partition"]["cells"]
    fit = sum(p["halo_fraction_mean"] * (cells / p["parts"]) ** 0.5 for p in parts) / len(parts)
    g = results["growth"]
    growth = max(r["linear_iterations"] / g[0]["linear_iterations"] for r in g)
    a, b = args.latency_us * 1e-6, args.bandwidth_gbs * 1e9
    rows = []
    for total, ranks in [(4_010_112, 64), (4_010_112, 1024), (16_777_216, 64), (16_777_216, 1024)]:
        local = total / ranks
        halo = fit / local ** 0.5
        compute = per_cell * local * (1.0 + halo) * growth
        # Per Krylov iteration: two halo exchanges (the residual's states and ASM's overlap) to
        # about four neighbours, and the GMRES(30) orthogonalisation's about 16 reductions.
        exchange = 2 * (4 * a + 32.0 * halo * local / b)
        reduce = 16 * a * math.log2(ranks)
        serial = per_cell * total
        rows.append({"cells": total, "ranks": ranks, "compute_ms": 1e3 * compute, "comm_ms": 1e3 * (exchange + reduce),
                     "efficiency": serial / ranks / (compute + exchange + reduce), "halo_fraction": halo})
    head = [f"One rank's cost: {1e6 * per_cell:.2f} us per cell and Krylov iteration ({one['cells']:,} cells); "
            f"halo fraction {fit:.2f} / sqrt(cells per part); Krylov growth {growth:.2f}; network {args.latency_us} us, "
            f"{args.bandwidth_gbs} GB/s (assumed).", "",
            "| cells | ranks | cells per rank | halo / own | compute ms | communication ms | efficiency |",
            "|---|---|---|---|---|---|---|"]
    body = [f"| {r['cells']:,} | {r['ranks']} | {r['cells'] // r['ranks']:,} | {r['halo_fraction']:.3f} | "
            f"{r['compute_ms']:.2f} | {r['comm_ms']:.3f} | {r['efficiency']:.2f} |" for r in rows]
    return rows, "\n".join(head + body)


def write_docs(tables):
    write_between_marks(ROOT / "docs/parallel.md", "parallel", tables)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("work", type=pathlib.Path)
    ap.add_argument("--hymesh", default=str(ROOT / "build/app/hymesh"))
    ap.add_argument("--only", nargs="*", default=["strong", "growth", "partition", "model"])
    ap.add_argument("--strong-sizes", type=int, nargs="*", default=[224, 708])
    ap.add_argument("--strong-ranks", type=int, nargs="*", default=[1, 2])
    ap.add_argument("--full-limit", type=int, default=200000)
    ap.add_argument("--capped-iterations", type=int, default=12)
    ap.add_argument("--growth-size", type=int, default=224)
    ap.add_argument("--growth-ranks", type=int, nargs="*", default=[1, 2, 4, 8])
    ap.add_argument("--partition-size", type=int, default=1416)
    ap.add_argument("--partition-parts", type=int, nargs="*", default=[16, 64, 256])
    ap.add_argument("--latency-us", type=float, default=2.0)
    ap.add_argument("--bandwidth-gbs", type=float, default=5.0)
    ap.add_argument("--no-docs", action="store_true")
    args = ap.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    tables = {}
    results = json.load(open(args.work / "parallel.json")) if (args.work / "parallel.json").exists() else {}
    runs = [("strong", lambda a: strong(a, results.get("strong", []))), ("growth", growth), ("partition", partition)]
    for name, fn in runs:
        if name in args.only:
            results[name], tables[name] = fn(args)
            print(tables[name], "\n", flush=True)
            (args.work / "parallel.json").write_text(json.dumps(results, indent=2) + "\n")
    if "model" in args.only:
        # From this run's measurements and, for those not rerun, WORK's earlier ones.
        results["model"], tables["model"] = model(args, results)
        print(tables["model"], "\n", flush=True)
        (args.work / "parallel.json").write_text(json.dumps(results, indent=2) + "\n")
    if not args.no_docs:
        write_docs(tables)
    return 0


if __name__ == "__main__":
    sys.exit(main())
