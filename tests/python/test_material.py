# SPDX-License-Identifier: GPL-2.0-or-later
"""The material card (icedem.material, doc/material.md).

CI-sized proof on a small random periodic lattice (300 discs, C = 1.2):
the card's ks, kb give the requested Y and nu when LAMMPS measures them
(icedem.elastic.measure_moduli, damped relaxation, an independent code path
from the card's calibration on icedem.elastic.linear_stiffness): asserted
within 0.5 % in Y and 0.005 in nu (measured about 1e-4); Eq. 8 alone would
be several % off on this lattice.  The card's time step is stable (a damped
run with a random perturbation keeps its energy bounded and decaying, no
beam breaks) and its dt_crit is the value of compute icedem/dtcrit.
Then the card's arithmetic against independent calculations and one clear
error per bad input.
"""

import math

import numpy as np
import pytest

from icedem import elastic as E
from icedem import material as M
from icedem.cli import main as cli_main
from icedem.moduli import moduli_from_beams
from icedem_testlib import deck_header, run_lmp, thermo, write_data

Y0, NU0, RHO, SIG_T = 9.0e9, 0.3, 917.0, 1.0e6


@pytest.fixture(scope="module")
def lattice(tmp_path_factory):
    d = tmp_path_factory.mktemp("material")
    lat = E.make_periodic_lattice(300, 1.2, seed=3, steps=1500)
    path = d / "data.lat"
    E.write_lattice_data(path, lat, density=RHO)
    return lat, path


@pytest.fixture(scope="module")
def card(lattice):
    return M.make_card(lattice[1], Y=Y0, nu=NU0, rho=RHO, tensile_strength=SIG_T, T=263.15)


# --------------------------------------------------------------------------- CI-sized proof

def test_card_moduli_measured_by_lammps(lattice, card):
    lat, _ = lattice
    assert card.periodic == (True, True)
    assert card.stiffness_method.startswith("the lattice's non-affine")
    res = E.measure_moduli(lat, card.ks, card.kb, density=RHO, modes=("xx", "yy"))
    eY, enu = res["Y"] / Y0 - 1.0, res["nu"] - NU0
    print(f"card on 300 discs: measured Y error {eY:+.2e}, nu error {enu:+.2e}, "
          f"C11/C22 anisotropy {res['anisotropy']:.3f}")
    assert abs(eY) < 5e-3
    assert abs(enu) < 5e-3
    # Eq. 8 alone is off on this lattice: the calibration is what makes the card right
    res8 = E.measure_moduli(lat, card.ks_eq8, card.kb_eq8, density=RHO, modes=("xx", "yy"))
    print(f"Eq. 8 alone: Y error {res8['Y'] / Y0 - 1:+.3f}, nu error {res8['nu'] - NU0:+.3f}")
    assert abs(res8["Y"] / Y0 - 1.0) > 0.03


def _stability_deck(dt=None, nsteps=4000):
    override = f"timestep {dt!r}\n" if dt is not None else ""
    return deck_header() + f"""read_data data.lat
include material.in
{override}compute dtc all icedem/dtcrit
compute nb all icedem/beams
variable etot equal ke+ebond
thermo_style custom step ke ebond v_etot c_dtc c_dtc[3] c_nb[1]
thermo_modify format float %.15g
run 0
displace_atoms all random 2e-6 2e-6 0 4711 units box
fix 1 all icedem/nve
thermo 100
run {nsteps}
"""


def test_card_timestep_stable(lattice, card, tmp_path):
    card.write_include(tmp_path / "material.in")
    (tmp_path / "data.lat").write_text(lattice[1].read_text())
    rc, out = run_lmp(_stability_deck(), tmp_path)
    blocks = thermo(out)
    names, t0 = blocks[0]
    assert t0[0, names.index("c_dtc")] == pytest.approx(card.dt_crit, rel=1e-9)
    assert t0[0, names.index("c_dtc[3]")] == pytest.approx(card.safety, rel=1e-9)
    names, t = blocks[1]
    e = t[:, names.index("v_etot")]
    assert np.all(np.isfinite(e))
    assert e[0] > 0
    assert e.max() <= 1.05 * e[0]          # bounded (damped: it may only swap ke <-> ebond)
    assert e[-1] < 0.5 * e[0]              # and decays with damping 0.1 of critical
    assert t[-1, names.index("c_nb[1]")] == 0   # nothing broke


def test_timestep_above_critical_blows_up(lattice, card, tmp_path):
    """Counter-check: the same run at 2 dt_crit is unstable (the check can fail: measured, the
    energy grows 10^4-fold and beams break)."""
    card.write_include(tmp_path / "material.in")
    (tmp_path / "data.lat").write_text(lattice[1].read_text())
    rc, out = run_lmp(_stability_deck(dt=2.0 * card.dt_crit, nsteps=1000), tmp_path,
                      check=False)
    if rc == 0:
        names, t = thermo(out)[1]
        e = t[:, names.index("v_etot")]
        assert not np.all(np.isfinite(e)) or e.max() > 100 * e[0]
    else:
        assert "ERROR" in out


# --------------------------------------------------------------------------- arithmetic

def test_eq8_round_trip(lattice):
    lat, path = lattice
    c = M.make_card(path, Y=Y0, nu=NU0, rho=RHO, tensile_strength=SIG_T, A=1e-24,
                    stiffness="eq8")
    area = (lat.box[1] - lat.box[0]) * (lat.box[3] - lat.box[2])
    assert c.rho_b == pytest.approx(len(lat.pairs) / area, rel=1e-14)
    # ks = 2 Y/(rho_b (1 - nu)), kb = Y (1 - 3 nu)/(rho_b (1 - nu^2)) by hand
    assert c.ks == pytest.approx(2 * Y0 / (c.rho_b * 0.7), rel=1e-13)
    assert c.kb == pytest.approx(Y0 * 0.1 / (c.rho_b * 0.91), rel=1e-13)
    Y, nu, _, _ = moduli_from_beams(c.ks, c.kb, c.rho_b)
    assert Y == pytest.approx(Y0, rel=1e-13) and nu == pytest.approx(NU0, rel=1e-13)
    assert c.Y_linear is None and c.notes


def test_linear_calibration_hits_target(lattice, card):
    lat, _ = lattice
    C = E.linear_stiffness(lat.x, lat.pairs, lat.shift, lat.box, card.ks, card.kb)
    iso = E.isotropic_moduli(C)
    assert iso["Y"] == pytest.approx(Y0, rel=1e-3)
    assert iso["nu"] == pytest.approx(NU0, abs=1e-3 * 0.3)


def test_threshold_and_creep_formulas(lattice, card):
    lat, _ = lattice
    L = np.array([lat.box[1] - lat.box[0], lat.box[3] - lat.box[2]])
    d = lat.x[lat.pairs[:, 1]] - lat.x[lat.pairs[:, 0]]
    d -= np.round(d / L) * L                       # minimum image, independently of the card
    l0sq = np.mean(np.sum(d * d, axis=1))
    sig = SIG_T * card.ks / (Y0 * l0sq)           # fibre stress of an axial beam at eps = sig_t/Y
    assert card.break_mode == "stress"
    assert card.break_threshold == pytest.approx(sig, rel=1e-12)
    # the bond style's stress measure of that beam: ks eps / l0^2 with eps = sig_t / Y
    assert card.ks * (SIG_T / Y0) / l0sq == pytest.approx(card.break_threshold, rel=1e-12)
    assert card.E_creep == pytest.approx(0.5 * card.ks * (SIG_T / Y0) ** 2, rel=1e-12)
    # Glen: A = c_1 nu0 (ks/E_c) / (2 mu^3), mu = Y/(2 (1 + nu))
    mu = Y0 / 2.6
    A = 0.318 * card.nu0 * (card.ks / card.E_creep) / (2 * mu ** 3)
    assert A == pytest.approx(M.glen_A(263.15), rel=1e-12)
    assert card.m == 1.0 and card.create_rate == pytest.approx(card.nu0 * 2.0 / 0.3)
    assert card.check_every >= 1
    assert card.create_rate * card.check_every * card.dt <= 0.02 * (1 + 1e-12)


def test_damping_fractions(lattice, card):
    lat, _ = lattice
    m = math.pi * RHO * lat.radius ** 2
    i, j = lat.pairs[:, 0], lat.pairs[:, 1]
    L = np.array([lat.box[1] - lat.box[0], lat.box[3] - lat.box[2]])
    d = lat.x[j] - lat.x[i]
    d -= np.round(d / L) * L
    l0 = np.hypot(d[:, 0], d[:, 1])
    meff = m[i] * m[j] / (m[i] + m[j])
    assert card.s_mu == pytest.approx(0.1 * np.mean(2 * np.sqrt(meff * card.ks) / l0), rel=1e-12)
    R = lat.radius[i] + lat.radius[j]
    assert card.gamma_n == pytest.approx(0.1 * np.mean(2 * np.sqrt(meff * card.ks) / R),
                                         rel=1e-12)
    assert card.contact_ks == card.ks


def test_dimer_bending_frequency():
    """The b_mu formula uses the highest bending mode of two equal discs,
    omega^2 = kb (2/(m r^2) + 4/(m l0^2)) (= 3 kb/(m r^2) for l0 = 2 r): check it
    against the eigenvalues of the beam Hessian (doc/compute_icedem_dtcrit.md)."""
    for l0 in (2.0, 2.3):
        kb, m, r = 3.0, 2.0, 1.0
        I = 0.5 * m * r * r
        ga = np.array([0, 1 / l0, 1, 0, -1 / l0, 0])
        gb = np.array([0, 1 / l0, 0, 0, -1 / l0, 1])
        K = kb * (np.outer(ga, ga) + np.outer(gb, gb))
        Mi = np.diag(1 / np.sqrt([m, m, I, m, m, I]))
        w2 = np.linalg.eigvalsh(Mi @ K @ Mi).max()
        assert w2 == pytest.approx(kb * (2 / (m * r * r) + 4 / (m * l0 * l0)), rel=1e-12)


def test_glen_A_law():
    # by hand: A* exp(-Q/R (1/T - 1/T*)), A* = 3.5e-25, T* = 263 K, R = 8.314
    def hand(T, Q):
        return 3.5e-25 * math.exp(-Q / 8.314 * (1.0 / T - 1.0 / 263.0))
    assert M.glen_A(263.0) == 3.5e-25
    assert M.glen_A(273.15) == pytest.approx(hand(273.15, 115e3), rel=1e-14)
    assert M.glen_A(253.15) == pytest.approx(hand(253.15, 60e3), rel=1e-14)
    assert M.glen_A(233.15) == pytest.approx(hand(233.15, 60e3), rel=1e-14)
    # Cuffey & Paterson (2010) Table 3.4 (recommended values, 2 digits)
    for Tc, A in ((0, 2.4e-24), (-10, 3.5e-25), (-20, 1.2e-25), (-30, 3.7e-26),
                  (-40, 1.0e-26)):
        assert M.glen_A(273.15 + Tc) == pytest.approx(A, rel=0.05)


def test_acceleration_scales_viscous_rates_only(lattice):
    path = lattice[1]
    kw = dict(Y=Y0, nu=NU0, rho=RHO, tensile_strength=SIG_T, A=2.4e-24)
    c1 = M.make_card(path, acceleration=1.0, **kw).to_dict()
    c2 = M.make_card(path, acceleration=50.0, **kw).to_dict()
    for k in ("nu0", "create_rate", "A_effective"):
        assert c2[k] == pytest.approx(50.0 * c1[k], rel=1e-12)
    assert c2["acceleration"] == 50.0
    # the check interval follows the rate (RATE N dt <= 0.02); everything else is unchanged
    changed = {k for k in c1 if c1[k] != c2[k]}
    assert changed <= {"nu0", "create_rate", "A_effective", "acceleration", "check_every"}


def test_include_file(card, tmp_path):
    text = card.write_include(tmp_path / "m.in").read_text()
    assert "bond_style      icedem/beam break stress" in text
    assert f"timestep        {card.dt:.10g}" in text
    assert "fix             icedem_creep all icedem/creep" in text
    assert "multiplies the viscous rates nu0 and" in text
    assert "# fix" in card.include_text(creep=False)


# --------------------------------------------------------------------------- bad inputs

@pytest.mark.parametrize("kw, msg", [
    (dict(nu=0.34), r"-1 < nu <= 1/3"),
    (dict(nu=-1.0), r"-1 < nu <= 1/3"),
    (dict(tensile_strength=-1e6), r"tensile strength must be > 0"),
    (dict(A=0.0), r"Glen's A must be > 0"),
    (dict(A=-1e-24), r"Glen's A must be > 0"),
    (dict(A=None), r"give Glen's A or a temperature"),
    (dict(T=263.0), r"not both"),
    (dict(T=-10.0, A=None), r"give kelvin"),
    (dict(n=4.0), r"no creep calibration"),
    (dict(damping=1.5), r"fraction of critical"),
])
def test_bad_inputs(lattice, kw, msg):
    args = dict(Y=Y0, nu=NU0, rho=RHO, tensile_strength=SIG_T, A=1e-24)
    args.update(kw)
    with pytest.raises(M.MaterialError, match=msg):
        M.make_card(lattice[1], **args)


def test_unbonded_disc(tmp_path):
    x = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 0.87], [5.0, 5.0]])
    path = write_data(tmp_path / "d.lat", x, np.full(4, 0.5), bonds=[(1, 2), (2, 3), (1, 3)])
    with pytest.raises(M.MaterialError, match=r"1 unbonded disc\(s\).*atom IDs 4"):
        M.make_card(path, Y=Y0, nu=NU0, rho=RHO, tensile_strength=SIG_T, A=1e-24)


def test_cli(lattice, tmp_path, capsys):
    out = tmp_path / "material.in"
    rc = cli_main(["material", str(lattice[1]), "--Y", "9e9", "--nu", "0.3",
                   "--tensile-strength", "1e6", "--T-celsius", "-10", "-o", str(out),
                   "--json", str(tmp_path / "card.json")])
    assert rc == 0 and out.is_file() and (tmp_path / "card.json").is_file()
    rc = cli_main(["material", str(lattice[1]), "--Y", "9e9", "--nu", "0.4",
                   "--tensile-strength", "1e6", "--A", "1e-24"])
    err = capsys.readouterr().err
    assert rc == 2 and "1/3" in err and len(err.strip().splitlines()) == 1


def test_non_periodic_lattice_gets_eq8_and_runs(tmp_path):
    """A lattice with free edges (the glacier case): Eq. 8 with a note, the
    include file runs in LAMMPS (creep fix included)."""
    from lattice_gen import write_lattice
    write_lattice(tmp_path / "data.lat", 10, 8)
    c = M.make_card(tmp_path / "data.lat", Y=Y0, nu=0.25, rho=RHO, tensile_strength=SIG_T,
                    T=253.15, acceleration=1e6)
    assert c.periodic == (False, False) and c.stiffness_method.startswith("Eq. 8")
    assert c.notes
    c.write_include(tmp_path / "material.in")
    deck = deck_header(boundary="f f p") + """read_data data.lat
include material.in
fix 1 all icedem/nve
thermo 50
run 200
"""
    rc, out = run_lmp(deck, tmp_path)
    assert rc == 0
