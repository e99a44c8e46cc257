"""icedem/create_beams, and the beam state in data files (section IcedemBeams).

The beam set of create_beams must equal scipy's Delaunay triangulation (Qhull)
plus the C filter d <= C (r1 + r2) exactly, for a random packing whose
overlaps give beams already at C = 1.  Random packings have no exactly
cocircular quadruples, so the two triangulations have no ties to break
differently (see doc/icedem_create_beams.md).
"""

import re
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import Delaunay

from icedem_testlib import deck_header, lammps_error, run_lmp, thermo, write_data

L = 30.0
CUT = 12.0


def packing(n=300, seed=5, inflate=1.08):
    """Random sequential addition of n discs, radii U(0.25, 1) in an L x L box, then radii
    inflated by `inflate` so that some pairs overlap (beams at C = 1)."""
    rng = np.random.default_rng(seed)
    x = np.zeros((n, 2))
    r = np.zeros(n)
    k = 0
    while k < n:
        ri = rng.uniform(0.25, 1.0)
        p = rng.uniform(ri, L - ri, 2)
        if k == 0 or np.all(np.hypot(*(x[:k] - p).T) >= r[:k] + ri):
            x[k], r[k] = p, ri
            k += 1
    return x, r * inflate


def scipy_beams(x, r, C, periodic=False):
    """Delaunay edges (1-based ID pairs) with d <= C (r1 + r2); periodic: 3 x 3 images."""
    n = len(x)
    if periodic:
        shifts = np.array([(i, j) for i in (-1, 0, 1) for j in (-1, 0, 1)], float) * L
        pts = np.concatenate([x + s for s in shifts])
    else:
        pts = x
    tri = Delaunay(pts)
    out = set()
    for s in tri.simplices:
        for k in range(3):
            a, b = s[k], s[(k + 1) % 3]
            if periodic and a // n != 4 and b // n != 4:
                continue    # neither end in the central copy
            d = np.hypot(*(pts[a] - pts[b]))
            i, j = a % n, b % n
            if d <= C * (r[i] + r[j]):
                out.add((min(i, j) + 1, max(i, j) + 1))
    return out


def bond_set(path):
    text = path.read_text().split("ITEM: ENTRIES")[-1].splitlines()[1:]
    pairs = [tuple(int(v) for v in line.split()) for line in text if line.strip()]
    return {(min(a, b), max(a, b)) for a, b in pairs}, len(pairs)


def deck(data, C, extra="", boundary="f f p", create=None):
    create = create if create is not None else f"icedem/create_beams all {C} 1"
    return deck_header(boundary=boundary, cutoff=CUT) + f"""read_data {data}
set group all density/disc 917
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 1.0e6 1.0e5 0 0 1e30
{create}
{extra}
compute pb all property/local batom1 batom2
dump d all local 1 bonds.txt c_pb[1] c_pb[2]
compute fa all property/atom fx fy tqz
compute fm all reduce max c_fa[1] c_fa[2] c_fa[3]
compute fn all reduce min c_fa[1] c_fa[2] c_fa[3]
thermo_style custom step ebond bonds c_fm[1] c_fm[2] c_fm[3] c_fn[1] c_fn[2] c_fn[3]
thermo_modify format float %.6e
run 0
"""


def created(out):
    return [int(m) for m in re.findall(r"icedem/create_beams: (\d+) new beams", out)]


@pytest.fixture(scope="module")
def pack(tmp_path_factory):
    d = tmp_path_factory.mktemp("pack")
    x, r = packing()
    write_data(d / "free.data", x, r, box=(-2.0, L + 2.0, -2.0, L + 2.0), extra_bonds=14,
               extra_special=40)
    # periodic copy shifted by L/2: the packing's interior now crosses the boundaries
    write_data(d / "per.data", np.mod(x + 0.5 * L, L), r, box=(0.0, L, 0.0, L), extra_bonds=14,
               extra_special=40)
    return d, x, r


@pytest.mark.parametrize("C", [1.0, 1.1, 1.5])
def test_equals_scipy_delaunay(pack, tmp_path, C):
    d, x, r = pack
    _, out = run_lmp(deck(d / "free.data", C), tmp_path)
    got, nrows = bond_set(tmp_path / "bonds.txt")
    ref = scipy_beams(x, r, C)
    assert len(ref) > {1.0: 20, 1.1: 100, 1.5: 300}[C]    # the filter matters
    assert got == ref
    assert nrows == len(ref)    # each beam once in the bond list (newton_bond off, 1 rank)
    assert created(out) == [len(ref)]
    # stress-free at creation: energy and all forces/torques vanish (rounding of the
    # reference: |f| ~ 1e-16 ks relative, ks = 1e6)
    vals = thermo(out)[-1][1][0][1:]
    assert vals[0] == pytest.approx(0.0, abs=1e-12)
    assert int(vals[1]) == len(ref)
    assert max(abs(v) for v in vals[2:]) < 1e-7


@pytest.mark.parametrize("periodic", [False, True], ids=["free", "periodic"])
def test_one_vs_two_ranks(pack, tmp_path, periodic):
    d, x, r = pack
    C = 1.1
    data = d / ("per.data" if periodic else "free.data")
    boundary = "p p p" if periodic else "f f p"
    if periodic:
        x = np.mod(x + 0.5 * L, L)
        ref = scipy_beams(x, r, C, periodic=True)
        assert len(ref - scipy_beams(x, r, C)) >= 5    # beams through the boundaries (7)
    else:
        ref = scipy_beams(x, r, C)
    sets = {}
    for n in (1, 2):
        _, out = run_lmp(deck(data, C, boundary=boundary), tmp_path / f"np{n}", nprocs=n)
        sets[n], _ = bond_set(tmp_path / f"np{n}" / "bonds.txt")
        assert created(out) == [len(ref)]
    assert "2 by 1 by 1" in out or "1 by 2 by 1" in out
    assert sets[1] == sets[2] == ref


def test_no_duplicates_and_kept_beams(pack, tmp_path):
    d, x, r = pack
    # second call: nothing new; larger C afterwards: only the difference is added
    create = "icedem/create_beams all 1.1 1\nicedem/create_beams all 1.1 1\n" \
             "icedem/create_beams all 1.5 1"
    _, out = run_lmp(deck(d / "free.data", 1.1, create=create), tmp_path)
    n11, n15 = len(scipy_beams(x, r, 1.1)), len(scipy_beams(x, r, 1.5))
    assert created(out) == [n11, 0, n15 - n11]
    got, nrows = bond_set(tmp_path / "bonds.txt")
    assert got == scipy_beams(x, r, 1.5) and nrows == n15
    assert f"{n11} already present" in out


def _err(tmp_path, pack, create, data="free.data", **kw):
    d, _, _ = pack
    rc, out = run_lmp(deck(d / data, 1.1, create=create, **kw), tmp_path, check=False)
    return rc, out


def test_errors(pack, tmp_path):
    d, x, r = pack
    rc, out = _err(tmp_path / "a", pack, "icedem/create_beams all 0.95 1")
    assert rc != 0 and "C = 0.95 < 1" in lammps_error(out)
    rc, out = _err(tmp_path / "b", pack, "icedem/create_beams all 2.2 1")
    assert rc == 0 and re.search(r"WARNING: icedem/create_beams: C = 2.2 > 2", out)
    rc, out = _err(tmp_path / "c", pack, "group none id 100000\nicedem/create_beams none 1.1 1")
    assert rc != 0 and "group none has no discs" in lammps_error(out)
    rc, out = _err(tmp_path / "d", pack, "icedem/create_beams all 1.1 2")
    assert rc != 0 and "bond type 2 out of range" in lammps_error(out)
    rc, out = _err(tmp_path / "e", pack, "icedem/create_beams all 1.5 1 maxbeams 4")
    assert rc != 0 and "more than maxbeams 4" in lammps_error(out)
    # capacity: 3 bond slots per atom
    write_data(tmp_path / "small.data", x, r, box=(-2.0, L + 2.0, -2.0, L + 2.0), extra_bonds=3,
               extra_special=40)
    rc, out = _err(tmp_path / "f", pack, "icedem/create_beams all 1.5 1",
                   data=tmp_path / "small.data")
    assert rc != 0 and "extra/bond/per/atom" in lammps_error(out)
    write_data(tmp_path / "small2.data", x, r, box=(-2.0, L + 2.0, -2.0, L + 2.0),
               extra_bonds=14, extra_special=3)
    rc, out = _err(tmp_path / "g", pack, "icedem/create_beams all 1.5 1",
                   data=tmp_path / "small2.data")
    assert rc != 0 and "extra/special/per/atom" in lammps_error(out)
    rc, out = _err(tmp_path / "h", pack, "icedem/create_beams all 1.1 1 tol 0.5")
    assert rc != 0 and "tol must be in" in lammps_error(out)


# ---------------------------------------------------------------- beam state files

def _forces(path):
    rows = path.read_text().split("ITEM: ATOMS")[-1].splitlines()[1:]
    a = np.array([[float(v) for v in s.split()] for s in rows if s.strip()])
    return a[np.argsort(a[:, 0])]


def _state_decks(data):
    # a lattice, deformed and rotated after its beams got their reference
    make = deck_header(boundary="s s p", cutoff=CUT) + f"""read_data {data}
set group all density/disc 917
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 1.0e6 1.0e5 0 0 1e30
icedem/create_beams all 1.3 1
run 0
displace_atoms all random 0.03 0.03 0 4711 units box
set group all quat/random 99
displace_atoms all rotate 15 15 0 0 0 1 20 units box
dump f all custom 1 forces.txt id fx fy tqz
dump_modify f format float %.17g
thermo_style custom step ebond
thermo_modify format float %.17g
run 0
write_data lattice.data
"""
    reread = deck_header(boundary="s s p", cutoff="{cut}") + """bond_style icedem/beam
pair_style zero 1.0
read_data {data}
pair_coeff * *
dump f all custom 1 forces.txt id fx fy tqz
dump_modify f format float %.17g
thermo_style custom step ebond
thermo_modify format float %.17g
run 0
"""
    return make, reread


SECTION = "fix ICEDEM_BEAM_HISTORY NULL IcedemBeams"


def _section(text):
    """(lines before the IcedemBeams section, its lines, lines after)."""
    lines = text.splitlines()
    k = next(i for i, s in enumerate(lines) if s.startswith("IcedemBeams"))
    return lines[:k + 2], lines[k + 2:]


@pytest.mark.parametrize("nw,nr", [(1, 1), (1, 2), (2, 1)])
def test_data_file_round_trip(pack, tmp_path, nw, nr):
    """A deformed, rotated lattice written with write_data comes back with its beams'
    rest state (section IcedemBeams): the same forces to 1e-12, on any rank counts."""
    d, _, _ = pack
    make, reread = _state_decks(d / "free.data")
    _, out = run_lmp(make, tmp_path / "make", nprocs=nw)
    f1 = _forces(tmp_path / "make" / "forces.txt")
    scale = np.abs(f1[:, 1:]).max()
    assert scale > 1e3    # deformed: forces of order ks * strain
    head, sec = _section((tmp_path / "make" / "lattice.data").read_text())
    assert len(sec) == len(scipy_beams(*pack[1:], 1.3))
    _, out2 = run_lmp(reread.format(cut=CUT, data=f"../make/lattice.data {SECTION}"),
                      tmp_path / "read", nprocs=nr)
    f2 = _forces(tmp_path / "read" / "forces.txt")
    assert np.array_equal(f1[:, 0], f2[:, 0])
    assert np.abs(f2[:, 1:] - f1[:, 1:]).max() <= 1e-12 * scale
    # without the section the re-read lattice is stress-free (the test can fail)
    (tmp_path / "make" / "plain.data").write_text("\n".join(head[:-2]) + "\n")
    _, out3 = run_lmp(reread.format(cut=CUT, data="../make/plain.data"), tmp_path / "plain")
    f3 = _forces(tmp_path / "plain" / "forces.txt")
    assert np.abs(f3[:, 1:]).max() < 1e-6 * scale


def test_data_file_section_mismatch(pack, tmp_path):
    """A section that lacks a beam of the Bonds section, or has one more, is an error
    naming the pair."""
    d, _, _ = pack
    make, reread = _state_decks(d / "free.data")
    run_lmp(make, tmp_path / "make")
    head, sec = _section((tmp_path / "make" / "lattice.data").read_text())
    # one beam missing from the section (another line twice keeps the count right)
    a, b = (int(v) for v in sec[0].split()[:2])
    (tmp_path / "make" / "fewer.data").write_text("\n".join(head + sec[1:] + sec[1:2]) + "\n")
    rc, out = run_lmp(reread.format(cut=CUT, data=f"../make/fewer.data {SECTION}"),
                      tmp_path / "r1", check=False)
    assert rc != 0
    assert f"the beam between atoms {a} and {b} has no line in section IcedemBeams" \
        in lammps_error(out)
    # a section cut short: LAMMPS' own error
    (tmp_path / "make" / "short.data").write_text("\n".join(head + sec[1:]) + "\n")
    rc, out = run_lmp(reread.format(cut=CUT, data=f"../make/short.data {SECTION}"),
                      tmp_path / "r0", check=False)
    assert rc != 0 and "Unexpected end of data file while reading section IcedemBeams" in out
    # a line for a pair that has no beam, in place of a real one
    have = {tuple(int(v) for v in s.split()[:2]) for s in sec}
    c, e = next((1, j) for j in range(300, 1, -1) if (1, j) not in have)
    w = sec[0].split()
    more = head + [" ".join([str(c), str(e)] + w[2:])] + sec[1:]
    (tmp_path / "make" / "more.data").write_text("\n".join(more) + "\n")
    rc, out = run_lmp(reread.format(cut=CUT, data=f"../make/more.data {SECTION}"),
                      tmp_path / "r2", check=False)
    # the file now has both faults (the replaced beam is missing): either is named
    assert rc != 0
    assert (f"has a beam between atoms {c} and {e}, which the Bonds section does not have" in out
            or f"the beam between atoms {a} and {b} has no line in section IcedemBeams" in out)


# ---------------------------------------------------------------- the example lattice

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "lattice"


@pytest.mark.parametrize("nprocs", [1, 2])
def test_example_lattice_files(tmp_path, nprocs):
    """examples/lattice (made on 2 ranks): re-read with its beam section it is stress-free in its
    beams, and create_beams with the same C on the re-read lattice accepts exactly the beams
    it has (no new ones), on 1 and on 2 ranks."""
    sys.path.insert(0, str(EXAMPLE))
    import ctable

    x, r = ctable.read_discs(EXAMPLE / "lattice.data")
    nb = len(scipy_beams(x, r, 1.1))
    d = deck_header(boundary="f f p", cutoff=8.0) + f"""bond_style icedem/beam break no
pair_style icedem/contact
read_data {EXAMPLE / 'lattice.data'} fix ICEDEM_BEAM_HISTORY NULL IcedemBeams
icedem/create_beams all 1.1 1
thermo_style custom step ebond bonds
thermo_modify format float %.6e
run 0
"""
    _, out = run_lmp(d, tmp_path, nprocs=nprocs)
    assert created(out) == [0]
    assert f"{nb} with d <= 1.1 (r1 + r2), {nb} already present" in out
    step, ebond, bonds = thermo(out)[-1][1][0]
    assert int(bonds) == nb == 3192
    assert abs(ebond) < 1e-12    # J (measured 3.7e-24); one beam strained by 1e-7 holds 5e-8 J
