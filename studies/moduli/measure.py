#!/usr/bin/env python
# SPDX-License-Identifier: GPL-2.0-or-later
"""Measure the elastic moduli of random periodic beam lattices with LAMMPS
(in.moduli) and compare with Eq. 8 (doc/model.md section 7).

For one relaxed random packing (diameters 0.5-2 m uniform, periodic box) and
each C and kb/ks: Delaunay + C beams, three strain-controlled tests (xx, yy,
xy) in LAMMPS with damped relaxation, then C11 (mean of C11, C22), C12,
C66 -> Y = (C11^2 - C12^2)/C11, nu = C12/C11, and the isotropy check
C66 vs (C11 - C12)/2.  The linear sparse solve (icedem.elastic.
linear_stiffness) is printed alongside as an independent check.

    python measure.py [--n 2000] [--seed 3] [--np 1] [--C 1.1 1.2 1.4 1.6]
                      [--ratio 0 0.1 0.3] [--json results.json] [--no-pwave]
ks = 1 (the moduli scale with ks at fixed kb/ks), disc density 1.  Discs without
a beam (C = 1.1: one of the 2000, a rattler that carries no stress) are
allowed.  The deck
is the example's, ROOT/examples/moduli/in.moduli; the runs happen in
studies/moduli/output/ (untracked).  Then (unless --no-pwave) the P-wave
pulse of pwave.py.  Writes the study's one results file, results.json:
{"moduli": [one row per C and kb/ks], "pwave": {...}}.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from icedem import elastic as E
from icedem.lattice import random_disc_packing
from icedem.moduli import moduli_from_beams

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
DECK = ROOT / "examples" / "moduli" / "in.moduli"
OUTPUT = HERE / "output"


def load_results(path=HERE / "results.json"):
    """results.json: {"moduli": [rows], "pwave": {...}}."""
    return json.loads(Path(path).read_text())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--np", type=int, default=1, dest="nprocs")
    ap.add_argument("--C", type=float, nargs="+", default=[1.1, 1.2, 1.4, 1.6])
    ap.add_argument("--ratio", type=float, nargs="+", default=[0.0, 0.1, 0.3])
    ap.add_argument("--json", default=str(HERE / "results.json"),
                    help="results file ('' = none)")
    ap.add_argument("--no-pwave", action="store_true", help="skip the P-wave pulse")
    ap.add_argument("--workdir", default=str(OUTPUT / "run"))
    ap.add_argument("--maxchunk", type=int, default=150,
                    help="most convergence checks (200 steps each) per test")
    a = ap.parse_args()

    t0 = time.time()
    packing = random_disc_packing(a.n, seed=a.seed, steps=1000)
    print(f"# packing: {a.n} discs, box {packing[2][1]:.3f} x {packing[2][3]:.3f}, "
          f"{time.time() - t0:.1f} s")
    hdr = (f"{'C':>5} {'kb/ks':>5} {'z':>5} {'rho_b':>6} {'Y_eq8':>7} {'Y':>7} {'Y/Y8':>6} "
           f"{'nu_eq8':>7} {'nu':>7} {'C66/iso':>7} {'Y_lin/Y':>9} {'steps':>6} {'s':>5}")
    print(hdr)
    rows = []
    for C in a.C:
        lat = E.make_periodic_lattice(0, C, packing=packing)
        z = 2 * len(lat.pairs) / len(lat.x)
        for t in a.ratio:
            ks, kb = 1.0, t
            t1 = time.time()
            res = E.measure_moduli(lat, ks, kb, nprocs=a.nprocs, deck=DECK,
                                   workdir=a.workdir, maxchunk=a.maxchunk,
                                   strict=False, allow_isolated=True)
            dt = time.time() - t1
            Y8, nu8, _, _ = moduli_from_beams(ks, kb, lat.rho_b)
            lin = E.isotropic_moduli(E.linear_stiffness(lat.x, lat.pairs, lat.shift, lat.box,
                                                        ks, kb))
            row = dict(C=C, ratio=t, z=z, rho_b=lat.rho_b, Y_eq8=Y8, nu_eq8=nu8, Y=res["Y"],
                       nu=res["nu"], C11=res["C11"], C12=res["C12"], C66=res["C66"],
                       C66_iso=res["C66_iso"], anisotropy=res["anisotropy"],
                       Y_lin=lin["Y"], nu_lin=lin["nu"], steps=res["steps"], converged=res["converged"],
                       seconds=dt)
            rows.append(row)
            print(f"{C:5.2f} {t:5.2f} {z:5.2f} {lat.rho_b:6.3f} {Y8:7.4f} {res['Y']:7.4f} "
                  f"{res['Y'] / Y8:6.3f} {nu8:7.4f} {res['nu']:7.4f} "
                  f"{res['C66'] / res['C66_iso']:7.3f} {lin['Y'] / res['Y']:9.6f} "
                  f"{max(res['steps'].values()):6d} {dt:5.1f}"
                  + ("" if all(res["converged"].values()) else
                     "  (not converged: change/chunk "
                     + ", ".join(f"{k} {v:.1e}" for k, v in res["change"].items()) + ")"),
                  flush=True)
    print(f"# total {time.time() - t0:.0f} s", flush=True)
    out = {"moduli": rows}
    if not a.no_pwave:
        sys.path.insert(0, str(HERE))
        from pwave import measure_pwave
        out["pwave"] = measure_pwave(nprocs=a.nprocs, workdir=OUTPUT / "pwave")
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
