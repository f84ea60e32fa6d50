#!/bin/bash
# A mesh whose memory, estimated before the stitch, exceeds --memory-limit is refused at once
# with the estimate and the limit named, exit 1 and no output folder; one within it runs and its
# report.json holds the estimate and the peak that the run then reached.
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
set +e
"$HYMESH" mesh "$SRC/cases/ramp30" -o "$tmp/refused" --memory-limit 0.05 -q 2>"$tmp/err"
rc=$?
set -e
test $rc -eq 1 || { echo "exit $rc"; cat "$tmp/err"; exit 1; }
grep -q "ramp30/case.toml: this mesh would need about 0.1[0-9]* GiB (about [0-9]* cells .*), more than the 0.05 GiB of the memory limit" "$tmp/err" ||
  { cat "$tmp/err"; exit 1; }
test ! -e "$tmp/refused"
"$HYMESH" mesh "$SRC/cases/ramp30" -o "$tmp/ok" --memory-limit 4 -q
/usr/bin/python3 - "$tmp/ok/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
m, cells = r["memory"], sum(r["cells_by_region"].values())
assert m["limit_bytes"] == 4 * 2**30, m
# The estimate errs high, and not by more than a few times on this case.
assert cells <= m["estimated_cells"] <= 3 * cells, (cells, m)
assert 0 < m["peak_bytes"] <= m["estimated_bytes"], m
PY
echo ok
