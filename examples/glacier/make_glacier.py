#!/usr/bin/env python3
"""Build the disc lattice of the glacier scene (in.glacier).

A grounded, marine-terminating glacier front in 2D: a slab of ice of length
L and thickness H resting on a flat bed at y = 0, ending in a vertical cliff
at x = L, with an optional melt notch cut into the cliff at the water line.

Built with the scene layer (icedem.scene).  Discs: centres on a triangular
lattice of spacing a, each moved by a random offset (uniform, +-jitter*a),
except towards the bed and the back wall: the bed row sits flat at y = a/2
and the first disc of every even row at x = a/2 (see build()); radii grown
until each disc touches its closest neighbour surface or a wall (no
overlaps: a broken beam must not release an overlap), polydisperse.
Beams: Delaunay edges of the centres with d <= C (r1 + r2) (Eq. 7,
icedem.scene.join_beams, scipy/Qhull), over the final cut.  The data file
is written by icedem.scene.write_data, which checks that every disc has a
beam and the bed, surface, cliff and back rows are bonded like the interior
(the script prints their beams per disc).  Beam stiffness from Eq. 8
inverted for the target Y and nu with the lattice's measured rho_b
(icedem.moduli.beams_from_moduli); a random lattice is softer than Eq. 8
(doc/moduli.md), so Y here is nominal.

Writes DATA (atom_style bpm/sphere with bonds) and PARAMS (LAMMPS variables
included by in.glacier: ks kb smu bmu, contact and wall coefficients, the
time step from the axial critical step, the lattice geometry).

    make_glacier.py [--length 600] [--thickness 120] [--spacing 2.5] [--water 100]
                    [--notch-depth 40] [--notch-height 15] [--Y 1e9] [--nu 0.3]
                    [--C 1.2] [--seed 2015] [--old-walls] [-o glacier.data]
                    [--params glacier.params]
"""

import argparse
import math
import sys

import numpy as np
from scipy.spatial import cKDTree

from icedem import scene as S
from icedem.moduli import beams_from_moduli

RHO = 917.0


def build(length, thickness, a, jitter, notch_depth, notch_height, water, seed,
          flat_walls=True):
    """Disc centres and radii of the glacier (the scene layer, icedem.scene).

    Sites of a triangular lattice (spacing a, rows at h (j + 1/2)), each moved
    uniformly in the square +-jitter a; the melt notch is cut before the
    radii and the beams are made, so its faces are bonded like the interior.
    Radii grow until each disc touches its closest neighbour surface, and
    the bed (y = 0) and the back wall (x = 0) bound them too.

    flat_walls (the default since the scene layer): the discs next to a
    wall sit a/2 from it without jitter towards it (the bed row at y = a/2,
    its x jitter kept; the first disc of every even row at x = a/2, its y
    jitter kept), so the wall bounds their radii at a/2 like the lattice
    bounds the others.  With the first version's rows (flat_walls=False)
    the bed clipped the bed row's radii to 0.88-1.28 m against 1.16 m
    inside, and the C rule left the bed row with 2.57 beams per disc (13 of
    13 086 discs with none, 42 with one); the back wall did the same to a
    few discs (one without a beam in a 100 m long glacier).
    """
    rng = np.random.default_rng(seed)
    nx, ny = int(length / a), int(thickness / (a * math.sqrt(3.0) / 2.0))
    x = S.jitter_square(S.triangular_sites(nx, ny, a, shift=(0.5, 0.5)), jitter * a, rng)
    if flat_walls:
        x[:nx, 1] = 0.5 * a                 # bed row, on the bed
        x[np.arange(0, ny, 2) * nx, 0] = 0.5 * a   # first disc of the even rows, on the back wall
    x = x[S.cut_notch(x, length, notch_depth, water, notch_height)]
    # no two discs overlap (a broken beam must not release an overlap)
    r = S.radii_grow(x, rng, wall=np.minimum(x[:, 0], x[:, 1]))
    if np.any(r < 0.2 * a):
        raise RuntimeError("a disc came out smaller than 0.2 a (jitter too large?)")
    return x, r


def boundary_groups(x, a):
    """Bed, surface, front and back rows of the scene: the discs within 3/4
    of a row spacing h (bed, surface) or of the spacing a (cliff, back wall)
    of each side."""
    h = a * math.sqrt(3.0) / 2.0
    w = {"bed": 0.75 * h, "surface": 0.75 * h, "front": 0.75 * a, "back": 0.75 * a}
    return S.edge_groups(x, w, ("bed", "surface", "front", "back"))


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
    ap.add_argument("--old-walls", action="store_true",
                    help="the first version's jittered bed row and back column "
                         "(under-bonded: write_data refuses it)")
    ap.add_argument("-o", "--output", default="glacier.data")
    ap.add_argument("--params", default="glacier.params")
    a = ap.parse_args(argv)

    x, r = build(a.length, a.thickness, a.spacing, a.jitter, a.notch_depth, a.notch_height,
                 a.water, a.seed, flat_walls=not a.old_walls)
    n = len(x)
    # no two discs overlap (a broken beam must not release an overlap)
    close = cKDTree(x).query_pairs(2.0 * r.max(), output_type="ndarray")
    gap = np.hypot(*(x[close[:, 1]] - x[close[:, 0]]).T) - r[close[:, 0]] - r[close[:, 1]]
    assert gap.min() >= 0.0, gap.min()
    pairs = S.join_beams(x, r, a.C)
    area = a.length * a.thickness
    rho_b = len(pairs) / area
    ks, kb = beams_from_moduli(a.Y, a.nu, rho_b)
    l0 = np.hypot(*(x[pairs[:, 1]] - x[pairs[:, 0]]).T)
    m = RHO * math.pi * r ** 2
    m_eff = np.median(m[pairs[:, 0]] * m[pairs[:, 1]] /
                      (m[pairs[:, 0]] + m[pairs[:, 1]]))
    lmed = float(np.median(l0))
    k_ax = ks / lmed ** 2
    smu = a.damping * 2.0 * math.sqrt(m_eff * k_ax)
    inertia = 0.5 * np.median(m) * np.median(r) ** 2
    bmu = a.damping * 2.0 * math.sqrt(inertia * kb) if kb > 0 else 0.0
    # explicit step: omega_max^2 ~ z k_ax / m_min (z ~ 6 beams); keep a factor 5 margin
    z = 2.0 * len(pairs) / n
    mmin = float(m.min())
    dt = 0.2 * 2.0 / math.sqrt(2.0 * z * ks / float(l0.min()) ** 2 / mmin)
    rmax = float(r.max())
    zmean = z

    lo_x, hi_x = -5.0, a.length + a.sea_extent
    lo_y, hi_y = -5.0, a.thickness + 60.0
    stats = S.write_data(a.output, x, r, pairs, (lo_x, hi_x, lo_y, hi_y),
                         title=f"ICEDEM glacier front: L={a.length} H={a.thickness} "
                               f"a={a.spacing} C={a.C} seed={a.seed}",
                         extra_bonds=8, extra_special=16, fmt=".10g",
                         boundary=boundary_groups(x, a.spacing))
    with open(a.params, "w") as fh:
        fh.write(f"# written by make_glacier.py {' '.join(argv or sys.argv[1:])}\n")
        fh.write(f"# {n} discs, {len(pairs)} beams, mean coordination {zmean:.3f}, "
                 f"rho_b = {rho_b:.5g} /m^2, r = {r.min():.3g}..{rmax:.3g} m\n")
        fh.write(f"# Eq. 8 for Y = {a.Y:g} Pa, nu = {a.nu}: ks = {ks:.6g} J, kb = {kb:.6g} J\n")
        for name, val in (("ks", ks), ("kb", kb), ("smu", smu), ("bmu", bmu),
                          ("dt", dt), ("rmax", rmax), ("C", a.C), ("glacier_length", a.length),
                          ("glacier_thickness", a.thickness), ("water_level", a.water),
                          ("kcontact", ks), ("gcontact", smu),
                          ("xlo_box", lo_x), ("xhi_box", hi_x)):
            fh.write(f"variable {name} equal {val:.10g}\n")
    rows = ", ".join(f"{k} {v[0]:.2f} ({v[1]} discs)" for k, v in stats["z_boundary"].items())
    print(f"{n} discs, {len(pairs)} beams (mean coordination {zmean:.2f}), rho_b = {rho_b:.4g}, "
          f"ks = {ks:.4g}, kb = {kb:.4g}, dt = {dt:.3g} s -> {a.output}, {a.params}")
    print(f"beams per disc: interior {stats['z_interior']:.2f}, {rows}; "
          f"{int(np.sum(stats['z'] == 0))} discs without a beam, "
          f"{int(np.sum(stats['z'] == 1))} with one")


if __name__ == "__main__":
    main()
