#!/usr/bin/env python3
"""Runs `hymesh solve` from free stream on the shipped flow cases, in every output form of the
hybrid cases, and writes the table of iterations, residual drop, time and forces that
solver/README.md shows (between its <!-- convergence begin/end --> marks).

Usage: /usr/bin/python3 scripts/studies/solver_convergence.py WORK [--hymesh BIN] [--jobs N]
       [--only NAME ...] [--forms FORM ...] [--iterations N] [--preconditioner PC] [--no-readme]
With --preconditioner (hymesh solve's option) the table goes between the marks
<!-- convergence PC begin/end --> instead.
Each run uses one thread; --jobs runs that many at a time (times are then per run, on a shared
machine). WORK keeps every run's folder (report.json, residual.csv)."""
import argparse
import concurrent.futures as cf
import json
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
FORMS = ["polygon", "mixed", "triangles"]
# (name, case, meshing): meshing "su2" = SU2's NACA 0012 mesh from tests/data, "flow" = the
# case's [flow.mesh], "forms" = the case meshed by hymesh in each form.
RUNS = [
    ("naca0012 M0.5 SU2 mesh", "cases/naca0012/flow_m05.toml", "su2"),
    ("naca0012 M0.8 SU2 mesh", "cases/naca0012/flow_m08.toml", "su2"),
    ("naca0012", "cases/naca0012", "forms"),
    ("naca0012_sharp", "cases/naca0012_sharp", "forms"),
    ("naca2412", "cases/naca2412", "forms"),
    ("ramp30 [flow.mesh]", "cases/ramp30", "flow"),
    ("ramp30", "cases/ramp30", "forms"),
    ("step_m2", "cases/step_m2", "forms"),
]


def run(cmd, log):
    with open(log, "w") as f:
        return subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, env=dict(os.environ, OMP_NUM_THREADS="1")).returncode


def one(args, name, case, mesh, form, work):
    tag = (name + ("-" + form if form else "")).replace(" ", "_").replace("[", "").replace("]", "").replace(".", "")
    d = work / tag
    d.mkdir(parents=True, exist_ok=True)
    cmd = [args.hymesh, "solve", str(ROOT / case), "-o", str(d / "solve"), "--no-plots", "--threads", "1"]
    if mesh == "su2":
        cmd += ["--mesh", str(ROOT / "tests/data/mesh_NACA0012_inv.su2")]
    elif mesh == "forms":
        if run([args.hymesh, "mesh", str(ROOT / case), "--form", form, "-o", str(d / "mesh")], d / "mesh.log") != 0:
            return {"name": name, "form": form, "error": "meshing failed"}
        cmd += ["--mesh", str(d / "mesh" / "mesh.h5")]
    if args.iterations:
        cmd += ["--iterations", str(args.iterations)]
    if args.preconditioner:
        cmd += ["--preconditioner", args.preconditioner]
    rc = run(cmd, d / "solve.log")
    rep = d / "solve" / "report.json"
    if not rep.exists():
        return {"name": name, "form": form, "error": f"exit {rc}, no report"}
    r = json.load(open(rep))
    r.update(name=name, form=form or "-", exit=rc)
    return r


def table(rows):
    out = ["| case | form | cells | iterations | of them first order | orders | converged | linear its | solve s | CL | CD |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            out.append(f"| {r['name']} | {r['form']} | - | - | - | - | {r['error']} | - | - | - | - |")
            continue
        status = "yes" if r["converged"] else ("diverged" if r["diverged"] else "**no**")
        out.append(f"| {r['name']} | {r['form']} | {r['cells']:,} | {r['iterations']} | {r.get('first_order_iterations', 0)} | "
                   f"{r['residual_drop_orders']:.2f} | "
                   f"{status} | {r.get('linear_iterations', 0):,} | {r['time_s']:.1f} | {r['cl']:.6f} | {r['cd']:.6f} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("work", type=pathlib.Path)
    ap.add_argument("--hymesh", default=str(ROOT / "build/app/hymesh"))
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--only", nargs="*", default=None)
    ap.add_argument("--iterations", type=int, default=None)
    ap.add_argument("--forms", nargs="*", default=FORMS, help="output forms of the hybrid cases")
    ap.add_argument("--preconditioner", default=None, help="every solve's preconditioner (default: the case's)")
    ap.add_argument("--no-readme", action="store_true")
    args = ap.parse_args()
    jobs = []
    for name, case, mesh in RUNS:
        if args.only and name not in args.only:
            continue
        for form in (args.forms if mesh == "forms" else [None]):
            jobs.append((name, case, mesh, form))
    with cf.ThreadPoolExecutor(max_workers=args.jobs) as ex:
        rows = list(ex.map(lambda j: one(args, *j, args.work), jobs))
    text = table(rows)
    print(text)
    (args.work / "convergence.md").write_text(text + "\n")
    if not args.no_readme:
        readme = ROOT / "solver/README.md"
        s = readme.read_text()
        tag = f"convergence {args.preconditioner}" if args.preconditioner else "convergence"
        a, b = f"<!-- {tag} begin -->", f"<!-- {tag} end -->"
        if a in s and b in s:
            s = s[: s.index(a) + len(a)] + "\n" + text + "\n" + s[s.index(b):]
            readme.write_text(s)
        else:
            print(f"{readme}: no {a} ... {b} marks; table not written there", file=sys.stderr)
    return 0 if all("error" not in r for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
