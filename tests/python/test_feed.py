"""fix icedem/feed: a group pushed rigidly with v(t) = V (1 - exp(-t/T)) and
x(t) = x(0) + V (t - T (1 - exp(-t/T))); NULL components integrated under the
forces.  Checked against the closed form, against LAMMPS' fix move variable
with the same formulas (bit for bit), and for its errors.  The restart round
trip is in test_persistence.py (case "feed").
"""

import math

import numpy as np
import pytest

from icedem.io import iter_dump
from icedem_testlib import deck_header, lammps_error, run_lmp, thermo, write_data

R = 0.5
DT = 1e-3
V, T = 0.8, 0.05
G = 2.0


def _deck(tmp_path, push, tag, nsteps=400):
    # a bonded bar of 4 discs; the first two are pushed, the others follow
    # through their beams, under gravity along -y, resting on a floor
    x = [[0.0, 0.5], [1.0, 0.5], [2.0, 0.5], [3.0, 0.5]]
    write_data(tmp_path / "bar.data", x, [R] * 4, bonds=[(1, 2), (2, 3), (3, 4)],
               box=(-5.0, 15.0, 0.0, 10.0))
    return (deck_header(boundary="f f p", cutoff=3.0) + "read_data bar.data\n"
            "set group all density/disc 1.0\n"
            "pair_style icedem/contact\npair_coeff * * 100.0 0.2\n"
            "bond_style icedem/beam\nbond_coeff 1 1.0e3 1.0e2 1.0 0.1 1e30\n"
            "group back id 1 2\ngroup rest subtract all back\n"
            "fix nve rest icedem/nve\n"
            f"fix g all gravity {G} vector 0 -1 0\n"
            "fix floor all icedem/wall ks 1.0e3 gamma 5.0 yplane 0.0 NULL\n"
            f"timestep {DT}\nneighbor 0.3 bin\nneigh_modify every 1 delay 0 check yes\n"
            + push +
            "thermo_style custom step ke ebond\nthermo_modify format float %.17g\nthermo 100\n"
            f"dump d all custom 50 dump.{tag} id x y vx vy fx fy\n"
            f"dump_modify d format float %.17g sort id\nrun {nsteps}\n")


MOVE = ("variable s0 equal $(step)\n"
        f"variable xb equal {V}*(((step-${{s0}})*{DT})-{T}*(1.0-exp(-((step-${{s0}})*{DT})/{T})))\n"
        f"variable vb equal {V}*(1.0-exp(-((step-${{s0}})*{DT})/{T}))\n"
        "fix push back move variable v_xb NULL NULL v_vb NULL NULL\n")
FEED = f"fix push back icedem/feed {V} NULL ramp {T}\n"


def test_feed_follows_the_closed_form(tmp_path):
    run_lmp(_deck(tmp_path, FEED, "feed"), tmp_path)
    frames = list(iter_dump(tmp_path / "dump.feed"))    # rows sorted by atom ID
    x0 = frames[0]["x"][:2]
    for fr in frames:
        t = fr.step * DT
        e = math.exp(-t / T)
        xs, vs = V * (t - T * (1.0 - e)), V * (1.0 - e)
        np.testing.assert_allclose(fr["x"][:2] - x0, xs, rtol=0, atol=1e-13)
        np.testing.assert_allclose(fr["vx"][:2], vs, rtol=1e-13, atol=0)
    # the pushed discs kept their height above the floor (y integrated: gravity
    # against the floor and the beams), and the bar followed through its beams
    last = frames[-1]
    assert abs(last["y"][0] - 0.5) < 0.02 and last["vy"][0] != 0.0
    assert last["x"][3] - 3.0 > 0.5 * (last["x"][0] - 0.0)


def test_feed_equals_fix_move_variable_bit_for_bit(tmp_path):
    _, out_m = run_lmp(_deck(tmp_path, MOVE, "move"), tmp_path, name="in.move")
    _, out_f = run_lmp(_deck(tmp_path, FEED, "feed"), tmp_path, name="in.feed")
    assert (tmp_path / "dump.feed").read_text() == (tmp_path / "dump.move").read_text()
    (cm, rm), (cf, rf) = thermo(out_m)[-1], thermo(out_f)[-1]
    assert cm == cf and np.array_equal(rm, rf)
    assert rf[-1, cf.index("E_bond")] > 0.0    # the push strains the beams


def test_feed_thermo_vector(tmp_path):
    deck = _deck(tmp_path, FEED, "v", nsteps=300).replace(
        "thermo_style custom step ke ebond",
        "thermo_style custom step f_push[1] f_push[2] f_push[3] f_push[4]")
    _, out = run_lmp(deck, tmp_path)
    cols, rows = thermo(out)[-1]
    t = rows[:, 0] * DT
    e = np.exp(-t / T)
    np.testing.assert_allclose(rows[:, 1], V * (t - T * (1.0 - e)), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(rows[:, 3], V * (1.0 - e), rtol=1e-13, atol=1e-15)
    assert np.all(rows[:, 2] == 0.0) and np.all(rows[:, 4] == 0.0)


ERRORS = {
    "both_null": ("fix p all icedem/feed NULL NULL", r"both speeds are NULL"),
    "few": ("fix p all icedem/feed 1.0", r"too few arguments"),
    "neg_ramp": ("fix p all icedem/feed 1.0 NULL ramp -1", r"ramp time -1 must be >= 0"),
    "no_ramp_value": ("fix p all icedem/feed 1.0 NULL ramp", r"keyword ramp needs a time"),
    "bad_kw": ("fix p all icedem/feed 1.0 NULL speed 2", r"unknown keyword speed"),
    "timestep": ("fix p all icedem/feed 1.0 NULL\nrun 10\ntimestep 0.5",
                 r"the time step cannot change while the feed runs"),
}


@pytest.mark.parametrize("name", sorted(ERRORS))
def test_errors(tmp_path, name):
    fix, pattern = ERRORS[name]
    write_data(tmp_path / "one.data", [[0.0, 1.0]], [R], box=(-5.0, 5.0, 0.0, 10.0))
    deck = deck_header(boundary="f f p") + f"read_data one.data\n{fix}\nrun 0\n"
    rc, out = run_lmp(deck, tmp_path, check=False)
    err = lammps_error(out)
    assert rc != 0 and err is not None
    assert __import__("re").search(pattern, err), err
