#!/usr/bin/env bash
# hymesh mesh CASE --stage background: output files, report contents, and clean failures.
# Usage: bash mesh_background.sh HYMESH_BINARY SOURCE_DIR
set -euo pipefail
hymesh="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$hymesh" mesh "$src/cases/naca0012" --stage background -o "$work/naca" > "$work/log"
for f in background.h5 background.xdmf background.png background_leading_edge.png \
         background_trailing_edge.png report.json; do
  test -s "$work/naca/$f" || { echo "missing $f"; exit 1; }
done
/usr/bin/python3 - "$work/naca/report.json" "$work/naca/background.h5" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
t = r["tree"]
assert t["constraints_ok"] and t["metric_conforming"], t
assert t["leaves"] > 1000 and t["max_depth"] > 10, t
assert r["quality"]["valid"]["ok"], r["quality"]["valid"]
assert any("reversed" in n for n in r["geometry"]["notes"]), r["geometry"]
assert [s["stage"] for s in r["timings"]][-1] == "background"
import h5py  # the native file opens in an outside reader
with h5py.File(sys.argv[2], "r") as f:
    assert len(f.keys()) > 0
PY

# Triangles on request; the case's formats are honoured.
"$hymesh" mesh "$src/cases/rae2822" --stage background --form triangles -o "$work/rae" > /dev/null
/usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['output_form']=='triangles' and r['quality']['cells']['quad']==0, r['quality']['cells']" "$work/rae/report.json"

# Bad input: exit 1, a message naming the file and line, and no output folder contents.
mkdir -p "$work/bad"
cp "$src/cases/naca0012/naca0012_blunt.dat" "$work/bad/"
printf '[[body]]\nfile = "naca0012_blunt.dat"\nscael = 2\n' > "$work/bad/case.toml"
set +e
"$hymesh" mesh "$work/bad" --stage background -o "$work/bad_out" 2> "$work/err"
rc=$?
set -e
test "$rc" -eq 1 || { echo "expected exit 1, got $rc"; exit 1; }
grep -q "case.toml:3: unknown key 'scael'" "$work/err" || { cat "$work/err"; exit 1; }
test ! -e "$work/bad_out" || { echo "output written for a bad case"; exit 1; }

# A self-intersecting body: named file, line and point.
printf '0 0\n1 1\n1 0\n0 1\n' > "$work/bad/bowtie.dat"
printf '[[body]]\nfile = "bowtie.dat"\n' > "$work/bad/case.toml"
set +e
"$hymesh" mesh "$work/bad" --stage background -o "$work/bad_out" 2> "$work/err"
rc=$?
set -e
test "$rc" -eq 1 || { echo "expected exit 1, got $rc"; exit 1; }
grep -q "bowtie.dat:[0-9]*: body 'bowtie' point [0-9]*: self-intersecting" "$work/err" || { cat "$work/err"; exit 1; }
test ! -e "$work/bad_out"

# Unknown stage is refused by the command line.
set +e
"$hymesh" mesh "$src/cases/naca0012" --stage carving -o "$work/x" 2> /dev/null
rc=$?
set -e
test "$rc" -ne 0
echo "mesh_background: ok"
