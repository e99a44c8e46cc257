"""Coordination and beam density of a settled packing for several C.

Usage: python ctable.py [lattice.data]

Reads the discs of a LAMMPS data file (atom_style bpm/sphere: id mol type diameter
density x y z), takes the Delaunay triangulation of the centres (scipy/Qhull; the
same beam set as icedem/create_beams, see tests/python/test_lattice.py) and, for each
C, the beams with d <= C (r1 + r2).  Printed per C: number of beams N_b, mean
coordination z = 2 N_b / N, rho_b = N_b / A with A the area of the convex hull of
the disc centres, and c_C = rho_b <r>^2 (<r> = mean radius), a Markdown table.
"""

import sys

import numpy as np
from scipy.spatial import ConvexHull, Delaunay


def read_discs(path):
    lines = open(path).read().splitlines()
    k = next(i for i, s in enumerate(lines) if s.startswith("Atoms"))
    rows = []
    for s in lines[k + 2:]:
        if not s.strip():
            break
        w = s.split()
        rows.append((int(w[0]), float(w[3]) / 2.0, float(w[5]), float(w[6])))
    a = np.array(sorted(rows))
    return a[:, 2:4], a[:, 1]


def main(path="lattice.data"):
    x, r = read_discs(path)
    tri = Delaunay(x)
    e = np.concatenate([tri.simplices[:, [0, 1]], tri.simplices[:, [1, 2]],
                        tri.simplices[:, [2, 0]]])
    e = np.unique(np.sort(e, axis=1), axis=0)
    d = np.hypot(*(x[e[:, 0]] - x[e[:, 1]]).T)
    s = r[e[:, 0]] + r[e[:, 1]]
    area = ConvexHull(x).volume
    rm = r.mean()
    print(f"{len(x)} discs, <r> = {rm:.4f} m, hull area {area:.1f} m^2, "
          f"{len(e)} Delaunay edges\n")
    print("| C | beams | mean coordination | rho_b (1/m^2) | c_C = rho_b <r>^2 |")
    print("|---|---|---|---|---|")
    for C in (1.0, 1.05, 1.1, 1.2, 1.3, 1.5, 2.0):
        nb = int(np.count_nonzero(d <= C * s))
        rho = nb / area
        print(f"| {C} | {nb} | {2.0 * nb / len(x):.3f} | {rho:.4f} | {rho * rm * rm:.4f} |")


if __name__ == "__main__":
    main(*sys.argv[1:])
