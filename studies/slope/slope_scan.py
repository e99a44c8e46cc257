#!/usr/bin/env python
# SPDX-License-Identifier: GPL-2.0-or-later
"""Scan the frictional patch length Lf of examples/slope and find the critical
length at which the block starts to slide; then the weak-ice variant
(slope_fragments.py).  Writes the study's one results file.

    python slope_scan.py [--lf 0 10 20 ...] [--jobs 2] [--trun 2.0] [--no-fragments]

The deck and the block generator are those of the example
(ROOT/examples/slope/in.slope, make_block.py); the runs happen in
studies/slope/output/ (untracked: data.block, params.block, dumps, one screen
log per run).  For each Lf: `lmp -in in.slope -var Lf LF` (jobs in parallel,
1 rank each; lmp from $ICEDEM_LMP or icedem.runtime), the RESULT line
(centre-of-mass velocity along the slope trun after the tilt, displacement,
broken beams); a straight line v(Lf) through the sliding runs (v > vstick)
gives the critical Lf where it reaches 0, reported against the static
estimate Lf_crit = L tan(slope) / mu.  Then (unless --no-fragments) the
weak-ice variant of slope_fragments.py.  Writes results.txt (both parts),
slope_scan.png and weak_fragments.png here.
"""

import argparse
import re
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
EXAMPLE = ROOT / "examples" / "slope"          # in.slope, make_block.py
OUTPUT = HERE / "output"                        # runs (untracked, .gitignore)
RESULTS = HERE / "results.txt"
LF_DEFAULT = [0, 10, 20, 25, 30, 32, 34, 36, 38, 40, 45, 50]
RES = re.compile(r"^RESULT Lf (\S+) slope (\S+) mu (\S+) ecfac (\S+) vcm (\S+) dx (\S+) "
                 r"broken (\S+) of (\S+) t (\S+)", re.M)


def prepare(workdir=OUTPUT, argv=()):
    """Write the example's block (make_block.py ARGV) into workdir once; returns workdir."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    if not (workdir / "data.block").is_file() or not (workdir / "params.block").is_file():
        sys.path.insert(0, str(EXAMPLE))
        import make_block
        make_block.main(["--out", str(workdir / "data.block"),
                         "--params", str(workdir / "params.block"), *argv])
    return workdir


def run_one(lf, extra=(), workdir=OUTPUT, log=None):
    """One run of examples/slope/in.slope in workdir (which holds data.block and
    params.block, see prepare); returns the RESULT line as a dict."""
    from icedem.runtime import run_deck

    res = run_deck(EXAMPLE / "in.slope", workdir, args=["-var", "Lf", f"{lf:g}", *extra],
                   log="none", check=False, timeout=None)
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


def params(workdir=OUTPUT):
    txt = (Path(workdir) / "params.block").read_text()
    return {m.group(1): float(m.group(2))
            for m in re.finditer(r"variable\s+(\w+)\s+equal\s+(\S+)", txt)}


def scan(a, workdir=OUTPUT):
    """Run the scan; returns (result lines, runs, Lf_c, fit, estimate)."""
    extra = ["-var", "trun", f"{a.trun:g}", "-var", "slope", f"{a.slope:g}", "-var", "mu",
             f"{a.mu:g}"]
    with ThreadPoolExecutor(a.jobs) as ex:
        res = list(ex.map(lambda lf: run_one(lf, extra, workdir, log="log.scan.Lf{lf}"), a.lf))
    L = params(workdir)["Lblock"]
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
    return lines, res, lc, p, est, L


def plot_scan(res, lc, p, est, L, a, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    g, th = 9.81, np.radians(a.slope)
    lf = np.array([r["Lf"] for r in res])
    v = np.array([r["vcm"] for r in res])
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
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lf", type=float, nargs="+", default=LF_DEFAULT)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--trun", type=float, default=2.0)
    ap.add_argument("--slope", type=float, default=15.0)
    ap.add_argument("--mu", type=float, default=0.5)
    ap.add_argument("--vstick", type=float, default=0.02, help="m/s: below = stuck")
    ap.add_argument("--no-fragments", action="store_true",
                    help="skip the weak-ice variant (results.txt then holds the scan only)")
    ap.add_argument("--workdir", default=str(OUTPUT))
    ap.add_argument("--results", default=str(RESULTS))
    a = ap.parse_args(argv)
    wd = prepare(a.workdir)
    lines, res, lc, p, est, L = scan(a, wd)
    print("\n".join(lines), flush=True)
    plot_scan(res, lc, p, est, L, a, HERE / "slope_scan.png")
    text = ["## 1. critical frictional length: python slope_scan.py "
            + " ".join(argv if argv is not None else sys.argv[1:])] + lines
    if not a.no_fragments:
        sys.path.insert(0, str(HERE))
        import slope_fragments
        flines = slope_fragments.main(["--run", "--workdir", str(wd),
                                       "--figure", str(HERE / "weak_fragments.png")])
        text += ["", "## 2. weak-ice variant: slope_fragments.py --run (Lf = 20 m, ecfac = 0.1)"]
        text += flines
    Path(a.results).write_text("\n".join(text) + "\n")
    return res, lc, est


if __name__ == "__main__":
    sys.exit(main() and 0)
