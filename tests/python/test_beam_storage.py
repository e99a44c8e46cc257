"""Storage of the beam history (issue 12, item 7).

The history keeps, per atom, one row of slots as wide as the most bonds an
atom of the rank has (not the capacity a data file declares); the force
loop reads each bond-list entry's reference in place.  These tests check
that rows widen when beams are added without losing the beams already
there, that a data file's spare capacity costs the history nothing, and
that a restart file of the earlier layout is refused with a clear error.
"""

import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from icedem_testlib import deck_header, lammps_error, run_lmp, write_data
from lattice_gen import tri_lattice

REF = Path(__file__).resolve().parent / "reference_data"
STYLES = """pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.5 0.05 1e9
"""
PRINT = 'print "EBOND $(ebond:%.17g) NB $(bonds)"\n'
# (bonds: thermo keyword "bonds" counts the bonds LAMMPS holds)


def _ebonds(out):
    return [(float(a), int(b)) for a, b in re.findall(r"^EBOND (\S+) NB (\d+)", out, re.M)]


def _triangle(path, extra_bonds):
    x = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 0.8660254037844386]])
    write_data(path, x, np.full(3, 0.5), bonds=[(1, 2)], box=(-4, 5, -4, 5),
               extra_bonds=extra_bonds)


def test_rows_widen_and_keep_the_beams_there(tmp_path):
    """Atoms with one beam each get two more (create_bonds, then a run):
    the rows widen from one slot to two; the first beam keeps its
    pre-stressed reference (its energy is unchanged to the last bit) and
    the new beams are stress-free; restart and data files carry all three."""
    _triangle(tmp_path / "data.tri", extra_bonds=4)
    deck = deck_header(cutoff=3.0, boundary="f f p") + f"""read_data data.tri
set group all density/disc 1.0
{STYLES}fix 1 all icedem/nve
thermo_style custom step ebond bonds
run 0
displace_atoms all move 0 0 0
group two id 2
displace_atoms two move 0.01 0.002 0
run 0
{PRINT}create_bonds single/bond 1 1 3
create_bonds single/bond 1 2 3
write_restart tri0.restart
run 0
{PRINT}group three id 3
displace_atoms three move 0.003 -0.004 0
run 0
{PRINT}write_restart tri.restart
write_data tri.data nocoeff
"""
    rc, out = run_lmp(deck, tmp_path)
    (e1, n1), (e2, n2), (e3, n3) = _ebonds(out)
    assert (n1, n2, n3) == (1, 3, 3)
    assert e1 > 1e-4                      # the first beam is pre-stressed
    assert e2 == e1                       # rows widened: its reference kept, bit for bit
    assert e3 > e1 + 1e-3                 # the new beams have references and act
    rs = "read_restart tri.restart\ncomm_modify vel yes cutoff 3.0\nrun 0\n" + PRINT
    rc, out_rs = run_lmp(rs, tmp_path, name="in.rs")
    rd = deck_header(cutoff=3.0, boundary="f f p") + f"""bond_style icedem/beam
read_data tri.data fix ICEDEM_BEAM_HISTORY NULL IcedemBeams
bond_coeff 1 100.0 10.0 0.5 0.05 1e9
pair_style zero 1.0
pair_coeff * *
run 0
{PRINT}"""
    rc, out_rd = run_lmp(rd, tmp_path, name="in.rd")
    assert _ebonds(out_rs)[-1][0] == e3
    # a restart file written right after create_bonds (rows not yet widened:
    # the rows are widened as they are packed, the file's sizes follow)
    rc, out_rs0 = run_lmp(rs.replace("tri.restart", "tri0.restart"), tmp_path, name="in.rs0")
    assert _ebonds(out_rs0) == [(e2, 3)]
    assert _ebonds(out_rd)[-1][0] == pytest.approx(e3, rel=1e-12)


def _memory(out):
    return float(re.search(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| (\S+)",
                           out).group(1))


def test_spare_bond_capacity_costs_the_history_nothing(tmp_path):
    """The same lattice with 3 and with 33 spare bonds per atom: LAMMPS'
    memory grows by the same amount under bond_style icedem/beam as under
    bond_style zero (which keeps nothing per bond): the atom arrays' bond
    columns only.  The earlier layout also gave each spare slot 48 bytes of
    history, six times the atom arrays' 8."""
    x, r, bonds, box = tri_lattice(60, 60, periodic=True)
    mem = {}
    for extra in (3, 33):
        write_data(tmp_path / f"data.{extra}", x, r, bonds, box, extra_bonds=extra)
        for style, coeff in (("icedem/beam", "1 100.0 10.0 0.5 0.05 1e9"), ("zero", "*")):
            deck = deck_header(cutoff=3.0, boundary="p p p") + f"""read_data data.{extra}
set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style {style}
bond_coeff {coeff}
fix 1 all nve/bpm/sphere disc
run 0
"""
            rc, out = run_lmp(deck, tmp_path, name=f"in.{extra}")
            mem[extra, style] = _memory(out) * 2 ** 20
    grown_zero = mem[33, "zero"] - mem[3, "zero"]
    grown = mem[33, "icedem/beam"] - mem[3, "icedem/beam"]
    assert grown_zero > 1e6                       # the atom arrays' columns
    # LAMMPS prints 4 significant digits: 0.1 % of the total
    assert abs(grown - grown_zero) < 2e-3 * mem[33, "icedem/beam"], (grown, grown_zero)


def test_restart_of_the_earlier_layout_is_refused(tmp_path):
    """reference_data/icedem03_two_discs.restart was written by ICEDEM 0.3
    (two discs, one beam): its per-atom history rows have another layout."""
    shutil.copy(REF / "icedem03_two_discs.restart", tmp_path / "old.restart")
    rc, out = run_lmp("read_restart old.restart\nrun 1\n", tmp_path, check=False)
    assert rc != 0
    err = lammps_error(out)
    assert err and "ICEDEM 0.3" in err and "data file" in err, out[-2000:]

