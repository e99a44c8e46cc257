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
    assert c2["acceleration_max"] == pytest.approx(c1["acceleration_max"], rel=1e-12)
    changed = {k for k in c1 if c1[k] != c2[k]}
    assert changed <= {"nu0", "create_rate", "A_effective", "acceleration", "check_every",
                       "acceleration_max"}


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


# --------------------------------------------------------------------------- measured corrections

def test_measured_strength_factor(lattice):
    # by hand: 1 / (S0 (N/N0)^-beta), S0 = 0.520, N0 = 256, beta = 0.078 (studies/material)
    for N in (64, 256, 1024, 10 ** 5):
        assert M.measured_strength_factor(N) == pytest.approx(
            1.0 / (0.520 * (N / 256.0) ** -0.078), rel=1e-14)
    assert M.measured_strength_factor(256) == pytest.approx(1 / 0.52, rel=1e-14)
    kw = dict(Y=Y0, nu=NU0, rho=RHO, tensile_strength=SIG_T, A=1e-24, stiffness="eq8")
    c1 = M.make_card(lattice[1], **kw)
    cm = M.make_card(lattice[1], strength_factor="measured", **kw)
    f = M.measured_strength_factor(300)
    assert cm.strength_factor == pytest.approx(f, rel=1e-14)
    assert cm.break_threshold == pytest.approx(f * c1.break_threshold, rel=1e-12)
    # the creep energy scale follows the threshold, so nu0 / E_c (the creep law for m = 1) stays
    assert cm.E_creep == pytest.approx(f * f * c1.E_creep, rel=1e-12)
    assert cm.nu0 / cm.E_creep == pytest.approx(c1.nu0 / c1.E_creep, rel=1e-12)
    assert "weakest-link" in cm.include_text()


def test_glen_factor_divides_the_viscous_rates(lattice):
    kw = dict(Y=Y0, nu=NU0, rho=RHO, tensile_strength=SIG_T, A=1e-24, stiffness="eq8")
    c1 = M.make_card(lattice[1], **kw).to_dict()
    c2 = M.make_card(lattice[1], glen_factor=1.384, **kw).to_dict()
    for k in ("nu0", "create_rate"):
        assert c2[k] == pytest.approx(c1[k] / 1.384, rel=1e-12)
    changed = {k for k in c1 if c1[k] != c2[k]}
    assert changed <= {"nu0", "create_rate", "glen_factor", "check_every", "acceleration_max"}


def test_rate_dt_limit_and_acceleration_max(lattice):
    kw = dict(Y=Y0, nu=NU0, rho=RHO, tensile_strength=SIG_T, T=263.15, stiffness="eq8")
    c = M.make_card(lattice[1], acceleration=1.0, **kw)
    # at acceleration_max the re-creation probability per step is exactly RATE dt = 0.02
    cm = M.make_card(lattice[1], acceleration=c.acceleration_max, **kw)
    assert cm.create_rate * cm.dt == pytest.approx(0.02, rel=1e-9)
    assert cm.check_every == 1 and not any("RATE N dt" in n for n in cm.notes)
    cx = M.make_card(lattice[1], acceleration=3.0 * c.acceleration_max, **kw)
    assert cx.check_every == 1 and any("RATE N dt = 0.06 > 0.02" in n for n in cx.notes)


def test_calibration_lattice(lattice, card, tmp_path):
    """A bar cut from the periodic lattice (free faces) takes ks, kb calibrated on the
    periodic lattice; everything else from the bar."""
    from icedem.scene import write_data as scene_write
    lat, path = lattice
    x, r, pairs, box = E.open_in_y(lat)
    assert len(pairs) < len(lat.pairs) and box[2] < lat.box[2]
    scene_write(tmp_path / "data.bar", x, r, pairs, box, density=RHO, extra_special=40,
                periodic=(True, False), max_overlap=0.02)
    kw = dict(Y=Y0, nu=NU0, rho=RHO, tensile_strength=SIG_T, T=263.15)
    b = M.make_card(tmp_path / "data.bar", calibration_lattice=path, **kw)
    assert b.periodic == (True, False) and b.n_beams == len(pairs)
    assert b.ks == card.ks and b.kb == card.kb
    assert "on the periodic sample" in b.stiffness_method
    assert M.make_card(tmp_path / "data.bar", **kw).stiffness_method.startswith("Eq. 8")
    with pytest.raises(M.MaterialError, match="not periodic in x and y"):
        M.make_card(path, calibration_lattice=tmp_path / "data.bar", **kw)


@pytest.mark.parametrize("kw, msg", [
    (dict(strength_factor="mean"), r"a number or 'measured'"),
    (dict(strength_factor=-1.0), r"strength factor must be > 0"),
    (dict(glen_factor=0.0), r"glen factor must be > 0"),
])
def test_bad_correction_inputs(lattice, kw, msg):
    with pytest.raises(M.MaterialError, match=msg):
        M.make_card(lattice[1], Y=Y0, nu=NU0, rho=RHO, tensile_strength=SIG_T, A=1e-24,
                    stiffness="eq8", **kw)


@pytest.mark.parametrize("args, words", [
    (["--nu", "0.34"], "1/3"),
    (["--tensile-strength", "-1e6"], "tensile strength must be > 0"),
    (["--A", "0"], "Glen's A must be > 0"),
    (["--A", "-1e-24"], "Glen's A must be > 0"),
    (["--unbonded"], "unbonded disc"),
])
def test_cli_bad_inputs_give_one_line(lattice, tmp_path, capsys, args, words):
    """The bad inputs issue 14 lists each give one clear line on the CLI and exit code 2."""
    path = str(lattice[1])
    if args == ["--unbonded"]:
        x = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 0.87], [5.0, 5.0]])
        path = str(write_data(tmp_path / "d.lat", x, np.full(4, 0.5),
                              bonds=[(1, 2), (2, 3), (1, 3)]))
        args = []
    base = {"--Y": "9e9", "--nu": "0.3", "--tensile-strength": "1e6", "--A": "1e-24"}
    for k, v in zip(args[::2], args[1::2]):
        base[k] = v
    argv = ["material", path, "-o", str(tmp_path / "m.in")]
    argv += [f"{k}={v}" for k, v in base.items()]      # "=": a negative value is not an option
    rc = cli_main(argv)
    err = capsys.readouterr().err
    assert rc == 2 and words in err and len(err.strip().splitlines()) == 1, err


def test_cli_measured_strength_factor(lattice, tmp_path, capsys):
    rc = cli_main(["material", str(lattice[1]), "--Y", "9e9", "--nu", "0.3", "--stiffness",
                   "eq8", "--tensile-strength", "1e6", "--A", "1e-24", "--strength-factor",
                   "measured", "--glen-factor", "1.384", "-o", str(tmp_path / "m.in"),
                   "--json", str(tmp_path / "c.json")])
    import json
    d = json.loads((tmp_path / "c.json").read_text())
    assert rc == 0 and d["strength_factor"] == pytest.approx(M.measured_strength_factor(300))
    assert d["glen_factor"] == 1.384
