#!/usr/bin/python3
"""NACA 0012 at M 0.8, alpha 1.25: drag of the adapted sequence against uniformly refined hybrid
meshes of the same kind (issue 8).

Usage:
  /usr/bin/python3 scripts/studies/adapt_drag_study.py OUT [--hymesh build/app/hymesh]
      [--levels 1,2,4] [--complexity 4000,8000,16000,32000,64000] [--iterations 3000]
      [--tolerance 8] [--uniform-dir DIR] [--compare LABEL=DIR ...] [--no-run]
      [--case cases/naca0012]   (cases/naca0012_sharp: the sharp trailing edge, no base)

Runs (each skipped when its report.json exists; one solve at a time, one thread, nice):
  OUT/naca0012_converged.toml   cases/naca0012/case.toml with the solver's iteration limit and
                                tolerance raised so that every solve converges, and the adapted
                                loop's force_tolerance 0
  OUT/uniform    hymesh adapt cases/naca0012 --flow OUT/naca0012_converged.toml --uniform LEVELS
                 every spacing of the case divided by each level (adapt/uniform_refinement.hpp):
                 segments split, layers' first height and growth divided, the base mesh's cell
                 spacings divided as sources; the same mesher, solver and geometry polygon
  OUT/adapted    hymesh adapt cases/naca0012 --flow OUT/naca0012_converged.toml --complexity ...
  --uniform-dir DIR   an existing uniform run to use instead of OUT/uniform (never re-solved)
  --compare LABEL=DIR  another finished adapted loop to tabulate and plot beside (e.g. one with
                       --surface-spacing geometry)

Then:
  Richardson   from the three finest uniform levels with h ~ cells^(-1/2): the observed order p
               solving (f1 - f2)/(f2 - f3) = (h1^p - h2^p)/(h2^p - h3^p), f* = f3 - C h3^p
               (for CD and CL). With levels 1, 2, 4 the spacing ratio is 2 exactly; the cell
               ratio is measured. Unavailable (reported, never made up) when the three are not
               monotone.
  one count    cells each sequence needs for |CD - CD*| = 1e-4: the uniform sequence on its
               Richardson model |C| h^p (the measured points lie on it by construction), the
               adapted one by log-log interpolation between the cycles that bracket 1e-4 (none
               when it never reaches it). Their ratio is the saving of adaptation.
  equal CD     reference-free: for each adapted cycle, the cells at which the uniform sequence
               (log-cells interpolation between its levels) has the same CD. It is the cell ratio
               at equal error if both sequences converge monotonically from above to one limit,
               and only then.
  base         the blunt trailing-edge base's share of each CD (scripts/studies/adapt_base_drag.py):
               the pressure drag of the x = 1 wall edges, and CD without it.
Writes OUT/drag_study.json, OUT/drag_study.md (tables), OUT/drag_study.png.
"""
import argparse
import json
import math
import os
import re
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from adapt_base_drag import wall_drag

ONE_COUNT = 1e-4


def run(cmd):
    print("+", " ".join(cmd), flush=True)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    subprocess.run(["nice"] + cmd, check=True, env=env)


def converged_case(case, out, iterations, tolerance):
    """The case file with every solve asked to converge to `tolerance` orders within `iterations`
    Newton-Krylov iterations, and the adapted loop never stopping early (force_tolerance 0). Both
    sequences here start each mesh from the previous one's solution."""
    text = open(os.path.join(case, "case.toml")).read()
    subs = [(r"(?m)^iterations = \d+.*$", f"iterations = {iterations}"),
            (r"(?m)^tolerance = [0-9.]+.*$", f"tolerance = {tolerance}"),
            (r"(?m)^force_tolerance = .*$", "force_tolerance = 0")]
    for pattern, line in subs[:2]:
        text, n = re.subn(pattern, line, text)
        if n != 1:
            raise SystemExit(f"{case}/case.toml: expected one [flow] '{line.split()[0]}'")
    for pattern, line in subs[2:]:
        text, n = re.subn(pattern, line, text)
        if n == 0:  # not in the case: add it to its table
            if "[adapt]" not in text:
                raise SystemExit(f"{case}/case.toml: no [adapt] table")
            text = text.replace("[adapt]\n", f"[adapt]\n{line}\n", 1)
    path = os.path.join(out, os.path.basename(os.path.normpath(case)) + "_converged.toml")
    with open(path, "w") as f:
        f.write(f"# {case}/case.toml with the solver converged (scripts/studies/adapt_drag_study.py)\n")
        f.write(text)
    return path


def cycles_of(d):
    """The cycles of a finished loop (report.json), else the cycle folders finished so far."""
    if os.path.exists(os.path.join(d, "report.json")):
        return json.load(open(os.path.join(d, "report.json")))["cycles"]
    if not os.path.isdir(d):
        return []
    found = [json.load(open(os.path.join(d, n, "report.json"))) for n in os.listdir(d)
             if n.startswith("cycle-") and os.path.exists(os.path.join(d, n, "report.json"))]
    return sorted(found, key=lambda c: c["cycle"])


def richardson(cells, values):
    """Order and limit from the three finest (cells, value) points, h = cells^-1/2."""
    if len(cells) < 3:
        return None
    (n1, f1), (n2, f2), (n3, f3) = sorted(zip(cells, values))[-3:]
    h1, h2, h3 = (n ** -0.5 for n in (n1, n2, n3))
    d12, d23 = f1 - f2, f2 - f3
    if d12 * d23 <= 0 or d23 == 0:
        return None
    ratio = d12 / d23

    def g(p):
        return (h1**p - h2**p) / (h2**p - h3**p) - ratio

    lo, hi = 0.05, 8.0
    if g(lo) * g(hi) > 0:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    p = 0.5 * (lo + hi)
    c = d23 / (h2**p - h3**p)
    return {"order": p, "limit": f3 - c * h3**p, "coefficient": c,
            "from_cells": [n1, n2, n3]}


def adapted_cells_at(cells, errors, target):
    """Log-log interpolation where the adapted errors first fall to `target` for good."""
    pts = sorted(zip(cells, errors))
    for k in range(len(pts) - 1):
        (n0, e0), (n1, e1) = pts[k], pts[k + 1]
        if e0 > target >= e1 and all(e <= target for _, e in pts[k + 1:]):
            t = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(n0) + t * (math.log(n1) - math.log(n0)))
    if pts and pts[0][1] <= target and all(e <= target for _, e in pts):
        return pts[0][0]  # already below at the first cycle: an upper bound
    return None


def uniform_cells_at_cd(uniform, cd):
    """Cells where the uniform sequence's CD (piecewise linear in log cells) equals cd."""
    pts = sorted((u["cells"], u["cd"]) for u in uniform)
    for (n0, f0), (n1, f1) in zip(pts, pts[1:]):
        if (f0 - cd) * (f1 - cd) <= 0 and f0 != f1:
            t = (f0 - cd) / (f0 - f1)
            return math.exp(math.log(n0) + t * (math.log(n1) - math.log(n0)))
    return None


def add_base(seq, d):
    for s in seq:
        cyc = os.path.join(d, f"cycle-{s['cycle']}")
        if os.path.exists(os.path.join(cyc, "wall_cp.csv")):
            w = wall_drag(cyc, 1.25)
            s["cd_base"] = w["cd_base"]
            s["cd_without_base"] = s["cd"] - w["cd_base"]
            s["wall_faces"] = w["wall_faces"]


def row(c):
    st = c.get("stage_time_s", {})
    return {"cycle": c["cycle"], "cells": c["cells"], "cl": c["cl"], "cd": c["cd"], "cm": c["cm"],
            "iterations": c["iterations"], "converged": c["converged"],
            "residual_drop_orders": c["residual_drop_orders"], "time_s": c["time_s"],
            "solve_s": st.get("solve", float("nan")), "mesh_s": st.get("mesh", float("nan")),
            "metric_s": st.get("metric", float("nan")), "transfer_s": st.get("transfer", float("nan"))}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--hymesh", default="build/app/hymesh")
    ap.add_argument("--levels", default="1,2,4")
    ap.add_argument("--complexity", default="4000,8000,16000,32000,64000")
    ap.add_argument("--iterations", type=int, default=3000)
    ap.add_argument("--tolerance", type=float, default=8.0)
    ap.add_argument("--uniform-dir", help="an existing uniform run (not re-solved)")
    ap.add_argument("--compare", action="append", default=[], metavar="LABEL=DIR",
                    help="another adapted loop to tabulate and plot")
    ap.add_argument("--no-run", action="store_true", help="only tabulate what is there")
    ap.add_argument("--case", default="cases/naca0012")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    flow = converged_case(a.case, a.out, a.iterations, a.tolerance)
    uniform_dir = a.uniform_dir or os.path.join(a.out, "uniform")
    adapted_dir = os.path.join(a.out, "adapted")
    if not a.no_run:
        if not os.path.exists(os.path.join(uniform_dir, "report.json")):
            run([a.hymesh, "adapt", a.case, "--flow", flow, "-o", uniform_dir,
                 "--uniform", a.levels, "--threads", "1"])
        if not os.path.exists(os.path.join(adapted_dir, "report.json")):
            n = len(a.complexity.split(","))
            run([a.hymesh, "adapt", a.case, "--flow", flow, "-o", adapted_dir,
                 "--complexity", a.complexity, "--cycles", str(n + 1), "--threads", "1"])

    uniform = [row(c) for c in cycles_of(uniform_dir)]
    adapted = [row(c) for c in cycles_of(adapted_dir)]
    add_base(uniform, uniform_dir)
    add_base(adapted, adapted_dir)
    compare = []
    for spec in a.compare:
        label, d = spec.split("=", 1)
        seq = [row(c) for c in cycles_of(d)]
        add_base(seq, d)
        compare.append((label, d, seq))
    # A solve that did not converge has no drag to compare: tabulated, marked, left out of every
    # ratio, estimate and line.
    unconverged = {"adapted": [c for c in adapted if not c["converged"]]}
    adapted = [c for c in adapted if c["converged"]]
    for label, d, seq in compare:
        unconverged[label] = [c for c in seq if not c["converged"]]
        seq[:] = [c for c in seq if c["converged"]]
    for s in adapted + [x for _, _, seq in compare for x in seq]:
        n = uniform_cells_at_cd(uniform, s["cd"])
        s["uniform_cells_at_equal_cd"] = n
        s["cell_ratio_at_equal_cd"] = n / s["cells"] if n else None
    for u, m in zip(uniform, a.levels.split(",")):
        u["level"] = int(m)
    result = {"uniform": uniform, "adapted": adapted, "unconverged": unconverged,
              "compare": {label: {"dir": d, "cycles": seq} for label, d, seq in compare},
              "richardson_cd": richardson([u["cells"] for u in uniform], [u["cd"] for u in uniform]),
              "richardson_cl": richardson([u["cells"] for u in uniform], [u["cl"] for u in uniform])}
    # The estimate from every run of three consecutive levels: an order that changes from one
    # triple to the next says the coarser levels are not in the asymptotic range.
    pts = sorted((u["cells"], u["cd"]) for u in uniform)
    result["richardson_cd_by_triple"] = [
        richardson([n for n, _ in pts[k:k + 3]], [f for _, f in pts[k:k + 3]]) for k in range(len(pts) - 2)]
    rich = result["richardson_cd"]
    if rich:
        cd_star = rich["limit"]
        cl_star = result["richardson_cl"]["limit"] if result["richardson_cl"] else None
        for s in uniform + adapted + [x for _, _, seq in compare for x in seq]:
            s["cd_error"] = abs(s["cd"] - cd_star)
            if cl_star is not None:
                s["cl_error"] = abs(s["cl"] - cl_star)
        # The uniform model: |CD - CD*| = |C| h^p, h = cells^-1/2.
        nu = (abs(rich["coefficient"]) / ONE_COUNT) ** (2.0 / rich["order"])
        na = adapted_cells_at([s["cells"] for s in adapted], [s["cd_error"] for s in adapted], ONE_COUNT)
        result["uniform_cells_at_one_count"] = nu
        result["adapted_cells_at_one_count"] = na
        result["cell_ratio_at_one_count"] = nu / na if na else None
    with open(os.path.join(a.out, "drag_study.json"), "w") as f:
        json.dump(result, f, indent=2)

    md = []
    md.append("| sequence | level / cycle | cells | wall faces | CL | CD | CD - CD* (counts) | "
              "base CD (counts) | CD - base (counts) | uniform cells at equal CD (ratio) | "
              "iterations | residual drop (orders) | solve s |")
    md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    seqs = [("uniform", uniform, "level"), ("adapted", adapted, "cycle")]
    seqs += [(label, seq, "cycle") for label, _, seq in compare]
    for name, seq, key in seqs:
        for s in seq:
            err = f"{(s['cd'] - rich['limit']) / 1e-4:.2f}" if rich else "-"
            base = f"{s['cd_base'] / 1e-4:.2f}" if "cd_base" in s else "-"
            rest = f"{s['cd_without_base'] / 1e-4:.2f}" if "cd_without_base" in s else "-"
            eq = "-"
            if s.get("uniform_cells_at_equal_cd"):
                eq = f"{s['uniform_cells_at_equal_cd']:.3g} ({s['cell_ratio_at_equal_cd']:.1f}x)"
            # Only the uniform sequence keeps an unconverged level (it is the reference; the
            # caller says how settled its forces are): marked, never silently.
            cd = f"{s['cd']:.6f}" + ("" if s["converged"] else " (not converged, used)")
            md.append(f"| {name} | {s[key]} | {s['cells']} | {s.get('wall_faces', '-')} | {s['cl']:.5f} "
                      f"| {cd} | {err} | {base} | {rest} | {eq} | {s['iterations']} "
                      f"| {s['residual_drop_orders']:.1f} | {s['solve_s']:.1f} |")
        for s in unconverged.get(name, []):
            md.append(f"| {name} | {s[key]} | {s['cells']} | {s.get('wall_faces', '-')} | {s['cl']:.5f} "
                      f"| {s['cd']:.6f} (not converged) | - | - | - | - | {s['iterations']} "
                      f"| {s['residual_drop_orders']:.1f} | {s['solve_s']:.1f} |")
    md.append("")
    if rich:
        rl = result["richardson_cl"]
        md.append(f"Richardson (uniform levels with {', '.join(str(int(n)) for n in rich['from_cells'])} "
                  f"cells): CD* = {rich['limit']:.6f}, observed order {rich['order']:.2f}"
                  + (" (above the scheme's 2: not asymptotic)" if rich["order"] > 2.5 else "")
                  + (f"; CL* = {rl['limit']:.5f}, order {rl['order']:.2f}" if rl else "; CL: not monotone"))
        if len(result["richardson_cd_by_triple"]) > 1:
            md.append("By three consecutive levels: " + "; ".join(
                f"{', '.join(str(int(n)) for n in t['from_cells'])} cells: CD* {t['limit']:.6f}, order {t['order']:.2f}"
                if t else "not monotone" for t in result["richardson_cd_by_triple"]))
        na = result["adapted_cells_at_one_count"]
        nu = result["uniform_cells_at_one_count"]
        md.append(f"Cells at a one-count CD error: uniform {nu:.3g} (Richardson model"
                  + (", extrapolated beyond the finest level" if nu > max(u["cells"] for u in uniform) else "")
                  + (f"), adapted {na:.3g}" if na else "), adapted: not reached within the cycles run"))
        if result["cell_ratio_at_one_count"]:
            md.append(f"Cells at one count, uniform / adapted: {result['cell_ratio_at_one_count']:.2f} (above 1: adaptation saves cells).")
    else:
        md.append("Richardson: unavailable (fewer than three uniform levels, or not monotone)")
    text = "\n".join(md) + "\n"
    with open(os.path.join(a.out, "drag_study.md"), "w") as f:
        f.write(text)
    print(text)

    fig, ax = plt.subplots(1, 3, figsize=(17, 4.8))
    ax[0].semilogx([u["cells"] for u in uniform], [u["cd"] for u in uniform], "o-",
                   label=f"uniform hybrid (every spacing / {', '.join(a.levels.split(','))})")
    ax[0].semilogx([c["cells"] for c in adapted], [c["cd"] for c in adapted], "s-", label="adapted hybrid")
    if unconverged["adapted"]:
        ax[0].semilogx([c["cells"] for c in unconverged["adapted"]], [c["cd"] for c in unconverged["adapted"]],
                       "x", color="C1", label="adapted, not converged")
    for k, (label, _, seq) in enumerate(compare):
        ax[0].semilogx([c["cells"] for c in seq], [c["cd"] for c in seq], "^--", color=f"C{k + 2}",
                       label=label)
        if rich:
            ax[1].loglog([c["cells"] for c in seq], [max(c["cd_error"], 1e-7) for c in seq], "^--",
                         color=f"C{k + 2}", label=label)
    styles = [("uniform", uniform, "o-", "C0"), ("adapted", adapted, "s-", "C1")]
    styles += [(label, seq, "^--", f"C{k + 2}") for k, (label, _, seq) in enumerate(compare)]
    for label, seq, st, col in styles:
        pts = [(c["cells"], c["cd_base"] / 1e-4, c["cd_without_base"] / 1e-4) for c in seq if "cd_base" in c]
        if not pts:
            continue
        ax[2].semilogx([p[0] for p in pts], [p[2] - 230.0 for p in pts], st, color=col,
                       label=f"{label}: CD without base - 230")
        ax[2].semilogx([p[0] for p in pts], [p[1] for p in pts], st, color=col, alpha=0.5, lw=0.8,
                       label=f"{label}: base")
    ax[2].set_xlabel("cells")
    ax[2].set_ylabel("counts")
    ax[2].set_title("blunt base's pressure drag and the rest", fontsize=9)
    ax[2].legend(fontsize=7)
    if rich:
        ax[0].axhline(rich["limit"], color="k", ls="--", lw=0.8, label=f"Richardson CD* {rich['limit']:.5f}")
        ax[0].axhspan(rich["limit"] - ONE_COUNT, rich["limit"] + ONE_COUNT, color="0.9", label="+-1 count")
        ax[1].loglog([u["cells"] for u in uniform], [max(u["cd_error"], 1e-7) for u in uniform], "o",
                     label="uniform")
        n_model = [min(u["cells"] for u in uniform) * 0.7, max(result["uniform_cells_at_one_count"],
                                                                 max(u["cells"] for u in uniform)) * 1.3]
        ax[1].loglog(n_model, [abs(rich["coefficient"]) * n ** (-rich["order"] / 2) for n in n_model], "-",
                     color="C0", lw=0.8, label=f"uniform model, order {rich['order']:.2f}")
        ax[1].loglog([c["cells"] for c in adapted], [max(c["cd_error"], 1e-7) for c in adapted], "s-",
                     color="C1", label="adapted")
        ax[1].axhline(ONE_COUNT, color="k", ls=":", lw=0.8, label="one count")
        ax[1].set_ylabel("|CD - CD*|")
        ax[1].set_xlabel("cells")
        ax[1].legend(fontsize=8)
    ax[0].set_xlabel("cells")
    ax[0].set_ylabel("CD")
    ax[0].legend(fontsize=8)
    fig.suptitle("NACA 0012, M 0.8, alpha 1.25: drag against cell count (converged solves)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "drag_study.png"), dpi=120)


if __name__ == "__main__":
    main()
