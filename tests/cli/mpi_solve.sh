#!/bin/bash
# hymesh solve under mpirun on 1, 2 and 4 ranks (4 oversubscribed on the 2 cores): the same
# forces to 1e-8 of the largest coefficient and the same fields to the convergence tolerance on the M 3 ramp (quads)
# and on NACA 0012 in the triangle form (SU2's mesh) and the polygon form (hymesh mesh), the
# report's rank data, the adaptation loop's cycles, and bad use: more ranks than cells, a rank
# killed mid-solve. Every mpirun is bounded by a timeout, so that a hang fails the test instead of
# stalling it.
set -euo pipefail
HYMESH="$1"
SRC="$2"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() {  # run RANKS OUT ARGS...: hymesh solve on RANKS ranks into $tmp/OUT
  local n=$1 out=$2
  shift 2
  timeout 300 mpirun --oversubscribe -np "$n" "$HYMESH" solve "$@" -o "$tmp/$out" --no-plots -q
}

# The ramp on 48 x 40 quads, to 10 orders; the airfoils to 12, where their forces have settled to
# 1e-10 (at 10 orders the SU2 mesh's lift differs by 1.4e-8 between one rank and two).
sed -e 's/^nx = .*/nx = 48/' -e 's/^ny = .*/ny = 40/' -e 's/^tolerance = .*/tolerance = 10.0/' \
  "$SRC/cases/ramp30/case.toml" > "$tmp/ramp.toml"
"$HYMESH" mesh "$SRC/cases/naca0012" -o "$tmp/poly" -q
for n in 1 2 4; do
  run $n ramp_$n "$tmp/ramp.toml"
  run $n tri_$n "$SRC/cases/naca0012/flow_m08.toml" --mesh "$SRC/tests/data/mesh_NACA0012_inv.su2" --tolerance 12
  run $n poly_$n "$SRC/cases/naca0012" --mesh "$tmp/poly/mesh.h5" --mach 0.5 --tolerance 12
done
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
import h5py
import numpy as np
tmp = sys.argv[1]
for case in ["ramp", "tri", "poly"]:
    one = json.load(open(f"{tmp}/{case}_1/report.json"))
    rho1 = h5py.File(f"{tmp}/{case}_1/solution.h5")["fields/rho"][:, 0]
    assert one["converged"] and one["ranks"]["ranks"] == 1, one
    for n in [2, 4]:
        r = json.load(open(f"{tmp}/{case}_{n}/report.json"))
        ranks = r["ranks"]
        assert r["converged"], (case, n, r["message"])
        assert ranks["ranks"] == n and ranks["edge_cut"] > 0 and ranks["halo_cells_max"] > 0, ranks
        assert 1.0 <= ranks["imbalance"] < 1.1 and ranks["communication_s"] > 0.0, ranks
        assert r["cells"] == one["cells"]
        # Relative to the largest coefficient: the M 0.5 polygon's CM of -0.002 moves by 2.6e-11
        # (1.3e-8 of itself) when one process's multigrid and the ranks' ILU converge it.
        scale = max(abs(one[k]) for k in ["cl", "cd", "cm"])
        for k in ["cl", "cd", "cm"]:
            assert abs(r[k] - one[k]) <= 1e-8 * scale, (case, n, k, r[k], one[k])
        rho = h5py.File(f"{tmp}/{case}_{n}/solution.h5")["fields/rho"][:, 0]
        # Ten orders of residual drop leave the state within about 1e-7 of its fixed point.
        diff = np.max(np.abs(rho - rho1)) / np.max(np.abs(rho1))
        assert diff < 1e-6, (case, n, diff)
        print(f"{case} {n} ranks: iterations {r['iterations']} (1 rank: {one['iterations']}), "
              f"CL {r['cl']:.10f}, rho differs by {diff:.1e}, edge cut {ranks['edge_cut']}")
PY

# The adaptation loop (two cycles of the ramp at complexity 1500): on 1 and 2 ranks the same cells
# in every cycle, and the same forces to the cycles' convergence tolerance.
for n in 1 2; do
  timeout 300 mpirun --oversubscribe -np $n "$HYMESH" adapt "$SRC/cases/ramp30" -o "$tmp/adapt_$n" --cycles 2 \
    --complexity 1500 --no-pictures -q
done
/usr/bin/python3 - "$tmp/adapt_1/report.json" "$tmp/adapt_2/report.json" <<'PY'
import json, sys
one, two = (json.load(open(f))["cycles"] for f in sys.argv[1:])
assert len(one) == len(two) == 2, (len(one), len(two))
for a, b in zip(one, two):
    assert a["cells"] == b["cells"], (a["cells"], b["cells"])
    assert abs(a["cl"] - b["cl"]) <= 1e-6 * abs(a["cl"]), (a["cl"], b["cl"])
print("adapt: cells per cycle", [c["cells"] for c in two], "on 1 and 2 ranks")
PY

# More ranks than cells: a clear error from the partition, a non-zero exit, no output.
sed -e 's/^nx = .*/nx = 2/' -e 's/^ny = .*/ny = 2/' "$SRC/cases/ramp30/case.toml" > "$tmp/tiny.toml"
set +e
timeout 60 mpirun --oversubscribe -np 6 "$HYMESH" solve "$tmp/tiny.toml" -o "$tmp/tiny" > "$tmp/tiny.log" 2>&1
rc=$?
set -e
test $rc -ne 0 -a $rc -ne 124 || { echo "6 ranks on 4 cells: exit $rc"; cat "$tmp/tiny.log"; exit 1; }
grep -q "6 ranks for a mesh of 4 cells" "$tmp/tiny.log" || { echo "no clear message"; cat "$tmp/tiny.log"; exit 1; }
test ! -e "$tmp/tiny/report.json" || { echo "a report was written"; exit 1; }

# Commands other than solve, adapt and polar refuse several ranks instead of running once per rank.
set +e
timeout 60 mpirun -np 2 "$HYMESH" mesh "$SRC/cases/naca0012" -o "$tmp/mesh2" > "$tmp/mesh2.log" 2>&1
rc=$?
set -e
test $rc -ne 0 -a $rc -ne 124 && grep -q "only solve, adapt and polar run on 2 MPI ranks" "$tmp/mesh2.log" ||
  { echo "mesh on 2 ranks: exit $rc"; cat "$tmp/mesh2.log"; exit 1; }
test ! -e "$tmp/mesh2" || { echo "mesh on 2 ranks wrote $tmp/mesh2"; exit 1; }

# A rank killed mid-solve ends the whole job, with a non-zero exit and no report.
sed -e 's/^iterations = .*/iterations = 100000/' -e 's/^tolerance = .*/tolerance = 15.0/' "$tmp/ramp.toml" > "$tmp/long.toml"
timeout 120 mpirun -np 2 "$HYMESH" solve "$tmp/long.toml" -o "$tmp/killed" --no-plots -q > "$tmp/killed.log" 2>&1 &
job=$!
for _ in $(seq 100); do
  sleep 0.2
  victim=$(pgrep -f "hymesh solve $tmp/long.toml" | tail -1 || true)
  test -n "$victim" && grep -q "^iter\|^$" "$tmp/killed.log" 2>/dev/null && break
done
sleep 2
test -n "$victim" || { echo "no rank to kill"; exit 1; }
kill -9 "$victim"
set +e
wait $job
rc=$?
set -e
test $rc -ne 0 -a $rc -ne 124 || { echo "killed rank: exit $rc (124: the job hung)"; cat "$tmp/killed.log"; exit 1; }
test ! -e "$tmp/killed/report.json" || { echo "a report was written"; exit 1; }
echo "mpi_solve: all checks passed"
