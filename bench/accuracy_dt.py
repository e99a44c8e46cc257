#!/usr/bin/env python3
"""Accuracy against time step: a two-disc beam (equal discs r = 0.5, rho = 1,
ks = 100, kb = 0) oscillating axially, at dt / dt_crit = 0.05 ... 0.9 with
symplectic Euler and velocity Verlet.  dt_crit from compute icedem/dtcrit
(exact here: 2 / omega, omega = sqrt(2 ks / (l0^2 m))).

Reports per run: the energy drift per 1e4 steps (mean E over the last 1000
steps minus mean E over the first 1000, over E(0), scaled to 1e4 steps), the peak-to-peak energy fluctuation, and the relative
error of the measured axial frequency (from zero crossings of l - l0) against
omega, next to the modified frequency acos(1 - h^2/2) / dt both schemes have
(h = omega dt).  Usage: python bench/accuracy_dt.py  (about 10 s)."""

import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from icedem_testlib import deck_header, run_deck, thermo, write_data  # noqa: E402

KS, R, RHO = 100.0, 0.5, 1.0
M = np.pi * RHO * R ** 2
OMEGA = np.sqrt(2 * KS / M)  # l0 = 1
NSTEPS = 10000


def run(scheme, frac, tmp):
    amp = 1e-3  # initial stretch, 0.1 % strain (linear regime)
    write_data(tmp / "data.in", [[0, 0], [1.0, 0]], [R, R], bonds=[(1, 2)])
    deck = deck_header(cutoff=3.0) + f"""read_data data.in
set group all density/disc {RHO}
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 {KS} 0.0 0.0 0.0 1e300
fix 1 all icedem/nve scheme {scheme}
compute dtc all icedem/dtcrit
thermo_style custom step c_dtc
run 0
set atom 1 x {-amp / 2}
set atom 2 x {1.0 + amp / 2}
timestep $({frac}*c_dtc)
compute kin all ke
compute pot all pe
variable e equal c_kin+c_pot
variable l equal x[2]-x[1]
thermo_style custom step v_l v_e
thermo_modify format float %.15g norm no
thermo 1
run {NSTEPS}
"""
    blocks = thermo(run_deck(deck, tmp, name="in.acc", log="none", timeout=120).output)
    dtc = blocks[0][1][0][1]
    assert abs(dtc * OMEGA / 2 - 1) < 1e-5  # printed with 6 digits
    dtc = 2 / OMEGA
    cols, rows = blocks[1]
    dt = frac * dtc
    l = rows[:, cols.index("v_l")] - 1.0
    e = rows[:, cols.index("v_e")]
    # zero crossings (linear interpolation) -> mean period
    k = np.nonzero((l[:-1] <= 0) & (l[1:] > 0))[0]  # upward crossings
    tz = (k + l[k] / (l[k] - l[k + 1])) * dt
    period = (tz[-1] - tz[0]) / (len(tz) - 1)
    w_meas = 2 * np.pi / period
    h = OMEGA * dt
    w_mod = np.arccos(1 - h * h / 2) / dt
    q = NSTEPS // 10  # mean over the first and the last 1000 steps (many periods)
    drift = (e[-q:].mean() - e[:q].mean()) / e[0] * 1e4 / (NSTEPS - q)
    fluct = (e.max() - e.min()) / e[0]
    return dtc, w_meas / OMEGA - 1, w_mod / OMEGA - 1, drift, fluct


def main():
    print(f"two-disc beam, omega = {OMEGA:.6g}, dt_crit(exact) = {2 / OMEGA:.6g}, "
          f"{NSTEPS} steps per run")
    print("| scheme | dt/dt_crit | steps per period | energy drift / 1e4 steps | "
          "energy fluctuation (p-p) | frequency error (measured) | (theory acos(1-h^2/2)/dt) |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as d:
        for scheme in ("euler", "verlet"):
            for frac in (0.05, 0.1, 0.2, 0.5, 0.9):
                tmp = Path(d) / f"{scheme}{frac}"
                tmp.mkdir()
                dtc, ferr, fmod, drift, fluct = run(scheme, frac, tmp)
                print(f"| {scheme} | {frac} | {2 * np.pi / (OMEGA * frac * dtc):.1f} | "
                      f"{drift:+.2e} | {fluct:.2e} | {ferr:+.3e} | {fmod:+.3e} |")


if __name__ == "__main__":
    main()
