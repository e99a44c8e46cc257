# SPDX-License-Identifier: GPL-2.0-or-later
"""fix icedem/wall polyline: a bed y = b(x) through N points (the ice above).

Geometry: a disc touches segment j where its centre projects inside the
segment at a distance 0 <= h < r; it touches a vertex only where the vertex
is a bump (convex) and the centre lies in the vertex's own region.  The
force of each contact is the wall law of test_wall.py (ks eps / r along the
normal, eps = (h - r) / r, + damping and friction).  The closed forms below
follow from that geometry, independently of the C++ code.
"""

import math
import re

import numpy as np
import pytest

from icedem_testlib import (deck_header, fix_vector, lammps, lammps_error, open_discs, run_lmp,
                            sorted_atoms, thermo_lines, write_data)

R = 0.5
RHO = 1.0
MASS = RHO * math.pi * R * R
KS = 100.0
G = 9.81
DT = 1e-4
KT, GT = 400.0, 30.0
BEAM = "bond_style icedem/beam\nbond_coeff 1 1.0e4 1.0e3 5.0 0.5 1e30\n"


def _poly(pts):
    return f"polyline {len(pts)} " + " ".join(f"{float(a)!r} {float(b)!r}" for a, b in pts)


def _open(tmp_path, x, vel=None, bonds=(), box=(-12.0, 12.0, -8.0, 8.0)):
    tmp_path.mkdir(parents=True, exist_ok=True)
    return open_discs(tmp_path, x, R, RHO, BEAM, DT, vel=vel, bonds=bonds, box=box,
                      data="poly.data")


def _law(c, p):
    """Force of the wall law on a disc at c from its nearest wall point p (no velocity)."""
    d = np.asarray(c, float) - np.asarray(p, float)
    h = np.linalg.norm(d)
    if h >= R:
        return np.zeros(2)
    return KS * (R - h) / R ** 2 * d / h


def _foot(c, a, b):
    """Nearest point of the line through a, b to c."""
    a, b, c = (np.asarray(v, float) for v in (a, b, c))
    t = (b - a) / np.linalg.norm(b - a)
    return a + ((c - a) @ t) * t


# ---- one segment: the slope ---------------------------------------------------------

THETA = math.atan(0.3)
# a 20 m slope of tan = 0.3 between two flat stretches
SLOPE = [(-20.0, 3.0), (-10.0, 3.0), (10.0, -3.0), (20.0, -3.0)]


def _on_slope(tmp_path, n, s0=-2.0, mu=None):
    t = np.array([math.cos(THETA), -math.sin(THETA)])
    nrm = np.array([math.sin(THETA), math.cos(THETA)])
    delta = MASS * G * math.cos(THETA) * R * R / KS
    p0 = np.array([0.0, 0.0])               # (0, 0) lies on the slope segment
    x = p0 + np.outer(s0 + 2.0 * R * np.arange(n), t) + (R - delta) * nrm
    bonds = [(k + 1, k + 2) for k in range(n - 1)]
    L = _open(tmp_path, x, bonds=bonds)
    fr = "" if mu is None else f"friction {mu} {KT} {GT} "
    L.commands_string(f"fix g all gravity {G} vector 0 -1 0\n"
                      f"fix w all icedem/wall ks {KS} gamma 10.0 {fr}{_poly(SLOPE)}\n")
    return L, t, nrm


def _com(L, t):
    m = sorted_atoms(L, "rmass")
    return (m @ sorted_atoms(L, "x") @ t) / m.sum(), (m @ sorted_atoms(L, "v") @ t) / m.sum()


def test_slope_normal_force(tmp_path):
    """A free disc on the frictionless slope: it slides down the segment with
    a = g sin(theta), and once the normal oscillation is damped (gamma 10,
    zeta = 0.28: e^-zeta w0 t ~ 1e-17 at 1 s) the wall pushes it with exactly
    m g cos(theta) along the segment's normal, nothing along it."""
    L, t, nrm = _on_slope(tmp_path, 1)
    L.command("run 2000")
    _, v1 = _com(L, t)
    L.command("run 8000")
    _, v2 = _com(L, t)
    fw = -np.array([fix_vector(L, "w", 0), fix_vector(L, "w", 1)])       # force on the disc
    assert fw @ nrm == pytest.approx(MASS * G * math.cos(THETA), rel=1e-6)
    assert abs(fw @ t) < 1e-9 * MASS * G
    assert (v2 - v1) / 0.8 == pytest.approx(G * math.sin(THETA), rel=1e-6)
    assert fix_vector(L, "w", 5) == 1.0
    L.close()


def test_slope_sticks_above_tan(tmp_path):
    """mu = 0.5 > tan(theta) = 0.3: a two-disc beam cluster stays put on the
    slope segment (< 1 mm in the second second; sliding would go 0.1 m even
    at the kinetic rate) and the wall holds its whole weight."""
    L, t, nrm = _on_slope(tmp_path, 2, mu=0.5)
    L.command("run 10000")
    s1, _ = _com(L, t)
    L.command("run 10000")
    s2, v2 = _com(L, t)
    assert abs(s2 - s1) < 1e-3 and abs(v2) < 1e-3
    fw = -np.array([fix_vector(L, "w", 0), fix_vector(L, "w", 1)])
    np.testing.assert_allclose(fw, [0.0, 2 * MASS * G], atol=5e-3 * 2 * MASS * G)
    assert fw @ nrm == pytest.approx(2 * MASS * G * math.cos(THETA), rel=1e-3)
    L.close()


def test_slope_slides_below_tan(tmp_path):
    """mu = 0.2 < tan(theta) = 0.3: the cluster slides with
    a = g (sin - mu cos) (= 0.940), measured from 0.3 s to 1.3 s, within 2 %."""
    mu = 0.2
    L, t, _ = _on_slope(tmp_path, 2, mu=mu)
    L.command("run 3000")
    _, v1 = _com(L, t)
    L.command("run 10000")
    _, v2 = _com(L, t)
    assert (v2 - v1) / 1.0 == pytest.approx(
        G * (math.sin(THETA) - mu * math.cos(THETA)), rel=0.02)
    L.close()


# ---- vertices ------------------------------------------------------------------------

def _forces_run0(tmp_path, x, wall, extra=""):
    L = _open(tmp_path, x)
    L.commands_string(f"fix w all icedem/wall ks {KS} gamma 10.0 {extra}{wall}\nrun 0\n")
    f = sorted_atoms(L, "f")
    nc = fix_vector(L, "w", 5)
    e = L.extract_fix("w", 0, 0)
    L.close()
    return f, nc, e


def test_convex_vertex(tmp_path):
    """A bump at (0, 1): a disc whose centre is in the vertex's region (beyond
    the end of the left segment, before the start of the right one) is pushed
    along vertex -> centre by ks (r - d) / r^2, one contact; discs over the
    segments near it get the segment's normal force."""
    pts = [(-5.0, 0.0), (0.0, 1.0), (5.0, 0.0)]
    c = np.array([[0.05, 1.45], [-0.6, 1.30], [0.7, 1.25]])
    f, nc, e = _forces_run0(tmp_path, c, _poly(pts))
    V = np.array(pts[1])
    ref = [_law(c[0], V), _law(c[1], _foot(c[1], pts[0], pts[1])),
           _law(c[2], _foot(c[2], pts[1], pts[2]))]
    np.testing.assert_allclose(f, ref, rtol=1e-12, atol=1e-12 * KS)
    assert min(np.linalg.norm(v) for v in ref) > 0.05 * KS / R and nc == 3.0
    d = np.linalg.norm(c[0] - V)
    eps = [(np.linalg.norm(c[k] - p) - R) / R for k, p in
           ((0, V), (1, _foot(c[1], pts[0], pts[1])), (2, _foot(c[2], pts[1], pts[2])))]
    assert e == pytest.approx(sum(0.5 * KS * v * v for v in eps), rel=1e-12)
    # the vertex force points from the vertex to the centre, not along a normal
    u = c[0] - V
    assert ref[0][0] * u[1] - ref[0][1] * u[0] == pytest.approx(0.0, abs=1e-12) and d < R


def test_valley_vertex(tmp_path):
    """A valley at (0, 0): a disc in it touches both segments, the force is
    the sum of the two segment forces (two contacts); no vertex force."""
    pts = [(-5.0, 1.0), (0.0, 0.0), (5.0, 1.0)]
    c = np.array([[0.02, 0.45]])        # projects inside both segments
    f, nc, _ = _forces_run0(tmp_path, c, _poly(pts))
    ref = _law(c[0], _foot(c[0], pts[0], pts[1])) + _law(c[0], _foot(c[0], pts[1], pts[2]))
    np.testing.assert_allclose(f[0], ref, rtol=1e-12)
    assert nc == 2.0 and ref[1] > 0.1 * KS / R


def test_steep_segment(tmp_path):
    """On a 45-degree segment a disc 1.2 r above the bed (vertically) is 0.85 r
    from it: in contact (the quick test of the discs inside the ice skips only
    those higher than r sqrt(1 + slope^2) above the bed); one 1.5 r above is not."""
    pts = [(-5.0, -5.0), (5.0, 5.0), (10.0, 5.0)]
    c = np.array([[0.0, 1.2 * R], [-2.0, -2.0 + 1.5 * R]])
    f, nc, _ = _forces_run0(tmp_path, c, _poly(pts))
    np.testing.assert_allclose(f[0], _law(c[0], _foot(c[0], pts[0], pts[1])), rtol=1e-12)
    assert np.linalg.norm(f[0]) > 0.1 * KS / R and nc == 1.0 and not f[1].any()


def test_collinear_vertex_equals_plane(tmp_path):
    """Collinear segments (slope 0.3 through (0, 0), vertex at x = 0) against
    the plane through (0, 0) with normal (-0.3, 1): the same forces to 1e-12
    for discs straddling the vertex, and the same trajectory of a disc
    sliding and bouncing across it (1e-9 after 0.5 s; frictionless: the
    friction history is per segment, so a disc rolling over a vertex starts a
    fresh tangential spring there, as on region sub-walls)."""
    pts = [(-10.0, -3.0), (0.0, 0.0), (10.0, 3.0)]
    nrm = np.array([-0.3, 1.0]) / math.hypot(0.3, 1.0)
    s = np.linspace(-0.4, 0.4, 9)
    c = np.c_[s, 0.3 * s] + np.outer(np.linspace(0.3, 0.49, 9), nrm)
    fp, ncp, ep = _forces_run0(tmp_path / "p", c, _poly(pts))
    fq, ncq, eq = _forces_run0(tmp_path / "q", c, "plane 0.0 0.0 -0.3 1.0")
    np.testing.assert_allclose(fp, fq, rtol=1e-12, atol=1e-12 * KS)
    assert ncp == ncq == 9.0 and ep == pytest.approx(eq, rel=1e-12)
    traj = {}
    for name, wall in (("p", _poly(pts)), ("q", "plane 0.0 0.0 -0.3 1.0")):
        L = _open(tmp_path / name, [[0.8, 0.3 * 0.8 + 0.48 / nrm[1]]], vel=[[-1.5, 0.2, 0.0]])
        L.commands_string(f"fix g all gravity {G} vector 0 -1 0\n"
                          f"fix w all icedem/wall ks {KS} gamma 2.0 {wall}\n"
                          "run 5000\n")
        traj[name] = np.r_[sorted_atoms(L, "x")[0], sorted_atoms(L, "v")[0],
                           sorted_atoms(L, "omega", 3)[0, 2]]
        L.close()
    assert traj["p"][0] < -0.1            # it crossed the vertex
    np.testing.assert_allclose(traj["p"], traj["q"], rtol=1e-9, atol=1e-12)


def _reference_forces(c, pts):
    """The polyline rules by brute force over every segment and vertex (no bins)."""
    p = np.asarray(pts, float)
    t = np.diff(p, axis=0)
    t /= np.linalg.norm(t, axis=1)[:, None]
    nrm = np.c_[-t[:, 1], t[:, 0]]
    ns = len(t)
    f = np.zeros((len(c), 2))
    nc = 0
    for i, ci in enumerate(c):
        for j in range(ns):
            if j > 0 and not (ci - p[j]) @ t[j] >= 0.0:
                continue
            if j < ns - 1 and not (ci - p[j + 1]) @ t[j] < 0.0:
                continue
            h = (ci - p[j]) @ nrm[j]
            if 0.0 < h < R:
                f[i] += KS * (R - h) / R ** 2 * nrm[j]
                nc += 1
        for k in range(1, ns):
            if t[k - 1, 0] * t[k, 1] - t[k - 1, 1] * t[k, 0] >= 0.0:
                continue                                  # not a bump
            u = ci - p[k]
            if u @ t[k - 1] >= 0.0 and u @ t[k] < 0.0 and np.linalg.norm(u) < R:
                f[i] += _law(ci, p[k])
                nc += 1
    return f, nc


def test_many_segments_against_brute_force(tmp_path):
    """A wavy bed of 121 points, segments mostly shorter than the discs (several
    within reach of one disc), and 300 discs at random above it,
    also beyond both ends (the rays): the forces of the fix (bin table, quick
    skip) equal the rules evaluated over every segment and vertex, to 1e-11
    (measured: 606 contacts, the same count)."""
    rng = np.random.default_rng(7)
    xs = np.sort(np.r_[-6.0, 6.0, rng.uniform(-6.0, 6.0, 119)])
    pts = np.c_[xs, 0.6 * np.sin(1.7 * xs) + 0.15 * rng.standard_normal(len(xs))]
    cx = rng.uniform(-8.0, 8.0, 300)
    from icedem.scene import polyline_profile
    c = np.c_[cx, polyline_profile(pts)(cx) + rng.uniform(0.02 * R, 1.5 * R, 300)]
    ref, nref = _reference_forces(c, pts)
    f, nc, _ = _forces_run0(tmp_path, c, _poly(pts))
    assert nc == nref and nref > 500
    np.testing.assert_allclose(f, ref, rtol=1e-11, atol=1e-11 * KS)


# ---- errors ---------------------------------------------------------------------------

ERRORS = {
    "one_point": ("polyline 1 0 0", r"needs N >= 2 points \(got N = 1\)"),
    "no_n": ("polyline", r"polyline needs N"),
    "n_not_int": ("polyline two 0 0 1 0", r"polyline needs N"),
    "not_increasing": ("polyline 3 -1 0 1 0 1 0.5",
                       r"x must increase strictly: point 3 has x = 1 after x = 1"),
    "decreasing": ("polyline 2 1 0 -1 0", r"point 2 has x = -1 after x = 1"),
    "not_number": ("polyline 2 -1 0 abc 0", r"x of point 2 is 'abc', not a number"),
    "too_few": ("polyline 3 -1 0 1 0", r"N = 3 needs 6 numbers X1 Y1 ... XN YN after N \(got 4\)"),
    "too_many": ("polyline 2 -1 0 1 0 2", r"N = 2 needs 4 numbers after N, but 5 follow"),
    "move": ("polyline 2 -1 0 1 0 move 0 1", r"keyword move is for xplane and yplane"),
    # the disc at (0, 1) below the bump's flank: b(0) = 1.5
    "behind": ("polyline 3 -4 0 0.5 2 4 0", r"disc 1 starts behind the polyline wall"),
}


@pytest.mark.parametrize("name", sorted(ERRORS))
def test_errors(tmp_path, name):
    style, pattern = ERRORS[name]
    write_data(tmp_path / "one.data", [[0.0, 1.0]], [R], box=(-5.0, 5.0, -1.0, 10.0))
    deck = deck_header(boundary="f f p") + ("read_data one.data\n"
                                            f"fix w all icedem/wall ks 1 gamma 1 {style}\nrun 0\n")
    rc, out = run_lmp(deck, tmp_path, check=False)
    err = lammps_error(out)
    assert rc != 0 and err is not None
    assert re.search(pattern, err), err


@pytest.mark.parametrize("nprocs", [1, 2])
def test_error_disc_through_polyline(tmp_path, nprocs):
    """A disc thrown at 200 m/s onto a soft polyline bed goes through it: the
    'behind the polyline wall' error during the run, on the disc's rank."""
    x = [[-2.5, 1.0], [2.5, 5.0]]
    write_data(tmp_path / "two.data", x, [R, R], box=(-5.0, 5.0, -1.0, 10.0),
               vel=[[0.0, -200.0, 0.0], [0.0, 0.0, 0.0]])
    deck = deck_header(boundary="f f p") + ("read_data two.data\npair_style zero 1.0\n"
                                            "pair_coeff * *\nfix nve all icedem/nve\n"
                                            f"timestep {DT}\nfix w all icedem/wall ks 1 gamma 0 "
                                            "polyline 3 -5 0 0 0.2 5 0\nrun 200\n")
    rc, out = run_lmp(deck, tmp_path, nprocs=nprocs, check=False)
    err = lammps_error(out)
    assert rc != 0 and err is not None
    assert "disc 1 at (-2.5" in err and "is behind the polyline wall" in err, err


# ---- parallel, restart, data files -------------------------------------------------

# a bed with a valley, a bump and a short segment between two kinks
BUMPY = [(-4.0, 0.8), (-2.0, 0.0), (-0.5, 0.3), (0.2, 0.25), (1.5, 0.9), (4.0, 0.1)]


def _pile_data(path, n=24, seed=4):
    rng = np.random.default_rng(seed)
    x = np.array([[-3.0 + 1.05 * (k % 6) + 0.1 * rng.random(), 1.6 + 1.1 * (k // 6)]
                  for k in range(n)])
    vel = np.c_[rng.normal(0, 0.5, (n, 2)), rng.normal(0, 1.0, n)]
    write_data(path, x, np.full(n, R), bonds=[(1, 2), (2, 3), (7, 8)],
               box=(-4.0, 4.0, -0.5, 8.0), vel=vel)


def _pile_deck(data, fmt="%20.15g"):
    return deck_header(boundary="f f p", cutoff=3.0) + f"""read_data {data}
set group all density/disc {RHO}
pair_style icedem/contact
pair_coeff * * {KS} 5.0
{BEAM}fix nve all icedem/nve
fix g all gravity {G} vector 0 -1 0
fix bed all icedem/wall ks {KS} gamma 10.0 friction 0.5 {KT} {GT} {_poly(BUMPY)}
fix sides all icedem/wall ks {KS} gamma 10.0 xplane -4.0 4.0
fix_modify bed energy yes
timestep 5e-4
neighbor 0.3 bin
neigh_modify every 20 delay 0 check no
atom_modify sort 0 0.0
thermo_style custom step pe ke f_bed f_bed[1] f_bed[2] f_bed[3] f_bed[6]
thermo_modify format float {fmt}
thermo 200
"""


def test_one_vs_two_ranks(tmp_path):
    """The pile settling into the bumpy bed with friction: thermo to 10 digits
    the same on 1 and 2 ranks; the bed carries the weight (24 m g = 185 less
    what the side walls take) at many contacts."""
    _pile_data(tmp_path / "pile.data")
    deck = _pile_deck("../pile.data", fmt="%.10g") + "run 4000\n"
    outs = {}
    for n in (1, 2):
        _, outs[n] = run_lmp(deck, tmp_path / f"np{n}", nprocs=n, timeout=300)
    l1, l2 = thermo_lines(outs[1]), thermo_lines(outs[2])
    assert len(l1) == 1 + 4000 // 200 + 1 and l1 == l2
    last = [float(v) for v in l1[-1].split()]
    assert -last[5] > 0.5 * 24 * MASS * G and last[7] >= 6


@pytest.mark.parametrize("nprocs", [1, 2])
def test_restart_continues_friction_history(tmp_path, nprocs):
    """Restart at step 2000 of the pile on the bumpy bed: the polyline's
    friction history is per-atom restart data, the thermo continues as in the
    continuous run (on 2 ranks the dissipation column, a per-rank sum, to
    1e-13)."""
    _pile_data(tmp_path / "pile.data")
    head = _pile_deck("pile.data")
    tail = head.split("fix nve all icedem/nve\n", 1)[1]
    _, out_a = run_lmp(head + "run 4000\n", tmp_path, name="in.A", timeout=300, nprocs=nprocs)
    run_lmp(head + "run 2000\nwrite_restart mid.rst\n", tmp_path, name="in.B1", timeout=300,
            nprocs=nprocs)
    deck_b2 = ("read_restart mid.rst\ncompute_modify thermo_temp extra/dof 2\n"
               "fix nve all icedem/nve\n" + tail + "run 2000\n")
    _, out_b2 = run_lmp(deck_b2, tmp_path, name="in.B2", timeout=300, nprocs=nprocs)
    la, lb = thermo_lines(out_a), thermo_lines(out_b2)
    k = la.index(next(s for s in la if s.split()[0] == "2000"))
    cols = la[0].split()
    kd = cols.index("f_bed[3]")
    ta, tb = [s.split() for s in la[k:]], [s.split() for s in lb[1:]]
    assert len(ta) == len(tb) == 11
    for ra, rb in zip(ta, tb):
        if nprocs == 1:
            assert ra == rb
        else:
            assert ra[:kd] + ra[kd + 1:] == rb[:kd] + rb[kd + 1:]
            assert float(rb[kd]) == pytest.approx(float(ra[kd]), rel=1e-13)
    # the history matters: sticking contacts hold tangential spring energy
    # (the wall energy with friction exceeds the normal part; checked below)
    assert float(la[-1].split()[cols.index("f_bed")]) > 0.0


def test_write_data_forgets_history(tmp_path):
    """As documented: a data file does not keep the friction history.  The
    cluster held by friction on the slope stores tangential spring energy
    (1/2 kt xi^2) in the wall's energy; after write_data / read_data the
    springs start unstretched: the energy is the normal part alone, the
    same as a frictionless wall's at those positions."""
    L, _, _ = _on_slope(tmp_path, 2, mu=0.5)
    L.command("run 5000")
    e_hist = L.extract_fix("w", 0, 0)
    L.command("write_data mid.data")
    L.close()
    e = {}
    for fr in ("friction 0.5 400.0 30.0 ", ""):
        L = lammps()
        L.command(f"shell cd {tmp_path}")
        L.commands_string(deck_header(boundary="f f p", cutoff=3.0)
                          + "pair_style zero 1.0\nbond_style icedem/beam\n"
                          "read_data mid.data fix ICEDEM_BEAM_HISTORY NULL IcedemBeams\n"
                          + f"fix w all icedem/wall ks {KS} gamma 10.0 {fr}"
                          f"{_poly(SLOPE)}\nrun 0\n")
        e[fr != ""] = L.extract_fix("w", 0, 0)
        L.close()
    # the tangential springs hold F = 2 m g sin(theta) = 4.4: their energy
    # ft1^2 / 2kt + ft2^2 / 2kt lies between F^2 / 4kt (equal shares) and
    # F^2 / 2kt (one disc holds all); measured 1.08 x the lower bound
    F = 2 * MASS * G * math.sin(THETA)
    assert F * F / (4 * KT) * (1 - 1e-3) < e_hist - e[False] < F * F / (2 * KT)
    assert e[True] == pytest.approx(e[False], rel=1e-12)
