#!/usr/bin/python3
"""Split the quads of chosen mesh regions into two triangles: a diagnostic for the triangle form.

    /usr/bin/python3 scripts/studies/split_quads_by_region.py IN.h5 OUT.h5 REGIONS [--alternate]

REGIONS is a comma list of the native mesh's region codes (mesh/cell_region: 0 background,
1 viscous, 2 stitch). Every 4-node cell of those regions becomes two triangles along its first
diagonal (nodes 0-2), or, with --alternate, along the other diagonal for every other cell. The
other cells, the points and the boundary are kept; the XDMF topology group is dropped (the
solver and `hymesh quality` read the mesh group). It tells which triangles stall the
second-order solver (the `mixed` form with only the layers split, or only the background).
"""
import argparse
import shutil
import sys

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("regions")
    ap.add_argument("--alternate", action="store_true")
    a = ap.parse_args()
    try:
        regions = {int(x) for x in a.regions.split(",")}
    except ValueError:
        sys.exit(f"split_quads_by_region: REGIONS must be a comma list of integers, not '{a.regions}'")
    tmp = a.output + ".tmp"
    shutil.copy(a.input, tmp)
    with h5py.File(tmp, "r+") as f:
        for key in ("mesh/cell_offsets", "mesh/cell_nodes", "mesh/cell_region"):
            if key not in f:
                sys.exit(f"split_quads_by_region: {a.input} has no {key} (not a native hymesh mesh)")
        off = f["mesh/cell_offsets"][:]
        nodes = f["mesh/cell_nodes"][:]
        region = f["mesh/cell_region"][:]
        new_off, new_nodes, new_region, split = [0], [], [], 0
        for c in range(len(region)):
            cell = nodes[off[c]:off[c + 1]]
            if region[c] in regions and len(cell) == 4:
                p0, p1, p2, p3 = cell
                other = a.alternate and c % 2 == 1
                tris = ((p0, p1, p3), (p1, p2, p3)) if other else ((p0, p1, p2), (p0, p2, p3))
                split += 1
            else:
                tris = (cell,)
            for t in tris:
                new_nodes.extend(t)
                new_off.append(len(new_nodes))
                new_region.append(region[c])
        for key, values in (("cell_offsets", new_off), ("cell_nodes", new_nodes), ("cell_region", new_region)):
            attrs = dict(f["mesh/" + key].attrs)
            del f["mesh/" + key]
            ds = f.create_dataset("mesh/" + key, data=np.asarray(values, dtype=np.int32))
            for k, v in attrs.items():
                ds.attrs[k] = v
        if "xdmf" in f:
            del f["xdmf"]
    shutil.move(tmp, a.output)
    print(f"split {split} quads of regions {sorted(regions)}: {len(new_region)} cells in {a.output}")


if __name__ == "__main__":
    main()
