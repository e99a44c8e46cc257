# SPDX-License-Identifier: GPL-2.0-or-later
"""The glacier on any bed profile (examples/glacier/make_glacier.py --bed FILE).

1. A bed table that is not a straight line (a 10 m sill under the glacier;
   a retrograde bed, deepening inland) builds a glacier whose bed wall is
   ``fix icedem/wall polyline`` through the table's points (shifted with the
   surface); the bed row of discs sits a/2 above the polyline; the deck runs
   phase 1 and a few hundred steps of phase 2 on 2 ranks, and the ice rests
   on the bed: no disc below it, the bed row touching it (gap within a few %
   of r) along the whole glacier, over the sill too.
2. The straight default bed still gives the plane (in.glacier's reference
   log: test_example_outputs.py, and the data file's text is pinned by the
   generator's arithmetic).
3. A restart in phase 2 on the polyline bed continues identically.
4. Bad tables give one line "make_glacier.py: ..." and exit status 1, no
   traceback: a missing file, a non-numeric entry, three columns, one row,
   a repeated x, a bed above the surface.
"""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from icedem import scene as S
from icedem.io import iter_dump
from icedem.runtime import run_deck
from icedem_testlib import glacier_thermo_lines, lammps_error

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "examples" / "glacier"
A = 5.0          # the default lattice spacing

# beds under the default surface (surface.txt: 125 m at x = 0, 120 m from 600 m
# to the front at 900 m); the tests keep its last 120 m (x from 780 m)
BEDS = {
    # a 10 m high, 40 m wide sill 60 m behind the front
    "sill": "0 0\n800 0\n820 0\n840 10\n860 0\n900 0\n",
    # retrograde: the bed deepens inland (by 10 m over the last 120 m, slopes
    # 0.11 and 0.04; steeper long slopes fail, see make_glacier.py)
    "retrograde": "0 -40\n780 -20\n850 -12\n900 -10\n",
}


def _make(tmp_path, *args):
    return subprocess.run([sys.executable, str(EX / "make_glacier.py"), *args], cwd=tmp_path,
                          capture_output=True, text=True)


def _params(path):
    out = {}
    for line in Path(path).read_text().splitlines():
        m = re.match(r'variable (\w+) (?:equal|string) "?([^"]*)"?$', line)
        if m:
            out[m.group(1)] = m.group(2)
    return out


@pytest.mark.parametrize("name", sorted(BEDS))
def test_glacier_on_polyline_bed(tmp_path, name):
    (tmp_path / "bed.txt").write_text(BEDS[name])
    p = _make(tmp_path, "--bed", "bed.txt", "--length", "120", "--sea-extent", "80")
    assert p.returncode == 0, p.stderr
    par = _params(tmp_path / "glacier.params")
    w = par["bedwall"].split()
    assert w[0] == "polyline" and "bed_slope" not in par
    pts = np.array(w[2:], float).reshape(-1, 2)
    tab = np.loadtxt(tmp_path / "bed.txt")
    assert int(w[1]) == len(tab)
    np.testing.assert_allclose(pts, tab - [780.0, 0.0])          # shifted as the surface
    # the generator's bed row: a/2 from the polyline (before the radii grow)
    shutil.copy(EX / "in.glacier", tmp_path)
    res = run_deck(tmp_path / "in.glacier", tmp_path, nprocs=2, check=False, timeout=300,
                   variables={"settle": 200, "steps": 200, "seg": 200, "thermo": 100,
                              "fsub": 0.0, "bal": 0}, log="log.bed")
    assert res.returncode == 0 and lammps_error(res.output) is None, res.output[-3000:]
    log = (tmp_path / "log.bed").read_text()
    assert f"icedem/wall ks" in log and "polyline" in log
    frames = list(iter_dump(tmp_path / "dump.glacier"))
    f = frames[-1]
    x = np.c_[f.data["x"], f.data["y"]]
    r = f.data["radius"]
    d, _ = S.polyline_distance(x, pts)
    gap = (d - r) / r
    assert gap.min() > -0.01, gap.min()                  # nobody in (or below) the bed
    # the bed row: in every 10 m of the glacier the lowest disc touches the bed,
    # as over the flat default bed (its last 120 m from the generator: largest
    # gap 0.096 r, median 0.032 r; the radii grow to the closest neighbour, so
    # a bed-row disc with a close neighbour stops short of the bed); measured
    # here after 0.05 s of settling and 0.05 s of phase 2: sill 0.107 / 0.0,
    # retrograde 0.106 / 0.015
    xs = x[:, 0]
    lowest = np.array([gap[(xs >= x0) & (xs < x0 + 10.0)].min() for x0 in range(0, 120, 10)])
    print(name, "lowest gap / r per 10 m:", np.round(lowest, 3), "max", round(lowest.max(), 3),
          "median", round(float(np.median(lowest)), 3), "min gap", round(gap.min(), 4))
    assert lowest.max() < 0.2 and np.median(lowest) < 0.05, lowest
    if name == "sill":
        # the crest (x = 60, y = 10): no disc in it; the discs on its two flanks
        # touch them (measured: nearest centre 1.28 r from the crest vertex,
        # lowest gaps 0.107 r and 0 in the 10 m on either side)
        dc = np.hypot(x[:, 0] - 60.0, x[:, 1] - 10.0) / r
        print("sill crest: nearest centre at", round(float(dc.min()), 3), "r")
        assert 0.99 < dc.min() < 1.5 and lowest[5] < 0.15 and lowest[6] < 0.15


def test_restart_on_polyline_bed(tmp_path):
    """The glacier on the sill, restarted after phase-2 segment 2 (the bed
    friction history of the polyline wall in the restart file): every thermo
    line after the restart is the same as in the continuous run (%.17g, 2
    ranks, no balancing), while the ice slides on the bed (contacts, feed)."""
    (tmp_path / "bed.txt").write_text(BEDS["sill"])
    p = _make(tmp_path, "--bed", "bed.txt", "--length", "120", "--sea-extent", "80")
    assert p.returncode == 0, p.stderr
    shutil.copy(EX / "in.glacier", tmp_path)
    base = {"settle": 400, "seg": 200, "thermo": 100, "steps": 1200, "bal": 0, "fsub": 0.0}
    logs = {}
    for tag, extra in (("A", {"write_at": 2, "restart_file": "mid.restart"}),
                       ("B", {"restart": "mid.restart", "start_seg": 3, "dumpfile": "dump.B"})):
        res = run_deck(tmp_path / "in.glacier", tmp_path, nprocs=2, check=False, timeout=300,
                       variables={**base, **extra}, log=f"log.{tag}")
        assert res.returncode == 0 and lammps_error(res.output) is None, res.output[-3000:]
        logs[tag] = glacier_thermo_lines((tmp_path / f"log.{tag}").read_text())
    after = sorted(s for s in logs["B"] if s >= 400 + 2 * 200)
    assert after[0] == 800 and after[-1] == 1600, after
    assert all(logs["A"][s] == logs["B"][s] for s in after)
    assert float(logs["A"][1600].split()[9]) > 0.0           # the feed pushed the ice


def test_straight_bed_gives_plane(tmp_path):
    p = _make(tmp_path, "--length", "120", "--sea-extent", "80")
    assert p.returncode == 0, p.stderr
    par = _params(tmp_path / "glacier.params")
    assert par["bedwall"] == "plane 0.0 0 -0 1.0"
    assert float(par["bed_y0"]) == 0.0 and float(par["bed_slope"]) == 0.0
    # three collinear points are a straight bed too
    (tmp_path / "bed3.txt").write_text("0 -20\n450 -15\n900 -10\n")
    p = _make(tmp_path, "--bed", "bed3.txt", "--length", "120", "--sea-extent", "80")
    assert p.returncode == 0, p.stderr
    assert _params(tmp_path / "glacier.params")["bedwall"].startswith("plane 0.0 -")


BAD = {
    "missing": (None, r"nope\.txt: cannot read the profile table"),
    "non_numeric": ("0 0\n450 abc\n900 0\n", r"bed\.txt, line 2: 'abc' is not a number"),
    "three_columns": ("0 0 1\n900 0 1\n", r"bed\.txt, line 1: 3 columns, need two"),
    "one_row": ("# one point\n0 0\n", r"bed\.txt: 1 rows, need at least two"),
    "repeated_x": ("0 0\n450 -5\n450 -6\n900 0\n", r"x = 450 appears twice \(lines 2 and 3\)"),
    "above_surface": ("0 0\n800 0\n840 130\n900 0\n",
                      r"the surface is not above the bed at x = \S+ \(surface y = 120, bed y"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_bed_table(tmp_path, name):
    text, pattern = BAD[name]
    if text is None:
        p = _make(tmp_path, "--bed", "nope.txt")
    else:
        (tmp_path / "bed.txt").write_text(text)
        p = _make(tmp_path, "--bed", "bed.txt", "--length", "120")
    assert p.returncode == 1
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("make_glacier.py: "), p.stderr
    assert re.search(pattern, lines[0]), lines[0]
    assert not (tmp_path / "glacier.data").exists()


def test_read_profile_and_check_profiles(tmp_path):
    """The scene layer's reader sorts by x and keeps comments out; check_profiles
    finds a bed that crosses the surface between table points (exact for
    tables) and names where."""
    f = tmp_path / "p.txt"
    f.write_text("# x y\n900 1  # the front\n\n0 5\n450 2.5\n")
    p = S.read_profile(f)
    np.testing.assert_array_equal(p, [[0, 5], [450, 2.5], [900, 1]])
    S.check_profiles(p, [[0, 0], [900, 0]], 0.0, 900.0)
    with pytest.raises(S.SceneError, match=r"at x = 450 \(surface y = 2.5, bed y = 3\)"):
        S.check_profiles(p, [[0, 0], [449, 0], [450, 3], [451, 0], [900, 0]], 0.0, 900.0)
    # polyline_distance: above a valley, over a bump (the vertex), below
    pts = [[-5, 1], [0, 0], [5, 1], [6, 0]]
    d, n = S.polyline_distance([[0, 1], [5, 2], [3, -1]], pts)
    assert d[0] == pytest.approx(np.cos(np.arctan(0.2)))       # foot on either segment
    assert d[1] == pytest.approx(1.0) and np.allclose(n[1], [0, 1])
    assert d[2] < 0 and n[2][1] > 0
