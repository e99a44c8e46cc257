# SPDX-License-Identifier: GPL-2.0-or-later
"""The material card holds at two resolutions and two time steps (issue 14, item 2).

Runs the three tests of examples/material (make_material.py: moduli, bar in
tension, shear creep at three rates) on the sample at resolutions d and d/2 and
at 0.5 and 0.25 of the critical time step, plus the strength law's seeds and a
third resolution, and writes results.json (every number) and the table.

    python proof.py            # ~25 min on one core of a busy 2-core machine
    python proof.py --report   # the table from results.json, no runs
"""

import argparse
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "examples" / "material"))
sys.path.insert(0, str(HERE.parents[1] / "examples" / "creep"))
import make_material as mm  # noqa: E402

OUT = HERE / "runs"
# Earlier runs of this script's tests on 17 Dec 2026 (same lattices; printed numbers),
# kept because the final cards differ from them:
# 1. strength_factor 1 (the mean-field threshold): the bar's peak stress / sigma_t by seed,
#    "d_L2" = spacing d on a sample twice as wide and high (1024 discs: the same lattice
#    as d2 seed 1 scaled by 2, the same strength: the model is scale-free), "d_half_rate"
#    = seed 1 at half the strain rate;
# 2. acceleration 1e5 with strength_factor 1 (RATE dt = 0.019 at d, 0.0097 at d2) and with
#    the measured strength factor (RATE dt = 0.072 at d s0.5, 0.036 at d s0.25 and d2 s0.5,
#    0.018 at d2 s0.25): A / A_in and n from the three shear rates of TAUS = 0.08, 0.125,
#    0.2 MPa (8 x the elastic strain).
EXPLORATION = {
    "strength_sf1": {"d_seed1": 0.5181, "d_seed2": 0.4243, "d_seed3": 0.5764, "d_seed4": 0.5618,
                     "d2_seed1": 0.4361, "d2_seed2": 0.4304, "d2_seed3": 0.5337,
                     "d1.5_seed1": 0.5151, "d_L2_seed1": 0.4360, "d_seed1_half_rate": 0.5245},
    "glen_acc1e5": {"sf1_d_s0.5": {"A_ratio": 1.384, "n": 3.109, "n_err": 0.086, "RATE_dt": 0.019},
                    "sf1_d2_s0.5": {"A_ratio": 1.453, "n": 3.036, "n_err": 0.037, "RATE_dt": 0.0097},
                    "sfm_d_s0.5": {"A_ratio": 1.021, "n": 2.991, "n_err": 0.077, "RATE_dt": 0.072},
                    "sfm_d_s0.25": {"A_ratio": 1.110, "n": 2.956, "RATE_dt": 0.036},
                    "sfm_d2_s0.5": {"A_ratio": 1.260, "n": 2.988, "RATE_dt": 0.036}},
}
RESULTS = HERE / "results.json"


def run():
    res = {"ice": mm.ICE, "sample": mm.SAMPLE, "exploration": EXPLORATION,
           "glen_factor": mm.GLEN_FACTOR, "taus": list(mm.TAUS), "erate": mm.ERATE,
           "date": time.strftime("%Y-%m-%d"), "cases": {}, "strength_seeds": {}}
    for r in ("d", "d2"):
        info = mm.write(r, OUT)
        for s in mm.SAFETIES:
            t0 = time.time()
            case = {"discs": info["discs"], "beams": info["beams"],
                    "mean_diameter": info["mean_diameter"],
                    "card": {k: info["cards"][f"{s:g}"]["periodic"][k] for k in
                             ("ks", "kb", "dt", "dt_crit", "strength_factor", "nu0",
                              "create_rate", "check_every", "A_effective", "break_threshold")},
                    "moduli": mm.moduli(r, s, OUT, info),
                    "tension": mm.tension(r, s, OUT, info),
                    "shear": mm.shear(r, s, OUT, info)}
            case["wall_s"] = time.time() - t0
            res["cases"][f"{r}_s{s:g}"] = case
            print(f"{r} s={s:g}: {json.dumps({k: case[k] for k in ('moduli', 'tension')})} "
                  f"n = {case['shear']['n']:.3f} A/A_in = "
                  f"{case['shear']['A'] / case['shear']['A_input']:.4f}", flush=True)
            RESULTS.write_text(json.dumps(res, indent=1) + "\n")
    for r, seed in (("d", 2), ("d", 3), ("d", 4), ("d2", 2), ("d2", 3), ("d1.5", None)):
        info = mm.write(r, OUT, safeties=(0.5,), seed=seed)
        t = mm.tension(info["tag"], 0.5, OUT, info)
        t["discs"], t["strength_factor"] = info["discs"], info["cards"]["0.5"]["bar"]["strength_factor"]
        res["strength_seeds"][info["tag"]] = t
        print(info["tag"], t, flush=True)
    RESULTS.write_text(json.dumps(res, indent=1) + "\n")
    glen_seeds(res)
    glen_nu(res)
    glen_damping(res)
    glen_block(res)
    return res


GLEN_SEEDS = (("d", 2), ("d", 3), ("d2", 2))


def glen_seeds(res):
    """The shear test at other lattice seeds (safety 0.5): the seed scatter of A."""
    res.setdefault("glen_seeds", {})
    for r, seed in GLEN_SEEDS:
        info = mm.write(r, OUT, safeties=(0.5,), seed=seed)
        g = mm.shear(info["tag"], 0.5, OUT, info)
        res["glen_seeds"][info["tag"]] = {"n": g["n"], "n_err": g["n_err"],
                                          "A_ratio": g["A"] / g["A_input"],
                                          "A_err_rel": g["A_err_rel"],
                                          "brittle": sum(v["brittle"] for v in g["levels"]),
                                          "loop_s": sum(v["loop_s"] for v in g["levels"])}
        print(info["tag"], res["glen_seeds"][info["tag"]], flush=True)
        RESULTS.write_text(json.dumps(res, indent=1) + "\n")
    return res


def report(res):
    sig = res["ice"]["tensile_strength"]
    print("| case | discs | dt (s) | Y err | nu err | bar strength / sigma_t | n | A / A_in |")
    print("|---|---|---|---|---|---|---|---|")
    for k, c in res["cases"].items():
        m, t, s = c["moduli"], c["tension"], c["shear"]
        print(f"| {k} | {c['discs']} | {c['card']['dt']:.3g} | {m['Y'] / res['ice']['Y'] - 1:+.2%} | "
              f"{m['nu'] - res['ice']['nu']:+.4f} | {t['strength'] / sig:.3f} | "
              f"{s['n']:.2f} ± {s['n_err']:.2f} | {s['A'] / s['A_input']:.3f} ± "
              f"{s['A_err_rel']:.3f} |")
    print()
    for k, t in res.get("strength_seeds", {}).items():
        print(f"strength {k}: {t['strength'] / sig:.3f} (discs {t['discs']}, s_f "
              f"{t['strength_factor']:.3f})")
    for key in ("glen_nu", "glen_damping"):
        for k, g in res.get(key, {}).items():
            print(f"glen factor at {key[5:]} = {k} (kb/ks {g['kb_over_ks']:.3f}): A / A_in = "
                  f"{g['A_ratio']:.3f} +- {g['A_err_rel']:.3f}, n = {g['n']:.2f} +- "
                  f"{g['n_err']:.2f}")
    if "glen_block" in res:
        g = res["glen_block"]
        print(f"card in examples/creep's block (glen_factor {g['glen_factor']:g}): A / A_in = "
              f"{g['A_ratio']:.3f} +- {g['A_err_rel']:.3f}, n = {g['n']:.2f} +- {g['n_err']:.2f}")
    for k, g in res.get("glen_seeds", {}).items():
        print(f"glen {k}: n = {g['n']:.2f} +- {g['n_err']:.2f}, A / A_in = {g['A_ratio']:.3f} "
              f"+- {g['A_err_rel']:.3f}")


def glen_variant(res, key, name, **change):
    """The shear test at d, safety 0.5, glen_factor 1 with other ice inputs (change):
    which of the card's settings make c_1 of examples/creep not transfer?"""
    res.setdefault(key, {})
    ice = dict(mm.ICE, **change)
    out = OUT / f"{key}_{name}"
    info = mm.write("d", out, safeties=(0.5,), glen_factor=1.0, ice=ice)
    g = mm.shear("d", 0.5, out, info)
    c = info["cards"]["0.5"]["periodic"]
    res[key][name] = {"n": g["n"], "n_err": g["n_err"], "A_ratio": g["A"] / g["A_input"],
                      "A_err_rel": g["A_err_rel"], "kb_over_ks": c["kb"] / c["ks"],
                      "brittle": sum(v["brittle"] for v in g["levels"]), **change}
    print(key, name, res[key][name], flush=True)
    RESULTS.write_text(json.dumps(res, indent=1) + "\n")
    return res


def glen_nu(res):
    """The glen factor at nu = 0.2: does examples/creep's c_1 depend on kb/ks?"""
    return glen_variant(res, "glen_nu", "0.2", nu=0.2)


def glen_damping(res):
    """The glen factor at damping 0.5 of critical (examples/creep's s_mu = 6 is about
    half the critical value)."""
    return glen_variant(res, "glen_damping", "0.5", damping=0.5)


def glen_block(res, taus=mm.TAUS, gmax_el=mm.GMAX_EL, glen_factor=1.0):
    """The card in examples/creep's own scene: the 24 x 16 block (spacing 1 m, periodic in
    x, rotating frozen floor row, platen under a constant shear stress; creeplib), ks, kb
    calibrated on a periodic sample of the same lattice family, glen_factor 1; the interior
    rate (creeplib.layer_rates, second half of the run).  Is the glen factor a property of
    the periodic shear test?"""
    import numpy as np
    from creeplib import (Params, a_fixed_n, creep_deck, glen_fit, layer_rates, make_lattice,
                          read_rows)
    from creeplib import write_data as write_block

    from icedem.elastic import jittered_periodic_lattice, write_lattice_data
    from icedem.io import read_log
    from icedem.material import make_card
    from icedem.runtime import run_deck

    d = OUT / "block"
    d.mkdir(parents=True, exist_ok=True)
    p = Params(nx=24, ny=16, seed=1, bed_rotate=True, ramp=0.05)
    lat = make_lattice(p)
    write_block(d / "data.lat", lat)
    write_lattice_data(d / "data.periodic", jittered_periodic_lattice(24, 16, seed=1),
                       density=mm.ICE["rho"])
    card = make_card(d / "data.lat", calibration_lattice=d / "data.periodic",
                     strength_factor="measured", glen_factor=glen_factor, **mm.ICE)
    card.write_include(d / "material.in")
    mu = card.Y / (2.0 * (1.0 + card.nu))
    out = []
    for tau0 in taus:
        rate0 = 2.0 * card.A_effective * tau0 ** 3
        steps = int(round(gmax_el * tau0 / mu / rate0 / card.dt))
        deck = creep_deck(p, lat, tau0, steps, thermo_every=1000, gmax=1.0, rows_every=100)
        a = deck.index("set group all density/disc")
        deck = deck[:a] + deck[deck.index("\n", a) + 1:]
        a, b = deck.index("pair_style icedem/contact"), deck.index("timestep ")
        deck = deck[:a] + "include material.in\n" + deck[deck.index("\n", b) + 1:]
        a = deck.index("fix creep all icedem/creep")
        deck = deck[:a] + deck[deck.index("\n", a) + 1:]
        deck = deck.replace("f_creep[", "f_icedem_creep[")
        r = run_deck(deck, d, name=f"in.block_tau{tau0:g}", log=f"log.block_tau{tau0:g}")
        steps_r, X = read_rows(d / "rows.dat")
        t = steps_r * card.dt
        lr = layer_rates(t, X, 0.5 * t[-1])
        th = read_log(d / f"log.block_tau{tau0:g}").last()
        out.append({"tau": tau0, "rate": lr["interior"], "rate_err": lr["interior_err"],
                    "whole": lr["whole"], "brittle": int(th["v_brittle"][-1]),
                    "loop_s": read_log(r.output).loop_time})
        print("block", out[-1], flush=True)
    tau = np.array([v["tau"] for v in out])
    rate = np.array([v["rate"] for v in out])
    err = np.array([v["rate_err"] for v in out])
    fit, a3 = glen_fit(tau, rate, err), a_fixed_n(tau, rate, err, 3.0)
    res["glen_block"] = {"levels": out, "n": fit["n"], "n_err": fit["n_err"],
                         "A_ratio": a3["A"] / card.A_effective, "A_err_rel": a3["A_err_rel"],
                         "glen_factor": glen_factor, "discs": card.n_discs}
    print("block", {k: v for k, v in res["glen_block"].items() if k != "levels"}, flush=True)
    RESULTS.write_text(json.dumps(res, indent=1) + "\n")
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--report", action="store_true")
    ap.add_argument("--glen-seeds", action="store_true",
                    help="only the shear test at other seeds, added to results.json")
    ap.add_argument("--glen-nu", action="store_true",
                    help="only the glen factor at nu = 0.2 (glen_factor 1), added to results.json")
    ap.add_argument("--glen-damping", action="store_true",
                    help="only the glen factor at damping 0.5 (glen_factor 1)")
    ap.add_argument("--glen-block", action="store_true",
                    help="only the card in examples/creep's block (glen_factor 1)")
    a = ap.parse_args()
    if a.glen_seeds:
        res = glen_seeds(json.loads(RESULTS.read_text()))
    elif a.glen_nu:
        res = glen_nu(json.loads(RESULTS.read_text()))
    elif a.glen_damping:
        res = glen_damping(json.loads(RESULTS.read_text()))
    elif a.glen_block:
        res = glen_block(json.loads(RESULTS.read_text()))
    else:
        res = json.loads(RESULTS.read_text()) if a.report else run()
    report(res)


if __name__ == "__main__":
    main()
