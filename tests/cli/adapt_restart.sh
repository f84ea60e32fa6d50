#!/bin/bash
# hymesh adapt writes each cycle as hymesh mesh and hymesh solve do: the cycle's mesh.h5 and
# solution.h5 restart `hymesh solve`, which then starts where the loop's solve stopped (its first
# residual is the loop's last), and metric.h5 reads back with the tensor on every cell.
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$HYMESH" adapt "$SRC/cases/ramp30" -o "$tmp/loop" --cycles 1 --iterations 100 --threads 1 --no-pictures
d="$tmp/loop/cycle-0"
for f in mesh.h5 mesh.xdmf solution.h5 solution.xdmf solution.vtu metric.h5 metric.xdmf report.json; do
  test -s "$d/$f" || { echo "missing $f"; exit 1; }
done
"$HYMESH" solve "$SRC/cases/ramp30" --mesh "$d/mesh.h5" --restart "$d/solution.h5" -o "$tmp/again" \
  --iterations 2 --threads 1 --no-plots || test $? -eq 3
/usr/bin/python3 - "$d/residual.csv" "$tmp/again/residual.csv" "$d/metric.h5" "$d/mesh.h5" <<'PY'
import csv, sys
import h5py
loop = list(csv.DictReader(open(sys.argv[1])))
again = list(csv.DictReader(open(sys.argv[2])))
last, first = float(loop[-1]["residual"]), float(again[0]["residual"])
# The loop's last row is the residual before its last update; the restart sees the state after.
assert first < 2.0 * last, (first, last)
# ... and not the cold start the loop began from.
assert first < 0.3 * float(loop[0]["residual"]), (first, loop[0]["residual"])
with h5py.File(sys.argv[3]) as m, h5py.File(sys.argv[4]) as mesh:
    n = mesh["mesh/cell_offsets"].shape[0] - 1
    for name in ("metric_m11", "metric_m12", "metric_m22", "metric_h1", "metric_h2"):
        assert m["fields/" + name].shape[0] == n, name
    assert (m["fields/metric_m11"][:] > 0).all() and (m["fields/metric_h1"][:] <= m["fields/metric_h2"][:]).all()
    assert "fields" not in mesh or len(mesh["fields"]) == 0
PY
echo ok
