"""fix icedem/wall: plane and region walls with the contact law of
pair_style icedem/contact (disc against a body of infinite mass, l0 = r) and
optional Coulomb friction.

For a disc of radius r whose centre is at distance h < r from the wall,
eps = (h - r) / r, n = unit normal from the disc to the wall,
    f_disc = (ks eps / r + gamma n.(v_wall - v)) n  [+ friction ft along s],
i.e. a linear spring ks / r^2 with dashpot gamma on the overlap delta = r - h.
The closed forms below follow from that law, independently of the C++ code.
"""

import math

import numpy as np
import pytest

from icedem_testlib import (deck_header, fix_vector, lammps_error, open_discs, run_lmp,
                            sorted_atoms, thermo_lines, write_data)

R = 0.5              # disc radius
RHO = 1.0            # area density: disc mass m = pi r^2 = 0.785
MASS = RHO * math.pi * R * R
KS = 100.0           # wall ks: normal stiffness k = ks / r^2 = 400
G = 9.81
DT = 1e-4            # 2800 steps per period of the contact spring (2 pi sqrt(m/k) = 0.28 s)
MU, KT, GT = 0.5, 400.0, 30.0  # GT near critical for the tangential spring (2 sqrt(kt m) = 35)
BEAM = "bond_style icedem/beam\nbond_coeff 1 1.0e4 1.0e3 {smu} {bmu} 1e30\n"


# ---- helpers -----------------------------------------------------------------

def _open(tmp_path, x, vel=None, bonds=(), box=(-5.0, 5.0, 0.0, 10.0), boundary="f f p",
          beam_damp=(5.0, 0.5)):
    return open_discs(tmp_path, x, R, RHO, BEAM.format(smu=beam_damp[0], bmu=beam_damp[1]),
                      DT, vel=vel, bonds=bonds, box=box, boundary=boundary, data="wall.data")


def _fscalar(L, fid):
    return L.extract_fix(fid, 0, 0)


def _gravity(theta):
    """fix gravity along (sin theta, -cos theta): a floor y = 0 tilted by theta."""
    return f"fix g all gravity {G} vector {math.sin(theta)!r} {-math.cos(theta)!r} 0\n"


# ---- static overlap --------------------------------------------------------------

@pytest.mark.parametrize("wall", ["ylo", "yhi", "xlo", "region"])
def test_static_overlap(tmp_path, wall):
    """A disc resting on a wall under gravity: ks delta / r^2 = m g, so
    delta = m g r^2 / ks, energy 1/2 ks (delta/r)^2, force on the wall m g
    along the gravity.  gamma near critical: the residual of the settle after
    3 s is exp(-zeta w0 t) ~ 1e-30, so the static values hold to rounding."""
    delta = MASS * G * R * R / KS
    gamma = 30.0  # critical: 2 sqrt(k m) = 35.4
    setups = {
        "ylo": ([0.0, R], "0 -1", f"yplane 0.0 NULL"),
        "yhi": ([0.0, 10.0 - R], "0 1", f"yplane NULL 10.0"),
        "xlo": ([-5.0 + R, 5.0], "-1 0", f"xplane -5.0 NULL"),
        "region": ([1.0, R + 1.0], "0 -1", "region floor"),
    }
    x, gvec, style = setups[wall]
    L = _open(tmp_path, [x])
    L.command("region floor plane 0 1.0 0 0 1 0 side in")
    L.commands_string(f"fix g all gravity {G} vector {gvec} 0\n"
                      f"fix w all icedem/wall ks {KS} gamma {gamma} {style}\n"
                      "run 30000")
    pos = sorted_atoms(L, "x")[0]
    g = np.array([float(s) for s in gvec.split()])
    plane = {"ylo": 0.0, "yhi": 10.0, "xlo": -5.0, "region": 1.0}[wall]
    coord = pos[0] if wall == "xlo" else pos[1]
    h = abs(coord - plane)
    assert R - h == pytest.approx(delta, rel=1e-9)
    assert _fscalar(L, "w") == pytest.approx(0.5 * KS * (delta / R) ** 2, rel=1e-8)
    fw = np.array([fix_vector(L, "w", 0), fix_vector(L, "w", 1)])
    np.testing.assert_allclose(fw, MASS * G * g, atol=1e-9 * MASS * G)
    assert fix_vector(L, "w", 5) == 1.0
    L.close()


# ---- restitution -------------------------------------------------------------------

@pytest.mark.parametrize("gamma", [2.0, 10.0])
def test_restitution(tmp_path, gamma):
    """A disc thrown at the floor (no gravity): linear spring-dashpot with
    m_eff = m, k = ks / r^2, c = gamma; e = exp(-zeta pi / sqrt(1 - zeta^2)),
    zeta = c / (2 sqrt(k m)).  Contact ~1400 steps: the time discretisation
    error of e is O(dt w0) ~ 1e-3, hence 1 %."""
    v0 = 1.0
    L = _open(tmp_path, [[0.0, R + 0.01]], vel=[[0.0, -v0, 0.0]])
    L.commands_string(f"fix w all icedem/wall ks {KS} gamma {gamma} yplane 0.0 NULL\n"
                      "run 4000")
    assert fix_vector(L, "w", 5) == 0.0  # bounced off
    vy = sorted_atoms(L, "v")[0, 1]
    k = KS / R ** 2
    zeta = gamma / (2.0 * math.sqrt(k * MASS))
    e = math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta ** 2))
    assert vy / v0 == pytest.approx(e, rel=0.01)
    # the dissipated energy (vector 3 = 5, damping) is the kinetic energy lost
    lost = 0.5 * MASS * (v0 ** 2 - vy ** 2)
    assert fix_vector(L, "w", 2) == pytest.approx(lost, rel=0.01)
    assert fix_vector(L, "w", 4) == fix_vector(L, "w", 2) and fix_vector(L, "w", 3) == 0.0
    L.close()


# ---- friction on an inclined bed -----------------------------------------------------

def _bed(tmp_path, theta, mode, n=2, beam_damp=(5.0, 0.5), mu=MU, gt=GT):
    """n discs in a row joined by beams (n = 1: a free disc), resting at the
    static overlap on a bed inclined by theta: a y = 0 floor with gravity
    tilted by theta (mode 'tilt'), or a region plane through the origin with
    normal (sin, cos) and vertical gravity (mode 'region').  Returns (L, t, nrm)
    with t = downhill unit vector, nrm = bed normal."""
    delta = MASS * G * math.cos(theta) * R * R / KS
    h = R - delta
    s = np.arange(n) * 2.0 * R
    if mode == "tilt":
        t, nrm = np.array([1.0, 0.0]), np.array([0.0, 1.0])
        x = np.c_[s - 4.0, np.full(n, h)]
        box = (-5.0, 5.0, 0.0, 10.0)
        wall = "yplane 0.0 NULL"
        grav = _gravity(theta)
    else:
        t = np.array([math.cos(theta), -math.sin(theta)])
        nrm = np.array([math.sin(theta), math.cos(theta)])
        x = np.outer(s, t) + h * nrm
        box = (-2.0, 6.0, -6.0, 3.0)
        wall = "region bed"
        grav = f"fix g all gravity {G} vector 0 -1 0\n"
    bonds = [(k + 1, k + 2) for k in range(n - 1)]
    L = _open(tmp_path, x, bonds=bonds, box=box, beam_damp=beam_damp)
    L.command(f"region bed plane 0 0 0 {float(nrm[0])!r} {float(nrm[1])!r} 0 side in")
    L.commands_string(grav + f"fix w all icedem/wall ks {KS} gamma 10.0 friction {mu} {KT} {gt} "
                      f"{wall}\n")
    return L, t, nrm


def _com(L, t):
    m = sorted_atoms(L, "rmass")
    x = sorted_atoms(L, "x")
    v = sorted_atoms(L, "v")
    return (m @ x @ t) / m.sum(), (m @ v @ t) / m.sum()


@pytest.mark.parametrize("mode", ["tilt", "region"])
def test_cluster_sticks_below_mu(tmp_path, mode):
    """tan(theta) = 0.4 < mu = 0.5: a two-disc beam cluster (cannot roll)
    sticks.  Started with equal normal loads, it slips partially (~2.5 cm,
    measured) while the loads shift onto the front disc (the downhill pull at
    height r tips the bar), then comes to rest: after 1 s it moves < 1 mm in
    the next second (sliding would go ~0.8 m) and the slip work stops."""
    theta = math.atan(0.4)
    L, t, _ = _bed(tmp_path, theta, mode)
    s0, _ = _com(L, t)
    L.command("run 10000")
    s1, _ = _com(L, t)
    slip1 = fix_vector(L, "w", 3)
    L.command("run 10000")
    s2, v2 = _com(L, t)
    assert abs(s2 - s1) < 1e-3
    assert abs(s2 - s0) < 0.05
    assert abs(v2) < 1e-4
    assert fix_vector(L, "w", 3) - slip1 < 1e-4
    # static: the wall holds the downhill weight, 2 m g sin along the bed
    # (0.18 % short at 2 s, measured: the last slow relaxation of the springs)
    fw = np.array([fix_vector(L, "w", 0), fix_vector(L, "w", 1)])
    assert fw @ t == pytest.approx(2 * MASS * G * math.sin(theta), rel=5e-3)
    L.close()


@pytest.mark.parametrize("mode", ["tilt", "region"])
def test_cluster_slides_above_mu(tmp_path, mode):
    """tan(theta) = 0.7 > mu: the cluster slides with a = g (sin - mu cos)
    (= 1.609); measured from the centre-of-mass velocity between 0.3 s and
    1.3 s (after the start transient of the tangential spring), within 2 %."""
    theta = math.atan(0.7)
    L, t, _ = _bed(tmp_path, theta, mode)
    L.command("run 3000")
    _, v1 = _com(L, t)
    L.command("run 10000")
    _, v2 = _com(L, t)
    a = (v2 - v1) / 1.0
    a_ref = G * (math.sin(theta) - MU * math.cos(theta))
    assert a == pytest.approx(a_ref, rel=0.02)
    # the beam kept the discs from rolling: spin small against v / r
    w = sorted_atoms(L, "omega", 3)[:, 2]
    assert np.abs(w).max() < 0.05 * v2 / R
    L.close()


@pytest.mark.parametrize("mode", ["tilt", "region"])
def test_single_disc_rolls(tmp_path, mode):
    """A free disc on the same slope, tan(theta) = 0.7 < 3 mu: it rolls without
    slipping, a = 2/3 g sin(theta) (I = m r^2 / 2), v = omega r; within 2 %."""
    theta = math.atan(0.7)
    L, t, _ = _bed(tmp_path, theta, mode, n=1)
    L.command("run 3000")
    _, v1 = _com(L, t)
    L.command("run 7000")
    _, v2 = _com(L, t)
    a = (v2 - v1) / 0.7
    assert a == pytest.approx(2.0 / 3.0 * G * math.sin(theta), rel=0.02)
    w = sorted_atoms(L, "omega", 3)[0, 2]
    assert -w * R == pytest.approx(v2, rel=0.02)  # rolling downhill = clockwise
    assert fix_vector(L, "w", 3) < 1e-3 * 0.5 * MASS * v2 ** 2
    L.close()


def test_slide_energy_balance(tmp_path):
    """Frictional slide (tan = 0.7, tilted gravity, no beam damping):
    potential + kinetic + rotational + beam + wall elastic + dissipated
    (fix vector 3) stays constant.  Symplectic Euler has an O(dt) energy error
    oscillating with the contact springs; measured drift 3e-5 of the energy
    dissipated (2.7e-4 of 8.6 after 1 s), asserted 1e-3."""
    theta = math.atan(0.7)
    # gt = 0: with a tangential dashpot the kernel's sliding spring holds
    # xi = (mu fn - gt vt) / kt, a spurious stored energy when gt vt > mu fn
    L, _, _ = _bed(tmp_path, theta, "tilt", n=3, beam_damp=(0.0, 0.0), gt=0.0)
    gvec = G * np.array([math.sin(theta), -math.cos(theta)])
    m = sorted_atoms(L, "rmass")

    def total():
        x, v = sorted_atoms(L, "x"), sorted_atoms(L, "v")
        w = sorted_atoms(L, "omega", 3)[:, 2]
        pe = -(m @ x @ gvec)
        ke = 0.5 * m @ (v * v).sum(1)
        kr = 0.25 * m @ (R * R * w * w)
        eb = L.get_thermo("ebond")
        return pe + ke + kr + eb + _fscalar(L, "w") + fix_vector(L, "w", 2)

    L.commands_string("thermo_style custom step ebond\nrun 0")
    e0 = total()
    for _ in range(5):
        L.command("run 2000")
        e = total()
        diss = fix_vector(L, "w", 2)
        assert abs(e - e0) < 1e-3 * diss
    assert diss > 5.0  # slid ~0.8 m: slip work mu m g cos * distance
    assert fix_vector(L, "w", 3) > 0.9 * diss
    L.close()


# ---- moving walls ----------------------------------------------------------------

def test_moving_plane_compresses_disc(tmp_path):
    """A disc between a fixed floor and a lid moving down at V: the lid is at
    y = H - V t; its force on the disc and the floor's follow the law from the
    disc's state exactly, and the two fixes' wall forces are minus the disc's
    total force.  Quasi-static squeeze: the disc ends near the middle."""
    H, V = 1.0, 0.02
    L = _open(tmp_path, [[0.0, 0.5]], box=(-5.0, 5.0, 0.0, 2.0))
    L.commands_string(f"fix lo all icedem/wall ks {KS} gamma 10.0 yplane 0.0 NULL\n"
                      f"fix hi all icedem/wall ks {KS} gamma 10.0 yplane NULL {H} move 0 {-V}\n"
                      "run 10000")
    t = 10000 * DT
    lid = H - V * t
    y, vy = sorted_atoms(L, "x")[0, 1], sorted_atoms(L, "v")[0, 1]
    k = KS / R ** 2
    f_lid = -(k * (R - (lid - y)) + 10.0 * (vy - (-V)))     # on the disc, along y
    f_floor = k * (R - y) - 10.0 * vy
    assert fix_vector(L, "hi", 1) == pytest.approx(-f_lid, rel=1e-9)
    assert fix_vector(L, "lo", 1) == pytest.approx(-f_floor, rel=1e-9)
    fy = sorted_atoms(L, "f")[0, 1]
    assert fy == pytest.approx(f_lid + f_floor, abs=1e-9 * abs(f_lid))
    assert -fix_vector(L, "hi", 1) - fix_vector(L, "lo", 1) == pytest.approx(
        fy, abs=1e-9 * abs(f_lid))
    # squeezed by V t = 0.02 in total: about 0.01 each side, disc near the middle
    assert R - (lid - y) == pytest.approx(0.01, rel=0.05)
    assert R - y == pytest.approx(0.01, rel=0.05)
    L.close()


def test_moving_region_velocity(tmp_path):
    """A region plane moved by the region command (move NULL v_dy NULL, speed
    V upward) carries a disc resting on it under gravity: after the start
    transient (near-critical damping, decay time 2 m / gamma = 0.05 s) the
    disc moves at V and sits at the static overlap m g r^2 / ks above the
    moving floor; the wall's contact velocity enters the damping, else the
    disc would lag by gamma V r^2 / ks = 0.0075 (checked to 1e-6)."""
    V = 0.05
    gamma = 30.0
    delta = MASS * G * R * R / KS
    L = _open(tmp_path, [[0.0, 1.0 + R - delta]], box=(-5.0, 5.0, 0.0, 5.0))
    L.commands_string(f"variable dy equal {V}*elapsed*dt\n"
                      "region floor plane 0 1.0 0 0 1 0 side in move NULL v_dy NULL\n"
                      f"fix g all gravity {G} vector 0 -1 0\n"
                      f"fix w all icedem/wall ks {KS} gamma {gamma} region floor\n"
                      "run 20000")
    vy = sorted_atoms(L, "v")[0, 1]
    y = sorted_atoms(L, "x")[0, 1]
    assert vy == pytest.approx(V, rel=1e-6)
    floor = 1.0 + V * 20000 * DT
    assert floor + R - y == pytest.approx(delta, abs=1e-6)
    assert fix_vector(L, "w", 1) == pytest.approx(-MASS * G, rel=1e-6)
    L.close()


# ---- parallel and restart ----------------------------------------------------------

def _pile_data(path, n=24, seed=4):
    rng = np.random.default_rng(seed)
    x = np.array([[-3.0 + 1.05 * (k % 6) + 0.1 * rng.random(), 0.6 + 1.1 * (k // 6)]
                  for k in range(n)])
    vel = np.c_[rng.normal(0, 0.5, (n, 2)), rng.normal(0, 1.0, n)]
    bonds = [(1, 2), (2, 3), (7, 8)]
    write_data(path, x, np.full(n, R), bonds=bonds, box=(-4.0, 4.0, 0.0, 8.0), vel=vel)


def _pile_deck(data):
    return deck_header(boundary="f f p", cutoff=3.0) + f"""read_data {data}
set group all density/disc {RHO}
pair_style icedem/contact
pair_coeff * * {KS} 5.0
{BEAM.format(smu=5.0, bmu=0.5)}
region bump cylinder z 1.0 -0.5 1.2 INF INF side out
fix nve all icedem/nve
fix g all gravity {G} vector 0 -1 0
fix floor all icedem/wall ks {KS} gamma 10.0 friction {MU} {KT} {GT} yplane 0.0 NULL
fix sides all icedem/wall ks {KS} gamma 10.0 friction {MU} {KT} xplane -4.0 4.0
fix bump all icedem/wall ks {KS} gamma 10.0 friction {MU} {KT} region bump
fix_modify floor energy yes
timestep 5e-4
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
atom_modify sort 0 0.0
thermo_style custom step pe ke f_floor f_floor[2] f_floor[3] f_sides[1] f_bump[3] f_bump[6]
thermo_modify format float %.10g
thermo 200
"""


def test_one_vs_two_ranks(tmp_path):
    """A pile of discs settling on a floor between side walls and over a
    cylinder bump (region), with friction on all walls: thermo to 10 digits
    identical on 1 and 2 ranks (sums over ranks differ only in rounding)."""
    _pile_data(tmp_path / "pile.data")
    deck = _pile_deck("../pile.data") + "run 4000\n"
    outs = {}
    for n in (1, 2):
        _, outs[n] = run_lmp(deck, tmp_path / f"np{n}", nprocs=n, timeout=300)
    l1, l2 = thermo_lines(outs[1]), thermo_lines(outs[2])
    assert len(l1) == 1 + 4000 // 200 + 1
    assert l1 == l2
    last = [float(v) for v in l1[-1].split()]
    # the floor carries most of the weight (24 m g = 185, rest on bump and sides)
    assert -last[4] > 0.5 * 24 * MASS * G and last[5] > 0.0
    assert last[8] >= 1.0                       # discs touch the bump


@pytest.mark.parametrize("nprocs", [1, 2])
def test_restart_continues_friction_history(tmp_path, nprocs):
    """Restart mid-run: the friction history (per-atom), dissipated energy and
    plane time origin are restart data; thermo continues identically, also
    when all three runs use 2 ranks (the history migrates with its discs and
    is read back on the rank that owns each disc)."""
    _pile_data(tmp_path / "pile.data")
    # bitwise continuation needs the same force-summation order: neighbour
    # lists built at fixed steps (every 20, so also at the restart step 2000)
    head = _pile_deck("pile.data").replace("thermo_modify format float %.10g",
                                           "thermo_modify format float %20.15g")
    head = head.replace("neigh_modify every 1 delay 0 check yes",
                        "neigh_modify every 20 delay 0 check no")
    tail = head.split("fix nve all icedem/nve\n", 1)[1]
    _, out_a = run_lmp(head + "run 4000\n", tmp_path, name="in.A", timeout=300,
                       nprocs=nprocs)
    run_lmp(head + "run 2000\nwrite_restart mid.rst\n", tmp_path, name="in.B1", timeout=300,
            nprocs=nprocs)
    deck_b2 = ("read_restart mid.rst\ncompute_modify thermo_temp extra/dof 2\n"
               + "region bump cylinder z 1.0 -0.5 1.2 INF INF side out\n"
               + "fix nve all icedem/nve\n" + tail + "run 2000\n")
    _, out_b2 = run_lmp(deck_b2, tmp_path, name="in.B2", timeout=300,
                        nprocs=nprocs)
    la, lb = thermo_lines(out_a), thermo_lines(out_b2)
    k = la.index(next(s for s in la if s.split()[0] == "2000"))
    if nprocs == 1:
        assert lb[1:] == la[k:], "thermo after restart differs from the continuous run"
    else:
        # f_floor[3] and f_bump[3], the dissipation so far, are sums of per-rank
        # accumulators; the restart file holds only their total (given to rank
        # 0), so after the restart it is summed in another order: last-digit
        # differences there (measured 1 in 1e-15), every other column exact
        cols = la[0].split()
        ta = [s.split() for s in la[k:]]
        tb = [s.split() for s in lb[1:]]
        assert len(ta) == len(tb)
        kd = [cols.index("f_floor[3]"), cols.index("f_bump[3]")]
        for ra, rb in zip(ta, tb):
            assert [v for i, v in enumerate(ra) if i not in kd] == \
                [v for i, v in enumerate(rb) if i not in kd]
            for i in kd:
                assert float(rb[i]) == pytest.approx(float(ra[i]), rel=1e-13)
    # friction history matters here: sticking contacts carry tangential spring energy
    assert float(la[-1].split()[5]) > 0.0


def test_moving_plane_restart(tmp_path):
    """A lid moving down at 0.8 m/s from y = 4 over the settling pile (friction
    on), restarted at step 2000 (t = 1 s, lid at 3.2, not yet touching: the
    top disc reaches y = 3.05): the plane's time origin is restart data, so
    the restarted run continues digit for digit, with the lid pressing on the
    pile by the end (lid at 2.4).  A lid whose clock restarted would be back
    at 4.0 and end at 3.2, above the pile: no contact at the end."""
    _pile_data(tmp_path / "pile.data")
    lid = (f"fix lid all icedem/wall ks {KS} gamma 10.0 friction {MU} {KT} yplane NULL 4.0 "
           "move 0 -0.8\n")
    head = _pile_deck("pile.data").replace("thermo_modify format float %.10g",
                                           "thermo_modify format float %20.15g")
    head = head.replace("neigh_modify every 1 delay 0 check yes",
                        "neigh_modify every 20 delay 0 check no")
    head = head.replace("fix_modify floor energy yes\n", "fix_modify floor energy yes\n" + lid)
    head = head.replace("f_bump[6]\n", "f_bump[6] f_lid[2] f_lid[6]\n")
    tail = head.split("fix nve all icedem/nve\n", 1)[1]
    _, out_a = run_lmp(head + "run 4000\n", tmp_path, name="in.A", timeout=300)
    run_lmp(head + "run 2000\nwrite_restart mid.rst\n", tmp_path, name="in.B1", timeout=300)
    deck_b2 = ("read_restart mid.rst\ncompute_modify thermo_temp extra/dof 2\n"
               + "region bump cylinder z 1.0 -0.5 1.2 INF INF side out\n"
               + "fix nve all icedem/nve\n" + tail + "run 2000\n")
    _, out_b2 = run_lmp(deck_b2, tmp_path, name="in.B2", timeout=300)
    la, lb = thermo_lines(out_a), thermo_lines(out_b2)
    k = la.index(next(s for s in la if s.split()[0] == "2000"))
    assert lb[1:] == la[k:], "thermo after restart differs from the continuous run"
    cols = la[0].split()
    mid = [float(v) for v in la[k].split()]
    end = [float(v) for v in la[-1].split()]
    assert mid[cols.index("f_lid[6]")] == 0.0          # untouched at the restart
    assert end[cols.index("f_lid[6]")] >= 1.0          # pressing at the end
    assert end[cols.index("f_lid[2]")] > 1.0           # discs push the lid up


def test_minimize_with_wall(tmp_path):
    """Discs pushed into a floor and a region wall by 20 % of their radius
    (and into each other): `minimize` uses the wall forces (min_post_force)
    and the wall energy (fix_modify energy yes), and removes the overlaps:
    wall energy from 0.5 ks eps^2 per disc to < 1e-8 of it (measured: 0),
    with no crash when the walls have friction."""
    x = [[-2.0, 0.4], [-1.15, 0.4], [1.0, 0.4], [3.0, 0.45]]     # post at x = 3.9
    L = _open(tmp_path, x, box=(-5.0, 5.0, 0.0, 10.0))
    try:
        L.commands_string(f"""pair_style icedem/contact
pair_coeff * * {KS} 1.0
region post cylinder z 3.9 0.45 0.5 INF INF side out
fix w all icedem/wall ks {KS} gamma 10.0 friction {MU} {KT} yplane 0.0 NULL
fix p all icedem/wall ks {KS} gamma 10.0 friction {MU} {KT} region post
fix_modify w energy yes
fix_modify p energy yes
thermo_style custom step pe f_w f_p epair
run 0
""")
        e0 = L.get_thermo("pe")
        ew0 = _fscalar(L, "w")
        # 1/2 ks eps^2, eps = overlap / r: 0.2 for three discs, 0.1 for the fourth
        assert ew0 == pytest.approx(0.5 * KS * (3 * 0.2 ** 2 + 0.1 ** 2), rel=1e-12)
        assert _fscalar(L, "p") == pytest.approx(0.5 * KS * 0.2 ** 2, rel=1e-12)
        assert L.get_thermo("epair") > 0.0
        # the default quadratic line search stops at once on this piecewise
        # linear force law ("quadratic factors are zero", 3 % of the energy
        # left, measured); backtracking takes it to zero
        L.command("min_style cg")
        L.command("min_modify line backtrack")
        L.command("minimize 0.0 1.0e-12 2000 20000")
        e1 = L.get_thermo("pe")
        assert e1 < 1e-8 * e0
        assert _fscalar(L, "w") < 1e-8 * ew0 and _fscalar(L, "p") < 1e-8 * ew0
        y = sorted_atoms(L, "x")[:, 1]
        assert np.all(y >= R * (1 - 1e-4))        # lifted off to touching
    finally:
        L.close()


def test_rotating_region_drags_disc(tmp_path):
    """A drum (region cylinder, radius RD = 2, rotating about its axis at
    OMEGA = 2 rad/s through region ... rotate v_theta) with a disc pressed on
    its outer surface; the disc's centre is held (fix setforce 0), only its
    spin is free.  Friction accelerates the spin until the contact sticks:
    then the disc's surface moves with the drum surface, w r = -OMEGA RD
    (counter-rotating gears), within 1 %.  A wall that ignored the region's
    rotation would leave the disc at rest (w = 0)."""
    RD, OMEGA = 2.0, 2.0
    delta = 0.02
    L = _open(tmp_path, [[0.0, RD + R - delta]], box=(-5.0, 5.0, -5.0, 5.0))
    try:
        L.commands_string(f"""variable theta equal {OMEGA}*step*dt
region drum cylinder z 0.0 0.0 {RD} INF INF side out rotate v_theta 0 0 0 0 0 1
fix w all icedem/wall ks {KS} gamma 10.0 friction {MU} {KT} {GT} region drum
fix hold all setforce 0.0 0.0 NULL
run 20000
""")
        w = sorted_atoms(L, "omega", 3)[0, 2]
        vdrum = OMEGA * RD
        print("disc surface speed", w * R, "drum surface speed", vdrum)
        assert w * R == pytest.approx(-vdrum, rel=0.01)
        # the centre did not move, the overlap is still delta
        np.testing.assert_allclose(sorted_atoms(L, "x")[0], [0.0, RD + R - delta], atol=1e-12)
    finally:
        L.close()


# ---- errors ------------------------------------------------------------------------

ERRORS = {
    "no_ks": ("fix w all icedem/wall gamma 1 yplane 0 NULL", r"expected 'ks KS gamma G'"),
    "neg_ks": ("fix w all icedem/wall ks -1 gamma 1 yplane 0 NULL", r"ks must be > 0"),
    "neg_gamma": ("fix w all icedem/wall ks 1 gamma -1 yplane 0 NULL", r"gamma must be >= 0"),
    "friction_incomplete": ("fix w all icedem/wall ks 1 gamma 1 friction 0.5 yplane 0 NULL",
                            r"friction needs MU KT \[GT\]"),
    "neg_mu": ("fix w all icedem/wall ks 1 gamma 1 friction -0.5 10 yplane 0 NULL",
               r"mu must be >= 0"),
    "neg_kt": ("fix w all icedem/wall ks 1 gamma 1 friction 0.5 -10 yplane 0 NULL",
               r"kt must be > 0"),
    "neg_gt": ("fix w all icedem/wall ks 1 gamma 1 friction 0.5 10 -1 yplane 0 NULL",
               r"gt must be >= 0"),
    "below_box": ("fix w all icedem/wall ks 1 gamma 1 yplane -1 NULL",
                  r"yplane LO = -1 is outside the box"),
    "above_box": ("fix w all icedem/wall ks 1 gamma 1 xplane NULL 6", r"xplane HI = 6 is outside"),
    "periodic": ("fix w all icedem/wall ks 1 gamma 1 xplane -1 1", r"periodic dimension"),
    "region": ("fix w all icedem/wall ks 1 gamma 1 region nope", r"region nope does not exist"),
    "no_style": ("fix w all icedem/wall ks 1 gamma 1", r"missing wall style"),
    "bad_style": ("fix w all icedem/wall ks 1 gamma 1 zplane 0 1", r"unknown wall style zplane"),
    "lo_hi": ("fix w all icedem/wall ks 1 gamma 1 yplane 3 2", r"must be below HI"),
    "both_null": ("fix w all icedem/wall ks 1 gamma 1 yplane NULL NULL", r"both planes are NULL"),
    "plane_args": ("fix w all icedem/wall ks 1 gamma 1 plane 0 0 1", r"plane needs PX PY NX NY"),
    "plane_zero_normal": ("fix w all icedem/wall ks 1 gamma 1 plane 0 0 0 0",
                          r"plane normal \(0, 0\) must be a finite nonzero vector"),
    "plane_move": ("fix w all icedem/wall ks 1 gamma 1 plane 0 0 0 1 move 0 1",
                   r"keyword move is for xplane and yplane"),
    # the disc (y = 1) on the far side of the wall at the start of the run
    "behind_yplane": ("fix w all icedem/wall ks 1 gamma 1 yplane 2 NULL",
                      r"disc 1 starts behind the yplane wall"),
    "behind_xplane": ("fix w all icedem/wall ks 1 gamma 1 xplane NULL -1",
                      r"disc 1 starts behind the xplane wall"),
    "behind_plane": ("fix w all icedem/wall ks 1 gamma 1 plane 0 2 0.1 1",
                     r"disc 1 starts behind the plane wall"),
}


@pytest.mark.parametrize("name", sorted(ERRORS))
def test_errors(tmp_path, name):
    fix, pattern = ERRORS[name]
    write_data(tmp_path / "one.data", [[0.0, 1.0]], [R], box=(-5.0, 5.0, 0.0, 10.0))
    boundary = "p f p" if name == "periodic" else "f f p"
    deck = deck_header(boundary=boundary) + f"read_data one.data\n{fix}\nrun 0\n"
    rc, out = run_lmp(deck, tmp_path, check=False)
    err = lammps_error(out)
    assert rc != 0 and err is not None
    assert __import__("re").search(pattern, err), err


@pytest.mark.parametrize("nprocs", [1, 2])
def test_error_disc_through_wall(tmp_path, nprocs):
    """A disc thrown at 200 m/s onto a soft floor (ks = 1: the overlap it needs
    to stop, v sqrt(m/k) r = 25 r, is far beyond its radius) goes through it:
    one clear error naming the disc and the cure, not a disc that leaves the
    box unnoticed (on 2 ranks as well: the disc's rank reports it).  With a
    stiff floor (ks = 5e5: overlap 0.25 r) the same throw bounces."""
    x = [[-2.5, 1.0], [2.5, 5.0]]       # the second disc on the other rank, at rest
    write_data(tmp_path / "two.data", x, [R, R], box=(-5.0, 5.0, 0.0, 10.0),
               vel=[[0.0, -200.0, 0.0], [0.0, 0.0, 0.0]])
    deck = deck_header(boundary="f f p") + ("read_data two.data\npair_style zero 1.0\n"
                                            "pair_coeff * *\nfix nve all icedem/nve\n"
                                            f"timestep {DT}\n")
    rc, out = run_lmp(deck + "fix w all icedem/wall ks 1 gamma 0 yplane 0.1 NULL\nrun 200\n",
                      tmp_path, nprocs=nprocs, check=False)
    err = lammps_error(out)
    assert rc != 0 and err is not None
    assert "disc 1 at (-2.5, " in err and "is behind the yplane wall" in err, err
    assert "smaller time step" in err
    rc, out = run_lmp(deck + "fix w all icedem/wall ks 5e5 gamma 0 yplane 0.1 NULL\nrun 200\n",
                      tmp_path, nprocs=nprocs, check=False)
    assert rc == 0 and lammps_error(out) is None


def test_error_3d_and_atom_style(tmp_path):
    deck3 = """dimension 3
atom_style sphere
region b block 0 1 0 1 0 1
create_box 1 b
fix w all icedem/wall ks 1 gamma 1 yplane 0 NULL
"""
    rc, out = run_lmp(deck3, tmp_path / "d3", check=False)
    assert rc != 0 and "requires a 2d simulation" in lammps_error(out)
    deck_at = """dimension 2
atom_style atomic
region b block 0 1 0 1 -0.5 0.5
create_box 1 b
fix w all icedem/wall ks 1 gamma 1 yplane 0 NULL
"""
    rc, out = run_lmp(deck_at, tmp_path / "at", check=False)
    assert rc != 0 and "requires atom attributes radius, omega and torque" in lammps_error(out)


def test_history_forgotten_outside_the_group(tmp_path):
    """A disc that leaves the fix group for one step (dynamic group, e.g. off
    a friction patch) comes back with a fresh tangential spring: the wall's
    tangential force restarts from ~0 instead of the stale spring force."""
    L = _open(tmp_path, [[0.0, R * 0.96]])
    L.commands_string(_gravity(0.0) + f"""
variable on atom step!=2001
group wet dynamic all var on every 1
fix floor wet icedem/wall ks {KS} gamma 2.0 friction {MU} {KT} yplane 0.0 NULL
fix push all addforce 2.0 0.0 0.0
run 2000
""")
    fx_before = fix_vector(L, "floor", 0)     # x force on the wall = friction load
    L.command("run 2")                    # step 2001: out of the group; 2002: back
    fx_after = fix_vector(L, "floor", 0)
    L.close()
    # rolling without slipping under a push F at the centre: friction F/3
    assert abs(fx_before) == pytest.approx(2.0 / 3.0, rel=0.05)
    assert abs(fx_after) < 0.05 * abs(fx_before)


# ---- plane: the region plane's forces without the region ------------------------

def _slope_deck(style, tmp_path, tag):
    """Three bonded discs and two loose ones dropped on a sloping bed with
    friction: the bed as a region plane or as the fix's own plane."""
    x = [[-1.0, 2.0], [0.0, 2.2], [1.0, 2.1], [-2.5, 1.2], [2.0, 1.6]]
    write_data(tmp_path / "slope.data", x, [R] * 5, bonds=[(1, 2), (2, 3)],
               box=(-5.0, 5.0, -3.0, 10.0), vel=[[0.3, 0.0, 0.0]] * 5)
    bed = ("region bed plane 0.0 0.5 0.0 -0.3 0.95 0.0 side in\n"
           f"fix bed all icedem/wall ks {KS} gamma 5.0 friction {MU} {KT} {GT} region bed\n"
           if style == "region" else
           f"fix bed all icedem/wall ks {KS} gamma 5.0 friction {MU} {KT} {GT} "
           "plane 0.0 0.5 -0.3 0.95\n")
    return (deck_header(boundary="f f p", cutoff=3.0) + "read_data slope.data\n"
            f"set group all density/disc {RHO}\n"
            "pair_style icedem/contact\npair_coeff * * 100.0 0.2\n"
            + BEAM.format(smu=5.0, bmu=0.5)
            + f"fix nve all icedem/nve\nfix g all gravity {G} vector 0 -1 0\n" + bed
            + f"timestep {DT}\nneighbor 0.3 bin\nneigh_modify every 1 delay 0 check yes\n"
            "thermo_style custom step ke f_bed f_bed[1] f_bed[2] f_bed[3] f_bed[6]\n"
            "thermo_modify format float %.17g\nthermo 500\n"
            f"dump d all custom 500 dump.{tag} id x y vx vy omegaz fx fy tqz\n"
            "dump_modify d format float %.17g sort id\nrun 6000\n")


def test_plane_equals_region_plane_bit_for_bit(tmp_path):
    outs = {}
    for style in ("region", "plane"):
        _, out = run_lmp(_slope_deck(style, tmp_path, style), tmp_path, name=f"in.{style}")
        outs[style] = out
    rows = {k: [ln for ln in thermo_lines(v) if not ln.startswith("Step")] for k, v in outs.items()}
    assert rows["plane"] == rows["region"]
    assert (tmp_path / "dump.plane").read_text() == (tmp_path / "dump.region").read_text()
    # the discs reached the bed, slid on it with friction and dissipated energy
    last = [float(v) for v in rows["plane"][-1].split()]
    assert last[6] >= 2 and last[5] > 0.0
