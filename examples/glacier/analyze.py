#!/usr/bin/env python3
"""Figures and numbers of the glacier scene (in.glacier).

Reads dump.glacier (id type x y z radius vx vy c_frag c_nb every `every`
steps) and breaks.glacier (break events, compute icedem/breaks), and writes
into output/ (git-ignored; --prefix output/glacier; the committed figures of
the reference run are in reference/, a name this script does not write):
  - glacier_snapshots.png : four snapshots, discs coloured by fragment
                            (icedem.plot.plot_frame; body grey)
  - glacier_damage.png    : one snapshot coloured by speed and by damage
                            (fraction of its beams a disc has lost)
  - glacier_calving.png   : calving time series: ice detached from the body,
                            pieces present, broken beams
  - glacier_bergs.png     : size distribution of all pieces detached from the
                            body (log bins) with the maximum-likelihood power
                            law and its bootstrap error
  - glacier_calving.gif   : animation of the front (icedem.plot.animate)
  - glacier_results.txt   : the numbers quoted in README.md
The glacier body is the largest fragment of a frame.  A calved piece is a
fragment holding discs that have just left the body, counted once, when it
leaves, with the number of discs that left (icedem.fragments.calving_events:
bergs and bergy bits down to one disc; a piece re-joined to the front by the
creep rule and detached again is not counted twice).  Every other fragment of
at least --min-berg discs present in a frame is an iceberg in the table.

    python analyze.py [--dump dump.glacier] [--events breaks.glacier] [--dt 2e-4] [--no-gif]
                      [--prefix output/glacier]
"""

import argparse
import sys
from pathlib import Path

import numpy as np

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from icedem.fragments import calving_events, fit_power_law, sizes_from_labels  # noqa: E402
from icedem.io import iter_dump, read_break_events  # noqa: E402
from icedem.plot import FragmentColors, animate, plot_frame, plot_size_distribution  # noqa: E402


OUTPUTS = ("_snapshots.png", "_damage.png", "_calving.png", "_bergs.png", "_calving.gif",
           "_results.txt")
DEFAULT_PREFIX = "output/glacier"


def output_paths(prefix=DEFAULT_PREFIX):
    """The files main() may write for this prefix (tests/python/test_example_outputs.py
    checks that git ignores them)."""
    return [f"{prefix}{s}" for s in OUTPUTS]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--dump", default="dump.glacier")
    ap.add_argument("--events", default="breaks.glacier")
    ap.add_argument("--dt", type=float, default=2.0e-4, help="time step of the run (s)")
    ap.add_argument("--min-berg", type=int, default=5)
    ap.add_argument("--prefix", default=DEFAULT_PREFIX,
                    help="output names: PREFIX_snapshots.png, ... (default output/glacier)")
    ap.add_argument("--water", type=float, default=100.0, help="water level (m) for the figures")
    ap.add_argument("--no-gif", action="store_true", help="no animation")
    ap.add_argument("--gif-every", type=int, default=2, help="every K-th frame in the GIF")
    ap.add_argument("--gif-box", type=float, nargs=4, default=(450.0, 640.0, -3.0, 125.0),
                    metavar=("XLO", "XHI", "YLO", "YHI"), help="region shown in the GIF (m)")
    a = ap.parse_args(argv)
    Path(a.prefix).parent.mkdir(parents=True, exist_ok=True)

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

    ev_brk = read_break_events(a.events)
    mode_names = {1: "tension", 2: "compression", 3: "bending"}
    out = []
    out.append(f"frames: {len(frames)} (steps {frames[0].step}..{frames[-1].step}), "
               f"{frames[0].n_atoms} discs")
    out.append(f"brittle break events recorded: {len(ev_brk)}; by mode: " +
               ", ".join(f"{mode_names[m]} {int(np.sum(ev_brk['mode'] == m))}"
                         for m in (1, 2, 3)))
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

    # all pieces detached from the body, each once, when it leaves
    for fr in frames:
        fr.data["area"] = np.pi * fr["radius"] ** 2
    ev = calving_events(frames, weights="area")
    steps = np.array([fr.step for fr in frames])
    n_ev = np.array([np.sum(ev["step"] == st) for st in steps])
    cum = np.array([ev["size"][ev["step"] <= st].sum() for st in steps])
    sz = ev["size"]
    out.append(f"calved pieces (each counted once, when it leaves the body; bergs and bergy "
               f"bits down to 1 disc): {len(sz)} pieces, {int(sz.sum())} discs "
               f"({ev['weight'].sum():.0f} m^2); largest {int(sz.max()) if len(sz) else 0} "
               f"discs; {int(np.sum(sz == 1))} single discs; {int(np.sum(sz >= a.min_berg))} "
               f"of >= {a.min_berg} discs")
    if len(sz):
        first_t = (ev["step"][0] - t0) * a.dt
        last_t = (ev["step"][-1] - t0) * a.dt
        out.append(f"calving events between t = {first_t:.2f} s and {last_t:.2f} s "
                   f"(dump interval {(frames[1].step - frames[0].step) * a.dt:.2f} s)")
    kpk = int(np.argmax(rows[:, 2]))
    pk = sizes_from_labels(frames[kpk]["c_frag"].astype(np.int64))[1:]
    out.append(f"most pieces at once: {len(pk)} fragments besides the body at t = "
               f"{t[kpk]:.2f} s (largest {int(pk.max()) if len(pk) else 0} discs); at the end "
               f"{len(sizes_from_labels(frames[-1]['c_frag'].astype(np.int64))) - 1}")
    fit = None
    if len(sz) >= 30:
        try:
            fit = fit_power_law(sz, discrete=True, n_boot=1000, min_tail=15)
            out.append(f"size distribution of the calved pieces (discs): power law n(s) ~ "
                       f"s^-tau for s >= s_min = {fit.s_min:g} (KS-optimal, {fit.n_tail} of "
                       f"{len(sz)} pieces): tau = {fit.tau:.3f} +- {fit.tau_err:.3f} (bootstrap, "
                       f"1000 resamples), KS distance {fit.ks:.3f}")
            fit1 = fit_power_law(sz, s_min=1, discrete=True, n_boot=1000)
            if fit.s_min != 1:
                out.append(f"  the same with s_min = 1 (all {fit1.n_tail} pieces): tau = "
                           f"{fit1.tau:.3f} +- {fit1.tau_err:.3f}, KS distance {fit1.ks:.3f}")
        except ValueError as e:
            out.append(f"no power-law fit: {e}")
    else:
        out.append(f"only {len(sz)} calved pieces: no power-law fit")

    def water(ax, fr=None):
        ax.axhline(a.water, color="tab:blue", lw=0.8)

    # figures: snapshots coloured by fragment, colours kept per fragment
    colors = FragmentColors()
    picks = [0, int(np.argmax(n_ev > 0)) if np.any(n_ev > 0) else 1, kpk, len(frames) - 1]
    picks = sorted(set(min(k, len(frames) - 1) for k in picks))
    box = tuple(a.gif_box)
    fig, axes = plt.subplots(len(picks), 1, figsize=(8, 3.3 * len(picks)))
    for ax, k in zip(np.atleast_1d(axes), picks):
        fr = frames[k]
        plot_frame(fr, "fragment", ax=ax, colors=colors, linewidth=0.1, box=box,
                   title=f"t = {(fr.step - t0) * a.dt:.1f} s (step {fr.step})")
        water(ax)
    fig.tight_layout()
    fig.savefig(f"{a.prefix}_snapshots.png", dpi=75)
    plt.close(fig)

    if "c_nb" in frames[0].data:
        fig, axes = plt.subplots(2, 1, figsize=(8, 6.6))
        fr = frames[kpk]
        vmax = float(np.percentile(np.hypot(fr["vx"], fr["vy"]), 99))
        for ax, how, lim in zip(axes, ("speed", "damage"), ((0.0, vmax), (0.0, 1.0))):
            plot_frame(fr, how, ax=ax, reference=frames[0], linewidth=0.1, box=box, clim=lim,
                       title=f"{how} (m/s)" if how == "speed" else
                       "damage: fraction of its beams a disc has lost" +
                       f", t = {(fr.step - t0) * a.dt:.1f} s")
            water(ax)
        fig.tight_layout()
        fig.savefig(f"{a.prefix}_damage.png", dpi=75)
        plt.close(fig)

    fig, (ax1, ax3) = plt.subplots(2, 1, figsize=(6.5, 6), sharex=True)
    ax1.plot(t, cum, "o-", ms=3, label="calved discs (cumulative, each disc once)")
    ax1.plot(t, rows[:, 4], "-", lw=1, label="discs outside the body now")
    ax1.set_ylabel("discs")
    ax1.legend(loc="lower right", fontsize=8)
    ax1.set_title("dips: the berg re-joined to the front by re-created beams", fontsize=8)
    ax3.plot(t, rows[:, 2] - 1, "s-", ms=2, lw=0.8, color="tab:green",
             label=f"pieces besides the body now ({int(rows[0, 2]) - 1} loose discs at t = 0)")
    ax3.bar(t, n_ev, width=0.15, color="tab:red", label="pieces calved at this frame")
    ax3.set_yscale("symlog", linthresh=10)
    ax3.set_ylabel("pieces")
    ax3.set_xlabel("time since the threshold was set (s)")
    ax2 = ax3.twinx()
    et = (np.sort(ev_brk["step"]) - t0) * a.dt
    ax2.plot(et, np.arange(1, len(et) + 1), "k--", lw=1, label="broken beams (cumulative)")
    ax2.set_ylabel("brittle breaks")
    ax3.legend(loc="upper right", fontsize=8)
    ax2.legend(loc="center right", fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{a.prefix}_calving.png", dpi=120)
    plt.close(fig)

    if len(sz):
        fig = plot_size_distribution(sz, fit=fit, bins_per_decade=5,
                                     title="all calved pieces (each once)")
        fig.axes[0].set_xlabel("piece size s (discs)")
        fig.savefig(f"{a.prefix}_bergs.png", dpi=120, bbox_inches="tight")
        plt.close(fig)

    if not a.no_gif:
        n = animate(frames, f"{a.prefix}_calving.gif", every=a.gif_every, fps=6, dt=a.dt,
                    box=tuple(a.gif_box), dpi=60, linewidth=0.0, on_frame=water,
                    title="t = {time:.1f} s")
        out.append(f"animation: {a.prefix}_calving.gif, {n} frames")

    text = "\n".join(out)
    print(text)
    with open(f"{a.prefix}_results.txt", "w") as fh:
        fh.write(text + "\n")
        fh.write("\n# calving time series. outside: discs outside the body now (minus those "
                 "outside in the first frame), bergs: fragments of >= min-berg discs now,\n"
                 "# events: pieces leaving the body at this frame, calved: cumulative discs "
                 "of those (each disc once)\n")
        fh.write("# step time n_fragments glacier_body outside outside_area n_bergs events "
                 "calved\n")
        for r, ne, c in zip(rows, n_ev, cum):
            fh.write(f"{int(r[0])} {r[1]:.3f} {int(r[2])} {int(r[3])} {int(r[4])} {r[5]:.1f} "
                     f"{int(r[6])} {int(ne)} {int(c)}\n")
        if len(sz):
            fh.write("\n# calved pieces: step size_discs area_m2\n")
            for e in ev:
                fh.write(f"{int(e['step'])} {int(e['size'])} {e['weight']:.1f}\n")


if __name__ == "__main__":
    main()
