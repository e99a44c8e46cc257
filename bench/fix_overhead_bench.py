#!/usr/bin/env python3
"""Cost of fix icedem/buoyancy (and, for comparison, fix icedem/creep) on the
bench lattice with the in.icedem settings, 1 rank.  Runs the elastic deck and
each variant interleaved, --repeats times, and keeps the minimum of the loop
time and of the loop CPU time (loop x the timer's %CPU), the latter being less
sensitive to other jobs on a shared machine.

Variants:
  buoyancy  fix sea all icedem/buoyancy YW 1.0 1e-4 drag/linear 0.05 drag/spin 0.05
            with the water level YW at half the lattice height: the lower half
            of the discs is submerged (every disc pays the level test; the
            submerged ones the segment area, buoyancy and both drags)
  creep     fix creep all icedem/creep 10 break 2e12 create 1.2 0.2 maxbeams 6 seed 7
            (as bench/creep_bench.py)

    .venv/bin/python bench/fix_overhead_bench.py [--nx 100 --ny 100] [--steps 1000]
                                                 [--repeats 5] [--variants buoyancy creep]
"""

import argparse
import math
import os
import re
import sys
import tempfile
from pathlib import Path

from icedem.io import read_log
from icedem.runtime import run_deck

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

FIXES = {
    "buoyancy": "fix sea all icedem/buoyancy {yw} 1.0 1e-4 drag/linear 0.05 drag/spin 0.05\n",
    "creep": "fix creep all icedem/creep 10 break 2e12 create 1.2 0.2 maxbeams 6 seed 7\n",
}


def run(deck, wd, lmp):
    out = run_deck(deck, wd, name="in.deck", log="none", lmp=lmp).output
    log = read_log(out)
    loop = log.loops[0].seconds
    cpu = log.cpu_use[0]
    builds = int(re.search(r"^Neighbor list builds = (\d+)", out, re.M).group(1))
    ke = float([ln for ln in out.splitlines() if re.match(r"^\s*\d+\s+\S+\s+\S+", ln)
                and not ln.strip().startswith("Step")][-1].split()[1])
    return {"loop": loop, "cpu": loop * cpu / 100.0, "builds": builds, "ke": ke}


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nx", type=int, default=100)
    ap.add_argument("--ny", type=int, default=100)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--variants", nargs="+", default=["buoyancy", "creep"], choices=list(FIXES))
    ap.add_argument("--lmp", default=str(ROOT / ".venv/bin/lmp"))
    a = ap.parse_args()
    wd = Path(tempfile.mkdtemp(prefix="fix_overhead_"))
    sys.path.insert(0, str(HERE))
    import make_lattice
    L = make_lattice.build(a.nx, a.ny)
    make_lattice.write(wd / "data.lattice", L)
    ylo, yhi = float(L["x"][:, 1].min()), float(L["x"][:, 1].max())
    yw = 0.5 * (ylo + yhi)
    base = (HERE / "in.icedem").read_text().replace(
        "variable        steps index 1000", f"variable        steps index {a.steps}")
    decks = {"elastic": base}
    for v in a.variants:
        decks[v] = base.replace("fix             1 all icedem/nve\n",
                                "fix             1 all icedem/nve\n" + FIXES[v].format(yw=yw))
        assert decks[v] != base
    load0 = os.getloadavg()
    best = {k: {"loop": math.inf, "cpu": math.inf} for k in decks}
    info = {}
    for _ in range(a.repeats):
        for k, deck in decks.items():
            r = run(deck, wd, a.lmp)
            best[k]["loop"] = min(best[k]["loop"], r["loop"])
            best[k]["cpu"] = min(best[k]["cpu"], r["cpu"])
            info[k] = r
    n = a.nx * a.ny
    print(f"lattice {a.nx}x{a.ny} ({n} discs), {a.steps} steps, 1 rank, min of {a.repeats}; "
          f"load average before {' '.join(f'{x:.2f}' for x in load0)}, after "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}; water level y = {yw:.3f}\n")
    print("| deck | loop (s) | loop CPU (s) | disc-steps per CPU-s | builds | overhead (wall) | "
          "overhead (CPU) |")
    print("|---|---|---|---|---|---|---|")
    e = best["elastic"]
    for k in decks:
        b = best[k]
        print(f"| {k} | {b['loop']:.3f} | {b['cpu']:.3f} | {n * a.steps / b['cpu']:.3e} | "
              f"{info[k]['builds']} | {100 * (b['loop'] / e['loop'] - 1):+.1f} % | "
              f"{100 * (b['cpu'] / e['cpu'] - 1):+.1f} % |")


if __name__ == "__main__":
    main()
