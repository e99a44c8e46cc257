"""Every misuse of bond_style icedem/beam and fix icedem/nve ends with ONE clear
LAMMPS ERROR line that names the problem: no crash, no hang, no bare
"Bond atoms missing"."""

import re

import pytest

from icedem_testlib import deck_header, lammps, run_lmp, write_data

GOOD_COEFF = "1 100.0 10.0 0.0 0.0 1e9"


def _data_bond_style(path, style):
    """Two bonded atoms in the Atoms format of atom_style bond or hybrid sphere bond."""
    atoms = {"bond": ["1 1 1 0.0 0.0 0.0", "2 1 1 1.0 0.0 0.0"],
             "hybrid": ["1 1 0.0 0.0 0.0 1.0 1.0 1", "2 1 1.0 0.0 0.0 1.0 1.0 1"]}[style]
    path.write_text("\n".join([
        "ICEDEM error test", "", "2 atoms", "1 bonds", "1 atom types", "1 bond types",
        "4 extra bond per atom", "8 extra special per atom", "", "-5 5 xlo xhi", "-5 5 ylo yhi",
        "-0.5 0.5 zlo zhi", "", f"Atoms # {style}", ""] + atoms
        + ["", "Bonds", "", "1 1 1 2", ""]))


@pytest.fixture(scope="module")
def datadir(tmp_path_factory):
    d = tmp_path_factory.mktemp("errdata")
    write_data(d / "data.two", [[0, 0], [1.0, 0]], [0.5, 0.5], bonds=[(1, 2)])
    write_data(d / "data.same", [[0, 0], [0.0, 0]], [0.5, 0.5], bonds=[(1, 2)])
    # a 2.0 long beam (d <= 1.2 (r1 + r2) with r = 0.9)
    write_data(d / "data.long", [[0, 0], [2.0, 0]], [0.9, 0.9], bonds=[(1, 2)])
    _data_bond_style(d / "data.bond", "bond")
    _data_bond_style(d / "data.hyb", "hybrid")
    return d


def _deck(datadir, header=None, data="data.two", coeff=GOOD_COEFF, fix="fix 1 all icedem/nve",
          bond="bond_style icedem/beam", mass="set group all density/disc 1.0", post=""):
    h = deck_header(cutoff=3.0) if header is None else header
    lines = [h + f"read_data {datadir / data}", mass, "pair_style zero 1.0", "pair_coeff * *",
             bond, f"bond_coeff {coeff}" if coeff is not None else "", fix, post, "run 0", ""]
    return "\n".join(lines)


H = deck_header(cutoff=3.0)
H3D = H.replace("dimension 2", "dimension 3")
HBOND = H.replace("atom_style bpm/sphere", "atom_style bond")
HMOL = H.replace("atom_style bpm/sphere", "atom_style molecular")
HHYB = H.replace("atom_style bpm/sphere", "atom_style hybrid sphere bond")

# name: (deck keyword arguments, regex the ERROR line must match)
CASES = {
    "3d-bond": (dict(header=H3D, fix="", mass="set group all density 1.0"),
                r"icedem/beam requires a 2d simulation"),
    "3d-fix": (dict(header=H3D, bond="", coeff=None, mass="set group all density 1.0"),
               r"fix icedem/nve requires a 2d simulation"),
    "atom-style-bond": (dict(header=HBOND, data="data.bond", fix="", mass="mass * 1.0"),
                        r"icedem/beam requires atom attributes radius, omega and torque"),
    "atom-style-molecular": (dict(header=HMOL, data="data.bond", fix="", mass="mass * 1.0"),
                             r"icedem/beam requires atom attributes radius, omega and torque"),
    "atom-style-bond-fix": (dict(header=HBOND, data="data.bond", bond="", coeff=None,
                                 mass="mass * 1.0"),
                            r"fix icedem/nve requires atom attributes radius, rmass, omega"),
    "atom-style-bond-density-disc": (dict(header=HBOND, data="data.bond"),
                                     r"density/disc.*atom style bond"),  # LAMMPS's own check
    "no-quat": (dict(header=HHYB, data="data.hyb"), r"icedem/beam requires atom attribute quat"),
    "newton-bond-on": (dict(header=H.replace("newton on off", "newton on")),
                       r"requires newton_bond off"),
    "special-lj-only": (dict(header=H.replace("special_bonds lj 0 1 1 coul 1 1 1",
                                              "special_bonds lj 0 1 1")),
                        r"requires special_bonds lj 0 1 1 coul 1 1 1 \(now lj 0 1 1 coul 0 0 0\)"),
    "special-lj-coul": (dict(header=H.replace("special_bonds lj 0 1 1 coul 1 1 1",
                                              "special_bonds lj/coul 0 1 1")),
                        r"requires special_bonds lj 0 1 1 coul 1 1 1 \(now lj 0 1 1 coul 0 1 1\)"),
    "special-lj-1-2": (dict(header=H.replace("special_bonds lj 0 1 1 coul 1 1 1",
                                             "special_bonds lj 0.5 1 1 coul 1 1 1")),
                       r"requires special_bonds lj 0 1 1 coul 1 1 1 \(now lj 0.5 1 1"),
    "comm-vel-no": (dict(header=H.replace("comm_modify vel yes", "comm_modify vel no")),
                    r"requires ghost velocities.*comm_modify vel yes"),
    "comm-cutoff-default": (dict(header=deck_header(), data="data.long"),
                            r"communication cutoff 1\.001 is shorter than the longest beam \(2\)"),
    "comm-cutoff-short": (dict(header=deck_header(cutoff=1.5), data="data.long"),
                          r"communication cutoff 1\.5 is shorter than the longest beam \(2\)"),
    "bond-hybrid": (dict(bond="bond_style hybrid icedem/beam",
                         coeff="1 icedem/beam 100 10 0 0 1e9"),
                    r"icedem/beam cannot be used as a sub-style of bond_style hybrid"),
    "bond-style-arg": (dict(bond="bond_style icedem/beam 3"),
                       r"Unknown bond_style icedem/beam keyword: 3"),
    "ks-zero": (dict(coeff="1 0.0 10.0 0.0 0.0 1e9"), r"ks must be > 0 \(got 0\)"),
    "ks-negative": (dict(coeff="1 -5.0 10.0 0.0 0.0 1e9"), r"ks must be > 0 \(got -5\)"),
    "kb-negative": (dict(coeff="1 100.0 -1.0 0.0 0.0 1e9"), r"kb must be >= 0 \(got -1\)"),
    "s_mu-negative": (dict(coeff="1 100.0 10.0 -0.1 0.0 1e9"),
                      r"axial damping s_mu must be >= 0 \(got -0\.1\)"),
    "b_mu-negative": (dict(coeff="1 100.0 10.0 0.0 -0.1 1e9"),
                      r"bending damping b_mu must be >= 0 \(got -0\.1\)"),
    "E_c-zero": (dict(coeff="1 100.0 10.0 0.0 0.0 0.0"), r"threshold \(E_c.*\) must be > 0 \(got 0\)"),
    "E_c-negative": (dict(coeff="1 100.0 10.0 0.0 0.0 -1"), r"threshold \(E_c.*\) must be > 0 \(got -1\)"),
    "coeff-5-values": (dict(coeff="1 100.0 10.0 0.0 0.0"),
                       r"bond_coeff for icedem/beam needs 6 values.*\(got 5\)"),
    "coeff-7-values": (dict(coeff="1 100.0 10.0 0.0 0.0 1e9 2"),
                       r"bond_coeff for icedem/beam needs 6 values.*\(got 7\)"),
    "coeff-not-a-number": (dict(coeff="1 stiff 10.0 0.0 0.0 1e9"),
                           r"Expected floating point parameter instead of 'stiff'"),
    # LAMMPS's own bounds check of the type range
    "coeff-bad-type": (dict(coeff="2 100.0 10.0 0.0 0.0 1e9"),
                       r"Numeric index 2 is out of bounds"),
    "no-bond-coeff": (dict(coeff=None), r"Bond coeffs are not set"),
    "zero-length-beam": (dict(data="data.same"),
                         r"beam between atoms 1 and 2 has zero length"),
    "fix-unknown-keyword": (dict(fix="fix 1 all icedem/nve foo"),
                            r"fix icedem/nve: unknown keyword foo"),
    "fix-bad-scheme": (dict(fix="fix 1 all icedem/nve scheme rk4"),
                       r"fix icedem/nve: unknown scheme rk4 \(use euler or verlet\)"),
    "fix-scheme-no-value": (dict(fix="fix 1 all icedem/nve scheme"),
                            r"fix icedem/nve: keyword scheme needs a value"),
    "fix-zero-radius": (dict(post="set atom 2 diameter 0.0"),
                        r"fix icedem/nve: every disc needs radius > 0 and mass > 0"),
}


def _check_one_error(rc, out, pattern):
    assert rc != 0, f"deck did not fail:\n{out[-2000:]}"
    errs = re.findall(r"^ERROR.*$", out, re.M)
    assert len(errs) == 1, f"expected one ERROR line, got {errs}\n{out[-2000:]}"
    assert re.search(pattern, errs[0]), f"{errs[0]!r} does not match {pattern!r}"
    # an orderly LAMMPS error, not a signal (negative rc / 128+n) or MPI abort noise
    assert rc == 1, f"rc={rc}: {errs[0]}"


@pytest.mark.parametrize("name", list(CASES))
def test_error_message(tmp_path, datadir, name):
    kwargs, pattern = CASES[name]
    rc, out = run_lmp(_deck(datadir, **kwargs), tmp_path, check=False, timeout=60)
    _check_one_error(rc, out, pattern)


@pytest.mark.parametrize("name", ["zero-length-beam", "comm-cutoff-short", "no-quat",
                                  "newton-bond-on"])
def test_error_message_two_ranks(tmp_path, datadir, name):
    """The same errors on 2 ranks: one message (error->all from rank 0, or
    error->one from the rank that owns the beam), and no hang."""
    kwargs, pattern = CASES[name]
    rc, out = run_lmp(_deck(datadir, **kwargs), tmp_path, nprocs=2, check=False, timeout=60)
    assert rc != 0
    errs = re.findall(r"^ERROR.*$", out, re.M)
    assert len(errs) == 1 and re.search(pattern, errs[0]), errs


def _one_beam_error(tmp_path, x, radius, boundary):
    """Two discs and one beam in a 10 x 2 box, comm cutoff 1.5, run 0 on 2 ranks:
    the ERROR lines (exactly one)."""
    write_data(tmp_path / "data.one", x, radius, bonds=[(1, 2)], box=(0.0, 10.0, 0.0, 2.0))
    deck = deck_header(cutoff=1.5, boundary=boundary) + """read_data data.one
""" + f"""set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff {GOOD_COEFF}
fix 1 all icedem/nve
run 0
"""
    rc, out = run_lmp(deck, tmp_path, nprocs=2, check=False, timeout=60)
    assert rc != 0
    errs = re.findall(r"^ERROR.*$", out, re.M)
    assert len(errs) == 1, errs
    assert "Bond atoms missing" not in out
    return errs


def test_comm_cutoff_long_beam_two_ranks_periodic(tmp_path):
    """On 2 ranks with a periodic box the long beam's partner can be missing as a
    ghost: still the ICEDEM message, not LAMMPS's "Bond atoms missing"."""
    errs = _one_beam_error(tmp_path, [[1.0, 1.0], [5.5, 1.0]], [1.9, 1.9], "p p p")
    # the partner's nearest ghost image is 5.5 away: the advice covers it
    assert re.search(r"communication cutoff 1\.5 is shorter than the longest beam \(5\.5\)",
                     errs[0]), errs[0]
    need = float(re.search(r"use comm_modify cutoff (\S+)", errs[0]).group(1))
    assert need > 5.5


@pytest.mark.parametrize("nprocs", [1, 2])
def test_lost_beam_partner_is_named(tmp_path, nprocs):
    """A beam whose partner no longer exists (deleted, or lost through a
    non-periodic boundary) is reported as that, not as a cutoff problem (in a
    box periodic in x or y LAMMPS' image check reports it first)."""
    write_data(tmp_path / "data.three", [[1.0, 1.0], [2.0, 1.0], [6.0, 1.0]], [0.5] * 3,
               bonds=[(1, 2), (2, 3)], box=(0.0, 10.0, 0.0, 2.0))
    deck = deck_header(cutoff=3.0, boundary="f f p") + f"""read_data data.three
set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam
bond_coeff {GOOD_COEFF}
fix 1 all icedem/nve
group gone id 3
delete_atoms group gone compress no
run 0
"""
    rc, out = run_lmp(deck, tmp_path, nprocs=nprocs, check=False, timeout=60)
    assert rc != 0
    errs = re.findall(r"^ERROR.*$", out, re.M)
    assert len(errs) == 1, errs
    assert "atom 3 of the beam between atoms 2 and 3 does not exist (lost" in errs[0], errs[0]


def test_far_beam_partner_is_named(tmp_path):
    """On 2 ranks in a fixed box, a beam longer than the ghost cutoff: its partner is
    not a ghost; the message names the beam, its length and a cutoff that covers it."""
    errs = _one_beam_error(tmp_path, [[1.0, 1.0], [8.0, 1.0]], [0.5, 0.5], "f f p")
    assert re.search(r"the beam between atoms 1 and 2 is 7 long, beyond the communication "
                     r"cutoff 1\.5", errs[0]), errs[0]
    need = float(re.search(r"use comm_modify cutoff (\S+)", errs[0]).group(1))
    assert need > 7.0


def test_zero_mass_in_process(datadir):
    """LAMMPS refuses mass 0 in set and data files (and set density <= 0 crashes
    LAMMPS 22 Jul 2025 itself), so zero the mass through the library."""
    L = lammps()
    try:
        L.commands_string(_deck(datadir).replace("run 0\n", ""))
        L.numpy.extract_atom("rmass")[1] = 0.0
        with pytest.raises(Exception, match=r"fix icedem/nve: every disc needs radius > 0 and "
                                            r"mass > 0"):
            L.command("run 0")
    finally:
        L.close()
