#!/usr/bin/env python3
"""Write data.bar: a small random ice bar for the fracture examples.

Discs on a triangular lattice of spacing 1 m whose sites are jittered by up
to 0.05 m, NX x NY sites.  Radii are drawn uniform in 0.5 (1 +- 0.1) m
(polydisperse) and then cut to half the distance to the nearest neighbour,
so no two discs overlap (a broken beam must not leave an overlap behind:
the contact force would then kick the pair apart).  The lattice neighbours
(distance < 1.3 m: the discs touch or nearly touch) are joined by one beam.
Built with icedem.scene; the output is deterministic for a given seed.

    python3 make_lattice.py [--nx 40] [--ny 14] [--seed 2026] [-o data.bar]
"""

import argparse

import numpy as np

from icedem import scene as S


def lattice(nx, ny, seed, jitter=0.05, spread=0.1, rcut=1.3):
    rng = np.random.default_rng(seed)
    x = S.jitter_square(S.triangular_sites(nx, ny), jitter, rng)
    r = np.minimum(0.5 * (1.0 + rng.uniform(-spread, spread, len(x))), S.radii_half_nearest(x))
    return x, r, S.join_within(x, rcut)


def write(path, x, r, bonds, margin=6.0):
    """The data file (icedem.scene.write_data, bonds 0-based), checked: every
    disc has a beam, the four sides are bonded like the interior, no bonded
    pair overlaps."""
    lo, hi = x.min(axis=0) - margin, x.max(axis=0) + margin
    h = np.sqrt(3.0) / 2.0
    sides = S.edge_groups(x, {"bed": 0.75 * h, "surface": 0.75 * h, "front": 0.75,
                              "back": 0.75})
    # density is overwritten by set density/disc
    return S.write_data(path, x, r, bonds, (lo[0], hi[0], lo[1], hi[1]), density=917.0,
                        title="ICEDEM fracture example: random polydisperse disc bar "
                              "(make_lattice.py)", extra_bonds=4, extra_special=12,
                        fmt=".12f", box_fmt=".6f", boundary=sides)


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--nx", type=int, default=40)
    p.add_argument("--ny", type=int, default=14)
    p.add_argument("--seed", type=int, default=2026)
    p.add_argument("-o", "--output", default="data.bar")
    a = p.parse_args()
    x, r, bonds = lattice(a.nx, a.ny, a.seed)
    st = write(a.output, x, r, bonds)
    print(f"{a.output}: {len(x)} discs, {len(bonds)} beams, "
          f"{2 * len(bonds) / len(x):.2f} beams per disc (interior {st['z_interior']:.2f}, "
          + ", ".join(f"{k} {v[0]:.2f}" for k, v in st["z_boundary"].items()) + ")")
