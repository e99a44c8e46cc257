"""Slab-on-a-slope creep benchmark: runs and the profile plot.

    python slab.py --ny 16              # one slab (results.json key slab_ny16, runs/ny16/)
    python slab.py --report             # slab_profile.png from all results in results.json
    python slab.py --interior           # compare every slab result with the interior-layer
                                        # calibration of studies/creep-glen (glen.py --interior),
                                        # store it in the JSON, print the tables, plot
    python slab.py --ny 48 --seed 2 --bed-rotate   # variants: lattice seed, rotating bed row
    python slab.py --variants           # bed condition x seeds: per-seed and seed-averaged
                                        # deviations (results.json key variants)
    python slab.py --seeds              # N = 47, rotating bed: seed-averaged profile vs Nye for
                                        # the seed-averaged A, bootstrap over slab and
                                        # calibration seeds (results.json key seeds)

All numbers go into one file, results.json: a dict keyed by the former per-run
file stems (slab_ny48_s2_bedrot, variants, seeds, ...).  The interior calibrations
are read from studies/creep-glen/results.json.

See README.md; the scene and the analysis are in examples/slab/slablib.py.
"""

import argparse
import fnmatch
import json
import shutil
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
# the scene library stays with the example it generates (examples/slab)
sys.path.insert(0, str(HERE.parents[1] / "examples" / "slab"))
from slablib import Slab, analyse, compare_interior, deviations, interior_calibration, run  # noqa: E402

RESULTS = HERE / "results.json"
CREEP_RESULTS = HERE.parent / "creep-glen" / "results.json"


def load_results(path=RESULTS):
    return json.loads(Path(path).read_text()) if Path(path).exists() else {}


def save_results(d):
    RESULTS.write_text(json.dumps(dict(sorted(d.items())), indent=1) + "\n")


def save_result(key, res):
    d = load_results()
    d[key] = res
    save_results(d)


def matching(d, pattern):
    """(key, value) of the results whose key matches the glob pattern, sorted by key."""
    return [(k, d[k]) for k in sorted(d) if fnmatch.fnmatchcase(k, pattern)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nx", type=int, default=24)
    ap.add_argument("--ny", type=int, default=16, help="rows including the frozen bed row")
    ap.add_argument("--tau-b", type=float, default=0.1)
    ap.add_argument("--T", type=float, default=4000.0)
    ap.add_argument("--t0", type=float, default=200.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--bed-rotate", action="store_true",
                    help="bed row: positions fixed, rotation free (tag suffix _bedrot)")
    ap.add_argument("--sub-rows", type=int, default=0,
                    help="elastic bed: rows of the same lattice below the bed row (slablib.Slab.sub_rows; "
                         "tag suffix _bedsub<B>)")
    ap.add_argument("--variants", action="store_true",
                    help="tables of the bed-condition and seed variants (no runs)")
    ap.add_argument("--report", action="store_true", help="only plot the stored results")
    ap.add_argument("--interior", action="store_true",
                    help="re-analyse the stored results against the interior calibration (no runs)")
    ap.add_argument("--seeds", action="store_true",
                    help="seed statistics with a bootstrap over slab and calibration seeds (no runs)")
    ap.add_argument("--nboot", type=int, default=20000, help="bootstrap resamples (--seeds)")
    ap.add_argument("--sub-tether", type=float, default=0.0,
                    help="with --sub-rows: the substrate creeps too, its discs held by springs of this "
                         "stiffness (tag suffix t<K>)")
    ap.add_argument("--rough-bed", action="store_true",
                    help="the bed row keeps its y jitter, not flat (tag suffix r)")
    ap.add_argument("--reanalyse", type=str, default=None, metavar="TAG",
                    help="analyse the stored run runs/TAG again (results.json[slab_TAG]; no run)")
    ap.add_argument("--bed-variant", type=str, default=None, metavar="SUFFIX",
                    help="with --bed-substrate: the variant's tag suffix (bedsub4, bedsub4t100, bedsub4r, "
                         "bedrotr; default bedsub<SUB>)")
    ap.add_argument("--bed-substrate", action="store_true",
                    help="elastic bed (--sub-rows runs) against the rotating bed, paired by seed (no runs; "
                         "results.json[bedsub<SUB>], SUB from --sub-rows, default 4)")
    a = ap.parse_args()
    if a.seeds:
        seed_statistics(ny=a.ny if a.ny != 16 else 48, nboot=a.nboot)
        return
    if a.reanalyse:
        key = f"slab_{a.reanalyse}"
        old = load_results()[key]
        s = Slab(**old["slab"])
        res, _ = analyse(s, HERE / "runs" / a.reanalyse)
        res["wall_s"] = old["wall_s"]
        save_result(key, res)
        print(f"{a.reanalyse}: reanalysed, u_s/Nye(A_cal) = {res['surface_ratio_cal']:.3f}")
        return
    if a.bed_substrate:
        bed_substrate(ny=a.ny if a.ny != 16 else 48, sub=a.sub_rows or 4, nboot=a.nboot, suffix=a.bed_variant)
        return
    if a.variants:
        variants()
        return
    if a.interior:
        interior()
        report()
        return
    if not a.report:
        s = Slab(nx=a.nx, ny=a.ny, tau_b=a.tau_b, T=a.T, t0=a.t0, seed=a.seed, bed_rotate=a.bed_rotate,
                 sub_rows=a.sub_rows, sub_tether=a.sub_tether, rough_bed=a.rough_bed)
        tag = (f"ny{a.ny}" + (f"_nx{a.nx}" if a.nx != 24 else "") + (f"_s{a.seed}" if a.seed != 1 else "")
               + ("_bedrot" if a.bed_rotate else "") + (f"_bedsub{a.sub_rows}" if a.sub_rows else "") + (f"t{a.sub_tether:g}" if a.sub_tether else "") + ("r" if a.rough_bed else ""))
        wd = HERE / "runs" / tag
        res, _ = run(s, wd)
        save_result(f"slab_{tag}", res)
        print(f"{tag}: max |u - Nye(A_cal)|/u_s = {res['dev_cal']:.3f}, u_s/Nye = {res['surface_ratio_cal']:.3f}, "
              f"fit n = {res['fit']['n']:.2f} A = {res['fit']['A']:.3g}, shape dev n=3 {res['shape_dev_n3']:.3f} n=1 {res['shape_dev_n1']:.3f} (dev {res['dev_fit']:.3f}), "
              f"loop {res['loop_s']:.0f} s")
    report()


def main_series(d=None):
    """The main series: lattice seed 1, 24 discs wide, frozen bed row (keys slab_ny<NY>)."""
    d = load_results() if d is None else d
    return sorted(((k, r) for k, r in matching(d, "slab_ny*") if k[len("slab_ny"):].isdigit()),
                  key=lambda kr: kr[1]["ny"])


def _seed(key):
    return int(key.split("_s")[1].split("_")[0])
CAL_SEED = 1          # lattice seed of the main calibration block (examples/creep)


def calibrations():
    """Interior calibrations (examples/creep, glen.py --interior, 16-row block, skip 1_1):
    "frozen" (interior_m1.json, lattice seed 1), "rot" (interior_m1_bedrot.json, bed row
    rotating, seed 1), and "rot_avg": the mean of A (n = 3) and of the floor-layer factors
    f1(tau) over all rotating-bed calibration blocks found (seeds 1 and
    interior_m1_s<SEED>_bedrot.json), with the seed-to-seed standard deviation of A;
    "rot_nx48": a 48-disc-wide block (interior_m1_nx48_bedrot.json, seed 1, rotating bed)."""
    creep = load_results(CREEP_RESULTS)
    cals = {"frozen": interior_calibration(creep["interior_m1"])}
    rot = creep.get("interior_m1_bedrot")
    if rot is not None:
        cals["rot"] = interior_calibration(rot)
        more = matching(creep, "interior_m1_s*_bedrot")
        if more:
            cs = [cals["rot"]] + [interior_calibration(r) for _, r in more]
            A = np.array([c["A3"] for c in cs])
            cals["rot_avg"] = dict(cs[0], A3=float(A.mean()), A3_each=A.tolist(),
                                   A3_sd_rel=float(A.std(ddof=1) / A.mean()),
                                   f1=np.mean([c["f1"] for c in cs], axis=0).tolist(),
                                   f2=np.mean([c["f2"] for c in cs], axis=0).tolist(),
                                   f1_each=[c["f1"] for c in cs],
                                   seeds=[CAL_SEED] + [_seed(k) for k, _ in more])
    wide = creep.get("interior_m1_nx48_bedrot")
    if wide is not None:          # 48 discs per row, seed 1, rotating bed
        cals["rot_nx48"] = interior_calibration(wide)
    return cals


def variants():
    """All stored runs grouped by (ny, nx, bed condition), each compared with the interior
    calibrations of the same bed condition (calibrations()).  Per seed: u_s / Nye, max dev
    (row), basal-layer rate / interior law.  Seed average: the mean of the measured profiles
    u_k over the seeds compared with the mean of the per-seed predictions (each seed has its
    own row masses), max_k |<u>_k - <u_Nye>_k| / <u>_s, over all seeds and over the seeds
    other than the calibration's (CAL_SEED: that slab shares its lowest lattice layers with
    the calibration block); seed scatter: standard deviation over the seeds of u_s / Nye
    and of the per-seed max dev."""
    cals = calibrations()
    for k, c in cals.items():
        extra = (f"; seeds {c['seeds']}: A = {', '.join(f'{v:.5f}' for v in c['A3_each'])}, "
                 f"sd {100 * c['A3_sd_rel']:.1f} %") if "A3_each" in c else ""
        print(f"calibration {k}: A = {c['A3']:.5f} (n = 3) +- {100 * c['A3_err_rel']:.1f} %, "
              f"free fit {c['prefactor']:.4g} tau^{c['n']:.3f}, "
              f"f1(tau) = {', '.join(f'{v:.2f}' for v in c['f1'])}{extra}")
    groups = {}
    for _, r in matching(load_results(), "slab_ny*"):
        bed = ("rough" if r["slab"].get("rough_bed", False) else "sub" if r["slab"].get("sub_rows", 0) else
               "rot" if r["slab"].get("bed_rotate", False) else "frozen")
        if bed in cals:
            groups.setdefault((r["ny"], r["nx"], bed), []).append(r)
    out = []
    print("| N | nx | bed | seed | calibration | u_s / Nye | max dev (row) | rms | basal rate / interior law "
          "| f1 (cal) | + floor layer: u_s / Nye | max dev (row) | bed disc max displacement |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (ny, nx, bed), rs in sorted(groups.items()):
        rs.sort(key=lambda r: r["slab"]["seed"])
        for ck in [k for k in cals if k.split("_")[0] == bed]:
            cal = cals[ck]
            cs = [compare_interior(r, cal) for r in rs]
            for r, c in zip(rs, cs):
                a, b = c["nye_int_n3"], c["nye_int_n3_floor1"]
                print(f"| {r['N']} | {nx} | {bed} | {r['slab']['seed']} | {ck} | "
                      f"{a['surface_ratio']:.3f} | {100 * a['max']:.1f} % ({a['row']}) | {100 * a['rms']:.1f} % | "
                      f"{c['basal_rate_over_interior_law']:.2f} | {c['cal']['f1']:.2f} | {b['surface_ratio']:.3f} | "
                      f"{100 * b['max']:.1f} % ({b['row']}) | {r.get('bed_move_max', 0.0):.1g} |")
            sets = {"all": list(range(len(rs)))}
            ind = [i for i, r in enumerate(rs) if r["slab"]["seed"] != CAL_SEED]
            if len(ind) > 1 and len(ind) < len(rs):
                sets["indep"] = ind
            for sk, idx in sets.items():
                g = dict(N=rs[0]["N"], nx=nx, bed=bed, cal=ck, set=sk, seeds=[rs[i]["slab"]["seed"] for i in idx],
                         A3=cal["A3"])
                u = np.mean([rs[i]["u"] for i in idx], axis=0)
                for key in ("nye_int_n3", "nye_int_n3_floor1"):
                    pr = np.mean([cs[i][key]["u_pred"] for i in idx], axis=0)
                    many = len(idx) > 1
                    g[key] = dict(deviations(u, pr), u_mean=u.tolist(), u_pred_mean=pr.tolist(),
                                  per_seed_max=[cs[i][key]["max"] for i in idx],
                                  per_seed_surface_ratio=[cs[i][key]["surface_ratio"] for i in idx],
                                  sd_max=float(np.std([cs[i][key]["max"] for i in idx], ddof=1)) if many else None,
                                  sd_surface_ratio=float(np.std([cs[i][key]["surface_ratio"] for i in idx], ddof=1))
                                  if many else None)
                g["basal_each"] = [cs[i]["basal_rate_over_interior_law"] for i in idx]
                out.append(g)
    print()
    print("| N | nx | bed | calibration | seeds averaged | mean profile: u_s / Nye | max dev (row) | rms "
          "| seed sd of u_s / Nye | seed sd of max dev | + floor layer: u_s / Nye | max dev (row) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    sd = (lambda v: "-" if v is None else f"{100 * v:.1f} %")
    for g in out:
        a, b = g["nye_int_n3"], g["nye_int_n3_floor1"]
        print(f"| {g['N']} | {g['nx']} | {g['bed']} | {g['cal']} | {','.join(map(str, g['seeds']))} | "
              f"{a['surface_ratio']:.3f} | {100 * a['max']:.1f} % ({a['row']}) | {100 * a['rms']:.1f} % | "
              f"{sd(a['sd_surface_ratio'])} | {sd(a['sd_max'])} | {b['surface_ratio']:.3f} | "
              f"{100 * b['max']:.1f} % ({b['row']}) |")
    save_result("variants", dict(
        calibrations={k: {kk: vv for kk, vv in c.items()} for k, c in cals.items()}, groups=out))


def seed_statistics(ny=48, nx=24, nboot=20000, rng_seed=12345):
    """Seed-averaged slab profile (rotating bed, ny rows incl. the bed, nx wide) against the
    Nye profile for the seed-averaged interior A (n = 3) of the rotating-bed calibration blocks
    (calibrations()["rot_avg"]).  Slab seeds that are also calibration seeds are left out
    (their lowest lattice layers are the calibration block's).  Per slab seed i the discrete
    law profile per unit A, P_i,k = sum_{j<=k} 2 h tau_ij^3 (its own row masses); the
    prediction is <A> <P>_i, the measurement <u>_i; deviations() of the two (max over all
    mobile rows, row, rms, u_s / Nye).  Same with the calibrations' mean floor-layer factor
    f1 at tau_b on the first layer.  Bootstrap: slab seeds and calibration seeds resampled
    independently with replacement (nboot times); standard errors = sd of the replicates."""
    creep = load_results(CREEP_RESULTS)
    cal_runs = [("interior_m1_bedrot", creep["interior_m1_bedrot"])] + sorted(
        matching(creep, "interior_m1_s*_bedrot"), key=lambda kr: _seed(kr[0]))
    cal_seeds = [CAL_SEED] + [_seed(k) for k, _ in cal_runs[1:]]
    cs = [interior_calibration(r) for _, r in cal_runs]
    rs = []
    for _, r in matching(load_results(), f"slab_ny{ny}*bedrot"):
        if r["nx"] == nx and r["ny"] == ny and r["slab"].get("bed_rotate", False):
            rs.append(r)
    rs.sort(key=lambda r: r["slab"]["seed"])
    shared = [r["slab"]["seed"] for r in rs if r["slab"]["seed"] in cal_seeds]
    rs = [r for r in rs if r["slab"]["seed"] not in cal_seeds]
    seeds = [r["slab"]["seed"] for r in rs]
    tau_b = rs[0]["tau_b"]
    A = np.array([c["A3"] for c in cs])
    f1 = np.array([float(np.interp(np.log(tau_b), np.log(c["tau"]), c["f1"])) for c in cs])
    U = np.array([r["u"] for r in rs])                                     # (S, N+1)
    T = np.array([(r["z"][1] - r["z"][0]) * np.asarray(r["tau_layers"]) ** 3 for r in rs])   # (S, N)

    def compare(iu, ia):
        u, t, a, f = U[iu].mean(0), T[iu].mean(0), A[ia].mean(), f1[ia].mean()
        p = np.concatenate([[0.0], np.cumsum(2 * a * t)])
        tf = t.copy()
        tf[0] *= f
        pf = np.concatenate([[0.0], np.cumsum(2 * a * tf)])
        return u, p, pf

    def stats(u, p):
        d = (u - p)[1:] / u[-1]
        return d, deviations(u, p)

    S, C = len(rs), len(cs)
    u, p, pf = compare(np.arange(S), np.arange(C))
    d, dev = stats(u, p)
    df, devf = stats(u, pf)
    k0 = dev["row"]
    rng = np.random.default_rng(rng_seed)
    keys = ("max", "rms", "surface_ratio", "row")
    boot = {k: [] for k in keys}
    bootf = {k: [] for k in keys}
    d_k0, d_row1, d_interior, d_all, df_all = [], [], [], [], []
    for _ in range(nboot):
        ub, pb, pfb = compare(rng.integers(0, S, S), rng.integers(0, C, C))
        db, vb = stats(ub, pb)
        dfb, vf = stats(ub, pfb)
        d_all.append(db)
        df_all.append(dfb)
        for k in keys:
            boot[k].append(vb[k])
            bootf[k].append(vf[k])
        d_k0.append(db[k0 - 1])
        d_row1.append(db[0])
        d_interior.append(np.abs(db[3:]).max())
    def summ(v):
        v = np.asarray(v, float)
        return dict(se=float(v.std(ddof=1)), p2_5=float(np.percentile(v, 2.5)), p97_5=float(np.percentile(v, 97.5)),
                    p_below_0p05=float(np.mean(v < 0.05)))
    # per-seed scatter and first-order (delta-method) standard error of u_s / Nye
    rs_seed = U[:, -1] / (2 * A.mean() * T.sum(1))
    se_lin = float(np.hypot(U[:, -1].std(ddof=1) / U[:, -1].mean() / np.sqrt(S), A.std(ddof=1) / A.mean() / np.sqrt(C)))
    out = dict(ny=ny, N=rs[0]["N"], nx=nx, bed="rot", slab_seeds=seeds, slab_seeds_left_out=shared,
               cal_seeds=cal_seeds, A3_each=A.tolist(), A3_mean=float(A.mean()),
               A3_sd_rel=float(A.std(ddof=1) / A.mean()), A3_se_rel=float(A.std(ddof=1) / A.mean() / np.sqrt(C)),
               f1_each=f1.tolist(), f1_mean=float(f1.mean()),
               u_s_each=U[:, -1].tolist(), u_s_sd_rel=float(U[:, -1].std(ddof=1) / U[:, -1].mean()),
               surface_ratio_each=rs_seed.tolist(), surface_ratio_se_delta=se_lin * float(dev["surface_ratio"]),
               nboot=nboot, u_mean=u.tolist(), u_pred=p.tolist(), u_pred_floor1=pf.tolist(),
               dev_rows=d.tolist(), dev_rows_floor1=df.tolist(),
               dev_rows_se=np.std(d_all, axis=0, ddof=1).tolist(),
               dev_rows_floor1_se=np.std(df_all, axis=0, ddof=1).tolist(),
               nye=dict(dev, boot_max=summ(boot["max"]), boot_rms=summ(boot["rms"]),
                        boot_surface_ratio=summ(boot["surface_ratio"]),
                        boot_row_of_max=np.bincount(np.asarray(boot["row"]), minlength=rs[0]["N"] + 1).tolist(),
                        dev_at_row=float(d[k0 - 1]), boot_dev_at_row=summ(d_k0),
                        dev_row1=float(d[0]), boot_dev_row1=summ(d_row1),
                        max_rows_4_up=float(np.abs(d[3:]).max()), row_max_rows_4_up=int(np.argmax(np.abs(d[3:]))) + 4,
                        boot_max_rows_4_up=summ(d_interior)),
               nye_floor1=dict(devf, boot_max=summ(bootf["max"]), boot_rms=summ(bootf["rms"]),
                               boot_surface_ratio=summ(bootf["surface_ratio"])))
    save_result("seeds", out)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    z = np.asarray(rs[0]["z"][1:]) / rs[0]["H"]
    fig, ax = plt.subplots(figsize=(5.5, 5))
    for dd, se, c, lab in ((d, out["dev_rows_se"], "C0", "Nye (n = 3, seed-mean A)"),
                           (df, out["dev_rows_floor1_se"], "C1", "Nye + floor layer f1")):
        ax.fill_betweenx(z, dd - np.asarray(se), dd + np.asarray(se), color=c, alpha=0.25, lw=0)
        ax.plot(dd, z, "o-", ms=3, lw=0.8, color=c, label=f"{lab}: max {100 * np.abs(dd).max():.1f} %")
    for x in (-0.05, 0.05):
        ax.axvline(x, color="k", lw=0.5, ls=":")
    ax.set_xlabel("(<u> - u_Nye) / <u>_s")
    ax.set_ylabel("z / H")
    ax.set_title(f"N = {out['N']}, rotating bed: {S} slab seeds, {C} calibration blocks\n"
                 f"band: bootstrap standard error (seeds resampled)", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "slab_seeds.png", dpi=120)
    plt.close(fig)
    n = out["nye"]
    print(f"slab seeds {seeds} (left out, shared with a calibration block: {shared}); calibration seeds {cal_seeds}")
    print(f"A = {A.mean():.5f} (n = 3), seed sd {100 * out['A3_sd_rel']:.1f} %, se {100 * out['A3_se_rel']:.1f} %; "
          f"A each {', '.join(f'{v:.5f}' for v in A)}; f1(tau_b) mean {f1.mean():.2f}")
    print(f"u_s seed sd {100 * out['u_s_sd_rel']:.1f} %; u_s/Nye per seed {', '.join(f'{v:.3f}' for v in rs_seed)}")
    print(f"Nye (n = 3): u_s/Nye = {n['surface_ratio']:.3f} +- {n['boot_surface_ratio']['se']:.3f} (bootstrap; "
          f"delta method {out['surface_ratio_se_delta']:.3f}); max dev {100 * n['max']:.2f} % (row {n['row']}) "
          f"+- {100 * n['boot_max']['se']:.2f} % [{100 * n['boot_max']['p2_5']:.1f}, {100 * n['boot_max']['p97_5']:.1f}] %, "
          f"P(max < 5 %) = {n['boot_max']['p_below_0p05']:.2f}; rms {100 * n['rms']:.2f} % +- {100 * n['boot_rms']['se']:.2f} %")
    print(f"  signed dev at row {n['row']}: {100 * n['dev_at_row']:.2f} % +- {100 * n['boot_dev_at_row']['se']:.2f} %; "
          f"row 1: {100 * n['dev_row1']:.2f} % +- {100 * n['boot_dev_row1']['se']:.2f} %; "
          f"rows 4..N: max {100 * n['max_rows_4_up']:.2f} % (row {n['row_max_rows_4_up']}) +- "
          f"{100 * n['boot_max_rows_4_up']['se']:.2f} %")
    print("  signed dev by row (%):", " ".join(f"{100 * v:.1f}" for v in d))
    f = out["nye_floor1"]
    print(f"Nye + floor layer f1: u_s/Nye = {f['surface_ratio']:.3f} +- {f['boot_surface_ratio']['se']:.3f}; "
          f"max dev {100 * f['max']:.2f} % (row {f['row']}) +- {100 * f['boot_max']['se']:.2f} % "
          f"[{100 * f['boot_max']['p2_5']:.1f}, {100 * f['boot_max']['p97_5']:.1f}] %, "
          f"P(max < 5 %) = {f['boot_max']['p_below_0p05']:.2f}; rms {100 * f['rms']:.2f} %")
    # per-layer rates / law of the seed-mean profile (layer k between rows k-1 and k), bootstrap SE
    def layer_ratio(iu, ia):
        return np.diff(U[iu].mean(0)) / (2 * A[ia].mean() * T[iu].mean(0))
    lr = layer_ratio(np.arange(S), np.arange(C))
    lr_b = np.array([layer_ratio(rng.integers(0, S, S), rng.integers(0, C, C)) for _ in range(2000)])
    out["layer_over_law"] = lr.tolist()
    out["layer_over_law_se"] = lr_b.std(0, ddof=1).tolist()
    print("  layer rate / law, layers 1-8:", " ".join(f"{v:.3f}+-{e:.3f}" for v, e in zip(lr[:8], lr_b.std(0, ddof=1)[:8])))
    out["decision"] = decide(n["max"], n["boot_max"]["se"], "rotating bed, plain Nye", n["row"])
    ab = big_block_A()
    if ab is not None:          # sensitivity: the same profile against Nye for the tall block's A
        p_big = np.concatenate([[0.0], np.cumsum(2 * ab["A3"] * T.mean(0))])
        dv = deviations(u, p_big)
        out["nye_big_block"] = dict(dv, A3=ab["A3"], A3_err_rel=ab["A3_err_rel"], taus=ab["taus"])
        print(f"sensitivity: Nye for the 128 x 80 block's interior A = {ab['A3']:.5f} (n = 3, tau "
              f"{ab['taus'][0]:g}..{ab['taus'][-1]:g}, as nu0 = 0.3): u_s/Nye = {dv['surface_ratio']:.3f}, "
              f"max dev {100 * dv['max']:.2f} % (row {dv['row']})")
    save_result("seeds", out)
    return out


def big_block_A(tmax=0.1, nu0=0.3):
    """A (n = 3 fixed) of the interior layers of the 128 x 80 block of glen.py --decades (m = 1,
    scaled nu0: rate / nu0 times nu0 = 0.3, the slab's; quasi-static) over the levels tau <= tmax,
    i.e. the slab's stress range; None without that run."""
    r = load_results(CREEP_RESULTS).get("decades_m1")
    if r is None:
        return None
    from creeplib import a_fixed_n
    rows = [x for x in r["rows"] if x["tau"] <= tmax and x["tau"] >= 0.02]
    tau = [x["tau"] for x in rows]
    y = [nu0 * x["layers"]["1_1"]["interior"] / x["nu0"] for x in rows]
    e = [nu0 * x["layers"]["1_1"]["interior_err"] / x["nu0"] for x in rows]
    f = a_fixed_n(tau, y, e)
    return dict(A3=f["A"], A3_err_rel=f["A_err_rel"], taus=tau)


SE_TARGET = 0.01      # issue 16 item 3: standard error of the max deviation below 1 %
DEV_TARGET = 0.03     # ... and is the deviation below 3 %?
Z_DECIDE = 2.0        # decided when the estimate is more than 2 standard errors from DEV_TARGET


def decide(value, se, what, row=None):
    """PASS/FAIL lines of issue 16 item 3 for one estimate of the max deviation and its
    bootstrap standard error; returns dict(se_ok, decided, below)."""
    z = (value - DEV_TARGET) / se
    se_ok, decided = se < SE_TARGET, abs(z) > Z_DECIDE
    at = f" (row {row})" if row is not None else ""
    print(f"{'PASS' if se_ok else 'FAIL'} slab {what}: standard error of the max deviation "
          f"{100 * se:.2f} % (target < {100 * SE_TARGET:.0f} %)")
    verdict = ("below" if z < 0 else "above") if decided else "undecided against"
    print(f"{'PASS' if decided and z < 0 else 'FAIL'} slab {what}: max deviation {100 * value:.2f} %{at} "
          f"+- {100 * se:.2f} %: {verdict} {100 * DEV_TARGET:.0f} % ({z:+.1f} standard errors)")
    return dict(se_ok=bool(se_ok), decided=bool(decided), below=bool(decided and z < 0), z=float(z))


def bed_substrate(ny=48, nx=24, sub=4, nboot=20000, rng_seed=54321, suffix=None):
    """The elastic bed (slab.py --sub-rows SUB: SUB rows of the same lattice below the bed row,
    not creeping) against the rotating bed, paired by lattice seed (the slab rows of a seed are
    the same lattice in both).  For the paired seeds: basal-layer rate / interior law and the
    signed deviation profiles of both beds (plain Nye, seed-mean interior A of the rotating-bed
    calibration blocks, as in seed_statistics); the paired estimate of the elastic bed's
    deviation over the whole rotating-bed ensemble, d_sub = d_rot(all seeds) + (d_sub - d_rot)(paired
    seeds), with its max and a bootstrap standard error (rotating-bed seeds, pairs and
    calibration blocks resampled independently).  results.json[bedsub<SUB>]."""
    creep = load_results(CREEP_RESULTS)
    cal_runs = [creep["interior_m1_bedrot"]] + [r for _, r in sorted(
        matching(creep, "interior_m1_s*_bedrot"), key=lambda kr: _seed(kr[0]))]
    cal_seeds = [CAL_SEED] + [_seed(k) for k, _ in matching(creep, "interior_m1_s*_bedrot")]
    A = np.array([interior_calibration(r)["A3"] for r in cal_runs])
    d = load_results()
    rot = {r["slab"]["seed"]: r for _, r in matching(d, f"slab_ny{ny}*_bedrot")
           if r["nx"] == nx and r["slab"]["seed"] not in cal_seeds}
    suffix = suffix or f"bedsub{sub}"
    subs = {r["slab"]["seed"]: r for _, r in matching(d, f"slab_ny{ny}_s*_{suffix}") if r["nx"] == nx}
    pairs = sorted(set(rot) & set(subs))
    if not pairs:
        print(f"no paired runs (slab_ny{ny}_s*_{suffix} and _bedrot)")
        return None
    allrot = sorted(rot)

    def arrays(rs):
        U = np.array([r["u"] for r in rs])
        T = np.array([(r["z"][1] - r["z"][0]) * np.asarray(r["tau_layers"]) ** 3 for r in rs])
        return U, T

    UR, TR = arrays([rot[k] for k in allrot])
    UP, TP = arrays([rot[k] for k in pairs])
    US, TS = arrays([subs[k] for k in pairs])

    def dev(U, T, a):
        u, t = U.mean(0), T.mean(0)
        pr = np.concatenate([[0.0], np.cumsum(2 * a * t)])
        return (u - pr)[1:] / u[-1]

    def estimate(ir, ip, ia):
        a = A[ia].mean()
        return dev(UR[ir], TR[ir], a) + dev(US[ip], TS[ip], a) - dev(UP[ip], TP[ip], a)

    R, P, C = len(allrot), len(pairs), len(A)
    est = estimate(np.arange(R), np.arange(P), np.arange(C))
    rng = np.random.default_rng(rng_seed)
    boot = np.array([estimate(rng.integers(0, R, R), rng.integers(0, P, P), rng.integers(0, C, C))
                     for _ in range(nboot)])
    bmax = np.abs(boot).max(1)
    # the bed's own effect: paired difference of the deviation profiles (elastic - rotating)
    diff = dev(US, TS, A.mean()) - dev(UP, TP, A.mean())
    per_pair = np.array([dev(US[[i]], TS[[i]], A.mean()) - dev(UP[[i]], TP[[i]], A.mean()) for i in range(P)])
    diff_se = per_pair.std(0, ddof=1) / np.sqrt(P) if P > 1 else np.full_like(diff, np.nan)
    h = float(rot[pairs[0]]["z"][1] - rot[pairs[0]]["z"][0])
    basal = lambda r: float((r["u"][1] / h) / (2 * A.mean() * r["tau_layers"][0] ** 3))  # noqa: E731
    direct_sub = dev(US, TS, A.mean())
    direct_rot = dev(UP, TP, A.mean())
    out = dict(ny=ny, nx=nx, variant=suffix, pairs=pairs, rot_seeds=allrot, cal_seeds=cal_seeds, A3_mean=float(A.mean()),
               basal_sub=[basal(subs[k]) for k in pairs], basal_rot=[basal(rot[k]) for k in pairs],
               u_bed_over_us=[subs[k].get("u_bed", 0.0) / subs[k]["u"][-1] for k in pairs],
               surface_ratio_sub_over_rot=[subs[k]["u"][-1] / rot[k]["u"][-1] for k in pairs],
               dev_rows_paired=est.tolist(), dev_rows_paired_se=boot.std(0, ddof=1).tolist(),
               max_paired=float(np.abs(est).max()), row_paired=int(np.argmax(np.abs(est))) + 1,
               max_paired_se=float(bmax.std(ddof=1)),
               max_paired_p=[float(np.percentile(bmax, 2.5)), float(np.percentile(bmax, 97.5))],
               dev_rows_direct_sub=direct_sub.tolist(), dev_rows_direct_rot=direct_rot.tolist(),
               dev_rows_diff=diff.tolist(), dev_rows_diff_se=diff_se.tolist(),
               loop_s=[subs[k]["loop_s"] for k in pairs])
    out["decision"] = None
    save_result(f"bed_{suffix}", out)
    bs, br = np.array(out["basal_sub"]), np.array(out["basal_rot"])
    print(f"bed variant {suffix} vs rotating bed, paired seeds {pairs}:")
    print(f"  basal layer / interior law: variant {bs.mean():.3f}, rotating {br.mean():.3f}; paired difference "
          f"{(bs - br).mean():+.3f} +- {(bs - br).std(ddof=1) / np.sqrt(P) if P > 1 else float('nan'):.3f}")
    print(f"  u_s elastic / rotating per seed: {', '.join(f'{v:.3f}' for v in out['surface_ratio_sub_over_rot'])}; "
          f"bed-row velocity / u_s: {', '.join(f'{v:.1e}' for v in out['u_bed_over_us'])}")
    print("  signed dev by row (%), paired estimate:", " ".join(f"{100 * v:.1f}" for v in est[:12]), "...",
          " ".join(f"{100 * v:.1f}" for v in est[-3:]))
    print("  variant - rotating, paired (% of u_s), rows 1-6:", " ".join(
        f"{100 * v:+.2f}+-{100 * e:.2f}" for v, e in zip(diff[:6], diff_se[:6])), "; surface",
          f"{100 * diff[-1]:+.2f}+-{100 * diff_se[-1]:.2f}")
    print("  direct (paired seeds only): variant", " ".join(f"{100 * v:.1f}" for v in direct_sub[:8]),
          "| rotating", " ".join(f"{100 * v:.1f}" for v in direct_rot[:8]))
    out["decision"] = decide(out["max_paired"], out["max_paired_se"], f"bed {suffix}, plain Nye",
                             out["row_paired"])
    save_result(f"bed_{suffix}", out)
    return out


def interior():
    """Compare each stored slab profile with Nye for the interior calibration; write the
    comparison into the JSON ("interior") and print the tables of README.md and doc/accuracy.md."""
    cal = interior_calibration()
    print(f"interior calibration (skip {cal['skip']}): A = {cal['A3']:.5f} (n = 3), free fit "
          f"{cal['prefactor']:.4g} tau^{cal['n']:.3f}; whole block A = {cal['A3_whole']:.5f}")
    rows = []
    d = load_results()
    for k, r in main_series(d):
        r["interior"] = compare_interior(r, cal)
        rows.append(r)
    save_results(d)
    print("| rows N (+1 bed) | H | u_s / Nye | max dev (row) | rms dev | max dev, bed at row 1 | free-fit law: max dev "
          "| with floor layer f1: u_s / Nye | max dev (row) | basal rate / interior law | f1 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        c = r["interior"]
        a, b, fr = c["nye_int_n3"], c["nye_int_n3_floor1"], c["nye_int_free"]
        print(f"| {r['N']} | {r['H']:.1f} | {a['surface_ratio']:.3f} | {100 * a['max']:.1f} % ({a['row']}) | "
              f"{100 * a['rms']:.1f} % | {100 * a['max_above_basal']:.1f} % | {100 * fr['max']:.1f} % | "
              f"{b['surface_ratio']:.3f} | {100 * b['max']:.1f} % ({b['row']}) | "
              f"{c['basal_rate_over_interior_law']:.2f} | {c['cal']['f1']:.2f} |")
    print()
    print("| rows N (+1 bed) | discs | steps | loop s | disc-steps/s | max dev, Nye (interior A, n = 3) "
          "| u_s / Nye | max dev, Nye + floor layer | max dev, Nye (whole-block A) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        c = r["interior"]
        print(f"| {r['N']} | {r['natoms']} | {r['steps']} | {r['loop_s']:.0f} | "
              f"{r['natoms'] * r['steps'] / r['loop_s']:.2e} | {100 * c['nye_int_n3']['max']:.1f} % | "
              f"{c['nye_int_n3']['surface_ratio']:.3f} | {100 * c['nye_int_n3_floor1']['max']:.1f} % | "
              f"{100 * c['nye_whole_n3']['max']:.1f} % |")


def report():
    """slab_profile.png.  With the interior comparison stored (--interior): left, u / u_s(Nye)
    with Nye for the interior calibration (solid) and with the calibrated floor layer (dashed);
    right, (u - Nye) / u_s against z / H (filled: Nye, open: Nye + floor layer).  Without it,
    the whole-block calibration (A_cal) and the profile fit."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = main_series()
    fig, axs = plt.subplots(1, 2, figsize=(10, 5))
    for k, (_, r) in enumerate(files):
        z = np.array(r["z"]) / r["H"]
        u = np.array(r["u"])
        c = f"C{k}"
        lab = f"N = {r['N']} rows (H = {r['H']:.1f})"
        if "interior" in r:
            nye = np.array(r["interior"]["nye_int_n3"]["u_pred"])
            nfl = np.array(r["interior"]["nye_int_n3_floor1"]["u_pred"])
            us = nye[-1]
            axs[0].errorbar(u / us, z, xerr=np.array(r["u_err"]) / us, fmt="o", ms=3, color=c, label=lab)
            axs[0].plot(nye / us, z, "-", color=c, lw=1)
            axs[0].plot(nfl / us, z, "--", color=c, lw=1)
            d = r["interior"]["nye_int_n3"]
            axs[1].plot((u - nye)[1:] / u[-1], z[1:], "o-", ms=3, lw=0.7, color=c,
                        label=f"N = {r['N']}: Nye, max {100 * d['max']:.1f} %")
            d = r["interior"]["nye_int_n3_floor1"]
            axs[1].plot((u - nfl)[1:] / u[-1], z[1:], "o--", ms=3, lw=0.7, color=c, mfc="none",
                        label=f"N = {r['N']}: + floor layer, max {100 * d['max']:.1f} %")
        else:
            us = r["u_nye_cal"][-1]
            axs[0].errorbar(u / us, z, xerr=np.array(r["u_err"]) / us, fmt="o", ms=3, color=c, label=lab)
            axs[0].plot(np.array(r["u_nye_cal"]) / us, z, "-", color=c, lw=1)
            axs[0].plot(np.array(r["u_fit"]) / us, z, ":", color=c, lw=1)
            axs[1].plot((u - np.array(r["u_nye_cal"]))[1:] / u[-1], z[1:], "o-", ms=3, lw=0.7, color=c,
                        label=f"N = {r['N']}: max {100 * r['dev_cal']:.1f} %")
    for x in (-0.05, 0.05):
        axs[1].axvline(x, color="k", lw=0.5, ls=":")
    axs[0].set_xlabel("u / u_s(Nye)")
    axs[0].set_ylabel("z / H")
    axs[0].set_title("points: measured; solid: Nye (interior A, n = 3);\ndashed: Nye + calibrated floor layer",
                     fontsize=9)
    axs[0].legend(fontsize=8)
    axs[1].set_xlabel("(u - u_Nye) / u_s")
    axs[1].set_ylabel("z / H")
    axs[1].set_title("deviation (dotted: the 5 % target)", fontsize=9)
    axs[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(HERE / "slab_profile.png", dpi=120)
    print("wrote slab_profile.png")


if __name__ == "__main__":
    main()
