#!/usr/bin/env python3
"""Writes the table of finest-pair L2 density orders with the limiter on into docs/verification.md
(between its <!-- mms-limiter-orders begin/end --> marks), read from the two tables that
`hymesh mms --limiter` writes and docs/verification/ keeps:

    hymesh mms -o DIR --solution subsonic --family all --meshes 5 --limiter
    cp DIR/table.md docs/verification/mms_limiter_subsonic.md   (and the same for supersonic)
    /usr/bin/python3 scripts/studies/mms_limiter_orders.py
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "verification.md"
SETS = ["subsonic", "supersonic"]


def finest_orders(table):
    """{family: L2 rho order of the last row} of one `hymesh mms` table.md."""
    orders = {}
    for section in table.split("### ")[1:]:
        family = section.split("\n", 1)[0].strip()
        rows = [l for l in section.splitlines() if l.startswith("| ") and not l.startswith("| cells")]
        if not rows:
            sys.exit(f"mms_limiter_orders: family {family} has no rows")
        header = next(l for l in section.splitlines() if l.startswith("| cells"))
        cols = [c.strip() for c in header.strip("|").split("|")]
        i = cols.index("L2 rho") + 1  # the order column follows its error column
        orders[family] = rows[-1].strip("|").split("|")[i].strip()
    return orders


def main():
    per_set = {}
    for s in SETS:
        path = ROOT / "docs" / "verification" / f"mms_limiter_{s}.md"
        if not path.exists():
            sys.exit(f"mms_limiter_orders: {path} is missing")
        per_set[s] = finest_orders(path.read_text())
    families = list(per_set[SETS[0]])
    lines = ["| family | " + " | ".join(SETS) + " |", "|---|" + "---:|" * len(SETS)]
    for f in families:
        lines.append(f"| {f} | " + " | ".join(per_set[s].get(f, "-") for s in SETS) + " |")
    text = DOC.read_text()
    begin, end = "<!-- mms-limiter-orders begin -->", "<!-- mms-limiter-orders end -->"
    pattern = re.compile(re.escape(begin) + ".*?" + re.escape(end), re.S)
    if not pattern.search(text):
        sys.exit(f"mms_limiter_orders: {DOC} has no {begin} ... {end} marks")
    DOC.write_text(pattern.sub(begin + "\n" + "\n".join(lines) + "\n" + end, text))
    print(f"wrote {len(families)} families into {DOC}")


if __name__ == "__main__":
    main()
