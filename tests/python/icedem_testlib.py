"""Shared helpers of the ICEDEM test suite.

- write_data(): a bpm/sphere data file from numpy arrays (discs + beams),
  a thin wrapper of icedem.scene.write_data (1-based bonds, checks relaxed)
- deck_header(): icedem.scene.deck_header, the settings every ICEDEM deck
  needs (2d, newton on off, ...)
- run_lmp(): icedem.runtime.run_deck with the lmp of this environment on N
  MPI ranks, returning (rc, output)
- thermo(): parse thermo blocks of a LAMMPS log into numpy arrays
- in-process LAMMPS: icedem.runtime.lammps(); open_discs() a few discs of
  one radius in it (the wall tests), sorted_atoms() and fix_vector() to read
  them back
"""

import re

import numpy as np

from icedem.io import read_thermo
from icedem.runtime import lammps, lmp_command, mpirun_command, run_deck  # noqa: F401
from icedem.scene import deck_header  # noqa: F401
from icedem.scene import write_data as _scene_write_data


def write_data(path, x, radius, bonds=(), box=None, types=None, extra_bonds=4,
               extra_special=8, vel=None, quat_angle=None, bond_types=None, nbondtypes=1,
               density=1.0):
    """Write a bpm/sphere data file with ``icedem.scene.write_data``.

    x: (N, 2) positions; radius: (N,); bonds: iterable of (i, j) 1-based atom IDs.
    box: (xlo, xhi, ylo, yhi); default: 10 radii of margin around the discs.
    vel: optional (N, 3) columns vx vy wz (omega z).  quat_angle is accepted
    and ignored (set rotations in the deck: ``set_quat_angles``).
    The density column is the sphere density LAMMPS uses; set the disc mass in
    the deck with `set group all density/disc RHO`.
    The tests build small, deliberately odd scenes (lone discs, overlapping
    bonded pairs), so two scene guarantees are relaxed here: discs without
    a beam and overlapping bonded pairs are allowed.
    """
    b = np.asarray(list(bonds), np.int64).reshape(-1, 2) - 1
    _scene_write_data(path, x, radius, b, box, types=types, density=density, vel=vel,
                      bond_types=bond_types, nbondtypes=nbondtypes, extra_bonds=extra_bonds,
                      extra_special=extra_special, title="ICEDEM test data",
                      allow_isolated=True, max_overlap=None)
    return path


def ramp_deck(style, threshold, ks, kb, v=0.01, dt=0.01, nsteps=400, fmt="%.15g",
              computes="", extra=""):
    """Two discs (data.two, 1 m apart, one beam): disc 1 held, disc 2 moved at
    speed v, so eps(step) = v*step*dt; thermo every step of step, v_eps,
    ebond and c_beams[1..3].  ``computes`` goes after compute icedem/beams,
    ``extra`` just before the run."""
    return deck_header(cutoff=3.0, boundary="f f p") + f"""read_data data.two
set group all density/disc 1.0
pair_style zero 1.0
pair_coeff * *
bond_style icedem/beam {style}
bond_coeff 1 {ks} {kb} 0.0 0.0 {threshold!r}
group mover id 2
fix 1 mover move linear {v} 0.0 0.0
variable eps equal (x[2]-x[1]-1.0)/1.0
compute beams all icedem/beams
{computes}thermo_style custom step v_eps ebond c_beams[1] c_beams[2] c_beams[3]
thermo_modify format float {fmt}
thermo 1
timestep {dt}
{extra}
run {nsteps}
"""


def fracture_setup(read="read_data ../data.lat"):
    """A periodic lattice (lattice_gen.write_lattice) that fractures: contact
    pair style, energy-threshold beams (E_c = 0.02), fixed neighbour
    rebuilds (every 20 steps) and no atom sorting, so runs on 1 and 2 ranks
    and restarts compare exactly."""
    return deck_header(cutoff=3.0, boundary="p p p") + read + "\n" + """set group all density/disc 1.0
atom_modify sort 0 0.0
pair_style icedem/contact
pair_coeff * * 100.0 0.2
bond_style icedem/beam
bond_coeff 1 100.0 10.0 0.5 0.05 0.02
fix 1 all icedem/nve
timestep 0.005
neighbor 0.3 bin
neigh_modify every 20 delay 0 check no
"""


def set_quat_angles(phi):
    """LAMMPS commands that set disc rotations phi (radians) by atom ID."""
    out = []
    for k, p in enumerate(np.asarray(phi, float)):
        out.append(f"set atom {k + 1} quat 0 0 1 {float(np.degrees(p))!r}")
    return "\n".join(out) + "\n"


def run_lmp(deck, workdir, nprocs=1, check=True, name="in.test", timeout=600):
    """Run a deck (text) in workdir with lmp on nprocs ranks; return (rc, output).

    ``icedem.runtime.run_deck`` as a subprocess."""
    r = run_deck(deck, workdir, nprocs=nprocs, check=check, name=name, timeout=timeout)
    return r.returncode, r.output


def open_discs(workdir, x, radius, rho, beam, dt, vel=None, bonds=(), box=None,
                boundary="f f p", data="discs.data"):
    """In-process LAMMPS with discs of one radius at x (read from a data file
    written into workdir), no pair forces (pair_style zero), the beam style
    and coefficients of ``beam`` (deck text), fix icedem/nve, time step dt and
    neighbour lists rebuilt as needed; the caller adds walls and runs."""
    write_data(workdir / data, np.asarray(x, float), np.full(len(x), radius), bonds=bonds,
               box=box, vel=vel)
    L = lammps()
    L.command(f"shell cd {workdir}")
    L.commands_string(deck_header(boundary=boundary, cutoff=3.0) + f"read_data {data}\n"
                      f"set group all density/disc {rho}\n"
                      "pair_style zero 1.0\npair_coeff * *\n" + beam
                      + f"fix nve all icedem/nve\ntimestep {dt}\n"
                      "neighbor 0.3 bin\nneigh_modify every 1 delay 0 check yes\n")
    return L


def sorted_atoms(L, name, ncol=2):
    """A per-atom array of an in-process LAMMPS in atom-ID order (the first
    ncol columns of a per-atom vector quantity)."""
    n = L.extract_global("nlocal")
    ids = np.array(L.numpy.extract_atom("id")[:n])
    a = np.array(L.numpy.extract_atom(name)[:n])
    a = a[np.argsort(ids)]
    return a[:, :ncol] if a.ndim == 2 else a


def fix_vector(L, fid, i):
    """Element i of fix fid's global vector."""
    return L.extract_fix(fid, 0, 1, i)


def glacier_thermo_lines(text):
    """{step: last thermo line of that step} of a log of examples/glacier/in.glacier
    (the 11 phase-2 columns), for digit-exact comparisons of two runs."""
    out = {}
    for line in text.splitlines():
        w = line.split()
        if len(w) == 11 and w[0].isdigit():
            out[int(w[0])] = line.strip()
    return out


def lammps_error(output):
    """The text of the first 'ERROR' line of a LAMMPS output, or None."""
    m = re.search(r"^ERROR.*$", output, re.M)
    return m.group(0) if m else None


def thermo(output):
    """Parse all thermo blocks: list of (column names, 2d array of floats)."""
    return read_thermo(output)


def thermo_lines(output):
    """The raw thermo lines (strings) of all blocks, for digit-exact comparisons."""
    out = []
    lines = output.splitlines()
    k = 0
    while k < len(lines):
        if lines[k].strip().startswith("Step "):
            ncol = len(lines[k].split())
            out.append(lines[k].strip())
            k += 1
            while k < len(lines) and len(lines[k].split()) == ncol:
                try:
                    [float(p) for p in lines[k].split()]
                except ValueError:
                    break
                out.append(lines[k].strip())
                k += 1
        else:
            k += 1
    return out
