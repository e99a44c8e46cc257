"""compute icedem/fragments: fragment IDs of the beam network.

Reference: connected components of the beam graph (scipy), label = smallest
atom ID of the component, a disc without beams its own fragment.  Checked on
1 and 2 ranks, periodic and not, with beams removed at random, and for one
large dense fragment (where LAMMPS' compute fragment/atom overruns its work
stack in this LAMMPS version), and after breaking within a step.
"""

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from icedem_testlib import deck_header, lammps_error, run_lmp, thermo, write_data
from lattice_gen import tri_lattice


def reference_labels(n, bonds):
    b = np.asarray(bonds, int).reshape(-1, 2) - 1
    g = coo_matrix((np.ones(len(b)), (b[:, 0], b[:, 1])), shape=(n, n))
    nc, lab = connected_components(g, directed=False)
    first = np.full(nc, n + 1)
    for i in range(n):
        first[lab[i]] = min(first[lab[i]], i + 1)
    return first[lab], nc


def run_fragments(tmp_path, x, r, bonds, box, nprocs, boundary, extra=""):
    write_data(tmp_path / "data.frag", x, r, bonds=bonds, box=box)
    deck = deck_header(boundary=boundary, cutoff=3.0) + f"""atom_modify map array
read_data data.frag
set group all density/disc 1.0
pair_style zero 1.2
pair_coeff * *
bond_style icedem/beam break no
bond_coeff 1 100.0 10.0 0.0 0.0 1.0
fix nve all icedem/nve
compute frag all icedem/fragments
{extra}
thermo_style custom step c_frag
run 0
write_dump all custom frag.dump id c_frag modify sort id
"""
    _, out = run_lmp(deck, tmp_path, nprocs=nprocs)
    lines = (tmp_path / "frag.dump").read_text().splitlines()[9:]
    lab = np.array([float(l.split()[1]) for l in lines])
    cols, rows = thermo(out)[-1]
    return lab, rows[-1, cols.index("c_frag")], out


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("periodic", [False, True])
def test_labels_match_connected_components(tmp_path, nprocs, periodic):
    x, r, bonds, box = tri_lattice(24, 16, periodic=periodic, seed=5)
    rng = np.random.default_rng(11)
    keep = rng.random(len(bonds)) < 0.3           # below the bond percolation threshold (0.347): many fragments
    bonds = [b for b, k in zip(bonds, keep) if k]
    ref, nc = reference_labels(len(x), bonds)
    lab, nfrag, _ = run_fragments(tmp_path, x, r, bonds, box, nprocs,
                                  "p p p" if periodic else "f f p")
    assert nc > 30
    np.testing.assert_array_equal(lab, ref)
    assert nfrag == nc


@pytest.mark.parametrize("nprocs", [1, 2])
def test_one_large_dense_fragment(tmp_path, nprocs):
    """3600 discs, ~10 500 beams, one fragment: more bond ends than atom slots."""
    x, r, bonds, box = tri_lattice(60, 60, periodic=True, seed=2)
    assert 2 * len(bonds) > 16384
    lab, nfrag, out = run_fragments(tmp_path, x, r, bonds, box, nprocs, "p p p")
    assert lammps_error(out) is None
    assert nfrag == 1 and np.all(lab == 1)


def test_broken_beams_split_fragments_at_once(tmp_path):
    """A bar of two halves joined by one column of beams: pulled apart, the
    beams break (strain criterion) and the compute sees two fragments in the
    step they break (they are type 0 until the next neighbour build)."""
    x, r, bonds, box = tri_lattice(10, 4, seed=3)
    left = x[:, 0] < 4.6
    write_data(tmp_path / "bar.data", x, r, bonds=bonds, box=box)
    ids_left = " ".join(str(i + 1) for i in np.nonzero(left)[0])
    deck = deck_header(boundary="f f p", cutoff=3.0) + f"""atom_modify map array
read_data bar.data
set group all density/disc 1.0
group left id {ids_left}
group right subtract all left
pair_style zero 1.2
pair_coeff * *
bond_style icedem/beam break strain
bond_coeff 1 100.0 10.0 0.0 0.0 0.05
velocity left set -0.5 0 0
velocity right set 0.5 0 0
fix nve all icedem/nve
compute frag all icedem/fragments
compute beams all icedem/beams
neigh_modify every 1000 delay 0 check no
thermo_style custom step c_frag c_beams[1] c_beams[2]
thermo 1
timestep 0.01
run 60
"""
    _, out = run_lmp(deck, tmp_path)
    cols, rows = thermo(out)[-1]
    nf = rows[:, cols.index("c_frag")]
    nb = rows[:, cols.index("c_beams[1]")]
    assert nf[0] == 1 and nf[-1] == 2
    # the step the last joining beam breaks, there are two fragments
    k = np.argmax(nf == 2)
    assert nb[k] > nb[k - 1]


def test_errors(tmp_path):
    deck = deck_header(boundary="f f p") + """region b block -5 5 -5 5 -0.5 0.5
create_box 1 b bond/types 1 extra/bond/per/atom 2
compute frag all icedem/fragments 3
"""
    rc, out = run_lmp(deck, tmp_path, check=False)
    assert "takes no arguments" in (lammps_error(out) or "")
    # molecular styles always have an atom map: a lone disc is one fragment
    deck2 = deck_header(boundary="f f p") + """region b block -5 5 -5 5 -0.5 0.5
create_box 1 b bond/types 1 extra/bond/per/atom 2
create_atoms 1 single 0 0 0
create_atoms 1 single 2 0 0
compute frag all icedem/fragments
thermo_style custom step c_frag
run 0
"""
    rc, out = run_lmp(deck2, tmp_path, check=False)
    assert rc == 0, out[-600:]
    cols, rows = thermo(out)[-1]
    assert rows[-1, cols.index("c_frag")] == 2
