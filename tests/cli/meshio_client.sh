# An outside client reads what `hymesh convert` writes: Debian's python3-meshio opens our .su2,
# .msh, .vtu and .xdmf (+ .h5) of SU2's NACA0012 mesh, of a triangle/quad mesh with 1- and
# 4-component fields, and of a mixed mesh with polygons (voxels with hanging nodes); point and
# cell counts must match, and in the .msh files every cell must carry its input cell's field
# values and every boundary line NaN. The two input .h5 files are written here by h5py from the
# layout in docs/formats.md, so our reader is also checked against an independent writer.
#
# Known client limit (Debian 12, meshio 5.0.0): meshio's XDMF reader has no entry for the XDMF
# Polygon code 3 in its Mixed table, so it cannot read the sidecar of a mesh with polygons. For
# that file the script requires exactly that failure (KeyError 3; if a newer meshio reads it,
# its counts are checked instead) and checks the sidecar and its h5 with h5py following the
# XDMF rules: every DataItem resolves to a dataset of its declared dimensions and the Mixed
# array decodes to the right cells.
#
# usage: bash meshio_client.sh HYMESH_BINARY SOURCE_DIR
set -euo pipefail
hymesh=$1
src=$2
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

if ! "$py" -c 'import meshio, h5py, numpy' 2>/dev/null; then
  echo "FAIL: $py needs meshio, h5py and numpy (Debian python3-meshio python3-h5py; scripts/setup)"
  exit 1
fi

# Inputs: triquad.h5 (no polygons) and mixed.h5 (with pentagons), in hymesh's native layout.
"$py" - "$work" <<'PYEOF'
import sys, h5py, numpy as np
work = sys.argv[1]

def build(rows, hanging):
    """Columns of unit cells: x in [0,1] split into triangles, x in [1,2] quads that become
    pentagons when the cells right of x = 2 are refined (hanging), x in [2,6] half-size quads
    (hanging) or unit quads."""
    pts, index = [], {}
    def node(x2, y2):  # coordinates in half units
        if (x2, y2) not in index:
            index[(x2, y2)] = len(pts)
            pts.append((x2 / 2.0, y2 / 2.0))
        return index[(x2, y2)]
    cells, region = [], []
    for j in range(rows):
        y0, y1 = 2 * j, 2 * j + 2
        a, b, c, d = node(0, y0), node(2, y0), node(2, y1), node(0, y1)
        cells += [[a, b, c], [a, c, d]]; region += [2, 2]
        if hanging:
            cells.append([node(2, y0), node(4, y0), node(4, y0 + 1), node(4, y1), node(2, y1)])
        else:
            cells.append([node(2, y0), node(4, y0), node(4, y1), node(2, y1)])
        region.append(0)
    if hanging:
        for j in range(2 * rows):
            for i in range(4, 12):
                cells.append([node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)]); region.append(1)
    else:
        for j in range(rows):
            for i in range(4, 12, 2):
                cells.append([node(i, 2 * j), node(i + 2, 2 * j), node(i + 2, 2 * j + 2), node(i, 2 * j + 2)])
                region.append(1)
    # Boundary: the cell edges used once, in the cell's counter-clockwise direction.
    uses = {}
    for cell in cells:
        for k in range(len(cell)):
            e = (cell[k], cell[(k + 1) % len(cell)])
            uses[frozenset(e)] = uses.get(frozenset(e), []) + [e]
    edges = []
    for es in uses.values():
        if len(es) == 1:
            a, b = es[0]
            edges.append([a, b, 0 if pts[a][1] == 0 and pts[b][1] == 0 else 1])
    return np.array(pts), cells, np.array(region), np.array(edges)

for name, hanging in (("triquad", False), ("mixed", True)):
    pts, cells, region, edges = build(8, hanging)
    with h5py.File(f"{work}/{name}.h5", "w", libver="latest") as f:
        f.attrs["hymesh_format_version"] = np.int32(1)
        f.attrs["source"] = "tests/cli/meshio_client.sh"
        m = f.create_group("mesh")
        m["points"] = pts
        m["cell_offsets"] = np.concatenate([[0], np.cumsum([len(c) for c in cells])]).astype(np.int32)
        m["cell_nodes"] = np.concatenate(cells).astype(np.int32)
        m["cell_region"] = region.astype(np.int32)
        m["boundary"] = edges.astype(np.int32)
        m["markers"] = np.array(["wall", "farfield"], dtype=h5py.string_dtype())
        n = len(cells)
        g = f.create_group("fields")
        g["density"] = (1.0 + 0.01 * np.arange(n)).reshape(n, 1)
        g["state"] = np.arange(4 * n, dtype=float).reshape(n, 4) / 7.0
PYEOF

naca="$src/tests/data/mesh_NACA0012_inv.su2"
for ext in su2 msh vtu xdmf; do
  "$hymesh" convert "$naca" "$work/naca.$ext" >/dev/null
  "$hymesh" convert "$work/triquad.h5" "$work/triquad_out.$ext" >/dev/null
  "$hymesh" convert "$work/mixed.h5" "$work/mixed_out.$ext" >/dev/null
done

"$py" - "$work" <<'PYEOF'
import os, sys, warnings
import xml.etree.ElementTree as ET
import h5py, meshio, numpy as np
warnings.simplefilter("ignore")
work = sys.argv[1]
passed = failed = 0

def check(what, got, want):
    global passed, failed
    if got == want:
        passed += 1
    else:
        failed += 1
        print(f"FAIL: {what}: got {got!r}, expected {want!r}")

def read(name):
    """meshio's reading of `name`, or None (counted as a failure) when meshio refuses it."""
    global failed
    try:
        return meshio.read(os.path.join(work, name))
    except Exception as e:
        failed += 1
        print(f"FAIL: meshio cannot read {name}: {type(e).__name__}: {e}")
        return None

def counts(mesh, skip=()):
    out = {}
    for block in mesh.cells:
        if block.type not in skip:
            out[block.type] = out.get(block.type, 0) + len(block.data)
    return out

def data_shape(mesh, name):
    return np.concatenate(mesh.cell_data[name]).shape if name in mesh.cell_data else None

# SU2's NACA0012: 5,233 points, 10,216 triangles, 200 + 50 marker edges.
for ext in ("su2", "msh", "vtu", "xdmf"):
    if (m := read(f"naca.{ext}")) is not None:
        check(f"naca.{ext} points", len(m.points), 5233)
        lines = {"line": 250} if ext in ("su2", "msh") else {}
        check(f"naca.{ext} cells", counts(m), {"triangle": 10216, **lines})
        if ext in ("vtu", "xdmf"):
            check(f"naca.{ext} region data", data_shape(m, "region"), (10216,))

# Triangles and quads with a 1- and a 4-component field: 8 rows of 2 triangles + 1 + 4 quads;
# 63 points. The formats without polygons keep it as it is.
with h5py.File(os.path.join(work, "triquad.h5"), "r") as f:
    state = f["fields/state"][()]
for ext in ("su2", "msh", "vtu", "xdmf"):
    if (m := read(f"triquad_out.{ext}")) is not None:
        check(f"triquad.{ext} points", len(m.points), 63)
        check(f"triquad.{ext} cells", counts(m, skip=("line",)), {"triangle": 16, "quad": 40})
        if ext in ("vtu", "xdmf"):
            check(f"triquad.{ext} density rows", data_shape(m, "density")[0], 56)
            check(f"triquad.{ext} state shape", data_shape(m, "state"), (56, 4))
            check(f"triquad.{ext} state values", bool(np.array_equal(np.concatenate(m.cell_data["state"]), state)), True)

# .msh fields: meshio drops the element tags of $ElementData and deals the entries out to the
# element blocks in file order, lines included. Every 2D cell meshio builds must carry exactly the
# values of the input cell it comes from (the one holding all its nodes: a pentagon's triangles
# take the pentagon's values), found by its nodes, and every boundary line NaN.
def check_msh_fields(name, source):
    with h5py.File(os.path.join(work, source), "r") as f:
        offsets, nodes = f["mesh/cell_offsets"][()], f["mesh/cell_nodes"][()]
        fields = {k: f["fields"][k][()] for k in ("density", "state")}
    cells_of_node = {}
    for c in range(len(offsets) - 1):
        for v in nodes[offsets[c]:offsets[c + 1]]:
            cells_of_node.setdefault(int(v), set()).add(c)
    m = read(name)
    if m is None:
        return
    wrong = lines_not_nan = unmatched = 0
    for key, want in fields.items():
        if key not in m.cell_data:
            check(f"{name} has field {key}", sorted(m.cell_data), "a list with " + key)
            continue
        for block, data in zip(m.cells, m.cell_data[key]):
            data = np.asarray(data).reshape(len(block.data), -1)
            if block.type == "line":
                lines_not_nan += int(np.count_nonzero(~np.isnan(data)))
                continue
            for cell, got in zip(block.data, data):
                owners = set.intersection(*(cells_of_node[int(v)] for v in cell))
                if len(owners) != 1:
                    unmatched += 1
                elif not np.array_equal(got, want[owners.pop()]):
                    wrong += 1
    check(f"{name} cells whose field values are not their input cell's", wrong, 0)
    check(f"{name} cells without one input cell", unmatched, 0)
    check(f"{name} boundary-line field values that are not NaN", lines_not_nan, 0)

check_msh_fields("triquad_out.msh", "triquad.h5")
check_msh_fields("mixed_out.msh", "mixed.h5")

# Polygons: 16 triangles, 8 pentagons (quads with a hanging node), 128 fine quads;
# 2 x 9 + 9 x 17 = 171 points. Formats without polygons: each pentagon becomes 3 triangles and
# no point is added.
for ext in ("su2", "msh", "vtu"):
    if (m := read(f"mixed_out.{ext}")) is not None:
        check(f"mixed.{ext} points", len(m.points), 171)
        if ext == "vtu":
            check("mixed.vtu cells", counts(m), {"triangle": 16, "polygon": 8, "quad": 128})
            check("mixed.vtu polygon sizes", {b.data.shape[1] for b in m.cells if b.type == "polygon"}, {5})
        else:
            check(f"mixed.{ext} cells", counts(m, skip=("line",)), {"triangle": 40, "quad": 128})
try:
    m = meshio.read(os.path.join(work, "mixed_out.xdmf"))
    check("mixed.xdmf cells (meshio read polygons)", counts(m), {"triangle": 16, "polygon": 8, "quad": 128})
except KeyError as e:
    check("mixed.xdmf: meshio's known missing Polygon code", e.args, (3,))

# The polygon sidecar, checked by the XDMF rules with ElementTree and h5py.
grid = ET.parse(os.path.join(work, "mixed_out.xdmf")).getroot().find("Domain/Grid")
with h5py.File(os.path.join(work, "mixed_out.h5"), "r") as f:
    for item in grid.iter("DataItem"):
        file_name, dataset = item.text.strip().split(":")
        check(f"{dataset} file", file_name, "mixed_out.h5")
        dims = tuple(int(d) for d in item.get("Dimensions").split())
        check(f"{dataset} dims", f[dataset].shape, dims)
    topo = grid.find("Topology")
    check("topology type", topo.get("TopologyType"), "Mixed")
    check("topology cells", topo.get("NumberOfElements"), "152")
    mixed = f["xdmf/mixed_topology"][()]
    kinds, k = {}, 0
    while k < len(mixed):
        code = int(mixed[k])
        n = {4: 3, 5: 4}.get(code)
        if code == 3:
            n = int(mixed[k + 1])
            k += 1
        if n is None:
            check("mixed topology code", code, "3, 4 or 5")
            break
        kinds[(code, n)] = kinds.get((code, n), 0) + 1
        k += 1 + n
    check("mixed topology cells", kinds, {(4, 3): 16, (3, 5): 8, (5, 4): 128})
check("geometry type", grid.find("Geometry").get("GeometryType"), "XY")
types = {a.get("Name"): (a.get("AttributeType"), a.get("Center")) for a in grid.findall("Attribute")}
check("attributes", types, {"region": ("Scalar", "Cell"), "density": ("Scalar", "Cell"), "state": ("Matrix", "Cell")})

print(f"meshio_client: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
PYEOF
