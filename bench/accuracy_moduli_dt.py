#!/usr/bin/env python3
"""Measured Young's modulus and Poisson ratio of a small periodic random
lattice against the time step of the relaxation (symplectic Euler,
fix icedem/nve), dt / dt_crit = 0.1, 0.3, 0.6, 0.9, with its cost.

Lattice: icedem.elastic.make_periodic_lattice(600, C=1.2, seed=3) (diameters
0.5-2, packing fraction 0.84, periodic Delaunay + C beams), ks = 1, kb = 0.1,
density 1.  dt_crit from compute icedem/dtcrit on that lattice (beams only).
Each dt: icedem.elastic.measure_moduli with modes xx and yy (strain 1e-4,
damped relaxation until the relative stress change per 200-step chunk is
below tol = 1e-7), the SAME damping at every dt (icedem.elastic.damping_rates
capped for the largest dt), so only dt changes.  Reference values: the
dt = 0.1 dt_crit run and the exact quasi-static answer
icedem.elastic.linear_stiffness (sparse solve, no time step).

Cost: steps to convergence (both tests), loop CPU seconds and disc-steps/s
(bench/acclib.py: loop time x process CPU / wall).
Usage: python bench/accuracy_moduli_dt.py   (about 10 s)"""

import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import acclib  # noqa: E402
from icedem import elastic as E  # noqa: E402

N, C, SEED = 600, 1.2, 3
KS, KB, RHO = 1.0, 0.1, 1.0
FRACS = (0.1, 0.3, 0.6, 0.9)


def main():
    lat = E.make_periodic_lattice(N, C, seed=SEED)
    with tempfile.TemporaryDirectory() as d:
        dtc = acclib.lattice_dtcrit(lat, KS, KB, RHO, d)
    damping = E.damping_rates(lat, KS, KB, RHO, dt=max(FRACS) * dtc)
    ex = E.isotropic_moduli(E.linear_stiffness(lat.x, lat.pairs, lat.shift, lat.box, KS, KB))
    print(f"lattice: {len(lat.x)} discs, {len(lat.pairs)} beams, C = {C}, ks = {KS}, kb = {KB}; "
          f"dt_crit = {dtc:.6g} (compute icedem/dtcrit); gamma = {damping[0]:.4g}, "
          f"gamma_r = {damping[1]:.4g}")
    print(f"exact quasi-static (linear_stiffness): Y = {ex['Y']:.6g}, nu = {ex['nu']:.6g}")
    rows = []
    with acclib.CPUTimer() as tm:
        for f in FRACS:
            tm.reset()
            r = E.measure_moduli(lat, KS, KB, density=RHO, modes=("xx", "yy"), dt=f * dtc,
                                 damping=damping, maxchunk=3000)
            steps = tm.steps()
            cpu = tm.loop_cpu()
            rows.append(dict(f=f, Y=r["Y"], nu=r["nu"], steps=steps, cpu=cpu,
                             rate=len(lat.x) * steps / cpu, pct=tm.pct_cpu()))
    Y0, nu0 = rows[0]["Y"], rows[0]["nu"]
    print("| dt/dt_crit | Y | Y/Y(0.1) - 1 | Y/Y_exact - 1 | nu | nu - nu(0.1) | nu - nu_exact | "
          "steps (xx + yy) | loop CPU (s) | disc-steps/s | %CPU |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['f']} | {r['Y']:.6g} | {r['Y'] / Y0 - 1:+.1e} | {r['Y'] / ex['Y'] - 1:+.1e} | "
              f"{r['nu']:.5f} | {r['nu'] - nu0:+.1e} | {r['nu'] - ex['nu']:+.1e} | {r['steps']} | "
              f"{r['cpu']:.2f} | {r['rate']:.3g} | {r['pct']:.0f} |")


if __name__ == "__main__":
    main()
