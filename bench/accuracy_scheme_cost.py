#!/usr/bin/env python3
"""Euler against Verlet at equal cost on a damped lattice.

Lattice: the 600-disc periodic random lattice of bench/accuracy_moduli_dt.py
(C = 1.2, seed 3), ks = 1, kb = 0.1, beam damping s_mu = 0.0002,
b_mu = 2e-5 (light: the energy decays to 0.5-0.7 E(0) over the runs), no
contacts, random initial velocities (1e-3) and spins.  Both schemes cost the
same per step (fix icedem/nve; measured below), so equal cost = equal number
of steps: 1e4 steps each.

1. Largest stable dt of each scheme: dt/dt_crit = 0.9, 1.0, 1.1, ... (dt_crit
   from compute icedem/dtcrit, which includes the beam damping and is a lower
   bound); a run is unstable when fix icedem/nve stops it or the energy grows
   above 2 E(0).  The largest stable value of the scan is used.
2. Energy error per 1e4 steps: the total energy E = translational + rotational
   (I = m r^2 / 2) + beam energy, mean over the last 1000 steps, minus the
   same window of a reference run (Verlet, dt = 0.05 dt_crit, same physical
   time), over E(0).  Also at the common dt = 0.5 dt_crit.

Usage: python bench/accuracy_scheme_cost.py   (about 40 s)"""

import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests" / "python"))
import acclib  # noqa: E402
from icedem import elastic as E  # noqa: E402
from icedem.io import read_log  # noqa: E402
from icedem_testlib import thermo  # noqa: E402

N, C, SEED = 600, 1.2, 3
KS, KB, SMU, BMU, RHO = 1.0, 0.1, 0.0002, 0.00002, 1.0
STEPS = 10000
SCAN = (0.9, 1.0, 1.05, 1.1, 1.15, 1.2, 1.3, 1.4, 1.5, 1.7, 2.0)
REF = 0.05


def deck(lat, scheme, dt, steps, every):
    return acclib.LATTICE_HEADER.format(cut=1.6 * lat.longest_beam(), rho=RHO) + f"""
bond_style icedem/beam break no
bond_coeff 1 {KS} {KB} {SMU} {BMU} 1.0
fix 1 all icedem/nve scheme {scheme}
variable vx atom normal(0.0,1e-3,4711)
variable vy atom normal(0.0,1e-3,4712)
velocity all set v_vx v_vy NULL
variable wz atom normal(0.0,1e-3,4713)/radius
set group all omega 0.0 0.0 v_wz
compute om all property/atom omegaz
variable er atom 0.25*mass*radius*radius*c_om*c_om
compute er all reduce sum v_er
compute kin all ke
compute pot all pe
variable e equal c_kin+c_pot+c_er
timestep {dt!r}
thermo_style custom step v_e
thermo_modify format float %.15g norm no
thermo {every}
run {steps}
"""


def run(lat, scheme, dt, steps, d, every=10):
    try:
        out, cpu, wall = acclib.run_lmp(deck(lat, scheme, dt, steps, every), d)
    except RuntimeError as e:
        return None, str(e)
    cols, rows = thermo(out)[-1]
    if rows.shape[0] < steps // every + 1:
        return None, "stopped"
    loop = read_log(out).loops[-1].seconds
    return dict(t=rows[:, 0] * dt, e=rows[:, 1], cpu=loop * acclib.cpu_pct(out) / 100.0), out


def main():
    lat = E.make_periodic_lattice(N, C, seed=SEED)
    with tempfile.TemporaryDirectory() as d:
        dtc = acclib.lattice_dtcrit(lat, KS, KB, RHO, d, SMU, BMU)
        E.write_lattice_data(Path(d) / "data.lattice", lat, RHO)
        print(f"{len(lat.x)} discs, {len(lat.pairs)} beams, dt_crit = {dtc:.6g} "
              f"(compute icedem/dtcrit)")
        best, runs = {}, {}
        for scheme in ("euler", "verlet"):
            for f in SCAN:
                r, _ = run(lat, scheme, f * dtc, STEPS, d)
                ok = r is not None and np.all(np.isfinite(r["e"])) and r["e"].max() < 2 * r["e"][0]
                print(f"  {scheme} dt/dt_crit = {f}: {'stable' if ok else 'unstable'}")
                if not ok:
                    break
                best[scheme], runs[(scheme, f)] = f, r
            if (scheme, 0.5) not in runs:
                runs[(scheme, 0.5)], _ = run(lat, scheme, 0.5 * dtc, STEPS, d)
        fmax = max(best.values())
        nref = int(round(STEPS * fmax / REF))
        ref, _ = run(lat, "verlet", REF * dtc, nref, d, every=int(round(10 * fmax / REF)) // 10)
    print(f"reference: verlet at {REF} dt_crit, {nref} steps")
    print("| scheme | dt/dt_crit | E_ref(end)/E(0) | energy error / 1e4 steps | "
          "loop CPU (s) | disc-steps/s |")
    print("|---|---|---|---|---|---|")
    q = STEPS // 10
    for scheme in ("euler", "verlet"):
        for f in sorted({0.5, best[scheme]}):
            r = runs[(scheme, f)]
            t1 = r["t"][-1]
            w = r["t"] >= r["t"][-1] - q * f * dtc
            wr = (ref["t"] >= t1 - q * f * dtc) & (ref["t"] <= t1 + 1e-9 * t1)
            err = (r["e"][w].mean() - ref["e"][wr].mean()) / r["e"][0]
            print(f"| {scheme} | {f}{' (largest stable)' if f == best[scheme] else ''} | "
                  f"{ref['e'][wr].mean() / ref['e'][0]:.3f} | {err:+.2e} | {r['cpu']:.2f} | "
                  f"{N * STEPS / r['cpu']:.3g} |")


if __name__ == "__main__":
    main()
