#!/bin/bash
# hymesh partition: the figures of the partitions the solver's ranks would use (edge cut,
# imbalance, halo per rank) for several rank counts, as a table and as JSON; clear errors for
# more parts than cells and for no part count.
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$HYMESH" partition "$SRC/tests/data/mesh_NACA0012_inv.su2" --parts 1 2 8 --json "$tmp/p.json" > "$tmp/p.log"
grep -q "10216 cells" "$tmp/p.log" || { cat "$tmp/p.log"; exit 1; }
/usr/bin/python3 - "$tmp/p.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["cells"] == 10216, j["cells"]
one, two, eight = j["partitions"]
assert one["parts"] == 1 and one["edge_cut"] == 0 and one["halo_cells_max"] == 0, one
for p in (two, eight):
    assert p["edge_cut"] > 0 and p["halo_cells_max"] > 0 and p["imbalance"] < 1.1, p
    assert p["exchange_bytes_max"] == 32 * p["halo_cells_max"], p
# More parts cut more faces, and each part's halo is a larger share of its own cells.
assert eight["edge_cut"] > two["edge_cut"] and eight["halo_fraction_mean"] > two["halo_fraction_mean"], (two, eight)
PY
set +e
"$HYMESH" partition "$SRC/tests/data/mesh_NACA0012_inv.su2" --parts 20000 > "$tmp/e.log" 2>&1
rc=$?
set -e
test $rc -eq 1 && grep -q "20000 ranks for a mesh of 10216 cells" "$tmp/e.log" || { echo "exit $rc"; cat "$tmp/e.log"; exit 1; }
"$HYMESH" partition "$SRC/tests/data/mesh_NACA0012_inv.su2" > /dev/null 2>&1 && { echo "no --parts accepted"; exit 1; }
echo "partition: all checks passed"
