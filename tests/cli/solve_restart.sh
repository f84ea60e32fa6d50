#!/bin/bash
# hymesh solve on a small generated ramp: outputs, restart from the written solution, the
# preconditioner override, and clear errors (exit 1, no report) for an unknown preconditioner
# and for a case whose boundary conditions miss a marker.
set -euo pipefail
HYMESH="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$2/tests/data/ramp_m3_unconverged.toml" "$tmp/case.toml"
# 20 iterations do not converge it: the files are written all the same, and the exit status (3)
# says the run did not reach its goal.
set +e
"$HYMESH" solve "$tmp" -o "$tmp/run1" --threads 1 --no-plots > "$tmp/run1.log" 2>&1
rc=$?
set -e
test $rc -eq 3 || { echo "expected exit 3 (not converged), got $rc"; cat "$tmp/run1.log"; exit 1; }
grep -q "not converged" "$tmp/run1.log" || { echo "no closing line saying so"; cat "$tmp/run1.log"; exit 1; }
for f in solution.h5 solution.xdmf solution.vtu solution.cgns wall_cp.csv residual.csv report.json; do
  test -s "$tmp/run1/$f" || { echo "missing $f"; exit 1; }
done
/usr/bin/python3 - "$tmp/run1/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
for k in ["cl", "cd", "cm", "iterations", "residual_drop_orders", "converged", "cells", "time_s"]:
    assert k in r, k
assert r["cells"] == 24 * 16 and r["iterations"] == 20 and not r["converged"] and not r["diverged"], r
PY
# Restart: continuing from run 1 starts where it stopped, so its first residual is run 1's last.
"$HYMESH" solve "$tmp" -o "$tmp/run2" --threads 1 --no-plots --restart "$tmp/run1/solution.h5" --iterations 3 || test $? -eq 3
/usr/bin/python3 - "$tmp/run1/residual.csv" "$tmp/run2/residual.csv" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
last, first = float(a[-1]["residual"]), float(b[0]["residual"])
assert abs(first - last) <= 1e-9 * last, (first, last)
assert abs(float(a[0]["residual"]) - first) > 1e-3 * first  # run 2 did start from run 1, not free stream
PY
# --preconditioner goes through the [flow] key's own check: mg solves (the same first residual
# as run 1, the same free stream), an unknown name is an error naming the option.
"$HYMESH" solve "$tmp" -o "$tmp/run_mg" --threads 1 --no-plots --iterations 5 --preconditioner mg || test $? -eq 3
/usr/bin/python3 - "$tmp/run1/residual.csv" "$tmp/run_mg/residual.csv" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
assert len(b) == 6, len(b)
assert abs(float(a[0]["residual"]) - float(b[0]["residual"])) <= 1e-12 * float(a[0]["residual"])
assert float(b[-1]["residual"]) < float(b[0]["residual"])
PY
set +e
msg=$("$HYMESH" solve "$tmp" -o "$tmp/run_bad" --no-plots --preconditioner magic 2>&1)
rc=$?
set -e
test $rc -eq 1 || { echo "expected exit 1 for an unknown preconditioner, got $rc: $msg"; exit 1; }
echo "$msg" | grep -q -- "--preconditioner" || { echo "message does not name the option: $msg"; exit 1; }
test ! -e "$tmp/run_bad"
# A marker without a boundary condition: exit 1, message naming it, no outputs.
sed -i '/flow.boundary.top/,+1d' "$tmp/case.toml"
set +e
msg=$("$HYMESH" solve "$tmp" -o "$tmp/run3" --no-plots 2>&1)
rc=$?
set -e
test $rc -eq 1 || { echo "expected exit 1, got $rc: $msg"; exit 1; }
echo "$msg" | grep -q "top" || { echo "message does not name the marker: $msg"; exit 1; }
test ! -e "$tmp/run3/report.json"
echo ok
