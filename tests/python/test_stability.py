"""Critical time step (compute icedem/dtcrit), blow-up detection (fix icedem/nve)
and stability at the extremes (issue 7).

The reference for every estimate is the exact highest angular frequency of the
linearised network, from the eigenvalues of the mass-scaled Hessian
M^-1/2 K M^-1/2 of E = 1/2 ks eps^2 + 1/2 kb (th_a^2 + th_b^2) built here in
numpy, independently of the C++ code.  The explicit scheme (symplectic Euler
or velocity Verlet) is stable for omega_max dt < 2, and with a damping rate
matrix that commutes with K, for omega^2 dt^2 + 2 gamma dt < 4.
"""

import re

import numpy as np
import pytest

from icedem_testlib import deck_header, lammps_error, run_lmp, thermo, write_data
from lattice_gen import tri_lattice

UNSTABLE = "the run is unstable: reduce the time step (compute icedem/dtcrit gives an estimate)"
TIMEOUT = 120  # s per lmp run: a hang fails the test instead of blocking the suite


# ---------------------------------------------------------------- reference ----

def hessian(x, radius, bonds, ks, kb, rho=1.0):
    """Full Hessian K (3N x 3N, dof x, y, phi per disc) at the stress-free
    reference (l0 = current distance) and the mass vector M."""
    x = np.asarray(x, float)
    radius = np.asarray(radius, float)
    n = len(x)
    K = np.zeros((3 * n, 3 * n))
    for (i, j) in bonds:
        a, b = i - 1, j - 1
        d = x[b] - x[a]
        l0 = np.hypot(*d)
        r = d / l0
        s = np.array([-r[1], r[0]])
        je = np.zeros(3 * n)  # d eps
        je[3 * a:3 * a + 2] = -r / l0
        je[3 * b:3 * b + 2] = r / l0
        ja = np.zeros(3 * n)  # d theta_a: phi_a - alpha, d alpha / d x_b = s / l
        ja[3 * a:3 * a + 2] = s / l0
        ja[3 * b:3 * b + 2] = -s / l0
        jb = ja.copy()
        ja[3 * a + 2] = 1.0
        jb[3 * b + 2] = 1.0
        K += ks * np.outer(je, je) + kb * (np.outer(ja, ja) + np.outer(jb, jb))
    m = np.pi * rho * radius ** 2
    M = np.repeat(m, 3)
    M[2::3] = 0.5 * m * radius ** 2
    return K, M


def omega_max(x, radius, bonds, ks, kb, rho=1.0):
    K, M = hessian(x, radius, bonds, ks, kb, rho)
    A = K / np.sqrt(np.outer(M, M))
    return np.sqrt(np.linalg.eigvalsh(A).max())


def damped_dtcrit(omega, gamma):
    """Critical step of x'' = -omega^2 x - gamma x' with the explicit scheme."""
    return 4.0 / (gamma + np.sqrt(gamma ** 2 + 4.0 * omega ** 2))


# ------------------------------------------------------------------- cases ----

def two_discs(r1=0.5, r2=0.5, gap=1.0):
    return np.array([[0.0, 0.0], [gap * (r1 + r2), 0.0]]), np.array([r1, r2]), [(1, 2)]


def triangle():
    h = np.sqrt(3.0) / 2.0
    return np.array([[0.0, 0.0], [1.0, 0.0], [0.5, h]]), np.full(3, 0.5), [(1, 2), (1, 3), (2, 3)]


def random_patch(seed=3):
    """Polydisperse jittered triangular patch (radii 0.33-0.55 of the spacing):
    unbonded pairs never overlap, so only beams act."""
    x, radius, bonds, _ = tri_lattice(4, 4, rnoise=0.1, xnoise=0.08, C=1.35, seed=seed)
    rng = np.random.default_rng(seed)
    radius = radius * rng.uniform(0.7, 1.0, len(radius))
    dist = np.hypot(*(x[:, None, :] - x[None, :, :]).transpose(2, 0, 1))
    bonds = [(i + 1, j + 1) for i in range(len(x)) for j in range(i + 1, len(x))
             if dist[i, j] <= 1.35]
    bonded = {(i - 1, j - 1) for i, j in bonds}
    for i in range(len(x)):
        for j in range(i + 1, len(x)):
            assert (i, j) in bonded or dist[i, j] > radius[i] + radius[j]
    return x, radius, bonds


CASES = {"two": two_discs, "triangle": triangle, "patch": random_patch,
         "ratio10": lambda: two_discs(1.0, 0.1)}


def perturbation(n, amp, seed=7):
    """Small random velocities and spins (excite every mode)."""
    rng = np.random.default_rng(seed)
    v = rng.normal(0.0, amp, (n, 3))
    v[:, :2] -= v[:, :2].mean(axis=0)  # no centre-of-mass drift
    return v


def deck(x, radius, bonds, ks, kb, smu=0.0, bmu=0.0, rho=1.0, scheme="euler", dt=None,
         dt_factor=None, nsteps=0, every=100, extra="", bond_style="icedem/beam"):
    """A deck that prints the estimate at step 0, then runs nsteps with timestep dt
    (or dt_factor x the estimate) and prints energy every `every` steps.
    Total energy: ke + pe + disc rotational energy (erotate/sphere uses the
    sphere inertia 2/5 m r^2; the disc has 1/2 m r^2: factor 5/4)."""
    ks, kb, smu, bmu, rho = float(ks), float(kb), float(smu), float(bmu), float(rho)
    dt = None if dt is None else float(dt)
    lmax = max(np.hypot(*(x[j - 1] - x[i - 1])) for i, j in bonds)
    cut = max(3.0 * lmax, 4.0 * radius.max())
    if dt is None:
        ts = f"timestep $({dt_factor!r}*c_dtc)"
    else:
        ts = f"timestep {dt!r}"
    return deck_header(cutoff=cut) + f"""read_data data.in
set group all density/disc {rho!r}
pair_style icedem/contact
pair_coeff * * {ks!r} 0.0
bond_style {bond_style}
bond_coeff 1 {ks!r} {kb!r} {smu!r} {bmu!r} 1e300
fix 1 all icedem/nve scheme {scheme}
compute dtc all icedem/dtcrit
compute erot all erotate/sphere
compute kin all ke
compute pot all pe
variable etot equal c_kin+c_pot+1.25*c_erot
compute phmax all reduce max f_1
thermo_style custom step c_dtc c_dtc[1] c_dtc[2] c_dtc[3] c_dtc[4] v_etot c_phmax
thermo_modify format float %.10g norm no
{extra}
{ts if dt is not None else ""}
run 0
{ts}
thermo_style custom step c_dtc[3] v_etot c_phmax
thermo_modify format float %.10g norm no
thermo {every}
run {nsteps}
"""


def run_case(tmp_path, x, radius, bonds, vel, **kw):
    tmp_path.mkdir(parents=True, exist_ok=True)
    write_data(tmp_path / "data.in", x, radius, bonds=bonds, vel=vel)
    rc, out = run_lmp(deck(x, radius, bonds, **kw), tmp_path, check=False, timeout=TIMEOUT)
    blocks = thermo(out)
    if not blocks:
        return rc, out, {}, None
    cols, est = blocks[0]
    estimate = dict(zip(cols, est[0]))
    energy = None
    if len(blocks) > 1:
        c, rows = blocks[1]
        energy = rows[:, c.index("v_etot")]
        estimate["phi2"] = rows[:, c.index("c_phmax")]
    return rc, out, estimate, energy


def assert_no_nan(out):
    """No nan/inf in the thermo output of the run (the estimate block of run 0
    may hold inf: no spring of a kind means no limit from it)."""
    m = re.search(r"^\s*Step\s+c_dtc\[3\]", out, re.M)
    for line in (out[m.start():] if m else "").splitlines():
        if re.match(r"^\s*\d+\s", line):
            assert not re.search(r"\b(nan|inf)\b", line, re.I), f"non-finite thermo: {line}"


def assert_bounded(energy, e0, factor=20.0):
    """Energy never far above its start and no growth between the first and the
    last quarter of the run (a symplectic scheme near its limit oscillates by up
    to 1 / (1 - (omega dt / 2)^2) ~ 5x at 0.9 dt_crit, but does not grow)."""
    assert np.all(np.isfinite(energy))
    assert energy.max() < factor * e0, (energy.max(), e0)
    q = max(1, len(energy) // 4)
    assert energy[-q:].max() < 2.0 * energy[:q].max() + 1e-300


# ------------------------------------------------- estimate against exact ----

@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("ratio", [0.0, 1e-3, 0.1, 10.0])
def test_estimate_safe_and_close(tmp_path, case, ratio):
    """Gershgorin estimate <= exact critical step (safe) and > 0.5 exact."""
    x, radius, bonds = CASES[case]()
    ks, kb = 100.0, 100.0 * ratio
    exact = 2.0 / omega_max(x, radius, bonds, ks, kb)
    rc, out, est, _ = run_case(tmp_path, x, radius, bonds, None, ks=ks, kb=kb, dt=1e-3)
    assert rc == 0, lammps_error(out)
    dtc = est["c_dtc"]
    assert dtc <= exact * (1 + 1e-12)
    assert dtc > 0.5 * exact, (dtc / exact)
    # axial-only and bending-only parts: each a bound of its own sub-problem
    ax = 2.0 / omega_max(x, radius, bonds, ks, 0.0)
    assert est["c_dtc[1]"] <= ax * (1 + 1e-12) and est["c_dtc[1]"] > 0.5 * ax
    if ratio > 0:
        be = 2.0 / omega_max(x, radius, bonds, 0.0, kb)
        assert est["c_dtc[2]"] <= be * (1 + 1e-12) and est["c_dtc[2]"] > 0.5 * be
    assert est["c_dtc[3]"] == pytest.approx(1e-3 / dtc, rel=1e-9)
    assert est["c_dtc[4]"] == pytest.approx(dtc, rel=1e-12)  # no damping here


def test_two_equal_discs_axial_is_exact(tmp_path):
    """Two equal discs, kb = 0: the bound is the exact axial frequency
    sqrt(2 ks / (l0^2 m))."""
    x, radius, bonds = two_discs()
    rc, out, est, _ = run_case(tmp_path, x, radius, bonds, None, ks=100.0, kb=0.0, dt=1e-3)
    m = np.pi * 0.25
    assert est["c_dtc"] == pytest.approx(2.0 / np.sqrt(2 * 100.0 / m), rel=1e-9)


# ----------------------------------------------- runs at 0.9 and 1.2 exact ----

@pytest.mark.parametrize("case,scheme", [("two", "euler"), ("two", "verlet"),
                                         ("triangle", "euler"), ("patch", "euler"),
                                         ("patch", "verlet")])
def test_exact_threshold(tmp_path, case, scheme):
    """0.9 x exact: bounded for 20000 steps; 1.2 x exact: the energy grows by
    orders of magnitude and the blow-up guard stops the run."""
    x, radius, bonds = CASES[case]()
    ks, kb = 100.0, 10.0
    exact = 2.0 / omega_max(x, radius, bonds, ks, kb)
    vel = perturbation(len(x), 1e-5)
    rc, out, _, e = run_case(tmp_path / "s", x, radius, bonds, vel, ks=ks, kb=kb, scheme=scheme,
                             dt=0.9 * exact, nsteps=20000, every=100)
    assert rc == 0, lammps_error(out)
    assert_no_nan(out)
    assert_bounded(e, e[0])

    rc, out, _, e = run_case(tmp_path / "u", x, radius, bonds, vel, ks=ks, kb=kb, scheme=scheme,
                             dt=1.2 * exact, nsteps=20000, every=5)
    assert rc != 0
    assert UNSTABLE in out
    assert_no_nan(out)
    assert e is not None and e.max() > 1e4 * e[0]


def test_blowup_guard_at_3x(tmp_path):
    x, radius, bonds = random_patch()
    rc, out, est, e = run_case(tmp_path, x, radius, bonds, perturbation(len(x), 1e-4),
                               ks=100.0, kb=10.0, dt_factor=3.0, nsteps=10000, every=10)
    assert rc != 0
    err = lammps_error(out) or ""
    assert "fix icedem/nve: atom" in out and UNSTABLE in out, out[-2000:]
    m = re.search(r"atom (\d+) moved ([0-9.eE+-]+) in one step \(radius ([0-9.eE+-]+)", out)
    assert m, out[-2000:]
    atom, step, rad = int(m.group(1)), float(m.group(2)), float(m.group(3))
    assert 1 <= atom <= len(x) and step > 0.5 * rad
    m = re.search(r"with time step ([0-9.eE+-]+):", out)
    assert m and float(m.group(1)) == pytest.approx(3.0 * est["c_dtc"], rel=1e-5)
    assert_no_nan(out)
    assert err.startswith("ERROR")


def test_guard_catches_nan(tmp_path):
    """A beam whose discs are put on top of each other between runs gets a
    non-finite direction (the bond style divides by l = 0): the guard stops the
    first step with a 'non-finite' message."""
    x, radius, bonds = two_discs()
    write_data(tmp_path / "data.in", x, radius, bonds=bonds)
    rc, out = run_lmp(deck_header(cutoff=3.0) + """read_data data.in
set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.0 0.0 1e300
fix 1 all icedem/nve
thermo_style custom step
run 0
set atom 2 x 0.0 y 0.0
timestep 0.01
run 10
""", tmp_path, check=False, timeout=TIMEOUT)
    assert rc != 0
    # whichever guard sees it first stops the run: the beam (non-finite end
    # rotations, at setup) or the integrator (non-finite step)
    beam = "between atoms 1 and 2 has non-finite" in out and "time step too large?" in out
    nve = ("atom 1 has a non-finite" in out or "atom 2 has a non-finite" in out) and UNSTABLE in out
    assert beam or nve, out[-2000:]
    assert "nan" not in "\n".join(l for l in out.splitlines() if l.strip()[:1].isdigit()).lower()


# ---------------------------------------------------------- extremes ----------

@pytest.mark.parametrize("ratio", [0.0, 1e-3, 10.0])
def test_kb_ks_extremes_run_stable(tmp_path, ratio):
    x, radius, bonds = random_patch()
    rc, out, est, e = run_case(tmp_path, x, radius, bonds, perturbation(len(x), 1e-5),
                               ks=100.0, kb=100.0 * ratio, dt_factor=0.9, nsteps=10000,
                               every=100)
    assert rc == 0, lammps_error(out)
    assert_no_nan(out)
    assert_bounded(e, e[0])


def test_size_ratio_10(tmp_path):
    """Discs of radius 1 and 0.1 (mass ratio 100, inertia ratio 1e4) in a chain."""
    x = np.array([[0.0, 0.0], [1.1, 0.0], [2.2, 0.0], [1.1, 1.1]])
    radius = np.array([1.0, 0.1, 1.0, 0.1])
    bonds = [(1, 2), (2, 3), (1, 4), (3, 4)]
    exact = 2.0 / omega_max(x, radius, bonds, 100.0, 10.0)
    rc, out, est, e = run_case(tmp_path, x, radius, bonds, perturbation(4, 1e-5), ks=100.0,
                               kb=10.0, dt_factor=0.9, nsteps=10000, every=100)
    assert rc == 0, lammps_error(out)
    assert 0.5 * exact < est["c_dtc"] <= exact
    assert_no_nan(out)
    assert_bounded(e, e[0])


@pytest.mark.parametrize("zeta", [0.0, 0.5, 2.0])
def test_axial_damping(tmp_path, zeta):
    """Two equal discs, kb = 0, s_mu = zeta x critical (2 sqrt(m_eff ks) / l0):
    the estimate is the exact damped limit 2 (sqrt(1 + zeta^2) - zeta) / omega;
    0.9 x it is stable, 1.2 x it blows up; with zeta = 2 the undamped estimate
    (vector [4]) is 2.1x too long and blows up too."""
    x, radius, bonds = two_discs()
    ks = 100.0
    m = np.pi * 0.25
    w = np.sqrt(2 * ks / m)
    smu = zeta * 2.0 * np.sqrt(0.5 * m * ks) / 1.0
    limit = 2.0 * (np.sqrt(1 + zeta ** 2) - zeta) / w
    assert damped_dtcrit(w, 2 * zeta * w) == pytest.approx(limit)
    vel = np.array([[-1e-5, 0, 0], [1e-5, 0, 0]])
    rc, out, est, e = run_case(tmp_path / "s", x, radius, bonds, vel, ks=ks, kb=0.0, smu=smu,
                               dt_factor=0.9, nsteps=5000, every=10)
    assert rc == 0, lammps_error(out)
    assert est["c_dtc"] == pytest.approx(limit, rel=1e-9)
    assert est["c_dtc[4]"] == pytest.approx(2.0 / w, rel=1e-9)
    assert_no_nan(out)
    assert_bounded(e, e[0])
    if zeta > 0:
        assert e[-1] < 1e-6 * e[0]  # damped away
    rc, out, _, e = run_case(tmp_path / "u", x, radius, bonds, vel, ks=ks, kb=0.0, smu=smu,
                             dt_factor=1.2, nsteps=5000, every=5)
    assert rc != 0 and UNSTABLE in out
    assert_no_nan(out)
    if zeta == 2.0:
        assert est["c_dtc[4]"] / est["c_dtc"] > 2.0


def test_twice_critical_damping_patch(tmp_path):
    """Patch with axial and bending damping both at twice the axial critical
    value of a mean beam: stable at 0.9 x the (damped) estimate."""
    x, radius, bonds = random_patch()
    m = np.pi * 0.5 ** 2
    smu = 2.0 * 2.0 * np.sqrt(0.5 * m * 100.0)
    bmu = smu * 0.25  # same rate for the rotation of a disc of radius 0.5
    rc, out, est, e = run_case(tmp_path, x, radius, bonds, perturbation(len(x), 1e-5), ks=100.0,
                               kb=10.0, smu=smu, bmu=bmu, dt_factor=0.9, nsteps=5000, every=50)
    assert rc == 0, lammps_error(out)
    assert est["c_dtc"] < 0.6 * est["c_dtc[4]"]  # damping shortens the step a lot
    assert_no_nan(out)
    assert_bounded(e, e[0])
    assert e[-1] < 0.1 * e[0]  # all but the (undamped) rigid-body motion


def test_stiff_si_ice(tmp_path):
    """Y = 9 GPa, nu = 0.3, r = 0.25 m, rho = 917 kg/m^3; ks, kb from the inverse
    of Eq. 8 with rho_b = 3 / (2 sqrt(3) r^2) (perfect triangular lattice)."""
    Y, nu, r, rho = 9e9, 0.3, 0.25, 917.0
    rho_b = 3.0 / (2.0 * np.sqrt(3.0) * r ** 2)
    ks = 2 * Y / (rho_b * (1 - nu))
    kb = Y * (1 - 3 * nu) / (rho_b * (1 - nu ** 2))
    x, radius, bonds, _ = tri_lattice(3, 3, a=2 * r, rnoise=0.0, xnoise=0.01, C=1.2, seed=5)
    exact = 2.0 / omega_max(x, radius, bonds, ks, kb, rho)
    assert 1e-5 < exact < 1e-3  # the paper's typical range 1e-5 - 1e-4 s
    rc, out, est, e = run_case(tmp_path, x, radius, bonds, perturbation(len(x), 1e-6), ks=ks,
                               kb=kb, rho=rho, dt_factor=0.9, nsteps=10000, every=100)
    assert rc == 0, lammps_error(out)
    assert 0.5 * exact < est["c_dtc"] <= exact
    assert_no_nan(out)
    assert_bounded(e, e[0])


def test_large_rotation_spin(tmp_path):
    """A bonded disc spun through many turns (break no, kb small): the end
    rotation wraps through +-pi; the run stays finite and the energy bounded."""
    x, radius, bonds = two_discs()
    ks, kb = 100.0, 0.1
    m = np.pi * 0.25
    I = 0.5 * m * 0.25
    w0 = 3.0 * np.sqrt(2 * kb * np.pi ** 2 / I)  # rotational KE 9x the barrier kb pi^2
    vel = np.array([[0, 0, 0], [0, 0, w0]])
    rc, out, est, e = run_case(tmp_path, x, radius, bonds, vel, ks=ks, kb=kb, dt_factor=0.2,
                               nsteps=20000, every=100, bond_style="icedem/beam break no")
    assert rc == 0, lammps_error(out)
    assert_no_nan(out)
    assert np.abs(est["phi2"]).max() > 4 * np.pi  # several turns
    e0 = 0.5 * I * w0 ** 2
    assert e.max() < 1.5 * e0 and e.min() > 0.5 * e0


def test_near_zero_length_beam(tmp_path):
    """Two discs 1e-6 apart joined by a beam: the estimate follows the huge
    lateral stiffness 2 kb / l0^2; 0.9 x it is stable; a 'normal' step stops
    with the blow-up message; zero length is a clear error."""
    x, radius, bonds = two_discs(gap=1e-6)
    ks, kb = 100.0, 10.0
    exact = 2.0 / omega_max(x, radius, bonds, ks, kb)
    vel = np.array([[0, 0, 0], [1e-9, 1e-9, 1e-6]])
    rc, out, est, e = run_case(tmp_path / "s", x, radius, bonds, vel, ks=ks, kb=kb,
                               dt_factor=0.9, nsteps=5000, every=50)
    assert rc == 0, lammps_error(out)
    assert 0.5 * exact < est["c_dtc"] <= exact
    assert est["c_dtc"] < 1e-6
    assert_no_nan(out)
    assert_bounded(e, e[0])

    rc, out, _, _ = run_case(tmp_path / "u", x, radius, bonds, vel, ks=ks, kb=kb, dt=1e-3,
                             nsteps=5000, every=50)
    assert rc != 0 and UNSTABLE in out
    assert_no_nan(out)

    x0, r0, b0 = two_discs(gap=0.0)
    rc, out, _, _ = run_case(tmp_path / "z", x0, r0, b0, None, ks=ks, kb=kb, dt=1e-3)
    assert rc != 0 and "zero length" in out


def test_estimate_same_on_two_ranks(tmp_path):
    """The bound is a global max over discs: 1 and 2 MPI ranks agree exactly."""
    x, radius, bonds = random_patch()
    vals = []
    for n in (1, 2):
        d = tmp_path / f"np{n}"
        d.mkdir()
        write_data(d / "data.in", x, radius, bonds=bonds)
        rc, out = run_lmp(deck(x, radius, bonds, ks=100.0, kb=10.0, smu=1.0, bmu=0.1, dt=1e-3),
                          d, nprocs=n, check=False, timeout=TIMEOUT)
        assert rc == 0, lammps_error(out)
        cols, rows = thermo(out)[0]
        vals.append(rows[0][1:6])
    np.testing.assert_array_equal(vals[0], vals[1])
