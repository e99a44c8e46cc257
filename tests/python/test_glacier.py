# SPDX-License-Identifier: GPL-2.0-or-later
"""The main job (examples/glacier/in.glacier) at CI size, on 2 MPI ranks.

1. A 120 m long glacier (the default profile's last 120 m, ~670 discs) with
   the main job's physics (card of real ice, feed, melt at the water line,
   faster here: 0.5 per segment within 10 m of the front, and over the
   submarine face; creep, buoyancy, bed friction, export of the calved
   pieces) calves at least twice within 12 s of phase 2: at least two 1 s
   windows in which discs leave the body (icedem.fragments.calving_events
   through analyze.py, melt residue left out), one of them with >= 10 discs;
   no disc is lost; the subaerial front retreats; the discs that disappear
   are the melted ones (at most a fifth) and the exported calved ones,
   nothing else.  The melt acts at check steps of the creep fix with beams
   pending, so this also runs fix icedem/creep's drop of pending beams to
   deleted discs.
2. A restart written in the middle of a calving run (an 80 m glacier with
   60 m above the water and creep at 1000x, whose front fails at once;
   write_restart after phase-2 segment 4, read_restart, the same remaining
   segments) continues identically: every thermo line after the restart at
   %.17g is the same, while beams keep breaking; also with the melt
   (delete_atoms ... bond yes between segments moves an atom's last bond into
   the place of a removed one: the beam history realigns its slots before
   atoms migrate or a restart file is written, else a beam moved past the
   atom's bond count lost its reference).
3. The same with the load balancing on (the deck's default, bal 1): the
   resume path must not balance before the fixes are defined again (balance
   initialises LAMMPS, which discards the restart state of fixes not yet
   defined: the feed restarted from t = 0 and stopped the glacier, the creep
   and bed-friction histories were lost, with only an info line in the log).
"""

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from icedem.io import iter_dump
from icedem.runtime import run_deck
from icedem_testlib import glacier_thermo_lines, lammps_error

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "examples" / "glacier"


def _analyze():
    spec = importlib.util.spec_from_file_location("glacier_analyze", EX / "analyze.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def _scene(tmp_path, *gen):
    subprocess.run([sys.executable, str(EX / "make_glacier.py"), *gen], cwd=tmp_path,
                   check=True, capture_output=True)
    shutil.copy(EX / "in.glacier", tmp_path)


def _run(tmp_path, variables, log):
    res = run_deck(tmp_path / "in.glacier", tmp_path, nprocs=2, check=False, timeout=600,
                   variables=variables, log=log)
    out = res.output
    assert res.returncode == 0 and lammps_error(out) is None, out[-3000:]
    assert "Lost atoms" not in out
    return (tmp_path / log).read_text()


def test_ci_glacier_calves_at_least_twice(tmp_path):
    _scene(tmp_path, "--length", "120", "--sea-extent", "100")
    _run(tmp_path, {"settle": 2000, "steps": 44000, "fmelt": 0.5, "dmelt": 10.0}, "log.ci")
    an = _analyze()
    r = an.main(["--window", "1.0", "--dump", str(tmp_path / "dump.glacier"), "--params",
                 str(tmp_path / "glacier.params"), "--prefix", str(tmp_path / "out" / "g")])
    sizes, times, front = r["events"], r["times"], r["front"]
    assert len(sizes) >= 2, (times, sizes)               # calves at least twice
    assert np.max(sizes) >= 10, sizes                    # one of them a block, not debris
    assert front[-1, 1] < front[0, 1] - 5.0, front[[0, -1]]   # the front retreated
    frames = list(iter_dump(tmp_path / "dump.glacier"))
    n0 = frames[0].n_atoms
    assert 0 < r["melted"] < 0.2 * n0, (r["melted"], n0)   # the melt took some discs
    calved = int(r["pieces"]["size"].sum())
    assert 10 <= r["exported"] <= calved, (r["exported"], calved)  # the fjord took the bergs
    assert n0 - frames[-1].n_atoms == r["melted"] + r["exported"]


def _restart_pair(tmp_path, extra, gen=("--acceleration", "1000", "--water", "60"), k=4):
    # default: 60 m above the water (the main job: 20 m) and creep at 1000x: the front
    # fails at once
    _scene(tmp_path, "--length", "80", "--sea-extent", "80", *gen)
    base = {"settle": 1000, "seg": 500, "thermo": 100, "steps": 4000, "bal": 0, **extra}
    a = _run(tmp_path, {**base, "write_at": k, "restart_file": "mid.restart"}, "log.A")
    step0 = 1000    # the first step of phase 2 (the feed's time origin is in the restart file)
    b = _run(tmp_path, {**base, "restart": "mid.restart", "start_seg": k + 1,
                        "dumpfile": "dump.B"}, "log.B")
    ta, tb = glacier_thermo_lines(a), glacier_thermo_lines(b)
    restart_step = step0 + k * 500
    after = sorted(s for s in tb if s >= restart_step)
    return ta, tb, after, restart_step


def test_restart_mid_calving_continues_identically(tmp_path):
    ta, tb, after, s0 = _restart_pair(tmp_path, {"fmelt": 0.0})
    assert after and after[0] == s0 and after[-1] == 5000, after
    same = [s for s in after if ta.get(s) == tb[s]]
    assert same == after, (len(same), len(after),
                           next((ta.get(s), tb[s]) for s in after if ta.get(s) != tb[s]))
    # it is a calving run: beams keep breaking after the restart
    broken = [float(ta[s].split()[4]) for s in after]
    assert broken[0] >= 20 and broken[-1] >= broken[0] + 20, broken


def test_restart_with_melt_continues_identically(tmp_path):
    # the main job's glacier (20 m above the water, creep 100x, submarine melt 0.12 per
    # segment, calved pieces exported)
    ta, tb, after, s0 = _restart_pair(tmp_path, {}, gen=(), k=2)
    n_atoms = [int(ta[s].split()[10]) for s in sorted(ta) if s >= 1000]
    assert n_atoms[-1] < n_atoms[0]            # discs melted before and after the restart
    assert len(after) >= 30
    assert all(ta.get(s) == tb[s] for s in after)


def test_restart_with_balancing_keeps_the_fixes_state(tmp_path):
    # bal 1: balance, fix balance; the feed's displacement (a function of the
    # restored time origin) and the whole thermo line continue as without the restart
    ta, tb, after, s0 = _restart_pair(tmp_path, {"bal": 1, "fmelt": 0.0})
    log_b = (tmp_path / "log.B").read_text()
    assert "Unused restart file" not in log_b, log_b[log_b.find("Unused"):][:400]
    assert after and after[0] == s0 and after[-1] == 5000, after
    feed = [(float(ta[s].split()[9]), float(tb[s].split()[9])) for s in after]
    assert feed[0][0] > 0.01 and all(a == b for a, b in feed), feed[:3]
    a = np.array([[float(v) for v in ta[s].split()[1:]] for s in after])
    b = np.array([[float(v) for v in tb[s].split()[1:]] for s in after])
    assert np.allclose(a, b, rtol=1e-6, atol=1e-9), np.abs(a - b).max(axis=0)

