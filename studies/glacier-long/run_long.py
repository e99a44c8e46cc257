#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""The main job (examples/glacier/in.glacier) twice as long, and its analysis.

Case ``long`` (default): copies the example's inputs to a work folder, runs
the deck with -var steps 1980000 (525 s of phase 2: the pushed back block
moves 525 m into the 900 m glacier) on 2 ranks.  Case ``large``: the same
deck on the glacier of surface_1800.txt and bed_1800.txt (the default
profile 900 m longer upstream, 10 397 discs; results.txt holds its first
1312000 steps, 356 s).  Runs the example's analyze.py on the dump and writes
the case's section of results.txt here (summary, front series, event list),
keeping the other case's section.

    python run_long.py [--case long|large] [--workdir DIR] [--np 2] [--steps N]
"""

import argparse
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
EX = ROOT / "examples" / "glacier"
sys.path.insert(0, str(ROOT / "python"))
from icedem.runtime import run_deck  # noqa: E402


CASES = {
    "long": {"steps": 1980000, "tables": ()},
    "large": {"steps": 1312000, "tables": (("surface_1800.txt", "surface.txt"),
                                           ("bed_1800.txt", "bed.txt"))},
}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--case", choices=sorted(CASES), default="long")
    ap.add_argument("--workdir", default=None, help="default output/<case>")
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--steps", type=int, default=None, help="default: the case's")
    a = ap.parse_args(argv)
    case = CASES[a.case]
    steps = case["steps"] if a.steps is None else a.steps
    wd = Path(a.workdir) if a.workdir else HERE / "output" / a.case
    wd.mkdir(parents=True, exist_ok=True)
    for f in ("in.glacier", "make_glacier.py", "surface.txt", "bed.txt", "analyze.py"):
        shutil.copy(EX / f, wd)
    for src, dst in case["tables"]:
        shutil.copy(HERE / src, wd / dst)
    t0 = time.time()
    run_deck(wd / "in.glacier", wd, nprocs=a.np, log="log.long", timeout=None,
             variables={"steps": steps, "python": sys.executable})
    print(f"run: {time.time() - t0:.0f} s wall on {a.np} ranks")
    subprocess.run([sys.executable, "analyze.py", "--prefix", "long"], cwd=wd, check=True)
    events = (wd / "long_events.txt").read_text()
    text = (wd / "long_results.txt").read_text() + "# events (1 s windows) of the run\n" + events
    write_section(HERE / "results.txt", a.case, f"{steps} steps of phase 2\n" + text)
    print(f"wrote the {a.case} section of {HERE / 'results.txt'}")


def write_section(path, case, text):
    """Replace case's section of the results file (=== case NAME === lines;
    a file without them is the long case's), keeping the others."""
    sections = {}
    if path.exists():
        cur = "long"
        for line in path.read_text().splitlines(keepends=True):
            if line.startswith("=== case ") and line.rstrip().endswith(" ==="):
                cur = line.strip()[len("=== case "):-len(" ===")]
                continue
            sections.setdefault(cur, []).append(line)
        sections = {k: "".join(v) for k, v in sections.items()}
    sections[case] = text
    path.write_text("".join(f"=== case {k} ===\n{sections[k]}" for k in sorted(sections)))


if __name__ == "__main__":
    main()
