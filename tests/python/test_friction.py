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
from pathlib import Path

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


# ---- a frictional granular pile from a data file: ranks and restart ----------------

def _pile(path, n=90, seed=11):
    """n polydisperse discs (r 0.3..0.5) in a loose grid above a floor at y = 0,
    with random velocities and spins, three of them bonded clusters (a triangle,
    a pair, a row of three)."""
    rng = np.random.default_rng(seed)
    ncol = 10
    x = np.array([[-4.5 + 1.0 * (k % ncol) + 0.05 * rng.random(), 0.6 + 1.0 * (k // ncol)]
                  for k in range(n)])
    r = rng.uniform(0.3, 0.5, n)
    # bonded clusters: discs touching (distance = sum of radii)
    def put(i, j, ang):
        d = r[i - 1] + r[j - 1]
        x[j - 1] = x[i - 1] + d * np.array([math.cos(ang), math.sin(ang)])
    put(1, 2, 0.0)
    put(21, 22, 0.0)
    put(21, 31, math.pi / 3)
    put(41, 42, 0.0)
    put(42, 43, 0.0)
    bonds = [(1, 2), (21, 22), (21, 31), (22, 31), (41, 42), (42, 43)]
    vel = np.c_[rng.normal(0, 0.5, (n, 2)), rng.normal(0, 1.0, n)]
    types = 1 + (np.arange(n) % 2)
    write_data(path, x, r, bonds=bonds, box=(-6.0, 6.0, -0.5, 12.0), vel=vel, types=types)


PILE_STYLES = """pair_style icedem/contact max/contacts 12
pair_coeff 1 1 2000.0 4.0 friction 0.4 1500.0 2.0
pair_coeff 2 2 3000.0 6.0 friction 0.6 2500.0 3.0
bond_style icedem/beam
bond_coeff 1 5000.0 500.0 5.0 0.5 1e30
"""

PILE_FIXES = """fix g all gravity 9.81 vector 0 -1 0
fix floor all icedem/wall ks 2000.0 gamma 10.0 friction 0.5 1500.0 3.0 yplane 0.0 NULL
fix sides all icedem/wall ks 2000.0 gamma 10.0 friction 0.3 1500.0 xplane -6.0 6.0
fix_modify floor energy yes
compute P all pair icedem/contact
"""


def _pile_settings(neigh):
    return f"""timestep 5e-4
neighbor 0.2 bin
neigh_modify {neigh}
atom_modify sort 0 0.0
thermo_style custom step pe ke epair ebond c_P[1] c_P[2] f_floor[2] f_floor[6]
thermo_modify format float %.15g
thermo 250
"""


def _pile_head(data):
    return (deck_header(boundary="f f p", cutoff=2.5) + f"read_data {data}\n"
            "set group all density/disc 1.0\n" + PILE_STYLES + "fix nve all icedem/nve\n"
            + PILE_FIXES)


def _dump_lines(path):
    lines = Path(path).read_text().splitlines()
    k = max(i for i, s in enumerate(lines) if s.startswith("ITEM: ATOMS"))
    return np.array([[float(v) for v in s.split()] for s in lines[k + 1:]])


def test_pile_one_vs_two_ranks(tmp_path):
    """90 polydisperse discs (two types, mixed pair coefficients) with three
    bonded clusters fall onto a frictional floor between frictional side
    walls.  Each contact is evaluated in atom-ID order on every rank that owns
    one of its discs, so forces are the same numbers on 1 and 2 ranks; the
    only rank-dependent operation is the order in which an atom's contact
    forces are summed (its neighbour-list order) and the MPI sums of thermo.
    Measured: final positions bit-identical (max |dx| = 0, forces do not
    depend on the rank split at all); thermo rows differ in the 15th digit
    only (2 of 13 rows, the MPI sums of ke, pe, slip work); asserted: thermo
    to 1e-12 relative, positions to 1e-10.
    """
    _pile(tmp_path / "pile.data")
    deck = (_pile_head("../pile.data") + _pile_settings("every 1 delay 0 check yes")
            + "run 3000\nwrite_dump all custom final.dump id x y vx vy omegaz "
              "modify sort id format float %.17g\n")
    outs = {}
    for n in (1, 2):
        _, outs[n] = run_lmp(deck, tmp_path / f"np{n}", nprocs=n, timeout=300)
    l1, l2 = thermo_lines(outs[1]), thermo_lines(outs[2])
    assert len(l1) == len(l2) == 1 + 3000 // 250 + 1
    a1 = np.array([[float(v) for v in s.split()] for s in l1[1:]])
    a2 = np.array([[float(v) for v in s.split()] for s in l2[1:]])
    np.testing.assert_allclose(a2, a1, rtol=1e-12, atol=1e-12 * np.abs(a1).max())
    d1, d2 = _dump_lines(tmp_path / "np1/final.dump"), _dump_lines(tmp_path / "np2/final.dump")
    assert d1.shape == (90, 6)
    np.testing.assert_array_equal(d1[:, 0], d2[:, 0])
    assert np.abs(d1[:, 1:3] - d2[:, 1:3]).max() < 1e-10
    # the pile is frictional and loaded: slip work done, springs loaded,
    # the floor carries weight through many contacts
    cols = l1[0].split()
    last = a1[-1]
    assert last[cols.index("c_P[1]")] > 0.0 and last[cols.index("c_P[2]")] > 0.0
    assert last[cols.index("f_floor[6]")] >= 8
    print("max |dx| 1 vs 2 ranks", np.abs(d1[:, 1:3] - d2[:, 1:3]).max(),
          "identical thermo lines", sum(a == b for a, b in zip(l1, l2)), "of", len(l1))


def test_pile_restart_with_friction_history(tmp_path):
    """2N steps vs N + write_restart + read_restart (new process) + N: thermo
    and final state identical digit for digit (the contact springs xi of pair
    and walls are per-atom restart data, the slip work global restart data).
    Recipe of test_restart.py: neighbour lists rebuilt at fixed steps (every
    20, check no; N a multiple of 20), no atom sorting, extra/dof 2.
    Control: the same restart with the pair's contact history thrown away
    (run 0, unfix ICEDEM_CONTACT_HISTORY: the next run creates it empty)
    diverges, while run 0 alone changes nothing, so the history carried by
    the restart file is what makes the continuation exact."""
    n = 1000
    _pile(tmp_path / "pile.data")
    settings = _pile_settings("every 20 delay 0 check no")
    dump = ("write_dump all custom {} id x y vx vy omegaz modify sort id "
            "format float %.17g\n")
    head = _pile_head("pile.data") + settings
    _, out_a = run_lmp(head + f"run {2 * n}\n" + dump.format("A.dump"), tmp_path, name="in.A",
                       timeout=300)
    run_lmp(head + f"run {n}\nwrite_restart mid.rst\n", tmp_path, name="in.B1", timeout=300)
    rst = ("read_restart mid.rst\ncompute_modify thermo_temp extra/dof 2\n"
           "fix nve all icedem/nve\n" + PILE_FIXES + settings)
    outs = {}
    for name, extra in (("B2", ""), ("B0", "run 0\n"),
                        ("Bz", "run 0\nunfix ICEDEM_CONTACT_HISTORY\n")):
        _, outs[name] = run_lmp(rst + extra + f"run {n}\n" + dump.format(name + ".dump"),
                                tmp_path, name="in." + name, timeout=300)
    la = thermo_lines(out_a)
    k = next(i for i, s in enumerate(la) if s.split()[0] == str(n))
    lb = thermo_lines(outs["B2"])
    assert lb[0] == la[0] and lb[1:] == la[k:], "thermo after restart differs"
    assert thermo_lines(outs["B0"])[-(len(la) - k):] == la[k:]
    fa = (tmp_path / "A.dump").read_text().splitlines()[9:]
    assert (tmp_path / "B2.dump").read_text().splitlines()[9:] == fa
    assert (tmp_path / "B0.dump").read_text().splitlines()[9:] == fa
    # the history matters: at the restart the pair springs hold energy c_P[2]
    cols = la[0].split()
    mid = [float(v) for v in la[k].split()]
    assert mid[cols.index("c_P[2]")] > 1e-3
    dz = _dump_lines(tmp_path / "Bz.dump")[:, 1:3]
    da = _dump_lines(tmp_path / "A.dump")[:, 1:3]
    diff = np.abs(dz - da).max()
    print("zeroed history: max |dx| after N steps", diff)
    assert diff > 1e-6
    lz = thermo_lines(outs["Bz"])
    assert lz[-1] != la[-1]


# ---- errors --------------------------------------------------------------------------

PAIR_ERRORS = {
    "friction_incomplete": ("pair_style icedem/contact\npair_coeff * * 100 1 friction 0.5",
                            r"keyword friction needs mu kt \[gt\] \(got 1 values\)"),
    "friction_nothing": ("pair_style icedem/contact\npair_coeff * * 100 1 friction",
                         r"keyword friction needs mu kt \[gt\] \(got 0 values\)"),
    "neg_mu": ("pair_style icedem/contact\npair_coeff * * 100 1 friction -0.1 10",
               r"friction mu must be >= 0 \(got -0.1\)"),
    "zero_kt": ("pair_style icedem/contact\npair_coeff * * 100 1 friction 0.5 0",
                r"friction kt must be > 0 \(got 0\)"),
    "neg_kt": ("pair_style icedem/contact\npair_coeff * * 100 1 friction 0.5 -10",
               r"friction kt must be > 0 \(got -10\)"),
    "neg_gt": ("pair_style icedem/contact\npair_coeff * * 100 1 friction 0.5 10 -1",
               r"friction gt must be >= 0 \(got -1\)"),
    "unknown_keyword": ("pair_style icedem/contact\npair_coeff * * 100 1 rolling 0.5 10",
                        r"needs 4 values: I J ks gamma_n \(got 7\), optionally followed by: "
                        r"friction mu kt \[gt\]"),
    "too_many": ("pair_style icedem/contact\npair_coeff * * 100 1 friction 0.5 10 1 2",
                 r"needs 4 values"),
    "missing_coeff": ("pair_style icedem/contact\npair_coeff 1 1 100 1 friction 0.5 10",
                      r"All pair coeffs are not set"),
    "max_contacts_zero": ("pair_style icedem/contact max/contacts 0",
                          r"max/contacts must be >= 1 \(got 0\)"),
    "max_contacts_negative": ("pair_style icedem/contact max/contacts -3",
                              r"max/contacts must be >= 1 \(got -3\)"),
    "max_contacts_real": ("pair_style icedem/contact max/contacts 2.5",
                          r"Expected integer parameter instead of '2.5'"),
    "max_contacts_novalue": ("pair_style icedem/contact max/contacts",
                             r"keyword max/contacts needs a value"),
    "style_keyword": ("pair_style icedem/contact friction 0.5",
                      r"Unknown pair_style icedem/contact keyword: friction"),
}


@pytest.mark.parametrize("name", sorted(PAIR_ERRORS))
def test_pair_errors(tmp_path, name):
    cmds, pattern = PAIR_ERRORS[name]
    write_data(tmp_path / "two.data", [[0.0, 0.0], [3.0, 0.0]], [0.5, 0.5],
               box=(-5.0, 5.0, -5.0, 5.0), types=[1, 2])
    deck = deck_header() + f"read_data two.data\n{cmds}\nrun 0\n"
    rc, out = run_lmp(deck, tmp_path, check=False)
    err = lammps_error(out)
    assert rc != 0 and err is not None, out[-2000:]
    assert re.search(pattern, err), err


def test_max_contacts_exceeded(tmp_path):
    """Disc 1 pressed by three discs sliding past it (tangential springs
    loaded, xi != 0) with max/contacts 2: the history store overflows at the
    next neighbour-list build and the error names the atom and the keyword.
    With max/contacts 3 the same deck runs."""
    x = [[0.0, 0.0]] + [[0.95 * math.cos(a), 0.95 * math.sin(a)]
                        for a in (0.0, 2.1, 4.2)]
    vel = [[0.0, 0.0, 0.0]] + [[-0.3 * math.sin(a), 0.3 * math.cos(a), 0.0]
                               for a in (0.0, 2.1, 4.2)]
    write_data(tmp_path / "four.data", x, [0.5] * 4, box=(-5.0, 5.0, -5.0, 5.0), vel=vel)

    def deck(nmax):
        return deck_header() + f"""read_data ../four.data
set group all density/disc 1.0
pair_style icedem/contact max/contacts {nmax}
pair_coeff * * 1000 1 friction 0.5 1000
fix 1 all icedem/nve
timestep 1e-3
neigh_modify every 1 delay 0 check no
thermo 5
run 10
"""
    rc, out = run_lmp(deck(2), tmp_path / "two", check=False)
    err = lammps_error(out)
    assert rc != 0 and err is not None, out[-2000:]
    assert re.search(r"atom 1 has more than 2 frictional contacts with history; increase the "
                     r"pair_style keyword max/contacts", err), err
    rc, out = run_lmp(deck(3), tmp_path / "three", check=False)
    assert rc == 0, lammps_error(out)


# ---- neighbour list and history fix follow the friction setting ---------------------

@pytest.mark.parametrize("fric", [False, True], ids=["frictionless", "friction"])
def test_list_and_history_fix(tmp_path, fric):
    """Without friction: half list, no ICEDEM_CONTACT_HISTORY fix.  With
    friction (also when only a mixed pair would have it: here type 1-1 only):
    full list and the fix.  Read from the log's 'Neighbor list info' block,
    `info fixes` and the library interface."""
    write_data(tmp_path / "two.data", [[0.0, 0.0], [0.9, 0.0]], [0.5, 0.5],
               box=(-5.0, 5.0, -5.0, 5.0), types=[1, 2])
    fr = " friction 0.5 100" if fric else ""
    deck = deck_header() + f"""read_data two.data
set group all density/disc 1.0
pair_style icedem/contact
pair_coeff 1 1 100 1{fr}
pair_coeff 2 2 100 1
pair_coeff 1 2 100 1{fr}
fix 1 all icedem/nve
run 0
info fixes
"""
    _, out = run_lmp(deck, tmp_path)
    m = re.search(r"pair icedem/contact, perpetual\s*\n\s*attributes: (\w+),", out)
    assert m, out[-3000:]
    assert m.group(1) == ("full" if fric else "half")
    assert ("ICEDEM_CONTACT_HISTORY" in out.split("Fix information")[-1]) == fric
    L = _open(tmp_path, deck.replace("info fixes\n", ""))
    try:
        assert L.has_id("fix", "ICEDEM_CONTACT_HISTORY") == fric
        # switching friction off again removes the fix and goes back to a half list
        L.command("pair_coeff 1 2 100 1")
        L.command("pair_coeff 1 1 100 1")
        L.command("run 0")
        assert not L.has_id("fix", "ICEDEM_CONTACT_HISTORY")
    finally:
        L.close()


# ---- a broken beam becomes a frictional contact with a fresh spring -------------------

def _read_dump_steps(path):
    lines = Path(path).read_text().splitlines()
    out, k = {}, 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            out[step] = np.array([[float(v) for v in s.split()] for s in lines[k + 9:k + 9 + n]])
            k += 9 + n
        else:
            k += 1
    return out


def test_broken_beam_contact_starts_with_zero_spring(tmp_path):
    """Two overlapping discs (distance 0.98 < r_a + r_b = 1) joined by a beam
    are pulled apart (strain threshold 0.003) while sliding sideways past each
    other; the beam shears.  In one run (no neighbour rebuild: the pair must
    act from the step after the break through the edited lists) the broken
    pair becomes a frictional contact whose spring starts at xi = 0: every
    step from the first contact step the forces and torques equal the
    spring-slider model started with xi = 0 there (1e-10 of the largest force;
    same operations in another order, measured ~1e-15).  A spring that had
    loaded during the bonded steps would give a different force (checked)."""
    ra = rb = 0.5
    x = np.array([[0.0, 0.0], [0.98, 0.0]])
    vel = np.array([[-0.25, -0.25, 0.0], [0.25, 0.25, 0.0]])
    write_data(tmp_path / "pair.data", x, [ra, rb], bonds=[(1, 2)], vel=vel,
               box=(-5.0, 5.0, -5.0, 5.0))
    dt = 1e-4
    ks, gn, mu, kt, gt = 1000.0, 1.0, 0.3, 2000.0, 1.0
    deck = deck_header(cutoff=3.0) + f"""read_data pair.data
set group all density/disc 1.0
pair_style icedem/contact
pair_coeff 1 1 {ks} {gn} friction {mu} {kt} {gt}
bond_style icedem/beam break strain
bond_coeff 1 1000.0 100.0 0.0 0.0 0.003
compute B all icedem/beams
fix 1 all icedem/nve
timestep {dt}
neighbor 0.5 bin
neigh_modify every 100000 delay 0 check no
thermo_style custom step c_B[3]
thermo 1
dump d all custom 1 d.dump id x y vx vy omegaz fx fy tqz
dump_modify d format float %.17g sort id
run 700
"""
    _, out = run_lmp(deck, tmp_path)
    rows = [s.split() for s in thermo_lines(out)[1:]]
    nb = np.array([[int(r[0]), int(float(r[1]))] for r in rows])
    assert nb[0, 1] == 1 and nb[-1, 1] == 0
    kb = int(nb[np.argmax(nb[:, 1] == 0), 0])       # the step in which the beam broke
    assert 20 < kb < 400, kb
    snaps = _read_dump_steps(tmp_path / "d.dump")
    # the step it broke: the pair still skipped it (the pair runs before the
    # bond), the beam gave no force: nothing acts
    assert np.abs(snaps[kb][:, 6:9]).max() == 0.0
    model = SpringSlider(ks, gn, mu, kt, gt)
    loaded = SpringSlider(ks, gn, mu, kt, gt)
    phases, diff_loaded = [], 0.0
    # a spring that had (wrongly) integrated vt over the bonded steps
    for step in range(1, kb):
        s = snaps[step]
        d = s[1, 1:3] - s[0, 1:3]
        r = d / np.hypot(*d)
        vt = (s[1, 3:5] - s[0, 3:5]).dot([-r[1], r[0]]) - (s[0, 5] * ra + s[1, 5] * rb)
        loaded.xi += vt * dt
    assert abs(loaded.xi) > 0.5 * mu * 10.0 / kt
    for step in range(kb + 1, 701):
        s = snaps[step]
        if np.hypot(*(s[1, 1:3] - s[0, 1:3])) >= ra + rb:
            break
        args = (s[0, 1:3], s[1, 1:3], s[0, 3:5], s[1, 3:5], s[0, 5], s[1, 5], ra, rb, dt)
        fa, ta, tb = model.forces(*args)
        fl, _, _ = loaded.forces(*args)
        scale = np.abs(fa).max()
        np.testing.assert_allclose(s[0, 6:8], fa, rtol=0, atol=1e-10 * scale)
        np.testing.assert_allclose(s[1, 6:8], -fa, rtol=0, atol=1e-10 * scale)
        np.testing.assert_allclose(s[:, 8], [ta, tb], rtol=0, atol=1e-10 * scale)
        diff_loaded = max(diff_loaded, np.abs(fl - fa).max() / scale)
        d = s[1, 1:3] - s[0, 1:3]
        r = d / np.hypot(*d)
        ft, fn = fa.dot([-r[1], r[0]]), -fa.dot(r)
        phases.append("slip" if abs(ft) >= mu * fn * (1 - 1e-12) else "stick")
    print("break step", kb, "contact steps", len(phases), "slip", phases.count("slip"),
          "loaded-spring model differs by", diff_loaded)
    # first contact step: the tangential force is only the damper + kt vt dt
    assert phases[:5] == ["stick"] * 5 and "slip" in phases and len(phases) > 50
    assert diff_loaded > 1e-2
