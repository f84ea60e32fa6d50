#!/usr/bin/env bash
# hymesh quality and hymesh plot from the command line: the exit status (0 valid, 3 invalid,
# 1 bad input), the JSON report's content, and PNG pictures; no output file on failure.
# Usage: quality_plot.sh HYMESH_BINARY SOURCE_DIR
set -u
hymesh=$1
src=$2
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
naca=$src/tests/data/mesh_NACA0012_inv.su2

# A valid real mesh: exit 0, table printed, JSON with the documented keys and numbers.
"$hymesh" quality "$naca" --json "$tmp/q.json" > "$tmp/out" 2> "$tmp/err"
rc=$?
[ "$rc" -eq 0 ] || fail "quality on the SU2 mesh: exit $rc: $(cat "$tmp/err")"
grep -q "scaled Jacobian" "$tmp/out" || fail "no table printed"
grep -q ": valid" "$tmp/out" || fail "no validity verdict printed"
$py - "$tmp/q.json" <<'PY' || fail "JSON content"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["points"] == 5233, j["points"]
assert j["cells"] == {"total": 10216, "triangle": 10216, "quad": 0, "polygon": 0}, j["cells"]
r = j["regions"]["background"]
for k in ["cells", "min_area", "max_area", "min_angle_deg", "max_angle_deg", "max_aspect_ratio",
          "min_scaled_jacobian", "max_condition"]:
    assert k in r, k
assert r["cells"] == 10216
assert 0 < r["min_area"] < r["max_area"]
assert 0 < r["min_angle_deg"] < 60 < r["max_angle_deg"] < 180
assert r["max_aspect_ratio"] >= 1 and r["max_condition"] >= 1
assert 0 < r["min_scaled_jacobian"] <= 1
v = j["valid"]
assert v["negative_cells"] == 0 and v["watertight"] is True and v["ok"] is True
assert v["area_relative_error"] < 1e-12
assert j["markers"] == {"airfoil": 200, "farfield": 50}, j["markers"]
PY

# An invalid mesh (a unit square of two triangles whose left side is not marked): exit 3, and the
# JSON is still written.
cat > "$tmp/hole.su2" <<'SU2'
NDIME= 2
NELEM= 2
5 0 1 2 0
5 0 2 3 1
NPOIN= 4
0 0 0
1 0 1
1 1 2
0 1 3
NMARK= 1
MARKER_TAG= wall
MARKER_ELEMS= 3
3 0 1
3 1 2
3 2 3
SU2
"$hymesh" quality "$tmp/hole.su2" --json "$tmp/hole.json" > "$tmp/out" 2> "$tmp/err"
rc=$?
[ "$rc" -eq 3 ] || fail "quality on a mesh with an unmarked boundary edge: exit $rc, expected 3"
grep -q "INVALID" "$tmp/out" || fail "invalid mesh not reported: $(cat "$tmp/out")"
$py -c "
import json, sys
v = json.load(open('$tmp/hole.json'))['valid']
assert v['ok'] is False and v['watertight'] is False and v['open_boundary_edges'] == 3, v
assert any('3->0 of cell 1' in p for p in v['problems']), v['problems']
" || fail "invalid-mesh JSON"

# Bad input: exit 1, message names the file, no JSON written.
"$hymesh" quality "$tmp/missing.su2" --json "$tmp/none.json" > "$tmp/out" 2> "$tmp/err"
rc=$?
[ "$rc" -eq 1 ] || fail "missing file: exit $rc, expected 1"
grep -q "missing.su2" "$tmp/err" || fail "missing file not named: $(cat "$tmp/err")"
[ ! -e "$tmp/none.json" ] || fail "JSON written for a missing file"
"$hymesh" quality --help | grep -q "3 when" || fail "--help does not document exit status 3"

# Pictures: whole mesh, zoomed window, a quality field; bad options leave nothing.
"$hymesh" plot "$naca" -o "$tmp/all.png" --width 600 > /dev/null || fail "plot whole"
"$hymesh" plot "$naca" -o "$tmp/zoom.png" --window -0.1,1.1,-0.3,0.3 --width 800 > /dev/null || fail "plot zoom"
"$hymesh" plot "$naca" -o "$tmp/sj.png" --field scaled_jacobian --window -0.1,1.1,-0.3,0.3 > /dev/null || fail "plot field"
for f in all zoom sj; do
  [ "$(head -c 8 "$tmp/$f.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "$f.png is not a PNG"
done
# 800 wide, 0.6/1.2 of that high plus the 40-pixel title band.
$py -c "
import struct
d = open('$tmp/zoom.png', 'rb').read(24)
w, h = struct.unpack('>II', d[16:24])
assert (w, h) == (800, 440), (w, h)
" || fail "zoom.png size"
"$hymesh" plot "$naca" -o "$tmp/bad.png" --window 1,0,0,1 > /dev/null 2> "$tmp/err"
[ $? -eq 1 ] || fail "bad window: exit status"
"$hymesh" plot "$naca" -o "$tmp/bad.png" --field no_such_field > /dev/null 2> "$tmp/err"
[ $? -eq 1 ] || fail "unknown field: exit status"
grep -q "no_such_field" "$tmp/err" || fail "unknown field not named"
[ ! -e "$tmp/bad.png" ] || fail "bad.png left behind"
leftovers=$(find "$tmp" -name '*.tmp*' | wc -l)
[ "$leftovers" -eq 0 ] || fail "temporary files left: $leftovers"

[ "$failures" -eq 0 ] && echo "quality_plot: all checks passed"
exit $((failures > 0))
