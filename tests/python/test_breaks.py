"""Breaking of icedem/beam beyond test_fracture.py: the stress criterion, break
events (compute icedem/breaks), agreement of the two copies of a beam across a
rank boundary (the repair step) and the blow-up guard."""

import os

import numpy as np
import pytest

from icedem_testlib import (deck_header, fracture_setup, lammps, lammps_error, ramp_deck,
                            run_lmp, thermo, thermo_lines, write_data)
from lattice_gen import write_lattice

KS, KB = 100.0, 10.0
H = "c_beams"


def _two(tmp_path):
    write_data(tmp_path / "data.two", [[0, 0], [1.0, 0]], [0.5, 0.5], bonds=[(1, 2)],
               box=(-3, 5, -3, 3))


def _ramp_deck(style, threshold, v=0.01, dt=0.01, nsteps=400, extra=""):
    # disc 1 held, disc 2 moved at speed v: eps(step) = v*step*dt/l0 (l0 = 1),
    # with the break events dumped every step
    return ramp_deck(style, threshold, KS, KB, v=v, dt=dt, nsteps=nsteps, fmt="%.17g",
                     computes="compute brk all icedem/breaks\n"
                              "dump e all local 1 dump.brk c_brk[*]\n"
                              "dump_modify e format float %.17g\n",
                     extra=extra)


def _events(path):
    """All entries of a dump local file of c_brk[*]: array (n, 7)."""
    rows, lines, k = [], path.read_text().splitlines(), 0
    while k < len(lines):
        if lines[k].startswith("ITEM: NUMBER OF ENTRIES"):
            n = int(lines[k + 1])
            while not lines[k].startswith("ITEM: ENTRIES"):
                k += 1
            rows += [[float(v) for v in s.split()] for s in lines[k + 1:k + 1 + n]]
            k += 1 + n
        else:
            k += 1
    return np.array(rows).reshape(-1, 7)


# ---- 1. stress criterion -----------------------------------------------------

def test_stress_criterion_tension_ramp(tmp_path):
    """sigma = ks eps / l0^2 in pure tension: breaks at the first step with
    sigma > sigma_c, within one step's strain increment (1e-4)."""
    _two(tmp_path)
    sig_c = 2.37                      # eps_c = sig_c l0^2 / ks = 0.0237
    _, out = run_lmp(_ramp_deck("break stress", sig_c), tmp_path)
    cols, rows = thermo(out)[0]
    eps, broken = rows[:, cols.index("v_eps")], rows[:, cols.index(f"{H}[1]")]
    k = int(np.argmax(broken > 0))
    assert broken[-1] == 1
    assert KS * eps[k] > sig_c >= KS * eps[k - 1]
    assert eps[k] - sig_c / KS < 1e-4 + 1e-12
    ev = _events(tmp_path / "dump.brk")
    assert ev.shape == (1, 7)
    step, i1, i2, x, y, e, mode = ev[0]
    assert (step, i1, i2, mode) == (rows[k, 0], 1, 2, 1)        # tension
    np.testing.assert_allclose(e, 0.5 * KS * eps[k] ** 2, rtol=1e-9)
    np.testing.assert_allclose([x, y], [0.5 * (1.0 + eps[k]), 0.0], rtol=0, atol=1e-12)


def test_stress_criterion_bending_ramp(tmp_path):
    """Positions fixed, disc 2 turned by dtheta per evaluation: sigma = 6 kb |theta| / l0^2
    exceeds sigma_c first at theta_k, within one increment; event mode 3 (bending)."""
    _two(tmp_path)
    sig_c, dth = 1.53, 0.001          # theta_c = sig_c / (6 kb) = 0.0255 rad
    L = lammps()
    L.command(f"shell cd {tmp_path}")
    L.commands_string(deck_header(cutoff=3.0, boundary="f f p") + f"""read_data data.two
set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam break stress
bond_coeff 1 {KS} {KB} 0.0 0.0 {sig_c}
compute beams all icedem/beams
compute brk all icedem/breaks
run 0 post no
""")
    theta_k = None
    for k in range(1, 60):
        th = k * dth
        L.command(f"set atom 2 quat 0 0 1 {float(np.degrees(th))!r}")
        L.command("run 0 post no")
        if L.numpy.extract_compute("beams", 0, 1)[0] == 1.0:
            theta_k = th
            break
        assert L.get_thermo("ebond") == pytest.approx(0.5 * KB * th**2, rel=1e-9)
    assert theta_k is not None
    assert 6 * KB * theta_k > sig_c >= 6 * KB * (theta_k - dth)
    ev = L.numpy.extract_compute("brk", 2, 2)    # local array
    assert ev.shape == (1, 7)
    assert tuple(ev[0, [1, 2, 6]]) == (1, 2, 3)
    np.testing.assert_allclose(ev[0, 5], 0.5 * KB * theta_k**2, rtol=1e-9)
    np.testing.assert_allclose(ev[0, 3:5], [0.5, 0.0], atol=1e-12)
    L.close()


def test_stress_is_largest_fibre_stress(tmp_path):
    """Tension plus bending: sigma = (ks eps + 6 kb max|theta|) / l0^2 with l0 = 2:
    a state just below sigma_c survives, just above breaks."""
    write_data(tmp_path / "data.two", [[0, 0], [2.0, 0]], [1.0, 1.0], bonds=[(1, 2)],
               box=(-3, 6, -3, 3))
    eps, tha, thb = 0.01, -0.004, 0.003
    sigma = (KS * eps + 6 * KB * max(abs(tha), abs(thb))) / 4.0
    res = {}
    for tag, thr in (("below", sigma * (1 + 1e-6)), ("above", sigma * (1 - 1e-6))):
        L = lammps()
        L.command(f"shell cd {tmp_path}")
        L.commands_string(deck_header(cutoff=4.0, boundary="f f p") + f"""read_data data.two
set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam break stress
bond_coeff 1 {KS} {KB} 0.0 0.0 {thr!r}
compute beams all icedem/beams
run 0 post no
set atom 2 x {2.0 * (1 + eps)!r}
set atom 1 quat 0 0 1 {float(np.degrees(tha))!r}
set atom 2 quat 0 0 1 {float(np.degrees(thb))!r}
run 0 post no
""")
        res[tag] = L.numpy.extract_compute("beams", 0, 1)[0]
        L.close()
    assert res == {"below": 0.0, "above": 1.0}


# ---- 2. break events -----------------------------------------------------------

@pytest.mark.parametrize("v", [0.01, -0.01])
def test_event_tension_and_compression(tmp_path, v):
    """Pure tension / pure compression with the energy criterion: one event with the
    IDs, the energy at break (= ebond of the step before plus one increment) and
    mode 1 / 2."""
    _two(tmp_path)
    eps_c = 0.0237
    _, out = run_lmp(_ramp_deck("", 0.5 * KS * eps_c**2, v=v), tmp_path)
    cols, rows = thermo(out)[0]
    eps, broken = rows[:, cols.index("v_eps")], rows[:, cols.index(f"{H}[1]")]
    k = int(np.argmax(broken > 0))
    assert abs(eps[k]) > eps_c >= abs(eps[k - 1])
    ev = _events(tmp_path / "dump.brk")
    assert ev.shape == (1, 7)
    assert tuple(ev[0, [0, 1, 2, 6]]) == (rows[k, 0], 1, 2, 1 if v > 0 else 2)
    np.testing.assert_allclose(ev[0, 5], 0.5 * KS * eps[k] ** 2, rtol=1e-9)


def test_events_dropped_after_invocation(tmp_path):
    """Events are handed out once: a dump every 50 steps shows the event in the
    first dump after the break only; a second compute icedem/breaks is refused."""
    _two(tmp_path)
    deck = _ramp_deck("", 0.5 * KS * 0.0237**2).replace("dump e all local 1", "dump e all local 50")
    _, out = run_lmp(deck, tmp_path)
    text = (tmp_path / "dump.brk").read_text().split("ITEM: TIMESTEP")[1:]
    counts = {int(t.split()[0]): int(t.split("ITEM: NUMBER OF ENTRIES")[1].split()[0])
              for t in text}
    # eps = 1e-4 * step exceeds 0.0237 first at step 238 -> shown at 250 only
    assert {s: c for s, c in counts.items() if c} == {250: 1}
    assert len(counts) == 9
    rc, out = run_lmp(deck.replace("compute brk all icedem/breaks",
                                   "compute brk all icedem/breaks\ncompute brk2 all icedem/breaks"),
                      tmp_path, check=False)
    assert rc != 0 and "Only one compute icedem/breaks" in lammps_error(out)


def _frac_deck(nsteps, extra="", every=50):
    return fracture_setup() + f"""compute beams all icedem/beams
compute brk all icedem/breaks
compute bl all property/local batom1 batom2
compute nb all property/atom nbonds
compute snb all reduce sum c_nb
dump e all local 37 dump.brk c_brk[*]
dump_modify e format float %.17g
thermo_style custom step ebond ke bonds c_snb {H}[1] {H}[2] {H}[3]
thermo_modify format float %.10g
thermo {every}
{extra}
run {nsteps}
run 0 post no
write_dump all local final.bonds c_bl[1] c_bl[2]
write_dump all custom final.nb id c_nb
"""


def _final_state(wd):
    lines = (wd / "final.bonds").read_text().splitlines()
    k = lines.index("ITEM: ENTRIES c_bl[1] c_bl[2]")
    pairs = {tuple(sorted(int(float(v)) for v in s.split())) for s in lines[k + 1:]}
    lines = (wd / "final.nb").read_text().splitlines()
    k = next(i for i, s in enumerate(lines) if s.startswith("ITEM: ATOMS"))
    nb = {int(a): int(float(b)) for a, b in (s.split() for s in lines[k + 1:])}
    return pairs, nb


def _consistent(pairs, nb):
    """Every atom's own bond count equals the beams (seen from the lower-ID atom) it is in."""
    cnt = dict.fromkeys(nb, 0)
    for a, b in pairs:
        cnt[a] += 1
        cnt[b] += 1
    return cnt == nb


@pytest.fixture(scope="module")
def lattice(tmp_path_factory):
    d = tmp_path_factory.mktemp("lat")
    _, _, bonds, _ = write_lattice(d / "data.lat", 16, 16, periodic=True, seed=5, vscale=0.3,
                                   wscale=1.0)
    return d, len(bonds)


def test_events_one_and_two_ranks(lattice):
    """A fracturing run from a data file: the events equal the broken counter, every
    broken pair appears once, and 1 and 2 ranks give the same event list."""
    d, n0 = lattice
    ev, outs = {}, {}
    for nprocs in (1, 2):
        wd = d / f"ev{nprocs}"
        _, outs[nprocs] = run_lmp(_frac_deck(600), wd, nprocs=nprocs, timeout=180)
        ev[nprocs] = _events(wd / "dump.brk")
        pairs, nb = _final_state(wd)
        assert _consistent(pairs, nb)
    cols, rows = thermo(outs[1])[0]
    nbroken = rows[-1, cols.index(f"{H}[1]")]
    assert nbroken > 20
    e1 = ev[1][np.lexsort((ev[1][:, 2], ev[1][:, 1], ev[1][:, 0]))]
    e2 = ev[2][np.lexsort((ev[2][:, 2], ev[2][:, 1], ev[2][:, 0]))]
    assert len(e1) == nbroken                                       # events == counter
    assert len({(a, b) for a, b in e1[:, 1:3]}) == len(e1)         # each beam once
    assert np.all(e1[:, 1] < e1[:, 2]) and set(e1[:, 6]) <= {1.0, 2.0, 3.0}
    np.testing.assert_array_equal(e1[:, [0, 1, 2, 6]], e2[:, [0, 1, 2, 6]])
    np.testing.assert_allclose(e1[:, 3:6], e2[:, 3:6], rtol=1e-9, atol=1e-12)
    assert np.all(e1[:, 5] > 0.02)                                  # E > E_c at break
    assert thermo_lines(outs[1]) == thermo_lines(outs[2])


# ---- 3. rank agreement (repair) --------------------------------------------------

def test_repair_keeps_both_copies_in_agreement(lattice, monkeypatch, knobs_plugin_dir):
    """The thresholds of rank 1 are raised by 30 % (testing knob of a test build of the
    plugin), so the two copies of a beam across the rank boundary disagree.  Without the
    repair beams survive on one atom only (num_bond sum != 2 nbonds); with it every beam
    is on both atoms or none."""
    d, n0 = lattice
    monkeypatch.setenv("ICEDEM_PLUGIN_DIR", knobs_plugin_dir)
    monkeypatch.setenv("ICEDEM_TEST_PERTURB_THRESHOLD", "1 0.3")
    res = {}
    for repair in (False, True):
        if repair:
            monkeypatch.delenv("ICEDEM_TEST_NO_REPAIR", raising=False)
        else:
            monkeypatch.setenv("ICEDEM_TEST_NO_REPAIR", "1")
        wd = d / f"rep{int(repair)}"
        _, out = run_lmp(_frac_deck(600, every=10), wd, nprocs=2, timeout=180)
        cols, rows = thermo(out)[0]
        pairs, nb = _final_state(wd)
        res[repair] = (rows[:, cols.index("Bonds")], rows[:, cols.index("c_snb")], pairs, nb,
                       rows[:, cols.index(f"{H}[1]")], rows[:, cols.index(f"{H}[3]")])
    bonds, snb, pairs, nb, broken, now = res[False]
    assert not (np.array_equal(snb, 2 * bonds) and _consistent(pairs, nb))   # the test can fail
    bonds, snb, pairs, nb, broken, now = res[True]
    assert broken[-1] > 20
    # after each rebuild (every 20 steps; thermo every 10) the counts match exactly
    np.testing.assert_array_equal(snb[::2], 2 * bonds[::2])
    np.testing.assert_array_equal(broken + now, n0)
    assert _consistent(pairs, nb)
    assert len(pairs) == now[-1] == bonds[-1]


# ---- 4. blow-up guard ------------------------------------------------------------

def test_blowup_strain_above_one_with_break_no(tmp_path):
    _two(tmp_path)
    # eps = 0.1 per step (v dt = 0.1): |eps| > 1 first at step 11
    rc, out = run_lmp(_ramp_deck("break no", 1.0, v=10.0, nsteps=30), tmp_path, check=False)
    err = lammps_error(out)
    assert rc != 0 and err is not None
    assert "atoms 1 and 2" in err and "time step too large?" in err and "at step 11" in err
    strain = float(err.split("strain ")[1].split()[0])
    np.testing.assert_allclose(strain, 1.1, rtol=1e-9)
    cols, rows = thermo(out)[0]
    assert rows[-1, 0] == 10                       # steps up to 10 were fine


def test_blowup_nonfinite_rotation_any_criterion(tmp_path):
    _two(tmp_path)
    for style in ("", "break strain", "break stress", "break no"):
        deck = deck_header(cutoff=3.0, boundary="f f p") + f"""read_data data.two
set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam {style}
bond_coeff 1 {KS} {KB} 0.0 0.0 1.0
run 0 post no
variable big atom 1e308*1e308
set atom 2 quat 0 0 1 v_big
run 0 post no
"""
        rc, out = run_lmp(deck, tmp_path, check=False)
        err = lammps_error(out)
        assert rc != 0 and err is not None, style
        assert "atoms 1 and 2" in err and "non-finite" in err and "time step too large?" in err


def test_periodic_twin_entry_with_ghost_low_id_first(tmp_path):
    """Two discs joined through a periodic boundary on one rank, the higher ID first in
    the data file: the first bond-list entry has the lower-ID atom as a ghost image.
    The two entries compute the strain from different images, which differ in the last
    bit: at step 200 the ghost-first entry gives eps = 0.020000000000000018, the other
    0.019999999999999574 (same float operations as fix move and the ghost shift).  With a
    threshold in between, the beam must break at step 200 on both atoms at once (not
    survive on atom 1 for a step), count once and give one event."""
    write_data(tmp_path / "data.two", [[4.5, 0.0], [-2.5, 0.0]], [0.5, 0.5], bonds=[(1, 2)],
               box=(-3, 5, -3, 3))
    text = (tmp_path / "data.two").read_text().splitlines()
    k = text.index("Atoms # bpm/sphere") + 2
    text[k], text[k + 1] = text[k + 1], text[k]            # atom 2 gets local index 0
    (tmp_path / "data.two").write_text("\n".join(text) + "\n")
    x1, x2 = 4.5, -2.5 + 0.01 * (200 * 0.01)
    e_ghost_first, e_other = (x2 - (x1 - 8.0)) - 1.0, ((x2 + 8.0) - x1) - 1.0
    assert e_ghost_first > 0.0199999999999998 > e_other
    deck = _ramp_deck("break strain", 0.0199999999999998).replace(
        'boundary f f p', 'boundary p f p').replace(
        "variable eps equal (x[2]-x[1]-1.0)/1.0", "variable eps equal (x[2]+8.0-x[1]-1.0)/1.0")
    deck = deck.replace("thermo_style custom step v_eps ebond",
                        "compute nb all property/atom nbonds\ncompute snb all reduce sum c_nb\n"
                        "thermo_style custom step v_eps bonds c_snb ebond")
    deck = deck.replace("run 400", "run 400\nrun 0 post no")
    _, out = run_lmp(deck, tmp_path)
    cols, rows = thermo(out)[-1]
    assert rows[-1, cols.index("c_beams[1]")] == 1 and rows[-1, cols.index("c_beams[3]")] == 0
    assert rows[-1, cols.index("Bonds")] == 0 and rows[-1, cols.index("c_snb")] == 0
    ev = _events(tmp_path / "dump.brk")
    assert ev.shape == (1, 7) and tuple(ev[0, [0, 1, 2, 6]]) == (200, 1, 2, 1)
    cols1, rows1 = thermo(out)[0]
    k = int(np.argmax(rows1[:, cols1.index("c_beams[1]")] > 0))
    assert rows1[k, 0] == 200 and rows1[k, cols1.index("E_bond")] == 0.0
