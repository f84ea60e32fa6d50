#!/usr/bin/python3
"""Prandtl-Meyer expansion at the step's corner (gamma = 1.4, M1 = 2 by default): for each turning
angle theta, the Mach number M2 with nu(M2) = nu(M1) + theta, the isentropic ratios p2/p1 and
rho2/rho1, T2/T1, and the directions of the fan's characteristics measured counter-clockwise
from the incoming flow (+x): the leading one at mu1 = asin(1/M1), the trailing one at mu2 - theta
(the turned flow points at -theta).

Usage: /usr/bin/python3 prandtl_meyer.py [M1] [THETA_DEG ...]
       (default: M1 = 2, theta = 5 10 15 20 25 30 45 60 90)
Import: from prandtl_meyer import nu, mach_from_nu, expansion
"""
import math
import sys

G = 1.4


def nu(m):
    """Prandtl-Meyer function in degrees."""
    a = math.sqrt((G + 1) / (G - 1))
    return math.degrees(a * math.atan(math.sqrt((m * m - 1) / (a * a))) - math.atan(math.sqrt(m * m - 1)))


def nu_max():
    return math.degrees((math.sqrt((G + 1) / (G - 1)) - 1) * math.pi / 2)


def mach_from_nu(v):
    lo, hi = 1.0, 1.0e6
    for _ in range(300):
        mid = math.sqrt(lo * hi)
        if nu(mid) < v:
            lo = mid
        else:
            hi = mid
    return math.sqrt(lo * hi)


def expansion(m1, theta_deg):
    """(M2, p2/p1, rho2/rho1, T2/T1) after turning the flow by theta_deg through the fan."""
    v2 = nu(m1) + theta_deg
    if v2 >= nu_max():
        return math.inf, 0.0, 0.0, 0.0
    m2 = mach_from_nu(v2)
    t = (1 + 0.5 * (G - 1) * m1 * m1) / (1 + 0.5 * (G - 1) * m2 * m2)
    return m2, t ** (G / (G - 1)), t ** (1 / (G - 1)), t


def main(argv):
    m1 = float(argv[1]) if len(argv) > 1 else 2.0
    thetas = [float(a) for a in argv[2:]] or [5, 10, 15, 20, 25, 30, 45, 60, 90]
    mu1 = math.degrees(math.asin(1 / m1))
    print(f"M1 = {m1:g}: nu(M1) = {nu(m1):.4f} deg, mu1 = {mu1:.4f} deg, nu_max = {nu_max():.4f} deg "
          f"(largest turn {nu_max() - nu(m1):.4f} deg)")
    print("| turning deg | M2 | p2/p1 | rho2/rho1 | T2/T1 | mu2 deg | trailing wave deg from +x |")
    print("|---|---|---|---|---|---|---|")
    for th in thetas:
        m2, p, r, t = expansion(m1, th)
        mu2 = math.degrees(math.asin(1 / m2)) if math.isfinite(m2) else 0.0
        print(f"| {th:g} | {m2:.4f} | {p:.5g} | {r:.5g} | {t:.5g} | {mu2:.4f} | {mu2 - th:.4f} |")


if __name__ == "__main__":
    main(sys.argv)
