#!/usr/bin/env python
"""Fragment size distributions of examples/fragmentation runs.

    python analyze_fragments.py frag.0.03.dump frag.0.1.dump ... [--out fragmentation]

For each dump (written by in.fragmentation after the last chunk): fragment
sizes (number of discs) from the c_frag column of compute fragment/atom,
the ML power-law exponent tau (icedem.fragments.fit_power_law, s_min by the
KS distance, bootstrap error), the ML power law with exponential cut-off
p(s) ~ s^-tau exp(-s/s_c) over s >= 1 (fit_power_law_cutoff, bootstrap
errors here), the same fits by mass, and mass conservation.  Writes
<out>_distribution.png (log-binned n(s) with the fits), <out>_snapshot.png
(the plate of the last dump coloured by fragment) and <out>_results.txt.

compute fragment/atom (LAMMPS 22 Jul 2025) gives fragment ID 0 to every disc
that has no beam left: those are singletons, not one fragment, so here label
0 is replaced by -ID (frag_labels()).
"""

import argparse
import re
from pathlib import Path

import numpy as np

from icedem.fragments import fit_power_law, fit_power_law_cutoff, log_binned_distribution, \
    sizes_from_labels
from icedem.io import read_dump

RHO = 917.0


def frag_labels(frame):
    """Per-disc fragment labels with beam-less discs (c_frag = 0) made singletons."""
    lab = np.asarray(frame["c_frag"], float).astype(np.int64)
    ids = np.asarray(frame["id"], float).astype(np.int64)
    return np.where(lab == 0, -ids, lab)


def cutoff_bootstrap(sizes, n_boot=100, seed=0):
    rng = np.random.default_rng(seed)
    fit = fit_power_law_cutoff(sizes, s_min=1)
    taus, scs = [], []
    for _ in range(n_boot):
        f = fit_power_law_cutoff(sizes[rng.integers(0, len(sizes), len(sizes))], s_min=1)
        taus.append(f.tau)
        scs.append(f.s_c)
    return fit, float(np.std(taus, ddof=1)), float(np.std(np.log(scs), ddof=1))


def analyse(path, n_boot=100):
    fr = read_dump(path, frame=-1)
    lab = frag_labels(fr)
    r = np.asarray(fr["radius"], float)
    m_disc = np.pi * RHO * r ** 2
    mass = np.asarray(fr["mass"], float)
    sizes = sizes_from_labels(lab)
    msizes = sizes_from_labels(lab, mass)
    pl = fit_power_law(sizes, n_boot=n_boot)
    cf, cf_tau_err, cf_lsc_err = cutoff_bootstrap(sizes, n_boot=n_boot)
    plm = fit_power_law(msizes / m_disc.mean(), discrete=False, n_boot=n_boot)
    m = re.search(r"frag\.(.+)\.dump", Path(path).name)
    return dict(path=str(path), rate=m.group(1) if m else "?", n=len(lab), sizes=sizes,
                n_frag=len(sizes), largest=int(sizes[0]), singletons=int(np.sum(sizes == 1)),
                mass_total=float(mass.sum()), mass_frag=float(msizes.sum()),
                mass_expected=float(m_disc.sum()), pl=pl, cf=cf, cf_tau_err=cf_tau_err,
                cf_lsc_err=cf_lsc_err, plm=plm, frame=fr, labels=lab)


def report(res):
    pl, cf, plm = res["pl"], res["cf"], res["plm"]
    return (f"rate {res['rate']:>6} 1/s: {res['n']} discs, {res['n_frag']} fragments "
            f"(largest {res['largest']}, {res['singletons']} single discs); "
            f"tau = {pl.tau:.3f} +- {pl.tau_err:.3f} (ML power law, s >= {pl.s_min:g}, "
            f"{pl.n_tail} fragments, KS {pl.ks:.3f}); with cut-off over s >= 1: "
            f"tau = {cf.tau:.3f} +- {res['cf_tau_err']:.3f}, s_c = {cf.s_c:.1f} discs "
            f"(x/÷ {np.exp(res['cf_lsc_err']):.2f}); by mass: tau = {plm.tau:.3f} +- "
            f"{plm.tau_err:.3f} (s >= {plm.s_min:.3g} mean-disc masses); mass of the fragments "
            f"/ total = {res['mass_frag'] / res['mass_total']:.12f}")


def plot_distributions(results, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for k, res in enumerate(results):
        s = res["sizes"]
        c, dens, cnt, _ = log_binned_distribution(s, bins_per_decade=5)
        ok = cnt > 0
        col = f"C{k}"
        ax.loglog(c[ok], dens[ok], "o", color=col,
                  label=fr"$\dot\varepsilon$ = {res['rate']} /s ({res['n_frag']} fragments)")
        cf = res["cf"]
        ss = np.unique(np.round(np.geomspace(1, s.max(), 200)))
        k_all = np.arange(1, int(1 + 60 * cf.s_c) if cf.s_c < 1e6 else 10 ** 6)
        z = np.sum(k_all ** -cf.tau * np.exp(-k_all / cf.s_c))
        ax.loglog(ss, ss ** -cf.tau * np.exp(-ss / cf.s_c) / z, "-", color=col, lw=1,
                  label=fr"  $s^{{-{cf.tau:.2f}}} e^{{-s/{cf.s_c:.0f}}}$")
    ss = np.geomspace(1, 1e3, 10)
    ax.loglog(ss, 0.3 * ss ** -1.5, "k--", lw=1, label=r"$s^{-1.5}$")
    ax.set_xlabel("fragment size s (discs)")
    ax.set_ylabel("n(s) (per fragment, per unit size)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{out}_distribution.png", dpi=120)
    plt.close(fig)


def plot_snapshot(res, out):
    from icedem.plot import plot_lattice
    fr = res["frame"]
    lab = res["labels"]
    _, code = np.unique(lab, return_inverse=True)
    # shuffle the colours so that neighbouring fragments differ
    perm = np.random.default_rng(1).permutation(code.max() + 1)
    plot_lattice(fr.positions, np.asarray(fr["radius"], float), disc_values=perm[code],
                 out=f"{out}_snapshot.png")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("dumps", nargs="+")
    p.add_argument("--out", default="fragmentation")
    p.add_argument("--n-boot", type=int, default=100)
    p.add_argument("--no-plot", action="store_true")
    a = p.parse_args(argv)
    results = [analyse(d, a.n_boot) for d in a.dumps]
    lines = [report(r) for r in results]
    Path(f"{a.out}_results.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    if not a.no_plot:
        plot_distributions(results, a.out)
        plot_snapshot(results[len(results) // 2], a.out)
    return results


if __name__ == "__main__":
    main()
