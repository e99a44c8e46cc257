#!/usr/bin/env python
"""Scan the frictional patch length Lf of examples/slope and find the critical
length at which the block starts to slide.

    python slope_scan.py [--lf 0 10 20 ...] [--jobs 2] [--trun 2.0] [--out slope]

Runs `lmp -in in.slope -var Lf LF` for each Lf (jobs in parallel, 1 rank each;
lmp from $ICEDEM_LMP or icedem.runtime), reads the RESULT line (centre-of-mass
velocity along the slope trun after the tilt, displacement, broken beams),
fits v = a (Lf_c - Lf) t-like straight line to the sliding runs
(v > vstick), reports the critical Lf (where the line reaches 0) against the
static estimate Lf_crit = L tan(slope) / mu, writes <out>_scan.txt and
<out>_scan.png.  --fragments DUMP: fragment sizes of a final dump instead.
"""

import argparse
import re
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
RES = re.compile(r"^RESULT Lf (\S+) slope (\S+) mu (\S+) ecfac (\S+) vcm (\S+) dx (\S+) "
                 r"broken (\S+) of (\S+) t (\S+)", re.M)


def run_one(lf, extra=(), workdir=HERE, log=None):
    from icedem.runtime import run_deck

    res = run_deck(Path(workdir, "in.slope"), workdir, args=["-var", "Lf", f"{lf:g}", *extra],
                   check=False, timeout=None)
    out = res.output
    if log:
        Path(workdir, log.format(lf=f"{lf:g}")).write_text(out)
    m = RES.search(out)
    if res.returncode or not m:
        raise RuntimeError(f"in.slope Lf={lf} failed:\n{out[-3000:]}")
    keys = ["Lf", "slope", "mu", "ecfac", "vcm", "dx", "broken", "nbeams", "t"]
    return dict(zip(keys, map(float, m.groups())))


def critical_length(lf, v, vstick):
    """Straight line through the sliding runs (v > vstick), Lf where it is 0."""
    lf, v = np.asarray(lf), np.asarray(v)
    ok = v > vstick
    if ok.sum() < 2:
        return float("nan"), (float("nan"), float("nan"))
    p = np.polyfit(lf[ok], v[ok], 1)
    return float(-p[1] / p[0]), tuple(p)


def params():
    txt = (HERE / "params.block").read_text()
    return {m.group(1): float(m.group(2))
            for m in re.finditer(r"variable\s+(\w+)\s+equal\s+(\S+)", txt)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lf", type=float, nargs="+",
                    default=[0, 10, 20, 25, 28, 30, 32, 35, 40, 50])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--trun", type=float, default=2.0)
    ap.add_argument("--slope", type=float, default=15.0)
    ap.add_argument("--mu", type=float, default=0.5)
    ap.add_argument("--vstick", type=float, default=0.02, help="m/s: below = stuck")
    ap.add_argument("--out", default="slope")
    a = ap.parse_args(argv)
    extra = ["-var", "trun", f"{a.trun:g}", "-var", "slope", f"{a.slope:g}", "-var", "mu",
             f"{a.mu:g}"]
    with ThreadPoolExecutor(a.jobs) as ex:
        res = list(ex.map(lambda lf: run_one(lf, extra, log="log.scan.Lf{lf}"), a.lf))
    L = params()["Lblock"]
    th = np.radians(a.slope)
    est = L * np.tan(th) / a.mu
    lf = np.array([r["Lf"] for r in res])
    v = np.array([r["vcm"] for r in res])
    lc, p = critical_length(lf, v, a.vstick)
    g = 9.81
    lines = [f"# block L = {L:.2f} m, slope {a.slope:g} deg, mu = {a.mu:g}, v after "
             f"{a.trun:g} s of tilt (+ ramp)", "# Lf(m) vcm(m/s) dx(m) broken "
             "v_rigid(m/s, a = g(sin - mu cos Lf/L) over t)"]
    for r in res:
        arig = g * (np.sin(th) - a.mu * np.cos(th) * r["Lf"] / L)
        lines.append(f"{r['Lf']:6.1f} {r['vcm']:10.4f} {r['dx']:9.4f} {int(r['broken']):5d} "
                     f"{max(arig, 0) * r['t']:8.4f}")
    lines.append(f"critical Lf (zero of the straight line through the sliding runs): {lc:.2f} m;"
                 f" static estimate L tan(slope)/mu = {est:.2f} m; ratio {lc / est:.3f}")
    Path(f"{a.out}_scan.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(lf, v, "o", label="ICEDEM")
    xx = np.linspace(0, max(lf), 100)
    t = res[0]["t"]
    ax.plot(xx, np.maximum(g * (np.sin(th) - a.mu * np.cos(th) * xx / L), 0) * t, "k--",
            label="rigid block, uniform normal stress")
    if np.isfinite(lc):
        ax.plot(xx[xx <= lc], np.polyval(p, xx[xx <= lc]), "C0-", lw=1,
                label=f"fit: critical Lf = {lc:.1f} m")
    ax.axvline(est, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("frictional patch length Lf (m)")
    ax.set_ylabel(f"block velocity after {t:.2f} s (m/s)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{a.out}_scan.png", dpi=120)
    return res, lc, est


if __name__ == "__main__":
    sys.exit(main() and 0)
