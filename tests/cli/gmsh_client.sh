#!/usr/bin/env bash
# The real Gmsh program (Debian's gmsh 4.8.4) as a client of our .msh files, and as a source of
# meshes for us:
#  (a) hymesh writes SU2's NACA0012 mesh as .msh; gmsh reads it and counts the same 2D cells and
#      the physical groups; what gmsh writes back, hymesh reads with the same counts.
#  (b) gmsh meshes a square with a circular hole (physical curves wall and farfield, a physical
#      surface); hymesh reads it, converts it to .su2 and back, and the result passes the validity
#      checker (hymesh quality --json).
#  (c) cell fields: hymesh writes a .msh with a 1- and a 2-component field (a NaN cell value, NaN
#      on the boundary lines, regions interleaved so file order is not tag order); gmsh reads it
#      without a warning into one view per field, and every element of the views holds the value
#      of its cell.
#  (d) hymesh convert reports the clockwise cells it reversed when reading a .msh.
# Usage: gmsh_client.sh HYMESH_BINARY SOURCE_DIR
set -u
hymesh=$1
src=$2
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
command -v gmsh > /dev/null || { echo "FAIL: the gmsh program is not installed (scripts/setup installs it)"; exit 1; }

# Counts of what gmsh loaded from a .msh: merged by a .geo script that prints them.
gmsh_counts() {
  cat > "$tmp/count.geo" << EOF
Merge "$1";
Printf("hymesh-count triangles %g quads %g", Mesh.NbTriangles, Mesh.NbQuadrangles);
EOF
  gmsh "$tmp/count.geo" -0 -o "$tmp/gmsh_rewrite.msh" > "$tmp/gmsh.log" 2>&1 || { fail "gmsh failed on $1: $(tail -5 "$tmp/gmsh.log")"; return; }
  grep -q "^Error" "$tmp/gmsh.log" && fail "gmsh reported errors on $1: $(grep '^Error' "$tmp/gmsh.log")"
  grep -q "^Warning" "$tmp/gmsh.log" && fail "gmsh warned on $1: $(grep '^Warning' "$tmp/gmsh.log")"
  grep "hymesh-count" "$tmp/gmsh.log" | sed 's/.*hymesh-count //'
}

# (a) NACA0012: 10,216 triangles, markers airfoil (200 edges) and farfield (50).
naca="$src/tests/data/mesh_NACA0012_inv.su2"
"$hymesh" convert "$naca" "$tmp/naca.msh" > "$tmp/out" 2>&1 || fail "convert naca to msh: $(cat "$tmp/out")"
counts=$(gmsh_counts "$tmp/naca.msh")
[ "$counts" = "triangles 10216 quads 0" ] || fail "gmsh counts '$counts' in naca.msh, expected 10216 triangles"
grep -q '^1 [0-9]* "airfoil"$' "$tmp/gmsh_rewrite.msh" || fail "gmsh lost the airfoil physical group"
grep -q '^1 [0-9]* "farfield"$' "$tmp/gmsh_rewrite.msh" || fail "gmsh lost the farfield physical group"
grep -q '^2 [0-9]* "background"$' "$tmp/gmsh_rewrite.msh" || fail "gmsh lost the background surface group"
"$hymesh" convert "$tmp/gmsh_rewrite.msh" "$tmp/naca_back.su2" > "$tmp/out" 2>&1 || fail "reading gmsh's rewrite: $(cat "$tmp/out")"
grep -q "5233 points, 10216 cells (10216 triangles, 0 quads, 0 polygons), 2 markers (airfoil 200, farfield 50)" "$tmp/out" \
  || fail "gmsh's rewrite of naca.msh read as: $(cat "$tmp/out")"

# Quads and an unnamed physical group survive too (a mesh gmsh itself made, through our writer).
"$hymesh" convert "$src/tests/data/gmsh484_hole_quads.msh" "$tmp/quads.msh" > "$tmp/out" 2>&1 || fail "convert quads: $(cat "$tmp/out")"
counts=$(gmsh_counts "$tmp/quads.msh")
[ "$counts" = "triangles 0 quads 150" ] || fail "gmsh counts '$counts' in quads.msh, expected 150 quads"

# (b) A mesh made by the gmsh program, read by us.
cat > "$tmp/hole.geo" << 'EOF'
lc = 0.15;
Point(1) = {-2, -1.5, 0, lc};
Point(2) = {3, -1.5, 0, lc};
Point(3) = {3, 1.5, 0, lc};
Point(4) = {-2, 1.5, 0, lc};
Point(5) = {0, 0, 0, lc / 3};
Point(6) = {0.5, 0, 0, lc / 3};
Point(7) = {-0.5, 0, 0, lc / 3};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Circle(5) = {6, 5, 7};
Circle(6) = {7, 5, 6};
Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6};
Plane Surface(1) = {1, 2};
Physical Curve("farfield") = {1, 2, 3, 4};
Physical Curve("wall") = {5, 6};
Physical Surface("fluid") = {1};
EOF
gmsh -2 "$tmp/hole.geo" -format msh41 -o "$tmp/hole.msh" > "$tmp/gmsh.log" 2>&1 || fail "gmsh could not mesh hole.geo: $(tail -5 "$tmp/gmsh.log")"
made=$(gmsh_counts "$tmp/hole.msh")
ntri=$(echo "$made" | awk '{print $2}')
[ -n "$ntri" ] && [ "$ntri" -gt 500 ] || fail "gmsh made '$made'"
"$hymesh" convert "$tmp/hole.msh" "$tmp/hole.su2" > "$tmp/out" 2>&1 || fail "read gmsh's hole.msh: $(cat "$tmp/out")"
grep -q "$ntri cells ($ntri triangles, 0 quads, 0 polygons), 2 markers (farfield [0-9]*, wall [0-9]*)" "$tmp/out" \
  || fail "hole.msh read as: $(cat "$tmp/out") (gmsh: $made)"
"$hymesh" convert "$tmp/hole.su2" "$tmp/hole_back.msh" > "$tmp/out" 2>&1 || fail "hole.su2 back to msh: $(cat "$tmp/out")"
for mesh in hole.msh hole.su2 hole_back.msh; do
  if ! "$hymesh" quality "$tmp/$mesh" --json "$tmp/q.json" > "$tmp/out" 2>&1; then
    fail "hymesh quality $mesh: $(tail -5 "$tmp/out")"
    continue
  fi
  "$py" - "$tmp/q.json" "$ntri" << 'EOF' || fail "validity of $mesh: $(cat "$tmp/out")"
import json, sys
q = json.load(open(sys.argv[1]))
v = q["valid"]
problems = []
if v["negative_cells"] != 0: problems.append(f"{v['negative_cells']} negative cells")
if not v["watertight"]: problems.append("not watertight")
if not v["area_relative_error"] < 1e-12: problems.append(f"area error {v['area_relative_error']}")
if q["cells"]["total"] != int(sys.argv[2]): problems.append(f"{q['cells']['total']} cells")
if problems:
    print("; ".join(problems))
    sys.exit(1)
EOF
done
# The hole mesh back in gmsh: the same triangles.
counts=$(gmsh_counts "$tmp/hole_back.msh")
[ "$counts" = "triangles $ntri quads 0" ] || fail "gmsh counts '$counts' in hole_back.msh, expected $ntri triangles"

# (c) Fields. Cells: quad [0,1]^2 (viscous), triangles (1,0)-(2,0)-(2,1) (background) and
# (1,0)-(2,1)-(1,1) (stitch).
"$py" - "$tmp/fields.h5" << 'EOF' || fail "h5py could not write fields.h5"
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "w", libver="latest") as f:
    f.attrs["hymesh_format_version"] = np.int32(1)
    m = f.create_group("mesh")
    m["points"] = np.array([[0, 0], [1, 0], [2, 0], [0, 1], [1, 1], [2, 1]], float)
    m["cell_offsets"] = np.array([0, 4, 7, 10], np.int32)
    m["cell_nodes"] = np.array([0, 1, 4, 3, 1, 2, 5, 1, 5, 4], np.int32)
    m["cell_region"] = np.array([1, 0, 2], np.int32)
    m["boundary"] = np.array([[0, 1, 0], [1, 2, 0], [2, 5, 1], [5, 4, 1], [4, 3, 1], [3, 0, 1]], np.int32)
    m["markers"] = np.array(["wall", "farfield"], dtype=h5py.string_dtype())
    g = f.create_group("fields")
    g["rho"] = np.array([[1.0 / 3.0], [-2.5e-7], [np.nan]])
    g["velocity"] = np.array([[1.25, -2.0], [3.0, 0.1], [5.5, 6.0]])
EOF
"$hymesh" convert "$tmp/fields.h5" "$tmp/fields.msh" > "$tmp/out" 2>&1 || fail "convert fields.h5 to msh: $(cat "$tmp/out")"
cat > "$tmp/views.geo" << EOF
Merge "$tmp/fields.msh";
Printf("hymesh-views %g", PostProcessing.NbViews);
Save View[0] "$tmp/view0.pos";
Save View[1] "$tmp/view1.pos";
EOF
if gmsh "$tmp/views.geo" -0 > "$tmp/gmsh.log" 2>&1; then
  # Saving a view as .pos always warns that it drops interpolation matrices; nothing else may.
  grep -q "^Error" "$tmp/gmsh.log" && fail "gmsh reported errors on fields.msh: $(grep '^Error' "$tmp/gmsh.log")"
  grep "^Warning" "$tmp/gmsh.log" | grep -qv "interpolation matrices" && fail "gmsh warned on fields.msh: $(grep '^Warning' "$tmp/gmsh.log")"
  grep -q "hymesh-views 2$" "$tmp/gmsh.log" || fail "gmsh made '$(grep hymesh-views "$tmp/gmsh.log")' views of fields.msh, expected 2"
  "$py" - "$tmp/fields.h5" "$tmp/view0.pos" "$tmp/view1.pos" << 'EOF' || fail "gmsh's views of fields.msh are wrong"
import re, sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    pts, off, nodes = f["mesh/points"][()], f["mesh/cell_offsets"][()], f["mesh/cell_nodes"][()]
    fields = [f["fields/rho"][()], f["fields/velocity"][()]]
cell_of = {frozenset(tuple(pts[v]) for v in nodes[off[c]:off[c + 1]]): c for c in range(len(off) - 1)}
bad = []
for k, (pos, want) in enumerate(zip(sys.argv[2:], fields)):
    seen = 0
    for shape, coords, values in re.findall(r"^[SV]([LTQ])\(([^)]*)\)\{([^}]*)\};", open(pos).read(), re.M):
        seen += 1
        xyz = [float(t) for t in coords.split(",")]
        corners = frozenset((xyz[i], xyz[i + 1]) for i in range(0, len(xyz), 3))
        vals = np.array([float(t) for t in values.split(",")]).reshape(len(corners), -1)
        if shape == "L":
            if not np.isnan(vals).all():
                bad.append(f"view {k}: line {sorted(corners)} has {vals.tolist()}")
            continue
        c = cell_of.get(corners)
        if c is None:
            bad.append(f"view {k}: element {sorted(corners)} is no cell")
            continue
        # Every node of the element holds the cell's components (gmsh 4.8.4 keeps the 2 of
        # velocity, though its .pos output calls such a view scalar).
        if not all(np.array_equal(row[:want.shape[1]], want[c], equal_nan=True) for row in vals):
            bad.append(f"view {k}: cell {c} has {vals.tolist()}, expected {want[c].tolist()}")
    if seen != 9:
        bad.append(f"view {k}: {seen} elements, expected 9 (3 cells, 6 lines)")
if bad:
    print("\n".join(bad))
    sys.exit(1)
EOF
else
  fail "gmsh failed on fields.msh: $(tail -5 "$tmp/gmsh.log")"
fi

# (d) The second triangle of the unit square is clockwise.
cat > "$tmp/cw.msh" << 'EOF'
$MeshFormat
4.1 0 8
$EndMeshFormat
$Nodes
1 4 1 4
2 1 0 4
1
2
3
4
0 0 0
1 0 0
1 1 0
0 1 0
$EndNodes
$Elements
1 2 1 2
2 1 2 2
1 1 2 3
2 1 4 3
$EndElements
EOF
"$hymesh" convert "$tmp/cw.msh" "$tmp/cw.su2" > "$tmp/out" 2>&1 || fail "convert cw.msh: $(cat "$tmp/out")"
grep -q "; 1 clockwise cells reversed on reading" "$tmp/out" || fail "convert of cw.msh did not report the reversed cell: $(cat "$tmp/out")"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "gmsh_client: all checks passed"
