#!/usr/bin/env python3
"""Figures and numbers of the glacier scene (in.glacier).

Reads dump.glacier (id type x y radius vx vy c_frag every `every` steps) and
breaks.glacier (break events, compute icedem/breaks), and writes
  - glacier_snapshots.png : four snapshots, discs coloured by fragment
  - glacier_calving.png   : calved ice (discs not in the glacier body) and
                            broken beams against time
  - glacier_bergs.png     : iceberg size distribution (log bins) with the
                            maximum-likelihood power-law fit
  - glacier_results.txt   : the numbers quoted in README.md
The glacier body is the largest fragment; every other fragment of at least
--min-berg discs is an iceberg (smaller ones are counted as debris).

    python analyze.py [--dump dump.glacier] [--events breaks.glacier] [--dt 2e-4]
"""

import argparse
import sys

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from icedem.fragments import fit_power_law, sizes_from_labels  # noqa: E402
from icedem.io import iter_dump, read_break_events  # noqa: E402
from icedem.plot import plot_lattice, plot_size_distribution  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--dump", default="dump.glacier")
    ap.add_argument("--events", default="breaks.glacier")
    ap.add_argument("--dt", type=float, default=2.0e-4, help="time step of the run (s)")
    ap.add_argument("--min-berg", type=int, default=5)
    ap.add_argument("--prefix", default="glacier")
    a = ap.parse_args(argv)

    frames = list(iter_dump(a.dump))
    if not frames:
        sys.exit(f"analyze.py: no frames in {a.dump}")
    t0 = frames[0].step
    rows = []
    for fr in frames:
        lab = fr["c_frag"].astype(np.int64)
        area = np.pi * fr["radius"] ** 2
        sz = sizes_from_labels(lab)
        sa = sizes_from_labels(lab, area)
        bergs = sz[1:][sz[1:] >= a.min_berg]
        rows.append((fr.step, (fr.step - t0) * a.dt, len(sz), sz[0], int(sz[1:].sum()),
                     float(sa[1:].sum()), len(bergs)))
    rows = np.array(rows)
    t = rows[:, 1]

    ev = read_break_events(a.events)
    mode_names = {1: "tension", 2: "compression", 3: "bending"}
    out = []
    out.append(f"frames: {len(frames)} (steps {frames[0].step}..{frames[-1].step}), "
               f"{frames[0].n_atoms} discs")
    out.append(f"brittle break events recorded: {len(ev)}; by mode: " +
               ", ".join(f"{mode_names[m]} {int(np.sum(ev['mode'] == m))}" for m in (1, 2, 3)))
    # discs detached already in the first frame (e.g. loose discs of the
    # lattice) are not calving
    rows[:, 4] -= rows[0, 4]
    rows[:, 5] -= rows[0, 5]
    rows[:, 6] -= rows[0, 6]
    first = rows[np.argmax(rows[:, 6] > 0)] if np.any(rows[:, 6] > 0) else None
    if first is not None:
        out.append(f"first iceberg (>= {a.min_berg} discs) seen at t = {first[1]:.2f} s after "
                   "the threshold was set (dump interval resolution)")
    out.append(f"at the end (t = {t[-1]:.2f} s): glacier body {int(rows[-1, 3])} discs, "
               f"calved {int(rows[-1, 4])} discs ({rows[-1, 5]:.0f} m^2), "
               f"{int(rows[-1, 6])} icebergs of >= {a.min_berg} discs")

    last = frames[-1]
    lab = last["c_frag"].astype(np.int64)
    sz = sizes_from_labels(lab)[1:]          # without the glacier body
    fit = None
    if len(sz) >= 30:
        try:
            fit = fit_power_law(sz, discrete=True, n_boot=200, min_tail=15)
            out.append(f"iceberg sizes (discs): {len(sz)} pieces, power law n(s) ~ s^-tau above "
                       f"s_min = {fit.s_min:g} ({fit.n_tail} pieces): tau = {fit.tau:.2f} "
                       f"+- {fit.tau_err:.2f} (bootstrap), KS distance {fit.ks:.3f}")
        except ValueError as e:
            out.append(f"no power-law fit: {e}")
    else:
        out.append(f"only {len(sz)} calved pieces: no power-law fit")

    # figures
    fig, axes = plt.subplots(4, 1, figsize=(9, 11))
    for ax, k in zip(axes, np.linspace(0, len(frames) - 1, 4).round().astype(int)):
        fr = frames[k]
        lab = fr["c_frag"].astype(np.int64)
        big = np.bincount(np.where(lab > 0, lab, 0)).argmax() if np.any(lab > 0) else 0
        vals = np.where(lab == big, -1, np.where(lab == 0, -2 - fr["id"], lab))
        plot_lattice(fr.positions, fr["radius"], disc_values=vals, ax=ax,
                     title=f"t = {(fr.step - t0) * a.dt:.1f} s (step {fr.step})")
        ax.axhline(100.0, color="tab:blue", lw=0.8)
        ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(f"{a.prefix}_snapshots.png", dpi=75)

    fig, ax1 = plt.subplots(figsize=(6, 4))
    ax1.plot(t, rows[:, 4], "o-", label="calved discs")
    ax1.plot(t, rows[:, 6], "s-", label=f"icebergs (>= {a.min_berg} discs)")
    ax1.set_xlabel("time since the threshold was set (s)")
    ax1.set_ylabel("count")
    ax2 = ax1.twinx()
    et = (np.sort(ev["step"]) - t0) * a.dt
    ax2.plot(et, np.arange(1, len(et) + 1), "k-", lw=1, label="broken beams (cumulative)")
    ax2.set_ylabel("broken beams")
    ax1.legend(loc="upper left")
    ax2.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(f"{a.prefix}_calving.png", dpi=120)

    if len(sz):
        plot_size_distribution(sz, fit=fit, out=f"{a.prefix}_bergs.png",
                               title="calved pieces at the end (discs)")

    text = "\n".join(out)
    print(text)
    with open(f"{a.prefix}_results.txt", "w") as fh:
        fh.write(text + "\n")
        fh.write("\n# step time n_fragments glacier_body calved_discs calved_area n_bergs\n")
        for r in rows:
            fh.write(f"{int(r[0])} {r[1]:.3f} {int(r[2])} {int(r[3])} {int(r[4])} {r[5]:.1f} "
                     f"{int(r[6])}\n")


if __name__ == "__main__":
    main()
