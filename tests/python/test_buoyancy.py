r"""fix icedem/buoyancy: submerged-segment buoyancy, water drag, water level.

Independent reference (doc/model.md §4): a disc of radius r whose centre is at
height d above the water line has the submerged area
    A(d) = r^2 acos(d/r) - d sqrt(r^2 - d^2)   (|d| < r),  pi r^2 (d <= -r),
buoyancy rho_w g A upward, potential U = rho_w g \int_d^inf A(s) ds (computed
here by numerical quadrature, not from the closed form in the fix).
A floating disc of density rho settles where A/(pi r^2) = rho/rho_w; small
heave oscillations about that draft have omega^2 = rho_w g w / m with the
water-line chord w = 2 sqrt(r^2 - d^2) (no added mass in the model).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from icedem_testlib import deck_header, lammps, lammps_error, run_lmp, thermo, write_data

RHO, RHO_W, G = 917.0, 1025.0, 9.81


def area(r, d):
    if d >= r:
        return 0.0
    if d <= -r:
        return math.pi * r * r
    return r * r * math.acos(d / r) - d * math.sqrt(r * r - d * d)


def draft_height(r, rho=RHO, rho_w=RHO_W):
    """Centre height above water of a floating disc."""
    return brentq(lambda d: area(r, d) / (math.pi * r * r) - rho / rho_w, -r, r, xtol=1e-15)


def deck(data, extra, run, dt=1e-3, thermo_every=100, level=0.0, fix_args=""):
    return deck_header(boundary="p f p") + f"""
read_data {data}
set group all density/disc {RHO}
pair_style zero 1.0
pair_coeff * *
bond_style zero
bond_coeff *
fix nve all icedem/nve
fix g all gravity {G} vector 0 -1 0
fix b all icedem/buoyancy {level} {RHO_W} {G} {fix_args}
variable y1 equal y[1]
variable vy1 equal vy[1]
{extra}
timestep {dt}
thermo {thermo_every}
thermo_modify format float %.15g
run {run}
"""


def one_disc(tmp_path, y0, r=1.0, vy=0.0):
    return write_data(tmp_path / "d.data", [[0.0, y0]], [r], box=(-5, 5, -60, 20),
                      vel=[[0.0, vy, 0.0]])


def test_floating_disc_settles_at_analytic_draft(tmp_path):
    r = 0.8
    data = one_disc(tmp_path, 0.5, r=r)
    out = run_lmp(deck(data, "thermo_style custom step v_y1 v_vy1 f_b[2] f_b[3]", 40000,
                       fix_args="drag/linear 2000"), tmp_path)[1]
    cols, a = thermo(out)[-1]
    y = a[-1, cols.index("v_y1")]
    assert abs(a[-1, cols.index("v_vy1")]) < 1e-8
    d = draft_height(r)
    assert y == pytest.approx(d, abs=1e-9)
    # buoyancy force equals the weight, one disc submerged
    m = RHO * math.pi * r * r
    assert a[-1, cols.index("f_b[2]")] == pytest.approx(m * G, rel=1e-9)
    assert a[-1, cols.index("f_b[3]")] == 1.0


def test_heave_frequency_matches_analytic(tmp_path):
    r = 1.0
    d0 = draft_height(r)
    amp = 0.01 * r
    data = one_disc(tmp_path, d0 + amp, r=r)
    dt = 5e-4
    out = run_lmp(deck(data, "thermo_style custom step v_y1", 40000, dt=dt, thermo_every=4),
                  tmp_path)[1]
    cols, a = thermo(out)[-1]
    t = a[:, 0] * dt
    y = a[:, cols.index("v_y1")] - d0
    # upward zero crossings, linear interpolation
    k = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    tc = t[k] - y[k] * (t[k + 1] - t[k]) / (y[k + 1] - y[k])
    period = np.mean(np.diff(tc))
    w = 2 * math.sqrt(r * r - d0 * d0)
    omega = math.sqrt(RHO_W * G * w / (RHO * math.pi * r * r))
    assert len(tc) >= 4
    assert 2 * math.pi / period == pytest.approx(omega, rel=0.02)
    # and much better than the 2 % the issue asks (small amplitude, small dt)
    assert 2 * math.pi / period == pytest.approx(omega, rel=2e-3)


def test_energy_conserved_for_a_disc_dropped_into_water(tmp_path):
    """No drag: kinetic + gravity + buoyancy potential (fix scalar) is constant."""
    r = 0.5
    data = one_disc(tmp_path, 1.5, r=r)
    extra = ("variable ep equal mass[1]*%g*y[1]\n" % G +
             "variable ke equal 0.5*mass[1]*(vx[1]^2+vy[1]^2)\n"
             "thermo_style custom step v_ke v_ep f_b v_y1")
    out = run_lmp(deck(data, extra, 20000, dt=1e-4, thermo_every=200), tmp_path)[1]
    cols, a = thermo(out)[-1]
    etot = a[:, cols.index("v_ke")] + a[:, cols.index("v_ep")] + a[:, cols.index("f_b")]
    y = a[:, cols.index("v_y1")]
    assert y.min() < -0.2 * r   # it really went in the water (partly, then fully)
    m = RHO * math.pi * r * r
    scale = m * G * r
    # symplectic Euler: bounded O(dt) energy error, no drift
    assert np.ptp(etot) < 2e-3 * scale
    # the fix's potential equals rho_w g \int_d^inf A(s) ds (independent quadrature)
    for row in a[::20]:
        yy = row[cols.index("v_y1")]
        ref = RHO_W * G * quad(lambda s: area(r, s), yy, r, limit=200)[0] if yy < r else 0.0
        assert row[cols.index("f_b")] == pytest.approx(ref, rel=1e-7, abs=1e-9 * scale)


def test_linear_drag_terminal_velocity(tmp_path):
    """A fully submerged dense disc sinks at v = (m - rho_w A) g / (c A)."""
    r, c = 0.3, 20000.0
    rho = 2000.0
    data = one_disc(tmp_path, -5.0, r=r)
    # relaxation time m / (c A) = rho / c = 0.1 s; run 1.5 s = 15 of them
    d = deck(data, "thermo_style custom step v_vy1 v_y1", 15000, dt=1e-4,
             fix_args=f"drag/linear {c}").replace(f"density/disc {RHO}", f"density/disc {rho}")
    out = run_lmp(d, tmp_path)[1]
    cols, a = thermo(out)[-1]
    A = math.pi * r * r
    vt = -(rho * A - RHO_W * A) * G / (c * A)
    assert a[-1, cols.index("v_y1")] < -r   # still fully submerged
    assert a[-1, cols.index("v_vy1")] == pytest.approx(vt, rel=1e-6)  # exp(-15) ~ 3e-7


def test_quadratic_drag_terminal_velocity(tmp_path):
    """F = 1/2 rho_w CD (2 r) |v| v fully submerged: v = sqrt(2 (rho-rho_w) A g / (rho_w CD 2r))."""
    r, cd, rho = 0.3, 1.0, 2000.0
    data = one_disc(tmp_path, -8.0, r=r)
    # approach ~ tanh(t / tau), tau = vt / g' ~ 0.6 s: run 6 s
    d = deck(data, "thermo_style custom step v_vy1 v_y1", 30000, dt=2e-4,
             fix_args=f"drag/quadratic {cd}").replace(f"density/disc {RHO}", f"density/disc {rho}")
    cols, a = thermo(run_lmp(d, tmp_path)[1])[-1]
    A = math.pi * r * r
    vt = -math.sqrt(2 * (rho - RHO_W) * A * G / (RHO_W * cd * 2 * r))
    assert a[-1, cols.index("v_y1")] < -r
    assert a[-1, cols.index("v_vy1")] == pytest.approx(vt, rel=1e-5)


def test_spin_drag_decays_exponentially(tmp_path):
    """Submerged disc: I dw/dt = -c A r^2 w, I = m r^2/2  ->  w = w0 exp(-2 c A t / m)."""
    r, c, nstep, dt = 0.5, 5000.0, 2000, 1e-4
    data = write_data(tmp_path / "d.data", [[0.0, -3.0]], [r], box=(-5, 5, -20, 20),
                      vel=[[0.0, 0.0, 2.0]])
    d = deck(data, "", nstep, dt=dt, fix_args=f"drag/spin {c}")
    d = d.replace(f"density/disc {RHO}", f"density/disc {RHO_W}")
    L = lammps()
    L.command(f"shell cd {tmp_path}")
    L.commands_string(d)
    w = float(L.numpy.extract_atom("omega")[0][2])
    L.close()
    m = RHO_W * math.pi * r * r
    A = math.pi * r * r
    k = 2 * c * A / m
    # symplectic Euler: w_n = w0 (1 - k dt)^n exactly; the continuum decay within O(k dt)
    assert w == pytest.approx(2.0 * (1 - k * dt) ** nstep, rel=1e-12)
    assert w == pytest.approx(2.0 * math.exp(-k * nstep * dt), rel=1e-3)
    assert w < 2.0 * 0.5   # decayed substantially


def test_dry_disc_is_untouched(tmp_path):
    """Above the water line: no force, not counted (free fall is exact)."""
    data = one_disc(tmp_path, 10.0, r=0.5)
    out = run_lmp(deck(data, "thermo_style custom step v_vy1 f_b[2] f_b[3]", 100, dt=1e-3,
                       level=-5.0), tmp_path)[1]
    cols, a = thermo(out)[-1]
    assert a[-1, cols.index("f_b[3]")] == 0.0
    assert a[-1, cols.index("f_b[2]")] == 0.0
    assert a[-1, cols.index("v_vy1")] == pytest.approx(-G * 0.1, rel=1e-12)


def test_rising_water_level_lifts_a_floating_disc(tmp_path):
    """level = v_lev (equal-style, rising slowly): the disc follows at its draft."""
    r = 0.5
    d0 = draft_height(r)
    data = one_disc(tmp_path, d0, r=r)
    extra = "variable lev equal 0.05*time\nthermo_style custom step v_y1 v_lev"
    out = run_lmp(deck(data, extra, 20000, dt=1e-3, level="v_lev",
                       fix_args="drag/linear 3000"), tmp_path)[1]
    cols, a = thermo(out)[-1]
    lev = a[-1, cols.index("v_lev")]
    assert lev == pytest.approx(1.0)
    # steady rise at v = 0.05: rho_w g A(d) - c A(d) v = m g  ->  A(d) = m g / (rho_w g - c v)
    m, c, v = RHO * math.pi * r * r, 3000.0, 0.05
    target = m * G / (RHO_W * G - c * v)
    d_ss = brentq(lambda dd: area(r, dd) - target, -r, r, xtol=1e-15)
    assert d_ss < d0 - 0.01   # the drag lag is resolved by the test
    assert a[-1, cols.index("v_y1")] - lev == pytest.approx(d_ss, abs=1e-5)


def test_bonded_raft_settles_flat(tmp_path):
    """A row of 12 bonded discs released tilted floats level at the single-disc draft."""
    n, r = 12, 0.5
    x = np.array([[2 * r * k - n * r, 0.3 + 0.04 * k] for k in range(n)])
    bonds = [(k + 1, k + 2) for k in range(n - 1)]
    data = write_data(tmp_path / "raft.data", x, [r] * n, bonds=bonds, box=(-20, 20, -20, 20))
    d = deck(data, "thermo_style custom step ke", 60000, dt=2e-4, thermo_every=1000,
             fix_args="drag/linear 3000 drag/spin 3000")
    d = d.replace("bond_style zero\nbond_coeff *", "bond_style icedem/beam break no\n"
                  "bond_coeff 1 1e7 1e6 1e3 1e2 1.0")
    d = d.replace("run 60000", "run 60000\nwrite_dump all custom raft.dump id x y modify sort id")
    run_lmp(d, tmp_path)
    lines = (tmp_path / "raft.dump").read_text().splitlines()
    y = np.array([float(l.split()[2]) for l in lines[9:]])
    assert np.ptp(y) < 1e-3 * r
    # beams carry no vertical load in the flat state: each disc at its own draft
    assert y.mean() == pytest.approx(draft_height(r), abs=1e-4)


@pytest.mark.parametrize("args,msg", [
    ("0.0 1025", "Illegal fix icedem/buoyancy"),
    ("0.0 -1 9.81", "water density must be > 0"),
    ("0.0 1025 -9.81", "gravity magnitude must be >= 0"),
    ("0.0 1025 9.81 drag/linear -1", "drag/linear coefficient must be >= 0"),
    ("0.0 1025 9.81 drag/quadratic", "keyword drag/quadratic needs a value"),
    ("0.0 1025 9.81 foo 1", "unknown keyword foo"),
    ("v_nope 1025 9.81", "variable nope for the water level does not exist"),
])
def test_errors(tmp_path, args, msg):
    data = one_disc(tmp_path, 0.0)
    d = deck(data, "", 1).replace(f"fix b all icedem/buoyancy 0.0 {RHO_W} {G} ",
                                  f"fix b all icedem/buoyancy {args}")
    rc, out = run_lmp(d, tmp_path, check=False)
    err = lammps_error(out)
    assert rc != 0 and err is not None and msg in err, out[-1500:]


def test_error_in_3d(tmp_path):
    d = """units si
atom_style bpm/sphere
region b block -1 1 -1 1 -1 1
create_box 1 b
fix b all icedem/buoyancy 0 1025 9.81
"""
    rc, out = run_lmp(d, tmp_path, check=False)
    assert "requires a 2d simulation" in (lammps_error(out) or "")


def test_many_discs_match_the_per_disc_formulas(tmp_path):
    """700 discs in random order (the fix works in blocks of 256): dry, at the
    water line and under water, half of them outside the fix's group, random
    velocities and spins.  Forces, torques and the fix's sums after setup equal
    the per-disc formulas (doc/model.md §4) evaluated here with numpy, to
    rounding (the fix's block pass and its sums in disc order change nothing)."""
    rng = np.random.default_rng(7)
    n, level, c_lin, c_d, c_spin = 700, 0.3, 100.0, 1.0, 50.0
    r = rng.uniform(0.5, 1.0, n)
    x = np.column_stack([np.arange(n) * 2.5, level + rng.uniform(-2.0, 2.0, n)])
    vel = rng.normal(0.0, 2.0, (n, 3))
    types = rng.integers(1, 3, n)
    data = write_data(tmp_path / "m.data", x, r, box=(-5, 2.5 * n + 5, -10, 10), vel=vel,
                      types=types)
    out = run_lmp(deck_header(boundary="f f p") + f"""
read_data {data}
set group all density/disc {RHO}
pair_style zero 1.0
pair_coeff * *
bond_style zero
bond_coeff *
group wet type 2
fix b wet icedem/buoyancy {level} {RHO_W} {G} drag/linear {c_lin} drag/quadratic {c_d} drag/spin {c_spin}
dump d all custom 1 forces.dump id fx fy tqz
dump_modify d sort id format float %.17g
thermo_style custom step f_b f_b[1] f_b[2] f_b[3]
thermo_modify format float %.17g
run 0
""", tmp_path)[1]
    rows = np.loadtxt(tmp_path / "forces.dump", skiprows=9)
    f, tq = rows[:, 1:3], rows[:, 3]
    d = x[:, 1] - level
    inside = types == 2
    full = d <= -r
    part = (np.abs(d) < r) & inside
    assert full[inside].sum() > 100 and part.sum() > 100 and (d[inside] >= r[inside]).sum() > 50
    a = np.where(full, math.pi * r * r, 0.0)
    h2 = np.clip(r * r - d * d, 0.0, None)
    a = np.where(part, r * r * np.arccos(np.clip(d / r, -1, 1)) - d * np.sqrt(h2), a)
    a = np.where(inside & (d < r), a, 0.0)
    moment = np.where(part, 2.0 / 3.0 * h2 * np.sqrt(h2) - d * a, -d * a)
    speed = np.hypot(vel[:, 0], vel[:, 1])
    k = 0.5 * RHO_W * c_d * 2.0 * r * (a / (math.pi * r * r)) * speed
    fx = -c_lin * a * vel[:, 0] - k * vel[:, 0]
    fy = RHO_W * G * a - c_lin * a * vel[:, 1] - k * vel[:, 1]
    tz = -c_spin * a * r * r * vel[:, 2]
    assert np.all(f[~inside] == 0.0) and np.all(tq[~inside] == 0.0)
    np.testing.assert_allclose(f[:, 0], fx, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(f[:, 1], fy, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(tq, tz, rtol=1e-12, atol=1e-9)
    cols, t = thermo(out)[-1]
    wet = inside & (d < r)
    assert t[-1, cols.index("f_b[3]")] == wet.sum()
    assert t[-1, cols.index("f_b[1]")] == pytest.approx(fx.sum(), rel=1e-12)
    assert t[-1, cols.index("f_b[2]")] == pytest.approx(fy.sum(), rel=1e-12)
    assert t[-1, cols.index("f_b")] == pytest.approx(RHO_W * G * moment[wet].sum(), rel=1e-12)
