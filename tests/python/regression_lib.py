# SPDX-License-Identifier: GPL-2.0-or-later
"""Regression tests of the ICEDEM force styles against stored reference data.

In the spirit of LAMMPS' unittest/force-styles: one YAML file per style
variant in tests/python/reference_data/ holds the system (data file and the
commands that deform it), the style commands, and the numbers the plugin
gave when the file was made (tests/python/make_regression_reference.py):
global energy, virial, per-atom forces, torques and energies at init
(`run 0`), after a short run, after write_restart / read_restart / run 0 in
a new process, and the per-bond / per-pair values of compute bond/local and
compute pair/local (the styles' single()).

Everything here is shared by the generator and the test, so both build the
same decks from the data stored in the YAML file.

The system: a periodic triangular lattice of 8 x 6 slightly polydisperse
discs (tests/python/lattice_gen.py), beams between neighbours.  A first
`run 0` gives every beam its stress-free rest state; then each disc is moved
by a random displacement and turned by a random angle (`set atom ... x y`,
`set atom ... quat`), so beams are stretched, compressed and bent (some end
rotations beyond the small-angle series, above 7 degrees) and discs overlap;
random velocities and spins (data file) make the damping act.  The pair
variants keep every third beam (bond_style zero): bonded pairs are skipped
by the contact style, the others touch.

All numbers are written with %.17g, which reads back to the same double.
"""

from pathlib import Path

import numpy as np
import yaml

import tempfile

from icedem_testlib import deck_header, run_lmp, thermo_lines, write_data
from lattice_gen import tri_lattice

HERE = Path(__file__).resolve().parent
REFDIR = HERE / "reference_data"

DT = 0.005
NSTEPS = 40
CUTOFF = 2.5
SEED = 12

# the style variants: name -> (kind, style commands); LOCAL_OFF: variants without
# compute pair/local (with friction the pair style uses a full size neighbour
# list, and LAMMPS stops compute pair/local and property/local with "Requested
# neighbor pair method does not exist": test_pair_local_with_friction)
BEAM_COEFF = "bond_coeff 1 100.0 10.0 {smu} {bmu} {ec}\n"
VARIANTS = {
    "beam-energy": ("bond", "bond_style icedem/beam break energy\n"
                    + BEAM_COEFF.format(smu=0.0, bmu=0.0, ec=1.0e3)),
    "beam-strain": ("bond", "bond_style icedem/beam break strain\n"
                    + BEAM_COEFF.format(smu=0.0, bmu=0.0, ec=0.5)),
    "beam-stress": ("bond", "bond_style icedem/beam break stress\n"
                    + BEAM_COEFF.format(smu=0.0, bmu=0.0, ec=1.0e3)),
    "beam-no": ("bond", "bond_style icedem/beam break no\n"
                + BEAM_COEFF.format(smu=0.0, bmu=0.0, ec=1.0)),
    "beam-damped": ("bond", "bond_style icedem/beam\n"
                    + BEAM_COEFF.format(smu=0.5, bmu=0.05, ec=1.0e3)),
    "contact": ("pair", "pair_style icedem/contact\npair_coeff * * 100.0 0.2\n"),
    "contact-friction": ("pair", "pair_style icedem/contact max/contacts 8\n"
                         "pair_coeff * * 100.0 0.2 friction 0.5 50.0 0.1\n"),
}

LOCAL_OFF = {"contact-friction"}

# columns of the stored arrays
ATOM_INIT = ["id", "fx", "fy", "tqz", "c_eatom"]
ATOM_RUN = ["id", "x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz", "c_eatom"]
BOND_LOCAL = ["id1", "id2", "dist", "engpot", "force", "fx", "fy", "l0", "strain",
              "theta1", "theta2"]
PAIR_LOCAL = ["id1", "id2", "dist", "eng", "force", "fx", "fy"]
GLOBAL = ["energy", "pxx", "pyy", "pzz", "pxy", "pxz", "pyz"]


# ---------------------------------------------------------------------------
# the system

def make_system(kind, seed=SEED):
    """Data file text and the deforming commands (text) of the test system."""
    x, radius, bonds, box = tri_lattice(8, 6, a=1.0, rnoise=0.04, xnoise=0.02, C=1.2,
                                        periodic=True, seed=seed)
    rng = np.random.default_rng(seed + 1)
    n = len(x)
    vel = np.zeros((n, 3))
    vel[:, :2] = rng.uniform(-0.3, 0.3, (n, 2))
    vel[:, 2] = rng.uniform(-1.0, 1.0, n)
    disp = rng.uniform(-0.04, 0.04, (n, 2))
    phi = rng.uniform(-10.0, 10.0, n)    # degrees
    if kind == "pair":
        bonds = bonds[::3]
    # the scene layer's writer (icedem.scene.write_data through the test helper)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "data.reg"
        write_data(path, x, radius, bonds, box, vel=vel, extra_bonds=4, extra_special=8)
        data = path.read_text()
    deform = "".join(
        f"set atom {k + 1} x {float(x[k, 0] + disp[k, 0])!r} y {float(x[k, 1] + disp[k, 1])!r}\n"
        f"set atom {k + 1} quat 0 0 1 {float(phi[k])!r}\n" for k in range(n))
    return data, deform


# ---------------------------------------------------------------------------
# decks

SETTINGS = f"""atom_modify sort 0 0.0
timestep {DT}
neighbor 0.3 bin
neigh_modify every 1 delay 0 check no
"""


def _measure(kind, local=True):
    """Computes for the stored quantities (kind = 'bond' or 'pair')."""
    eng = "ebond" if kind == "bond" else "epair"
    out = (f"compute eatom all pe/atom {kind}\n"
           f"compute vir all pressure NULL {kind}\n"
           f"thermo_style custom step {eng} c_vir[1] c_vir[2] c_vir[3] c_vir[4] c_vir[5] "
           "c_vir[6]\n"
           "thermo_modify format float %.17g norm no\n")
    if not local:
        pass
    elif kind == "bond":
        out += ("compute bl all bond/local dist engpot force fx fy b1 b2 b3 b4\n"
                "compute bi all property/local batom1 batom2\n")
    else:
        out += ("compute pl all pair/local dist eng force fx fy\n"
                "compute pi all property/local patom1 patom2\n")
    return out


def _dumps(kind, tag, every, atom_cols, local=True):
    loc = "c_bi[*] c_bl[*]" if kind == "bond" else "c_pi[*] c_pl[*]"
    out = (f"dump {tag}a all custom {every} {tag}.atoms {' '.join(atom_cols)}\n"
           f"dump_modify {tag}a format float %.17g sort id\n")
    if local:
        out += (f"dump {tag}l all local {every} {tag}.local {loc}\n"
                f"dump_modify {tag}l format float %.17g\n")
    return out


def _undump(tag, local=True):
    return f"undump {tag}a\n" + (f"undump {tag}l\n" if local else "")


def head(kind, styles, datafile="data.reg"):
    other = "pair_style zero 1.0\npair_coeff * *\n" if kind == "bond" else \
        "bond_style zero\nbond_coeff *\n"
    return (deck_header(boundary="p p p", cutoff=CUTOFF) + f"read_data {datafile}\n"
            "set group all density/disc 1.0\n" + other + styles + SETTINGS)


def deck_main(kind, styles, deform, nsteps=NSTEPS, restart=True, local=True):
    """Stage 0 (rest state), deform, init (run 0), run nsteps, write_restart."""
    d = head(kind, styles) + "run 0 post no\n" + deform + "reset_timestep 0\n" \
        + _measure(kind, local) + "fix 1 all icedem/nve\n" \
        + "thermo 1\n" + _dumps(kind, "init", 1, ATOM_INIT, local) + "run 0 post no\n" \
        + _undump("init", local) + f"thermo {nsteps}\n" \
        + _dumps(kind, "run", nsteps, ATOM_RUN, local) + f"run {nsteps} post no\n" \
        + _undump("run", local)
    if restart:
        d += "write_restart state.rst\n"
    return d


def deck_restart(kind, local=True):
    """A new process: read_restart, run 0 (styles and their state from the file)."""
    return ("read_restart state.rst\n" + SETTINGS + _measure(kind, local) + "thermo 1\n"
            + _dumps(kind, "restart", 1, ATOM_INIT, local) + "run 0 post no\n")


# ---------------------------------------------------------------------------
# reading the output

def read_atoms(path, last=True):
    """Per-atom rows of the last (or first) snapshot of a custom dump, as text lines."""
    return _snap(path, last)


def read_local(path, last=True):
    """Rows of a local dump (last snapshot), sorted by the two atom IDs."""
    rows = _snap(path, last)
    key = [tuple(int(float(v)) for v in r.split()[:2]) for r in rows]
    return [r for _, r in sorted(zip(key, rows), key=lambda t: t[0])]


def _snap(path, last):
    lines = Path(path).read_text().splitlines()
    snaps, k = [], 0
    while k < len(lines):
        if lines[k].startswith("ITEM: NUMBER OF"):
            n = int(lines[k + 1])
            j = k + 2
            while not lines[j].startswith("ITEM: ATOMS") and not lines[j].startswith(
                    "ITEM: ENTRIES"):
                j += 1
            snaps.append([" ".join(s.split()) for s in lines[j + 1:j + 1 + n]])
            k = j + 1 + n
        else:
            k += 1
    return snaps[-1] if last else snaps[0]


def read_globals(out):
    """Thermo rows {step: line without the step} (later blocks win)."""
    rows = {}
    for line in thermo_lines(out):
        if not line.startswith("Step"):
            p = line.split()
            rows[int(p[0])] = " ".join(p[1:])
    return rows


def run_variant(kind, styles, data, deform, wd, nprocs=1, restart=True, nsteps=NSTEPS,
                local=True):
    """Run the variant's decks in wd; return {section: text lines} (the local
    sections are empty lists with local=False)."""
    wd = Path(wd)
    wd.mkdir(parents=True, exist_ok=True)
    (wd / "data.reg").write_text(data)
    _, out = run_lmp(deck_main(kind, styles, deform, nsteps=nsteps, local=local), wd,
                     nprocs=nprocs, name="in.main", timeout=300)
    g = read_globals(out)
    loc = (lambda f: read_local(wd / f)) if local else (lambda f: [])
    res = {"init_global": [g[0]], "init_atoms": read_atoms(wd / "init.atoms"),
           "init_local": loc("init.local"),
           "run_global": [g[nsteps]], "run_atoms": read_atoms(wd / "run.atoms"),
           "run_local": loc("run.local")}
    if restart:
        _, out = run_lmp(deck_restart(kind, local), wd, nprocs=nprocs, name="in.restart",
                         timeout=300)
        g = read_globals(out)
        res.update({"restart_global": [g[nsteps]],
                    "restart_atoms": read_atoms(wd / "restart.atoms"),
                    "restart_local": loc("restart.local")})
    return res


def columns(section, kind):
    if section.endswith("_global"):
        return GLOBAL
    if section.endswith("_local"):
        return BOND_LOCAL if kind == "bond" else PAIR_LOCAL
    return ATOM_RUN if section == "run_atoms" else ATOM_INIT


SECTIONS = ["init_global", "init_atoms", "init_local", "run_global", "run_atoms", "run_local",
            "restart_global", "restart_atoms", "restart_local"]


# ---------------------------------------------------------------------------
# YAML files

def ref_path(name):
    return REFDIR / f"{name}.yaml"


def _block(lines):
    return "\n".join(lines) + "\n"


def write_reference(path, name, kind, styles, data, deform, res, lammps_version):
    """Write one YAML reference file (block scalars of %.17g text)."""
    doc = {"variant": name, "kind": kind, "lammps_version": lammps_version,
           "generator": "tests/python/make_regression_reference.py",
           "nsteps": NSTEPS, "timestep": DT, "local": name not in LOCAL_OFF,
           "styles": styles,
           "data_file": data, "deform": deform}
    for s in SECTIONS:
        doc[s + "_columns"] = " ".join(columns(s, kind))
        doc[s] = _block(res[s])

    class _Dumper(yaml.SafeDumper):
        pass

    def _str(dumper, value):
        style = "|" if "\n" in value else None
        return dumper.represent_scalar("tag:yaml.org,2002:str", value, style=style)

    _Dumper.add_representer(str, _str)
    Path(path).write_text("---\n" + yaml.dump(doc, Dumper=_Dumper, sort_keys=False,
                                              width=200) + "...\n")


def load_reference(name):
    path = ref_path(name)
    if not path.exists():
        raise FileNotFoundError(f"{path} missing: run tests/python/make_regression_reference.py "
                                "(the test never makes it itself)")
    return yaml.safe_load(path.read_text())


def to_array(lines):
    """Text lines of numbers -> 2d float array (%.17g reads back exactly)."""
    if isinstance(lines, str):
        lines = [s for s in lines.splitlines() if s.strip()]
    if not lines:
        return np.zeros((0, 0))
    return np.array([[float(v) for v in s.split()] for s in lines], float)


# ---------------------------------------------------------------------------
# the comparison

def compare(ref, got, cols, rtol=0.0, label=""):
    """Compare two tables of numbers column by column.

    Integer ID columns (id, id1, id2) must match exactly.  Every other column
    c must satisfy max |got - ref| <= rtol * max(max |ref[c]|, tiny) (the
    error relative to the largest value of that column, as LAMMPS' force-style
    tests do with their epsilon); rtol = 0 asks for bitwise equality.
    Returns a list of messages, empty when the tables agree.
    """
    ref, got = to_array(ref), to_array(got)
    if ref.shape != got.shape:
        return [f"{label}: shape {got.shape} != reference {ref.shape}"]
    msgs = []
    for c, name in enumerate(cols):
        r, g = ref[:, c], got[:, c]
        if name.startswith("id"):
            if not np.array_equal(r, g):
                msgs.append(f"{label}: {name} differs")
            continue
        err = np.abs(g - r)
        scale = max(float(np.max(np.abs(r))) if len(r) else 0.0, 1e-300)
        if rtol == 0.0:
            bad = np.nonzero(g != r)[0]
        else:
            bad = np.nonzero(err > rtol * scale)[0]
        if len(bad):
            k = bad[np.argmax(err[bad])]
            msgs.append(f"{label}: column {name}, {len(bad)} values differ; worst row {k}: "
                        f"{float(g[k])!r} vs reference {float(r[k])!r} (rel. to column max "
                        f"{err[k] / scale:.3g}, rtol {rtol:g})")
    return msgs
