#!/bin/bash
# The M 3 ramp's hybrid mesh in the `triangles` form (`hymesh mesh cases/ramp30 --form triangles`):
# the implicit second-order solve converges and leaves no unphysical expansion ahead of the
# shock. Before the limiter's pressure scale became rho c^2 and live-limiter stalls halved the
# CFL ceiling, this run stalled at 0.25 orders with Mach 8 cells ahead of the shock
# (solver/README.md, "Triangles").
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$HYMESH" mesh "$SRC/cases/ramp30" -o "$tmp/mesh" --form triangles > /dev/null
"$HYMESH" solve "$SRC/cases/ramp30" --mesh "$tmp/mesh/mesh.h5" -o "$tmp/run" --threads 2 --no-plots > /dev/null
/usr/bin/python3 - "$tmp/mesh/mesh.h5" "$tmp/run/report.json" "$tmp/run/solution.h5" <<'PY'
import json, sys
import h5py
import numpy as np
with h5py.File(sys.argv[1]) as f:
    sizes = np.diff(f["mesh/cell_offsets"][:])
assert (sizes == 3).all(), "the triangles form has a cell that is not a triangle"
r = json.load(open(sys.argv[2]))
assert r["converged"] and r["residual_drop_orders"] >= 8.0, r
assert r["iterations"] <= 300, r["iterations"]
with h5py.File(sys.argv[3]) as f:
    mach = f["fields/mach"][:, 0]
# M 3 inflow: the shock and the expansion at the ramp's end keep the flow below Mach 3.5.
assert mach.max() < 3.5, mach.max()
PY
echo ok
