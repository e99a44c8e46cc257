#!/usr/bin/env python
# SPDX-License-Identifier: GPL-2.0-or-later
"""P-wave speed of a random beam lattice from a pulse (in.pwave), against
sqrt((lambda + 2 mu)/rho_A) = sqrt(C11/rho_A) from the MEASURED moduli
(LAMMPS strain tests of the same lattice, examples/moduli/in.moduli through
icedem.elastic.measure_moduli) and from Eq. 8.

A long periodic strip (Lx/Ly = aspect) of a relaxed random packing (diameters
0.5-2 m uniform) joined by Delaunay + C beams.  A Gaussian velocity kick
along x (width w) splits into two longitudinal pulses; the binned mean vx
(minus the drift of the centre of mass) is recorded every nevery steps.  For
distances s from the kick the arrival time of the pulse maximum (parabolic
interpolation between output frames) is fitted by s = c t + b.

    python pwave.py [--n 1500] [--aspect 12] [--C 1.2] [--ratio 0.3] [--np 1]

Runs in studies/moduli/output/pwave (untracked).  measure.py calls
measure_pwave() for the "pwave" entry of results.json.
"""

import argparse
import time
from pathlib import Path

import numpy as np

from icedem import elastic as E
from icedem.elastic import _run_lmp
from icedem.lattice import random_disc_packing
from icedem.moduli import moduli_from_beams

HERE = Path(__file__).resolve().parent
OUTPUT = HERE / "output"
MAX_OVERLAP = 0.05     # largest overlap of a bonded pair accepted, units of r1 + r2


def read_profile(path):
    """fix ave/chunk output -> (steps (T,), coord (B,), vx (T, B))."""
    steps, frames, cur = [], [], None
    for line in Path(path).read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        p = line.split()
        if len(p) == 3:
            steps.append(int(p[0]))
            cur = []
            frames.append(cur)
        else:
            cur.append([float(v) for v in p[1:]])
    arr = np.array(frames)                   # (T, B, [coord, ncount, vx])
    return np.array(steps), arr[0, :, 0], arr[:, :, 2], arr[:, :, 1]


def arrival_times(t, xb, vx, count, x0, distances, dx):
    """Time of the maximum of the count-weighted drift-free vx in the bins
    centred at x0 + s, for each s (parabolic peak interpolation)."""
    drift = (vx * count).sum(axis=1) / count.sum(axis=1)
    v = vx - drift[:, None]
    out = []
    for s in distances:
        xc = x0 + s
        k = int(np.argmin(np.abs(xb + 0.5 * dx - xc)))
        sig = v[:, k]
        m = int(np.argmax(sig))
        if 0 < m < len(sig) - 1:
            y0, y1, y2 = sig[m - 1], sig[m], sig[m + 1]
            den = y0 - 2 * y1 + y2
            frac = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        else:
            frac = 0.0
        out.append((xb[k] + 0.5 * dx - x0, t[m] + frac * (t[1] - t[0])))
    return np.array(out)


def measure_pwave(n=1500, aspect=12.0, C=1.2, ratio=0.3, seed=5, nprocs=1,
                  workdir=OUTPUT / "pwave", log=print):
    """Build the strip, measure its moduli, run the pulse; returns a dict of the
    speeds (and the arrival times), printing the table through log."""
    t0 = time.time()
    ks, kb, rho = 1.0, ratio, 1.0
    lat = E.make_periodic_lattice(0, C, packing=random_disc_packing(
        n, aspect=aspect, seed=seed, steps=1000))
    Lx, Ly = lat.box[1], lat.box[3]
    rhoA = lat.mass_per_area(rho)
    wd = Path(workdir)
    wd.mkdir(parents=True, exist_ok=True)
    # the strip's packing (1000 relaxation steps) keeps two bonded pairs that
    # overlap by up to 3.3 % of r1 + r2 (seed 5); the beams take the relaxed
    # positions as their stress-free reference, so this adds no prestress
    meas = E.measure_moduli(lat, ks, kb, density=rho, workdir=wd / "moduli",
                            max_overlap=MAX_OVERLAP)
    C11x = meas["C"][0, 0]
    Y8, nu8, mu8, lam8 = moduli_from_beams(ks, kb, lat.rho_b)
    c_meas_x = np.sqrt(C11x / rhoA)
    c_meas_iso = np.sqrt(meas["C11"] / rhoA)
    c_eq8 = np.sqrt((lam8 + 2 * mu8) / rhoA)

    dt = E.stable_timestep(lat, ks, kb, rho)
    x0, w, dx, nevery = 0.25 * Lx, 3.0, 2.0, 10
    smax = 0.45 * Lx                       # before the other pulse comes round
    tend = int(1.15 * smax / c_meas_x / dt)
    E.write_lattice_data(wd / "data.strip", lat, rho, triclinic=False, max_overlap=MAX_OVERLAP)
    _run_lmp(HERE / "in.pwave", dict(data="data.strip", ks=ks, kb=kb, rho=rho, dt=repr(dt),
                                     cut=repr(1.6 * lat.longest_beam()), x0=repr(x0), w=w,
                                     v0=1e-4, dx=dx, nevery=nevery, tend=tend), wd, nprocs)
    steps, xb, vx, count = read_profile(wd / "profile.txt")
    t = steps * dt
    dist = np.arange(10.0, smax, 10.0)
    arr = arrival_times(t, xb, vx, count, x0, dist, dx)
    c_fit, b = np.polyfit(arr[:, 1], arr[:, 0], 1)
    # the left-going pulse too (distances -s)
    arrl = arrival_times(t, xb, vx, count, x0, -dist, dx)
    c_left = -np.polyfit(arrl[:, 1], arrl[:, 0], 1)[0]
    log(f"# strip {Lx:.1f} x {Ly:.1f}, {len(lat.x)} discs, {len(lat.pairs)} beams, C = {C}, "
        f"kb/ks = {ratio}, rho_A = {rhoA:.5f}, dt = {dt:.4g}, {tend} steps")
    log("#   s      t_arrival")
    for s, ta in arr:
        log(f"  {s:6.2f}  {ta:9.4f}")
    log(f"measured moduli (LAMMPS strain tests): C11(x) = {C11x:.5f}, mean C11 = "
        f"{meas['C11']:.5f}, C12 = {meas['C12']:.5f}, Y = {meas['Y']:.5f}, nu = {meas['nu']:.4f}")
    log(f"c (pulse, right-going)     = {c_fit:.5f}")
    log(f"c (pulse, left-going)      = {c_left:.5f}")
    log(f"sqrt(C11_x / rho_A)        = {c_meas_x:.5f}   ratio {c_fit / c_meas_x:.4f}")
    log(f"sqrt((lam+2mu)/rho_A) iso  = {c_meas_iso:.5f}   ratio {c_fit / c_meas_iso:.4f}")
    log(f"Eq. 8 sqrt((lam+2mu)/rho_A)= {c_eq8:.5f}   ratio {c_fit / c_eq8:.4f}")
    sec = time.time() - t0
    log(f"# {sec:.0f} s")
    return dict(n=len(lat.x), beams=len(lat.pairs), C=C, ratio=ratio, seed=seed,
                box=[float(Lx), float(Ly)], rho_A=float(rhoA), dt=dt, steps=tend,
                arrival=[[float(s), float(ta)] for s, ta in arr],
                C11_x=float(C11x), C11=float(meas["C11"]), C12=float(meas["C12"]),
                Y=float(meas["Y"]), nu=float(meas["nu"]),
                c_right=float(c_fit), c_left=float(c_left), c_C11x=float(c_meas_x),
                c_iso=float(c_meas_iso), c_eq8=float(c_eq8), seconds=sec)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1500)
    ap.add_argument("--aspect", type=float, default=12.0)
    ap.add_argument("--C", type=float, default=1.2)
    ap.add_argument("--ratio", type=float, default=0.3)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--np", type=int, default=1, dest="nprocs")
    ap.add_argument("--workdir", default=str(OUTPUT / "pwave"))
    a = ap.parse_args()
    measure_pwave(a.n, a.aspect, a.C, a.ratio, a.seed, a.nprocs, a.workdir)


if __name__ == "__main__":
    main()
