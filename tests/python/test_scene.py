# SPDX-License-Identifier: GPL-2.0-or-later
"""The scene layer (icedem.scene), the runner (icedem.runtime.run_deck) and
the log reader (icedem.io.read_log).

- the guarantees of write_data raise on a bad scene (a disc without a beam,
  an under-bonded bed row, an overlapping bonded pair) and pass on the
  output of every generator that writes through it;
- a written file round-trips through LAMMPS read_data (atoms, bonds, exact
  positions and diameters);
- run_deck runs a deck in process, as lmp and under mpirun -np 2, and
  read_log reads its thermo and Loop time lines (as lammps.formats.LogFile
  reads the thermo).
"""

import sys
from pathlib import Path

import numpy as np
import pytest

from icedem import scene as S
from icedem.io import loop_times, read_log
from icedem.runtime import lammps, run_deck

ROOT = Path(__file__).resolve().parents[2]
for sub in ("examples/glacier", "examples/fragmentation", "examples/slope",
            "examples/fracture", "examples/creep"):
    sys.path.insert(0, str(ROOT / sub))

import creeplib  # noqa: E402
import make_block  # noqa: E402
import make_glacier  # noqa: E402
import make_plate  # noqa: E402


def _bench_make_lattice():
    import importlib.util
    spec = importlib.util.spec_from_file_location("bench_make_lattice",
                                                  ROOT / "bench" / "make_lattice.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def _fracture_make_lattice():
    import importlib.util
    spec = importlib.util.spec_from_file_location("fracture_make_lattice",
                                                  ROOT / "examples" / "fracture" / "make_lattice.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def block_scene(nx=12, ny=8, seed=1):
    """A small jittered triangular block, Delaunay + C beams."""
    rng = np.random.default_rng(seed)
    x = S.jitter_square(S.triangular_sites(nx, ny), 0.05, rng)
    r = S.radii_half_nearest(x)
    return x, r, S.join_beams(x, r, 1.2)


# ---------------------------------------------------------------------------
# guarantees raise on bad scenes
# ---------------------------------------------------------------------------

def test_isolated_disc_raises_with_count_and_ids(tmp_path):
    x, r, b = block_scene()
    x = np.vstack([x, [[30.0, 30.0], [40.0, 30.0]]])
    r = np.concatenate([r, [0.5, 0.5]])
    n = len(x)
    with pytest.raises(S.SceneError, match=rf"2 of {n} discs have no beam \(atom IDs {n - 1}, {n}\)"):
        S.write_data(tmp_path / "bad.data", x, r, b)
    assert not (tmp_path / "bad.data").exists()
    st = S.write_data(tmp_path / "ok.data", x, r, b, allow_isolated=True)
    assert list(st["isolated"]) == [n - 2, n - 1]


def test_underbonded_bed_row_raises(tmp_path):
    x, r, b = block_scene(nx=16, ny=10)
    bed = x[:, 1] < 0.5
    # shrink the bed row: the C rule then no longer joins it
    r2 = r.copy()
    r2[bed] *= 0.6
    b2 = S.join_beams(x, r2, 1.2)
    groups = S.edge_groups(x, 0.6, ("bed", "surface"))
    assert np.array_equal(groups["bed"], bed)
    with pytest.raises(S.SceneError, match="boundary 'bed' is under-bonded"):
        S.write_data(tmp_path / "bad.data", x, r2, b2, boundary=groups, allow_isolated=True)
    st = S.write_data(tmp_path / "ok.data", x, r, b, boundary=groups)
    zb, nb = st["z_boundary"]["bed"]
    assert nb == 16 and zb >= S.MIN_BOUNDARY_RATIO * st["z_interior"]


def test_old_glacier_bed_row_raises_new_one_passes(tmp_path):
    """make_glacier.py's first bed row (jittered, radii clipped by the bed) is
    refused; the flat bed row of the scene layer passes."""
    ex = ROOT / "examples" / "glacier"
    surf, bed = make_glacier.read_profile(ex / "surface.txt"), make_glacier.read_profile(ex / "bed.txt")
    args = (surf, bed, 2.5, 0.08, 2015)
    x, r, line, front, s, _ = make_glacier.build(*args, length=100.0, flat_walls=False)
    b = S.join_beams(x, r, 1.2)
    groups = make_glacier.boundary_groups(x, 2.5, s, line, front)
    with pytest.raises(S.SceneError, match="no beam|under-bonded"):
        S.write_data(tmp_path / "old.data", x, r, b, boundary=groups)
    x, r, line, front, s, _ = make_glacier.build(*args, length=100.0)
    b = S.join_beams(x, r, 1.2)
    groups = make_glacier.boundary_groups(x, 2.5, s, line, front)
    st = S.write_data(tmp_path / "new.data", x, r, b, boundary=groups)
    assert st["z"].min() >= 2
    for name, (zb, nb) in st["z_boundary"].items():
        assert zb > 0.65 * st["z_interior"], (name, zb)


def test_overlapping_bonded_pair_raises(tmp_path):
    x, r, b = block_scene()
    i, j = b[0]
    r2 = r.copy()
    r2[i] *= 1.2               # disc i now overlaps its bonded neighbour j
    with pytest.raises(S.SceneError, match=rf"atoms {i + 1} and {j + 1}"):
        S.write_data(tmp_path / "bad.data", x, r2, b)
    S.write_data(tmp_path / "ok.data", x, r2, b, max_overlap=None)


def test_structural_errors(tmp_path):
    x, r, b = block_scene()
    with pytest.raises(S.SceneError, match="to itself"):
        S.check_scene(x, r, np.vstack([b, [[3, 3]]]))
    with pytest.raises(S.SceneError, match="two beams"):
        S.check_scene(x, r, np.vstack([b, b[:1, ::-1]]))
    with pytest.raises(S.SceneError, match="outside"):
        S.check_scene(x, r, np.vstack([b, [[0, len(x)]]]))


def test_periodic_overlap_uses_minimum_image():
    x = np.array([[0.1, 0.0], [9.9, 0.0]])
    r = np.array([0.1, 0.1])
    S.check_scene(x, r, [[0, 1]], box=(0, 10, -5, 5), periodic=(True, False))
    with pytest.raises(S.SceneError, match="overlap"):
        S.check_scene(x, np.array([0.2, 0.2]), [[0, 1]], box=(0, 10, -5, 5),
                      periodic=(True, False))


# ---------------------------------------------------------------------------
# cuts and joins
# ---------------------------------------------------------------------------

def test_cuts_and_joins():
    x = S.triangular_sites(20, 16, a=1.0, shift=(0.5, 0.5))
    assert np.allclose(x[:2], [[0.5, 0.5 * S.SQRT3_2], [1.5, 0.5 * S.SQRT3_2]])
    col = S.triangular_sites(3, 2, order="columns")
    assert np.allclose(col[1], [0.5, S.SQRT3_2])
    keep = S.cut_rectangle(x, 2, 10, 0, 5)
    assert np.all(x[keep, 0] >= 2) and np.all(x[keep, 0] <= 10) and np.all(x[keep, 1] <= 5)
    keep = S.cut_notch(x, 20.0, 4.0, 5.0, 2.0)
    gone = x[~keep]
    assert len(gone) and np.all(gone[:, 0] > 16) and np.all(np.abs(gone[:, 1] - 5) < 1)
    # glacier between a sloping bed and a surface given as points
    bed = lambda u: 0.1 * u           # noqa: E731
    surf = [(0, 14.0), (20, 10.0)]
    keep = S.cut_glacier(x, surf, bed, front=15.0)
    xs = x[keep]
    assert np.all(xs[:, 1] >= 0.1 * xs[:, 0]) and np.all(xs[:, 0] <= 15)
    assert np.all(xs[:, 1] <= np.interp(xs[:, 0], [0, 20], [14, 10]))
    g = S.profile_groups(xs, 0.8, surface=surf, bed=bed, front=15.0)
    assert g["bed"].any() and g["surface"].any() and g["front"].any()
    # join the cut scene: every disc bonded, boundaries like a lattice edge
    r = S.radii_half_nearest(xs)
    b = S.join_beams(xs, r, 1.2)
    st = S.check_scene(xs, r, b, boundary=g)
    assert st["z_interior"] > 5.5
    # distance rule = nearest neighbours of the perfect lattice
    bw = S.join_within(x, 1.01)
    assert len(bw) == 3 * 20 * 16 - 2 * 20 - 2 * 16 + 1 and np.all(bw[:, 0] < bw[:, 1])


def test_radii_grow_touch_and_respect_walls():
    rng = np.random.default_rng(3)
    x = S.jitter_square(S.triangular_sites(10, 6, shift=(0.5, 0.5)), 0.08, rng)
    wall = np.minimum(x[:, 0], x[:, 1])
    r = S.radii_grow(x, np.random.default_rng(4), wall=wall)
    assert np.all(r <= wall)
    from scipy.spatial import cKDTree
    p = cKDTree(x).query_pairs(2.0, output_type="ndarray")
    gap = np.hypot(*(x[p[:, 1]] - x[p[:, 0]]).T) - r[p[:, 0]] - r[p[:, 1]]
    assert gap.min() >= 0.0


# ---------------------------------------------------------------------------
# every generator's output passes
# ---------------------------------------------------------------------------

def test_generators_pass(tmp_path):
    make_glacier.main(["--length", "150", "--sea-extent", "100", "-o", str(tmp_path / "g.data"),
                       "--params", str(tmp_path / "g.params"),
                       "--material", str(tmp_path / "g.material")])
    make_plate.main(["--radius", "15", "--out", str(tmp_path / "p.data"),
                     "--params", str(tmp_path / "p.params")])
    make_block.main(["--length", "20", "--height", "6", "--out", str(tmp_path / "b.data"),
                     "--params", str(tmp_path / "b.params")])
    fr = _fracture_make_lattice()
    x, r, bonds = fr.lattice(20, 8, 2026)
    st = fr.write(tmp_path / "bar.data", x, r, bonds)
    assert st["z"].min() >= 2
    bench = _bench_make_lattice()
    L = bench.build(12, 12)
    st = bench.write(tmp_path / "lat.data", L)
    assert np.all(st["z"] == 6)
    lat = creeplib.make_lattice(creeplib.Params(nx=16, ny=10))
    st = creeplib.write_data(tmp_path / "creep.data", lat)
    assert set(st["z_boundary"]) == {"floor", "platen"}
    from icedem import elastic as E
    plat = E.make_periodic_lattice(120, 1.2, seed=5, steps=600)
    E.write_lattice_data(tmp_path / "el.data", plat)
    for f in ("g.data", "p.data", "b.data", "bar.data", "lat.data", "creep.data", "el.data"):
        assert (tmp_path / f).stat().st_size > 0


# ---------------------------------------------------------------------------
# LAMMPS round trip, runner, log reader
# ---------------------------------------------------------------------------

def _read_back(path, boundary="f f p"):
    lmp = lammps()
    try:
        lmp.commands_string(S.deck_header(boundary=boundary, cutoff=3.0) + f"read_data {path}\n")
        n = lmp.get_natoms()
        nb = lmp.extract_global("nbonds")
        ids = np.array(lmp.gather_atoms("id", 0, 1)[:], int)
        xx = np.array(lmp.gather_atoms("x", 1, 3)[:]).reshape(-1, 3)
        rad = np.array(lmp.gather_atoms("radius", 1, 1)[:])
    finally:
        lmp.close()
    o = np.argsort(ids)
    return n, nb, xx[o, :2], rad[o]


def test_write_data_round_trips_through_read_data(tmp_path):
    x, r, b = block_scene(nx=10, ny=6, seed=7)
    vel = np.random.default_rng(1).normal(size=(len(x), 3)) * 1e-3
    types = np.where(x[:, 1] < 0.5, 2, 1)
    S.write_data(tmp_path / "s.data", x, r, b, (-2, 12, -2, 8), vel=vel, types=types)
    n, nb, xx, rad = _read_back(tmp_path / "s.data")
    assert n == len(x) and nb == len(b)
    assert np.array_equal(xx, x) and np.array_equal(rad, r)     # repr: exact


def test_deck_header():
    h = S.deck_header(boundary="p f p", cutoff=3.0)
    assert h.splitlines() == ["dimension 2", "units si", "atom_style bpm/sphere", "boundary p f p",
                              "newton on off", "comm_modify vel yes cutoff 3.0",
                              "special_bonds lj 0 1 1 coul 1 1 1"]


RUN_DECK = """read_data s.data
set group all density/disc 1.0
pair_style icedem/contact
pair_coeff * * 100.0 0.2
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.5 0.05 1.0
fix 1 all icedem/nve
timestep 0.005
thermo_style custom step ke ebond
thermo 10
run 20
run 10
"""


@pytest.fixture()
def run_dir(tmp_path):
    x, r, b = block_scene(nx=10, ny=6, seed=2)
    vel = np.random.default_rng(2).normal(size=(len(x), 3)) * 1e-2
    S.write_data(tmp_path / "s.data", x, r, b, (-3, 13, -3, 9), vel=vel)
    return tmp_path, len(x), len(b)


def _check_run(res, n, nprocs):
    log = res.log
    assert res.returncode == 0 and not log.errors
    assert [(lp.procs, lp.steps, lp.atoms) for lp in log.loops] == [(nprocs, 20, n), (nprocs, 10, n)]
    assert log.total_steps == 30 and log.total_loop_time >= 0
    cols, a = log.thermo[0]
    assert cols == ["Step", "KinEng", "E_bond"] and list(a[:, 0]) == [0, 10, 20]
    return a


def test_run_deck_serial_inprocess_and_mpirun(run_dir):
    wd, n, nb = run_dir
    deck = S.deck_header(boundary="f f p", cutoff=3.0) + RUN_DECK
    deck = deck.replace("run 20", "run ${first}")
    v = {"first": 20}
    a1 = _check_run(run_deck(deck.replace("read_data s.data", "read_data ../s.data"),
                             wd / "serial", variables=v), n, 1)
    a0 = _check_run(run_deck(deck, wd, inprocess=True, log="log.inproc", variables=v), n, 1)
    a2 = _check_run(run_deck(deck, wd, nprocs=2, name="in.np2", variables=v), n, 2)
    # same physics on 1 rank, in process and on 2 ranks
    assert np.allclose(a0, a1, rtol=1e-10, atol=1e-14)
    assert np.allclose(a2, a1, rtol=1e-6, atol=1e-12)
    rc, out = run_deck(deck, wd, name="in.again", variables=v)   # unpacks like run_lmp
    assert rc == 0 and "Loop time of" in out


def test_run_deck_errors(tmp_path):
    deck = S.deck_header() + "read_data missing.data\n"
    with pytest.raises(RuntimeError, match="lmp failed"):
        run_deck(deck, tmp_path)
    res = run_deck(deck, tmp_path, check=False)
    assert res.returncode != 0 and res.log.errors
    res = run_deck(deck, tmp_path, inprocess=True, check=False)
    assert res.returncode != 0 and "ERROR" in res.output
    with pytest.raises(ValueError):
        run_deck(deck, tmp_path, inprocess=True, nprocs=2)


def test_read_log_agrees_with_lammps_logfile(run_dir):
    from lammps.formats import LogFile

    wd, n, nb = run_dir
    deck = S.deck_header(boundary="f f p", cutoff=3.0) + RUN_DECK
    run_deck(deck, wd, log="log.file")
    log = read_log(wd / "log.file")
    ref = LogFile(str(wd / "log.file"))
    assert len(ref.runs) == len(log.thermo) == 2
    for run, (cols, a) in zip(ref.runs, log.thermo):
        assert list(run) == cols
        for k, c in enumerate(cols):
            assert np.array_equal(np.array(run[c]), a[:, k])
    text = (wd / "log.file").read_text()
    assert [lp.seconds for lp in loop_times(text)] == [lp.seconds for lp in log.loops]
    assert log.last()["Step"][-1] == 30


def test_fracture_generator_reproduces_tracked_bar(tmp_path):
    """Same seed, same lattice: examples/fracture/make_lattice.py through the
    scene layer writes the tracked data.bar byte for byte."""
    fr = _fracture_make_lattice()
    x, r, bonds = fr.lattice(40, 14, 2026)
    fr.write(tmp_path / "data.bar", x, r, bonds)
    assert (tmp_path / "data.bar").read_bytes() == \
        (ROOT / "examples" / "fracture" / "data.bar").read_bytes()
