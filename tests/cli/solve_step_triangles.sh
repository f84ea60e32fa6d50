#!/bin/bash
# The M 2 step in the `triangles` form (`hymesh mesh cases/step_m2 --form triangles`), from free
# stream with the defaults: ten orders within 250 iterations. Its reattachment shock, captured
# across right triangles, carries the transverse odd-even mode that Roe's flux damps only with
# the entropy fix at 0.25 (numerical_flux.hpp): at 0.05 this solve stops 2.7 orders down after
# 300 iterations with either preconditioner; at 0.25 it takes 162 (solver/README.md).
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$HYMESH" mesh "$SRC/cases/step_m2" -o "$tmp/mesh" --form triangles -q
"$HYMESH" solve "$SRC/cases/step_m2" --mesh "$tmp/mesh/mesh.h5" -o "$tmp/run" --threads 1 --no-plots \
  --iterations 250 -q
/usr/bin/python3 - "$tmp/mesh/mesh.h5" "$tmp/run/report.json" <<'PY'
import json, sys
import h5py
import numpy as np
with h5py.File(sys.argv[1]) as f:
    sizes = np.diff(f["mesh/cell_offsets"][:])
assert (sizes == 3).all(), "the triangles form has a cell that is not a triangle"
r = json.load(open(sys.argv[2]))
assert r["converged"] and r["residual_drop_orders"] >= 10.0, (r["iterations"], r["residual_drop_orders"])
PY
echo ok
