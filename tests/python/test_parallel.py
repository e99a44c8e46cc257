"""1 vs 2 MPI ranks: the same deck gives the same trajectory.

Force sums run in a different order on 2 ranks, so the runs agree to rounding
(~1e-13 after 2000 steps, measured), not bit for bit; thermo printed with 10
significant digits must be identical.  Beams are evaluated in atom-ID order on
every rank, so a beam whose two discs sit on different ranks gives the same
force on both.
"""

import re

import numpy as np
import pytest

from icedem_testlib import deck_header, run_lmp, thermo, thermo_lines, write_data
from lattice_gen import write_lattice

NSTEP = 2000


def _read_dump(path):
    """{step: array sorted by id} of a text dump with a numeric header line."""
    lines = path.read_text().splitlines()
    out, k = {}, 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            box = np.array([[float(v) for v in lines[k + 5 + d].split()[:2]] for d in range(2)])
            cols = lines[k + 8].split()[2:]
            a = np.array([[float(v) for v in s.split()] for s in lines[k + 9:k + 9 + n]])
            out[step] = (cols, a[np.argsort(a[:, 0])], box)
            k += 9 + n
        else:
            k += 1
    return out


def _neighbor_builds(out):
    return int(re.search(r"Neighbor list builds = (\d+)", out).group(1))


@pytest.mark.parametrize("boundary", ["p p p", "s s p"], ids=["periodic", "shrink-wrapped"])
def test_one_vs_two_ranks(tmp_path, boundary):
    periodic = boundary.startswith("p")
    _, _, bonds, _ = write_lattice(tmp_path / "data.lat", 16, 16, periodic=periodic, seed=11,
                                   vscale=0.3, wscale=1.0, drift=(0.5, 0.2))
    deck = deck_header(boundary=boundary, cutoff=3.0) + f"""read_data ../data.lat
set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.5 0.05 1e9
fix 1 all icedem/nve
timestep 0.005
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
thermo_style custom step ebond ke press pe pxy
thermo_modify format float %.10g
thermo 100
dump d all custom {NSTEP} dump.* id proc x y vx vy omegaz f_1
dump_modify d format float %20.15g sort id
run {NSTEP}
"""
    res = {}
    for nprocs in (1, 2):
        _, out = run_lmp(deck, tmp_path / f"np{nprocs}", nprocs=nprocs, timeout=120)
        res[nprocs] = out
    assert "2 by 1 by 1 MPI processor grid" in res[2] or "1 by 2 by 1 MPI processor grid" in res[2]

    l1, l2 = thermo_lines(res[1]), thermo_lines(res[2])
    assert len(l1) == 1 + NSTEP // 100 + 1
    assert l1 == l2, "thermo output differs between 1 and 2 MPI ranks"

    # the run is not trivial: several rebuilds, loaded beams
    nb1, nb2 = _neighbor_builds(res[1]), _neighbor_builds(res[2])
    assert nb1 >= 10 and nb1 == nb2
    cols, rows = thermo(res[1])[0]
    assert np.all(rows[1:, cols.index("E_bond")] > 1e-3)

    d1 = _read_dump(tmp_path / "np1" / f"dump.{NSTEP}")
    d2 = _read_dump(tmp_path / "np2" / f"dump.{NSTEP}")
    d2_0 = _read_dump(tmp_path / "np2" / "dump.0")
    cols, a1, box1 = d1[NSTEP]
    _, a2, box2 = d2[NSTEP]
    _, a0, _ = d2_0[0]
    np.testing.assert_array_equal(a1[:, 0], a2[:, 0])
    # atoms migrated between the ranks (each rank kept some)
    assert set(a2[:, 1]) == {0.0, 1.0}
    moved = np.count_nonzero(a0[:, 1] != a2[:, 1])
    if periodic:
        assert moved > 20
    else:
        # the shrink-wrapped box (and with it the rank boundary) follows the drift
        assert box2[0, 0] - d2_0[0][2][0, 0] > 3.0
    # positions: minimum-image difference (an atom at the periodic boundary may be
    # wrapped on one run only); the lattice drifted 2000*0.005*0.5 = 5 spacings
    dx = a1[:, 2:4] - a2[:, 2:4]
    if periodic:
        L = box1[:, 1] - box1[:, 0]
        dx -= np.round(dx / L) * L
    else:
        np.testing.assert_allclose(box1, box2, rtol=0, atol=1e-9)
    assert np.abs(dx).max() < 1e-9
    np.testing.assert_allclose(a1[:, 4:], a2[:, 4:], rtol=0, atol=1e-9)
    # beams join discs on different ranks, at the start and at the end
    for snap in (a0, a2):
        proc = dict(zip(snap[:, 0].astype(int), snap[:, 1]))
        assert sum(proc[i] != proc[j] for i, j in bonds) > 20


def test_beam_across_periodic_boundary_two_ranks(tmp_path):
    """Two discs on opposite sides of the periodic x boundary, each on its own
    rank, joined by a beam through the boundary: static force check against the
    beam law, then a drifting, spinning pair compared between 1 and 2 ranks."""
    ks, kb = 100.0, 10.0
    x = np.array([[0.3, 2.0], [9.7, 2.0]])
    write_data(tmp_path / "data.pbc", x, [0.3, 0.3], bonds=[(1, 2)], box=(0.0, 10.0, 0.0, 4.0))
    head = deck_header(boundary="p p p", cutoff=2.0) + f"""read_data ../data.pbc
set group all density/disc 1.0
pair_style zero 0.5
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 {ks} {kb} 0.2 0.02 1e9
fix 1 all icedem/nve
timestep 0.002
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
thermo_modify format float %.10g
run 0
"""
    static = head + """set atom 1 x 0.36
dump d all custom 1 dump.static id proc x y fx fy tqz
dump_modify d format float %20.15g sort id
run 0
undump d
"""
    dyn = head + """set atom 2 quat 0 0 1 5.0
velocity all set 3.0 1.0 0.0 units box
set atom 1 omega 0 0 2.0
thermo_style custom step ebond ke pxx pxy
thermo 50
dump d all custom 1000 dump.dyn id proc x y vx vy omegaz f_1
dump_modify d format float %20.15g sort id
run 1000
"""
    stat, dynl, dumps = {}, {}, {}
    for nprocs in (1, 2):
        wd = tmp_path / f"np{nprocs}"
        run_lmp(static, wd, nprocs=nprocs, name="in.static", timeout=60)
        stat[nprocs] = _read_dump(wd / "dump.static")
        _, out = run_lmp(dyn, wd, nprocs=nprocs, name="in.dyn", timeout=60)
        dynl[nprocs] = thermo_lines(out)
        dynout = out
        dumps[nprocs] = _read_dump(wd / "dump.dyn")

    cols, a, _ = next(iter(stat[2].values()))
    assert list(a[:, 1]) == [0.0, 1.0]  # each disc on its own rank
    # l0 = 0.6 through the boundary, stretched to 0.66: eps = 0.1, axial force
    # ks eps / l0 on disc 1 towards disc 2, i.e. along -x; no bending
    f_axial = ks * 0.1 / 0.6
    np.testing.assert_allclose(a[:, 4], [-f_axial, f_axial], rtol=1e-12)
    np.testing.assert_allclose(a[:, 5:], 0.0, atol=1e-12)
    _, a1, _ = next(iter(stat[1].values()))
    np.testing.assert_array_equal(a1[:, 2:], a[:, 2:])

    assert len(dynl[1]) > 10 and dynl[1] == dynl[2]
    _, e1, _ = dumps[1][1000]
    _, e2, _ = dumps[2][1000]
    # the pair travelled 6 box units in x: disc 1 went from rank 0 to rank 1,
    # disc 2 through the periodic boundary (rank 1 -> 0 -> 1)
    _, s2, _ = dumps[2][0]
    assert s2[0, 1] == 0.0 and e2[0, 1] == 1.0
    # centre of mass (equal masses) moved by v t = 6 exactly up to rounding
    sep = e1[1, 2] - e1[0, 2]
    sep -= 10.0 * np.round(sep / 10.0)
    assert e1[0, 2] + 0.5 * sep == pytest.approx(0.5 * (0.3 + 9.7 - 10.0) + 6.0, abs=1e-9)
    np.testing.assert_allclose(e1[:, 2:], e2[:, 2:], rtol=0, atol=1e-12)
    # the beam stayed loaded (bent by the 5 degree end rotation, spinning disc 1)
    cols, rows = thermo(dynout)[-1]
    assert np.all(rows[:, cols.index("E_bond")] > 1e-4)
