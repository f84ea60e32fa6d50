#!/usr/bin/python3
"""Solves from free stream the shipped flow cases, in every output form of the hybrid cases,
through the Python module (the same meshes and solves as `hymesh mesh` and `hymesh solve`), and
writes the table of iterations, residual drop, time and forces that solver/README.md shows
(between its <!-- convergence begin/end --> marks).

Usage: /usr/bin/python3 scripts/studies/solver_convergence.py WORK [--jobs N] [--only NAME ...]
       [--forms FORM ...] [--iterations N] [--preconditioner PC] [--no-readme]
The module is the one scripts/build makes (build/python). With --preconditioner (hymesh solve's
option) the table goes between the marks <!-- convergence PC begin/end --> instead.
Each run uses one thread; --jobs runs that many at a time, each in a process of its own (times
are then per run, on a shared machine). WORK keeps every run's folder (mesh/ and solve/ as the
program writes them)."""
import argparse
import concurrent.futures as cf
import multiprocessing
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "build" / "python"))
# The solver starts MPI (through PETSc) in the process; Open MPI refuses root without these.
os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
import hymesh  # noqa: E402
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


def one(name, case, mesh, form, work, iterations, preconditioner):
    tag = (name + ("-" + form if form else "")).replace(" ", "_").replace("[", "").replace("]", "").replace(".", "")
    d = work / tag
    d.mkdir(parents=True, exist_ok=True)
    try:
        if mesh == "su2":
            mesh = ROOT / "tests/data/mesh_NACA0012_inv.su2"
        elif mesh == "forms":
            mesh = hymesh.mesh_case(ROOT / case, d / "mesh", form=form, pictures=False).mesh
        else:
            mesh = None  # the case's [flow.mesh]
        s = hymesh.solve(ROOT / case, d / "solve", mesh=mesh, plots=False, threads=1, iterations=iterations,
                         preconditioner=preconditioner)
    except (ValueError, RuntimeError) as e:
        return {"name": name, "form": form, "error": str(e).replace("|", "/")}
    return dict(s.report, name=name, form=form or "-")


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
    # Processes of their own, started fresh (not forked): each solve holds the interpreter, and
    # each process starts its own MPI and PETSc.
    with cf.ProcessPoolExecutor(max_workers=args.jobs, mp_context=multiprocessing.get_context("spawn")) as ex:
        rows = list(ex.map(one, *zip(*[(*j, args.work, args.iterations, args.preconditioner) for j in jobs])))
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
