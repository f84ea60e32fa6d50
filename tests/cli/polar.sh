#!/bin/bash
# hymesh polar on a coarse NACA 0012 O-grid at M 0.5: bad input refused at once with no output;
# a sweep in one process (warm starts from the neighbour, fewer iterations than the cold start,
# lift odd in alpha), the same forces from two worker processes and from two MPI ranks; the
# files (polar.csv/json, the three PNGs, each angle's folder as `hymesh solve` writes it); an
# unconverged sweep listed as such with exit 3; --adapt on the ramp, its second angle's cycle 0
# started from the first's solution. Every run is bounded by a timeout.
set -euo pipefail
HYMESH="$1"
SRC="$2"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
sed -e 's/^points_per_side = .*/points_per_side = 24/' -e 's/^radial_cells = .*/radial_cells = 16/' \
  -e 's/^farfield_radius = .*/farfield_radius = 20.0/' "$SRC/cases/naca0012/flow_m05.toml" > "$tmp/naca.toml"

# Refused before any work: no output folder made.
refused() {  # refused MESSAGE ARGS...
  local msg=$1 rc=0
  shift
  timeout 60 "$HYMESH" polar "$@" -o "$tmp/bad" > "$tmp/bad.out" 2> "$tmp/bad.err" || rc=$?
  test $rc -eq 1 || fail "$*: expected exit 1, got $rc"
  grep -q "$msg" "$tmp/bad.err" || fail "$*: no '$msg' in: $(cat "$tmp/bad.err")"
  test ! -e "$tmp/bad" || fail "$*: made $tmp/bad"
}
refused "A0 = 8 is above A1 = -2" "$tmp/naca.toml" --alpha 8:-2:1
refused "STEP = 0 is not positive" "$tmp/naca.toml" --alpha 0:8:0
refused "STEP = -1 is not positive" "$tmp/naca.toml" --alpha 0:8:-1
refused "not of the form A0:A1:STEP" "$tmp/naca.toml" --alpha 0:8
printf 'name = "x"\n' > "$tmp/noflow.toml"
refused "no \[flow\] table" "$tmp/noflow.toml" --alpha 0:2:1
refused "processes of one thread each" "$tmp/naca.toml" --alpha 0:2:1 -j 2 --threads 2

timeout 120 "$HYMESH" polar "$tmp/naca.toml" --alpha -1:1:1 -o "$tmp/j1" > "$tmp/j1.out"
for f in polar.csv polar.json polar_cl.png polar_drag.png polar_cm.png; do
  test -s "$tmp/j1/$f" || fail "no $f"
done
for a in -1.00 +0.00 +1.00; do
  for f in solution.h5 solution.cgns solution.vtu report.json wall_cp.csv residual.csv residual.png; do
    test -s "$tmp/j1/alpha_$a/$f" || fail "no alpha_$a/$f"
  done
done
grep -Eq "^alpha \+1.00: converged; .* from alpha \+0.00; .*\[2 of 3, [0-9.]+ (s|min) left\]$" "$tmp/j1.out" || fail "no angle line: $(cat "$tmp/j1.out")"
tail -n 1 "$tmp/j1.out" | grep -q "^hymesh polar: 3 angles, 3 converged, 0 not converged, 0 failed" ||
  fail "no closing line: $(cat "$tmp/j1.out")"
# --replot draws the polar again from its polar.json: the same table, new pictures.
cp "$tmp/j1/polar.csv" "$tmp/j1.csv"
rm "$tmp/j1/polar_cl.png"
timeout 60 "$HYMESH" polar "$tmp/naca.toml" --alpha -1:1:1 -o "$tmp/j1" --replot -q
cmp -s "$tmp/j1.csv" "$tmp/j1/polar.csv" || fail "--replot changed polar.csv"
test -s "$tmp/j1/polar_cl.png" || fail "--replot drew no polar_cl.png"
timeout 120 "$HYMESH" polar "$tmp/naca.toml" --alpha -1:1:1 -o "$tmp/j2" -j 2 --no-plots -q
timeout 300 mpirun --oversubscribe -np 2 "$HYMESH" polar "$tmp/naca.toml" --alpha -1:1:1 -o "$tmp/mpi" --threads 1 \
  --no-plots > "$tmp/mpi.out"
test "$(grep -c "^alpha .*: converged" "$tmp/mpi.out")" -eq 3 || fail "mpirun: the lines printed once each: $(cat "$tmp/mpi.out")"
rc=0
timeout 60 mpirun --oversubscribe -np 2 "$HYMESH" polar "$tmp/naca.toml" --alpha -1:1:1 -o "$tmp/mpi_j2" -j 2 \
  > /dev/null 2> "$tmp/mpi_j2.err" || rc=$?
test $rc -eq 1 && grep -q "under mpirun" "$tmp/mpi_j2.err" || fail "mpirun -j 2: exit $rc: $(cat "$tmp/mpi_j2.err")"
/usr/bin/python3 - "$tmp" <<'PY'
import csv, json, sys
tmp = sys.argv[1]
rows = {n: list(csv.DictReader(open(f"{tmp}/{n}/polar.csv"))) for n in ["j1", "j2", "mpi"]}
one = rows["j1"]
assert [float(r["alpha_deg"]) for r in one] == [-1, 0, 1], one
assert all(r["status"] == "converged" for rs in rows.values() for r in rs), rows
cl = [float(r["cl"]) for r in one]
assert cl[0] < 0 < cl[2] and abs(cl[0] + cl[2]) < 1e-6 * abs(cl[2]) + 1e-9, cl
assert one[1]["warm_from_alpha_deg"] == "" and float(one[0]["warm_from_alpha_deg"]) == 0, one
its = [int(r["iterations"]) for r in one]
assert its[0] < its[1] and its[2] < its[1], its
for n in ["j2", "mpi"]:
    for a, b in zip(one, rows[n]):
        assert abs(float(a["cl"]) - float(b["cl"])) < 1e-7 and abs(float(a["cd"]) - float(b["cd"])) < 1e-8, (n, a, b)
# -j 2 splits -1..1 into -1 and 0..1: two cold starts.
assert rows["j2"][0]["warm_from_alpha_deg"] == "" and rows["j2"][1]["warm_from_alpha_deg"] == "", rows["j2"]
j = json.load(open(f"{tmp}/j1/polar.json"))
assert j["converged"] == 3 and j["failed"] == 0 and j["mach"] == 0.5, j
r = json.load(open(f"{tmp}/j1/alpha_+1.00/report.json"))
assert abs(r["cl"] - cl[2]) < 1e-9 and r["restart"] == "alpha_+0.00 (its solution)", r
m = json.load(open(f"{tmp}/mpi/alpha_+1.00/report.json"))
assert m["ranks"]["ranks"] == 2, m
PY

# Unconverged angles: listed, the rest go on, exit 3.
rc=0
timeout 120 "$HYMESH" polar "$tmp/naca.toml" --alpha 0:1:1 --iterations 3 -o "$tmp/open" --no-plots > "$tmp/open.out" \
  2> "$tmp/open.err" || rc=$?
test $rc -eq 3 || fail "unconverged: expected exit 3, got $rc"
test "$(grep -c ",not_converged," "$tmp/open/polar.csv")" -eq 2 || fail "polar.csv: $(cat "$tmp/open/polar.csv")"
grep -q "^alpha +1.00: NOT converged" "$tmp/open.out" || fail "no NOT converged line: $(cat "$tmp/open.out")"
grep -q "did not converge" "$tmp/open.err" || fail "stderr: $(cat "$tmp/open.err")"

# --adapt: an adaptation loop per angle, cycle 0 of the second from the first's solution; the
# ramp's one adapted cycle at a small complexity.
cp -r "$SRC/cases/ramp30" "$tmp/ramp"
sed -i -e 's/^complexities = .*/complexities = [400]/' -e 's/^h_min = .*/h_min = 1.0e-2/' "$tmp/ramp/case.toml"
rc=0
timeout 300 "$HYMESH" polar "$tmp/ramp" --alpha 0:1:1 --adapt --cycles 2 -o "$tmp/adapt" --no-plots \
  > "$tmp/adapt.out" 2> "$tmp/adapt.err" || rc=$?
test $rc -eq 0 || fail "--adapt: exit $rc: $(cat "$tmp/adapt.err")"
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
j = json.load(open(f"{tmp}/adapt/polar.json"))
assert j["adapt"] and j["converged"] == 2, j
for a in ["+0.00", "+1.00"]:
    r = json.load(open(f"{tmp}/adapt/alpha_{a}/report.json"))
    assert len(r["cycles"]) == 2, r
c0 = [json.load(open(f"{tmp}/adapt/alpha_{a}/cycle-0/report.json"))["transfer_residual_orders"] for a in ["+0.00", "+1.00"]]
assert c0[0] == 0 and c0[1] > 0.5, c0
PY
echo ok
