#!/bin/bash
# Progress when stdout is a file: hymesh solve prints its header, plain iteration lines (no
# carriage returns) and always the closing line; hymesh mesh one line per stage; hymesh adapt a
# line per cycle stage, the cycle's line and the closing line. --quiet leaves stdout empty while
# errors and the not-converged message still reach stderr. On a terminal (script(1)) the solve's
# updating line carries the time left; the adaptation loop's stage lines after its first cycle
# carry the cycles done and the time left.
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cp "$SRC/tests/data/ramp_m3_unconverged.toml" "$tmp/case.toml"
# 20 iterations do not converge it (exit 3): the closing line says so all the same.
rc=0
"$HYMESH" solve "$tmp" -o "$tmp/run" --threads 1 --no-plots > "$tmp/solve.out" 2> "$tmp/solve.err" || rc=$?
test $rc -eq 3 || fail "solve: expected exit 3, got $rc: $(cat "$tmp/solve.err")"
head -n 1 "$tmp/solve.out" | grep -q "^hymesh solve: 384 cells" || fail "no header line: $(cat "$tmp/solve.out")"
grep -q "^iter      0  residual" "$tmp/solve.out" || fail "no first iteration line: $(cat "$tmp/solve.out")"
tail -n 1 "$tmp/solve.out" | grep -q "^not converged: stopped at the iteration limit" ||
  fail "the last line is not the outcome, said once: $(cat "$tmp/solve.out")"
if grep -q $'\r' "$tmp/solve.out"; then fail "carriage returns in piped output"; fi
# Piped through a pipe too, not only into a file.
"$HYMESH" solve "$tmp" -o "$tmp/run_pipe" --threads 1 --no-plots 2> /dev/null | tail -n 1 > "$tmp/pipe.out" || true
grep -q "^not converged: " "$tmp/pipe.out" || fail "through a pipe, no closing line: $(cat "$tmp/pipe.out")"

rc=0
"$HYMESH" solve "$tmp" -o "$tmp/run_quiet" --threads 1 --no-plots --quiet > "$tmp/quiet.out" 2> "$tmp/quiet.err" || rc=$?
test $rc -eq 3 || fail "solve --quiet: expected exit 3, got $rc"
test ! -s "$tmp/quiet.out" || fail "solve --quiet printed: $(cat "$tmp/quiet.out")"
grep -q "not converged" "$tmp/quiet.err" || fail "solve --quiet: no message on stderr: $(cat "$tmp/quiet.err")"
test -s "$tmp/run_quiet/report.json" || fail "solve --quiet wrote no report"

# hymesh mesh: each stage named as it starts, in order, then the summary.
"$HYMESH" mesh "$SRC/cases/ramp30" -o "$tmp/mesh" > "$tmp/mesh.out"
/usr/bin/python3 - "$tmp/mesh.out" <<'PY'
import sys
lines = open(sys.argv[1]).read().splitlines()
stages = [l.split(": ", 1)[1] for l in lines if l.startswith("meshing ramp30: ")]
assert stages == ["geometry", "viscous", "sources", "tree", "tree_check", "background", "carve_stitch",
                  "assemble", "check"], lines
assert lines[-1].startswith("wrote "), lines
PY
"$HYMESH" mesh "$SRC/cases/ramp30" -o "$tmp/mesh_quiet" --quiet > "$tmp/mesh_quiet.out"
test ! -s "$tmp/mesh_quiet.out" || fail "mesh --quiet printed: $(cat "$tmp/mesh_quiet.out")"
test -s "$tmp/mesh_quiet/mesh.h5" || fail "mesh --quiet wrote no mesh"

# hymesh adapt, one cycle: its stages, its line, the closing line.
rc=0
"$HYMESH" adapt "$SRC/cases/ramp30" -o "$tmp/adapt" --cycles 1 --iterations 20 --threads 1 --no-pictures \
  > "$tmp/adapt.out" 2> "$tmp/adapt.err" || rc=$?
test $rc -eq 0 -o $rc -eq 3 || fail "adapt: exit $rc: $(cat "$tmp/adapt.err")"
for l in "cycle 0: meshing" "cycle 0: solving" "cycle 0: writing"; do
  grep -qx "$l" "$tmp/adapt.out" || fail "adapt: no line '$l': $(cat "$tmp/adapt.out")"
done
tail -n 1 "$tmp/adapt.out" | grep -q "^hymesh adapt: 1 cycles" || fail "adapt: no closing line: $(cat "$tmp/adapt.out")"
rc=0
"$HYMESH" adapt "$SRC/cases/ramp30" -o "$tmp/adapt_quiet" --cycles 1 --iterations 20 --threads 1 --no-pictures \
  --quiet > "$tmp/adapt_quiet.out" 2> /dev/null || rc=$?
test $rc -eq 0 -o $rc -eq 3 || fail "adapt --quiet: exit $rc"
test ! -s "$tmp/adapt_quiet.out" || fail "adapt --quiet printed: $(cat "$tmp/adapt_quiet.out")"
test -s "$tmp/adapt_quiet/report.json" || fail "adapt --quiet wrote no report"
# On a terminal: one line rewritten in place, with the time left once the residual's rate of fall
# is known (a coarse O-grid solve of about a second).
sed -e 's/^points_per_side = .*/points_per_side = 48/' -e 's/^radial_cells = .*/radial_cells = 32/' \
  -e 's/^farfield_radius = .*/farfield_radius = 20.0/' "$SRC/cases/naca0012/flow_m05.toml" > "$tmp/naca.toml"
script -qec "'$HYMESH' solve '$tmp/naca.toml' -o '$tmp/tty' --threads 1 --no-plots" /dev/null > "$tmp/tty.out"
tr '\r' '\n' < "$tmp/tty.out" | grep -Eq "^iter +[0-9]+  residual .*  CD [0-9.]+  [0-9.]+ (s|min) left" ||
  fail "terminal: no iteration line with the time left: $(tr '\r' '\n' < "$tmp/tty.out")"

# hymesh adapt on a terminal: the solver's iterations between the stage lines.
script -qec "'$HYMESH' adapt '$SRC/cases/ramp30' -o '$tmp/adapt_tty' --cycles 1 --iterations 20 --threads 1 --no-pictures" \
  /dev/null > "$tmp/adapt_tty.out" || true
tr '\r' '\n' < "$tmp/adapt_tty.out" | grep -Eq "^cycle 0: solving, iter +[0-9]+  residual .*  CL [-0-9.]+  CD [-0-9.]+" ||
  fail "adapt on a terminal: no iteration line: $(tr '\r' '\n' < "$tmp/adapt_tty.out")"

# Two cycles: the second cycle's stages say how many are done and the time left.
cp -r "$SRC/cases/ramp30" "$tmp/ramp"
sed -i -e 's/^complexities = .*/complexities = [400]/' -e 's/^h_min = .*/h_min = 1.0e-2/' "$tmp/ramp/case.toml"
rc=0
"$HYMESH" adapt "$tmp/ramp" -o "$tmp/adapt2" --cycles 2 --threads 1 --no-pictures > "$tmp/adapt2.out" 2>&1 || rc=$?
test $rc -eq 0 || fail "adapt 2 cycles: exit $rc: $(cat "$tmp/adapt2.out")"
grep -Eq "^cycle 1: solving  \(1 of at most 2 cycles done, [0-9.]+ (s|min) left\)$" "$tmp/adapt2.out" ||
  fail "adapt: no time left on cycle 1: $(cat "$tmp/adapt2.out")"
echo ok
