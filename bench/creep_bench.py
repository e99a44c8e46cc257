#!/usr/bin/env python3
"""Cost of fix icedem/creep: the bench lattice (make_lattice.py) run with the
in.icedem settings, once elastic only and once with creep checks every 10
steps (breaking and re-creation), same steps, 1 rank.  Prints the loop times,
the overhead in % and the numbers of broken/created beams.

    .venv/bin/python bench/creep_bench.py [--nx 100 --ny 100] [--steps 1000] [--repeats 3]
"""

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "python"))
from icedem.io import read_log  # noqa: E402
from icedem.runtime import run_deck  # noqa: E402

CREEP = "fix creep all icedem/creep 10 break {nu0} create 1.2 {rate} maxbeams 6 seed 7\n"


def run(deck, wd):
    out = run_deck(deck, wd, name="in.deck").output
    loop = read_log(out).loops[0].seconds
    builds = int(re.search(r"^Neighbor list builds = (\d+)", out, re.M).group(1))
    return loop, builds, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nx", type=int, default=100)
    ap.add_argument("--ny", type=int, default=100)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--nu0", type=float, default=2.0e12)
    ap.add_argument("--rate", type=float, default=0.2)
    a = ap.parse_args()
    wd = Path(tempfile.mkdtemp(prefix="creep_bench_"))
    subprocess.run([sys.executable, str(HERE / "make_lattice.py"), "-o", str(wd / "data.lattice"),
                    "--nx", str(a.nx), "--ny", str(a.ny)], check=True, capture_output=True)
    base = (HERE / "in.icedem").read_text()
    base = base.replace("variable        data  index data.lattice",
                        "variable        data  index data.lattice\nvariable        steps index %d"
                        % a.steps)
    creep = base.replace("fix             1 all icedem/nve\n",
                         "fix             1 all icedem/nve\n" + CREEP.format(nu0=a.nu0, rate=a.rate))
    creep = creep.replace("thermo_style    custom step ke ebond press",
                          "thermo_style    custom step ke ebond press f_creep[1] f_creep[2] f_creep[3]")
    res = {"elastic": [], "creep": []}
    for _ in range(a.repeats):
        for name, deck in (("elastic", base), ("creep", creep)):
            res[name].append(run(deck, wd))
    te = min(r[0] for r in res["elastic"])
    tc = min(r[0] for r in res["creep"])
    out = res["creep"][0][2]
    last = [ln for ln in out.splitlines() if re.match(rf"^\s*{a.steps}\s", ln)][-1].split()
    print(f"lattice {a.nx}x{a.ny} ({a.nx * a.ny} discs), {a.steps} steps, 1 rank, "
          f"min of {a.repeats}")
    print(f"elastic loop {te:.3f} s ({res['elastic'][0][1]} builds); creep loop {tc:.3f} s "
          f"({res['creep'][0][1]} builds)")
    print(f"creep broken {last[4]}, created {last[5]}, beams now {last[6]}")
    print(f"overhead {100 * (tc / te - 1):.1f} %")


if __name__ == "__main__":
    main()
