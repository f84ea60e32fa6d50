#!/usr/bin/python3
"""Add the entropy measure s = (p / p_inf) (rho_inf / rho)^gamma - 1 to a solution file.

    /usr/bin/python3 scripts/studies/add_entropy_field.py SOLUTION.h5 OUT.h5
    hymesh plot OUT.h5 --field entropy -o entropy.png --window ...

Zero in the free stream of the cases (rho_inf = 1, p_inf = 1 / gamma); inviscid flow makes entropy
only in shocks (a normal shock at M 1.4 gives 0.017), so anything much larger is numerical.
"""
import shutil
import sys

import h5py

GAMMA = 1.4


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, dst = sys.argv[1], sys.argv[2]
    tmp = dst + ".tmp"
    shutil.copy(src, tmp)
    with h5py.File(tmp, "r+") as f:
        for key in ("fields/p", "fields/rho"):
            if key not in f:
                sys.exit(f"add_entropy_field: {src} has no {key} (not a hymesh solution file)")
        p = f["fields/p"][:, 0]
        rho = f["fields/rho"][:, 0]
        s = GAMMA * p / rho**GAMMA - 1.0
        if "fields/entropy" in f:
            del f["fields/entropy"]
        f.create_dataset("fields/entropy", data=s.reshape(-1, 1))
    shutil.move(tmp, dst)
    print(f"entropy in {dst}: min {s.min():.3g}, max {s.max():.3g}")


if __name__ == "__main__":
    main()
