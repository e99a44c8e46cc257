"""Physics of bond_style icedem/beam and fix icedem/nve against closed forms and against
the independent numpy implementation in reference.py (doc/model.md §2 and §5).

All runs are in-process (icedem.runtime.lammps(), one rank), units si, rho = 1,
pair_style zero: only beams act.
"""

import numpy as np
import pytest
from lammps import LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR

import reference as ref
from icedem_testlib import deck_header, lammps, write_data

RHO = 1.0
BOX = (-60.0, 60.0, -60.0, 60.0)   # large periodic box: no atom gets near a boundary


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------

class Sim:
    """An in-process LAMMPS with discs, beams, fix icedem/nve (ID nve)."""

    def __init__(self, tmp_path, x, radius, bonds, ks, kb, smu=0.0, bmu=0.0, dt=1e-3,
                 scheme="euler", phi0=None, name="data.sim"):
        self.radius = np.asarray(radius, float)
        self.n = len(self.radius)
        write_data(tmp_path / name, x, radius, bonds=bonds, box=BOX, density=RHO)
        self.L = lammps()
        self.L.command(f"shell cd {tmp_path}")
        self.L.commands_string(deck_header(cutoff=6.0) + f"""read_data {name}
set group all density/disc {RHO!r}
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 {float(ks)!r} {float(kb)!r} {float(smu)!r} {float(bmu)!r} 1e30
neighbor 0.3 bin
timestep {float(dt)!r}
fix nve all icedem/nve scheme {scheme}
thermo_style custom step ebond
thermo 1000000
""")
        if phi0 is not None:
            self.set_phi(phi0)

    def cmd(self, text):
        self.L.commands_string(text)

    def order(self):
        ids = self.L.numpy.extract_atom("id")
        nlocal = self.L.extract_setting("nlocal")
        return np.argsort(ids[:nlocal])

    def atom(self, name, cols=None):
        a = self.L.numpy.extract_atom(name)
        nlocal = self.L.extract_setting("nlocal")
        a = np.array(a[:nlocal])[self.order()]
        return a if cols is None else a[:, cols]

    def phi_fix(self):
        p = self.L.numpy.extract_fix("nve", LMP_STYLE_ATOM, LMP_TYPE_VECTOR)
        nlocal = self.L.extract_setting("nlocal")
        return np.array(p[:nlocal])[self.order()]

    def phi_quat(self):
        q = self.atom("quat")
        return 2.0 * np.arctan2(q[:, 3], q[:, 0])

    def state(self):
        return ref.State(x=self.atom("x", [0, 1]), v=self.atom("v", [0, 1]),
                         phi=self.phi_fix(), omega=self.atom("omega")[:, 2])

    def set_phi(self, phi):
        """Disc rotations by atom ID (degrees on the command line, full precision)."""
        self.cmd("".join(f"set atom {k + 1} quat 0 0 1 {float(np.degrees(p))!r}\n"
                         for k, p in enumerate(phi)))

    def set_state(self, x=None, v=None, omega=None, phi=None):
        lines = []
        for k in range(self.n):
            if x is not None:
                lines.append(f"set atom {k + 1} x {float(x[k, 0])!r} y {float(x[k, 1])!r}")
            if v is not None:
                lines.append(f"set atom {k + 1} vx {float(v[k, 0])!r} vy {float(v[k, 1])!r}")
            if omega is not None:
                lines.append(f"set atom {k + 1} omega 0 0 {float(omega[k])!r}")
        self.cmd("\n".join(lines) + "\n")
        if phi is not None:
            self.set_phi(phi)

    def ebond(self):
        return self.L.get_thermo("ebond")

    def fix_vector(self, fid, nrows, ncols):
        out = np.empty((nrows, ncols))
        for r in range(nrows):
            for c in range(ncols):
                out[r, c] = self.L.numpy.extract_fix(fid, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, r, c)
        return out

    def close(self):
        self.L.close()


def random_cluster(seed, n):
    """n polydisperse discs (r in [0.25, 1]) grown by attaching each new disc near an
    existing one; beams between all pairs with d <= 1.3 (r1 + r2).  Centred at 0."""
    rng = np.random.default_rng(seed)
    r = rng.uniform(0.25, 1.0, n)
    x = np.zeros((n, 2))
    k = 1
    while k < n:
        p = rng.integers(k)
        ang = rng.uniform(0, 2 * np.pi)
        dist = (r[p] + r[k]) * rng.uniform(0.95, 1.15)
        cand = x[p] + dist * np.array([np.cos(ang), np.sin(ang)])
        dd = np.hypot(*(x[:k] - cand).T)
        if np.all(dd >= 0.9 * (r[:k] + r[k])):
            x[k] = cand
            k += 1
    x -= x.mean(axis=0)
    bonds = [(i + 1, j + 1) for i in range(n) for j in range(i + 1, n)
             if np.hypot(*(x[i] - x[j])) <= 1.3 * (r[i] + r[j])]
    return x, r, bonds


# stiffness of the cluster tests: ks, kb (energies), damping chosen well below critical
KS, KB = 100.0, 20.0
SMU, BMU = 0.5, 0.02


def perturbed_cluster(tmp_path, seed, n, scheme="euler", dt=1e-3, damping=True, amp=1.0):
    """A cluster whose beams are made stress-free in a randomly rotated configuration,
    then displaced, rotated and given velocities and spins (all set from Python).
    Returns (sim, reference beams, radius)."""
    rng = np.random.default_rng(seed + 1000)
    x, r, bonds = random_cluster(seed, n)
    phi_init = rng.uniform(-3.0, 3.0, n)  # reference rotations: beta_k != 0
    smu, bmu = (SMU, BMU) if damping else (0.0, 0.0)
    sim = Sim(tmp_path, x, r, bonds, KS, KB, smu, bmu, dt=dt, scheme=scheme, phi0=phi_init,
              name=f"data.cluster{seed}")
    sim.cmd("run 0")  # beams become stress-free here
    assert sim.ebond() < 1e-28 * KS  # stress-free up to round-off in theta (~1e-16)
    x_ref, phi_ref = sim.atom("x", [0, 1]), sim.phi_quat()
    beams = ref.make_beams(x_ref, phi_ref, np.array(bonds) - 1, KS, KB, smu, bmu)
    sim.set_state(x=x_ref + amp * rng.normal(0, 0.02, (n, 2)) * r[:, None],
                  v=amp * rng.normal(0, 0.1, (n, 2)),
                  omega=amp * rng.normal(0, 0.3, n),
                  phi=phi_ref + amp * rng.normal(0, 0.03, n))
    sim.cmd("run 0")
    return sim, beams, r


def rel_norm(a, b):
    a, b = np.asarray(a, float).ravel(), np.asarray(b, float).ravel()
    return np.linalg.norm(a - b) / max(np.linalg.norm(b), 1e-300)


# --------------------------------------------------------------------------------------
# 1. two discs: closed forms
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("eps", [0.05, 0.01, 1e-4, -1e-4, -0.02, -0.1])
def test_two_disc_axial_strain(tmp_path, eps):
    ks, kb = 250.0, 7.0
    ang = np.radians(30.0)   # beam not along an axis
    l0 = 1.3
    e = np.array([np.cos(ang), np.sin(ang)])
    x = np.array([[0.2, -0.1], [0.2, -0.1] + l0 * e])
    sim = Sim(tmp_path, x, [0.5, 0.7], [(1, 2)], ks, kb)
    sim.cmd("run 0")
    l0_lmp = np.hypot(*(sim.atom("x", [0, 1])[1] - sim.atom("x", [0, 1])[0]))
    x2 = x[0] + l0_lmp * (1 + eps) * e
    sim.set_state(x=np.array([x[0], x2]))
    sim.cmd("run 0")
    f = sim.atom("f", [0, 1])
    tq = sim.atom("torque")[:, 2]
    d = sim.atom("x", [0, 1])[1] - sim.atom("x", [0, 1])[0]
    eps_true = (np.hypot(*d) - l0_lmp) / l0_lmp
    fmag = ks * eps_true / l0_lmp
    # force on disc 1 points towards disc 2 when stretched (eps > 0)
    np.testing.assert_allclose(f[0], fmag * e, rtol=1e-9, atol=1e-12 * ks)
    np.testing.assert_allclose(f[1], -fmag * e, rtol=1e-9, atol=1e-12 * ks)
    assert abs(fmag - ks * eps / l0) <= 1e-9 * abs(ks * eps / l0)
    np.testing.assert_allclose(tq, 0.0, atol=1e-12 * kb)
    np.testing.assert_allclose(sim.ebond(), 0.5 * ks * eps_true ** 2, rtol=1e-10)
    sim.close()


@pytest.mark.parametrize("which", [0, 1])
@pytest.mark.parametrize("theta", [0.1, -0.03, 0.5])
def test_two_disc_end_rotation(tmp_path, which, theta):
    """Rotate one disc by theta: its torque -kb theta, the other's 0, a lateral force of
    magnitude kb theta / l with f1 = -(kb theta / l) s_hat, and E = kb theta^2 / 2."""
    ks, kb = 100.0, 13.0
    ang = np.radians(-50.0)
    l = 1.1
    r_hat = np.array([np.cos(ang), np.sin(ang)])
    s_hat = np.array([-r_hat[1], r_hat[0]])
    x = np.array([[1.0, 2.0], [1.0, 2.0] + l * r_hat])
    phi0 = np.array([0.4, -2.9])  # nonzero stress-free rotations
    sim = Sim(tmp_path, x, [0.55, 0.6], [(1, 2)], ks, kb, phi0=phi0)
    sim.cmd("run 0")
    phi_ref = sim.phi_quat()
    l_lmp = np.hypot(*(sim.atom("x", [0, 1])[1] - sim.atom("x", [0, 1])[0]))
    phi = phi_ref.copy()
    phi[which] += theta
    sim.set_phi(phi)
    sim.cmd("run 0")
    th = ref.wrap(sim.phi_quat()[which] - phi_ref[which])  # the rotation really applied
    assert abs(th - theta) < 1e-12
    tq = sim.atom("torque")[:, 2]
    f = sim.atom("f", [0, 1])
    assert abs(tq[which] - (-kb * th)) <= 1e-12 * kb
    assert abs(tq[1 - which]) <= 1e-12 * kb
    f1 = -(kb * th / l_lmp) * s_hat
    np.testing.assert_allclose(f[0], f1, rtol=0, atol=1e-12 * kb)
    np.testing.assert_allclose(f[1], -f1, rtol=0, atol=1e-12 * kb)
    assert abs(np.hypot(*f[0]) - abs(kb * th / l_lmp)) <= 1e-12 * kb
    np.testing.assert_allclose(sim.ebond(), 0.5 * kb * th ** 2, rtol=1e-12)
    # torque balance about disc 1: tau1 + tau2 + d x f2 = 0
    d = l_lmp * r_hat
    assert abs(tq.sum() + (d[0] * f[1, 1] - d[1] * f[1, 0])) <= 1e-12 * kb
    sim.close()


def test_rotation_by_full_turn_is_stress_free(tmp_path):
    """theta is wrapped: a disc rotated by 2 pi + 0.2 has theta = 0.2."""
    sim = Sim(tmp_path, [[0, 0], [1.0, 0]], [0.5, 0.5], [(1, 2)], 100.0, 10.0)
    sim.cmd("run 0")
    sim.cmd("set atom 2 quat 0 0 1 " + repr(float(np.degrees(2 * np.pi + 0.2))))
    sim.cmd("run 0")
    np.testing.assert_allclose(sim.atom("torque")[:, 2], [0.0, -10.0 * 0.2], atol=1e-10)
    np.testing.assert_allclose(sim.ebond(), 0.5 * 10.0 * 0.04, rtol=1e-9)
    sim.close()


# --------------------------------------------------------------------------------------
# 2. random clusters against reference.py
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("seed,n", [(1, 5), (2, 7), (3, 10), (4, 8)])
def test_cluster_forces_vs_reference(tmp_path, seed, n):
    sim, beams, r = perturbed_cluster(tmp_path, seed, n)
    assert len(beams.i) >= n - 1
    s = sim.state()
    # masses and the angle the fix carries
    np.testing.assert_allclose(sim.atom("rmass"), ref.disc_mass(r, RHO), rtol=1e-14)
    np.testing.assert_allclose(ref.wrap(s.phi - sim.phi_quat()), 0.0, atol=1e-14)
    f_ref, t_ref, e_ref = ref.beam_forces(beams, s.x, s.v, sim.phi_quat(), s.omega)
    f = sim.atom("f", [0, 1])
    tq = sim.atom("torque")[:, 2]
    assert e_ref > 0 and np.linalg.norm(f_ref) > 0 and np.linalg.norm(t_ref) > 0
    assert rel_norm(f, f_ref) < 1e-12, rel_norm(f, f_ref)
    assert rel_norm(tq, t_ref) < 1e-12, rel_norm(tq, t_ref)
    assert abs(sim.ebond() - e_ref) < 1e-12 * e_ref
    # damping really contributes (so the comparison covers it)
    f_nd, t_nd, _ = ref.beam_forces(beams, s.x, s.v, sim.phi_quat(), s.omega, damping=False)
    assert rel_norm(f_nd, f_ref) > 1e-4 and rel_norm(t_nd, t_ref) > 1e-4
    # the two wrappings of the reference agree
    _, _, alpha, th1, _ = ref.beam_state(beams, s.x, sim.phi_quat())
    np.testing.assert_allclose(
        th1, ref.wrap_angle(sim.phi_quat()[beams.i] - alpha - beams.beta1), atol=1e-14)
    sim.close()


# --------------------------------------------------------------------------------------
# 3. trajectories against the independent integration
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("scheme", ["euler", "verlet"])
@pytest.mark.parametrize("damping", [True, False])
def test_trajectory_vs_reference(tmp_path, scheme, damping):
    """1000 steps (about 5 periods of the slowest modes).  Both codes do the same
    arithmetic up to round-off (angles vs unit complex numbers), which the stable,
    near-linear dynamics amplifies only mildly: agreement to 1e-9 relative on x and phi.
    Velocities and spins pass through zero, so they are compared against their scale
    (max |v|, max |omega| over the discs) rather than component by component."""
    dt, nsteps = 1e-3, 1000
    sim, beams, r = perturbed_cluster(tmp_path, 7, 8, scheme=scheme, dt=dt, damping=damping)
    s0 = sim.state()
    # the fix's starting angles are those of the quaternions
    np.testing.assert_allclose(ref.wrap(s0.phi - sim.phi_quat()), 0.0, atol=1e-14)
    sim.cmd(f"run {nsteps}")
    s1 = sim.state()
    e1 = sim.ebond()
    want = ref.integrate(beams, s0, r, RHO, dt, nsteps, scheme=scheme, damping=damping)
    # the discs moved and rotated by much more than the tolerance
    assert np.max(np.abs(s1.x - s0.x)) > 1e-3 and np.max(np.abs(s1.phi - s0.phi)) > 1e-2
    scale_x = np.max(np.abs(s0.x))
    assert np.max(np.abs(s1.x - want.x)) < 1e-9 * scale_x
    assert np.max(np.abs(s1.phi - want.phi)) < 1e-9 * max(1.0, np.max(np.abs(want.phi)))
    assert np.max(np.abs(s1.v - want.v)) < 1e-9 * np.max(np.abs(want.v))
    assert np.max(np.abs(s1.omega - want.omega)) < 1e-9 * np.max(np.abs(want.omega))
    e_ref = ref.beam_energy(beams, want.x, want.phi)
    assert abs(e1 - e_ref) < 1e-8 * e_ref
    sim.close()


# --------------------------------------------------------------------------------------
# 4. conservation laws
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("scheme", ["euler", "verlet"])
@pytest.mark.parametrize("damping", [False, True])
def test_momentum_conservation(tmp_path, scheme, damping):
    """Beams exert equal and opposite forces and, with the lateral couple, no net torque
    about any point, so both schemes conserve P and L = sum(m x × v + I omega) exactly in
    exact arithmetic (the drift x += dt v is parallel to the v that follows it).  Round-off
    over 2000 steps stays below 1e-12 of the momentum scale sum |m v| (resp.
    sum |m x × v| + |I omega|)."""
    sim, beams, r = perturbed_cluster(tmp_path, 11, 9, scheme=scheme, damping=damping)
    # shift the cluster off the origin so that r x m v is not small
    s = sim.state()
    sim.set_state(x=s.x + np.array([3.0, -2.0]))
    sim.cmd("run 0")
    m, inertia = ref.disc_mass(r, RHO), ref.disc_inertia(r, RHO)

    def moments():
        st = sim.state()
        p = ref.linear_momentum(r, RHO, st.v)
        lz = ref.angular_momentum(r, RHO, st.x, st.v, st.omega)
        p_scale = np.sum(m * np.hypot(*st.v.T))
        l_scale = np.sum(m * np.abs(st.x[:, 0] * st.v[:, 1] - st.x[:, 1] * st.v[:, 0])) \
            + np.sum(inertia * np.abs(st.omega))
        return p, lz, p_scale, l_scale, ref.kinetic_energy(r, RHO, st.v, st.omega)

    p0, l0, ps, ls, k0 = moments()
    e_start = k0 + sim.ebond()
    assert np.hypot(*p0) > 0.05 * ps and abs(l0) > 0.05 * ls  # nontrivial momenta
    worst = 0.0
    for _ in range(8):
        sim.cmd("run 250")
        p, lz, _, _, k = moments()
        assert np.max(np.abs(p - p0)) < 1e-12 * ps, (p - p0) / ps
        assert abs(lz - l0) < 1e-12 * ls, (lz - l0) / ls
        worst = max(worst, np.max(np.abs(p - p0)) / ps, abs(lz - l0) / ls)
    print(scheme, "damping" if damping else "undamped", "worst momentum drift / scale", worst)
    e_end = k + sim.ebond()
    if damping:  # damping removed energy (so it was active) without touching momenta
        assert e_end < 0.7 * e_start
    else:
        assert abs(e_end - e_start) < 0.05 * e_start
    sim.close()


def energy_series(tmp_path, scheme, dt, t_end, seed=21):
    """E(t) = kinetic + rotational + beam energy, every step, undamped cluster."""
    sim, beams, r = perturbed_cluster(tmp_path, seed, 7, scheme=scheme, dt=dt, damping=False)
    sim.cmd("""compute ke all ke
compute om all property/atom omegaz
variable erot atom 0.25*mass*radius^2*c_om^2
compute erot all reduce sum v_erot
compute eb all pe bond
fix ev all vector 1 c_ke c_erot c_eb
""")
    nsteps = int(round(t_end / dt))
    sim.cmd(f"run {nsteps}")
    e = sim.fix_vector("ev", nsteps + 1, 3)  # rows: steps 0 .. nsteps
    s = sim.state()
    # cross-check the LAMMPS energies with the reference at the last step
    k_ref = ref.kinetic_energy(r, RHO, s.v, s.omega)
    assert abs(e[-1, 0] + e[-1, 1] - k_ref) < 1e-12 * k_ref
    assert abs(e[-1, 2] - ref.beam_energy(beams, s.x, s.phi)) < 1e-10 * e[-1, 2]
    sim.cmd("unfix ev")
    sim.close()
    return e.sum(axis=1)


@pytest.mark.parametrize("scheme,order_lo,order_hi", [("euler", 0.8, 1.25),
                                                      ("verlet", 1.7, 2.3)])
def test_energy_error_order(tmp_path, scheme, order_lo, order_hi):
    """Undamped: max |E(t) - E(0)| over a fixed time 1.5 s shrinks like dt (symplectic
    Euler: bounded O(dt) oscillation, E measured at (x_n, v_n)) or dt^2 (Verlet)."""
    t_end = 1.5
    dts = [2e-3, 1e-3, 5e-4]
    errs = []
    for k, dt in enumerate(dts):
        sub = tmp_path / f"dt{k}"
        sub.mkdir()
        e = energy_series(sub, scheme, dt, t_end)
        # E0 from the state at step 0 is the energy before the first step
        errs.append(np.max(np.abs(e - e[0])) / e[0])
    errs = np.array(errs)
    orders = np.log2(errs[:-1] / errs[1:])
    print(scheme, "relative max energy errors", errs, "orders", orders)
    assert np.all(errs < 0.05)  # bounded (no drift blow-up)
    assert np.all(orders > order_lo) and np.all(orders < order_hi), orders


# --------------------------------------------------------------------------------------
# 5. damped oscillators: frequency and decay against the closed form
# --------------------------------------------------------------------------------------

def fit_damped(t, y):
    """omega_d and decay rate gamma of y = A exp(-gamma t) cos(omega_d t + c).
    Zero crossings (linear interpolation) are spaced pi / omega_d exactly; the extrema
    between them (parabolic refinement) are spaced the same and shrink by exp(-gamma pi/omega_d)."""
    sgn = np.sign(y)
    idx = np.nonzero(sgn[:-1] * sgn[1:] < 0)[0]
    tz = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    assert len(tz) >= 6, len(tz)
    half_period = np.polyfit(np.arange(len(tz)), tz, 1)[0]
    tp, ap = [], []
    for a, b in zip(idx[:-1], idx[1:]):
        k = a + 1 + int(np.argmax(np.abs(y[a + 1:b + 1])))
        y0, y1, y2 = np.abs(y[k - 1:k + 2])
        den = y0 - 2 * y1 + y2
        off = 0.5 * (y0 - y2) / den
        tp.append(t[k] + off * (t[1] - t[0]))
        ap.append(y1 - 0.25 * (y0 - y2) * off)
    gamma = -np.polyfit(tp, np.log(ap), 1)[0]
    return np.pi / half_period, gamma


def discrete_rates(omega0, gamma, h):
    """Frequency and decay rate of the exact step map of q'' = -omega0^2 q - 2 gamma q'
    under symplectic Euler with the damping force taken at the kicked velocity:
    v' = v + h (-omega0^2 q - 2 gamma v), q' = q + h v'.  Velocity Verlet with the force
    evaluated at the half-step velocity (what LAMMPS does) generates the same q sequence
    (it is this map on the staggered velocities), so both schemes share it.  It differs
    from the continuum by O(gamma h) in the decay rate."""
    m = np.array([[1 - omega0 ** 2 * h ** 2, h * (1 - 2 * gamma * h)],
                  [-omega0 ** 2 * h, 1 - 2 * gamma * h]])
    lam = np.linalg.eigvals(m)[0]
    return abs(np.angle(lam)) / h, -np.log(abs(lam)) / h


@pytest.mark.parametrize("scheme", ["euler", "verlet"])
def test_damped_axial_oscillator(tmp_path, scheme):
    """Two discs along x: m_eff l'' = -k (l - l0) - c l' with k = ks / l0^2, c = s_mu;
    damping ratio 0.25 so that omega_d differs from omega_0 by 3 % (resolvable at 1 %)."""
    r1, r2, l0, ks = 0.5, 0.8, 1.0, 100.0
    m1, m2 = ref.disc_mass([r1, r2], RHO)
    m_eff = m1 * m2 / (m1 + m2)
    k = ks / l0 ** 2
    zeta = 0.25
    c = 2 * zeta * np.sqrt(k * m_eff)
    gamma = c / (2 * m_eff)
    omega0_sq = k / m_eff
    omega_d = np.sqrt(omega0_sq - gamma ** 2)
    period = 2 * np.pi / omega_d
    dt = period / 2000
    nsteps = 8000  # 4 periods: amplitude falls by exp(-gamma 4 T) ~ 2e-3
    sim = Sim(tmp_path, [[0.0, 0.0], [l0, 0.0]], [r1, r2], [(1, 2)], ks, 5.0, c, 0.1, dt=dt,
              scheme=scheme)
    sim.cmd("run 0")
    sim.cmd(f"set atom 2 x {float(l0 * 1.01)!r}\n"
            "variable len equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2)\n"
            "fix lv all vector 1 v_len\n"
            f"run {nsteps}")
    lv = np.array([sim.L.numpy.extract_fix("lv", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, r)
                   for r in range(nsteps + 1)])
    t = dt * np.arange(nsteps + 1)
    w, g = fit_damped(t, lv - l0)
    print(scheme, "omega_d", w, "want", omega_d, "gamma", g, "want", gamma)
    assert abs(w / omega_d - 1) < 0.01
    assert abs(g / gamma - 1) < 0.01
    # tighter: the exact discrete map (fit error measured ~1e-9)
    w_h, g_h = discrete_rates(np.sqrt(omega0_sq), gamma, dt)
    assert abs(w / w_h - 1) < 1e-6 and abs(g / g_h - 1) < 1e-6, (w / w_h - 1, g / g_h - 1)
    # purely axial: no rotation, no lateral motion
    assert np.max(np.abs(sim.atom("x", [1]))) < 1e-14
    assert np.max(np.abs(sim.phi_fix())) < 1e-14
    sim.close()


@pytest.mark.parametrize("scheme", ["euler", "verlet"])
def test_damped_bending_oscillator(tmp_path, scheme):
    """Two equal discs spun in opposite senses: theta1 = -theta2, so the lateral force and
    couple vanish and each disc is a damped rotor I theta'' = -kb theta - b_mu theta'."""
    r, l0, kb = 0.5, 1.2, 10.0
    inertia = ref.disc_inertia(r, RHO)
    zeta = 0.25
    bmu = 2 * zeta * np.sqrt(kb * inertia)
    gamma = bmu / (2 * inertia)
    omega0_sq = kb / inertia
    omega_d = np.sqrt(omega0_sq - gamma ** 2)
    period = 2 * np.pi / omega_d
    dt = period / 2000
    nsteps = 8000
    sim = Sim(tmp_path, [[-0.5 * l0, 0.0], [0.5 * l0, 0.0]], [r, r], [(1, 2)], 100.0, kb,
              0.3, bmu, dt=dt, scheme=scheme)
    sim.cmd("run 0")
    sim.cmd("set atom 1 omega 0 0 0.1\nset atom 2 omega 0 0 -0.1\n"
            "compute om all property/atom omegaz\n"
            "group one id 1\n"
            "compute w1 one reduce sum c_om\n"
            "fix wv all vector 1 c_w1\n"
            f"run {nsteps}")
    wv = np.array([sim.L.numpy.extract_fix("wv", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, r)
                   for r in range(nsteps + 1)])
    t = dt * np.arange(nsteps + 1)
    w, g = fit_damped(t, wv)
    print(scheme, "omega_d", w, "want", omega_d, "gamma", g, "want", gamma)
    assert abs(w / omega_d - 1) < 0.01
    assert abs(g / gamma - 1) < 0.01
    # tighter: the exact discrete map (fit error measured ~1e-9)
    w_h, g_h = discrete_rates(np.sqrt(omega0_sq), gamma, dt)
    assert abs(w / w_h - 1) < 1e-6 and abs(g / g_h - 1) < 1e-6, (w / w_h - 1, g / g_h - 1)
    x = sim.atom("x", [0, 1])
    np.testing.assert_allclose(x, [[-0.5 * l0, 0.0], [0.5 * l0, 0.0]], rtol=0, atol=1e-14)
    phi = sim.phi_fix()
    assert abs(phi[0] + phi[1]) < 1e-15  # the antisymmetric mode stays antisymmetric
    sim.close()
