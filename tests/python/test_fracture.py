"""Brittle breaking of icedem/beam (doc/model.md §3): threshold, accounting,
broken pairs become contacts, rank independence and restart."""

import re

import numpy as np
import pytest

from icedem_testlib import (deck_header, fracture_setup, lammps, ramp_deck, run_lmp, thermo,
                            thermo_lines, write_data)
from lattice_gen import write_lattice

KS, KB = 100.0, 10.0
H = "c_beams"


def _ramp_deck(style, threshold, **kw):
    # disc 1 is held, disc 2 is moved at constant speed: eps(step) = v*step*dt/l0
    return ramp_deck(style, threshold, KS, KB, **kw)


@pytest.mark.parametrize("criterion", ["energy", "strain"])
def test_breaks_when_threshold_first_exceeded(tmp_path, criterion):
    write_data(tmp_path / "data.two", [[0, 0], [1.0, 0]], [0.5, 0.5], bonds=[(1, 2)],
               box=(-3, 5, -3, 3))
    eps_c = 0.0237
    thr = 0.5 * KS * eps_c**2 if criterion == "energy" else eps_c
    style = "" if criterion == "energy" else "break strain"
    _, out = run_lmp(_ramp_deck(style, thr), tmp_path)
    cols, rows = thermo(out)[0]
    eps, ebond = rows[:, cols.index("v_eps")], rows[:, cols.index("E_bond")]
    broken, now = rows[:, cols.index(f"{H}[1]")], rows[:, cols.index(f"{H}[3]")]
    k = int(np.argmax(broken > 0))                       # first step with a broken beam
    assert broken[k] == 1 and broken[-1] == 1 and now[-1] == 0
    assert eps[k] > eps_c and eps[k - 1] <= eps_c        # within one step's increment
    assert eps[k] - eps_c < 0.01 * 0.01 + 1e-12
    # before breaking the energy is the elastic one; after, the beam is gone
    np.testing.assert_allclose(ebond[k - 1], 0.5 * KS * eps[k - 1] ** 2, rtol=1e-9)
    assert np.all(ebond[k:] == 0.0)
    np.testing.assert_array_equal(broken + now, 1.0)     # accounting, every step


def test_break_no_never_breaks(tmp_path):
    write_data(tmp_path / "data.two", [[0, 0], [1.0, 0]], [0.5, 0.5], bonds=[(1, 2)],
               box=(-3, 5, -3, 3))
    _, out = run_lmp(_ramp_deck("break no", 1e-6), tmp_path)
    cols, rows = thermo(out)[0]
    assert np.all(rows[:, cols.index(f"{H}[1]")] == 0)
    assert rows[-1, cols.index("E_bond")] > 0.05    # eps = 0.04 reached, E = 0.08


def test_broken_pair_becomes_contact(tmp_path):
    """A beam compressed until it breaks: from the next step the same pair repels
    through icedem/contact, with no neighbour-list rebuild in between (special bits
    cleared in place) and after a rebuild (special list edited)."""
    write_data(tmp_path / "data.two", [[0, 0], [1.0, 0]], [0.5, 0.5], bonds=[(1, 2)],
               box=(-3, 5, -3, 3))
    L = lammps()
    L.command(f"shell cd {tmp_path}")
    L.commands_string(deck_header(cutoff=3.0, boundary="f f p") + f"""read_data data.two
set group all density/disc 1.0
neighbor 0.5 bin
neigh_modify every 1000 delay 1000 check no
pair_style icedem/contact
pair_coeff * * 500.0 0.0
bond_style icedem/beam
bond_coeff 1 {KS} {KB} 0.0 0.0 0.01
compute beams all icedem/beams
group mover id 2
fix 1 mover move linear -0.01 0.0 0.0
timestep 1.0
thermo_style custom step ebond epair c_beams[1] c_beams[3]
thermo 1
run 5
""")
    # eps = -0.01 per step; E = 50 eps^2 exceeds 0.01 at step 2 (eps = -0.02)
    assert L.numpy.extract_compute("beams", 0, 1)[0] == 1.0
    assert L.get_thermo("ebond") == 0.0
    f = L.numpy.extract_atom("f")
    # contact at d = 0.95: ks eps / R with R = 1, eps = -0.05 -> disc 1 pushed to -x by 25
    np.testing.assert_allclose(f[0, :2], [-25.0, 0.0], rtol=1e-9)
    np.testing.assert_allclose(f[1, :2], [25.0, 0.0], rtol=1e-9)
    np.testing.assert_allclose(L.get_thermo("epair"), 0.5 * 500.0 * 0.05**2, rtol=1e-9)
    L.command("unfix 1")
    L.command("run 0")          # neighbour lists rebuilt from the edited special list
    f = L.numpy.extract_atom("f")
    np.testing.assert_allclose(f[0, :2], [-25.0, 0.0], rtol=1e-9)
    L.close()


def _fracture_deck(nsteps, extra="", read="read_data ../data.lat", every=50):
    return fracture_setup(read) + f"""compute bl all property/local batom1 batom2
compute beams all icedem/beams
thermo_style custom step ebond epair ke press {H}[1] {H}[2] {H}[3]
thermo_modify format float %.10g
thermo {every}
{extra}
run {nsteps}
"""


def _bond_pairs(out_dir):
    """Remaining beams as a set of (lower ID, higher ID) from the final dump local."""
    lines = (out_dir / "dump.bonds").read_text().splitlines()
    k = max(i for i, s in enumerate(lines) if s.startswith("ITEM: ENTRIES"))
    pairs = set()
    for s in lines[k + 1:]:
        a, b = (int(float(v)) for v in s.split())
        pairs.add((min(a, b), max(a, b)))
    return pairs


def test_fracture_accounting_and_two_ranks(tmp_path):
    """A lattice shaken hard enough to crack: every step initial - broken = remaining;
    the same thermo and the same surviving beams on 1 and 2 ranks."""
    _, _, bonds, _ = write_lattice(tmp_path / "data.lat", 16, 16, periodic=True, seed=5,
                                   vscale=0.3, wscale=1.0)
    n0 = len(bonds)
    res = {}
    for nprocs in (1, 2):
        wd = tmp_path / f"np{nprocs}"
        _, out = run_lmp(_fracture_deck(1000, "dump b all local 1000 dump.bonds c_bl[1] c_bl[2]"),
                         wd, nprocs=nprocs, timeout=180)
        res[nprocs] = (out, _bond_pairs(wd))
    out1, pairs1 = res[1]
    cols, rows = thermo(out1)[0]
    broken, now = rows[:, cols.index(f"{H}[1]")], rows[:, cols.index(f"{H}[3]")]
    assert broken[-1] > 20 and now[-1] > 0.3 * n0          # it cracked, not dissolved
    np.testing.assert_array_equal(broken + now, n0)
    assert len(pairs1) == now[-1]
    assert thermo_lines(out1) == thermo_lines(res[2][0])
    assert pairs1 == res[2][1]
    assert pairs1 <= {(min(a, b), max(a, b)) for a, b in bonds}


def test_restart_in_mid_fracture(tmp_path):
    write_lattice(tmp_path / "data.lat", 12, 12, periodic=True, seed=9, vscale=0.3, wscale=1.0)
    _, full = run_lmp(_fracture_deck(200, every=20), tmp_path / "full")
    _, first = run_lmp(_fracture_deck(100, every=20) + "write_restart ../mid.restart\n",
                       tmp_path / "first")
    deck2 = _fracture_deck(100, read="read_restart ../mid.restart", every=20).replace(
        "read_restart ../mid.restart\nset group all density/disc 1.0\n",
        "read_restart ../mid.restart\n").replace(
        "fix 1 all icedem/nve", "fix 1 all icedem/nve\ncompute_modify thermo_temp extra/dof 2")
    _, second = run_lmp(deck2, tmp_path / "second")
    cols, rows = thermo(full)[0]
    assert rows[-1, cols.index(f"{H}[1]")] > rows[len(rows) // 2, cols.index(f"{H}[1]")] > 0
    tail_full = [s for s in thermo_lines(full) if not s.startswith("Step")]
    tail_second = [s for s in thermo_lines(second) if not s.startswith("Step")]
    # steps 100 .. 200 of the continuous run equal the restarted run
    assert tail_full[5:] == tail_second


def test_bar_pulled_apart_two_fragments_then_contact(tmp_path):
    """A 10 x 3 bar whose beams across its middle are weak (type 2): pulled apart at
    both ends it breaks there only; compute fragment/atom finds exactly 2 fragments
    (the halves).  The halves are then pushed back into overlap: every overlapping
    pair across the crack (formerly bonded) repels with the contact law
    kc (R - l) / R^2 of pair_style icedem/contact, no bonded pair appears as a contact,
    and set free the halves fly apart with zero total momentum."""
    from lattice_gen import tri_lattice
    x, radius, bonds, _ = tri_lattice(10, 3, seed=3)
    xmid = 0.5 * (x[:, 0].min() + x[:, 0].max())
    left = x[:, 0] < xmid
    btypes = [2 if left[i - 1] != left[j - 1] else 1 for i, j in bonds]
    ncross = btypes.count(2)
    write_data(tmp_path / "data.bar", x, radius, bonds=bonds, bond_types=btypes, nbondtypes=2,
               box=(-4, 16, -4, 6))
    KC = 300.0
    L = lammps()
    L.command(f"shell cd {tmp_path}")
    L.commands_string(deck_header(cutoff=3.0, boundary="f f p") + f"""read_data data.bar
set group all density/disc 1.0
pair_style icedem/contact
pair_coeff * * {KC} 0.0
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.5 0.05 1.0e9
bond_coeff 2 100.0 10.0 0.5 0.05 0.005
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
region lg block INF 0.8 INF INF INF INF
region rg block 8.7 INF INF INF INF INF
group lg region lg
group rg region rg
group grips union lg rg
group free subtract all grips
fix m1 lg move linear -0.1 0.0 0.0
fix m2 rg move linear 0.1 0.0 0.0
fix 1 free icedem/nve
compute beams all icedem/beams
compute frag all fragment/atom
timestep 0.005
run 600
run 0 post no
""")
    broken = L.numpy.extract_compute("beams", 0, 1)
    assert broken[0] == ncross and broken[2] == len(bonds) - ncross
    frag = L.numpy.extract_compute("frag", 1, 1).astype(int)
    ids = L.numpy.extract_atom("id")
    fr = dict(zip(ids, frag))
    n = len(x)
    assert len(set(frag)) == 2
    assert {fr[k + 1] for k in range(n) if left[k]} == {1}
    assert len({fr[k + 1] for k in range(n) if not left[k]}) == 1

    # push the halves back: the right half moves -x until the deepest cross pair
    # overlaps by 3 % of R (bisection on the shift)
    pos = L.numpy.extract_atom("x")[:, :2].copy()
    byid = {int(t): pos[k] for k, t in enumerate(ids)}
    pairs = [(i, j) for (i, j), t in zip(bonds, btypes) if t == 2]

    def min_gap(s):
        g = []
        for i, j in pairs:
            a, b = byid[i].copy(), byid[j].copy()
            (a if not left[i - 1] else b)[0] -= s
            R = radius[i - 1] + radius[j - 1]
            g.append((np.hypot(*(b - a)) - R) / R)
        return min(g)
    lo, hi = 0.0, 2.0
    assert min_gap(lo) > 0 > min_gap(hi)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if min_gap(mid) > -0.03 else (lo, mid)
    L.commands_string(f"""unfix m1
unfix m2
unfix 1
velocity all set 0.0 0.0 0.0
group rhalf variable vr
""".replace("group rhalf variable vr", "variable vr atom c_frag!=1\ngroup rhalf variable vr") +
        f"""displace_atoms rhalf move {-lo!r} 0.0 0.0
compute pl all pair/local dist force
compute pa all property/local patom1 patom2
run 0 post no
""")
    pl = L.numpy.extract_compute("pl", 2, 2)
    pa = L.numpy.extract_compute("pa", 2, 2).astype(int)
    xs = {int(t): L.numpy.extract_atom("x")[k, :2].copy() for k, t in enumerate(ids)}
    expect = {}
    for i, j in pairs:
        R = radius[i - 1] + radius[j - 1]
        l = np.hypot(*(xs[j] - xs[i]))
        if l < R:
            expect[(i, j)] = KC * (R - l) / R**2       # kc |eps| / R, eps = (l - R) / R
    assert len(expect) >= 1
    # pair/local lists every neighbour pair; bonded ones (special lj 0) have force 0
    got = {tuple(sorted(p)): f for p, f in zip(map(tuple, pa), pl[:, 1]) if f != 0.0}
    assert set(got) == set(expect)           # only the broken pairs, no bonded one
    for p, f in expect.items():
        np.testing.assert_allclose(got[p], f, rtol=1e-9)
    deepest = min(expect, key=lambda p: np.hypot(*(xs[p[1]] - xs[p[0]])) /
                  (radius[p[0] - 1] + radius[p[1] - 1]))
    R = radius[deepest[0] - 1] + radius[deepest[1] - 1]
    np.testing.assert_allclose(got[deepest], KC * 0.03 / R, rtol=1e-6)

    # set free: the contact pushes the halves apart, momentum stays zero
    L.commands_string("""fix 1 all icedem/nve
variable vl equal vcm(rhalf,x)
variable va equal vcm(all,x)
run 200 post no
""")
    assert L.extract_variable("vl", None, 0) > 1e-3
    assert abs(L.extract_variable("va", None, 0)) < 1e-12
    L.close()


def test_warning_for_beams_between_overlapping_discs(tmp_path):
    """A beam made between discs that overlap by 25 % would release that
    overlap as contact energy when it breaks: warned once, at the first setup."""
    from icedem_testlib import deck_header, run_lmp, write_data
    write_data(tmp_path / "ov.data", [[0.0, 0.0], [1.5, 0.0], [5.0, 0.0], [7.0, 0.0]],
               [1.0, 1.0, 1.0, 1.0], bonds=[(1, 2), (3, 4)])
    deck = deck_header(boundary="f f p", cutoff=4.0) + """read_data ov.data
set group all density/disc 1.0
pair_style icedem/contact
pair_coeff * * 100.0 0.0
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.0 0.0 1.0
fix nve all icedem/nve
run 0
run 0
"""
    _, out = run_lmp(deck, tmp_path)
    warns = [l for l in out.splitlines() if "overlap by more than 10%" in l]
    assert len(warns) == 1 and "1 beams" in warns[0] and "largest 25%" in warns[0]
