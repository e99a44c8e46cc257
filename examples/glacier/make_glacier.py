#!/usr/bin/env python3
"""Build the disc lattice of the glacier scene (in.glacier).

A grounded, marine-terminating glacier front in 2D: a slab of ice of length
L and thickness H resting on a flat bed at y = 0, ending in a vertical cliff
at x = L, with an optional melt notch cut into the cliff at the water line.

Discs: centres on a triangular lattice of spacing a, each moved by a random
offset (uniform, +-jitter*a); radii grown until each disc touches its
closest neighbour surface (no overlaps: a broken beam must not release an
overlap), polydisperse.
Beams: Delaunay edges of the centres with d <= C (r1 + r2) (Eq. 7), from
icedem.lattice.delaunay_beams (scipy/Qhull).  Beam stiffness from Eq. 8
inverted for the target Y and nu with the lattice's measured rho_b
(icedem.moduli.beams_from_moduli); a random lattice is softer than Eq. 8
(doc/moduli.md), so Y here is nominal.

Writes DATA (atom_style bpm/sphere with bonds) and PARAMS (LAMMPS variables
included by in.glacier: ks kb smu bmu, contact and wall coefficients, the
time step from the axial critical step, the lattice geometry).

    make_glacier.py [--length 600] [--thickness 120] [--spacing 2.5] [--water 100]
                    [--notch-depth 40] [--notch-height 15] [--Y 1e9] [--nu 0.3]
                    [--C 1.15] [--seed 2015] [-o glacier.data] [--params glacier.params]
"""

import argparse
import math
import sys

import numpy as np
from scipy.spatial import cKDTree

from icedem.lattice import delaunay_beams
from icedem.moduli import beams_from_moduli

RHO = 917.0


def build(length, thickness, a, jitter, notch_depth, notch_height, water, seed):
    rng = np.random.default_rng(seed)
    h = a * math.sqrt(3.0) / 2.0
    ny = int(thickness / h)
    nx = int(length / a)
    pts = []
    for j in range(ny):
        for i in range(nx):
            pts.append((a * (i + 0.5 * (j % 2) + 0.5), h * (j + 0.5)))
    x = np.array(pts)
    x += rng.uniform(-jitter * a, jitter * a, x.shape)
    # melt notch: remove discs within the notch at the front, centred on the water line
    if notch_depth > 0 and notch_height > 0:
        cut = (x[:, 0] > length - notch_depth) & (np.abs(x[:, 1] - water) < notch_height / 2)
        x = x[~cut]
    # radii: start at half the nearest-neighbour distance, then let each disc
    # (in random order, a few sweeps) grow until it touches its closest
    # neighbour surface: r_i = min_j (d_ij - r_j).  No two discs overlap, and
    # most touch two or more neighbours (a polydisperse, jammed-like packing).
    # the bed (y = 0) and the back wall (x = 0) bound the discs too
    tree = cKDTree(x)
    d, nb = tree.query(x, k=9)
    wall = np.minimum(x[:, 0], x[:, 1])
    r = np.minimum(0.5 * d[:, 1], wall)
    for _ in range(6):
        for i in rng.permutation(len(x)):
            r[i] = max(r[i], min(float(np.min(d[i, 1:] - r[nb[i, 1:]])), wall[i]))
    r *= 0.999999
    if np.any(r < 0.2 * a):
        raise RuntimeError("a disc came out smaller than 0.2 a (jitter too large?)")
    return x, r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--length", type=float, default=600.0)
    ap.add_argument("--thickness", type=float, default=120.0)
    ap.add_argument("--spacing", type=float, default=2.5)
    ap.add_argument("--jitter", type=float, default=0.08)
    ap.add_argument("--water", type=float, default=100.0)
    ap.add_argument("--notch-depth", type=float, default=40.0)
    ap.add_argument("--notch-height", type=float, default=15.0)
    ap.add_argument("--Y", type=float, default=1.0e9)
    ap.add_argument("--nu", type=float, default=0.3)
    ap.add_argument("--C", type=float, default=1.2)
    ap.add_argument("--damping", type=float, default=0.1,
                    help="beam damping as a fraction of the axial/rotational critical value")
    ap.add_argument("--seed", type=int, default=2015)
    ap.add_argument("--sea-extent", type=float, default=300.0,
                    help="open water in front of the cliff (box size)")
    ap.add_argument("-o", "--output", default="glacier.data")
    ap.add_argument("--params", default="glacier.params")
    a = ap.parse_args(argv)

    x, r = build(a.length, a.thickness, a.spacing, a.jitter, a.notch_depth, a.notch_height,
                 a.water, a.seed)
    n = len(x)
    # no two discs overlap (a broken beam must not release an overlap)
    close = cKDTree(x).query_pairs(2.0 * r.max(), output_type="ndarray")
    gap = np.hypot(*(x[close[:, 1]] - x[close[:, 0]]).T) - r[close[:, 0]] - r[close[:, 1]]
    assert gap.min() >= 0.0, gap.min()
    res = delaunay_beams(x, r, a.C)
    beams = res.pairs + 1
    area = a.length * a.thickness
    rho_b = len(beams) / area
    ks, kb = beams_from_moduli(a.Y, a.nu, rho_b)
    l0 = np.hypot(*(x[res.pairs[:, 1]] - x[res.pairs[:, 0]]).T)
    m = RHO * math.pi * r ** 2
    m_eff = np.median(m[res.pairs[:, 0]] * m[res.pairs[:, 1]] /
                      (m[res.pairs[:, 0]] + m[res.pairs[:, 1]]))
    lmed = float(np.median(l0))
    k_ax = ks / lmed ** 2
    smu = a.damping * 2.0 * math.sqrt(m_eff * k_ax)
    inertia = 0.5 * np.median(m) * np.median(r) ** 2
    bmu = a.damping * 2.0 * math.sqrt(inertia * kb) if kb > 0 else 0.0
    # explicit step: omega_max^2 ~ z k_ax / m_min (z ~ 6 beams); keep a factor 5 margin
    z = 2.0 * len(beams) / n
    mmin = float(m.min())
    dt = 0.2 * 2.0 / math.sqrt(2.0 * z * ks / float(l0.min()) ** 2 / mmin)
    rmax = float(r.max())
    zmean = z

    lo_x, hi_x = -5.0, a.length + a.sea_extent
    lo_y, hi_y = -5.0, a.thickness + 60.0
    with open(a.output, "w") as fh:
        fh.write(f"ICEDEM glacier front: L={a.length} H={a.thickness} a={a.spacing} "
                 f"C={a.C} seed={a.seed}\n\n")
        fh.write(f"{n} atoms\n{len(beams)} bonds\n1 atom types\n1 bond types\n"
                 f"8 extra bond per atom\n16 extra special per atom\n\n")
        fh.write(f"{lo_x} {hi_x} xlo xhi\n{lo_y} {hi_y} ylo yhi\n-0.5 0.5 zlo zhi\n\n")
        fh.write("Atoms # bpm/sphere\n\n")
        for k in range(n):
            fh.write(f"{k + 1} 1 1 {2 * r[k]:.10g} 1.0 {x[k, 0]:.10g} {x[k, 1]:.10g} 0.0\n")
        fh.write("\nBonds\n\n")
        for b, (i, j) in enumerate(beams):
            fh.write(f"{b + 1} 1 {i} {j}\n")
    with open(a.params, "w") as fh:
        fh.write(f"# written by make_glacier.py {' '.join(argv or sys.argv[1:])}\n")
        fh.write(f"# {n} discs, {len(beams)} beams, mean coordination {zmean:.3f}, "
                 f"rho_b = {rho_b:.5g} /m^2, r = {r.min():.3g}..{rmax:.3g} m\n")
        fh.write(f"# Eq. 8 for Y = {a.Y:g} Pa, nu = {a.nu}: ks = {ks:.6g} J, kb = {kb:.6g} J\n")
        for name, val in (("ks", ks), ("kb", kb), ("smu", smu), ("bmu", bmu),
                          ("dt", dt), ("rmax", rmax), ("C", a.C), ("glacier_length", a.length),
                          ("glacier_thickness", a.thickness), ("water_level", a.water),
                          ("kcontact", ks), ("gcontact", smu),
                          ("xlo_box", lo_x), ("xhi_box", hi_x)):
            fh.write(f"variable {name} equal {val:.10g}\n")
    print(f"{n} discs, {len(beams)} beams (mean coordination {zmean:.2f}), rho_b = {rho_b:.4g}, "
          f"ks = {ks:.4g}, kb = {kb:.4g}, dt = {dt:.3g} s -> {a.output}, {a.params}")


if __name__ == "__main__":
    main()
