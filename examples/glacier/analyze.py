#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Numbers of the glacier run (in.glacier): front position, calving events, sizes, waiting times.

Reads dump.glacier (id type x y z radius vx vy c_frag c_nb).  The glacier
body is the largest fragment of a frame (compute icedem/fragments); a disc
calves at the first frame in which it has left the body
(icedem.calving.detachments, first_only).  A calving event is all the
discs that leave the body within one time window of --window s
(icedem.calving.group_events, grouping "bins": consecutive windows from the
start of phase 2); its size is their number.  --big sets the size from
which an event counts as an iceberg-sized event.  The front position
x_front(t) is icedem.calving.front_position with the water level: the
median, over bands of the body above the water line, of the band's largest
x + r (the subaerial cliff; below the water line the creep rule re-bonds
calved debris to the foot of the front, which the body then includes).
The size distribution is fitted with icedem.fragments.fit_power_law
(discrete maximum likelihood, s_min chosen by the KS distance unless
--smin is given, bootstrap standard error).  The same analysis with all
figures: icedem calving dump.glacier --dt DT --window 1 --grouping bins
--water 100 --out output/calving (it keeps melted discs out by atom ID).  Writes output/glacier_results.txt
(the numbers README.md quotes) and output/glacier_events.txt (one event a line).

    python analyze.py [--dump dump.glacier] [--dt DT] [--window 1.0] [--big 10]
                      [--above 10] [--prefix output/glacier]
"""

import argparse
import re
import sys
from pathlib import Path

import numpy as np

from icedem.calving import detachments, front_series, group_events
from icedem.fragments import fit_power_law
from icedem.io import DumpFrame, iter_dump

OUTPUTS = ("_results.txt", "_events.txt")
DEFAULT_PREFIX = "output/glacier"


def output_paths(prefix=DEFAULT_PREFIX):
    """The files main() writes for this prefix (tests/python/test_example_outputs.py
    checks that git ignores them)."""
    return [f"{prefix}{s}" for s in OUTPUTS]


def params_value(path, name):
    """A `variable NAME equal VALUE` of glacier.params, or None."""
    try:
        m = re.search(rf"^variable {name} equal (\S+)", Path(path).read_text(), re.M)
    except OSError:
        return None
    return float(m.group(1)) if m else None


def surviving(frames):
    """The frames restricted to the discs of the last frame.

    The deck melts (deletes) discs of the body at the water line; those are
    taken out of every frame, so that each frame holds the same discs
    (calving_events needs that) and a melted disc is not counted as calved."""
    keep = frames[-1]["id"].astype(np.int64)
    out = []
    for fr in frames:
        m = np.isin(fr["id"].astype(np.int64), keep)
        out.append(DumpFrame(fr.step, fr.box, fr.columns,
                             {k: v[m] for k, v in fr.data.items()}, fr.path))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--dump", default="dump.glacier")
    ap.add_argument("--params", default="glacier.params")
    ap.add_argument("--dt", type=float, default=None, help="time step (default: glacier.params)")
    ap.add_argument("--water", type=float, default=None, help="water level (default: glacier.params)")
    ap.add_argument("--window", type=float, default=1.0, help="event window (s)")
    ap.add_argument("--big", type=int, default=10, help="smallest size of a large event (discs)")
    ap.add_argument("--smin", type=float, default=None, help="s_min of the fit (default: KS)")
    ap.add_argument("--prefix", default=DEFAULT_PREFIX)
    a = ap.parse_args(argv)
    dt = a.dt if a.dt is not None else params_value(a.params, "dt")
    water = a.water if a.water is not None else params_value(a.params, "water_level")
    if dt is None or water is None:
        sys.exit("analyze.py: give --dt and --water (no glacier.params found)")
    Path(a.prefix).parent.mkdir(parents=True, exist_ok=True)

    frames = list(iter_dump(a.dump))
    if len(frames) < 2:
        sys.exit(f"analyze.py: fewer than two frames in {a.dump}")
    n_melted = frames[0].n_atoms - frames[-1].n_atoms
    fs = front_series(frames, dt, water=water)         # all discs of each frame
    front = np.column_stack([fs["step"], fs["front"]])
    frames = surviving(frames)
    t0 = frames[0].step * dt
    ev = detachments(frames, dt)
    events = group_events(ev, a.window, grouping="bins")
    ts, size, pieces = events["time"], events["size"], events["n_pieces"]
    big = size >= a.big
    wait = np.diff(ts)
    wait_big = np.diff(ts[big])
    fit = None
    if len(size) >= 5:
        try:
            fit = fit_power_law(size, s_min=a.smin, n_boot=500, seed=1, min_tail=5)
        except ValueError:
            fit = None

    with open(f"{a.prefix}_events.txt", "w") as fh:
        fh.write(f"# calving events of {a.dump}: discs leaving the body within {a.window:g} s "
                 "windows\n# t_start(s) size(discs) pieces\n")
        for t, s, p in zip(ts, size, pieces):
            fh.write(f"{t:.3f} {s} {p}\n")
    x0 = front[0, 1]
    lines = [
        f"frames {len(frames)}, phase-2 time {(frames[-1].step - frames[0].step) * dt:.2f} s, "
        f"dt {dt:.4g} s, water level {water:g} m",
        f"front (x_front of the body above the water line): {x0:.1f} m at the start, "
        f"{front[-1, 1]:.1f} m at the end, min {np.nanmin(front[:, 1]):.1f}, "
        f"max {np.nanmax(front[:, 1]):.1f}",
        f"calved discs {int(ev['size'].sum()) if len(ev) else 0} in {len(ev)} pieces; "
        f"melted discs {n_melted}",
        f"events ({a.window:g} s windows): {len(size)}; of >= {a.big} discs: {int(big.sum())}; "
        f"largest {int(size.max()) if len(size) else 0}",
        f"waiting time between events: mean {wait.mean():.2f} s, median {np.median(wait):.2f} s"
        if len(wait) else "waiting time: fewer than two events",
        f"waiting time between events >= {a.big}: mean {wait_big.mean():.2f} s"
        if len(wait_big) else f"waiting time between events >= {a.big}: fewer than two",
        (f"power law p(s) ~ s^-tau on s >= {fit.s_min:g} (discrete ML, {fit.n_tail} of "
         f"{fit.n_total} events): tau = {fit.tau:.2f} +- {fit.tau_err:.2f} (500 bootstraps), "
         f"KS {fit.ks:.3f}") if fit else "power law: fewer than 5 events, no fit",
    ]
    with open(f"{a.prefix}_results.txt", "w") as fh:
        fh.write("\n".join(lines) + "\n")
        fh.write("# t(s) x_front(m)\n")
        for st, xf in front:
            fh.write(f"{st * dt - t0:.3f} {xf:.2f}\n")
    print("\n".join(lines))
    return dict(events=size, times=ts, front=front, fit=fit, pieces=ev)


if __name__ == "__main__":
    main()
