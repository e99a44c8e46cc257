# SPDX-License-Identifier: GPL-2.0-or-later
"""The dumps of the examples open in plain MDAnalysis (issue 13).

For every example deck (examples/**/in.*):

* every ``dump ... custom`` command (also those inside ``if ... then "..."``)
  writes ``x y z`` (z = 0 in 2D) besides ``id``: MDAnalysis' LAMMPSDUMP
  reader finds no coordinates without all three (OVITO reads either);
* a tiny LAMMPS system (a 4 x 4 beam lattice, 20 steps) writes a dump with
  exactly the deck's column list; the computes the columns refer to
  (``c_frag``, ``c_nb``) are the deck's own compute commands, copied
  verbatim.  ``MDAnalysis.Universe(path, format="LAMMPSDUMP")`` opens it:
  number of atoms and frames, and the positions (MDAnalysis puts the box
  origin at 0: dump x y z minus the box lower bounds) against the positions
  of the data file (frame 0) and of ``icedem.io.read_dump`` (every frame);
* the package's readers find the columns by name in the new order:
  ``icedem.io.read_dump``, ``icedem.io.universe`` (dump coordinates, not
  shifted), ``FragmentAnalysis`` and the ``icedem fragments`` command.
"""

import re
import shlex
import warnings
from pathlib import Path

import numpy as np
import pytest

from icedem_testlib import deck_header, run_lmp, write_data

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
DECKS = sorted(p for p in EXAMPLES.rglob("in.*") if p.is_file())


def _logical_lines(text):
    """Lines of a LAMMPS input with comments removed and '&' continuations joined."""
    out, cur = [], ""
    for raw in text.splitlines():
        line = raw
        # a '#' outside quotes starts a comment
        q = None
        for k, ch in enumerate(line):
            if ch in "\"'" and q is None:
                q = ch
            elif ch == q:
                q = None
            elif ch == "#" and q is None:
                line = line[:k]
                break
        line = line.rstrip()
        if line.endswith("&"):
            cur += line[:-1] + " "
            continue
        cur += line
        if cur.strip():
            out.append(cur.strip())
        cur = ""
    if cur.strip():
        out.append(cur.strip())
    return out


def _commands(text):
    """Every command of a deck as a word list, including the quoted commands
    of ``if "..." then "cmd" ["cmd" ...] [elif/else ...]``."""
    cmds = []
    for line in _logical_lines(text):
        words = shlex.split(line, posix=True)
        if not words:
            continue
        if words[0] == "if":
            for w in words[2:]:
                if w in ("then", "elif", "else"):
                    continue
                inner = shlex.split(w)
                if inner and inner[0] in ("dump", "compute", "dump_modify"):
                    cmds.append(inner)
            continue
        cmds.append(words)
    return cmds


def custom_dumps(deck):
    """[(dump ID, column list)] of the deck's ``dump ID group custom N file cols``."""
    out = []
    for w in _commands(deck.read_text()):
        if w[0] == "dump" and len(w) > 6 and w[3] == "custom":
            out.append((w[1], w[6:]))
    return out


def deck_computes(deck):
    """{compute ID: the compute command} of a deck."""
    return {w[1]: " ".join(w) for w in _commands(deck.read_text())
            if w[0] == "compute" and len(w) > 3}


CASES = [(d, dump_id, cols) for d in DECKS for dump_id, cols in custom_dumps(d)]


def _case_id(case):
    d, dump_id, _ = case
    return f"{d.relative_to(EXAMPLES)}:{dump_id}"


def test_parser_finds_the_example_dumps():
    """The parser sees the dumps we know of (so the checks below are not empty)."""
    found = {_case_id(c) for c in CASES}
    assert {"glacier/in.glacier:discs", "fragmentation/in.fragmentation:1",
            "slope/in.slope:1", "slope/in.slope:2", "slope/in.slope:3"} <= found
    assert len(DECKS) >= 10


@pytest.mark.parametrize("deck", DECKS, ids=lambda d: str(d.relative_to(EXAMPLES)))
def test_every_custom_dump_writes_x_y_z(deck):
    for dump_id, cols in custom_dumps(deck):
        missing = [c for c in ("id", "x", "y", "z") if c not in cols]
        assert not missing, (f"{deck.relative_to(ROOT)}: dump {dump_id} lacks "
                             f"{' '.join(missing)} (columns: {' '.join(cols)}); plain "
                             "MDAnalysis needs x y z")
        assert cols.index("x") + 1 == cols.index("y") and cols.index("y") + 1 == cols.index("z")


def _tiny_system(tmp_path):
    from lattice_gen import tri_lattice

    x, r, bonds, box = tri_lattice(4, 4, C=1.2, seed=5)
    write_data(tmp_path / "data.lat", x, r, bonds=bonds, box=box)
    return x, r, bonds, box


@pytest.mark.parametrize("case", CASES, ids=_case_id)
def test_example_dump_opens_in_plain_mdanalysis(tmp_path, case, capsys):
    import MDAnalysis as mda

    from icedem import cli, io
    from icedem.analysis import FragmentAnalysis

    deck, dump_id, cols = case
    computes = deck_computes(deck)
    needed = []
    for c in cols:
        m = re.match(r"c_([A-Za-z0-9_]+)", c)
        if m:
            assert m.group(1) in computes, f"{deck}: compute {m.group(1)} not defined"
            needed.append(computes[m.group(1)])
        assert not c.startswith(("f_", "v_")), f"{c}: add the fix/variable to this test"
    x, r, bonds, box = _tiny_system(tmp_path)
    n = len(x)
    lines = "\n".join(dict.fromkeys(needed))
    text = deck_header(cutoff=3.0) + f"""read_data data.lat
set group all density/disc 917.0
pair_style zero 3.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 1e6 1e5 0.0 0.0 1e9
fix nve all icedem/nve
velocity all set 0.01 0.002 0 units box
{lines}
dump {dump_id} all custom 10 ex.dump {' '.join(cols)}
dump_modify {dump_id} format float %.12g
thermo 20
timestep 1e-3
run 20
"""
    run_lmp(text, tmp_path)
    path = str(tmp_path / "ex.dump")
    header = [ln for ln in open(path) if ln.startswith("ITEM: ATOMS")][0].split()[2:]
    assert header == cols

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")      # "Guessed all Masses" and the like
        u = mda.Universe(path, format="LAMMPSDUMP")
    frames = io.read_dump(path)
    assert u.atoms.n_atoms == n
    assert u.trajectory.n_frames == len(frames) == 3
    assert list(u.atoms.ids) == list(range(1, n + 1))
    for ts, fr in zip(u.trajectory, frames):
        assert fr.n_atoms == n
        lo = fr.box[:, 0]
        xyz = np.column_stack([fr["x"], fr["y"], fr["z"]])
        np.testing.assert_allclose(ts.positions, xyz - lo, rtol=0, atol=1e-4)
        np.testing.assert_array_equal(fr["z"], 0.0)
        if ts.frame == 0:   # the data file's positions
            np.testing.assert_allclose(fr.positions, x, rtol=0, atol=1e-9)
            np.testing.assert_allclose(fr["radius"], r, rtol=1e-10)
        else:               # discs moved at the set velocity
            np.testing.assert_allclose(fr["vx"], 0.01, rtol=1e-6)
    if "type" in cols:
        assert set(u.atoms.types) == {"1"}
    if "mass" in cols:
        np.testing.assert_allclose(u.atoms.masses, frames[0]["mass"], rtol=1e-5)

    # the package's own readers, by column name
    uu = io.universe(path)
    assert uu.trajectory.n_frames == 3
    for ts, fr in zip(uu.trajectory, frames):
        np.testing.assert_allclose(ts.positions[:, :2], fr.positions, rtol=0, atol=1e-4)
        np.testing.assert_allclose(ts.positions[:, 2], 0.0, atol=1e-6)
        assert "radius" in ts.data and "z" not in ts.data
    np.testing.assert_allclose(uu.atoms.radii, r, rtol=1e-10)
    if "c_frag" in cols:
        fa = FragmentAnalysis(uu).run()
        assert list(fa.results.n_fragments) == [1, 1, 1]
        assert cli.main(["fragments", path, "--no-fit"]) == 0
        assert "1 fragments" in capsys.readouterr().out
