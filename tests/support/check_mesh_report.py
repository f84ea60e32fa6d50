#!/usr/bin/python3
"""Checks the report.json of `hymesh mesh` (full stage) against the acceptance criteria of
issue 5: no negative cell, watertight, no crossing edges, area error below 1e-10, no angle under
1 degree. Prints one line per report; exit status 1 when any report fails.
Usage: check_mesh_report.py REPORT.json [...]"""
import json
import sys

bad = 0
for path in sys.argv[1:]:
    r = json.load(open(path))
    q = r["quality"]
    v = q["valid"]
    a = q["all"]
    problems = []
    if v["negative_cells"] != 0:
        problems.append(f"{v['negative_cells']} negative cells")
    if not v["watertight"]:
        problems.append("not watertight")
    if not v["ok"]:
        problems.append("validity: " + "; ".join(v["problems"][:3]))
    if r.get("crossing_edges", 0) != 0:
        problems.append(f"{r['crossing_edges']} crossing edges")
    if not (v["area_relative_error"] < 1e-10):
        problems.append(f"area error {v['area_relative_error']:.3g}")
    if a["min_angle_deg"] is None or a["min_angle_deg"] < 1.0:
        problems.append(f"min angle {a['min_angle_deg']}")
    regions = r.get("cells_by_region", {})
    print(f"{r['case']}: {q['cells']['total']} cells {regions}, min angle "
          f"{a['min_angle_deg']:.2f} deg, stitch min {r['stitch']['min_angle_deg']:.2f} deg, "
          f"area error {v['area_relative_error']:.2e}, {r['total_seconds']:.2f} s"
          + (" FAIL: " + ", ".join(problems) if problems else " ok"))
    bad += 1 if problems else 0
sys.exit(1 if bad else 0)
