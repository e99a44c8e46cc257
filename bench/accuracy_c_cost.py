#!/usr/bin/env python3
"""Lattice rule C (beams between Delaunay neighbours with d <= C (r1 + r2))
against the moduli error Y_measured / Y_Eq8 - 1 and the cost per disc-step.

Moduli: the numbers of doc/moduli.md (studies/moduli/results.json, "moduli",
written by studies/moduli/measure.py: 2000 discs, random_disc_packing(2000, seed=3,
steps=1000)).  Cost: the SAME packing joined with C = 1.1, 1.2, 1.4, 1.6
(icedem.elastic.make_periodic_lattice(0, C, packing=...)), a production-like
dynamic run: bond_style icedem/beam (ks = 1, kb = 0.1, axial and bending
damping), pair_style icedem/contact, fix icedem/nve, random velocities
(1e-3), dt = 0.3 dt_crit (compute icedem/dtcrit), neighbor 0.3 bin, 3000
steps, 1 rank.  Speed from the LAMMPS timer: disc-steps/s = discs x steps /
(loop time x %CPU), ns per beam-step from the Bond row; 5 repeats interleaved over C, the
minimum per C.

Usage: python bench/accuracy_c_cost.py   (about 25 s)"""

import json
import re
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import acclib  # noqa: E402
from icedem import elastic as E  # noqa: E402
from icedem.io import read_log  # noqa: E402
from icedem.lattice import random_disc_packing  # noqa: E402

CS = (1.1, 1.2, 1.4, 1.6)
KS, KB, RHO, STEPS, REPEATS = 1.0, 0.1, 1.0, 3000, 5


def bond_seconds(out):
    m = re.findall(r"^Bond\s*\|\s*([0-9.eE+-]+)", out, re.M)
    return float(m[-1]) if m else float("nan")


def cost_deck(lat, dtc):
    return acclib.LATTICE_HEADER.format(cut=1.6 * lat.longest_beam(), rho=RHO) + f"""
neighbor 0.3 bin
neigh_modify every 10 delay 0 check yes
pair_style icedem/contact
pair_coeff * * {KS} 0.01
bond_style icedem/beam break no
bond_coeff 1 {KS} {KB} 0.01 0.001 1.0
fix 1 all icedem/nve
variable vx atom normal(0.0,1e-3,4711)
variable vy atom normal(0.0,1e-3,4712)
velocity all set v_vx v_vy NULL
timestep {0.3 * dtc!r}
thermo {STEPS}
run {STEPS}
"""


def timed(deck, workdir):
    out, _, _ = acclib.run_lmp(deck, workdir)
    loop = read_log(out).loops[-1].seconds
    pct = acclib.cpu_pct(out)
    return dict(cpu=loop * pct / 100.0, bond=bond_seconds(out) * pct / 100.0, pct=pct)


def main():
    study = HERE.parent / "studies" / "moduli" / "results.json"
    mod = json.loads(study.read_text())["moduli"]
    packing = random_disc_packing(2000, seed=3, steps=1000)
    print("| C | z | Y/Y_Eq8 - 1 (kb/ks = 0) | (0.1) | (0.3) | relaxation steps xx (kb/ks = 0.1) | "
          "disc-steps/s | ns per disc-step | ns per beam-step (Bond) | cost vs C = 1.1 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    base = None
    lats, best = {}, {}
    with tempfile.TemporaryDirectory() as d:
        for C in CS:
            lat = E.make_periodic_lattice(0, C, packing=packing)
            wd = Path(d) / f"C{C}"
            wd.mkdir()
            # also writes data.lattice; C = 1.1 leaves one rattler without a beam
            dtc = acclib.lattice_dtcrit(lat, KS, KB, RHO, wd, allow_isolated=True)
            lats[C] = (lat, wd, cost_deck(lat, dtc))
        for _ in range(REPEATS):              # interleaved repeats, minimum per C
            for C in CS:
                r = timed(lats[C][2], lats[C][1])
                if C not in best or r["cpu"] < best[C]["cpu"]:
                    best[C] = r
    for C in CS:
        lat, r = lats[C][0], best[C]
        n, m = len(lat.x), len(lat.pairs)
        nsd = 1e9 * r["cpu"] / (n * STEPS)
        base = base or nsd
        row = {x["ratio"]: x for x in mod if abs(x["C"] - C) < 1e-9}
        err = [row[t]["Y"] / row[t]["Y_eq8"] - 1 if t in row else float("nan")
               for t in (0.0, 0.1, 0.3)]
        st = row[0.1]["steps"]["xx"] if 0.1 in row else float("nan")
        print(f"| {C} | {2 * m / n:.2f} | {err[0]:+.3f} | {err[1]:+.3f} | {err[2]:+.3f} | {st} | "
              f"{n * STEPS / r['cpu']:.3g} | {nsd:.0f} | {1e9 * r['bond'] / (m * STEPS):.1f} | "
              f"{nsd / base:.2f} |")

if __name__ == "__main__":
    main()
