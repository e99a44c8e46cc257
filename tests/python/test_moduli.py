"""Elastic moduli of periodic beam lattices (issue 4, doc/model.md sections 6-7).

- periodic Delaunay + C rule (lattice.delaunay_beams_periodic)
- affinely deformed lattice: LAMMPS beam energy / area == Eq. 8 within 1 %,
  == the exact affine energy of the real beam orientations within 1e-8
- measured (non-affine, damped-dynamics) moduli == the linear sparse solve,
  reproducible, 1 vs 2 ranks, calibration to a target within 2 %
"""

import json

import numpy as np
import pytest

from icedem import elastic as E
from icedem.calibrate import CalibrationError, calibrate, save_calibration
from icedem.lattice import delaunay_beams, delaunay_beams_periodic, random_disc_packing
from icedem.moduli import beams_from_moduli, moduli_from_beams
from icedem_testlib import deck_header, lammps

KS, KB = 1.0, 0.3


@pytest.fixture(scope="module")
def big_packing():
    # >= 2000 discs, diameters 0.5-2 m uniform, relaxed periodic random packing
    return random_disc_packing(2000, seed=3, steps=1000)


@pytest.fixture(scope="module")
def small_lattice():
    return E.make_periodic_lattice(250, 1.2, seed=11, steps=800)


# ---------------------------------------------------------------------------
# periodic Delaunay
# ---------------------------------------------------------------------------

def test_periodic_delaunay_topology_and_translation():
    rng = np.random.default_rng(4)
    L = (0.0, 20.0, 0.0, 15.0)
    x = rng.uniform(0, 1, (300, 2)) * [20.0, 15.0]
    r = np.full(300, 0.4)
    b = delaunay_beams_periodic(x, r, 2.0, L)
    # a triangulation of the torus: V - E + F = 0 with F = 2V  ->  E = 3V exactly
    assert len(b.edges) == 3 * len(x)
    # beam vectors are minimum images
    d = x[b.edges[:, 1]] + b.edge_shift * [20.0, 15.0] - x[b.edges[:, 0]]
    assert np.all(np.abs(d) < [10.0, 7.5])
    # translating all points (and wrapping) gives the same periodic triangulation
    xs = np.mod(x + [7.3, -4.1], [20.0, 15.0])
    b2 = delaunay_beams_periodic(xs, r, 2.0, L)
    assert np.array_equal(b.edges, b2.edges)
    # away from the boundary it is the ordinary Delaunay triangulation
    inner = np.all((x > 4.0) & (x < [16.0, 11.0]), axis=1)
    ref = delaunay_beams(x, r, 2.0).edges
    keep_ref = ref[inner[ref].all(axis=1)]
    keep_per = b.edges[inner[b.edges].all(axis=1) & np.all(b.edge_shift == 0, axis=1)]
    assert len(keep_ref) > 150
    assert {tuple(e) for e in keep_ref} == {tuple(e) for e in keep_per}
    # C filter
    dist = np.hypot(*d.T)
    bc = delaunay_beams_periodic(x, r, 1.3, L)
    assert len(bc.pairs) == int(np.sum(dist <= 1.3 * 0.8))
    with pytest.raises(ValueError, match="C = 0.9 < 1"):
        delaunay_beams_periodic(x, r, 0.9, L)
    with pytest.raises(ValueError, match="too small|half the box"):
        delaunay_beams_periodic(x[:5] * 0.1, r[:5], 1.5, (0, 2.0, 0, 1.5))


def test_random_packing_deterministic_and_dense():
    x1, r1, b1 = random_disc_packing(200, seed=7, steps=400)
    x2, r2, b2 = random_disc_packing(200, seed=7, steps=400)
    assert np.array_equal(x1, x2) and np.array_equal(r1, r2) and b1 == b2
    assert r1.min() >= 0.25 and r1.max() <= 1.0
    lat = E.make_periodic_lattice(0, 1.0, packing=(x1, r1, b1))
    d = lat.d0()
    gap = np.hypot(*d.T) / r1[lat.pairs].sum(axis=1) - 1.0
    assert gap.min() > -0.05           # overlaps relaxed to a few per cent
    assert 3.0 < 2 * len(lat.pairs) / 200 < 6.0


# ---------------------------------------------------------------------------
# affine deformation vs Eq. 8
# ---------------------------------------------------------------------------

DECK_AFFINE = deck_header(boundary="p p p", cutoff="{cut}") + """read_data {data}
set group all density/disc 1.0
bond_style icedem/beam break no
bond_coeff 1 {ks} {kb} 0.0 0.0 1.0
compute p all pressure NULL virial
thermo_style custom step ebond c_p[1] c_p[2] c_p[4]
run 0
"""

STRAINS = {  # name: (F, disc rotation phi = affine local rotation)
    "pure_shear": (np.array([[1 + 2e-4, 0.0], [0.0, 1 - 2e-4]]), 0.0),
    "uniaxial": (np.array([[1 + 2e-4, 0.0], [0.0, 1.0]]), 0.0),
    "isotropic": (np.array([[1 + 2e-4, 0.0], [0.0, 1 + 2e-4]]), 0.0),
    "simple_shear": (np.array([[1.0, 2e-4], [0.0, 1.0]]), -1e-4),
}


@pytest.mark.parametrize("ks,kb", [(KS, KB), (1.0, 0.0)])
def test_affine_energy_matches_eq8(tmp_path, big_packing, ks, kb):
    lat = E.make_periodic_lattice(0, 1.2, packing=big_packing)
    assert len(lat.x) >= 2000
    E.write_lattice_data(tmp_path / "data.lat", lat)
    A = lat.area
    d0 = lat.d0()
    _, _, mu, lam = moduli_from_beams(ks, kb, lat.rho_b)
    Caff = E.affine_stiffness(d0, A, ks, kb)
    m2, m4 = E.orientation_moments(d0)
    L = lammps()
    try:
        L.command(f"shell cd {tmp_path}")
        L.commands_string(DECK_AFFINE.format(cut=1.2 * lat.longest_beam(), data="data.lat",
                                             ks=ks, kb=kb))
        assert abs(L.get_thermo("ebond")) < 1e-20        # stress-free reference
        xlo, xhi, ylo, yhi = lat.box
        lx, ly = xhi - xlo, yhi - ylo
        for name, (F, phi) in STRAINS.items():
            e = 0.5 * (F + F.T) - np.eye(2)
            # map box and discs affinely: box about its centre, tilt for shear
            cx, cy = 0.5 * (xlo + xhi), 0.5 * (ylo + yhi)
            nx, ny = float(F[0, 0] * lx), float(F[1, 1] * ly)
            L.command(f"change_box all x final {cx - nx / 2!r} {cx + nx / 2!r} "
                      f"y final {cy - ny / 2!r} {cy + ny / 2!r} xy final {float(F[0, 1]) * ny!r} "
                      "remap units box")
            L.command(f"set group all quat 0 0 1 {float(np.degrees(phi))!r}")
            L.command("run 0")
            elmp = L.get_thermo("ebond")
            pv = L.numpy.extract_compute("p", 0, 1)    # global vector
            sig = -np.array([pv[0], pv[1], pv[3]])
            # exact affine energy of the real beams (nonlinear beam law)
            eexact = E.affine_energy(d0, F, phi, ks, kb)
            assert elmp == pytest.approx(eexact, rel=1e-8), name
            # Eq. 8 energy density
            tr = np.trace(e)
            w8 = 0.5 * lam * tr ** 2 + mu * np.sum(e * e)
            w = elmp / A
            assert w == pytest.approx(w8, rel=0.01), name
            # what limits the agreement is the orientation fabric: the affine
            # energy of the real orientations (linearised) explains it to 1e-3
            ev = np.array([e[0, 0], e[1, 1], 2 * e[0, 1]])
            wlin = 0.5 * ev @ Caff @ ev
            assert w == pytest.approx(wlin, rel=1e-3), name
            assert abs(wlin / w8 - 1) <= 4 * max(m2, m4) + 1e-3, (name, wlin / w8 - 1, m2, m4)
            # stress units: 2D LAMMPS pressure = virial / area (z extent unused)
            assert np.allclose(sig, Caff @ ev, rtol=0, atol=2e-3 * np.abs(Caff @ ev).max())
            # back to the reference box and rotation
            L.command(f"change_box all x final {xlo!r} {xhi!r} y final {ylo!r} {yhi!r} "
                      "xy final 0.0 remap units box")
            L.command("set group all quat 0 0 1 0.0")
    finally:
        L.close()


def test_affine_stiffness_isotropic_limit():
    # a perfectly isotropic fan of orientations reproduces Eq. 8 exactly
    a = np.linspace(0, np.pi, 36, endpoint=False)
    d0 = np.column_stack([np.cos(a), np.sin(a)])
    C = E.affine_stiffness(d0, 10.0, 2.0, 0.5)
    Y8, nu8, mu8, lam8 = moduli_from_beams(2.0, 0.5, 3.6)
    np.testing.assert_allclose(C, [[lam8 + 2 * mu8, lam8, 0], [lam8, lam8 + 2 * mu8, 0],
                                   [0, 0, mu8]], atol=1e-14)


# ---------------------------------------------------------------------------
# measured moduli, reproducibility, calibration
# ---------------------------------------------------------------------------

def test_measured_equals_linear_solve_and_softer_than_eq8(small_lattice, tmp_path):
    lat = small_lattice
    res = E.measure_moduli(lat, KS, KB, workdir=tmp_path)
    Clin = E.linear_stiffness(lat.x, lat.pairs, lat.shift, lat.box, KS, KB)
    # damped dynamics converge to the linear quasi-static answer; the
    # remaining differences are the beam law's nonlinearity at strain 1e-4
    np.testing.assert_allclose(res["C"], Clin, rtol=0, atol=2e-4 * Clin[0, 0])
    iso = E.isotropic_moduli(Clin)
    assert res["Y"] == pytest.approx(iso["Y"], rel=2e-4)
    assert res["nu"] == pytest.approx(iso["nu"], abs=2e-4)
    Y8, nu8, _, _ = moduli_from_beams(KS, KB, lat.rho_b)
    assert res["Y"] < 0.97 * Y8          # non-affine relaxation softens the lattice
    assert res["nu"] > nu8
    # isotropy: C66 ~ (C11 - C12)/2 within the small lattice's fabric
    assert res["C66"] == pytest.approx(res["C66_iso"], rel=0.05)
    assert max(res["steps"].values()) < 20000


def test_measure_reproducible_and_rank_independent(small_lattice, tmp_path):
    lat = small_lattice
    kw = dict(modes=("xx",), tol=1e-9)
    a = E.measure_moduli(lat, KS, KB, workdir=tmp_path / "a", **kw)
    lat2 = E.make_periodic_lattice(250, 1.2, seed=11, steps=800)   # same seed again
    b = E.measure_moduli(lat2, KS, KB, workdir=tmp_path / "b", **kw)
    assert abs(a["Y"] - b["Y"]) <= 1e-10 * abs(a["Y"])
    assert abs(a["nu"] - b["nu"]) <= 1e-10
    c = E.measure_moduli(lat, KS, KB, workdir=tmp_path / "c", nprocs=2, **kw)
    assert abs(a["Y"] - c["Y"]) <= 1e-8 * abs(a["Y"])
    assert abs(a["nu"] - c["nu"]) <= 1e-8


def test_calibration_converges(small_lattice, tmp_path):
    lat = small_lattice
    Yt, nut = 9.0e9, 0.3
    calls = []

    def measure(ks, kb):
        calls.append((ks, kb))
        return E.measure_moduli(lat, ks, kb, modes=("xx", "yy"), workdir=tmp_path / "m")

    cal = calibrate(Yt, nut, measure, lat.rho_b, tol=0.02)
    assert cal.converged and cal.iterations <= 4 and len(calls) == cal.iterations
    assert abs(cal.Y / Yt - 1) <= 0.02 and abs(cal.nu / nut - 1) <= 0.02
    # the Eq. 8 start was too soft with too high nu; the calibration stiffens
    ks8, kb8 = beams_from_moduli(Yt, nut, lat.rho_b)
    assert cal.history[0][2] < 0.95 * Yt and cal.history[0][3] > nut
    assert cal.ks > ks8 and cal.kb > kb8
    # independent check of the calibrated coefficients with the linear solve
    iso = E.isotropic_moduli(E.linear_stiffness(lat.x, lat.pairs, lat.shift, lat.box,
                                                cal.ks, cal.kb))
    assert abs(iso["Y"] / Yt - 1) <= 0.021 and abs(iso["nu"] / nut - 1) <= 0.021
    save_calibration(cal, tmp_path / "cal.json", tmp_path / "beam.coeff", smu=1.0, bmu=2.0,
                     ecrit=3.0)
    d = json.loads((tmp_path / "cal.json").read_text())
    assert d["ks"] == cal.ks and d["bond_coeff"] == [1, cal.ks, cal.kb, 1.0, 2.0, 3.0]
    line = (tmp_path / "beam.coeff").read_text().splitlines()[-1].split()
    assert line[0] == "bond_coeff" and float(line[2]) == cal.ks and float(line[3]) == cal.kb


def test_calibration_errors():
    def lin(ks, kb):
        return {"Y": 0.8 * ks / 3.0, "nu": 0.36 - 0.5 * kb / ks}   # a toy lattice

    with pytest.raises(ValueError, match="1/3"):
        calibrate(1.0, 0.34, lin, 1.0)
    # nu = 0.33 < 1/3 is allowed by Eq. 8 but this toy lattice reaches it only
    # with kb > 0; nu(kb=0) = 0.36 -> converges.  Targets above 0.36 cannot.
    cal = calibrate(1.0, 0.33, lin, 1.0, tol=1e-3)
    assert abs(cal.nu - 0.33) < 1e-3 * 0.33

    def stiff(ks, kb):
        return {"Y": ks / 3.0, "nu": 0.30 - 0.5 * kb / ks}

    with pytest.raises(CalibrationError, match="kb = 0"):
        calibrate(1.0, 0.32, stiff, 1.0)


def test_example_deck_is_the_package_deck():
    from pathlib import Path
    deck = Path(__file__).resolve().parents[2] / "examples" / "moduli" / "in.moduli"
    assert deck.read_text() == E.MODULI_DECK



def test_example_generator_params_run_the_deck_alone(tmp_path):
    """examples/moduli: make_lattice.py writes data.lattice and params.lattice;
    `lmp -in in.moduli -var mode xx` (no other -var: the deck includes the
    params file) gives the stress of the linear solve; a -var on the command
    line still wins over the file (strain 2e-4 doubles the stress)."""
    import importlib.util
    import re
    import shutil
    from pathlib import Path

    from icedem.runtime import run_deck

    ex = Path(__file__).resolve().parents[2] / "examples" / "moduli"
    spec = importlib.util.spec_from_file_location("moduli_make_lattice", ex / "make_lattice.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    lat, var = gen.main(["--n", "250", "--seed", "11", "--out", str(tmp_path / "data.lattice"),
                         "--params", str(tmp_path / "params.lattice"), "--no-linear"])
    shutil.copy(ex / "in.moduli", tmp_path)
    assert "variable        kb index 0.3" in (tmp_path / "params.lattice").read_text()
    C = E.linear_stiffness(lat.x, lat.pairs, lat.shift, lat.box, KS, 0.3)
    sig = {}
    for strain in (None, "2e-4"):
        args = ["-var", "mode", "xx"] + (["-var", "strain", strain] if strain else [])
        out = run_deck(tmp_path / "in.moduli", tmp_path, args=args, log="none").output
        m = re.search(r"^MODULI xx (\S+) (\S+) (\S+)", out, re.M)
        assert m, out[-2000:]
        sig[strain] = [float(v) for v in m.groups()]
    strain, sxx, syy = sig[None]
    assert strain == 1e-4                            # from params.lattice
    assert sxx == pytest.approx(1e-4 * C[0, 0], rel=2e-4)
    assert syy == pytest.approx(1e-4 * C[1, 0], abs=2e-8 * C[0, 0])
    assert sig["2e-4"][0] == 2e-4                    # the command line wins
    assert sig["2e-4"][1] == pytest.approx(2 * sxx, rel=1e-3)
