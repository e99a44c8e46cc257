"""Restart: N steps + write_restart + read_restart (new process) + N steps must
reproduce a continuous 2N-step run bit for bit: positions, velocities, spins,
the unwrapped rotation angle phi of fix icedem/nve and the beam history.

Conditions for a bitwise comparison (both runs use them):
- atom_modify sort 0 0.0: the run after read_restart sorts atoms at setup,
  which changes the order of the force sums (last-bit differences).
- after read_restart in 2D, LAMMPS leaves extra/dof of thermo_temp at 3
  (computes made before the box know dimension 2 only through the dimension
  command), so Temp and the rounding of Press would differ: the restarted
  decks set compute_modify thermo_temp extra/dof 2 (the data-file value).
- periodic boxes: write_restart and the setup of the next run wrap positions
  into the box at step N; x - L rounds differently from a later wrap.  With
  neighbour builds at fixed steps (neigh_modify every 20 check no, N a
  multiple of 20) the wraps happen at the same steps in both runs.
"""

import re

import numpy as np
import pytest

from icedem_testlib import deck_header, run_lmp, thermo, thermo_lines, write_data
from lattice_gen import write_lattice

DT = 0.005
STYLES = """pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.5 0.05 1e9
"""


def _run_settings(periodic):
    neigh = ("neigh_modify every 20 delay 0 check no" if periodic
             else "neigh_modify every 1 delay 0 check yes")
    return f"""fix 1 all icedem/nve
timestep {DT}
neighbor 0.3 bin
{neigh}
atom_modify sort 0 0.0
thermo_style custom step ebond ke press pe
thermo_modify format float %20.15g
thermo 50
"""


def _dump(every, name):
    return (f"dump d all custom {every} {name} id x y vx vy omegaz f_1\n"
            "dump_modify d format float %20.15g sort id\n")


def _snapshots(path):
    """{step: list of atom lines} of a text dump."""
    lines = path.read_text().splitlines()
    snaps, k = {}, 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            start = k + 9
            snaps[step] = lines[start:start + n]
            k = start + n
        else:
            k += 1
    return snaps


def _restart_pair(tmp_path, data_setup, settings, n):
    """Continuous run A (2n steps) and restarted run B (n + restart + n).
    Returns (outA, outB1, outB2, dumpsA, dumpsB)."""
    head = data_setup + settings
    deck_a = head + _dump(n, "dump.A") + f"run {2 * n}\n"
    deck_b1 = head + _dump(n, "dump.B1") + f"run {n}\nwrite_restart state.rst\n"
    deck_b2 = ("read_restart state.rst\ncompute_modify thermo_temp extra/dof 2\n" + settings
               + _dump(n, "dump.B2") + f"run {n}\n")
    _, out_a = run_lmp(deck_a, tmp_path, name="in.A", timeout=120)
    _, out_b1 = run_lmp(deck_b1, tmp_path, name="in.B1", timeout=120)
    _, out_b2 = run_lmp(deck_b2, tmp_path, name="in.B2", timeout=120)
    dumps_a = _snapshots(tmp_path / "dump.A")
    dumps_b = {**_snapshots(tmp_path / "dump.B1"), **_snapshots(tmp_path / "dump.B2")}
    return out_a, out_b1, out_b2, dumps_a, dumps_b


def _neighbor_builds(out):
    return [int(v) for v in re.findall(r"Neighbor list builds = (\d+)", out)]


@pytest.mark.parametrize("periodic", [False, True], ids=["fixed-box", "periodic"])
def test_restart_is_bitwise(tmp_path, periodic):
    n = 500
    write_lattice(tmp_path / "data.lat", 16, 16, periodic=periodic, seed=3, vscale=0.3,
                  wscale=1.0, drift=(0.3, 0.15))
    bnd = "p p p" if periodic else "f f p"
    setup = deck_header(boundary=bnd, cutoff=3.0) + "read_data data.lat\n" \
        "set group all density/disc 1.0\n" + STYLES
    out_a, out_b1, out_b2, da, db = _restart_pair(tmp_path, setup, _run_settings(periodic), n)

    la, lb1, lb2 = thermo_lines(out_a), thermo_lines(out_b1), thermo_lines(out_b2)
    # header + steps 0, 50, ..., 2n;  B1: header + 0..n;  B2: header + n..2n
    assert len(la) == 1 + 2 * n // 50 + 1
    assert lb1 == la[:len(lb1)]
    assert lb1[-1].split()[0] == str(n) and lb2[1].split()[0] == str(n)
    assert lb2[1:] == la[len(lb1) - 1:], "thermo after restart differs from the continuous run"

    # the state is not trivial: beams are loaded, discs move and spin
    cols, rows = thermo(out_a)[0]
    assert rows[-1][cols.index("E_bond")] > 1e-3
    assert rows[-1][cols.index("KinEng")] > 1.0
    assert min(_neighbor_builds(out_a)) > 0 and min(_neighbor_builds(out_b2)) > 0

    # per-atom state at n (restart written / read) and at 2n, printed to 15 digits
    assert da[n] == db[n]
    assert da[2 * n] == db[2 * n], "final positions/velocities/spins/phi differ after restart"
    assert da[2 * n] != da[n]


def test_phi_unwrapped_across_restart(tmp_path):
    """A rigidly spinning bonded pair and a free spinning disc turn many times;
    phi keeps counting after read_restart when fix icedem/nve gets the same ID."""
    omega_pair, omega_free = 2.0, 20.0
    x = np.array([[0.0, 0.0], [1.0, 0.0], [10.0, 0.0]])
    vel = np.zeros((3, 3))
    # rigid rotation of the pair about its centre (0.5, 0): v = Omega x (x - c), spin Omega
    vel[0] = [0.0, -0.5 * omega_pair, omega_pair]
    vel[1] = [0.0, 0.5 * omega_pair, omega_pair]
    vel[2] = [0.0, 0.0, omega_free]
    write_data(tmp_path / "data.spin", x, [0.5, 0.5, 0.5], bonds=[(1, 2)],
               box=(-5.0, 15.0, -5.0, 5.0), vel=vel)
    n = 400
    setup = deck_header(boundary="f f p", cutoff=3.0) + "read_data data.spin\n" \
        "set group all density/disc 1.0\n" + STYLES
    out_a, _, _, da, db = _restart_pair(tmp_path, setup, _run_settings(False), n)
    assert da[n] == db[n] and da[2 * n] == db[2 * n]

    def phi(snap):
        return np.array([float(line.split()[6]) for line in snap])

    t = n * DT
    p_n, p_2n = phi(db[n]), phi(db[2 * n])
    # free disc: phi = omega t exactly up to the rounding of n additions
    assert p_n[2] == pytest.approx(omega_free * t, rel=1e-12)
    assert p_2n[2] == pytest.approx(omega_free * 2 * t, rel=1e-12)
    assert p_n[2] > 2 * np.pi and p_2n[2] > p_n[2] + 2 * np.pi
    # bonded pair: turns more than a full turn (Omega t = 8 rad by step 2n); the beam only
    # stretches slightly by the centrifugal force (strain ~1.5 %), so omega stays near Omega
    assert np.all(p_2n[:2] > 2 * np.pi)
    np.testing.assert_allclose(p_2n[:2], omega_pair * 2 * t, rtol=0.05)

    # without the same fix ID, phi restarts from the quaternion: known modulo 4 pi only
    deck_c = "read_restart state.rst\nfix 7 all icedem/nve\n" \
        "dump d all custom 1 dump.C id f_7\ndump_modify d format float %20.15g sort id\nrun 0\n"
    run_lmp(deck_c, tmp_path, name="in.C", timeout=60)
    p_c = np.array([float(line.split()[1]) for line in _snapshots(tmp_path / "dump.C")[n]])
    assert np.all(np.abs(p_c) <= 2 * np.pi + 1e-12)
    assert p_c[2] < p_n[2] - 2 * np.pi
    np.testing.assert_allclose(np.cos(p_c), np.cos(p_n), atol=1e-12)
    np.testing.assert_allclose(np.sin(p_c), np.sin(p_n), atol=1e-12)


def test_prestressed_beams_survive_restart(tmp_path):
    """Beam references (l0, end angles) are restart data: a strained lattice has
    the same beam energy, lengths and end rotations right after read_restart."""
    write_lattice(tmp_path / "data.lat", 10, 10, periodic=False, seed=5)
    local = """compute bl all bond/local engpot b1 b2 b3 b4
compute pa all property/local batom1 batom2
dump bl all local 1 {name} c_pa[1] c_pa[2] c_bl[1] c_bl[2] c_bl[3] c_bl[4] c_bl[5]
dump_modify bl format float %20.15g
thermo_style custom step ebond press
thermo_modify format float %20.15g
"""
    deck_1 = deck_header(boundary="f f p", cutoff=3.0) + "read_data data.lat\n" \
        "set group all density/disc 1.0\n" + STYLES + "fix 1 all icedem/nve\nrun 0\n" \
        "displace_atoms all random 0.03 0.03 0.0 4321 units box\n" \
        "set atom 5 quat 0 0 1 17.0\nset atom 23 quat 0 0 1 -11.0\n" \
        + local.format(name="bl.before") + "run 0\nwrite_restart pre.rst\n"
    deck_2 = "read_restart pre.rst\nfix 1 all icedem/nve\n" + local.format(name="bl.after") \
        + "run 0\n"
    _, out1 = run_lmp(deck_1, tmp_path, name="in.1", timeout=60)
    _, out2 = run_lmp(deck_2, tmp_path, name="in.2", timeout=60)
    before, after = thermo_lines(out1)[-1], thermo_lines(out2)[-1]
    assert before == after
    ebond = float(before.split()[1])
    assert ebond > 1e-3  # if the references were lost, the beams would restart stress-free (0)

    def rows(path):
        lines = path.read_text().splitlines()
        k = lines.index(next(s for s in lines if s.startswith("ITEM: ENTRIES")))
        return sorted(tuple(s.split()) for s in lines[k + 1:])

    rb, ra = rows(tmp_path / "bl.before"), rows(tmp_path / "bl.after")
    assert len(rb) > 200 and rb == ra
    # strained and rotated: nonzero strains, and the set quats show as end rotations
    strain = np.array([float(r[4]) for r in rb])
    assert np.abs(strain).max() > 0.01
    th = np.array([[float(r[5]), float(r[6])] for r in rb])
    assert np.abs(th).max() == pytest.approx(np.radians(17.0), abs=0.1)
