#!/usr/bin/env python
# SPDX-License-Identifier: GPL-2.0-or-later
"""Fragments of a sliding, disintegrating block of examples/slope.

    python slope_fragments.py [--run] [--lf 20] [--ecfac 0.1] [--tag weak] [--boot 200]

--run: runs `lmp -in in.slope -var Lf LF -var ecfac E -var fragdt 0.05 -var tag TAG`
(the example's deck, 1 rank, about 15 s) in studies/slope/output first (see
slope_scan.prepare); otherwise output/frag.TAG.dump must exist.  For every
dumped frame (every 0.05 s of the hold at the slope angle) the fragment sizes
(discs per fragment, from c_frag; beam-less discs are singletons) are
counted; for the first frames with more than 100, 400 and 800 fragments the
log-binned distribution, the maximum-likelihood power law (s_min by KS,
bootstrap error) and the power law with exponential cut-off (s_min = 1) are
written to output/<tag>_fragments.txt and drawn in output/<tag>_fragments.png
(--figure) with the number of fragments and the largest one over time.
slope_scan.py runs this for the study's results.txt and weak_fragments.png.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
OUTPUT = HERE / "output"

from icedem.fragments import (fit_power_law, fit_power_law_cutoff,  # noqa: E402
                              log_binned_distribution, sizes_from_labels)
from icedem.io import read_dump  # noqa: E402

THRESHOLDS = (100, 400, 800)


def frame_sizes(frame):
    lab = np.asarray(frame["c_frag"], float).astype(np.int64)
    ids = np.asarray(frame["id"], float).astype(np.int64)
    return sizes_from_labels(np.where(lab == 0, -ids, lab))


def analyse(dump, n_boot=200, t0_step=None, dt=None):
    frames = read_dump(dump)
    series = []
    for f in frames:
        s = frame_sizes(f)
        series.append((int(f.step), len(s), int(s[0]), int(np.sum(s == 1)), s))
    picked = []
    for th in THRESHOLDS:
        for row in series:
            if row[1] > th:
                if row not in picked:
                    picked.append(row)
                break
    fits = []
    for step, nf, big, single, s in picked:
        pl = fit_power_law(s, s_min=None, n_boot=n_boot)
        try:
            cf = fit_power_law_cutoff(s, s_min=1, n_boot=min(n_boot, 100))
        except Exception as exc:  # noqa: BLE001 - report, do not hide
            cf = exc
        fits.append((step, nf, big, single, s, pl, cf))
    return series, fits


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--run", action="store_true")
    ap.add_argument("--lf", type=float, default=20.0)
    ap.add_argument("--ecfac", type=float, default=0.1)
    ap.add_argument("--tag", default="weak")
    ap.add_argument("--boot", type=int, default=200)
    ap.add_argument("--workdir", default=str(OUTPUT))
    ap.add_argument("--figure", default=None, help="default: WORKDIR/TAG_fragments.png")
    a = ap.parse_args(argv)
    wd = Path(a.workdir)
    lines = []
    if a.run:
        sys.path.insert(0, str(HERE))
        from slope_scan import prepare, run_one
        prepare(wd)
        r = run_one(a.lf, ["-var", "ecfac", f"{a.ecfac:g}", "-var", "fragdt", "0.05",
                           "-var", "tag", a.tag], wd, log=f"log.{a.tag}")
        lines.append(f"RESULT Lf {r['Lf']:g} ecfac {r['ecfac']:g}: vcm {r['vcm']:.4f} m/s, "
                     f"broken {int(r['broken'])} of {int(r['nbeams'])}")
    dump = wd / f"frag.{a.tag}.dump"
    series, fits = analyse(dump, a.boot)
    n = series[0][2] if series[0][1] == 1 else sum(series[0][4])
    lines.append(f"# {dump.name}: {n} discs; step n_fragments largest singletons")
    lines += [f"{st} {nf} {big} {sg}" for st, nf, big, sg, _ in series]
    for step, nf, big, single, s, pl, cf in fits:
        lines.append(f"# step {step}: {nf} fragments, largest {big}, {single} singletons, "
                     f"sizes>1: {sorted(s[s > 1].tolist(), reverse=True)}")
        c, dens, cnt, edges = log_binned_distribution(s, 5)
        lines.append("#   log-binned n(s): " + ", ".join(
            f"[{edges[k]:g},{edges[k + 1]:g}) {cnt[k]}" for k in range(len(cnt)) if cnt[k]))
        lines.append(f"#   power law: tau = {pl.tau:.3f} +- {pl.tau_err:.3f} (s_min {pl.s_min:g}, "
                     f"n_tail {pl.n_tail}, KS {pl.ks:.3f})")
        if isinstance(cf, Exception):
            lines.append(f"#   cut-off fit failed: {cf}")
        else:
            lines.append(f"#   cut-off: tau = {cf.tau:.3f} +- {cf.tau_err:.3f}, s_c = {cf.s_c:.3g} "
                         f"(x/÷ {cf.s_c_factor:.2f}), KS {cf.ks:.3f}")
    out = wd / f"{a.tag}_fragments.txt"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for k, (step, nf, big, single, s, pl, cf) in enumerate(fits):
        c, dens, cnt, _ = log_binned_distribution(s, 5)
        ok = cnt > 0
        ax1.loglog(c[ok], dens[ok], "os^"[k % 3], color=f"C{k}",
                   label=f"step {step}: {nf} fragments, tau = {pl.tau:.2f} ± {pl.tau_err:.2f}")
    ax1.set_xlabel("fragment size s (discs)")
    ax1.set_ylabel("n(s) (log-binned, per size)")
    ax1.legend(fontsize=7)
    st = np.array([r[0] for r in series])
    ax2.plot(st, [r[1] for r in series], "o-", label="number of fragments")
    ax2.plot(st, [r[2] for r in series], "s-", label="largest fragment (discs)")
    ax2.set_xlabel("step")
    ax2.legend(fontsize=8)
    fig.suptitle(f"examples/slope, Lf = {a.lf:g} m, ecfac = {a.ecfac:g}: sliding block")
    fig.tight_layout()
    fig.savefig(a.figure or wd / f"{a.tag}_fragments.png", dpi=120)
    plt.close(fig)
    return lines


if __name__ == "__main__":
    main()
