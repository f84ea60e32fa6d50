#!/usr/bin/env bash
# The real Gmsh program (Debian's gmsh 4.8.4) as a client of our .msh files, and as a source of
# meshes for us:
#  (a) hymesh writes SU2's NACA0012 mesh as .msh; gmsh reads it and counts the same 2D cells and
#      the physical groups; what gmsh writes back, hymesh reads with the same counts.
#  (b) gmsh meshes a square with a circular hole (physical curves wall and farfield, a physical
#      surface); hymesh reads it, converts it to .su2 and back, and the result passes the validity
#      checker (hymesh quality --json).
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

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "gmsh_client: all checks passed"
