#!/usr/bin/env python3
"""Write the 2D disc lattice used by both benchmark decks (in.icedem, in.bpm).

A periodic triangular lattice of discs (spacing 1) with small random noise on
the radii and positions, every nearest-neighbour pair joined by a beam (3 beams
per disc), atom_style bpm/sphere, plus small random velocities and spins so
that the beams are exercised (stretch, shear and bending) without anything
breaking.

    make_lattice.py [--nx 200] [--ny 200] [--seed 1] [-o data.lattice]

nx*ny discs, 3*nx*ny beams (ny must be even for periodicity).  Every beam
satisfies d <= 1.2 (r1 + r2), which the script checks.
"""

import argparse
import sys

import numpy as np

from icedem import scene as S


def build(nx, ny, seed=1, rnoise=0.02, xnoise=0.02, vel=1e-3):
    if ny % 2:
        raise ValueError("ny must be even for a periodic triangular lattice")
    rng = np.random.default_rng(seed)
    h = np.sqrt(3.0) / 2.0
    lx, ly = float(nx), ny * h
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    i, j = i.ravel(), j.ravel()              # atom k = i*ny + j  (0-based)
    x = np.stack([i + 0.5 * (j % 2) + 0.25, j * h + 0.5 * h], axis=1)
    x += rng.uniform(-xnoise, xnoise, x.shape)
    radius = 0.5 * (1.0 + rng.uniform(-rnoise, rnoise, len(x)))

    def idx(ii, jj):
        return (ii % nx) * ny + (jj % ny)

    # forward neighbours: right, upper-right and upper-left (row parity shifts them)
    odd = j % 2
    nbrs = [idx(i + 1, j), idx(i + odd, j + 1), idx(i + odd - 1, j + 1)]
    a = np.concatenate([np.arange(len(x))] * 3)
    b = np.concatenate(nbrs)
    d = x[b] - x[a]
    d[:, 0] -= lx * np.round(d[:, 0] / lx)
    d[:, 1] -= ly * np.round(d[:, 1] / ly)
    dist = np.hypot(d[:, 0], d[:, 1])
    ok = dist <= 1.2 * (radius[a] + radius[b])
    if not ok.all():
        raise RuntimeError(f"{(~ok).sum()} beams longer than 1.2 (r1+r2)")
    v = rng.uniform(-vel, vel, (len(x), 3))    # vx, vy, omega_z
    return dict(x=x, radius=radius, bonds=np.stack([a, b], 1) + 1, box=(0.0, lx, 0.0, ly),
                v=v, dmin=dist.min(), dmax=dist.max())


def write(path, L):
    """The data file (icedem.scene.write_data), with velocities.  Every disc
    has its 6 beams; the radius noise lets a bonded pair overlap by up to
    about 4 % of r1 + r2 (a benchmark lattice: nothing breaks), so the
    writer's overlap limit is 10 % here (minimum image, periodic box)."""
    return S.write_data(path, L["x"], L["radius"], np.asarray(L["bonds"]) - 1, L["box"],
                        vel=L["v"], title="ICEDEM benchmark lattice (bench/make_lattice.py)",
                        extra_bonds=3, extra_special=12, fmt=".17g", box_fmt=".17g",
                        max_overlap=0.1, periodic=(True, True))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--nx", type=int, default=200)
    p.add_argument("--ny", type=int, default=200)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("-o", "--output", default="data.lattice")
    a = p.parse_args(argv)
    L = build(a.nx, a.ny, a.seed)
    write(a.output, L)
    print(f"{a.output}: {len(L['x'])} discs, {len(L['bonds'])} beams, "
          f"beam length {L['dmin']:.4f}..{L['dmax']:.4f}", file=sys.stderr)


if __name__ == "__main__":
    main()
