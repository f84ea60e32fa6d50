#!/usr/bin/env bash
# The full pipeline (hymesh mesh CASE) on every shipped meshing case: each mesh has no negative
# cell, is watertight with no crossing edges, its area error is below 1e-10 and no angle is under
# 1 degree (tests/support/check_mesh_report.py). Also the native file, pictures and report exist.
# Usage: bash mesh_cases.sh HYMESH_BINARY SOURCE_DIR
set -euo pipefail
hymesh="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

reports=()
for c in naca0012 naca0012_sharp naca0012_biplane rae2822 30p30n fuelcell naca2412 step_m2; do
  "$hymesh" mesh "$src/cases/$c" -o "$work/$c" > "$work/$c.log"
  for f in mesh.h5 mesh.xdmf mesh.png report.json; do
    test -s "$work/$c/$f" || { echo "$c: missing $f"; exit 1; }
  done
  reports+=("$work/$c/report.json")
done
"$hymesh" random-geometry --seed 7 -o "$work/random_case" > /dev/null
"$hymesh" mesh "$work/random_case" -o "$work/random" > "$work/random.log"
reports+=("$work/random/report.json")
/usr/bin/python3 "$src/tests/support/check_mesh_report.py" "${reports[@]}"

# The regions are all there and stitching ran with Steiner points.
/usr/bin/python3 - "$work/naca0012/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert [s["stage"] for s in r["timings"]][-3:] == ["carve_stitch", "assemble", "check"], r["timings"]
for g in ("viscous", "background", "stitch"):
    assert r["cells_by_region"][g] > 100, r["cells_by_region"]
assert r["stitch"]["steiner_points"] > 0, r["stitch"]
assert r["quality"]["markers"].get("wall", 0) > 200 and r["quality"]["markers"].get("farfield", 0) >= 128
PY
echo ok
