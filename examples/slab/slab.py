"""Slab-on-a-slope creep benchmark: runs and the profile plot.

    python slab.py --ny 16              # one slab (results/slab_ny16.json, runs/ny16/)
    python slab.py --report             # slab_profile.png from all results/*.json

See README.md; the scene and the analysis are in slablib.py.
"""

import argparse
import json
import shutil
from pathlib import Path

import numpy as np

from slablib import Slab, run

HERE = Path(__file__).resolve().parent


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nx", type=int, default=24)
    ap.add_argument("--ny", type=int, default=16, help="rows including the frozen bed row")
    ap.add_argument("--tau-b", type=float, default=0.1)
    ap.add_argument("--T", type=float, default=4000.0)
    ap.add_argument("--t0", type=float, default=200.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--report", action="store_true", help="only plot the stored results")
    a = ap.parse_args()
    if not a.report:
        s = Slab(nx=a.nx, ny=a.ny, tau_b=a.tau_b, T=a.T, t0=a.t0, seed=a.seed)
        tag = f"ny{a.ny}" + (f"_nx{a.nx}" if a.nx != 24 else "") + (f"_s{a.seed}" if a.seed != 1 else "")
        wd = HERE / "runs" / tag
        res, _ = run(s, wd)
        (HERE / "results").mkdir(exist_ok=True)
        (HERE / "results" / f"slab_{tag}.json").write_text(json.dumps(res, indent=1))
        print(f"{tag}: max |u - Nye(A_cal)|/u_s = {res['dev_cal']:.3f}, u_s/Nye = {res['surface_ratio_cal']:.3f}, "
              f"fit n = {res['fit']['n']:.2f} A = {res['fit']['A']:.3g}, shape dev n=3 {res['shape_dev_n3']:.3f} n=1 {res['shape_dev_n1']:.3f} (dev {res['dev_fit']:.3f}), "
              f"loop {res['loop_s']:.0f} s")
    report()


def report():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = sorted((HERE / "results").glob("slab_*.json"), key=lambda f: json.loads(f.read_text())["ny"])
    fig, axs = plt.subplots(1, 2, figsize=(10, 5))
    for k, f in enumerate(files):
        r = json.loads(f.read_text())
        z = np.array(r["z"]) / r["H"]
        us = r["u_nye_cal"][-1]
        c = f"C{k}"
        lab = f"N = {r['N']} rows (H = {r['H']:.1f})"
        axs[0].errorbar(np.array(r["u"]) / us, z, xerr=np.array(r["u_err"]) / us, fmt="o", ms=3, color=c, label=lab)
        axs[0].plot(np.array(r["u_nye_cal"]) / us, z, "-", color=c, lw=1)
        axs[0].plot(np.array(r["u_fit"]) / us, z, ":", color=c, lw=1)
        axs[1].plot(np.array(r["u"][1:]) / r["u"][-1], z[1:], "o", ms=3, color=c,
                    label=f"N = {r['N']}: fit n = {r['fit']['n']:.2f}")
    zz = np.linspace(0, 1, 200)
    axs[1].plot(1 - (1 - zz) ** 4, zz, "k-", lw=1, label="Nye, n = 3")
    axs[1].plot(1 - (1 - zz) ** 2, zz, "k--", lw=1, label="linear law, n = 1")
    axs[0].set_xlabel("u / u_s(Nye, calibrated A, n = 3)")
    axs[0].set_ylabel("z / H")
    axs[0].set_title("points: measured; line: Nye (creep calibration); dotted: fit")
    axs[0].legend(fontsize=8)
    axs[1].set_xlabel("u / u(surface)")
    axs[1].set_title("normalised shape")
    axs[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "slab_profile.png", dpi=120)
    print("wrote slab_profile.png")


if __name__ == "__main__":
    main()
