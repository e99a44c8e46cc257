# SPDX-License-Identifier: GPL-2.0-or-later
"""fix icedem/gravity: gravity G along -y, the forces of LAMMPS' fix gravity
G vector 0 -1 0 bit for bit, and its energy -sum m g.x (summed when asked).
Checked against fix gravity on a falling, colliding heap on 1 and 2 ranks
(thermo with the energies at %.17g and dumps identical), against the free-fall
closed form, and for its errors.
"""

import numpy as np
import pytest

from icedem_testlib import deck_header, lammps_error, run_lmp, thermo, thermo_lines, write_data

G = 9.81


def _deck(tmp_path, gravity, tag, nsteps=600):
    # 300 discs (the fix works on them in one pass), some bonded in pairs,
    # a third outside the group (they float), falling onto a sloping bed
    rng = np.random.default_rng(3)
    n = 300
    x = np.column_stack([(np.arange(n) % 30) * 1.1, 2.0 + (np.arange(n) // 30) * 1.1])
    x += rng.uniform(-0.04, 0.04, x.shape)
    types = np.where(np.arange(n) % 3 == 0, 2, 1)
    bonds = [(i + 1, i + 2) for i in range(0, n - 1, 7) if i % 30 != 29]
    write_data(tmp_path / "heap.data", x, [0.5] * n, bonds=bonds, types=types,
               box=(-5.0, 40.0, -5.0, 30.0), vel=rng.normal(0.0, 0.5, (n, 3)))
    return (deck_header(boundary="f f p", cutoff=3.0) + "read_data heap.data\n"
            "set group all density/disc 917.0\n"
            "pair_style icedem/contact\npair_coeff * * 1.0e6 2.0e3\n"
            "bond_style icedem/beam\nbond_coeff 1 1.0e6 1.0e5 1.0e3 1.0e2 1e30\n"
            "group heavy type 1\n"
            "fix nve all icedem/nve\n"
            + gravity +
            "fix_modify g energy yes\n"
            "fix bed all icedem/wall ks 1.0e6 gamma 2.0e3 plane 0.0 0.0 0.05 1.0\n"
            "timestep 1.0e-3\nneighbor 0.3 bin\nneigh_modify every 1 delay 0 check yes\n"
            "thermo_style custom step ke pe f_g\nthermo_modify format float %.17g\nthermo 50\n"
            f"dump d all custom 100 dump.{tag} id x y vx vy fx fy\n"
            f"dump_modify d format float %.17g sort id\nrun {nsteps}\n")


@pytest.mark.parametrize("nprocs", [1, 2])
def test_gravity_equals_fix_gravity_bit_for_bit(tmp_path, nprocs):
    outs = {}
    for tag, fix in (("lammps", f"fix g heavy gravity {G} vector 0 -1 0\n"),
                     ("icedem", f"fix g heavy icedem/gravity {G}\n")):
        outs[tag] = run_lmp(_deck(tmp_path, fix, tag), tmp_path, nprocs=nprocs,
                            name=f"in.{tag}")[1]
    rows = {k: [ln for ln in thermo_lines(v) if not ln.strip().startswith("Step")]
            for k, v in outs.items()}
    assert len(rows["icedem"]) == 13 and rows["icedem"] == rows["lammps"]
    assert (tmp_path / "dump.icedem").read_text() == (tmp_path / "dump.lammps").read_text()
    # the heap fell and hit the bed: potential energy (f_g, in pe) went down
    cols, a = thermo(outs["icedem"])[-1]
    eg = a[:, cols.index("f_g")]
    assert eg[-1] < eg[0] - 1.0e5


def test_free_fall_and_energy(tmp_path):
    """One disc: v_y = -G t exactly as fix nve integrates it; f_g = m G y."""
    write_data(tmp_path / "one.data", [[0.0, 5.0]], [0.5], box=(-5.0, 5.0, -50.0, 10.0))
    out = run_lmp(deck_header(boundary="f f p") + "read_data one.data\n"
                  "set group all density/disc 917.0\npair_style zero 1.0\npair_coeff * *\n"
                  "bond_style zero\nbond_coeff *\nfix nve all icedem/nve\n"
                  f"fix g all icedem/gravity {G}\nvariable vy equal vy[1]\n"
                  "variable y equal y[1]\nvariable m equal mass[1]\n"
                  "thermo_style custom step v_vy v_y v_m f_g\nthermo_modify format float %.17g\n"
                  "thermo 100\ntimestep 1.0e-3\nrun 500\n", tmp_path)[1]
    cols, a = thermo(out)[-1]
    assert a[-1, cols.index("v_vy")] == pytest.approx(-G * 0.5, rel=1e-12)
    m, y = a[:, cols.index("v_m")], a[:, cols.index("v_y")]
    np.testing.assert_allclose(a[:, cols.index("f_g")], m * G * y, rtol=1e-12)


@pytest.mark.parametrize("cmd, msg", [
    ("fix g all icedem/gravity", "expected fix ID group icedem/gravity G"),
    ("fix g all icedem/gravity 9.81 vector 0 -1 0", "expected fix ID group icedem/gravity G"),
])
def test_errors(tmp_path, cmd, msg):
    write_data(tmp_path / "one.data", [[0.0, 5.0]], [0.5], box=(-5.0, 5.0, -50.0, 10.0))
    rc, out = run_lmp(deck_header(boundary="f f p") + f"read_data one.data\n{cmd}\n", tmp_path,
                      check=False)
    assert rc != 0 and msg in lammps_error(out)
