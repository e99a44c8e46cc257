"""Small test lattices: a triangular packing of slightly polydisperse discs
with position noise, beams between neighbours with d <= C (r1 + r2)."""

import numpy as np

from icedem_testlib import write_data


def tri_lattice(nx, ny, a=1.0, rnoise=0.04, xnoise=0.02, C=1.2, periodic=False, seed=1):
    """Return (x, radius, bonds, box).

    nx x ny discs on a triangular lattice of spacing a, radii a/2 (1 + U(-rnoise, rnoise)),
    positions jittered by U(-xnoise, xnoise) a.  With periodic=True the box fits the lattice
    exactly (ny must be even) and beams use the minimum image; otherwise the box has a margin
    of a few spacings.  bonds: 1-based (i, j) with i < j.
    """
    rng = np.random.default_rng(seed)
    h = a * np.sqrt(3.0) / 2.0
    x = np.array([[(i + 0.5 * (j % 2)) * a, j * h] for j in range(ny) for i in range(nx)], float)
    x += rng.uniform(-xnoise, xnoise, x.shape) * a
    radius = 0.5 * a * (1.0 + rng.uniform(-rnoise, rnoise, len(x)))
    if periodic:
        assert ny % 2 == 0, "periodic triangular lattice needs an even number of rows"
        L = np.array([nx * a, ny * h])
        lo = -0.25 * np.array([a, h])
        box = (lo[0], lo[0] + L[0], lo[1], lo[1] + L[1])
    else:
        m = 3.0 * a
        box = (x[:, 0].min() - m, x[:, 0].max() + m, x[:, 1].min() - m, x[:, 1].max() + m)
    bonds = []
    for i in range(len(x)):
        d = x[i + 1:] - x[i]
        if periodic:
            d -= np.round(d / L) * L
        dist = np.hypot(d[:, 0], d[:, 1])
        ok = np.nonzero(dist <= C * (radius[i] + radius[i + 1:]))[0]
        bonds += [(i + 1, i + 2 + k) for k in ok]
    return x, radius, bonds, box


def write_lattice(path, nx, ny, periodic=False, seed=1, vscale=0.0, wscale=0.0, drift=(0.0, 0.0),
                  **kw):
    """Write a lattice data file with random velocities U(-vscale, vscale) + drift and spins
    U(-wscale, wscale).  Returns (x, radius, bonds, box)."""
    x, radius, bonds, box = tri_lattice(nx, ny, periodic=periodic, seed=seed, **kw)
    rng = np.random.default_rng(seed + 1000)
    vel = np.zeros((len(x), 3))
    vel[:, :2] = rng.uniform(-vscale, vscale, (len(x), 2)) + np.asarray(drift, float)
    vel[:, 2] = rng.uniform(-wscale, wscale, len(x))
    write_data(path, x, radius, bonds=bonds, box=box, vel=vel)
    return x, radius, bonds, box
