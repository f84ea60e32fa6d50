#!/usr/bin/env python3
"""How far two runs of solver_convergence.py put the forces and the iteration counts apart.

Reads two of its tables (the markdown it writes to WORK/convergence.md) and prints, per solve
that converged in both, CL and CD of each, CL's change in per cent and CD's in counts (1e-4),
and both iteration counts; with --readme, writes it into solver/README.md between the marks
<!-- force shift begin/end -->.

Usage: /usr/bin/python3 scripts/studies/force_shift.py BEFORE.md AFTER.md [--names A B] [--readme]
"""
import argparse
import pathlib
import sys

from doc_marks import write_between_marks

ROOT = pathlib.Path(__file__).resolve().parents[2]


def read_table(path):
    """Rows of a convergence table keyed by (case, form)."""
    lines = [l for l in pathlib.Path(path).read_text().splitlines() if l.startswith("|")]
    if len(lines) < 3:
        sys.exit(f"{path}: no table")
    head = [h.strip() for h in lines[0].strip("|").split("|")]
    need = {"case", "form", "iterations", "converged", "CL", "CD"}
    if not need <= set(head):
        sys.exit(f"{path}: the table lacks the columns {sorted(need - set(head))}")
    rows = {}
    for n, line in enumerate(lines[2:], start=3):
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) != len(head):
            sys.exit(f"{path}: table line {n} has {len(cells)} columns, the header {len(head)}")
        r = dict(zip(head, cells))
        rows[(r["case"], r["form"])] = r
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--names", nargs=2, default=["before", "after"], help="the two runs' names in the header")
    ap.add_argument("--readme", action="store_true", help="write the table into solver/README.md")
    a = ap.parse_args()
    b, c = read_table(a.before), read_table(a.after)
    x, y = a.names
    out = [f"| case | form | CL {x} | CL {y} | CL change % | CD {x} | CD {y} | CD change, counts | "
           f"iterations {x} | iterations {y} |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for key, r in b.items():
        s = c.get(key)
        if s is None:
            continue
        both = r["converged"] == "yes" and s["converged"] == "yes"
        cl0, cl1, cd0, cd1 = (float(v) for v in (r["CL"], s["CL"], r["CD"], s["CD"]))
        dcl = f"{100.0 * (cl1 - cl0) / abs(cl0):+.2f}" if both else "-"
        dcd = f"{1e4 * (cd1 - cd0):+.2f}" if both else "-"
        mark = lambda row: row["iterations"] + ("" if row["converged"] == "yes" else " (no)")
        out.append(f"| {key[0]} | {key[1]} | {r['CL']} | {s['CL']} | {dcl} | {r['CD']} | {s['CD']} | {dcd} | "
                   f"{mark(r)} | {mark(s)} |")
    text = "\n".join(out)
    print(text)
    if a.readme:
        write_between_marks(ROOT / "solver/README.md", "force", {"shift": text})


if __name__ == "__main__":
    main()
