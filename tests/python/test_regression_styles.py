# SPDX-License-Identifier: GPL-2.0-or-later
"""Regression tests of bond_style icedem/beam and pair_style icedem/contact
against stored reference data (in the style of LAMMPS' unittest/force-styles).

tests/python/reference_data/<variant>.yaml holds, per style variant, the
system (data file, the commands that stretch, bend and turn it), the style
commands, and the numbers of the plugin at the time the file was made
(tests/python/make_regression_reference.py; regression_lib.py describes the
system).  Checked here:

  (a) init: `run 0` on the deformed system: global energy, virial (compute
      pressure NULL bond|pair), per-atom forces, torques and energies;
  (b) after NSTEPS steps of fix icedem/nve: positions, velocities, spins,
      forces, torques, per-atom energies, globals;
  (c) write_restart at the end of (b), read_restart in a new process,
      `run 0`: the same quantities as (a);
  (d) compute bond/local (the bond style's single(): dist, engpot, force,
      fx, fy, b1..b4 = l0, strain, theta1, theta2) and compute pair/local
      (the pair style's single()) at (a), (b) and (c);
  (e) extract(): fix adapt changes ks, kb, s_mu, b_mu, E_c of the beams
      and ks of the contacts as a bond_coeff/pair_coeff with the new value
      does; extract_pair() of the library interface reads ks and gamma;
  and the same decks on 2 MPI ranks give the reference numbers to 1e-12.

Tolerance.  On one rank the arithmetic is deterministic (the plugin is
built with -ffp-contract=off, and its SIMD and scalar paths give the same
bits), the data are written with %.17g, which reads back to the same double,
so the comparison is exact: any change of any bit fails.  On another
platform (other libm or compiler) set ICEDEM_REGRESSION_RTOL, e.g. 1e-13:
then every column c must satisfy max |got - ref| <= RTOL * max |ref[c]|.
On 2 ranks the force sums on an atom are added in another order (and ghost
images of periodic discs differ in their last bits), so there the tolerance
is 1e-12 relative to the largest value of each column (seen: <= 2e-14).
The reference data are never made by the test: a missing file fails.
"""

import os

import numpy as np
import pytest

import regression_lib as R
from icedem_testlib import lammps

RTOL_1 = float(os.environ.get("ICEDEM_REGRESSION_RTOL", "0"))
RTOL_MPI = 1e-12
NAMES = list(R.VARIANTS)


@pytest.fixture(scope="module")
def refs():
    return {n: R.load_reference(n) for n in NAMES}


@pytest.fixture(scope="module")
def runs(refs, tmp_path_factory):
    """The 1-rank runs (main deck + restart deck) of every variant, made once."""
    cache = {}

    def get(name):
        if name not in cache:
            r = refs[name]
            cache[name] = R.run_variant(r["kind"], r["styles"], r["data_file"], r["deform"],
                                        tmp_path_factory.mktemp(name), nsteps=r["nsteps"],
                                        local=r["local"])
        return cache[name]
    return get


_VERSION = []


def _lammps_version():
    if not _VERSION:
        lmp = lammps()
        _VERSION.append(int(lmp.version()))
        lmp.close()
    return _VERSION[0]


def _check(ref, got, sections, rtol):
    msgs = []
    for s in sections:
        msgs += R.compare(ref[s], _block(got[s]), ref[s + "_columns"].split(), rtol=rtol,
                          label=s)
    if msgs and ref["lammps_version"] != _lammps_version():
        msgs.append(f"(reference made with LAMMPS {ref['lammps_version']}, this is "
                    f"{_lammps_version()})")
    assert not msgs, "\n".join(msgs)


def _block(lines):
    return "\n".join(lines) + "\n"


def test_reference_files_complete(refs):
    """Every variant has its file, and the file's style commands are the table's."""
    for name in NAMES:
        kind, styles = R.VARIANTS[name]
        assert refs[name]["kind"] == kind and refs[name]["styles"] == styles, \
            f"{name}: VARIANTS and {R.ref_path(name).name} disagree (make the data again?)"
        assert refs[name]["local"] == (name not in R.LOCAL_OFF)


def test_generator_reproduces_the_system(refs):
    """make_system() still gives the stored system, so that making the data again
    (--force) changes the numbers only if the plugin changed them.  (The tests
    run the stored system; this fails if numpy's random stream or the lattice
    generator changed.)"""
    for name in NAMES:
        data, deform = R.make_system(refs[name]["kind"])
        assert _data_values(data) == _data_values(refs[name]["data_file"]), name
        assert deform == refs[name]["deform"], name


def _data_values(text):
    """The numbers of a data file's box lines and sections (not its layout):
    {section: sorted rows of floats}; the writer may format them differently."""
    out, sec = {}, "header"
    for line in text.splitlines():
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if words[0][0].isalpha():
            sec = words[0]
            continue
        try:
            row = tuple(float(w) for w in words if not w[0].isalpha())
        except ValueError:
            continue
        if sec == "header" and not any(k in line for k in ("xlo", "ylo", "zlo")):
            continue
        out.setdefault(sec, []).append(row)
    return {k: sorted(v) for k, v in out.items()}


@pytest.mark.parametrize("name", NAMES)
def test_init(refs, runs, name):
    _check(refs[name], runs(name), ["init_global", "init_atoms"], RTOL_1)


@pytest.mark.parametrize("name", NAMES)
def test_run(refs, runs, name):
    _check(refs[name], runs(name), ["run_global", "run_atoms"], RTOL_1)


@pytest.mark.parametrize("name", NAMES)
def test_restart(refs, runs, name):
    _check(refs[name], runs(name), ["restart_global", "restart_atoms"], RTOL_1)
    # and run 0 after read_restart gives the forces the run ended with
    got = runs(name)
    run, rst = R.to_array(got["run_atoms"]), R.to_array(got["restart_atoms"])
    cols = [R.ATOM_RUN.index(c) for c in R.ATOM_INIT]
    assert np.array_equal(run[:, cols], rst)


@pytest.mark.parametrize("name", [n for n in NAMES if n not in R.LOCAL_OFF])
def test_local(refs, runs, name):
    """compute bond/local / pair/local: the styles' single() against the reference,
    and single()'s energies add up to the style's energy."""
    ref, got = refs[name], runs(name)
    _check(ref, got, ["init_local", "run_local", "restart_local"], RTOL_1)
    eng = "engpot" if ref["kind"] == "bond" else "eng"
    for stage in ("init", "run", "restart"):
        loc = R.to_array(got[stage + "_local"])
        cols = ref[stage + "_local_columns"].split()
        e_style = R.to_array(got[stage + "_global"])[0, 0]
        assert loc[:, cols.index(eng)].sum() == pytest.approx(e_style, rel=1e-12)
        if ref["kind"] == "bond":    # each beam once, lower ID first, l0 set
            assert len(loc) == int(ref["data_file"].split(" bonds")[0].split()[-1])
            assert np.all(loc[:, 0] < loc[:, 1]) and np.all(loc[:, cols.index("l0")] > 0)


@pytest.mark.parametrize("name", NAMES)
def test_two_ranks(refs, tmp_path, name):
    """The main deck on 2 MPI ranks: the reference numbers to 1e-12 relative."""
    r = refs[name]
    got = R.run_variant(r["kind"], r["styles"], r["data_file"], r["deform"], tmp_path,
                        nprocs=2, restart=False, nsteps=r["nsteps"], local=r["local"])
    secs = ["init_global", "init_atoms", "run_global", "run_atoms"]
    if r["local"]:
        secs += ["init_local", "run_local"]
    _check(r, got, secs, RTOL_MPI)


@pytest.mark.xfail(strict=True, reason="with friction the pair style uses a full size "
                   "neighbour list, and LAMMPS finds no pair method for the half list that "
                   "compute pair/local asks for ('Requested neighbor pair method does not "
                   "exist'); when this passes, drop contact-friction from LOCAL_OFF and make "
                   "its data again")
def test_pair_local_with_friction(refs, tmp_path):
    r = refs["contact-friction"]
    R.run_variant(r["kind"], r["styles"], r["data_file"], r["deform"], tmp_path,
                  restart=False, nsteps=1, local=True)


# ---------------------------------------------------------------------------
# (e) extract(): fix adapt and the library interface

def _inprocess(ref, tmp_path, styles, extra="", name="a"):
    """Run the variant's system in this process up to the init run 0 with
    `extra` before it; return (lmp, forces and torques sorted by ID)."""
    d = tmp_path / name
    d.mkdir()
    (d / "data.reg").write_text(ref["data_file"])
    lmp = lammps()
    deck = R.head(ref["kind"], styles, datafile=str(d / "data.reg")) + "run 0 post no\n" \
        + ref["deform"] + "reset_timestep 0\nfix 1 all icedem/nve\n" \
        + "compute nb all icedem/beams\n" * (ref["kind"] == "bond") + extra \
        + "run 0 post no\n"
    lmp.commands_string(deck)
    return lmp, _forces(lmp)


def _forces(lmp):
    n = lmp.extract_setting("nlocal")
    ids = np.array(lmp.numpy.extract_atom("id")[:n])
    o = np.argsort(ids)
    f = np.array(lmp.numpy.extract_atom("f")[:n])[o]
    t = np.array(lmp.numpy.extract_atom("torque")[:n])[o]
    return np.hstack([f[:, :2], t[:, 2:3]])


BEAM = "bond_style icedem/beam\nbond_coeff 1 {} {} {} {} {}\n"
BEAM_BASE = dict(ks="100.0", kb="10.0", s_mu="0.5", b_mu="0.05", E_c="1000.0")
BEAM_NEW = dict(ks="170.0", kb="3.5", s_mu="0.25", b_mu="0.2", E_c="0.02")


@pytest.mark.parametrize("coeff", list(BEAM_BASE))
def test_extract_bond_fix_adapt(refs, tmp_path, coeff):
    """fix adapt ... bond icedem/beam COEFF 1 v_x acts as bond_coeff with that value
    (bit for bit), and after the run (reset yes) the old value is back."""
    ref = refs["beam-damped"]
    assert ref["styles"] == BEAM.format(*BEAM_BASE.values())
    new = dict(BEAM_BASE, **{coeff: BEAM_NEW[coeff]})
    lmp_d, f_direct = _inprocess(ref, tmp_path, BEAM.format(*new.values()), name="direct")
    broken_direct = lmp_d.extract_compute("nb", 0, 1)[0]
    lmp_d.close()
    lmp, f_adapt = _inprocess(ref, tmp_path, ref["styles"], name="adapt", extra=(
        f"variable x equal {BEAM_NEW[coeff]}\n"
        f"fix ad all adapt 0 bond icedem/beam {coeff} 1 v_x reset yes\n"))
    broken_adapt = lmp.extract_compute("nb", 0, 1)[0]
    assert np.array_equal(f_adapt, f_direct)
    assert broken_adapt == broken_direct
    if coeff == "E_c":
        assert broken_adapt > 0, "the lowered threshold breaks beams"
    else:
        assert broken_adapt == 0
        assert not np.array_equal(f_adapt, R.to_array(ref["init_atoms"])[:, 1:4])
        # reset yes: the original coefficient is back for the next run
        lmp.commands_string("unfix ad\nrun 0 post no\n")
        init = R.to_array(ref["init_atoms"])
        assert np.array_equal(_forces(lmp), init[:, 1:4])
    lmp.close()


def test_extract_pair(refs, tmp_path):
    """extract_pair() reads ks and gamma; fix adapt ... pair icedem/contact ks
    acts as pair_coeff with that value, bit for bit."""
    for name in ("contact", "contact-friction"):
        ref = refs[name]
        lmp, f0 = _inprocess(ref, tmp_path, ref["styles"], name=name)
        assert lmp.extract_pair_dimension("ks") == 2
        assert lmp.extract_pair("ks")[1][1] == 100.0
        assert lmp.extract_pair("gamma")[1][1] == 0.2
        assert lmp.extract_pair("no_such_coefficient") is None
        assert np.array_equal(f0, R.to_array(ref["init_atoms"])[:, 1:4])
        lmp.close()
        styles = ref["styles"].replace("100.0 0.2", "130.0 0.2")
        lmp, f_direct = _inprocess(ref, tmp_path, styles, name=name + "-direct")
        lmp.close()
        lmp, f_adapt = _inprocess(ref, tmp_path, ref["styles"], name=name + "-adapt", extra=(
            "variable x equal 130.0\nfix ad all adapt 0 pair icedem/contact ks * * v_x\n"))
        assert lmp.extract_pair("ks")[1][1] == 130.0
        lmp.close()
        assert np.array_equal(f_adapt, f_direct)
        assert not np.array_equal(f_adapt, f0)


# ---------------------------------------------------------------------------
# the comparison itself

def test_changed_coefficient_fails(refs, tmp_path):
    """End to end: the same deck with kb changed by 1e-10 relative does not
    pass the init comparison (not even at 1e-13)."""
    r = refs["beam-damped"]
    styles = r["styles"].replace(" 10.0 ", " 10.000000001 ")
    assert styles != r["styles"]
    got = R.run_variant(r["kind"], styles, r["data_file"], r["deform"], tmp_path,
                        restart=False, nsteps=1, local=False)
    for rtol in (0.0, 1e-13):
        msgs = R.compare(r["init_atoms"], _block(got["init_atoms"]),
                         r["init_atoms_columns"].split(), rtol=rtol)
        assert any("column tqz" in m for m in msgs), rtol

@pytest.mark.parametrize("section", ["init_atoms", "run_local", "init_global"])
def test_compare_detects_perturbation(refs, section):
    """A copy of the reference with one number changed by 1e-10 relative fails
    the comparison at every tolerance used here; the unchanged copy passes."""
    ref = refs["beam-damped"]
    cols = ref[section + "_columns"].split()
    table = R.to_array(ref[section])
    assert not R.compare(ref[section], ref[section], cols)
    # the largest value of the first non-ID column (forces, dist or energy)
    c = next(k for k, n in enumerate(cols) if not n.startswith("id"))
    k = int(np.argmax(np.abs(table[:, c])))
    bad = table.copy()
    bad[k, c] *= 1.0 + 1e-10
    text = "\n".join(" ".join(repr(float(v)) for v in row) for row in bad) + "\n"
    for rtol in (0.0, 1e-13, RTOL_MPI, RTOL_1):
        msgs = R.compare(ref[section], text, cols, rtol=rtol)
        assert msgs and cols[c] in msgs[0], rtol
    # a perturbation far below the tolerance passes it
    fine = table.copy()
    fine[k, c] *= 1.0 + 1e-15
    text = "\n".join(" ".join(repr(float(v)) for v in row) for row in fine) + "\n"
    assert not R.compare(ref[section], text, cols, rtol=1e-13)
    assert R.compare(ref[section], text, cols, rtol=0.0)
    # wrong IDs or a missing row fail too
    ids = table.copy()
    ids[0, 0] += 1.0
    text = "\n".join(" ".join(repr(float(v)) for v in row) for row in ids) + "\n"
    if cols[0].startswith("id"):
        assert R.compare(ref[section], text, cols, rtol=1e-13)
    short = "\n".join(ref[section].splitlines()[:-1]) + "\n"
    if len(table) > 1:
        assert R.compare(ref[section], short, cols, rtol=1e-13)
