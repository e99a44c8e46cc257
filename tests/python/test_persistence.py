"""State survives: every style and keyword of ICEDEM, run continuously for 2n
steps, against the same run split into two runs in one process and against
one continued from write_restart / read_restart at step n.  The per-atom
state (positions, velocities, spins, forces, torques) and the thermo output
must agree bit for bit, at a split on any step (also a creep check step).

The table CASES lists, per style, decks that use every keyword of it; the
test test_every_keyword_is_in_the_table reads the keywords from the C++
sources, so a new keyword without a case here makes the suite fail, and a
case whose setting is not written to the restart file fails the round trip.

After read_restart the decks do not repeat pair_style or bond_style (LAMMPS
restores them from the file) and give the fixes again with the same IDs (as
LAMMPS requires).  Conditions for a bitwise comparison: atom_modify sort 0 0,
neighbour lists built every step (so both runs build them from the same
positions), after read_restart extra/dof 2 for thermo_temp (see
test_restart.py), and time-dependent variables written with step*dt: LAMMPS'
thermo keyword time is summed anew from each run's start, so its last bits
change at a run boundary.
"""

import re
from pathlib import Path

import numpy as np
import pytest

from icedem_testlib import deck_header, run_lmp, thermo, thermo_lines
from lattice_gen import write_lattice

SRC = Path(__file__).resolve().parents[2] / "src" / "ICEDEM"
DT = 0.005

RUN = f"""atom_modify sort 0 0.0
timestep {DT}
neighbor 0.3 bin
neigh_modify every 1 delay 0 check no
"""

# the styles LAMMPS restores from a restart file (not repeated after read_restart)
BEAM = "bond_coeff 1 100.0 10.0 0.5 0.05 {thr}\n"
CONTACT = "pair_style icedem/contact{opts}\npair_coeff * * 100.0 0.2{fric}\n"


def _case(name, bond="", thr="0.02", pair_opts="", fric="", fixes="fix 1 all icedem/nve\n",
          boundary="p p p", thermo_extra="", nprocs=1, splits=(100,)):
    styles = CONTACT.format(opts=pair_opts, fric=fric) + f"bond_style icedem/beam{bond}\n" \
        + BEAM.format(thr=thr)
    return dict(name=name, styles=styles, fixes=fixes, boundary=boundary,
                thermo_extra=thermo_extra, nprocs=nprocs, splits=splits)


CREEP = ("fix 1 all icedem/nve\n"
         "fix creep all icedem/creep 10 seed 2024 break 2.0 exponent 1.5 energy 0.01 "
         "create 1.2 2.0 maxbeams 6 btype 1\n")
WALLS = ("fix 1 all icedem/nve\n"
         "fix grav all gravity 0.5 vector 0 -1 0\n"
         "variable bed equal 0.05*sin(2.0*step*dt)\n"
         "region bed block INF INF INF -1.0 INF INF side out units box move NULL v_bed NULL\n"
         "fix floor all icedem/wall ks 1.0e4 gamma 10.0 friction 0.5 400.0 30.0 region bed\n"
         "fix sides all icedem/wall ks 1.0e4 gamma 10.0 friction 0.3 300.0 xplane -2.0 15.0 "
         "move 0.01 -0.01\n"
         "fix lid all icedem/wall ks 1.0e4 gamma 10.0 yplane NULL 14.0 move 0.0 -0.05\n"
         "fix slope all icedem/wall ks 1.0e4 gamma 10.0 friction 0.4 300.0 plane 14.0 3.0 -1.0 0.05\n")
# the floor as a polyline bed with a bump and a valley (friction histories per
# segment and vertex), just below the lowest discs
POLY = ("fix 1 all icedem/nve\n"
        "fix grav all gravity 0.5 vector 0 -1 0\n"
        "fix floor all icedem/wall ks 1.0e4 gamma 10.0 friction 0.5 400.0 30.0 "
        "polyline 5 -3.0 -0.8 3.0 -0.52 7.0 -0.65 10.0 -0.55 16.0 -0.9\n"
        "fix sides all icedem/wall ks 1.0e4 gamma 10.0 xplane -2.0 15.0\n")
FEED = ("group back id 1:28\n"
        "group rest subtract all back\n"
        "fix 1 rest icedem/nve\n"
        "fix push back icedem/feed 0.4 0.1 ramp 0.2\n")
SEA = ("fix 1 all icedem/nve\n"
       "fix grav all gravity 0.5 vector 0 -1 0\n"
       "variable tide equal 5.0+0.5*sin(3.0*step*dt)\n"
       "fix sea all icedem/buoyancy v_tide 2.0 0.5 drag/linear 0.5 drag/quadratic 0.2 "
       "drag/spin 0.1\n"
       "fix floor all icedem/wall ks 1.0e4 gamma 10.0 yplane -1.0 NULL\n")

CASES = [
    _case("break-energy", bond=" break energy", thr="0.02"),
    _case("break-default", thr="0.02"),
    _case("break-strain", bond=" break strain", thr="0.012"),
    _case("break-stress", bond=" break stress", thr="1.3"),
    _case("break-no", bond=" break no", thr="1.0"),
    _case("contact-friction", pair_opts=" max/contacts 12", fric=" friction 0.5 50.0 0.1"),
    _case("nve-euler", fixes="fix 1 all icedem/nve scheme euler\n"),
    # velocity Verlet evaluates the forces of a step with the half-step velocities; a run
    # that starts at that step evaluates them with the full-step ones (as LAMMPS' fix
    # nve does), so with damping a split differs: undamped beams and contacts here
    dict(_case("nve-verlet", fixes="fix 1 all icedem/nve scheme verlet\n"),
         styles=CONTACT.format(opts="", fric="").replace("100.0 0.2", "100.0 0.0")
         + "bond_style icedem/beam\n" + "bond_coeff 1 100.0 10.0 0.0 0.0 0.02\n"),
    _case("creep", fixes=CREEP, thermo_extra=" f_creep[1] f_creep[2] f_creep[3]",
          splits=(100, 105)),
    _case("creep-2ranks", fixes=CREEP, thermo_extra=" f_creep[1] f_creep[2] f_creep[3]",
          nprocs=2, splits=(100,)),
    _case("walls", fixes=WALLS, boundary="f f p",
          thermo_extra=" f_floor f_sides f_lid f_slope f_slope[6]"),
    _case("walls-polyline", fixes=POLY, boundary="f f p", thermo_extra=" f_floor f_floor[6]"),
    _case("walls-polyline-2ranks", fixes=POLY, boundary="f f p",
          thermo_extra=" f_floor f_floor[6]", nprocs=2),
    _case("feed", fixes=FEED, boundary="f f p",
          thermo_extra=" f_push[1] f_push[2] f_push[3] f_push[4]"),
    # a NULL component is integrated by velocity Verlet: undamped, as nve-verlet above
    dict(_case("feed-null", fixes=FEED.replace("0.4 0.1", "0.4 NULL"), boundary="f f p",
               thermo_extra=" f_push[1] f_push[3]"),
         styles=CONTACT.format(opts="", fric="").replace("100.0 0.2", "100.0 0.0")
         + "bond_style icedem/beam\n" + "bond_coeff 1 100.0 10.0 0.0 0.0 0.02\n"),
    _case("buoyancy", fixes=SEA, boundary="f f p", thermo_extra=" f_sea"),
]


def _settings(case):
    return RUN + f"""thermo_style custom step ebond epair ke press{case['thermo_extra']}
thermo_modify format float %.17g
thermo 5
"""


def _dump(every, name):
    return (f"dump d all custom {every} {name} id x y vx vy omegaz fx fy tqz\n"
            "dump_modify d format float %.17g sort id\n")


def _snapshots(path):
    lines, snaps, k = Path(path).read_text().splitlines(), {}, 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            snaps[step] = lines[k + 9:k + 9 + n]
            k += 9 + n
        else:
            k += 1
    return snaps


def _rows(out):
    """{step: thermo line} of all thermo blocks (later blocks win)."""
    rows = {}
    for line in thermo_lines(out):
        if not line.startswith("Step"):
            rows[int(line.split()[0])] = line
    return rows


def _lattice(wd, periodic):
    # thermal motion strong enough that beams break and discs touch
    write_lattice(wd / "data.lat", 14, 14, periodic=periodic, seed=7, vscale=0.3,
                  wscale=1.0, drift=(0.0, 0.0))


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_split_and_restart_are_bitwise(tmp_path, case):
    periodic = case["boundary"] == "p p p"
    settings = _settings(case)
    head = deck_header(boundary=case["boundary"], cutoff=3.0) + \
        f"read_data {tmp_path / 'data.lat'}\nset group all density/disc 1.0\n" + case["styles"] \
        + case["fixes"]
    _lattice(tmp_path, periodic)
    npr = case["nprocs"]
    for n in case["splits"]:
        wd = tmp_path / f"n{n}"
        deck_a = head + settings + _dump(5, "dump.A") + f"run {2 * n}\n"
        deck_s = head + settings + _dump(5, "dump.S") + f"run {n}\nrun {n}\n"
        deck_b1 = head + settings + _dump(5, "dump.B1") + f"run {n}\nwrite_restart state.rst\n"
        deck_b2 = ("read_restart state.rst\ncompute_modify thermo_temp extra/dof 2\n"
                   + case["fixes"] + settings + _dump(5, "dump.B2") + f"run {n}\n")
        _, out_a = run_lmp(deck_a, wd, nprocs=npr, name="in.A", timeout=300)
        _, out_s = run_lmp(deck_s, wd, nprocs=npr, name="in.S", timeout=300)
        _, out_b1 = run_lmp(deck_b1, wd, nprocs=npr, name="in.B1", timeout=300)
        _, out_b2 = run_lmp(deck_b2, wd, nprocs=npr, name="in.B2", timeout=300)

        ra, rs = _rows(out_a), _rows(out_s)
        rb = {**_rows(out_b1), **_rows(out_b2)}
        assert sorted(ra) == sorted(rs) == sorted(rb)
        for step in sorted(ra):
            assert rs[step] == ra[step], f"split run at step {n}: thermo differs at {step}"
            assert rb[step] == ra[step], f"restart at step {n}: thermo differs at {step}"
        da, ds = _snapshots(wd / "dump.A"), _snapshots(wd / "dump.S")
        db = {**_snapshots(wd / "dump.B1"), **_snapshots(wd / "dump.B2")}
        for step in (n, 2 * n):
            if step % 5:
                continue
            assert ds[step] == da[step], f"split at {n}: per-atom state differs at {step}"
            assert db[step] == da[step], f"restart at {n}: per-atom state differs at {step}"

        # the case is not trivial: things happen after the split
        cols, rows = thermo(out_a)[-1]
        assert rows[-1][cols.index("KinEng")] > 0.0
        if "polyline" in case["name"]:      # discs on the polyline floor after the split
            assert rows[-1][cols.index("f_floor")] > 0.0, rows[-1]
        if "creep" in case["name"]:
            c1, c2 = cols.index("f_creep[1]"), cols.index("f_creep[2]")
            half = rows[:, 0] == n
            assert rows[-1, c1] > rows[half, c1][0] > 0, "creep breaks before and after the split"
            assert rows[-1, c2] > rows[half, c2][0] > 0, "creep creation before and after"
        if "break" in case["name"] and "no" not in case["name"]:
            assert _count_beams(wd, n), "no beam breaks after the split: the case tests nothing"


def _count_beams(wd, n):
    """True if beams break before and after step n (the continuous run, again)."""
    deck = (wd / "in.A").read_text().replace(
        "dump d all custom", "compute nbm all icedem/beams\nthermo_style custom step c_nbm[1]\n"
        "thermo 5\ndump d all custom")
    _, out = run_lmp(deck, wd / "count", name="in.count", timeout=300)
    cols, rows = thermo(out)[-1]
    broken, steps = rows[:, cols.index("c_nbm[1]")], rows[:, 0]
    return broken[steps == 2 * n][0] > broken[steps == n][0] > 0


# ---------------------------------------------------------------------------
# the table covers every keyword

def _keywords(src):
    text = (SRC / src).read_text()
    words = set(re.findall(r'strcmp\(arg\[iarg(?: \+ \d)?\], "([A-Za-z/_]+)"\)', text))
    words |= set(re.findall(r'strcmp\(kw, "([A-Za-z/_]+)"\)', text))
    words |= set(re.findall(r'strcmp\(arg\[4\], "([A-Za-z/_]+)"\)', text))
    return words - {"NULL"}


@pytest.mark.parametrize("src,style", [
    ("bond_icedem_beam.cpp", "bond_style icedem/beam"),
    ("pair_icedem_contact.cpp", "pair_style icedem/contact"),
    ("fix_icedem_nve.cpp", "icedem/nve"),
    ("fix_icedem_creep.cpp", "icedem/creep"),
    ("fix_icedem_wall.cpp", "icedem/wall"),
    ("fix_icedem_buoyancy.cpp", "icedem/buoyancy"),
    ("fix_icedem_feed.cpp", "icedem/feed"),
])
def test_every_keyword_is_in_the_table(src, style):
    used = " ".join(c["styles"] + c["fixes"] for c in CASES)
    lines = [ln for ln in used.splitlines() if style in ln or (style.startswith("pair")
                                                                and ln.startswith("pair_coeff"))]
    words = set(" ".join(lines).split())
    kws = _keywords(src)
    assert kws, f"no keywords found in {src}: the pattern no longer matches the parser"
    missing = sorted(kws - words)
    assert not missing, f"{style}: keywords {missing} have no case in CASES (test_persistence.py)"


def test_keyword_scan_finds_known_keywords():
    assert {"break", "energy", "strain", "stress", "no"} <= _keywords("bond_icedem_beam.cpp")
    assert {"seed", "create", "maxbeams"} <= _keywords("fix_icedem_creep.cpp")
    assert {"max/contacts", "friction"} <= _keywords("pair_icedem_contact.cpp")


# ---------------------------------------------------------------------------
# the beam reference state travels with the data file (section IcedemBeams)

def _strained(wd, nprocs):
    """A periodic lattice, run, then displaced and rotated (pre-stressed beams);
    writes data file w.data and the forces of that state (dump.w)."""
    write_lattice(wd / "data.lat", 12, 12, periodic=True, seed=3, vscale=0.3, wscale=1.0)
    deck = deck_header(boundary="p p p", cutoff=3.0) + """read_data data.lat
set group all density/disc 1.0
pair_style icedem/contact
pair_coeff * * 100.0 0.2
bond_style icedem/beam break stress
bond_coeff 1 100.0 10.0 0.5 0.05 1e9
fix 1 all icedem/nve
timestep 0.005
run 100
displace_atoms all random 0.03 0.03 0.0 4321 units box
set atom 5 quat 0 0 1 17.0
set atom 23 quat 0 0 1 -11.0
write_data w.data
""" + _force_dump("dump.w") + "run 0\n"
    _, out = run_lmp(deck, wd, nprocs=nprocs, name="in.w", timeout=120)
    return out


def _force_dump(name):
    return (f"thermo_style custom step ebond\nthermo_modify format float %.17g\n"
            f"dump f all custom 1 {name} id fx fy tqz\ndump_modify f format float %.17g sort id\n")


READ_DECK = """pair_style icedem/contact
bond_style icedem/beam break stress
read_data w.data fix ICEDEM_BEAM_HISTORY NULL IcedemBeams
fix 1 all icedem/nve
"""


def _forces(path):
    snap = _snapshots(path)
    return np.array([[float(v) for v in s.split()] for s in snap[max(snap)]])


@pytest.mark.parametrize("nw,nr", [(1, 1), (1, 2), (2, 1)], ids=["1to1", "1to2", "2to1"])
def test_data_file_keeps_prestressed_lattice(tmp_path, nw, nr):
    out_w = _strained(tmp_path, nw)
    text = (tmp_path / "w.data").read_text()
    assert "\nIcedemBeams" in text
    deck = deck_header(boundary="p p p", cutoff=3.0) + READ_DECK + _force_dump("dump.r") \
        + "run 0\n"
    _, out_r = run_lmp(deck, tmp_path, nprocs=nr, name="in.r", timeout=120)
    fw, fr = _forces(tmp_path / "dump.w"), _forces(tmp_path / "dump.r")
    assert fw.shape == fr.shape and fw.shape[0] == 144
    np.testing.assert_array_equal(fw[:, 0], fr[:, 0])
    scale = np.abs(fw[:, 1:]).max()
    assert scale > 1.0  # pre-stressed: if the references were lost, forces would be ~0
    np.testing.assert_allclose(fr[:, 1:], fw[:, 1:], rtol=0, atol=1e-12 * scale)
    ew = thermo(out_w)[-1][1][-1][1]
    er = thermo(out_r)[-1][1][-1][1]
    assert ew > 1.0 and er == pytest.approx(ew, rel=1e-12)


def test_data_file_without_the_fix_keyword_is_an_error(tmp_path):
    _strained(tmp_path, 1)
    deck = deck_header(boundary="p p p", cutoff=3.0) + \
        "pair_style icedem/contact\nbond_style icedem/beam\nread_data w.data\n"
    rc, out = run_lmp(deck, tmp_path, check=False, name="in.e", timeout=60)
    assert rc != 0 and "Unknown identifier in data file: IcedemBeams" in out


def test_bond_style_again_keeps_the_reference_state(tmp_path):
    """Giving bond_style icedem/beam again (another break mode) keeps the beams'
    rest state: the energy of a pre-stressed lattice does not change."""
    _strained(tmp_path, 1)
    deck = deck_header(boundary="p p p", cutoff=3.0) + READ_DECK + _force_dump("dump.1") + \
        "run 0\nbond_style icedem/beam break strain\nbond_coeff 1 100.0 10.0 0.5 0.05 0.5\n" \
        + "undump f\n" + _force_dump("dump.2") + "run 0\n"
    _, out = run_lmp(deck, tmp_path, name="in.again", timeout=60)
    e1, e2 = thermo(out)[-2][1][-1][1], thermo(out)[-1][1][-1][1]
    assert e1 > 1.0 and e2 == e1
    np.testing.assert_array_equal(_forces(tmp_path / "dump.1"), _forces(tmp_path / "dump.2"))


def test_data_file_keeps_friction_springs(tmp_path):
    """With friction, the tangential springs of the contacts (fix ICEDEM_CONTACT_HISTORY)
    travel in section IcedemContacts: after read_data the forces and torques are those
    of the written state to 1e-12, and without the section they are not."""
    write_lattice(tmp_path / "data.lat", 12, 12, periodic=True, seed=3, vscale=0.6, wscale=2.0)
    styles = """pair_style icedem/contact
pair_coeff * * 100.0 0.2 friction 0.5 50.0 0.1
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.5 0.05 0.02
"""
    deck = deck_header(boundary="p p p", cutoff=3.0) + "read_data data.lat\n" \
        "set group all density/disc 1.0\n" + styles + """fix 1 all icedem/nve
timestep 0.005
run 300
write_data w.data
""" + _force_dump("dump.w") + "run 0\n"
    run_lmp(deck, tmp_path, name="in.fw", timeout=120)
    text = (tmp_path / "w.data").read_text()
    assert "\nIcedemContacts" in text
    lines = text.split("\nIcedemContacts", 1)[1].splitlines()[2:]
    lines = lines[:lines.index("")] if "" in lines else lines    # up to the next section
    springs = sum(int(ln.split()[1]) for ln in lines)
    assert springs > 10    # contacts with a loaded tangential spring
    read = """pair_style icedem/contact
bond_style icedem/beam
read_data w.data fix ICEDEM_BEAM_HISTORY NULL IcedemBeams {contacts}
fix 1 all icedem/nve
"""
    fw = _forces(tmp_path / "dump.w")
    scale = np.abs(fw[:, 1:]).max()
    res = {}
    for name, contacts in (("with", "fix ICEDEM_CONTACT_HISTORY NULL IcedemContacts"),
                           ("without", "")):
        data = "w.data"
        if not contacts:    # the same file without its IcedemContacts section
            keep, skip = [], False
            for ln in text.splitlines():
                if ln[:1].isalpha():    # a section keyword line
                    skip = ln.startswith("IcedemContacts")
                if not skip:
                    keep.append(ln)
            (tmp_path / "nocontacts.data").write_text("\n".join(keep) + "\n")
            data = "nocontacts.data"
        d = deck_header(boundary="p p p", cutoff=3.0) + \
            read.format(contacts=contacts).replace("w.data", data) + _force_dump(f"dump.{name}") \
            + "run 0\n"
        run_lmp(d, tmp_path, nprocs=2, name=f"in.{name}", timeout=120)
        res[name] = _forces(tmp_path / f"dump.{name}")
    np.testing.assert_allclose(res["with"][:, 1:], fw[:, 1:], rtol=0, atol=1e-12 * scale)
    assert np.abs(res["without"][:, 1:] - fw[:, 1:]).max() > 1e-6 * scale
