#!/usr/bin/env python
"""Glen's-law benchmark of fix icedem/creep (doc/model.md §3 viscous part, §8).

Runs the constant-shear-stress block of creeplib.py at several stress levels,
measures the steady shear strain rate of each, fits log(rate) vs log(tau)
and writes a table (JSON + text) and a plot.

  python glen.py --m 1                      # nu0 fixed (the physical series)
  python glen.py --m 2 --scaled             # nu0 per level, rate / nu0 (quasi-static)
  python glen.py --m 1 --interior           # + row centres of mass: interior-layer rates and fit
  python glen.py --fastslow                 # brittle vs viscous figure
  python glen.py --report                   # tables + plots from the saved results

Conventions (README.md): simple shear, tau = F / Lx exactly, engineering shear
strain gamma; Glen's tensor form eps_dot_xy = A tau_e^(n-1) tau_xy gives
gamma_dot = 2 eps_dot_xy = 2 A tau^n, so A = (fit prefactor) / 2.
"""

import argparse
import json
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
# the scene library stays with the example it generates (examples/creep)
sys.path.insert(0, str(HERE.parents[1] / "examples" / "creep"))
from creeplib import (Params, a_fixed_n, creep_deck, glen_fit, layer_rates,  # noqa: E402
                      loop_time, make_lattice, rate_deck, read_rows, run_deck, scaled_nu0,
                      steady_rate, thermo_table)

# all results of the study in one file, a dict keyed by run tag (the former
# results/<tag>.json files: m1, interior_m1_s5_bedrot, fastslow, scaling, ...)
RESULTS = HERE / "results.json"


def load_results():
    return json.loads(RESULTS.read_text()) if RESULTS.exists() else {}


def save_result(tag, res):
    d = load_results()
    d[tag] = res
    RESULTS.write_text(json.dumps(dict(sorted(d.items())), indent=1) + "\n")
TAUS = [0.02, 0.032, 0.05, 0.08, 0.125, 0.2]
GMAX = 0.03      # end of the steady window (total shear strain; tertiary creep beyond ~0.05)


DEFAULT_NU0 = {0.0: 0.003, 1.0: 0.3, 2.0: 1.0}


# interior calibration (--interior): layers skipped above the floor / below the platen
SKIPS = [(1, 1), (2, 2)]


def run_level(p, lat, tau, T, workdir, t_start=None, rows=False):
    steps = int(round(T / p.dt))
    every = max(1, steps // 800)
    deck = creep_deck(p, lat, tau, steps, thermo_every=every, gmax=GMAX, rows_every=every if rows else None)
    out = run_deck(deck, workdir, lat)
    th = thermo_table(out)
    t, g = th["v_t"], th["v_gamma"]
    if t_start is None:
        t_start = 5 * p.ramp
    if np.sum(t >= t_start) < 16:         # halted (gamma > GMAX) before a steady window: no rate
        rate, err, halves = float("nan"), float("nan"), [float("nan")] * 2
    else:
        rate, err, halves = steady_rate(t, g, t_start)
    extra = {}
    if rows and np.isfinite(rate):
        st, X = read_rows(Path(workdir) / "rows.dat")
        extra["layers"] = {f"{b}_{tp}": layer_rates(st * p.dt, X, t_start, b, tp) for b, tp in SKIPS}
    return dict(**extra, tau=tau, nu0=p.nu0, m=p.m, T=T, t_end=float(t[-1]), t_start=t_start, rate=rate, err=err,
                halves=halves, gamma_end=float(g[-1]), dilation_end=float(th["v_dy"][-1]),
                creep_breaks=int(th["f_creep[1]"][-1]), created=int(th["f_creep[2]"][-1]),
                brittle=int(th["v_brittle"][-1]), beams_end=int(th["c_beams[3]"][-1]),
                beams_start=int(th["c_beams[3]"][0]),
                loop_s=loop_time(out), steps=steps, workdir=str(workdir),
                **({"bed_move_max": float(th["c_bedmove"].max()), "bed_phi_end": float(th["c_bedphi"][-1])}
                   if p.bed_rotate else {}))


def series(m, scaled, taus, T, nu0=None, nu_target=0.005, workers=2, tag=None, rate=None,
           cnew=None, nx=None, ny=None, rows=False, bed_rotate=False, seed=None, reuse=()):
    """reuse: stored rows (results.json rows of other series) taken instead of a run where
    tau, nu0, m, T and the run's settings agree (and, with rows, the row data exist)."""
    kw = {}
    if seed is not None:
        kw["seed"] = seed
    if bed_rotate:
        kw["bed_rotate"] = True
    if rate is not None:
        kw["rate"] = rate
    if cnew is not None:
        kw["cnew"] = cnew
    if nx is not None:
        kw["nx"] = nx
    if ny is not None:
        kw["ny"] = ny
    base = Params(m=m, **kw)
    lat = make_lattice(base)
    tag = tag or (f"m{m:g}" + ("_scaled" if scaled else ""))
    jobs = []
    for tau in taus:
        if scaled:
            # same mean event rate nu_target at every level (quasi-static time rescaling)
            nu0_l = scaled_nu0(tau, m, nu_target)
        else:
            nu0_l = DEFAULT_NU0[m] if nu0 is None else nu0
        p = Params(m=m, nu0=float(f"{nu0_l:.6g}"), **kw)
        jobs.append((p, tau))

    def one(job):
        p, tau = job
        for r in reuse:
            if (r["tau"] == tau and r["nu0"] == p.nu0 and r["m"] == p.m and r["T"] == T
                    and (not rows or "layers" in r)):
                print(f"tau {tau:g}: reusing the stored run {r['workdir']}")
                return r
        return run_level(p, lat, tau, T, HERE / "runs" / tag / f"tau{tau:g}", rows=rows)

    t0 = time.time()
    want_rows = rows
    with ThreadPoolExecutor(workers) as ex:
        rows = list(ex.map(one, jobs))
    wall = time.time() - t0
    ok = [r for r in rows if np.isfinite(r["rate"])]        # levels halted before a steady window: no rate
    tau = np.array([r["tau"] for r in ok])
    y = np.array([r["rate"] / (r["nu0"] if scaled else 1.0) for r in ok])
    e = np.array([r["err"] / (r["nu0"] if scaled else 1.0) for r in ok])
    fit = glen_fit(tau, y, e) if len(ok) >= 2 else None
    res = dict(tag=tag, m=m, scaled=scaled, rows=rows, fit=fit, wall_s=wall, nu_target=nu_target if scaled else None,
               lattice=dict(n=len(lat["x"]), beams=len(lat["bonds"]), Lx=lat["Lx"], H=lat["H"]),
               params={k: v for k, v in vars(base).items() if k not in ("nu0", "extra")})
    if want_rows:
        res["interior"] = interior_fits(res)
    save_result(tag, res)
    print_series(res)
    if want_rows:
        print_interior(res)
    return res


def interior_fits(res):
    """Glen fits (free n, and n = 3 fixed: A of gamma_dot = 2 A tau^3) of the whole-block
    rates and of the interior-layer rates of each skip choice."""
    tau = np.array([r["tau"] for r in res["rows"]])
    # scaled series: rate / nu0 (the quantity fitted there)
    div = np.array([r["nu0"] if res.get("scaled") else 1.0 for r in res["rows"]])
    out = {}
    sets = {"whole": (np.array([r["rate"] for r in res["rows"]]) / div,
                      np.array([r["err"] for r in res["rows"]]) / div)}
    for key in res["rows"][0]["layers"]:
        sets[key] = (np.array([r["layers"][key]["interior"] for r in res["rows"]]) / div,
                     np.array([r["layers"][key]["interior_err"] for r in res["rows"]]) / div)
    for key, (y, e) in sets.items():
        f = glen_fit(tau, y, e)
        out[key] = dict(n=f["n"], n_err=f["n_err"], prefactor=f["A"], A_free=f["A"] / 2,
                        chi2=f["chi2"], dof=f["dof"], **{"A3": a_fixed_n(tau, y, e)["A"],
                                                         "A3_err_rel": a_fixed_n(tau, y, e)["A_err_rel"]})
    return out


def print_interior(res):
    print("# per-layer rates / whole-block rate (layer 1 = above the frozen floor, last = below the platen)")
    for r in res["rows"]:
        lay = np.array(r["layers"]["1_1"]["layer"]) / r["rate"]
        print(f"tau {r['tau']:6.3g}: " + " ".join(f"{v:4.2f}" for v in lay))
    print(f"{'tau':>6} {'whole':>11} {'+-':>9} " + " ".join(
        f"{'int' + k:>11} {'+-':>9} {'ratio':>6}" for k in res["rows"][0]["layers"]))
    for r in res["rows"]:
        line = f"{r['tau']:6.3g} {r['rate']:11.4e} {r['err']:9.2e} "
        for k, L in r["layers"].items():
            line += f"{L['interior']:11.4e} {L['interior_err']:9.2e} {L['interior'] / r['rate']:6.3f} "
        print(line)
    for k, f in res["interior"].items():
        print(f"{k:>6}: n = {f['n']:.3f} +- {f['n_err']:.3f}, gamma_dot = {f['prefactor']:.4g} tau^n "
              f"(chi2 {f['chi2']:.1f}/{f['dof']}); n = 3 fixed: A = {f['A3']:.5f} (+- {100 * f['A3_err_rel']:.1f} %)")


def print_series(res):
    scaled = res["scaled"]
    print(f"# {res['tag']}: m = {res['m']:g}, {'rate/nu0' if scaled else 'rate'}, "
          f"wall {res['wall_s']:.0f} s")
    print(f"{'tau':>6} {'nu0':>10} {'gdot':>11} {'+-':>9} {'halves':>23} {'creep':>7} "
          f"{'brit':>5} {'gamma':>8} {'loop_s':>7}")
    for r in res["rows"]:
        print(f"{r['tau']:6.3g} {r['nu0']:10.4g} {r['rate']:11.4e} {r['err']:9.2e} "
              f"{r['halves'][0]:11.3e} {r['halves'][1]:11.3e} {r['creep_breaks']:7d} "
              f"{r['brittle']:5d} {r['gamma_end']:8.4f} {r['loop_s']:7.1f}")
    f = res["fit"]
    if f is not None:
        print(f"n = {f['n']:.3f} +- {f['n_err']:.3f}   prefactor = {f['A']:.4g}   "
              f"chi2/dof = {f['chi2']:.1f}/{f['dof']}")


# ----------------------------------------------------------------------------
# Glen over two decades of stress on a 1e4-disc block (issue 16, item 2; --decades)

DEC_NX, DEC_NY = 128, 80                 # 10 240 discs
# stresses: 2.5 decades, factor sqrt(10) apart; two windows of two decades are fitted (DEC_WINDOWS)
DEC_TAUS = [0.00079, 0.0025, 0.0079, 0.025, 0.079, 0.25]
DEC_WINDOWS = {"main": (0.0025, 0.25), "low": (0.00079, 0.079)}
DEC_TOP = [0.32, 0.4, 0.5, 0.63]         # above the range (m = 1 only): where the rate leaves the law
DEC_T = 300.0                            # run time per level (steady window t = 100 .. 300 or to gamma = GMAX)
DEC_NU = 0.005                           # mean event rate per beam at every level (scaled nu0)
DEC_TOL = 0.1                            # PASS: |n - (2m + 1)| <= DEC_TOL and its standard error <= DEC_TOL
DEC_DEPART = 0.10                        # the range ends where |rate / law - 1| > 10 %
DEC_BRITTLE = 0.01                       # ... or brittle breaks exceed 1 % of the creep breaks


def decades(m, nx=DEC_NX, ny=DEC_NY, taus=DEC_TAUS, top=None, T=DEC_T, nu_target=DEC_NU, tag=None):
    """Glen's law over two decades of stress on an nx x ny block (issue 16 item 2), scaled
    nu0 at every level (mean event rate nu_target; with one nu0 the event rate would span
    2m x 2.5 decades), rate / nu0 fitted.  Row centres of mass are written (interior-layer
    rates).  top: stresses above the range (no rows), where the rate leaves the law.  Levels
    already stored under the same tag (same tau, nu0, T, block) are reused, not rerun.
    Stores results.json[decades_m<M>] (and [..._top]); analysis and PASS/FAIL lines in
    decades_analysis."""
    tag = tag or f"decades_m{m:g}"
    old = load_results()
    reuse = [r for k in (tag, tag + "_top") if k in old and old[k]["params"]["nx"] == nx
             and old[k]["params"]["ny"] == ny for r in old[k]["rows"]]
    res = series(m, True, taus, T, nu_target=nu_target, workers=1, tag=tag, nx=nx, ny=ny, rows=True,
                 reuse=reuse)
    if top:
        series(m, True, top, T, nu_target=nu_target, workers=1, tag=tag + "_top", nx=nx, ny=ny,
               reuse=reuse + res["rows"])
    return decades_analysis(tag)


def decades_analysis(tag):
    """Fits of rate / nu0 over the windows DEC_WINDOWS (whole block and interior layers 1_1),
    brittle fraction per level, the levels above the range against the "low" window's law,
    PASS/FAIL lines; stored into results.json[tag]."""
    d = load_results()
    res = d[tag]
    m = res["m"]
    want = 2 * m + 1
    rows = sorted(res["rows"], key=lambda r: r["tau"])
    res["rows"] = rows
    res["interior"] = interior_fits(res)
    windows, checks = {}, {}
    for name, (lo, hi) in DEC_WINDOWS.items():
        sel = [r for r in rows if lo * (1 - 1e-9) <= r["tau"] <= hi * (1 + 1e-9)]
        if len(sel) < 3 or abs(sel[0]["tau"] / lo - 1) > 1e-6 or abs(sel[-1]["tau"] / hi - 1) > 1e-6:
            continue            # window not covered by the levels run
        tau = np.array([r["tau"] for r in sel])
        y = np.array([r["rate"] / r["nu0"] for r in sel])
        e = np.array([r["err"] / r["nu0"] for r in sel])
        f = glen_fit(tau, y, e)
        yi = np.array([r["layers"]["1_1"]["interior"] / r["nu0"] for r in sel])
        ei = np.array([r["layers"]["1_1"]["interior_err"] / r["nu0"] for r in sel])
        fi = glen_fit(tau, yi, ei)
        bf = [r["brittle"] / max(1, r["creep_breaks"]) for r in sel]
        windows[name] = dict(taus=tau.tolist(), span=float(tau.max() / tau.min()), fit=f, fit_interior=fi,
                             brittle=[r["brittle"] for r in sel], brittle_fraction=bf,
                             residuals=(y / (f["A"] * tau ** f["n"]) - 1).tolist())
        checks[f"n_{name}"] = dict(
            ok=bool(abs(f["n"] - want) <= DEC_TOL and f["n_err"] <= DEC_TOL
                    and tau.max() / tau.min() >= 100 * (1 - 1e-6)),
            text=(f"window {lo:g} .. {hi:g} ({tau.max() / tau.min():.0f}x, {len(sel)} levels): n = {f['n']:.3f} "
                  f"+- {f['n_err']:.3f} (want {want:g} +- {DEC_TOL}; chi2 {f['chi2']:.1f}/{f['dof']}); interior "
                  f"layers n = {fi['n']:.3f} +- {fi['n_err']:.3f}; brittle breaks {sum(windows[name]['brittle'])} "
                  f"(max {100 * max(bf):.2f} % of the creep breaks of a level)"))
    res["windows"] = windows
    first_brittle = next((r["tau"] for r in rows if r["brittle"] > 0), None)
    law = (windows.get("low") or windows["main"])["fit"]
    ends = []
    top = d.get(tag + "_top")
    above = sorted(top["rows"], key=lambda r: r["tau"]) if top else []
    for r in [r for r in rows if r["tau"] > DEC_WINDOWS["low"][1]] + above:
        pred = law["A"] * r["tau"] ** law["n"]
        dep = r["rate"] / r["nu0"] / pred - 1 if np.isfinite(r["rate"]) else float("nan")
        ends.append(dict(tau=r["tau"], departure=float(dep), brittle=r["brittle"],
                         brittle_fraction=r["brittle"] / max(1, r["creep_breaks"]), t_end=r["t_end"],
                         gamma_end=r["gamma_end"], halves=r["halves"], rate=r["rate"], nu0=r["nu0"]))
    end_dep = next((e["tau"] for e in ends if not np.isfinite(e["departure"]) or abs(e["departure"]) > DEC_DEPART),
                   None)
    end_brit = next((e["tau"] for e in ends if e["brittle_fraction"] > DEC_BRITTLE), None)
    res["end"] = dict(levels=ends, first_brittle=first_brittle, end_departure=end_dep, end_brittle=end_brit,
                      rule=f"|rate / law(low window) - 1| > {DEC_DEPART}; brittle breaks > {DEC_BRITTLE} "
                           "of the creep breaks")
    res["checks"] = checks
    d[tag] = res
    RESULTS.write_text(json.dumps(dict(sorted(d.items())), indent=1) + "\n")
    print_decades(res)
    return res


def plot_decades(results, out):
    """glen_decades.png: rate / nu0 against tau for each decades series (filled: the range,
    open: above it; brittle-failed levels at the top without a rate are left out), with the
    main-window fit."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    top = load_results()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for res, mk in zip(results, "osd"):
        tau = np.array([r["tau"] for r in res["rows"]])
        y = np.array([r["rate"] / r["nu0"] for r in res["rows"]])
        f = res["windows"]["main"]["fit"]
        h = ax.plot(tau, y, mk, ms=5, label=f"m = {res['m']:g}: n = {f['n']:.3f} ± {f['n_err']:.3f} (0.0025–0.25)")
        tt = np.geomspace(tau.min(), tau.max(), 50)
        ax.plot(tt, f["A"] * tt ** f["n"], "-", lw=0.8, color=h[0].get_color())
        t2 = top.get(res["tag"] + "_top")
        if t2:
            ok = [r for r in t2["rows"] if np.isfinite(r["rate"])]
            ax.plot([r["tau"] for r in ok], [r["rate"] / r["nu0"] for r in ok], mk, mfc="none",
                    color=h[0].get_color(), ms=5)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"shear stress $\tau$")
    ax.set_ylabel(r"$\dot\gamma/\nu_0$ (scaled $\nu_0$, 10 240 discs)")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def print_decades(res):
    m = res["m"]
    print(f"# Glen over two decades: m = {m:g}, {res['lattice']['n']} discs, scaled nu0 (mean event rate "
          f"{res.get('nu_target') or DEC_NU} per beam), rate/nu0 fitted")
    for r in res["rows"]:
        print(f"  tau {r['tau']:7.5g}: rate/nu0 {r['rate'] / r['nu0']:.4e} +- {100 * r['err'] / r['rate']:.2f} %, "
              f"creep breaks {r['creep_breaks']}, brittle {r['brittle']}, t_end {r['t_end']:.0f}, "
              f"gamma_end {r['gamma_end']:.4f}, loop {r['loop_s']:.0f} s")
    e = res["end"]
    for lv in e["levels"]:
        print(f"  tau {lv['tau']:g}: rate / law(low window) - 1 = {100 * lv['departure']:+.1f} %, brittle "
              f"{lv['brittle']} ({100 * lv['brittle_fraction']:.1f} % of the creep breaks), t_end {lv['t_end']:.0f}")
    print(f"  first brittle break at tau = {e['first_brittle']}; brittle > {100 * DEC_BRITTLE:g} % of the events "
          f"from tau = {e['end_brittle']}; rate off the law by > {100 * DEC_DEPART:g} % from tau = {e['end_departure']}")
    for k, c in res["checks"].items():
        print(f"{'PASS' if c['ok'] else 'FAIL'} decades m={m:g} {k}: {c['text']}")


FASTSLOW = [("fast", 5e-3, 0.04), ("medium", 1e-3, 0.04), ("slow", 1e-5, 0.03)]


def fastslow(m=1.0, workers=2, only=None):
    """Constant shear-rate loading (top row moved at gamma_dot H), creep on (m = 1,
    the same nu0 and creation as the Glen series) in all cases."""
    p = Params(m=m, nu0=DEFAULT_NU0[m])
    lat = make_lattice(p)
    cases = [c for c in FASTSLOW if only is None or c[0] in only]

    def one(c):
        name, rate, strain = c
        deck, steps = rate_deck(p, lat, rate, strain, thermo_every=max(1, int(strain / rate / p.dt) // 300))
        out = run_deck(deck, HERE / "runs" / "fastslow" / name, lat)
        th = thermo_table(out)
        return dict(name=name, rate=rate, gamma=th["v_gamma"].tolist(), tau=th["v_tau"].tolist(),
                    t=th["v_t"].tolist(), brittle=th["v_brittle"].tolist(),
                    creep=th["f_creep[1]"].tolist(), created=th["f_creep[2]"].tolist(),
                    loop_s=loop_time(out))

    with ThreadPoolExecutor(workers) as ex:
        rows = list(ex.map(one, cases))
    old = load_results().get("fastslow")
    if only is not None and old is not None:     # keep the cases not rerun
        keep = [r for r in old["rows"] if r["name"] not in only]
        rows = sorted(keep + rows, key=lambda r: -r["rate"])
    res = dict(m=m, nu0=p.nu0, rows=rows)
    save_result("fastslow", res)
    for r in rows:
        tau = np.array(r["tau"])
        k = int(np.argmax(tau))
        print(f"{r['name']}: rate {r['rate']:g}, peak tau {tau[k]:.3f} at gamma {r['gamma'][k]:.4f}, "
              f"final tau {np.mean(tau[-20:]):.3f}, brittle breaks {r['brittle'][-1]:.0f}, "
              f"creep breaks {r['creep'][-1]:.0f}, created {r['created'][-1]:.0f}, loop {r['loop_s']:.1f} s")
    return res


G_ICE = 9.0e9 / (2 * (1 + 0.3))    # Pa, shear modulus of ice (Y = 9 GPa, nu = 0.3, doc/model.md §8)
RHO_ICE = 917.0                     # kg/m^3
A_ICE = 3.5e-25                     # Pa^-3 s^-1 at -10 C (Glen tensor form)
A_PHYS = 1.0                        # m: physical disc spacing of the mapping


def scaling(res):
    """Map the simulation to ice: stress unit S (Pa) from the shear modulus,
    time unit t_u (s) from the shear-wave speed with spacing a = A_PHYS m.

    mu_sim: slope of the medium constant-rate run (results/fastslow.json).  Returns a dict with the
    Glen factor A (tensor form, n fixed to 3 and fitted n) in simulation and SI
    units, the acceleration A_sim / A_ice and the dimensionless
    c_m = 2 A mu^(2m+1) (E_c/k_s)^m / nu0 (A = c_m nu0 (k_s/E_c)^m / (2 mu^(2m+1)))."""
    p = Params(**{k: v for k, v in res["params"].items() if k in Params.__dataclass_fields__})
    lat = make_lattice(p)
    # shear modulus: slope of tau(gamma) of the medium-rate run (gamma_dot = 1e-3: creep has little
    # time to act there) between gamma = 0.002 and 0.008
    fs = load_results()["fastslow"]
    fast = [r for r in fs["rows"] if r["name"] == "medium"][0]
    g, tt = np.array(fast["gamma"]), np.array(fast["tau"])
    sel = (g >= 0.002) & (g <= 0.008)
    mu = float(np.polyfit(g[sel], tt[sel], 1)[0])
    mus = [mu]
    mass = float(np.sum(np.pi * lat["r"] ** 2))
    rho_a = mass / (lat["Lx"] * lat["H"])
    c_sim = np.sqrt(mu / rho_a)
    c_ice = np.sqrt(G_ICE / RHO_ICE)
    S = G_ICE / mu
    t_u = A_PHYS * c_sim / c_ice
    tau = np.array([r["tau"] for r in res["rows"]])
    y = np.array([r["rate"] for r in res["rows"]])
    e = np.array([r["err"] for r in res["rows"]])
    w = (y / e) ** 2
    pref3 = float(np.exp(np.sum(w * (np.log(y) - 3 * np.log(tau))) / np.sum(w)))
    A3_sim = pref3 / 2                     # gamma_dot = 2 A tau^3
    A3_si = A3_sim / (S ** 3 * t_u)
    nu0 = res["rows"][0]["nu0"]
    m = res["m"]
    c_m = 2 * A3_sim * mu ** (2 * m + 1) * (p.Ec / p.ks) ** m / nu0 if m == 1 else None
    return dict(mu_sim=mu, mu_spread=float(np.std(mus)), rho_a=rho_a, c_sim=float(c_sim),
                c_ice=float(c_ice), S_Pa=S, t_u_s=t_u, A3_sim=A3_sim, A3_si=A3_si,
                accel=A3_si / A_ICE, c1=c_m, nu0=nu0,
                nu0_real_per_s=nu0 / t_u / (A3_si / A_ICE))


def plot_glen(results, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for res, mk in zip(results, "osd^v<>"):
        tau = np.array([r["tau"] for r in res["rows"]])
        div = np.array([r["nu0"] if res["scaled"] else 1.0 for r in res["rows"]])
        y = np.array([r["rate"] for r in res["rows"]]) / div
        e = np.array([r["err"] for r in res["rows"]]) / div
        f = res["fit"]
        lab = (f"m={res['m']:g}{' (rate/nu0)' if res['scaled'] else ''}: "
               f"n={f['n']:.2f}±{f['n_err']:.2f}")
        h = ax.errorbar(tau, y, yerr=e, fmt=mk, ms=5, capsize=2, label=lab)
        tt = np.geomspace(tau.min(), tau.max(), 50)
        ax.plot(tt, f["A"] * tt ** f["n"], "-", color=h[0].get_color(), lw=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"shear stress $\tau$ (units of $k_s$/a)")
    ax.set_ylabel(r"steady shear rate $\dot\gamma$ (or $\dot\gamma/\nu_0$)")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def plot_fastslow(res, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for r in res["rows"]:
        g, tau = np.array(r["gamma"]), np.array(r["tau"])
        lab = (f"{r['name']}: $\\dot\\gamma$={r['rate']:g}, brittle {r['brittle'][-1]:.0f}, "
               f"creep {r['creep'][-1]:.0f}")
        a1.plot(g, tau, label=lab)
        a2.plot(g, np.array(r["brittle"]), label=f"{r['name']} brittle")
        a2.plot(g, np.array(r["creep"]), "--", label=f"{r['name']} creep")
    a1.set_xlabel(r"shear strain $\gamma$")
    a1.set_ylabel(r"shear stress $\tau$")
    a1.legend(fontsize=8)
    a2.set_xlabel(r"shear strain $\gamma$")
    a2.set_ylabel("beams broken (cumulative)")
    a2.set_yscale("symlog")
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--m", type=float, default=1.0)
    ap.add_argument("--scaled", action="store_true", help="nu0 per level, fit rate/nu0")
    ap.add_argument("--nu0", type=float, default=None)
    ap.add_argument("--T", type=float, default=4000.0, help="run time per level")
    ap.add_argument("--taus", type=str, default=",".join(map(str, TAUS)))
    ap.add_argument("--rate", type=float, default=None, help="creation rate")
    ap.add_argument("--cnew", type=float, default=None)
    ap.add_argument("--tag", type=str, default=None)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--fastslow", action="store_true")
    ap.add_argument("--only", type=str, default=None, help="fastslow: rerun only these cases")
    ap.add_argument("--interior", action="store_true",
                    help="also write row centres of mass and fit the interior layers' rates "
                         "(results.json key interior_m<M>[_ny<NY>])")
    ap.add_argument("--ny", type=int, default=None, help="rows of the block (default 16)")
    ap.add_argument("--nx", type=int, default=None, help="discs per row (default 24); tag suffix _nx<NX>")
    ap.add_argument("--bed-rotate", action="store_true",
                    help="floor row: positions fixed, rotation free (creeplib.bed_lines); "
                         "tag suffix _bedrot")
    ap.add_argument("--seed", type=int, default=None, help="lattice seed (default 1); tag suffix _s<SEED>")
    ap.add_argument("--report", action="store_true")
    ap.add_argument("--decades", action="store_true",
                    help="Glen over two decades of stress on a 128 x 80 block (scaled nu0; with --m 1 also the "
                         "levels above the range); results.json[decades_m<M>]")
    a = ap.parse_args()
    if a.decades and a.report:
        res = [decades_analysis(k) for k in sorted(k for k in load_results()
                                                   if k.startswith("decades_m") and not k.endswith("_top"))]
        plot_decades(res, HERE / "glen_decades.png")
        return
    if a.decades:
        # m = 0, 2: the main window only (no level below it, no levels above the range)
        dtaus = DEC_TAUS if a.m == 1 else DEC_TAUS[1:]
        if a.taus != ",".join(map(str, TAUS)):
            dtaus = [float(v) for v in a.taus.split(",")]
        decades(a.m, top=DEC_TOP if a.m == 1 else None, taus=dtaus,
                **({"T": a.T} if a.T != 4000.0 else {}),
                **({"nx": a.nx} if a.nx else {}), **({"ny": a.ny} if a.ny else {}),
                **({"tag": a.tag} if a.tag else {}))
        return
    if a.fastslow:
        res = fastslow(workers=a.workers, only=a.only.split(",") if a.only else None)
        plot_fastslow(res, HERE / "fastslow.png")
        return
    if a.report:
        allres = load_results()
        results = [allres[k] for k in sorted(allres) if k.startswith("m")]
        for r in results:
            print_series(r)
        for k in sorted(k for k in allres if k.startswith("interior_")):
            r = allres[k]
            print_series(r)
            print_interior(r)
        plot_glen(results, HERE / "glen.png")
        m1 = [r for r in results if r["tag"] == "m1"]
        if m1:
            sc = scaling(m1[0])
            save_result("scaling", sc)
            for k, v in sc.items():
                print(f"{k:>16} = {v:.4g}" if v is not None else f"{k:>16} = -")
        if "fastslow" in allres:
            plot_fastslow(allres["fastslow"], HERE / "fastslow.png")
        return
    taus = [float(s) for s in a.taus.split(",")]
    tag = a.tag
    if a.interior and tag is None:
        tag = (f"interior_m{a.m:g}" + (f"_ny{a.ny}" if a.ny else "") + (f"_nx{a.nx}" if a.nx else "")
               + (f"_s{a.seed}" if a.seed not in (None, 1) else "") + ("_bedrot" if a.bed_rotate else ""))
    series(a.m, a.scaled, taus, a.T, nu0=a.nu0, workers=a.workers, tag=tag, rate=a.rate,
           cnew=a.cnew, nx=a.nx, ny=a.ny, rows=a.interior, bed_rotate=a.bed_rotate, seed=a.seed)


if __name__ == "__main__":
    main()
