#!/usr/bin/env python3
"""Polars of cases/naca0012 (the hybrid polygon mesh of `hymesh mesh cases/naca0012`) from -2 to
8 degrees at M 0.5 and M 0.8 with `hymesh polar`, and the tables and figures of docs/polars.md
(between its <!-- polar NAME begin/end --> marks), its pictures under docs/polars/, and the
README's `polars` row of the current results:

  m05, m08   per angle: CL, CD, CM, iterations, residual drop below the free stream's, the angle
             it started from, converged or not, time
  slope      the lift slope at M 0.5 (least squares over |alpha| <= 2 and over the whole range)
             against thin-airfoil theory with the Prandtl-Glauert factor, 2 pi / sqrt(1 - M^2)
             per radian
  cold       each angle that did not converge in the polar, solved again from the free stream
             (`hymesh solve --mesh WORK/mXX/mesh/mesh.h5 --alpha A`): whether the warm start is
             to blame; its Mach field near the trailing edge (`hymesh plot`) in docs/polars/

Usage: /usr/bin/python3 scripts/studies/polar_study.py WORK [--hymesh BIN] [--alpha A0:A1:STEP]
       [--reuse] [--no-docs]
Runs `hymesh polar ... --threads 1 -j 1` (one thread, one process: the machine is shared) into
WORK/m05 and WORK/m08, and the cold starts into WORK/cold_mXX_A; --reuse reads the runs already
there instead (drawing the polars' pictures again with `hymesh polar ... --replot`). Exits 1 when an angle did not
converge (the tables say which)."""
import argparse
import json
import math
import pathlib
import re
import shutil
import subprocess
import sys

from doc_marks import write_between_marks

ROOT = pathlib.Path(__file__).resolve().parents[2]
MACHS = {"m05": 0.5, "m08": 0.8}


def run_polar(hymesh, work, name, mach, alpha, replot=False):
    out = work / name
    if out.exists() and not replot:
        shutil.rmtree(out)
    cmd = [hymesh, "polar", str(ROOT / "cases/naca0012"), "--alpha", alpha, "--mach", str(mach), "-o", str(out),
           "--threads", "1", "-j", "1"] + (["--replot"] if replot else [])
    print(" ".join(cmd), flush=True)
    with open(work / f"{name}{'_replot' if replot else ''}.log", "w") as log:
        rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
    print(f"  exit {rc}", flush=True)


def table(polar):
    head = ["| alpha (deg) | CL | CD | CM | iterations | residual drop (orders) | started from | converged | time (s) |",
            "|---|---|---|---|---|---|---|---|---|"]
    rows = []
    for a in polar["angles"]:
        start = "free stream" if a["warm_from_alpha_deg"] is None else f"{a['warm_from_alpha_deg']:+g} deg"
        status = {"converged": "yes", "not_converged": "**no**", "failed": "**failed**"}[a["status"]]
        rows.append(f"| {a['alpha_deg']:+g} | {a['cl']:.5f} | {a['cd']:.6f} | {a['cm']:.5f} | {a['iterations']} | "
                    f"{a['residual_drop_orders']:.2f} | {start} | {status} | {a['time_s']:.1f} |")
    total = sum(a["time_s"] for a in polar["angles"])
    iters = sum(a["iterations"] for a in polar["angles"])
    foot = (f"\n{polar['converged']} of {polar['count']} angles converged, {iters} iterations in all, "
            f"{polar['time_s']:.0f} s for the whole polar with its meshing ({total:.0f} s in the angles' "
            f"solves and files), {polar['cells']:,} cells, one thread, one process, on a machine shared "
            f"with other work.")
    return "\n".join(head + rows) + foot


def fit(points):
    n = len(points)
    mx = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points)
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx


def slope(polar):
    mach = polar["mach"]
    ok = [a for a in polar["angles"] if a["status"] == "converged"]
    near = [(math.radians(a["alpha_deg"]), a["cl"]) for a in ok if abs(a["alpha_deg"]) <= 2.0 + 1e-9]
    every = [(math.radians(a["alpha_deg"]), a["cl"]) for a in ok]
    theory = 2 * math.pi / math.sqrt(1 - mach * mach)
    rows = ["| fit | angles | dCL/dalpha (1/rad) | per degree | / thin-airfoil with Prandtl-Glauert |",
            "|---|---|---|---|---|"]
    result = {"mach": mach, "theory_per_rad": theory, "prandtl_glauert_factor": 1 / math.sqrt(1 - mach * mach)}
    for name, pts in (("abs(alpha) <= 2 deg", near), ("whole range", every)):
        if len(pts) < 2:
            continue
        s = fit(pts)
        result[name] = s
        rows.append(f"| {name} | {len(pts)} | {s:.3f} | {math.radians(s):.4f} | {s / theory:.3f} |")
    rows.append(f"| thin-airfoil theory, 2 pi / sqrt(1 - M^2) at M {mach:g} | | {theory:.3f} | "
                f"{math.radians(theory):.4f} | 1 |")
    return "\n".join(rows), result


def cold_checks(hymesh, work, polars, reuse):
    """Every unconverged angle solved again from the free stream on the polar's mesh."""
    rows = []
    for name, p in polars.items():
        for a in p["angles"]:
            if a["status"] == "converged":
                continue
            out = work / f"cold_{name}_{a['alpha_deg']:+g}"
            if not (reuse and (out / "report.json").exists()):
                if out.exists():
                    shutil.rmtree(out)
                cmd = [hymesh, "solve", str(ROOT / "cases/naca0012"), "--mesh", str(work / name / "mesh/mesh.h5"),
                       "--mach", str(p["mach"]), "--alpha", str(a["alpha_deg"]), "--threads", "1", "-o", str(out)]
                print(" ".join(cmd), flush=True)
                with open(work / f"{out.name}.log", "w") as log:
                    subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT)
            r = json.loads((out / "report.json").read_text())
            rows.append((name, p, a, r, out))
    return rows


def cold_table(rows):
    head = ["| M | alpha (deg) | start | iterations | residual drop (orders) | CL at the end | converged |",
            "|---|---|---|---|---|---|---|"]
    body = []
    for _, p, a, r, _ in rows:
        start = "free stream" if a["warm_from_alpha_deg"] is None else f"{a['warm_from_alpha_deg']:+g} deg"
        body.append(f"| {p['mach']:g} | {a['alpha_deg']:+g} | {start} (the polar) | {a['iterations']} | "
                    f"{a['residual_drop_orders']:.2f} | {a['cl']:.4f} | {'yes' if a['converged'] else '**no**'} |")
        body.append(f"| {p['mach']:g} | {a['alpha_deg']:+g} | free stream (`hymesh solve`) | {r['iterations']} | "
                    f"{r['residual_drop_orders']:.2f} | {r['cl']:.4f} | {'yes' if r['converged'] else '**no**'} |")
    if not body:
        return "Every angle converged in the polars; no cold start was needed."
    pictures = [f"![Mach at M {p['mach']:g}, alpha {a['alpha_deg']:+g} deg, the polar's last state]"
                f"(polars/{picture_name(name, a)})" for name, p, a, _, _ in rows]
    return "\n".join(head + body) + "\n\n" + "\n".join(pictures)


def picture_name(name, a):
    return f"naca0012_{name}_alpha{a['alpha_deg']:+g}_mach.png"


def plot_unconverged(hymesh, work, rows, pics):
    """The Mach field near the trailing edge of each unconverged angle's last state in the polar."""
    for name, _, a, _, _ in rows:
        subprocess.run([hymesh, "plot", str(work / name / a["folder"] / "solution.h5"), "-o",
                        str(pics / picture_name(name, a)), "--field", "mach", "--window", "0.4,1.4,-0.3,0.5"],
                       check=True, stdout=subprocess.DEVNULL)


def write_docs(tables, readme_row):
    write_between_marks(ROOT / "docs/polars.md", "polar", tables)
    readme = ROOT / "README.md"
    r = readme.read_text()
    r2 = re.sub(r"^\| polars \|.*$", readme_row, r, flags=re.M)
    if r2 == r and readme_row not in r:
        print("README.md: no '| polars |' row in the current results; not written there", file=sys.stderr)
    readme.write_text(r2)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("work", type=pathlib.Path)
    ap.add_argument("--hymesh", default=str(ROOT / "build/app/hymesh"))
    ap.add_argument("--alpha", default="-2:8:1")
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--no-docs", action="store_true")
    args = ap.parse_args()
    args.work.mkdir(parents=True, exist_ok=True)
    polars = {}
    for name, mach in MACHS.items():
        run_polar(args.hymesh, args.work, name, mach, args.alpha, replot=args.reuse)
        polars[name] = json.loads((args.work / name / "polar.json").read_text())
    cold = cold_checks(args.hymesh, args.work, polars, args.reuse)
    tables = {name: table(p) for name, p in polars.items()}
    tables["cold"] = cold_table(cold)
    tables["slope"], fitted = slope(polars["m05"])
    (args.work / "polar_study.json").write_text(json.dumps(fitted, indent=2) + "\n")
    print(json.dumps(fitted, indent=2))
    for name in tables:
        print(f"\n{name}\n{tables[name]}")
    near = fitted.get("abs(alpha) <= 2 deg", float("nan"))
    def converged_text(p):
        bad = [f"{a['alpha_deg']:+g}" for a in p["angles"] if a["status"] != "converged"]
        return f"{p['converged']} of {p['count']} at M {p['mach']:g}" + (
            f" (not {', '.join(bad)} deg: not converged within the iteration limit, from the neighbour nor from the free stream)"
            if bad and all(not r["converged"] for n, q, _, r, _ in cold if q is p) else
            (f" (not {', '.join(bad)} deg)" if bad else ""))
    conv = ", ".join(converged_text(p) for p in polars.values())
    row = (f"| polars | NACA 0012 from -2 to 8 degrees at M 0.5 and 0.8: converged {conv}; lift slope at M 0.5 "
           f"{near:.2f} per radian, {near / fitted['theory_per_rad']:.2f} times thin-airfoil theory with the "
           f"Prandtl-Glauert factor ({fitted['theory_per_rad']:.2f}) | [docs/polars.md](docs/polars.md), "
           f"`scripts/studies/polar_study.py` |")
    if not args.no_docs:
        pics = ROOT / "docs/polars"
        pics.mkdir(exist_ok=True)
        for name in polars:
            for png in ("polar_cl", "polar_drag", "polar_cm"):
                shutil.copy(args.work / name / f"{png}.png", pics / f"naca0012_{name}_{png}.png")
        plot_unconverged(args.hymesh, args.work, cold, pics)
        write_docs(tables, row)
    bad = [f"{a['alpha_deg']:+g} at M {p['mach']:g}" for p in polars.values() for a in p["angles"]
           if a["status"] != "converged"]
    if bad:
        print("not converged: " + ", ".join(bad), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
