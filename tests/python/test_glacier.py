"""A reduced glacier scene (examples/glacier/in.glacier) on 2 MPI ranks.

A 100 m long, 120 m thick front (~2100 discs, 40 m deep notch) with the same physics as the
main example: gravity, buoyancy, bed friction, creep, brittle breaking.  It
must calve at least one iceberg (a fragment of >= 5 discs that is not the
glacier body) within 1.2 s of ice time, lose no disc, and keep the beam
bookkeeping exact.
"""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from icedem.fragments import sizes_from_labels
from icedem.io import iter_dump, read_break_events
from icedem_testlib import lammps_error, run_deck, thermo

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "examples" / "glacier"


def test_reduced_glacier_calves_on_two_ranks(tmp_path):
    subprocess.run([sys.executable, str(EX / "make_glacier.py"), "--length", "100",
                    "--sea-extent", "100", "-o", "tiny.data", "--params", "tiny.params"],
                   cwd=tmp_path, check=True, capture_output=True)
    shutil.copy(EX / "in.glacier", tmp_path)
    res = run_deck(tmp_path / "in.glacier", tmp_path, nprocs=2, check=False, timeout=900,
                   variables={"data": "tiny.data", "params": "tiny.params", "settle": 3000,
                              "steps": 6000, "every": 1000})
    out = res.output
    assert res.returncode == 0 and lammps_error(out) is None, out[-3000:]
    assert "Lost atoms" not in out

    cols, rows = thermo(out)[-1]
    assert np.all(np.isfinite(rows))
    broken = rows[:, cols.index("c_beams[1]")]
    assert broken[-1] > 20                       # the front cracked

    frames = list(iter_dump(tmp_path / "dump.glacier"))
    first, last = frames[0], frames[-1]
    assert last.n_atoms == first.n_atoms         # no disc lost
    n0 = sizes_from_labels(first["c_frag"].astype(int))
    s = sizes_from_labels(last["c_frag"].astype(int))
    bergs0 = int(np.sum(n0[1:] >= 5))
    bergs = int(np.sum(s[1:] >= 5))
    assert bergs >= bergs0 + 1, (s[:10], n0[:5])  # at least one new iceberg
    assert s[1:].sum() - n0[1:].sum() >= 20       # and it is ice from the front
    # calved ice lies in front of the glacier body's back part
    lab = last["c_frag"].astype(int)
    body = np.bincount(lab[lab > 0]).argmax()
    xb = last["x"][(lab != body)]
    assert np.median(xb) > 50.0

    # brittle breaks are recorded as events (creep breaks are counted, not
    # listed): at least one, no more than all breaks, mostly in the front half
    ev = read_break_events(tmp_path / "breaks.glacier")
    assert 0 < len(ev) <= broken[-1]
    assert np.median(ev["x"]) > 50.0 and np.mean(ev["x"] > 40.0) > 0.9
