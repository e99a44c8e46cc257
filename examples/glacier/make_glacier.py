#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Build the glacier of in.glacier from a surface and a bed profile, in physical units.

Geometry (icedem.scene): a jittered triangular lattice of spacing a, cut to
the ice between the bed and the surface profile (icedem.scene.cut_glacier;
two-column tables x y read by icedem.scene.read_profile, default surface.txt
and bed.txt), from the back wall at x = 0 to the vertical front at the last x
of the surface table.  A straight bed table becomes the plane bed wall of
in.glacier (fix icedem/wall plane), any other the polyline through its points
(fix icedem/wall polyline; sills, bumps, overdeepenings, retrograde slopes),
the wall's arguments in the params file (variable bedwall).  Next to a bed that
is not horizontal the bed row is put a/2 above it and the lattice next to it
relaxed (icedem.scene.relax_bed_row).  Measured: straight slopes up to 0.15
over the last 120 m, a 10 m sill with flanks of 0.5, and a 900 m bed with
slopes of 0.07-0.2 build; slopes of 0.2-0.31 over the last 120 m do not (the
bed row of a horizontal lattice on them is under-bonded: write_data's
SceneError).  The
discs next to the bed sit a/2 from it and those next to the back wall a/2
from it (no jitter towards a wall), so the walls bound their radii like the
lattice bounds the others; radii grow until each disc touches its closest
neighbour (no overlap); beams by Delaunay + C (Eq. 7).  icedem.scene.write_data
checks that every disc has a beam and the bed, surface, front and back rows
are bonded like the interior.

Material (icedem.material.make_card on the written lattice): real ice, Y and
nu as 2D plane-stress moduli, rho, tensile strength, Glen n and A (from T or
given) and the creep time-acceleration factor; by default with the two measured
corrections of the card (doc/material.md): the measured strength factor (a
body of this lattice breaks at the tensile strength, not at about half of it;
the weakest-link law at the disc count of the front zone, the last 2H of the
glacier, as the cliff of examples/cliff: a longer glacier is not a stronger front)
and glen_factor GLEN_FACTOR_MEASURED (it creeps at the given A, not 1.38 x).  The card's include text (density, ghost cutoff, bond and pair styles with their
coefficients, time step; the creep fix as a comment) goes to the material
file, the card's numbers and the scene's geometry as LAMMPS variables to the
params file; in.glacier includes both.

    make_glacier.py [--surface surface.txt] [--bed bed.txt] [--length L] [--spacing 4.5]
                    [--water 100] [--Y 9e9] [--nu 0.3] [--tensile 0.5e6] [--T 263.15 | --A A]
                    [--acceleration 100] [--strength-factor measured] [--glen-factor 1.384]
                    [-o glacier.data] [--params glacier.params]

A bad table or scene (missing file, non-numeric entry, not two columns,
fewer than two rows, a repeated x, the surface not above the bed, no ice
between the profiles) is one line "make_glacier.py: ..." and exit status 1.
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from icedem import scene as S
from icedem.material import (GLEN_FACTOR_MEASURED, MaterialError, make_card,
                             measured_strength_factor)

HERE = Path(__file__).resolve().parent

read_profile = S.read_profile


class Bed:
    """The bed of in.glacier from its table: a plane if the points lie on a line, else a polyline.

    A straight table keeps the plane's arithmetic (y0 + slope x, the distance
    along the one normal); otherwise the polyline through the points (rays
    beyond the ends), as fix icedem/wall polyline sees it.
    """

    def __init__(self, pts, front):
        self.pts = np.asarray(pts, float)
        self.slope, self.y0 = np.polyfit(self.pts[:, 0], self.pts[:, 1], 1)
        res = self.pts[:, 1] - (self.y0 + self.slope * self.pts[:, 0])
        self.straight = bool(np.max(np.abs(res)) <= 1e-6 * max(1.0, front))
        self.nrm = math.hypot(1.0, self.slope)

    def __call__(self, u):
        if self.straight:
            return self.y0 + self.slope * u
        return S.polyline_profile(self.pts)(u)

    def distance(self, p):
        """Signed distance of centres p (N, 2) from the bed (> 0 above) and the unit
        direction from the bed to them."""
        if self.straight:
            d = (p[:, 1] - (self.y0 + self.slope * p[:, 0])) / self.nrm
            return d, np.tile([-self.slope / self.nrm, 1.0 / self.nrm], (len(p), 1))
        return S.polyline_distance(p, self.pts)

    def lowest(self, x0, x1):
        """The lowest bed y over [x0, x1]."""
        if self.straight:
            return min(self.y0 + self.slope * x0, self.y0 + self.slope * x1)
        u = self.pts[:, 0]
        u = np.r_[x0, x1, u[(u > x0) & (u < x1)]]
        return float(np.min(self(u)))

    def wall(self):
        """The arguments of fix icedem/wall for this bed (the plane: the numbers the
        deck got before, from bed_y0 and bed_slope through the params file)."""
        if self.straight:
            y0, nx = float(f"{self.y0:.10g}"), -float(f"{self.slope:.10g}")
            return f"plane 0.0 {y0:.15g} {nx:.15g} 1.0"
        return f"polyline {len(self.pts)} " + " ".join(f"{v:.10g}" for v in self.pts.ravel())


def build(surface, bed, a, jitter, seed, length=None, flat_walls=True):
    """Centres, radii, the bed (a ``Bed``), the front x and the profiles.

    surface, bed: (K, 2) tables.  The front is the last x of the surface;
    length (optional) keeps only the last `length` m before the front (the
    profiles are shifted so that the back wall is at x = 0).  flat_walls=False
    leaves the discs next to the bed and the back wall jittered, their radii
    clipped by the walls (the first generator's defect: write_data refuses
    the under-bonded bed row).
    """
    front = float(surface[-1, 0])
    back = float(surface[0, 0]) if length is None else front - float(length)
    surface = surface - [back, 0.0]
    bed = bed - [back, 0.0]
    front -= back
    if not front > 0.0:
        raise S.SceneError(f"the glacier has no length (front at {front:g} m from the back)")
    bw = Bed(bed, front)
    S.check_profiles(surface, bw, 0.0, front, at=bw.pts[:, 0])
    bed_d = lambda p: bw.distance(p)[0]     # noqa: E731
    rng = np.random.default_rng(seed)
    ylo = bw.lowest(0.0, front)
    ytop = float(np.max(surface[:, 1]))
    h = a * S.SQRT3_2
    nx, ny = int(front / a) + 2, int((ytop - ylo) / h) + 2
    # row 0 at a/2 above ylo (the first generator: at h/2, closer to the bed than a/2)
    x = S.triangular_sites(nx, ny, a, shift=(0.5, 0.5 * a / h if flat_walls else 0.5))
    x[:, 1] += ylo
    x0 = x
    x = S.jitter_square(x, jitter * a, rng)
    d = bed_d(x)
    if not flat_walls or (bw.straight and bw.slope == 0.0):
        x = x[(d > 0.25 * a) & (x[:, 0] >= 0.25 * a)]
        # the bed row a/2 above the bed, the back column a/2 from the back wall
        d = bed_d(x)
        if flat_walls:
            low = d < 0.75 * a
            x[low] += np.outer(0.5 * a - d[low], [-bw.slope / bw.nrm, 1.0 / bw.nrm])
            x[x[:, 0] < 0.75 * a, 0] = 0.5 * a
        x = x[S.cut_glacier(x, surface, bw, front=front)]
    else:
        # a sloping or kinked bed: horizontal rows end where they cross it and
        # leave a ragged, under-bonded bed row (measured on a straight 0.03
        # slope: coordination ratio 0.53): the bed row a/2 above the bed (along
        # the normal of the nearest segment, or from the nearest vertex over a
        # bump) and the lattice next to it relaxed (icedem.scene.relax_bed_row);
        # the surface and the front cut the unjittered sites (a row that lies
        # within the jitter of the surface is kept whole or not at all)
        keep = (d > 0.25 * a) & (x[:, 0] >= 0.25 * a)
        keep &= S.cut_glacier(x0, surface, -np.inf, front=front)
        x = x[keep]
        back = x[:, 0] < 0.75 * a
        x[back, 0] = 0.5 * a
        x = S.relax_bed_row(x, bw.pts if not bw.straight else
                            [[0.0, bw.y0], [front, bw.y0 + bw.slope * front]], a, fixed=back)
    if len(x) == 0:
        raise S.SceneError("no disc fits between the bed and the surface (ice thinner than "
                           f"the lattice spacing {a:g} m?)")
    r = S.radii_grow(x, rng, wall=np.minimum(x[:, 0], bed_d(x)))
    if np.any(r < 0.2 * a):
        raise S.SceneError("a disc came out smaller than 0.2 a (jitter too large, or a bed "
                           "kink sharper than the lattice?)")
    return x, r, bw, front, surface, bed


def boundary_groups(x, a, surface, bed_line, front):
    """Bed and surface rows (3/4 of a row spacing), front and back columns (5/4 a: a
    vertical edge of a triangular lattice is a zig-zag of discs with 3 and 5 beams)."""
    h = a * S.SQRT3_2
    g = S.profile_groups(x, 0.75 * h, surface=surface, bed=bed_line)
    g["front"] = x[:, 0] > front - 1.25 * a
    g["back"] = x[:, 0] < 1.25 * a       # the zig-zag columns: both of their discs
    return g


def main(argv=None):
    try:
        return _main(argv)
    except (S.SceneError, MaterialError) as e:
        print(f"make_glacier.py: {e}", file=sys.stderr)
        sys.exit(1)


def _main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--surface", default=str(HERE / "surface.txt"), help="table x y of the surface")
    ap.add_argument("--bed", default=str(HERE / "bed.txt"), help="table x y of the bed (a line: a plane bed wall; "
                    "any other profile: a polyline)")
    ap.add_argument("--length", type=float, default=None,
                    help="keep only the last LENGTH m before the front (smaller scenes)")
    ap.add_argument("--spacing", type=float, default=5.0, help="lattice spacing a (m)")
    ap.add_argument("--jitter", type=float, default=0.08)
    ap.add_argument("--C", type=float, default=1.2)
    ap.add_argument("--water", type=float, default=100.0, help="water level above y = 0 (m)")
    ap.add_argument("--Y", type=float, default=9.0e9, help="2D (plane-stress) Young's modulus (Pa)")
    ap.add_argument("--nu", type=float, default=0.3)
    ap.add_argument("--rho", type=float, default=917.0)
    ap.add_argument("--tensile", type=float, default=0.5e6,
                    help="tensile strength (Pa); 0.5 MPa: between glacier-scale values from "
                         "crevasse fields (Vaughan 1993: 90-320 kPa) and lab samples "
                         "(0.7-3 MPa); README.md says why not lower")
    ap.add_argument("--n", type=float, default=3.0, help="Glen exponent")
    ap.add_argument("--T", type=float, default=263.15, help="ice temperature (K) for Glen's A")
    ap.add_argument("--A", type=float, default=None, help="Glen's A (Pa^-n s^-1), instead of T")
    ap.add_argument("--acceleration", type=float, default=100.0,
                    help="creep time-acceleration factor (multiplies the viscous rates)")
    ap.add_argument("--strength-factor", default="measured",
                    help="'measured' (the weakest-link law of this lattice at the disc count of the last 2H, doc/material.md: the "
                         "ice breaks at --tensile) or a number (1: the mean-field threshold, "
                         "which a bar of this lattice reaches only about halfway)")
    ap.add_argument("--glen-factor", type=float, default=GLEN_FACTOR_MEASURED,
                    help="the lattice's measured creep rate / the card's A (1: uncorrected, "
                         "the lattice creeps 1.384 x faster than asked)")
    ap.add_argument("--damping", type=float, default=0.1)
    ap.add_argument("--safety", type=float, default=0.5, help="time step / critical step")
    ap.add_argument("--seed", type=int, default=2015)
    ap.add_argument("--sea-extent", type=float, default=300.0,
                    help="open water in front of the cliff (box size, m)")
    ap.add_argument("-o", "--output", default="glacier.data")
    ap.add_argument("--params", default="glacier.params", help="the scene's and the card's numbers")
    ap.add_argument("--material", default="glacier.material", help="the card's include file")
    a = ap.parse_args(argv)

    surf0, bed0 = read_profile(a.surface), read_profile(a.bed)
    x, r, bw, front, surface, bed = build(surf0, bed0, a.spacing, a.jitter, a.seed, a.length)
    pairs = S.join_beams(x, r, a.C)
    lo_x, hi_x = -0.5 * a.spacing, front + a.sea_extent
    if bw.straight:
        lo_y = min(bw.y0, bw.y0 + bw.slope * hi_x) - 5.0
    else:
        lo_y = bw.lowest(lo_x, hi_x) - 5.0
    hi_y = float(surface[:, 1].max()) + 60.0
    stats = S.write_data(a.output, x, r, pairs, (lo_x, hi_x, lo_y, hi_y),
                         title=f"ICEDEM glacier: front {front:g} m, a={a.spacing} C={a.C} "
                               f"seed={a.seed}",
                         extra_bonds=8, extra_special=16, fmt=".10g",
                         boundary=boundary_groups(x, a.spacing, surface, bw, front))
    T = None if a.A is not None else a.T
    thick = np.interp(front, surface[:, 0], surface[:, 1]) - bw(front)
    # the weakest-link law at the disc count of the front zone, the last 2H of
    # the glacier (the sample of the cliff benchmark, examples/cliff): the
    # front fails there, and a longer glacier must not make its front stronger
    n_front = int(np.count_nonzero(x[:, 0] > front - 2.0 * thick))
    sfac = (measured_strength_factor(n_front) if a.strength_factor == "measured"
            else float(a.strength_factor))
    card = make_card(a.output, Y=a.Y, nu=a.nu, rho=a.rho, tensile_strength=a.tensile, n=a.n,
                     A=a.A, T=T, damping=a.damping, acceleration=a.acceleration,
                     safety=a.safety, stiffness="eq8", strength_factor=sfac,
                     glen_factor=a.glen_factor)
    args = " ".join(argv if argv is not None else sys.argv[1:])
    with open(a.material, "w") as fh:
        fh.write(f"# written by make_glacier.py {args}\n")
        fh.write(card.include_text(creep=False))
    with open(a.params, "w") as fh:
        fh.write(f"# written by make_glacier.py {args}\n")
        fh.write("# the card's numbers (see the material file) and the scene, for in.glacier\n")
        for name, val in (("ks", card.ks), ("kb", card.kb), ("smu", card.s_mu),
                          ("bmu", card.b_mu), ("sigc", card.break_threshold),
                          ("gamma_n", card.gamma_n), ("dt", card.dt), ("dt_crit", card.dt_crit),
                          ("creep_every", card.check_every), ("nu0", card.nu0),
                          ("Ecreep", card.E_creep), ("Cnew", card.C_new),
                          ("renew", card.create_rate), ("maxbeams", card.maxbeams),
                          ("A_eff", card.A_effective), ("accel", a.acceleration),
                          ("tensile", a.tensile), ("strength_factor", card.strength_factor),
                          ("glen_factor", card.glen_factor),
                          ("rmax", float(r.max())), ("water_level", a.water),
                          ("front0", front), ("front_thickness", thick),
                          *((("bed_y0", bw.y0), ("bed_slope", bw.slope)) if bw.straight else ()),
                          ("xlo_box", lo_x), ("xhi_box", hi_x)):
            fh.write(f"variable {name} equal {val:.10g}\n")
        fh.write("# the bed wall (fix icedem/wall): the plane of a straight bed table, else the "
                 "polyline through its points\n")
        fh.write(f'variable bedwall string "{bw.wall()}"\n')
    rows = ", ".join(f"{k} {v[0]:.2f} ({v[1]})" for k, v in stats["z_boundary"].items())
    print(f"{len(x)} discs, {len(pairs)} beams, front at x = {front:g} m, {thick:.1f} m thick, "
          f"water {a.water:g} m -> {a.output}, {a.material}, {a.params}")
    print(f"card: ks = {card.ks:.4g} J, kb = {card.kb:.4g} J, break stress {card.break_threshold:.4g}"
          f" (strength factor {card.strength_factor:.3f}, glen factor {card.glen_factor:g}),"
          f" dt = {card.dt:.3g} s (crit {card.dt_crit:.3g}), creep nu0 = {card.nu0:.3g} /s, "
          f"every {card.check_every}, A_eff = {card.A_effective:.3g}")
    print(f"beams per disc: interior {stats['z_interior']:.2f}, {rows}")


if __name__ == "__main__":
    main()
