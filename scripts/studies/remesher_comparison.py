#!/usr/bin/python3
"""Split-tree hybrid adaptation against BAMG's anisotropic triangles (issue 27), on one case.

Usage:
  /usr/bin/python3 scripts/studies/remesher_comparison.py CASE OUT [--goal drag|density]
      [--complexity 2000,4000,8000,16000] [--iterations 200] [--tolerance 8]
      [--cd-ref 0.022441 --cd-ref-source TEXT | --reference DRAG_STUDY.json] [--uniform DIR]
      [--only NAME,...] [--no-run] [--doc docs/comparison.md] [--assets docs/comparison]
      [--hymesh build/app/hymesh]

The variants (the same metric, schedule, solver and transfer; only the remesher differs):
  st_ar1, st_ar4, st_ar16   the split-tree at aspect-ratio limits 1, 4, 16, polygon form
  st_tri4                   the split-tree at limit 4, triangle form
  bamg                      BAMG (hymesh adapt --remesher bamg)
Each runs through adapt_variants.py's run_variant (skipped when OUT/NAME/report.json exists),
one after the other, on one thread, with the case's flow made to converge (adapt_drag_study.py's
converged_case: OUT/CASE_converged.toml, the iteration limit and tolerance given here, the loop's
force tolerance 0 so that every cycle of the schedule runs).

Then, from what is there (an unfinished loop gives its finished cycles):
  CASE with a body   CD error in counts against CD* per cycle; plots of |CD - CD*| against cells,
                     degrees of freedom (4 per cell: the scheme is cell-centred with the 4 conserved
                     variables) and the loop's wall time up to that cycle; the cells, DOF and time
                     each variant needs to stay below 1, 0.5 and 0.1 count (log-log interpolation,
                     adapt_drag_study.adapted_cells_at); pictures of each variant's finest mesh at the
                     upper shock, the shock foot and the trailing edge.
  ramp30             shock angle and plateau p2/p1 errors against oblique-shock theory
                     (adapt_ramp_shock.py through adapt_variants.variant_rows), plotted against cells.
  both               the per-cycle table (adapt_variants.table_lines), the solver's iterations per
                     cycle (unconverged solves marked) and `hymesh quality` of each finest cycle.
Writes OUT/TAG.json and, with --doc, the tables between <!-- comparison TAG-... begin/end --> marks
(doc_marks.write_between_marks) and the figures into --assets.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import adapt_variants  # noqa: E402
from adapt_drag_study import adapted_cells_at, converged_case, richardson  # noqa: E402
from doc_marks import write_between_marks  # noqa: E402

VARIANTS = [
    ("st_ar1", "split-tree AR 1", "--remesher splittree --aspect-ratio-limit 1 --output-form polygon"),
    ("st_ar4", "split-tree AR 4", "--remesher splittree --aspect-ratio-limit 4 --output-form polygon"),
    ("st_ar16", "split-tree AR 16", "--remesher splittree --aspect-ratio-limit 16 --output-form polygon"),
    ("st_tri4", "split-tree triangles AR 4",
     "--remesher splittree --aspect-ratio-limit 4 --output-form triangles"),
    # Cycle 0 is the case's own hybrid mesh (limit 4, polygons); BAMG makes the adapted cycles.
    ("bamg", "BAMG", "--remesher bamg"),
]
# Run order: the pair the question is about first, the triangle form (the solver's weak spot at
# shock feet, docs/adaptation.md) last, so that a cut-short run loses the least.
RUN_ORDER = ["st_ar4", "bamg", "st_ar16", "st_ar1", "st_tri4"]
DOF_PER_CELL = 4  # rho, rho u, rho v, rho E per cell: cell-centred finite volumes
TARGETS_COUNTS = [1.0, 0.5, 0.1]
# naca0012_sharp at M 0.8, alpha 1.25: the upper shock stands near x = 0.6 (cycle-0 Mach field).
WINDOWS = {
    "upper_shock": ("upper shock", (0.35, 0.85, 0.0, 0.5)),
    "shock_foot": ("shock foot", (0.57, 0.67, 0.02, 0.08)),
    "trailing_edge": ("trailing edge", (0.97, 1.03, -0.02, 0.02)),
}


def label(name):
    return next(lab for n, lab, _ in VARIANTS if n == name)


def finest(rows):
    return max(rows, key=lambda r: r["cycle"]) if rows else None


def quality(hymesh, mesh):
    """`hymesh quality MESH --json`: the whole mesh's row and the validity verdict."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "q.json")
        proc = subprocess.run([hymesh, "quality", mesh, "--json", out], capture_output=True, text=True)
        if not os.path.exists(out):
            return {"error": proc.stderr.strip()[-200:]}
        q = json.load(open(out))
    q["exit"] = proc.returncode
    return q


def cumulative_times(rows):
    """The loop's wall time up to and including each cycle: what that cycle's mesh cost to reach."""
    total, out = 0.0, []
    for r in rows:
        total += r["time_s"]
        out.append(total)
    return out


def reach(rows, xs, ref_cd, target_counts):
    """(x, bound) where the adapted cycles' |CD - ref_cd| falls below the target for good, in cycle
    order (cycle 0, the case's own mesh shared by every variant, left out): log-log interpolation
    between the two cycles around the crossing; bound True when the first adapted cycle is already
    below (x is then an upper bound). None when never reached."""
    pts = [(x, max(abs(r["cd"] - ref_cd) / 1e-4, 1e-6)) for r, x in zip(rows, xs) if r["cycle"] >= 1]
    for k, (x, e) in enumerate(pts):
        if all(ee <= target_counts for _, ee in pts[k:]):
            if k == 0:
                return x, True
            x0, e0 = pts[k - 1]
            t = (math.log(target_counts) - math.log(e0)) / (math.log(e) - math.log(e0))
            return math.exp(math.log(x0) + t * (math.log(x) - math.log(x0))), False
    return None


def iterations_table(table, names):
    n = max(len(table[v]["cycles"]) for v in names)
    lines = ["| variant | " + " | ".join(f"cycle {k}" for k in range(n)) + " |",
             "|---|" + "---|" * n]
    for v in names:
        cells = []
        for r in table[v]["cycles"]:
            mark = "" if r["converged"] else f" (not converged, {r['residual_drop_orders']:.1f} orders)"
            cells.append(f"{r['iterations']}{mark}")
        cells += ["-"] * (n - len(cells))
        lines.append(f"| {label(v)} | " + " | ".join(cells) + " |")
    return lines


def quality_table(table, names):
    """The finest cycle's whole-mesh row of `hymesh quality`."""
    lines = ["| variant (finest cycle) | cells | of them viscous layers | triangles / quads / polygons "
             "| min angle (deg) | max angle (deg) | aspect ratio mean / max | min scaled Jacobian | min shape | valid |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for v in names:
        q = table[v].get("quality")
        r = finest(table[v]["cycles"])
        if not q or "error" in q:
            lines.append(f"| {label(v)} | - | - | - | - | - | - | - | - | {q.get('error', '-') if q else '-'} |")
            continue
        a = q["all"]
        layers = q["regions"].get("viscous", {}).get("cells", 0)
        lines.append(f"| {label(v)} (cycle {r['cycle']}) | {a['cells']:,} | {layers:,} | {a['triangles']:,} / {a['quads']:,} / "
                     f"{a['polygons']:,} | {a['min_angle_deg']:.1f} | {a['max_angle_deg']:.1f} "
                     f"| {a['mean_aspect_ratio']:.2f} / {a['max_aspect_ratio']:.1f} "
                     f"| {a['min_scaled_jacobian']:.3f} | {a['min_shape']:.3f} "
                     f"| {'yes' if q['valid']['ok'] and q['exit'] == 0 else 'no'} |")
    return lines


def reach_table(table, names, refs):
    """Per reference and variant: cells and loop time to stay below 1, 0.5 and 0.1 count; the cells
    as a multiple of the fewest any variant needs against that reference."""
    head = ("| CD* | variant | " + " | ".join(f"cells at {t:g} count" for t in TARGETS_COUNTS) + " | "
            + " | ".join(f"loop s at {t:g} count" for t in TARGETS_COUNTS) + " | finest adapted cycle |")
    lines = [head, "|---|---|" + "---|" * (2 * len(TARGETS_COUNTS) + 1)]
    for ref in refs:
        got = {v: {t: (reach(table[v]["cycles"], [r["cells"] for r in table[v]["cycles"]], ref["cd"], t),
                       reach(table[v]["cycles"], table[v]["loop_time_s"], ref["cd"], t))
                   for t in TARGETS_COUNTS} for v in names}
        best = {t: min((got[v][t][0] for v in names if got[v][t][0]), default=None) for t in TARGETS_COUNTS}
        for v in names:
            def fmt(x, b=None):
                if x is None:
                    return "not reached"
                (val, bound), text = x, ("<= " if x[1] else "") + f"{x[0]:,.0f}"
                if b is None or b is x or (bound and b[1]):
                    return text  # the fewest itself, or two upper bounds: no ratio
                # an upper bound over an exact value bounds the ratio from above, and vice versa
                rel = "<= " if bound else (">= " if b[1] else "")
                return text + f" ({rel}{val / b[0]:.1f}x)"
            f = finest(table[v]["cycles"])
            lines.append(f"| {ref['cd']:.6f} | {label(v)} | "
                         + " | ".join(fmt(got[v][t][0], best[t]) for t in TARGETS_COUNTS) + " | "
                         + " | ".join(fmt(got[v][t][1]) for t in TARGETS_COUNTS)
                         + f" | {(f['cd'] - ref['cd']) / 1e-4:+.2f} counts at {f['cells']:,} cells |")
    lines.append("")
    lines += [f"CD* = {ref['cd']:.6f}: {ref['source']}." for ref in refs]
    return lines


COLOURS = {"st_ar1": "C0", "st_ar4": "C1", "st_ar16": "C2", "st_tri4": "C3", "bamg": "C4"}


def plot_drag(table, names, uniform, ref, tag, assets):
    """Signed CD error (counts) against cells, DOF and loop time: signed, because the variants
    approach CD* from both sides and the reference itself is uncertain. Cycle 0, the case's own
    mesh, is an open marker apart from its loop's line."""
    paths = []
    for key, xlabel in (("cells", "cells"), ("dof", f"degrees of freedom ({DOF_PER_CELL} per cell)"),
                        ("time", "loop wall time to this cycle (s, one thread)")):
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for v in names:
            rows = table[v]["cycles"]
            xs = {"cells": [r["cells"] for r in rows], "dof": [DOF_PER_CELL * r["cells"] for r in rows],
                  "time": table[v]["loop_time_s"]}[key]
            err = [r["cd_error_counts"] for r in rows]
            c = COLOURS.get(v)
            ax.semilogx(xs[1:], err[1:], "o-", color=c, label=label(v), ms=4)
            ax.semilogx(xs[:1], err[:1], "o", color=c, mfc="none", ms=6)
            bad = [(x, e) for x, e, r in zip(xs, err, rows) if not r["converged"]]
            if bad:
                ax.semilogx(*zip(*bad), "kx", ms=8)
        if uniform:  # its time: the uniform run's levels one after the other, each from the last
            xs = {"cells": [u["cells"] for u in uniform], "dof": [DOF_PER_CELL * u["cells"] for u in uniform],
                  "time": cumulative_times(uniform)}[key]
            ax.semilogx(xs, [u["cd_error_counts"] for u in uniform], "k^--", label="uniform", ms=4)
        ax.axhline(0, color="k", lw=0.6)
        for t in (1.0, -1.0, 0.1, -0.1):
            ax.axhline(t, color="0.6", ls=":", lw=0.8)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(f"CD - CD* (counts), CD* = {ref['cd']:.6f}")
        ax.set_title(f"{tag}: drag error (open: cycle 0; x: solve not converged)", fontsize=9)
        ax.legend(fontsize=7)
        fig.tight_layout()
        p = os.path.join(assets, f"{tag}_drag_vs_{key}.png")
        fig.savefig(p, dpi=90)
        plt.close(fig)
        paths.append(p)
    return paths


def plot_ramp(table, names, tag, assets):
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.8))
    for v in names:
        rows = [r for r in table[v]["cycles"] if "shock_angle_error_deg" in r]
        cells = [r["cells"] for r in rows]
        ax[0].loglog(cells, [abs(r["shock_angle_error_deg"]) for r in rows], "o-", color=COLOURS.get(v),
                     label=label(v), ms=4)
        ax[1].loglog(cells, [abs(r["p2_p1_error_percent"]) for r in rows], "o-", color=COLOURS.get(v),
                     label=label(v), ms=4)
    ax[0].set_ylabel("|shock angle - 52.014| (deg)")
    ax[1].set_ylabel("|plateau p2/p1 error| (%)")
    for a in ax:
        a.set_xlabel("cells")
    ax[0].legend(fontsize=7)
    fig.suptitle(f"{tag}: errors against oblique-shock theory", fontsize=9)
    fig.tight_layout()
    p = os.path.join(assets, f"{tag}_shock_vs_cells.png")
    fig.savefig(p, dpi=90)
    plt.close(fig)
    return p


def pictures(hymesh, table, names, dirs, tag, assets):
    """Per window, each variant's finest mesh (hymesh plot, coloured by region) side by side."""
    paths = []
    with tempfile.TemporaryDirectory() as tmp:
        for key, (title, win) in WINDOWS.items():
            panels = []
            for v in names:
                r = finest(table[v]["cycles"])
                mesh = os.path.join(dirs[v], f"cycle-{r['cycle']}", "mesh.h5")
                png = os.path.join(tmp, f"{v}_{key}.png")
                subprocess.run([hymesh, "plot", mesh, "-o", png, "--window", ",".join(map(str, win)),
                                "--width", "420", "--line-width", "0.5",
                                "--title", f"{label(v)}, {r['cells']:,} cells"],
                               check=True, capture_output=True)
                panels.append(mpimg.imread(png))
            cols = 3
            rows = math.ceil(len(panels) / cols)
            h, w = panels[0].shape[:2]
            fig, axs = plt.subplots(rows, cols, figsize=(9, 9 * rows * h / (cols * w)), squeeze=False)
            for k, a in enumerate(axs.flat):
                a.axis("off")
                if k < len(panels):
                    a.imshow(panels[k])
            fig.suptitle(f"{tag}, finest cycle of each, {title}: x {win[0]}..{win[1]}, y {win[2]}..{win[3]}",
                         fontsize=9)
            fig.subplots_adjust(left=0, right=1, bottom=0, top=0.94, wspace=0.01, hspace=0.01)
            p = os.path.join(assets, f"{tag}_{key}.png")
            fig.savefig(p, dpi=75)  # about 680 pixels wide: small files, each panel still legible
            plt.close(fig)
            paths.append(p)
    return paths


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("out")
    ap.add_argument("--goal", help="drag or density (the [adapt] goal); default: the case's")
    ap.add_argument("--complexity", default="2000,4000,8000,16000")
    # 200: where the drag goal's split-tree meshes stall (4 to 8 orders down) CD moved by 0.005 to
    # 0.05 count over the last 100 iterations; more iterations would only cost time.
    ap.add_argument("--iterations", type=int, default=200, help="the solver's iteration limit per solve")
    ap.add_argument("--tolerance", type=float, default=8.0, help="orders of residual drop asked for")
    ap.add_argument("--cd-ref", type=float, help="CD* to measure errors against")
    ap.add_argument("--cd-ref-source", default="given", help="where --cd-ref comes from (printed with it)")
    ap.add_argument("--reference", help="a drag_study.json instead: its Richardson CD*")
    ap.add_argument("--uniform", help="a `hymesh adapt --uniform 1,2,4` run of the same flow file: plotted "
                    "beside, and without --cd-ref its Richardson CD* is the reference")
    ap.add_argument("--uniform-levels", default="1,2,4", help="the levels the --uniform run was given")
    ap.add_argument("--only", help="comma-separated variant names (default: all)")
    ap.add_argument("--no-run", action="store_true", help="only tabulate what is there")
    ap.add_argument("--doc", help="write the tables between this document's marks")
    ap.add_argument("--assets", help="folder for the figures (default OUT)")
    ap.add_argument("--no-pictures", action="store_true")
    ap.add_argument("--hymesh", default="build/app/hymesh")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    assets = a.assets or a.out
    os.makedirs(assets, exist_ok=True)
    case = os.path.basename(os.path.normpath(a.case))
    ramp = case == "ramp30"
    tag = case + (f"_{a.goal}" if a.goal else "")
    names = [n for n in RUN_ORDER if not a.only or n in a.only.split(",")]
    flow = converged_case(a.case, a.out, a.iterations, a.tolerance)
    nlist = a.complexity.split(",")
    common = (f"--flow {flow} --complexity {' '.join(nlist)} --cycles {len(nlist) + 1} --threads 1 "
              "--no-pictures" + (f" --goal {a.goal}" if a.goal else ""))
    run_root = os.path.join(a.out, tag)
    table, dirs = {}, {}
    for v in names:
        extra = next(x for n, _, x in VARIANTS if n == v)
        try:
            dirs[v] = adapt_variants.run_variant(a.case, run_root, v, extra, common, a.hymesh, run=not a.no_run)
        except subprocess.CalledProcessError as e:  # a failed loop: tabulate its finished cycles
            print(f"{v}: hymesh adapt exited {e.returncode}", file=sys.stderr)
            dirs[v] = os.path.join(run_root, v)
        table[v] = {"label": label(v), "args": extra, "cycles": adapt_variants.variant_rows(dirs[v], ramp)}
        table[v]["loop_time_s"] = cumulative_times(table[v]["cycles"])
    names = [v for v in names if table[v]["cycles"]]
    if not names:
        raise SystemExit(f"{run_root}: no finished cycle of any variant")
    order = [n for n, _, _ in VARIANTS if n in names]  # tables in the variants' own order
    for v in order:
        r = finest(table[v]["cycles"])
        table[v]["quality"] = quality(a.hymesh, os.path.join(dirs[v], f"cycle-{r['cycle']}", "mesh.h5"))

    # References: the uniform sequence's Richardson CD* of this run's solver first (the plots and
    # the cycle table use the first), then one given (--reference or --cd-ref).
    refs, uniform, rich = [], None, None
    if not ramp and a.uniform:
        uniform = adapt_variants.variant_rows(a.uniform, False)
        rich = richardson([u["cells"] for u in uniform], [u["cd"] for u in uniform])
        if rich:
            refs.append({"cd": rich["limit"], "cl": None,
                         "source": f"Richardson from the uniform levels of {a.uniform} (this solver), "
                                   f"observed order {rich['order']:.2f}"})
    if not ramp and a.reference:
        r = adapt_variants.reference_from_study(a.reference)
        refs += [r] if r else []
    elif not ramp and a.cd_ref is not None:
        refs.append({"cd": a.cd_ref, "cl": None, "source": a.cd_ref_source})
    ref = refs[0] if refs else None
    if ref:
        adapt_variants.add_errors(table, ref)
        for u in uniform or []:
            u["cd_error_counts"] = (u["cd"] - ref["cd"]) / 1e-4

    labelled = {label(v): table[v] for v in order}
    tables = {"cycles": "\n".join(adapt_variants.table_lines(labelled, ramp, ref)),
              "iterations": "\n".join(iterations_table(table, order)),
              "quality": "\n".join(quality_table(table, order))}
    # Without a reference the marks still get their tables (or say why there are none), so that
    # no table of an earlier run is left behind beside this run's.
    if not ramp:
        tables["reach"] = ("\n".join(reach_table(table, order, refs)) if ref else
                           "No CD* to measure the variants against: the uniform levels give no Richardson limit "
                           "and no --cd-ref or --reference was given.")
    levels = a.uniform_levels.split(",")  # the uniform run's cycle k is its k-th level
    if uniform:
        tables["uniform"] = "\n".join(
            ["| level | cells | CL | CD | CD error (counts) | iterations | converged |", "|---|---|---|---|---|---|---|"]
            + [f"| {levels[u['cycle']] if u['cycle'] < len(levels) else '?'} | {u['cells']:,} | {u['cl']:.5f} | {u['cd']:.6f} | "
               + (f"{u['cd_error_counts']:+.2f}" if ref else "-")
               + f" | {u['iterations']} | {u['converged']} |" for u in uniform]
            + ["", f"Richardson from these levels: observed order {rich['order']:.2f}, CD* = {rich['limit']:.6f}."
               if rich else "No Richardson limit from these levels (fewer than three, or not monotone)."])
    figures = []
    if ramp:
        figures.append(plot_ramp(table, order, tag, assets))
    elif ref:
        figures += plot_drag(table, order, uniform, ref, tag, assets)
    if not ramp and not a.no_pictures:
        figures += pictures(a.hymesh, table, order, dirs, tag, assets)
    with open(os.path.join(a.out, f"{tag}.json"), "w") as f:
        json.dump({"case": a.case, "goal": a.goal, "complexity": nlist, "flow": flow, "references": refs,
                   "variants": table, "uniform": uniform,
                   "uniform_richardson": rich}, f, indent=2)
    for k, t in tables.items():
        print(f"## {tag} {k}\n{t}\n")
    print("figures:", " ".join(figures))
    if a.doc:
        write_between_marks(__import__("pathlib").Path(a.doc), "comparison",
                            {f"{tag}-{k}": t for k, t in tables.items()})


if __name__ == "__main__":
    main()
