"""pair_style icedem/contact: overlap force, damping, bonded-pair exclusion,
many-body sums, parallel runs, restart, mixing, errors and fix deposit.

The law (doc/model.md §4): for unbonded discs i, j with d = |x_j - x_i| < R =
r_i + r_j, eps = (d - R) / R, r_hat = (x_j - x_i) / d,
    f_i = (ks eps / R + gamma ldot) r_hat,   ldot = r_hat . (v_j - v_i),
    E = 1/2 ks eps^2.
The reference sums below are written from this formula, independently of
src/ICEDEM/icedem_kernel.h.
"""

import math
import re

import numpy as np
import pytest

from icedem_testlib import deck_header, lammps, lammps_error, run_lmp, thermo_lines, write_data

KS, GAMMA = 100.0, 5.0


# ---- helpers -----------------------------------------------------------------

def _open(tmp_path, deck):
    L = lammps()
    L.command(f"shell cd {tmp_path}")
    L.commands_string(deck)
    return L


def _by_id(L, name, ncol=2):
    """Per-atom array (nlocal rows, first ncol columns) ordered by atom ID."""
    n = L.extract_global("nlocal")
    ids = np.array(L.numpy.extract_atom("id")[:n])
    a = np.array(L.numpy.extract_atom(name)[:n])
    order = np.argsort(ids)
    return a[order][:, :ncol] if a.ndim == 2 else a[order]


def _reference(x, v, r, types, ks, gamma, box=None, bonded=()):
    """Forces (N, 2) and energy of all overlapping pairs; ks, gamma: (ntypes+1)^2
    tables indexed by type; box = (Lx, Ly) for minimum images, or None."""
    n = len(x)
    f = np.zeros((n, 2))
    e = 0.0
    skip = {tuple(sorted(b)) for b in bonded}
    for i in range(n):
        d = x[i + 1:] - x[i]
        if box is not None:
            d -= np.asarray(box) * np.round(d / np.asarray(box))
        dist = np.hypot(d[:, 0], d[:, 1])
        R = r[i] + r[i + 1:]
        for k in np.nonzero(dist < R)[0]:
            j = i + 1 + k
            if (i + 1, j + 1) in skip:
                continue
            rh = d[k] / dist[k]
            eps = (dist[k] - R[k]) / R[k]
            t = (types[i], types[j])
            fr = ks[t] * eps / R[k] + gamma[t] * rh.dot(v[j, :2] - v[i, :2])
            f[i] += fr * rh
            f[j] -= fr * rh
            e += 0.5 * ks[t] * eps ** 2
    return f, e


def _tables(pairs):
    """ks and gamma tables (3x3, types 1..2) from {(i, j): (ks, gamma)}."""
    ks, g = np.zeros((3, 3)), np.zeros((3, 3))
    for (i, j), (a, b) in pairs.items():
        ks[i, j] = ks[j, i] = a
        g[i, j] = g[j, i] = b
    return ks, g


# ---- two discs -----------------------------------------------------------------

@pytest.mark.parametrize("newton", ["on off", "off"])
def test_static_overlap_force_energy_pressure(tmp_path, newton):
    """Two discs (r = 0.5, 0.7) at distance 1.0 < R = 1.2 along 30 degrees:
    f = ks eps / R (repulsive), E = 1/2 ks eps^2, and the virial of a repulsion
    is positive: P = (W_xx + W_yy) / (2 A) with W = -(x_j - x_i) (x) f_i."""
    r1, r2, dist, ang = 0.5, 0.7, 1.0, math.radians(30.0)
    rh = np.array([math.cos(ang), math.sin(ang)])
    x = np.array([[0.0, 0.0], dist * rh])
    box = (-5.0, 5.0, -5.0, 5.0)
    write_data(tmp_path / "data.two", x, [r1, r2], box=box)
    deck = deck_header().replace("newton on off", f"newton {newton}") + f"""read_data data.two
set group all density/disc 1.0
pair_style icedem/contact
pair_coeff 1 1 {KS} {GAMMA}
fix 1 all icedem/nve
thermo_style custom step epair press pxx pyy pxy
compute pl all pair/local dist eng force fx fy
run 0
"""
    L = _open(tmp_path, deck)
    try:
        R = r1 + r2
        eps = (dist - R) / R
        fr = KS * eps / R                        # -16.67: pushes disc 1 away from disc 2
        f = _by_id(L, "f")
        np.testing.assert_allclose(f[0], fr * rh, rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(f[1], -fr * rh, rtol=1e-13, atol=1e-13)
        assert f[0].dot(rh) < 0.0                # repulsive
        assert L.get_thermo("epair") == pytest.approx(0.5 * KS * eps ** 2, rel=1e-13)
        area = 100.0
        W = -np.outer(x[1] - x[0], fr * rh)      # virial tensor (T = 0: no kinetic part)
        assert L.get_thermo("press") == pytest.approx((W[0, 0] + W[1, 1]) / (2 * area),
                                                      rel=1e-12)
        assert L.get_thermo("press") > 0.0
        assert L.get_thermo("pxx") == pytest.approx(W[0, 0] / area, rel=1e-12)
        assert L.get_thermo("pyy") == pytest.approx(W[1, 1] / area, rel=1e-12)
        assert L.get_thermo("pxy") == pytest.approx(W[0, 1] / area, rel=1e-12)
        # single(): compute pair/local, LAMMPS sign convention (force > 0 = repulsive)
        pl = np.atleast_2d(L.numpy.extract_compute("pl", 2, 2))
        assert pl.shape[0] == 1
        np.testing.assert_allclose(pl[0, :3], [dist, 0.5 * KS * eps ** 2, -fr], rtol=1e-12)
        fx_i = pl[0, 3:5]                        # force on the pair's first atom
        assert np.allclose(fx_i, fr * rh, rtol=1e-12) or np.allclose(fx_i, -fr * rh, rtol=1e-12)

        # just apart (d = R (1 + 1e-9)) and exactly touching: no force, no energy
        for pos in (R * (1 + 1e-9) * rh, np.array([R, 0.0])):
            L.command(f"set atom 2 x {float(pos[0])!r} y {float(pos[1])!r}")
            L.command("run 0")
            assert np.all(_by_id(L, "f") == 0.0)
            assert L.get_thermo("epair") == 0.0
            assert L.get_thermo("press") == 0.0
    finally:
        L.close()


@pytest.mark.parametrize("zeta", [0.05, 0.2, 0.5])
def test_head_on_restitution(tmp_path, zeta):
    """Head-on collision of unequal discs (r = 0.5, 0.8) along 30 degrees.  The
    overlap obeys m_eff ldd = -k (l - R) - gamma ld, k = ks / R^2, so the
    restitution coefficient is the linear spring-dashpot value
    e = exp(-pi zeta / sqrt(1 - zeta^2)), zeta = gamma / (2 sqrt(m_eff k)).
    Velocity Verlet with ~3000 steps per contact: the discrete contact start/end
    and the half-step velocities in the damping give errors ~1e-3 (< 1 %)."""
    r1, r2, rho, ks = 0.5, 0.8, 1.0, 1.0e4
    R = r1 + r2
    m1, m2 = math.pi * rho * r1 ** 2, math.pi * rho * r2 ** 2
    meff = m1 * m2 / (m1 + m2)
    k = ks / R ** 2
    gamma = zeta * 2.0 * math.sqrt(meff * k)
    wd = math.sqrt(k / meff) * math.sqrt(1.0 - zeta ** 2)
    tc = math.pi / wd                                     # contact duration
    e_exact = math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta ** 2))

    ang = math.radians(30.0)
    rh = np.array([math.cos(ang), math.sin(ang)])
    gap, u = 1.0e-3, 1.0                                  # initial gap, approach speed
    x = np.array([[0.0, 0.0], (R + gap) * rh])
    # centre-of-mass frame plus a drift (0.3, -0.2)
    v1 = u * m2 / (m1 + m2) * rh + [0.3, -0.2]
    v2 = -u * m1 / (m1 + m2) * rh + [0.3, -0.2]
    vel = np.array([[*v1, 0.0], [*v2, 0.0]])
    write_data(tmp_path / "data.two", x, [r1, r2], box=(-10.0, 10.0, -10.0, 10.0), vel=vel)
    dt = 1.0e-5
    nstep = int((gap / u + 1.2 * tc) / dt)
    deck = deck_header() + f"""read_data data.two
set group all density/disc {rho}
pair_style icedem/contact
pair_coeff 1 1 {ks} {gamma!r}
fix 1 all icedem/nve scheme verlet
timestep {dt}
neighbor 0.1 bin
thermo 0
run {nstep}
"""
    L = _open(tmp_path, deck)
    try:
        np.testing.assert_allclose(_by_id(L, "rmass"), [m1, m2], rtol=1e-14)
        xa, va = _by_id(L, "x"), _by_id(L, "v")
        assert np.linalg.norm(xa[1] - xa[0]) > R            # separated again
        assert np.all(_by_id(L, "f") == 0.0)
        dv = va[1] - va[0]
        e = dv.dot(rh) / u                                   # rebound speed / approach speed
        assert e == pytest.approx(e_exact, rel=0.01), (e, e_exact)
        # purely normal: no tangential relative velocity appears
        assert abs(dv.dot([-rh[1], rh[0]])) < 1e-12
        # momentum conserved
        p0 = m1 * v1 + m2 * v2
        np.testing.assert_allclose(m1 * va[0] + m2 * va[1], p0, rtol=0, atol=1e-12)
    finally:
        L.close()


def test_bonded_pair_gets_no_contact_force(tmp_path):
    """Discs 1-2 (r = 0.5) are joined by a beam and overlap (d = 0.8 < 1.0); disc
    3 overlaps disc 2 but is not bonded.  Forces on 1 and 2 from the beam must be
    those of the beam alone; disc 3 gets the contact force only."""
    x = np.array([[0.0, 0.0], [0.9, 0.0], [1.55, 0.3]])
    r = np.array([0.5, 0.5, 0.4])
    write_data(tmp_path / "data.three", x, r, bonds=[(1, 2)], box=(-5.0, 5.0, -5.0, 5.0))
    ksb = 1000.0

    def forces(pair):
        deck = deck_header(cutoff=3.0) + f"""read_data data.three
set group all density/disc 1.0
{pair}
bond_style icedem/beam
bond_coeff 1 {ksb} 10.0 0.0 0.0 1e9
fix 1 all icedem/nve
thermo_style custom step epair ebond
run 0
set atom 2 x 0.8
run 0
"""
        L = _open(tmp_path, deck)
        try:
            return _by_id(L, "f"), L.get_thermo("epair"), L.get_thermo("ebond")
        finally:
            L.close()

    f_c, ep_c, eb_c = forces(f"pair_style icedem/contact\npair_coeff 1 1 {KS} 0.0")
    f_z, ep_z, eb_z = forces("pair_style zero 3.0\npair_coeff * *")
    x[1, 0] = 0.8
    # contact between 2 and 3 only (the bonded pair excluded)
    fref, eref = _reference(x, np.zeros((3, 3)), r, [1, 1, 1], np.full((2, 2), KS),
                            np.zeros((2, 2)), bonded=[(1, 2)])
    assert np.any(fref[2] != 0.0) and np.all(fref[0] == 0.0)
    beam = 1000.0 * ((0.8 - 0.9) / 0.9) / 0.9               # ks eps / l0 on disc 1 along +x
    np.testing.assert_allclose(f_z[0], [beam, 0.0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(f_c, f_z + fref, rtol=1e-12, atol=1e-12)
    assert ep_z == 0.0 and ep_c == pytest.approx(eref, rel=1e-12)
    assert eb_c == pytest.approx(eb_z, rel=1e-14)
    # the contact law on the bonded pair would have added ks (0.8 - 1) / 1 = -20
    assert abs(f_c[0, 0] - beam) < 1e-9


# ---- many discs ----------------------------------------------------------------

COEFFS = {(1, 1): (100.0, 2.0), (2, 2): (300.0, 0.5), (1, 2): (170.0, 1.0)}


def _packing(path, n=50, seed=4, box=7.0):
    """n polydisperse discs (r in [0.3, 0.6]) at random in a periodic box, with
    random velocities: many overlaps, two atom types."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, box, (n, 2))
    r = rng.uniform(0.3, 0.6, n)
    types = rng.integers(1, 3, n)
    vel = np.column_stack([rng.normal(0, 0.5, (n, 2)), rng.normal(0, 1.0, n)])
    write_data(path, x, r, box=(0.0, box, 0.0, box), types=types, vel=vel)
    return x, r, types, vel, (box, box)


def _coeff_lines(pairs=COEFFS):
    return "\n".join(f"pair_coeff {i} {j} {a!r} {b!r}" for (i, j), (a, b) in pairs.items())


def _packing_deck(extra=""):
    return deck_header() + f"""read_data data.pack
set group all density/disc 1.0
pair_style icedem/contact
{_coeff_lines()}
fix 1 all icedem/nve
neighbor 0.2 bin
neigh_modify every 1 delay 0 check yes
{extra}"""


def test_packing_forces_match_numpy(tmp_path):
    x, r, types, vel, box = _packing(tmp_path / "data.pack")
    L = _open(tmp_path, _packing_deck("thermo_style custom step epair\nrun 0\n"))
    try:
        ks, g = _tables(COEFFS)
        fref, eref = _reference(x, vel, r, types, ks, g, box=box)
        f = _by_id(L, "f")
        scale = np.abs(fref).max()
        assert scale > 1.0
        np.testing.assert_allclose(f, fref, rtol=0, atol=1e-12 * scale)
        assert L.get_thermo("epair") == pytest.approx(eref, rel=1e-12)
        # enough overlaps to mean something, including periodic images
        d = x[:, None] - x[None]
        d -= 7.0 * np.round(d / 7.0)
        over = (np.hypot(d[..., 0], d[..., 1]) < r[:, None] + r[None]) & ~np.eye(50, dtype=bool)
        assert over.sum() // 2 >= 30, over.sum() // 2
    finally:
        L.close()


def test_packing_momentum_conserved(tmp_path):
    """Damped contacts during 2000 steps: the total momentum stays the same to
    rounding (each pair force acts on both discs with opposite signs)."""
    _packing(tmp_path / "data.pack")
    L = _open(tmp_path, _packing_deck("timestep 0.002\nthermo 0\nrun 0\n"))
    try:
        m = _by_id(L, "rmass")
        p0 = (m[:, None] * _by_id(L, "v")).sum(axis=0)
        ke0 = 0.5 * (m[:, None] * _by_id(L, "v") ** 2).sum()
        L.command("run 2000")
        v = _by_id(L, "v")
        p1 = (m[:, None] * v).sum(axis=0)
        ref = (m[:, None] * np.abs(v)).sum()
        np.testing.assert_allclose(p1, p0, rtol=0, atol=1e-12 * ref)
        # the discs did interact and dissipated energy (damping)
        ke1 = 0.5 * (m[:, None] * v ** 2).sum()
        assert ke1 < 0.9 * ke0
    finally:
        L.close()


def test_one_vs_two_ranks(tmp_path):
    """1000 damped steps of the packing on 1 and on 2 ranks (contacts across the
    rank boundary and periodic images): thermo at %.10g is identical."""
    _packing(tmp_path / "data.pack")
    deck = _packing_deck("""timestep 0.002
thermo_style custom step epair ke press pxy
thermo_modify format float %.10g
thermo 100
run 1000
""")
    (tmp_path / "np1").mkdir()
    (tmp_path / "np2").mkdir()
    for d in ("np1", "np2"):
        (tmp_path / d / "data.pack").write_bytes((tmp_path / "data.pack").read_bytes())
    _, out1 = run_lmp(deck, tmp_path / "np1", nprocs=1)
    _, out2 = run_lmp(deck, tmp_path / "np2", nprocs=2)
    assert "2 by 1 by 1" in out2 or "1 by 2 by 1" in out2
    t1, t2 = thermo_lines(out1), thermo_lines(out2)
    assert len(t1) == 12                                 # header + steps 0..1000
    assert t1 == t2
    # and the run is not trivial: contacts present throughout
    epair = [float(s.split()[1]) for s in t1[1:]]
    assert min(epair) > 0.0


# ---- mixing, restart, data files -----------------------------------------------

def test_mixing_two_types(tmp_path):
    """Only 1 1 and 2 2 given: 1-2 contacts use the harmonic mean of ks (springs
    in series) and the mean of gamma.  (The packing test above sets 1 2
    explicitly to values that differ from these, so both paths are checked.)"""
    x, r, types, vel, box = _packing(tmp_path / "data.pack")
    diag = {k: v for k, v in COEFFS.items() if k[0] == k[1]}
    (k1, g1), (k2, g2) = diag[(1, 1)], diag[(2, 2)]
    mixed = dict(diag)
    mixed[(1, 2)] = (2 * k1 * k2 / (k1 + k2), 0.5 * (g1 + g2))   # (150, 1.25)
    assert mixed[(1, 2)] != COEFFS[(1, 2)]
    deck = deck_header() + f"""read_data data.pack
set group all density/disc 1.0
pair_style icedem/contact
{_coeff_lines(diag)}
fix 1 all icedem/nve
thermo_style custom step epair
run 0
"""
    L = _open(tmp_path, deck)
    try:
        fref, eref = _reference(x, vel, r, types, *_tables(mixed), box=box)
        fexp, _ = _reference(x, vel, r, types, *_tables(COEFFS), box=box)
        f = _by_id(L, "f")
        scale = np.abs(fref).max()
        np.testing.assert_allclose(f, fref, rtol=0, atol=1e-12 * scale)
        assert np.abs(f - fexp).max() > 1e-3 * scale       # 1-2 pairs present and mixed
        assert L.get_thermo("epair") == pytest.approx(eref, rel=1e-12)
    finally:
        L.close()


def test_restart_and_write_data_keep_coefficients(tmp_path):
    """write_restart / read_restart (no pair_coeff given afterwards) and
    write_data ... pair ij / read_data give the same forces, run 0."""
    _packing(tmp_path / "data.pack")
    L = _open(tmp_path, _packing_deck("""timestep 0.002
thermo 0
run 50
write_restart restart.pack
write_data data.written pair ij
"""))
    try:
        f0 = _by_id(L, "f")
        assert np.abs(f0).max() > 1.0
    finally:
        L.close()
    text = (tmp_path / "data.written").read_text()
    assert "PairIJ Coeffs" in text
    for (i, j), (a, b) in COEFFS.items():
        line = re.search(rf"^{i} {j} (\S+) (\S+)\s*$", text.split("PairIJ Coeffs")[1], re.M)
        assert line and float(line.group(1)) == a and float(line.group(2)) == b

    L = _open(tmp_path, """read_restart restart.pack
comm_modify vel yes
fix 1 all icedem/nve
run 0
""")
    try:
        assert L.extract_global("ntimestep") == 50
        np.testing.assert_allclose(_by_id(L, "f"), f0, rtol=0, atol=1e-13 * np.abs(f0).max())
    finally:
        L.close()

    L = _open(tmp_path, deck_header() + """pair_style icedem/contact
read_data data.written
fix 1 all icedem/nve
run 0
""")
    try:
        np.testing.assert_allclose(_by_id(L, "f"), f0, rtol=0, atol=1e-12 * np.abs(f0).max())
    finally:
        L.close()


# ---- errors ----------------------------------------------------------------------

def _error_deck(datadir, header=None, style="pair_style icedem/contact",
                coeffs="pair_coeff 1 1 100.0 1.0\npair_coeff 2 2 100.0 1.0"):
    h = deck_header() if header is None else header
    return h + f"""read_data {datadir}/data.err
set group all density/disc 1.0
{style}
{coeffs}
fix 1 all icedem/nve
run 0
"""


ERRORS = {
    "coeff-3-values": (dict(coeffs="pair_coeff 1 1 100.0"),
                       r"pair_coeff for icedem/contact needs 4 values: I J ks gamma_n \(got 3\)"),
    "coeff-5-values": (dict(coeffs="pair_coeff * * 100.0 1.0 2.0"),
                       r"pair_coeff for icedem/contact needs 4 values.*\(got 5\)"),
    "ks-zero": (dict(coeffs="pair_coeff * * 0.0 1.0"), r"ks must be > 0 \(got 0\)"),
    "ks-negative": (dict(coeffs="pair_coeff * * -3.0 1.0"), r"ks must be > 0 \(got -3\)"),
    "gamma-negative": (dict(coeffs="pair_coeff * * 100.0 -0.5"),
                       r"damping gamma_n must be >= 0 \(got -0\.5\)"),
    "missing-2-2": (dict(coeffs="pair_coeff 1 1 100.0 1.0"), r"All pair coeffs are not set"),
    "no-pair-coeff": (dict(coeffs=""), r"All pair coeffs are not set"),
    "style-argument": (dict(style="pair_style icedem/contact 2.0"),
                       r"Unknown pair_style icedem/contact keyword: 2\.0"),
    "comm-vel-no": (dict(header=deck_header().replace("comm_modify vel yes", "comm_modify vel no")),
                    r"icedem/contact requires ghost velocities \(comm_modify vel yes\)"),
}


@pytest.fixture(scope="module")
def errdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("contact_err")
    write_data(d / "data.err", [[0, 0], [0.9, 0]], [0.5, 0.5], types=[1, 2],
               box=(-5.0, 5.0, -5.0, 5.0))
    return d


@pytest.mark.parametrize("name", list(ERRORS))
def test_error_message(tmp_path, errdir, name):
    kwargs, pattern = ERRORS[name]
    rc, out = run_lmp(_error_deck(errdir, **kwargs), tmp_path, check=False, timeout=60)
    assert rc == 1, out[-2000:]
    errs = re.findall(r"^ERROR.*$", out, re.M)
    assert len(errs) == 1, errs
    assert lammps_error(out) == errs[0]
    assert re.search(pattern, errs[0]), errs[0]


def test_error_no_radius(tmp_path):
    deck = """dimension 2
units si
atom_style atomic
region box block 0 10 0 10 -0.5 0.5
create_box 1 box
create_atoms 1 single 5 5 0
mass * 1.0
comm_modify vel yes
pair_style icedem/contact
pair_coeff 1 1 100.0 1.0
run 0
"""
    rc, out = run_lmp(deck, tmp_path, check=False, timeout=60)
    assert rc == 1
    assert re.search(r"icedem/contact requires atom attribute radius", lammps_error(out) or "")


# ---- cutoff from the atoms and from fix deposit ----------------------------------

def _log_cutoff(log):
    return float(re.search(r"master list distance cutoff = (\S+)", log).group(1))


def test_cutoff_from_atoms(tmp_path):
    """Cutoff of a type pair = largest radius of type i + largest of type j."""
    x, r, types, _, _ = _packing(tmp_path / "data.pack")
    rc, out = run_lmp(_packing_deck("run 0\n"), tmp_path)
    rmax = max(r[types == 1].max(), r[types == 2].max())
    assert _log_cutoff(out) == pytest.approx(2 * rmax + 0.2, rel=1e-5)


def test_fix_deposit_into_empty_box(tmp_path):
    """Discs added by fix deposit (radius 0.5, LAMMPS's default) into an empty
    box: the cutoff is taken from fix deposit (1.0, not 0), and after 20
    insertions with overlaps (near 0.7 < 1.0) the forces are those of all
    overlapping pairs.  Run as a subprocess with a timeout: an earlier version
    hung in init_style here (fix deposit's extract() resets its type argument)."""
    deck = deck_header(boundary="p p p") + """region box block 0 5 0 5 -0.5 0.5
create_box 1 box
pair_style icedem/contact
pair_coeff 1 1 100.0 0.5
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
fix d all deposit 20 1 1 2024 region box id max near 0.7 attempt 100
fix 1 all icedem/nve
timestep 1e-4
run 20
unfix d
dump 1 all custom 1 dump.dep id x y vx vy radius fx fy
dump_modify 1 format float %.17g sort id
run 0
"""
    _, out = run_lmp(deck, tmp_path, timeout=60)
    assert _log_cutoff(out) == pytest.approx(1.1)              # 0.5 + 0.5 + skin
    rows = (tmp_path / "dump.dep").read_text().splitlines()
    assert int(rows[3]) == 20
    a = np.array([[float(c) for c in line.split()] for line in rows[9:]])
    x, v, r, f = a[:, 1:3], a[:, 3:5], a[:, 5], a[:, 6:8]
    assert np.all(r == 0.5)
    fref, _ = _reference(x, v, r, np.ones(20, int), np.full((2, 2), 100.0),
                         np.full((2, 2), 0.5), box=(5.0, 5.0))
    d = x[:, None] - x[None]
    d -= 5.0 * np.round(d / 5.0)
    npairs = ((np.hypot(d[..., 0], d[..., 1]) < 1.0).sum() - 20) // 2
    assert npairs >= 5, npairs
    np.testing.assert_allclose(f, fref, rtol=0, atol=1e-12 * np.abs(fref).max())
    # the discs collided during the deposit run (they were inserted at rest)
    assert np.abs(v).max() > 1e-3


def test_fix_pour_cutoff(tmp_path):
    """fix pour (2d, diam one 0.8) into an empty box: cutoff 0.4 + 0.4, not 0."""
    deck = deck_header(boundary="p f p") + """region box block 0 10 0 10 -0.5 0.5
create_box 1 box
region ins block 1 9 5 9 -0.5 0.5
pair_style icedem/contact
pair_coeff 1 1 100.0 1.0
neighbor 0.1 bin
fix g all gravity 9.81 vector 0 -1 0
fix p all pour 10 1 4321 region ins diam one 0.8
fix 1 all icedem/nve
timestep 0.001
run 10
"""
    _, out = run_lmp(deck, tmp_path, timeout=60)
    assert _log_cutoff(out) == pytest.approx(0.9)
    assert re.search(r"for 10 steps with 10 atoms", out)
