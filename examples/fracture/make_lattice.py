#!/usr/bin/env python3
"""Write data.bar: a small random ice bar for the fracture examples.

Discs on a triangular lattice of spacing 1 m whose sites are jittered by up
to 0.05 m, NX x NY sites.  Radii are drawn uniform in 0.5 (1 +- 0.1) m
(polydisperse) and then cut to half the distance to the nearest neighbour,
so no two discs overlap (a broken beam must not leave an overlap behind:
the contact force would then kick the pair apart).  The lattice neighbours
(distance < 1.3 m: the discs touch or nearly touch) are joined by one beam.
Only numpy is needed; the output is deterministic for a given seed.

    python3 make_lattice.py [--nx 40] [--ny 14] [--seed 2026] [-o data.bar]
"""

import argparse

import numpy as np


def lattice(nx, ny, seed, jitter=0.05, spread=0.1, rcut=1.3):
    rng = np.random.default_rng(seed)
    h = np.sqrt(3.0) / 2.0
    x = np.array([[i + 0.5 * (j % 2), j * h] for j in range(ny) for i in range(nx)], float)
    x += rng.uniform(-jitter, jitter, x.shape)
    r = 0.5 * (1.0 + rng.uniform(-spread, spread, len(x)))
    bonds = []
    for i in range(len(x)):
        d = np.hypot(*(x - x[i]).T)
        d[i] = np.inf
        r[i] = min(r[i], 0.5 * d.min())
        bonds += [(i + 1, j + 1) for j in np.nonzero(d < rcut)[0] if j > i]
    return x, r, bonds


def write(path, x, r, bonds, margin=6.0):
    lo, hi = x.min(axis=0) - margin, x.max(axis=0) + margin
    out = ["ICEDEM fracture example: random polydisperse disc bar (make_lattice.py)", "",
           f"{len(x)} atoms", f"{len(bonds)} bonds", "1 atom types", "1 bond types",
           "4 extra bond per atom", "12 extra special per atom", "",
           f"{lo[0]:.6f} {hi[0]:.6f} xlo xhi", f"{lo[1]:.6f} {hi[1]:.6f} ylo yhi",
           "-0.5 0.5 zlo zhi", "", "Atoms # bpm/sphere", ""]
    # id molecule type diameter density x y z (density is overwritten by set density/disc)
    out += [f"{k + 1} 1 1 {2 * r[k]:.12f} 917.0 {x[k, 0]:.12f} {x[k, 1]:.12f} 0.0"
            for k in range(len(x))]
    out += ["", "Bonds", ""] + [f"{b + 1} 1 {i} {j}" for b, (i, j) in enumerate(bonds)]
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--nx", type=int, default=40)
    p.add_argument("--ny", type=int, default=14)
    p.add_argument("--seed", type=int, default=2026)
    p.add_argument("-o", "--output", default="data.bar")
    a = p.parse_args()
    x, r, bonds = lattice(a.nx, a.ny, a.seed)
    write(a.output, x, r, bonds)
    print(f"{a.output}: {len(x)} discs, {len(bonds)} beams, "
          f"{2 * len(bonds) / len(x):.2f} beams per disc")
