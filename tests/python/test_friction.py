"""pair_style icedem/contact with tangential Coulomb friction (pair_coeff
keyword friction mu kt [gt]).

The model (written here from the documented law, independently of
src/ICEDEM/icedem_kernel.h): for discs a (lower ID) and b, d = x_b - x_a,
r = d/|d|, s = r rotated by +90 degrees, R = r_a + r_b,
    f_n (on a)   = (ks eps / R + gamma_n r.dv) r,       fn = -f_n . r,
    vt           = dv . s - (w_a r_a + w_b r_b),
    xi          += vt dt          (every step of a run, not in its setup),
    ft           = kt xi + gt vt, capped at mu max(fn, 0); when capped xi is
                   reset so that kt xi + gt vt = ft,
    force on a   = f_n + ft s,  on b its negative; torques r_a ft, r_b ft.
"""

import math
import re

import numpy as np
import pytest

from icedem_testlib import deck_header, lammps, lammps_error, run_lmp, thermo_lines, write_data


def _open(tmp_path, deck):
    L = lammps()
    L.command(f"shell cd {tmp_path}")
    L.commands_string(deck)
    return L


def _by_id(L, name, ncol=None):
    n = L.extract_global("nlocal")
    ids = np.array(L.numpy.extract_atom("id")[:n])
    a = np.array(L.numpy.extract_atom(name)[:n])
    a = a[np.argsort(ids)]
    return a[:, :ncol] if (ncol and a.ndim == 2) else a


class SpringSlider:
    """Independent model of one frictional contact between discs a < b."""

    def __init__(self, ks, gn, mu, kt, gt):
        self.ks, self.gn, self.mu, self.kt, self.gt = ks, gn, mu, kt, gt
        self.xi = 0.0

    def forces(self, xa, xb, va, vb, wa, wb, ra, rb, dt):
        """Force on a, torques on a and b; advances xi by vt dt (dt = 0: setup)."""
        d = xb - xa
        dist = np.hypot(*d)
        R = ra + rb
        if dist >= R:
            self.xi = 0.0
            return np.zeros(2), 0.0, 0.0
        r = d / dist
        s = np.array([-r[1], r[0]])
        dv = vb - va
        fnv = (self.ks * (dist - R) / R / R + self.gn * r.dot(dv)) * r
        fn = max(-fnv.dot(r), 0.0)
        vt = dv.dot(s) - (wa * ra + wb * rb)
        xi = self.xi + vt * dt
        ft = self.kt * xi + self.gt * vt
        if abs(ft) > self.mu * fn:
            ft = math.copysign(self.mu * fn, ft)
            xi = (ft - self.gt * vt) / self.kt
        if dt > 0.0:
            self.xi = xi
        return fnv + ft * s, ra * ft, rb * ft


# ---- forces and torques against the model, step by step --------------------------

KS, MU, KT = 1000.0, 0.3, 2000.0


@pytest.mark.parametrize("gt,gn", [(0.0, 0.0), (3.0, 2.0)])
def test_two_discs_stick_then_slip_against_model(tmp_path, gt, gn):
    """Two spinning discs pressed together with a tangential velocity: the
    spring loads for a few steps (stick), then the contact slides (slip) with
    |ft| = mu fn.  Every step (each a separate `run 1`, so the history also
    goes through post_run / setup each time) the forces and torques of both
    discs equal the model to 1e-12 relative: the same operations in a
    different order (rounding only)."""
    ra, rb = 0.5, 0.6
    ang = math.radians(25.0)
    rh = np.array([math.cos(ang), math.sin(ang)])
    x = np.array([[0.0, 0.0], 1.05 * rh])
    t = np.array([-rh[1], rh[0]])
    vel = np.array([[*(0.2 * t), 0.7], [*(-0.8 * t + 0.05 * rh), -0.4]])
    write_data(tmp_path / "data.two", x, [ra, rb], box=(-5.0, 5.0, -5.0, 5.0), vel=vel)
    dt = 1.0e-3
    deck = deck_header() + f"""read_data data.two
set group all density/disc 10.0
pair_style icedem/contact
pair_coeff 1 1 {KS} {gn} friction {MU} {KT} {gt}
fix 1 all icedem/nve
timestep {dt}
thermo 0
run 0
"""
    L = _open(tmp_path, deck)
    model = SpringSlider(KS, gn, MU, KT, gt)
    phases = []
    try:
        for step in range(60):
            if step > 0:
                L.command("run 1")
            xs, vs = _by_id(L, "x", 2), _by_id(L, "v", 2)
            w = _by_id(L, "omega")[:, 2]
            fa, ta, tb = model.forces(xs[0], xs[1], vs[0], vs[1], w[0], w[1], ra, rb,
                                      dt if step > 0 else 0.0)
            f, tq = _by_id(L, "f", 2), _by_id(L, "torque")[:, 2]
            scale = np.abs(fa).max()
            np.testing.assert_allclose(f[0], fa, rtol=0, atol=1e-12 * scale)
            np.testing.assert_allclose(f[1], -fa, rtol=0, atol=1e-12 * scale)
            np.testing.assert_allclose(tq, [ta, tb], rtol=0, atol=1e-12 * scale)
            d = xs[1] - xs[0]
            r = d / np.hypot(*d)
            ft = fa.dot([-r[1], r[0]])
            fn = -fa.dot(r)
            if np.hypot(*d) < ra + rb:
                phases.append("slip" if abs(ft) >= MU * fn * (1 - 1e-12) else "stick")
    finally:
        L.close()
    # both phases were exercised
    assert phases[:3] == ["stick"] * 3, phases
    assert phases.count("slip") >= 20, phases


# ---- stick / slip threshold ----------------------------------------------------------

def _pressed_disc(tmp_path, ft_over_mufn, nstep, every):
    """Disc 2 (r 0.5) pressed onto frozen disc 1 (r 0.5) by Fn = 10 along -y and
    pushed along +x by Ft; disc 2 translates only (fix nve: its spin stays 0,
    so it cannot roll).  It starts at the equilibrium overlap of Fn."""
    ks, Fn, mu, kt = 1.0e4, 10.0, 0.5, 1.0e5
    R = 1.0
    l = R * (1.0 - Fn * R / ks)                     # ks eps / R = Fn
    m = math.pi * 0.25
    gn = 2 * 0.7 * math.sqrt(m * ks / R ** 2)
    gt = 2 * 0.7 * math.sqrt(m * kt)
    Ft = ft_over_mufn * mu * Fn
    write_data(tmp_path / "data.p", [[0.0, 0.0], [0.0, l]], [0.5, 0.5],
               box=(-5.0, 5.0, -5.0, 5.0))
    deck = deck_header() + f"""read_data data.p
set group all density/disc 1.0
group top id 2
pair_style icedem/contact
pair_coeff 1 1 {ks} {gn!r} friction {mu} {kt} {gt!r}
compute P all pair icedem/contact
fix 1 top nve
fix 2 top addforce {Ft!r} {-Fn} 0.0
timestep 1.0e-4
thermo 0
run 0
"""
    L = _open(tmp_path, deck)
    out = []
    try:
        for _ in range(nstep // every):
            L.command(f"run {every}")
            out.append((L.extract_global("ntimestep") * 1e-4, *_by_id(L, "x", 2)[1],
                        *_by_id(L, "v", 2)[1], _by_id(L, "omega")[1, 2],
                        L.numpy.extract_compute("P", 0, 1)[0],
                        L.numpy.extract_compute("P", 0, 1)[1]))
    finally:
        L.close()
    return np.array(out), dict(Fn=Fn, Ft=Ft, mu=mu, kt=kt, m=m, l=l)


def test_sticks_below_threshold(tmp_path):
    """Ft = 0.6 mu Fn: the spring and damper (zeta 0.7; their force overshoots Ft
    by 20 % at most as the load starts, measured: still < mu fn) hold the
    disc; it settles at ux = Ft / kt.  The contact rotates by ux / l ~ 3e-5,
    which changes the tangential load by Fn ux / l / Ft ~ 1e-4 relative:
    tolerance 1e-3.  No slip work at all."""
    a, p = _pressed_disc(tmp_path, 0.6, 3000, 100)
    ux = a[:, 1]
    assert ux[-1] == pytest.approx(p["Ft"] / p["kt"], rel=1e-3)
    assert np.all(np.abs(a[-5:, 3]) < 1e-6)         # at rest
    # dissipation: only the damper while settling, then none
    assert a[-1, -2] == pytest.approx(a[-6, -2], rel=1e-9)
    assert a[-1, -1] == pytest.approx(0.5 * p["Ft"] ** 2 / p["kt"], rel=2e-3)
    assert np.all(a[:, 5] == 0.0)                   # spin held fixed


def test_slides_above_threshold(tmp_path):
    """Ft = 2 mu Fn: after a few steps of loading the spring the disc slides with
    a = (Ft - mu Fn) / m (the friction force is capped at mu fn).  Measured over
    t = 4..10 ms, where ux <= 3e-4: the contact turns by <= 3e-4 rad, changing
    the net tangential force by <= Fn 3e-4 / (Ft - mu Fn) = 6e-4 relative:
    tolerance 2e-3.  The work of the friction force is accounted."""
    a, p = _pressed_disc(tmp_path, 2.0, 100, 10)
    t, ux, vx = a[:, 0], a[:, 1], a[:, 3]
    acc = (p["Ft"] - p["mu"] * p["Fn"]) / p["m"]
    k1, k2 = np.searchsorted(t, 0.004 - 1e-9), len(t) - 1
    assert (vx[k2] - vx[k1]) / (t[k2] - t[k1]) == pytest.approx(acc, rel=2e-3)
    assert ux[-1] < 4e-4
    # work of the capped friction force while sliding = dissipated (slider +
    # damper, c_P[1]) + spring energy change (c_P[2])
    work = (a[k2, -2] + a[k2, -1]) - (a[k1, -2] + a[k1, -1])
    assert work == pytest.approx(p["mu"] * p["Fn"] * (ux[k2] - ux[k1]), rel=2e-3)
    # and far above what the stuck spring could hold
    assert ux[-1] > 5 * p["mu"] * p["Fn"] / p["kt"]


# ---- energy accounting -----------------------------------------------------------------

def _packing(path, n=40, seed=3, box=7.0, wscale=3.0):
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, box, (n, 2))
    r = rng.uniform(0.3, 0.6, n)
    types = rng.integers(1, 3, n)
    vel = np.column_stack([rng.normal(0, 0.5, (n, 2)), rng.normal(0, wscale, n)])
    write_data(path, x, r, box=(0.0, box, 0.0, box), types=types, vel=vel)
    return x, r


def test_energy_accounting(tmp_path):
    """No damping (gamma_n = gt = 0): kinetic + rotational (I = m r^2 / 2) +
    contact elastic (epair) + tangential spring (c_P[2]) + slip work (c_P[1])
    stays constant while friction dissipates a large part of the energy.
    The per-step dissipation is ft vt dt - d(1/2 kt xi^2) with ft of the end
    of the step, a first-order rule: the balance error is O(dt), measured
    0.082 at dt = 2e-3 and 0.019 at dt = 5e-4 (this deck starts with large
    overlaps); tolerance 3e-2 at dt = 5e-4.  The dissipated work is ~100 % of
    the initial energy, so ignoring it would fail by far."""
    _, r = _packing(tmp_path / "data.pack")
    deck = deck_header() + """read_data data.pack
set group all density/disc 1.0
pair_style icedem/contact
pair_coeff 1 1 100.0 0.0 friction 0.4 150.0
pair_coeff 2 2 300.0 0.0 friction 0.6 250.0
compute P all pair icedem/contact
fix 1 all icedem/nve scheme verlet
timestep 0.0005
neighbor 0.2 bin
thermo_style custom step epair c_P[1] c_P[2]
thermo 0
run 0
"""
    L = _open(tmp_path, deck)
    try:
        m = _by_id(L, "rmass")
        rad = _by_id(L, "radius")

        def energy():
            v, w = _by_id(L, "v", 2), _by_id(L, "omega")[:, 2]
            ek = 0.5 * (m[:, None] * v ** 2).sum() + 0.25 * (m * rad ** 2 * w ** 2).sum()
            L.command("run 0")
            pv = L.numpy.extract_compute("P", 0, 1)
            return ek, L.get_thermo("epair"), pv[0], pv[1]

        e = [energy()]
        for _ in range(20):
            L.command("run 400")
            e.append(energy())
        e = np.array(e)
        tot = e.sum(axis=1)
        dev = np.abs(tot - tot[0]).max() / tot[0]
        print("energy deviation", dev, "slip work fraction", e[-1, 2] / tot[0])
        assert dev < 3e-2
        assert e[-1, 2] > 0.1 * tot[0]
        assert np.all(np.diff(e[:, 2]) >= 0.0)
        assert e[:, 3].max() > 0.0
    # gamma_n = gt = 0: c_P[1] is slider work only
    finally:
        L.close()
