#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Critical height of the grounded cliff of in.cliff, by bisection over H.

For each tensile strength sigma and water depth D (given in units of
sigma / (rho_i g), so that every strength sees the same relative water
depth), run in.cliff at increasing H and bisect the critical thickness
H_c between a cliff that stands and one that fails, then compare with the
stress-limit estimate icedem.cliff.critical_height (Bassis & Walker 2012
style, README.md).

Failure criterion: more than ``--fail-fraction`` (1 %) of the beams broken
at the end of the run (gravity ramp + hold, in.cliff).  Cliffs either keep
almost all beams (< 0.3 % broken, an arrested crack at the toe) or collapse
(> 30 %), so the result does not depend on the fraction between the two.

    python cliff_scan.py                      # CI size: 0.5 MPa, dry and wet, about 1 min
    python cliff_scan.py --sigma 5e5 1e6 --water 0 1 --seeds 1712 1713 --rows 24 48 \
        --rtol 0.02 --out results.txt          # the full scan (studies/cliff)
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from pathlib import Path

from icedem.cliff import RHO_ICE, G, bisect_critical, critical_height
from icedem.runtime import run_deck

HERE = Path(__file__).resolve().parent
LINE = re.compile(r"^cliff (\S+): broken (\S+) of (\S+) beams, (\S+) fragments", re.M)


def run_cliff(H: float, D: float, sigma: float, rows: int = 24, seed: int = 1712,
              nprocs: int = 1, extra: dict | None = None) -> dict:
    """One in.cliff run; returns H, D, sigma, broken, beams, fragments, seconds."""
    variables = {"H": f"{H:.2f}", "D": f"{D:.2f}", "sigma": f"{sigma:g}", "rows": rows,
                 "seed": seed}
    variables.update(extra or {})
    t0 = time.time()
    res = run_deck(HERE / "in.cliff", workdir=HERE, nprocs=nprocs, variables=variables,
                   log="none", timeout=1800)
    m = LINE.search(res.output)
    if m is None:
        raise RuntimeError("in.cliff printed no result line:\n" + res.output[-2000:])
    return {"H": float(variables["H"]), "D": float(variables["D"]), "sigma": sigma,
            "rows": rows, "seed": seed, "broken": int(float(m.group(2))),
            "beams": int(float(m.group(3))), "fragments": int(float(m.group(4))),
            "seconds": time.time() - t0}


def lattice_strength(sigma: float, rows: int = 24, seed: int = 1712, erate: float = 1e-4,
                     nprocs: int = 1) -> dict:
    """Uniaxial tensile and compressive strength of the cliff lattice (in.tension).

    The lattice of H = 2 sigma/(rho_i g) (the scale does not matter), pulled and
    pushed at the strain rate erate x (100 m / H); the peak of |F| / H of each run.
    """
    H = critical_height(sigma)
    rate = erate * 100.0 / H
    out = {}
    for name, sign, strain in (("tension", 1.0, 1.0e-4), ("compression", -1.0, 1.6e-4)):
        v = {"H": f"{H:.2f}", "sigma": f"{sigma:g}", "rows": rows, "seed": seed,
             "erate": f"{sign * rate:.6g}", "time": f"{strain / rate:.6g}"}
        res = run_deck(HERE / "in.tension", workdir=HERE, nprocs=nprocs, variables=v,
                       log="none", timeout=3600)
        d = res.log.last()
        s = d["v_stress"]
        k = int(abs(s).argmax())
        out[name] = float(abs(s[k]))
        out[name + "_strain"] = float(abs(d["v_strain"][k]))
    out["tension_factor"] = out["tension"] / sigma
    out["compression_factor"] = out["compression"] / sigma
    return out


def scan_case(sigma: float, water: float, rows: int, seed: int, lo: float, hi: float,
              rtol: float, fail_fraction: float, nprocs: int = 1, log=print) -> dict:
    """Bisect H_c for one strength, water depth (units sigma/(rho_i g)), lattice."""
    D = water * sigma / (RHO_ICE * G)
    Ha = critical_height(sigma, D)
    runs = []

    def fails(f):
        r = run_cliff(f * Ha, D, sigma, rows, seed, nprocs)
        r["failed"] = r["broken"] > fail_fraction * r["beams"]
        runs.append(r)
        log(f"  H = {r['H']:8.2f} m (D = {D:.1f} m): broken {r['broken']:5d} of "
            f"{r['beams']} beams, {r['fragments']:4d} fragments -> "
            f"{'fails' if r['failed'] else 'stands'} ({r['seconds']:.1f} s)")
        return r["failed"]

    flo, fhi, _ = bisect_critical(fails, lo, hi, rtol)
    Hlo, Hhi = flo * Ha, fhi * Ha
    Hc = 0.5 * (Hlo + Hhi)
    return {"sigma": sigma, "water": water, "D": D, "rows": rows, "seed": seed,
            "H_analytic": Ha, "H_lo": Hlo, "H_hi": Hhi, "H_c": Hc, "ratio": Hc / Ha,
            "subaerial_c": Hc - D, "subaerial_analytic": Ha - D, "runs": runs,
            "seconds": sum(r["seconds"] for r in runs)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sigma", type=float, nargs="+", default=[5e5])
    ap.add_argument("--water", type=float, nargs="+", default=[0.0, 1.0],
                    help="water depth D in units of sigma / (rho_i g)")
    ap.add_argument("--rows", type=int, nargs="+", default=[24],
                    help="disc rows across H, one per strength (or one for all)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1712])
    ap.add_argument("--lo", type=float, default=0.9, help="bracket, units of analytic H_c")
    ap.add_argument("--hi", type=float, default=2.0)
    ap.add_argument("--rtol", type=float, default=0.04)
    ap.add_argument("--fail-fraction", type=float, default=0.01)
    ap.add_argument("--np", type=int, default=1, dest="nprocs")
    ap.add_argument("--strength", action="store_true",
                    help="also measure the lattice's tensile and compressive strength (in.tension)")
    ap.add_argument("--out", default=None, help="results file (text table + JSON lines)")
    a = ap.parse_args(argv)
    rows = a.rows if len(a.rows) == len(a.sigma) else [a.rows[0]] * len(a.sigma)
    cases = []
    t0 = time.time()
    strengths = {}
    for sigma, nr in zip(a.sigma, rows):
        for seed in a.seeds if a.strength else ():
            st = lattice_strength(sigma, nr, seed, nprocs=a.nprocs)
            strengths[(sigma, nr, seed)] = st
            print(f"lattice rows {nr} seed {seed}: tensile strength {st['tension']:.4g} Pa "
                  f"({st['tension_factor']:.3f} sigma), compressive {st['compression']:.4g} Pa "
                  f"({st['compression_factor']:.3f} sigma)")
        for water in a.water:
            for seed in a.seeds:
                print(f"sigma = {sigma:g} Pa, D = {water:g} sigma/(rho g), rows {nr}, seed {seed}")
                c = scan_case(sigma, water, nr, seed, a.lo, a.hi, a.rtol, a.fail_fraction,
                              a.nprocs)
                print(f"  H_c = {c['H_c']:.1f} m in [{c['H_lo']:.1f}, {c['H_hi']:.1f}], analytic "
                      f"{c['H_analytic']:.1f} m, ratio {c['ratio']:.3f}")
                st = strengths.get((sigma, nr, seed))
                if st:
                    c.update(st)
                    c["H_compressive"] = critical_height(sigma, c["D"],
                                                         yield_strength=0.5 * st["compression"])
                    c["ratio_compressive"] = c["H_c"] / c["H_compressive"]
                cases.append(c)
    lines = ["# in.cliff critical thickness H_c (bisection) vs icedem.cliff.critical_height",
             f"# failure: > {a.fail_fraction:g} of the beams broken at the end; bracket "
             f"[{a.lo:g}, {a.hi:g}] x analytic, rtol {a.rtol:g}; {time.time() - t0:.0f} s wall",
             "# sigma_Pa  D_m  rows  seed  H_lo  H_hi  H_c  H_analytic  ratio  "
             "subaerial_c  subaerial_analytic  runs  seconds  [sigma_tension/sigma  "
             "sigma_compression/sigma  H_analytic(tau_c = sigma_compression/2)  ratio]"]
    for c in cases:
        lines.append(f"{c['sigma']:g} {c['D']:.2f} {c['rows']} {c['seed']} {c['H_lo']:.2f} "
                     f"{c['H_hi']:.2f} {c['H_c']:.2f} {c['H_analytic']:.2f} {c['ratio']:.4f} "
                     f"{c['subaerial_c']:.2f} {c['subaerial_analytic']:.2f} {len(c['runs'])} "
                     f"{c['seconds']:.1f}"
                     + (f" {c['tension_factor']:.4f} {c['compression_factor']:.4f} "
                        f"{c['H_compressive']:.2f} {c['ratio_compressive']:.4f}"
                        if "H_compressive" in c else ""))
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if a.out:
        with open(a.out, "w") as fh:
            fh.write(text)
            for c in cases:
                fh.write("# json " + json.dumps(c) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
