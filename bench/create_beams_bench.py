#!/usr/bin/env python3
"""Cost of icedem/create_beams: wall time and peak memory at N discs on 1 and 2 ranks.

The discs of bench/make_lattice.py (triangular lattice with noise) without their
beams; the deck reads them and joins them with `icedem/create_beams all 1.2 1`.
The time of the command is the wall time of that deck minus the same deck without
the command (read_data and start-up); the peak RSS is that of the largest rank
(getrusage of a fresh wrapper process's children).

    .venv/bin/python bench/create_beams_bench.py --nx 1000 --ny 1000   # 1e6 discs
    .venv/bin/python bench/create_beams_bench.py --nx 100 --ny 100     # quick look
"""

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

DECK = """dimension 2
units lj
atom_style bpm/sphere
boundary p p p
newton on off
comm_modify vel yes cutoff 3.0
special_bonds lj 0 1 1 coul 1 1 1
read_data {data}
{command}
"""


def strip_bonds(src, dst):
    """The data file of make_lattice.py without its Bonds section (and bond count 0)."""
    out, skip = [], False
    for line in Path(src).read_text().splitlines():
        if line.strip() == "Bonds":
            skip = True
            continue
        if skip:
            continue
        line = re.sub(r"^\d+ bonds$", "0 bonds", line)
        out.append(re.sub(r"^\d+ extra bond per atom$", "9 extra bond per atom", line))
    Path(dst).write_text("\n".join(out) + "\n")


def run(deck, wd, ranks, lmp, mpirun):
    (wd / "in.cb").write_text(deck)
    cmd = [lmp, "-in", "in.cb", "-log", "log.cb", "-nocite"]
    if ranks > 1:
        cmd = [mpirun, "-np", str(ranks)] + cmd
    # a fresh wrapper per run, so that its children's peak RSS is this run's alone
    # (the largest of the ranks: Linux keeps the maximum over reaped descendants)
    wrap = ("import resource, subprocess, sys, time; t = time.perf_counter(); "
            "p = subprocess.run(sys.argv[1:]); w = time.perf_counter() - t; "
            "print('@@', w, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, p.returncode)")
    p = subprocess.run([sys.executable, "-c", wrap] + cmd, cwd=wd, capture_output=True, text=True)
    m = re.search(r"^@@ (\S+) (\d+) (\d+)$", p.stdout, re.M)
    if not m or m.group(3) != "0":
        sys.exit(p.stdout[-3000:] + p.stderr[-3000:])
    return float(m.group(1)), int(m.group(2)) / 1024.0, p.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=1000)
    ap.add_argument("--ny", type=int, default=1000)
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--lmp", default=str(ROOT / ".venv/bin/lmp"))
    ap.add_argument("--mpirun", default=str(ROOT / ".venv/bin/mpirun"))
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        wd = Path(tmp)
        subprocess.run([sys.executable, str(ROOT / "bench" / "make_lattice.py"), "--nx",
                        str(a.nx), "--ny", str(a.ny), "-o", str(wd / "full.data")],
                       check=True, capture_output=True)
        strip_bonds(wd / "full.data", wd / "discs.data")
        n = a.nx * a.ny
        print(f"## icedem/create_beams: {n} discs (bench/make_lattice.py, C = 1.2)\n")
        print("| ranks | command wall time (s) | whole deck (s) | read only (s) | peak RSS (MB) | beams |")
        print("|---|---|---|---|---|---|")
        for r in a.ranks:
            best = None
            for _ in range(a.repeats):
                w0, _, _ = run(DECK.format(data="discs.data", command=""), wd, r, a.lmp, a.mpirun)
                w1, rss, out = run(DECK.format(data="discs.data",
                                               command="icedem/create_beams all 1.2 1"),
                                   wd, r, a.lmp, a.mpirun)
                m = re.search(r"icedem/create_beams: (\d+) new beams", out)
                row = (w1 - w0, w1, w0, rss, int(m.group(1)) if m else -1)
                if best is None or row[0] < best[0]:
                    best = row
            print(f"| {r} | {best[0]:.2f} | {best[1]:.2f} | {best[2]:.2f} | {best[3]:.0f} | {best[4]} |")


if __name__ == "__main__":
    main()
