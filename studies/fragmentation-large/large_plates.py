#!/usr/bin/env python
# SPDX-License-Identifier: GPL-2.0-or-later
"""Fragmentation of plates of 1e5 and 1e6 discs (issue 16, item 1).

    python large_plates.py --run     # generate the plates and run them (about 100 core-minutes)
    python large_plates.py           # analyse the dumps: results.txt, PASS/FAIL lines

Plates and runs in examples/fragmentation/output (make_plate.py, in.fragmentation);
the analysis is studies/fragmentation/analyze_fragments.py --stated (the
two-component form at s_min = 3 at every rate, stated in the README before
the runs).  Wall times of the runs go to output/walltimes.txt.
"""

import argparse
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
EX = ROOT / "examples" / "fragmentation"
OUT = EX / "output"
sys.path.insert(0, str(ROOT / "studies" / "fragmentation"))

# (plate radius, rate, seed, ranks): R = 50 m (the example's plate) at the
# same dimensionless rates eps_dot R/(c eps_c) = 1.45, 4.8, 14.5 as R = 167 m
RUNS = [(167, r, s, 1) for s in (1, 2, 3, 4, 5) for r in ("0.03", "0.01", "0.003")] + \
       [(528, "0.03", 1, 2)] + \
       [(50, "0.01", s, 1) for s in range(1, 11)] + \
       [(50, r, s, 1) for r in ("0.033", "0.1") for s in (1, 2, 3)] + \
       [(250, "0.002", 1, 1)]   # added after the others: a lower rate at eps_dot R/(c eps_c) = 1.45


def dump(R, rate, seed):
    return OUT / f"frag.R{R}.{rate}.s{seed}.dump"


def run_all(bin_dir):
    OUT.mkdir(exist_ok=True)
    py, lmp, mpirun = (str(Path(bin_dir) / n) for n in ("python", "lmp", "mpirun"))
    for R, rate, seed, ranks in RUNS:
        data, params = OUT / f"data.R{R}.s{seed}", OUT / f"params.R{R}.s{seed}"
        if not data.exists():
            subprocess.run([py, str(EX / "make_plate.py"), "--radius", str(R), "--seed", str(seed),
                            "--out", str(data), "--params", str(params)], check=True, cwd=OUT)
        if dump(R, rate, seed).exists():
            continue
        tag = f"R{R}.{rate}.s{seed}"
        cmd = ([mpirun, "-np", str(ranks)] if ranks > 1 else []) + \
            [lmp, "-in", str(EX / "in.fragmentation"), "-var", "rate", rate, "-var", "data",
             data.name, "-var", "params", params.name, "-var", "tag", tag, "-log", f"log.{tag}"]
        t0 = time.time()
        subprocess.run(["nice", "-n", "5"] + cmd, check=True, cwd=OUT, stdout=subprocess.DEVNULL)
        with open(OUT / "walltimes.txt", "a") as fh:
            fh.write(f"{tag} wall {time.time() - t0:.1f} s ranks {ranks}\n")


def analyse(n_boot=200):
    import analyze_fragments as A
    dumps = [str(dump(R, rate, seed)) for R, rate, seed, _ in RUNS if dump(R, rate, seed).exists()]
    return A.main(dumps + ["--stated", "--s-min", "3", "--n-boot", str(n_boot),
                           "--results", str(HERE / "results.txt"),
                           "--out", str(HERE / "fragmentation_large")])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--run", action="store_true", help="generate and run the missing plates first")
    p.add_argument("--bin", default=str(ROOT / ".venv" / "bin"), help="python, lmp, mpirun")
    p.add_argument("--n-boot", type=int, default=200)
    a = p.parse_args(argv)
    if a.run:
        run_all(a.bin)
    return analyse(a.n_boot)


if __name__ == "__main__":
    main()
