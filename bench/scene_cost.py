#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Cost of the glacier scene's physics against the bare lattice (issue 15, item 4).

Runs examples/glacier/in.glacier (its own data file, 2 ranks) in variants
that switch one piece of the scene off at a time, interleaved over rounds,
and reports phase 2's disc-steps per second per core and each piece's share:

    full      the main job as it is
    -dump     no per-atom dump (every segment)
    -creep    no fix icedem/creep
    -sea      no fix icedem/buoyancy (phase 2)
    -melt     no melt and no export (no group evaluation, no delete_atoms between segments)
    -bed      the bed wall without friction
    -feed     no pushed back block (fix icedem/feed)
    bare      beams, contacts and fix icedem/nve only (no gravity, no walls,
              no buoyancy), i.e. the lattice benchmark on the same discs

The variants are edits of the deck's text (commands commented out), so the
deck itself stays the main example.  Phase 2 is the sum of the segments'
loop times ("Loop time of"), its disc-steps the sum of atoms x steps.

    .venv/bin/python bench/scene_cost.py [--rounds 3] [--steps 10000] [--np 2] [--variants full,bare]

--paired full,bare runs just those two variants, started together in each
round (1 rank each unless --np), so that both share the machine's state (on a
loaded VM the most robust ratio); --deck FILE takes another deck (e.g. an
older in.glacier from git) for the variants.
"""

import argparse
import re
from concurrent.futures import ThreadPoolExecutor
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples" / "glacier"
sys.path.insert(0, str(ROOT / "python"))
from icedem.io import loop_times  # noqa: E402
from icedem.runtime import run_deck  # noqa: E402


def _off(text, pattern, continued=False):
    """Comment out the lines matching pattern (and a '&' continuation)."""
    out, skip = [], False
    for line in text.splitlines():
        if skip or re.match(pattern, line):
            out.append("# " + line)
            skip = continued and line.rstrip().endswith("&")
        else:
            out.append(line)
    return "\n".join(out) + "\n"


def _at_phase2(text, line):
    """Insert a command right after the deck's phase-2 label."""
    return text.replace("label           phase2\n", f"label           phase2\n{line}\n", 1)


def variants(deck):
    # the same thermo output in every variant (without the fixes switched off)
    deck = re.sub(r" f_(creep|sea|push)\[\d\]", "", deck)
    dump = lambda t: _off(_off(t, r"^dump\s+discs"), r"^dump_modify\s+discs")  # noqa: E731
    creep = lambda t: _off(t, r"^fix\s+creep", continued=True)  # noqa: E731
    sea = lambda t: _at_phase2(t, "unfix sea")  # noqa: E731
    # the melt and the export of calved pieces (the groups, their variables, the deletions)
    melt = lambda t: _off(_off(_off(_off(t, r"^group\s+(fb|mz|sb|sz|bergs)\s+(clear|variable)"),  # noqa: E731
                                    r"^delete_atoms"), r'^if "\$\{export\} == 1'),
                          r"^variable\s+(body|bb|xf|mzsel|sbsel|xs|szsel|bgsel)\s")
    # the bed wall without its friction (without a bed the ice would fall)
    bed = lambda t: re.sub(r"(^fix\s+bed all icedem/wall .*) friction \S+ \S+", r"\1", t,  # noqa: E731
                           flags=re.M)
    nobed = lambda t: _off(t, r"^fix\s+bed all icedem/wall .*friction")  # noqa: E731
    grav = lambda t: _at_phase2(t, "unfix grav")  # noqa: E731
    feed = lambda t: _off(t, r"^fix\s+push")  # noqa: E731
    v = {"full": deck, "-dump": dump(deck), "-creep": creep(deck), "-sea": sea(deck),
         "-melt": melt(deck), "-bed": bed(deck), "-feed": feed(deck)}
    # phase 2 without gravity, so without a bed: the settled ice relaxes elastically
    v["bare"] = grav(feed(nobed(melt(sea(creep(dump(deck)))))))
    return v


def phase2(out):
    """Seconds and disc-steps of phase 2: every run after the first (phase 1)."""
    seg = loop_times(out)[1:]
    sec = sum(t.seconds for t in seg)
    ds = sum(t.atoms * t.steps for t in seg)
    return sec, ds


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=10000, help="phase-2 steps (segments of 2000)")
    ap.add_argument("--settle", type=int, default=1000)
    ap.add_argument("--np", type=int, default=None, help="ranks per run (default 2; 1 paired)")
    ap.add_argument("--paired", default=None, help="two variants run together, e.g. full,bare")
    ap.add_argument("--deck", default=str(EX / "in.glacier"))
    ap.add_argument("--variants", default=None,
                    help="only these variants, e.g. full,bare (interleaved protocol)")
    a = ap.parse_args(argv)
    if a.np is None:
        a.np = 1 if a.paired else 2
    py = str(ROOT / ".venv" / "bin" / "python")
    with tempfile.TemporaryDirectory() as tmp:
        wd = Path(tmp)
        for f in ("make_glacier.py", "surface.txt", "bed.txt"):
            shutil.copy(EX / f, wd)
        subprocess.run([py, "make_glacier.py"], cwd=wd, check=True, capture_output=True)
        decks = variants(Path(a.deck).read_text())
        if a.variants:
            decks = {k: decks[k] for k in a.variants.split(",")}
        run = lambda name: run_deck(decks[name], wd, nprocs=a.np,  # noqa: E731
                                    name=f"in.{name.strip('-')}", log="none",
                                    variables={"settle": a.settle, "steps": a.steps, "python": py},
                                    timeout=1800)
        if a.paired:
            pair = a.paired.split(",")
            for r in range(a.rounds):
                with ThreadPoolExecutor(2) as ex:
                    outs = list(ex.map(run, pair))
                rate = []
                for name, res in zip(pair, outs):
                    sec, ds = phase2(res.output)
                    rate.append(ds / (sec * a.np))
                print(f"round {r + 1} {pair[0]} {rate[0]:.4g} {pair[1]} {rate[1]:.4g} "
                      f"disc-steps/s/core, ratio {rate[0] / rate[1]:.3f}", flush=True)
            return
        rates = {k: [] for k in decks}
        for r in range(a.rounds):
            for name in decks:
                sec, ds = phase2(run(name).output)
                rates[name].append(ds / (sec * a.np))
                print(f"round {r + 1} {name:7s} {sec:7.2f} s  {ds / (sec * a.np):.4g} "
                      "disc-steps/s/core", flush=True)
    med = {k: float(np.median(v)) for k, v in rates.items()}
    t = {k: 1.0 / v for k, v in med.items()}          # s per disc-step per core
    print(f"\n| variant | disc-steps/s per core (median of {a.rounds}) | vs bare | "
          "cost of the piece (share of the full scene's time per disc-step) |")
    print("|---|---|---|---|")
    for k in decks:
        share = "" if k in ("full", "bare") else f"{(t['full'] - t[k]) / t['full']:+.1%}"
        print(f"| {k} | {med[k]:.4g} | {med[k] / med['bare']:.3f} | {share} |")


if __name__ == "__main__":
    main()
