#!/usr/bin/env python
# SPDX-License-Identifier: GPL-2.0-or-later
"""Fragment size distributions of examples/fragmentation runs.

    python analyze_fragments.py frag.0.01.s*.dump frag.0.03.s*.dump ... [--out fragmentation]

Dumps are grouped by rate from their names, frag.<rate>.s<seed>.dump (or
frag.<rate>.dump for a single run, or frag.R<radius>.<rate>.s<seed>.dump for
plates of another radius, grouped by radius and rate); the fragments of all
the seeds of one rate are POOLED (they are independent realisations of the same plate
statistics: same size and rate, a different random lattice).  Fragment
sizes are numbers of discs, from the c_frag column of compute
icedem/fragments with beam-less discs (ID 0) made singletons
(frag_labels()).  For each rate, with icedem.fragments:

* the pure power law (fit_power_law: s_min by KS, bootstrap error),
* the single Åström form p(s) ∝ s^-tau exp(-s/s_c)
  (fit_power_law_cutoff),
* Åström's two-component form n(s) = A s^-tau e^{-s/s0} + B e^{-s/s1}
  (fit_two_component),

all by maximum likelihood over s >= s_min, normalised by the sum over the
integers s >= s_min.  RULE for s_min (the same for both cut-off forms): the
integer in 1..10 that minimises the KS distance of that form's fit.
Errors: bootstrap standard deviations (--n-boot resamples of the sizes
>= s_min, s_min held).  Writes <out>_results.txt (or --results FILE), <out>_distribution.png
(log-binned pooled n(s) with the fits) and <out>_snapshot.png (the first
dump of the first rate, coloured by fragment).

``--stated``: instead, the rule stated in advance for the large plates
(studies/fragmentation-large): ONE form, the two-component one, at ONE fixed
s_min (``--s-min``, default 3) at every rate; per rate tau with its bootstrap
error, s0, s1, w, the power-law range in decades (icedem.fragments.
power_law_range, capped at the largest fragment), and PASS/FAIL lines for
|tau - target| <= tol and range >= --min-decades; per plate radius the
cut-off's scaling with rate (s1, s0 ∝ rate^beta, icedem.fragments.
scaling_exponent) and whether the taus agree with one value (chi^2).
"""

import argparse
import re
from collections import OrderedDict
from pathlib import Path

import numpy as np

from icedem.fragments import fit_power_law, fit_power_law_cutoff, fit_two_component, \
    fit_power_law_window, log_binned_distribution, power_law_range, scaling_exponent, \
    sizes_from_labels
from icedem.io import read_dump

RHO = 917.0
S_MIN_CANDIDATES = range(1, 11)
# windows of the local exponent (diagnostic beside the stated fit, --stated)
WINDOWS = ((3, 10), (10, 30), (30, 100), (3, 30))


def frag_labels(frame):
    """Per-disc fragment labels with beam-less discs (c_frag = 0) made singletons."""
    lab = np.asarray(frame["c_frag"], float).astype(np.int64)
    ids = np.asarray(frame["id"], float).astype(np.int64)
    return np.where(lab == 0, -ids, lab)


def rate_of(path):
    """(group, seed) of a dump name: group = "<rate>" or "R<radius>.<rate>"."""
    m = re.search(r"frag\.(.+?)(?:\.s(\d+))?\.dump$", Path(path).name)
    return (m.group(1), m.group(2)) if m else ("?", None)


def split_group(group):
    """("R167", 0.03) for "R167.0.03", ("", 0.01) for "0.01" (nan if no number)."""
    m = re.match(r"^(?:(R\d+)\.)?(.+)$", group)
    plate, rate = m.group(1) or "", m.group(2)
    try:
        return plate, float(rate)
    except ValueError:
        return plate, float("nan")


def one_run(path):
    fr = read_dump(path, frame=-1)
    lab = frag_labels(fr)
    r = np.asarray(fr["radius"], float)
    mass = np.asarray(fr["mass"], float)
    sizes = sizes_from_labels(lab)
    rate, seed = rate_of(path)
    return dict(path=str(path), rate=rate, seed=seed, n=len(lab), sizes=sizes,
                n_frag=len(sizes), largest=int(sizes[0]), singletons=int(np.sum(sizes == 1)),
                mass_ratio=float(sizes_from_labels(lab, mass).sum() / mass.sum()),
                mass_expected=float(np.pi * RHO * np.sum(r ** 2) / mass.sum()),
                frame=fr, labels=lab)


def two_component_by_ks(sizes, n_boot, seed=0):
    ks = {}
    for c in S_MIN_CANDIDATES:
        if np.sum(sizes >= c) >= 30:
            ks[c] = fit_two_component(sizes, s_min=c).ks
    best = min(ks, key=ks.get)
    fit = fit_two_component(sizes, s_min=best, n_boot=n_boot, seed=seed)
    return fit, ks


def analyse_rate(runs, n_boot=200):
    sizes = np.concatenate([r["sizes"] for r in runs])
    pl = fit_power_law(sizes, n_boot=n_boot)
    cf = fit_power_law_cutoff(sizes, s_min=None, s_min_candidates=S_MIN_CANDIDATES,
                              n_boot=n_boot)
    tc, tc_ks = two_component_by_ks(sizes, n_boot)
    # likelihoods of the two cut-off forms at the same s_min (two more parameters)
    cf_at = fit_power_law_cutoff(sizes, s_min=tc.s_min)
    return dict(rate=runs[0]["rate"], runs=runs, sizes=sizes, pl=pl, cf=cf, tc=tc, tc_ks=tc_ks,
                dlogL=tc.loglik - cf_at.loglik, cf_at=cf_at)


def report(res):
    runs, pl, cf, tc = res["runs"], res["pl"], res["cf"], res["tc"]
    s = res["sizes"]
    lines = [f"rate {res['rate']} 1/s: {len(runs)} runs pooled, {len(s)} fragments "
             f"({int(np.sum(s == 1))} single discs, largest {int(s.max())})"]
    for r in runs:
        lines.append(f"  {Path(r['path']).name}: {r['n']} discs, {r['n_frag']} fragments, "
                     f"largest {r['largest']}, {r['singletons']} single discs, mass of the "
                     f"fragments / total = {r['mass_ratio']:.12f}")
    lines.append(f"  pure power law: tau = {pl.tau:.3f} +- {pl.tau_err:.3f} (s >= {pl.s_min:g} "
                 f"by KS, {pl.n_tail} fragments, KS {pl.ks:.3f})")
    lines.append(f"  single cut-off form s^-tau exp(-s/s_c): s_min = {cf.s_min:g} (KS over "
                 f"1..10), {cf.n_tail} fragments: tau = {cf.tau:.3f} +- {cf.tau_err:.3f}, "
                 f"s_c = {cf.s_c:.1f} (x/÷ {cf.s_c_factor:.2f}), KS {cf.ks:.3f}")
    lines.append(f"  two-component form w s^-tau e^(-s/s0) + (1-w) e^(-s/s1): s_min = "
                 f"{tc.s_min:g} (KS over 1..10: "
                 + ", ".join(f"{k}: {v:.3f}" for k, v in res["tc_ks"].items()) + f"), "
                 f"{tc.n_tail} fragments: tau = {tc.tau:.3f} +- {tc.tau_err:.3f}, "
                 f"s0 = {tc.s0:.3g} (x/÷ {np.exp(tc.ln_s0_err):.2f}), s1 = {tc.s1:.1f} "
                 f"(x/÷ {np.exp(tc.ln_s1_err):.2f}), w = {tc.w:.3f} +- {tc.w_err:.3f}, "
                 f"KS {tc.ks:.3f}; log-likelihood - single form's at the same s_min "
                 f"(tau {res['cf_at'].tau:.3f}) = {res['dlogL']:.1f}")
    return "\n".join(lines)


def stated_rate(runs, s_min=3, n_boot=200, seed=0):
    """The stated rule at one rate: the two-component form at the fixed s_min."""
    sizes = np.concatenate([r["sizes"] for r in runs])
    fit = fit_two_component(sizes, s_min=s_min, n_boot=n_boot, seed=seed)
    s_hi, dec = power_law_range(fit, s_max=float(sizes.max()))
    plate, rate = split_group(runs[0]["rate"])
    windows = {}
    for lo, hi in WINDOWS:
        if np.sum((sizes >= lo) & (sizes <= hi)) >= 10:
            windows[(lo, hi)] = fit_power_law_window(sizes, lo, hi, n_boot=n_boot, seed=seed)
    return dict(group=runs[0]["rate"], plate=plate, rate=rate, runs=runs, sizes=sizes,
                tc=fit, s_hi=s_hi, decades=dec, windows=windows)


def stated_report(results, tau_target=1.5, tau_tol=0.10, min_decades=2.0):
    """Lines of the stated analysis with PASS/FAIL for each target; (lines, n_fail)."""
    lines, n_fail = [], 0

    def verdict(ok, text):
        nonlocal n_fail
        n_fail += 0 if ok else 1
        lines.append(("PASS " if ok else "FAIL ") + text)

    for res in results:
        tc, s = res["tc"], res["sizes"]
        nd = [r["n"] for r in res["runs"]]
        lines.append(f"{res['group']} 1/s: {len(res['runs'])} plates of {min(nd)}-{max(nd)} discs, "
                     f"{len(s)} fragments ({int(np.sum(s == 1))} single discs, largest "
                     f"{int(s.max())}), mass of the fragments / total = "
                     + ", ".join(f"{r['mass_ratio']:.12f}" for r in res["runs"]))
        for r in res["runs"]:
            lines.append(f"  {Path(r['path']).name}: {r['n']} discs, {r['n_frag']} fragments, "
                         f"largest {r['largest']}, {r['singletons']} single discs")
        lines.append(f"  two-component, s >= {tc.s_min:g} ({tc.n_tail} fragments): tau = "
                     f"{tc.tau:.3f} +- {tc.tau_err:.3f}, s0 = {tc.s0:.4g} (x/÷ "
                     f"{np.exp(tc.ln_s0_err):.2f}), s1 = {tc.s1:.4g} (x/÷ "
                     f"{np.exp(tc.ln_s1_err):.2f}), w = {tc.w:.3f} +- {tc.w_err:.3f}, KS "
                     f"{tc.ks:.3f}; power law from {tc.s_min:g} to {res['s_hi']:.4g} = "
                     f"{res['decades']:.2f} decades")
        if res["windows"]:
            lines.append("  diagnostic, local exponent of s^-tau on a window (no cut-off form): "
                         + ", ".join(f"s = {lo}-{hi}: {w[0]:.2f} +- {w[1]:.2f} ({w[2]})"
                                     for (lo, hi), w in res["windows"].items()))
        verdict(abs(tc.tau - tau_target) <= tau_tol,
                f"tau {res['group']}: {tc.tau:.3f} +- {tc.tau_err:.3f}, |tau - {tau_target:g}| = "
                f"{abs(tc.tau - tau_target):.3f} (target <= {tau_tol:g})")
        verdict(res["decades"] >= min_decades,
                f"range {res['group']}: {res['decades']:.2f} decades (target >= {min_decades:g})")
    plates = OrderedDict()
    for res in results:
        plates.setdefault(res["plate"], []).append(res)
    for plate, group in plates.items():
        group = [g for g in group if np.isfinite(g["rate"])]
        if len(group) < 2:
            continue
        name = plate or "plates"
        rates = np.array([g["rate"] for g in group])
        for key, err in (("s1", "ln_s1_err"), ("s0", "ln_s0_err")):
            vals = np.array([getattr(g["tc"], key) for g in group])
            errs = np.array([getattr(g["tc"], err) for g in group])
            b, be, pre = scaling_exponent(rates, vals, errs)
            lines.append(f"{name}: {key} ∝ rate^beta over rates "
                         f"{', '.join(f'{r:g}' for r in rates)}: beta = {b:.2f} +- {be:.2f} "
                         f"({key} = " + ", ".join(f"{v:.4g}" for v in vals) + ")")
        taus = np.array([g["tc"].tau for g in group])
        te = np.array([g["tc"].tau_err for g in group])
        wts = 1.0 / te ** 2
        mean = float(np.sum(wts * taus) / np.sum(wts))
        chi2 = float(np.sum(wts * (taus - mean) ** 2))
        from scipy import stats
        pval = float(stats.chi2.sf(chi2, len(taus) - 1))
        verdict(pval > 0.05, f"rate-independent tau {name}: weighted mean {mean:.3f} +- "
                f"{np.sqrt(1 / np.sum(wts)):.3f}, chi^2 = {chi2:.1f} for {len(taus) - 1} dof, "
                f"p = {pval:.3g} (target p > 0.05)")
    lines.append(f"{n_fail} FAIL" if n_fail else "all PASS")
    return lines, n_fail


def plot_distributions(results, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for k, res in enumerate(results):
        s = res["sizes"]
        c, dens, cnt, _ = log_binned_distribution(s, bins_per_decade=5)
        ok = cnt > 0
        col = f"C{k}"
        ax.loglog(c[ok], dens[ok], "o", color=col, ms=4,
                  label=fr"$\dot\varepsilon$ = {res['rate']} /s ({len(res['runs'])} runs, "
                        f"{len(s)} fragments)")
        tc, cf = res["tc"], res["cf"]
        ss = np.unique(np.round(np.geomspace(tc.s_min, s.max(), 200)))
        ax.loglog(ss, tc.n_tail / len(s) * tc.pmf(ss), "-", color=col, lw=1.2,
                  label=fr"  two-comp.: $\tau$ = {tc.tau:.2f} ± {tc.tau_err:.2f}, "
                        fr"$s_0$ = {tc.s0:.3g}, $s_1$ = {tc.s1:.0f}")
        ss = np.unique(np.round(np.geomspace(cf.s_min, s.max(), 200)))
        from icedem.fragments import _cutoff_norm
        z = _cutoff_norm(cf.tau, cf.s_c, cf.s_min, True)
        ax.loglog(ss, cf.n_tail / len(s) * ss ** -cf.tau * np.exp(-ss / cf.s_c) / z, ":",
                  color=col, lw=1,
                  label=fr"  single: $\tau$ = {cf.tau:.2f}, $s_c$ = {cf.s_c:.0f}")
    ss = np.geomspace(3, 300, 10)
    ax.loglog(ss, 0.5 * ss ** -1.5, "k--", lw=1, label=r"$s^{-1.5}$")
    ax.set_xlabel("fragment size s (discs)")
    ax.set_ylabel("n(s) (per fragment, per unit size)")
    ax.legend(fontsize=6.5, loc="lower left")
    fig.tight_layout()
    fig.savefig(f"{out}_distribution.png", dpi=120)
    plt.close(fig)


def plot_stated(results, out):
    """Pooled log-binned n(s) of each group with its two-component fit, one
    panel per plate radius."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plates = list(OrderedDict.fromkeys(r["plate"] for r in results))
    fig, axes = plt.subplots(1, len(plates), figsize=(5.2 * len(plates), 4.6), squeeze=False)
    for ax, plate in zip(axes[0], plates):
        for k, res in enumerate(r for r in results if r["plate"] == plate):
            s, tc = res["sizes"], res["tc"]
            c, dens, cnt, _ = log_binned_distribution(s, bins_per_decade=5)
            ok = cnt > 0
            ax.loglog(c[ok], dens[ok], "o", color=f"C{k}", ms=4,
                      label=f"{res['group']} /s ({len(res['runs'])} plates, {len(s)} fragments)")
            ss = np.unique(np.round(np.geomspace(tc.s_min, s.max(), 300)))
            ax.loglog(ss, tc.n_tail / len(s) * tc.pmf(ss), "-", color=f"C{k}", lw=1.2,
                      label=fr"  $\tau$ = {tc.tau:.2f} ± {tc.tau_err:.2f}, $s_0$ = {tc.s0:.3g}, "
                            fr"$s_1$ = {tc.s1:.3g}")
        ss = np.geomspace(3, 3000, 10)
        ax.loglog(ss, 0.5 * ss ** -1.5, "k--", lw=1, label=r"$s^{-1.5}$")
        ax.set_xlabel("fragment size s (discs)")
        ax.set_ylabel("n(s) (per fragment, per unit size)")
        ax.set_ylim(1e-8, 1)
        ax.legend(fontsize=6, loc="lower left")
    fig.tight_layout()
    fig.savefig(f"{out}_distribution.png", dpi=110)
    plt.close(fig)


def plot_snapshot(run, out):
    from icedem.plot import plot_lattice
    fr = run["frame"]
    _, code = np.unique(run["labels"], return_inverse=True)
    # shuffle the colours so that neighbouring fragments differ
    perm = np.random.default_rng(1).permutation(code.max() + 1)
    plot_lattice(fr.positions, np.asarray(fr["radius"], float), disc_values=perm[code],
                 out=f"{out}_snapshot.png")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("dumps", nargs="+")
    p.add_argument("--out", default="fragmentation")
    p.add_argument("--results", default=None,
                   help="results file (default <out>_results.txt)")
    p.add_argument("--n-boot", type=int, default=200)
    p.add_argument("--no-plot", action="store_true")
    p.add_argument("--plot-rates", default=None,
                   help="comma-separated rates to draw in the distribution figure (default: all)")
    p.add_argument("--stated", action="store_true",
                   help="the rule stated in advance: two-component form at --s-min, PASS/FAIL")
    p.add_argument("--s-min", type=float, default=3.0, help="with --stated (default 3)")
    p.add_argument("--tau-target", type=float, default=1.5)
    p.add_argument("--tau-tol", type=float, default=0.10)
    p.add_argument("--min-decades", type=float, default=2.0)
    a = p.parse_args(argv)
    groups = OrderedDict()
    for d in a.dumps:
        run = one_run(d)
        groups.setdefault(run["rate"], []).append(run)
    if a.stated:
        results = [stated_rate(g, a.s_min, a.n_boot) for g in groups.values()]
        lines, n_fail = stated_report(results, a.tau_target, a.tau_tol, a.min_decades)
        text = "\n".join(lines)
        if a.results:
            Path(a.results).write_text(text + "\n")
        print(text)
        if not a.no_plot:
            plot_stated(results, a.out)
        return results, n_fail
    results = [analyse_rate(g, a.n_boot) for g in groups.values()]
    text = "\n".join(report(r) for r in results)
    Path(a.results or f"{a.out}_results.txt").write_text(text + "\n")
    print(text)
    if not a.no_plot:
        keep = None if a.plot_rates is None else a.plot_rates.split(",")
        plot_distributions([r for r in results if keep is None or r["rate"] in keep], a.out)
        plot_snapshot(results[0]["runs"][0], a.out)
    return results


if __name__ == "__main__":
    main()
