#!/bin/bash
# hymesh solve on a case with no [flow.mesh] and no --mesh meshes the case first, as `hymesh mesh`
# does: it says so, writes the same mesh into the output folder (with the meshing report as
# mesh_report.json), and the solve on it converges. The case is cases/ramp30 without its
# [flow.mesh] table (the mesher's polygon mesh, 4,943 cells).
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r "$SRC/cases/ramp30" "$tmp/case"
/usr/bin/python3 - "$tmp/case/case.toml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
stripped = re.sub(r"\n\[flow\.mesh\]\n(?:[^\n\[#][^\n]*\n)*", "\n", text)
assert "\n[flow.mesh]\n" in text and "\n[flow.mesh]\n" not in stripped
open(sys.argv[1], "w").write(stripped)
PY
"$HYMESH" solve "$tmp/case" -o "$tmp/run" --threads 1 --no-plots > "$tmp/solve.log" 2> "$tmp/solve.err" || {
  echo "solve failed:"; cat "$tmp/solve.log" "$tmp/solve.err"; exit 1; }
grep -q "meshing the case first" "$tmp/solve.log" || { echo "no line saying it meshes first:"; cat "$tmp/solve.log"; exit 1; }
for f in mesh.h5 mesh_report.json report.json solution.h5; do
  test -s "$tmp/run/$f" || { echo "missing $f in the output folder"; ls "$tmp/run"; exit 1; }
done
# The mesh `hymesh mesh` makes of the same case.
"$HYMESH" mesh "$tmp/case" -o "$tmp/mesh" > /dev/null
/usr/bin/python3 - "$tmp/run" "$tmp/mesh" <<'PY'
import json, sys
import h5py
import numpy as np
run, ref = sys.argv[1], sys.argv[2]
r = json.load(open(f"{run}/report.json"))
assert r["converged"] and r["residual_drop_orders"] >= 8.0, r
assert r["mesh"] == f"{run}/mesh.h5", r["mesh"]
m = json.load(open(f"{run}/mesh_report.json"))
assert m["valid"] and m["stage"] == "mesh", m
with h5py.File(f"{run}/mesh.h5") as a, h5py.File(f"{ref}/mesh.h5") as b:
    for k in ("points", "cell_offsets", "cell_nodes"):
        assert np.array_equal(a["mesh/" + k][:], b["mesh/" + k][:]), f"mesh/{k} differs from hymesh mesh's"
    cells = len(a["mesh/cell_offsets"]) - 1
assert r["cells"] == cells == m["quality"]["cells"]["total"], (r["cells"], cells)
PY
echo ok
