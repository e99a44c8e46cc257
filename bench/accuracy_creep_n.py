#!/usr/bin/env python3
"""Creep check interval N of fix icedem/creep against the Glen fit.

The constant-shear-stress block of examples/creep/creeplib.py (24 x 16 = 384
discs, m = 1, nu0 = 0.3, re-creation on: the examples/creep m1 series) at
tau = 0.08, 0.125, 0.2, with the creep check every N = 1, 10, 50 steps
(P_break = 1 - exp(-nu N dt): the same Poisson rate for every N).  Short
runs: T = 1000 time units (1e5 steps, dt = 0.01) or until the shear strain
reaches 0.03; steady rate fitted for t >= 100 (creeplib.steady_rate, error
from 4 batch means); Glen fit log(rate) = log(A') + n log(tau)
(creeplib.glen_fit).  Cost: disc-steps/s from the LAMMPS loop time x %CPU.

Usage: python bench/accuracy_creep_n.py   (about 2 min on one core)"""

import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "examples" / "creep"))
import acclib  # noqa: E402
from creeplib import (Params, creep_deck, glen_fit, loop_time, make_lattice,  # noqa: E402
                      run_deck, steady_rate, thermo_table)

TAUS = (0.08, 0.125, 0.2)
DIAG_TAU, DIAG_RATE = 0.125, 0.2   # diagnostic: creation rate x N dt = 0.1 even at N = 50
NS = (1, 10, 50)
T, T_START, GMAX = 1000.0, 100.0, 0.03


def one(nevery, tau, workdir, rate=2.0):
    p = Params(m=1.0, nu0=0.3, nevery=nevery, rate=rate)
    lat = make_lattice(p)
    steps = int(round(T / p.dt))
    out = run_deck(creep_deck(p, lat, tau, steps, thermo_every=100, gmax=GMAX), workdir, lat,
                   log="none")
    th = thermo_table(out)
    rate, err, _ = steady_rate(th["v_t"], th["v_gamma"], T_START)
    done = int(th["Step"][-1])
    cpu = loop_time(out) * acclib.cpu_pct(out) / 100.0
    return dict(tau=tau, rate=rate, err=err, steps=done, cpu=cpu, n=len(lat["x"]),
                breaks=int(th["f_creep[1]"][-1]), created=int(th["f_creep[2]"][-1]),
                pct=acclib.cpu_pct(out))


def main():
    res = {}
    with tempfile.TemporaryDirectory() as d:
        for N in NS:
            res[N] = [one(N, tau, Path(d) / f"N{N}_tau{tau:g}") for tau in TAUS]
        diag = {N: one(N, DIAG_TAU, Path(d) / f"diag_N{N}", rate=DIAG_RATE) for N in NS}
    print("| N | tau | rate | +- | creep breaks | created | steps | loop CPU (s) | disc-steps/s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for N in NS:
        for r in res[N]:
            print(f"| {N} | {r['tau']} | {r['rate']:.3e} | {r['err']:.1e} | {r['breaks']} | "
                  f"{r['created']} | {r['steps']} | {r['cpu']:.1f} | "
                  f"{r['n'] * r['steps'] / r['cpu']:.3g} |")
    print()
    print(f"diagnostic: tau = {DIAG_TAU}, creation rate {DIAG_RATE} (instead of 2)")
    print("| N | rate x N dt (creation) | rate | +- | rate / rate(N = 1) | creep breaks | created |")
    print("|---|---|---|---|---|---|---|")
    for N in NS:
        r = diag[N]
        print(f"| {N} | {DIAG_RATE * N * 0.01:.3g} | {r['rate']:.3e} | {r['err']:.1e} | "
              f"{r['rate'] / diag[NS[0]]['rate']:.3f} | {r['breaks']} | {r['created']} |")
    print()
    print("| N | n | +- | prefactor A' | +- (rel.) | chi2/dof | disc-steps/s (all levels) | "
          "cost vs N = 1 |")
    print("|---|---|---|---|---|---|---|---|")
    base = None
    for N in NS:
        rows = res[N]
        f = glen_fit([r["tau"] for r in rows], [r["rate"] for r in rows], [r["err"] for r in rows])
        ds = sum(r["n"] * r["steps"] for r in rows) / sum(r["cpu"] for r in rows)
        base = base or ds
        print(f"| {N} | {f['n']:.3f} | {f['n_err']:.3f} | {f['A']:.4g} | {f['lnA_err']:.2f} | "
              f"{f['chi2']:.1f}/{f['dof']} | {ds:.3g} | {base / ds:.2f} |")


if __name__ == "__main__":
    main()
