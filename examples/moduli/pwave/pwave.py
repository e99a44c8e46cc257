#!/usr/bin/env python
"""P-wave speed of a random beam lattice from a pulse (in.pwave), against
sqrt((lambda + 2 mu)/rho_A) = sqrt(C11/rho_A) from the MEASURED moduli
(LAMMPS strain test of the same lattice, ../in.moduli) and from Eq. 8.

A long periodic strip (Lx/Ly = aspect) of a relaxed random packing (diameters
0.5-2 m uniform) joined by Delaunay + C beams.  A Gaussian velocity kick
along x (width w) splits into two longitudinal pulses; the binned mean vx
(minus the drift of the centre of mass) is recorded every nevery steps.  For
distances s from the kick the arrival time of the pulse maximum (parabolic
interpolation between output frames) is fitted by s = c t + b.

    python pwave.py [--n 1500] [--aspect 12] [--C 1.2] [--ratio 0.3] [--np 1]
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1500)
    ap.add_argument("--aspect", type=float, default=12.0)
    ap.add_argument("--C", type=float, default=1.2)
    ap.add_argument("--ratio", type=float, default=0.3)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--np", type=int, default=1, dest="nprocs")
    ap.add_argument("--workdir", default="run")
    a = ap.parse_args()
    t0 = time.time()
    ks, kb, rho = 1.0, a.ratio, 1.0
    lat = E.make_periodic_lattice(0, a.C, packing=random_disc_packing(
        a.n, aspect=a.aspect, seed=a.seed, steps=1000))
    Lx, Ly = lat.box[1], lat.box[3]
    rhoA = lat.mass_per_area(rho)
    wd = HERE / a.workdir
    wd.mkdir(exist_ok=True)
    meas = E.measure_moduli(lat, ks, kb, density=rho, workdir=wd / "moduli")
    C11x = meas["C"][0, 0]
    Y8, nu8, mu8, lam8 = moduli_from_beams(ks, kb, lat.rho_b)
    c_meas_x = np.sqrt(C11x / rhoA)
    c_meas_iso = np.sqrt(meas["C11"] / rhoA)
    c_eq8 = np.sqrt((lam8 + 2 * mu8) / rhoA)

    dt = E.stable_timestep(lat, ks, kb, rho)
    x0, w, dx, nevery = 0.25 * Lx, 3.0, 2.0, 10
    smax = 0.45 * Lx                       # before the other pulse comes round
    tend = int(1.15 * smax / c_meas_x / dt)
    E.write_lattice_data(wd / "data.strip", lat, rho, triclinic=False)
    (wd / "in.pwave").write_text((HERE / "in.pwave").read_text())
    _run_lmp(wd / "in.pwave", dict(data="data.strip", ks=ks, kb=kb, rho=rho, dt=repr(dt),
                                   cut=repr(1.6 * lat.longest_beam()), x0=repr(x0), w=w,
                                   v0=1e-4, dx=dx, nevery=nevery, tend=tend), wd, a.nprocs)
    steps, xb, vx, count = read_profile(wd / "profile.txt")
    t = steps * dt
    dist = np.arange(10.0, smax, 10.0)
    arr = arrival_times(t, xb, vx, count, x0, dist, dx)
    c_fit, b = np.polyfit(arr[:, 1], arr[:, 0], 1)
    # the left-going pulse too (distances -s)
    arrl = arrival_times(t, xb, vx, count, x0, -dist, dx)
    c_left = -np.polyfit(arrl[:, 1], arrl[:, 0], 1)[0]
    print(f"# strip {Lx:.1f} x {Ly:.1f}, {len(lat.x)} discs, {len(lat.pairs)} beams, C = {a.C}, "
          f"kb/ks = {a.ratio}, rho_A = {rhoA:.5f}, dt = {dt:.4g}, {tend} steps")
    print("#   s      t_arrival")
    for s, ta in arr:
        print(f"  {s:6.2f}  {ta:9.4f}")
    print(f"measured moduli (LAMMPS strain tests): C11(x) = {C11x:.5f}, mean C11 = "
          f"{meas['C11']:.5f}, C12 = {meas['C12']:.5f}, Y = {meas['Y']:.5f}, nu = {meas['nu']:.4f}")
    print(f"c (pulse, right-going)     = {c_fit:.5f}")
    print(f"c (pulse, left-going)      = {c_left:.5f}")
    print(f"sqrt(C11_x / rho_A)        = {c_meas_x:.5f}   ratio {c_fit / c_meas_x:.4f}")
    print(f"sqrt((lam+2mu)/rho_A) iso  = {c_meas_iso:.5f}   ratio {c_fit / c_meas_iso:.4f}")
    print(f"Eq. 8 sqrt((lam+2mu)/rho_A)= {c_eq8:.5f}   ratio {c_fit / c_eq8:.4f}")
    print(f"# {time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
