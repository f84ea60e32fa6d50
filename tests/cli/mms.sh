#!/usr/bin/env bash
# hymesh mms: a tiny study writes report.json and table.md with errors and observed orders; bad
# options exit 1 with a message and leave no report.
# Usage: bash mms.sh HYMESH_BINARY SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
export OMP_NUM_THREADS=1

"$bin" mms -o "$tmp/ok" --solution subsonic --family quads --family polygons --meshes 2 --base 8 \
  --plot-script "$src/scripts/plot_mms.py" > "$tmp/ok.log" 2>&1
/usr/bin/python3 - "$tmp/ok/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["solution"] == "subsonic" and r["order"] == 2 and r["limiter"] is False
names = [f["name"] for f in r["families"]]
assert names == ["quads", "polygons"], names
for f in r["families"]:
    assert len(f["meshes"]) == 2
    a, b = f["meshes"]
    assert b["cells"] > 3 * a["cells"] and b["h"] < a["h"]
    for v in ("rho", "rhou", "rhov", "rhoE"):
        for n in ("L1", "L2", "Linf"):
            assert b["errors"][v][n] < a["errors"][v][n], (f["name"], v, n)
            assert 1.0 < b["orders"][v][n] < 3.5 or n == "Linf", (f["name"], v, n, b["orders"][v][n])
    assert b["unknowns"] == 4 * b["cells"] and b["converged"]
PY
test -s "$tmp/ok/table.md"
test -s "$tmp/ok/quads.png"
test -s "$tmp/ok/polygons.png"

for bad in "--family hexes" "--solution transonic" "--order 3" "--meshes 1" "--flux upwind"; do
  if "$bin" mms -o "$tmp/bad" $bad --no-plot > "$tmp/bad.log" 2>&1; then
    echo "mms accepted bad option: $bad"; exit 1
  fi
  grep -q "error" "$tmp/bad.log" || { echo "no error message for $bad"; cat "$tmp/bad.log"; exit 1; }
  test ! -e "$tmp/bad/report.json" || { echo "report written for $bad"; exit 1; }
done
echo "mms cli: ok"
