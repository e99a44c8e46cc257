"""Measured elastic moduli of a periodic beam lattice (doc/model.md section 7).

Three ways to get the 2D stiffness matrix C (Voigt order xx, yy, xy with the
engineering shear strain gamma = 2 e_xy, so C66 = mu) of a lattice of discs
joined by ``bond_style icedem/beam`` beams:

- ``affine_stiffness``: every beam follows the affine strain (Eq. 8's
  assumption) but with the lattice's real beam orientations; equals Eq. 8
  exactly for an isotropic orientation distribution.
- ``linear_stiffness``: the exact linear (small-strain, quasi-static) answer
  with non-affine relaxation of the disc positions and rotations, from a
  sparse least-squares solve of the linearised beam energy (numpy/scipy).
- ``measure_moduli``: LAMMPS itself (the deck ``MODULI_DECK``, the same text
  as examples/moduli/in.moduli): an affine strain is imposed on the periodic
  box (``change_box ... remap``), the discs relax by damped dynamics
  (``fix icedem/nve`` + ``fix viscous`` + ``fix viscous/sphere``) until the
  stress changes by less than ``tol`` (relative) over a chunk of steps, and
  the stress is read from ``compute pressure NULL virial``.

Units.  In a 2D LAMMPS run (``dimension 2``) the pressure is the virial
divided by the AREA lx * ly (the z extent of the data file does not enter),
so with forces per unit depth the stress is force / length, i.e. Pa for a
disc of unit depth in SI units: the same units as Eq. 8's moduli.

From C: ``isotropic_moduli`` gives Y = (C11^2 - C12^2)/C11 and nu = C12/C11
(2D, with C11 the mean of C11 and C22), and the isotropy check
C66 vs (C11 - C12)/2.
"""

import re
import tempfile
from pathlib import Path

import numpy as np

__all__ = ["beam_geometry", "affine_energy", "affine_stiffness", "linear_stiffness",
           "isotropic_moduli", "write_lattice_data", "stable_timestep", "damping_rates",
           "MODULI_DECK", "moduli_variables", "write_moduli_params", "measure_moduli",
           "Lattice", "make_periodic_lattice", "jittered_periodic_lattice", "open_in_y"]


# ---------------------------------------------------------------------------
# geometry
# ---------------------------------------------------------------------------

def beam_geometry(x, pairs, shift, box):
    """Reference beam vectors d0 = x_j + shift L - x_i, (M, 2)."""
    x = np.asarray(x, float)[:, :2]
    L = np.array([box[1] - box[0], box[3] - box[2]], float)
    p = np.asarray(pairs, np.int64)
    return x[p[:, 1]] + np.asarray(shift, float) * L - x[p[:, 0]]


def affine_energy(d0, F, phi, ks, kb):
    """Exact (nonlinear) beam energy when every beam vector is mapped by the
    2x2 matrix F and every disc turned by the same angle phi (from a
    stress-free reference with zero end rotations):
    sum 1/2 ks eps^2 + 1/2 kb (theta_a^2 + theta_b^2), theta = phi - d alpha."""
    d0 = np.asarray(d0, float)
    d = d0 @ np.asarray(F, float).T
    l0 = np.hypot(d0[:, 0], d0[:, 1])
    l = np.hypot(d[:, 0], d[:, 1])
    eps = (l - l0) / l0
    dalpha = np.arctan2(d0[:, 0] * d[:, 1] - d0[:, 1] * d[:, 0],
                        d0[:, 0] * d[:, 0] + d0[:, 1] * d[:, 1])
    th = phi - dalpha
    return float(np.sum(0.5 * ks * eps * eps + kb * th * th))


def affine_stiffness(d0, area, ks, kb):
    """3x3 Voigt stiffness (xx, yy, gamma_xy) of the affine, linearised beam
    energy with the real beam orientations:
    w = (1/A) sum [1/2 ks (n.e.n)^2 + kb (s.e.n)^2] = 1/2 e C e."""
    n = d0 / np.hypot(d0[:, 0], d0[:, 1])[:, None]
    c, s = n[:, 0], n[:, 1]
    # n.e.n = c^2 exx + s^2 eyy + c s gamma ; s.e.n = -c s exx + c s eyy + (c^2 - s^2) gamma / 2
    a = np.column_stack([c * c, s * s, c * s])
    b = np.column_stack([-c * s, c * s, 0.5 * (c * c - s * s)])
    return (ks * a.T @ a + 2.0 * kb * b.T @ b) / area


def orientation_moments(d0):
    """Fabric of the beam orientations: |<e^{2 i alpha}>| and |<e^{4 i alpha}>|
    (both 0 for an isotropic set; Eq. 8 is exact then)."""
    a = np.arctan2(d0[:, 1], d0[:, 0])
    return float(abs(np.mean(np.exp(2j * a)))), float(abs(np.mean(np.exp(4j * a))))


def linear_stiffness(x, pairs, shift, box, ks, kb, reg=1e-12):
    """Exact small-strain stiffness (3x3 Voigt, xx yy gamma) with non-affine
    relaxation of positions and rotations of a periodic lattice.

    Degrees of freedom: periodic displacement fluctuations u_i and rotations
    phi_i.  Linearised beam strains: eps = n.(du + E d0)/l0,
    theta_k = phi_k - s.(du + E d0)/l0.  The energy is minimised by a sparse
    normal-equation solve (a relative regularisation ``reg`` removes the
    rigid translation, free rotations when kb = 0 and floppy rattlers, which
    carry no stress).  The stress is sigma = (1/A) dE/de at the minimum."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import splu

    x = np.asarray(x, float)[:, :2]
    N = len(x)
    p = np.asarray(pairs, np.int64)
    M = len(p)
    d0 = beam_geometry(x, p, shift, box)
    area = (box[1] - box[0]) * (box[3] - box[2])
    l0 = np.hypot(d0[:, 0], d0[:, 1])
    n = d0 / l0[:, None]
    s = np.column_stack([-n[:, 1], n[:, 0]])
    i, j = p[:, 0], p[:, 1]
    sk, sb = np.sqrt(ks), np.sqrt(kb)
    rows, cols, vals = [], [], []

    def add(r, c, v):
        rows.append(r)
        cols.append(c)
        vals.append(v)

    R = np.arange(M)
    # axial rows 0..M-1 ; bending rows M..2M-1 (end i), 2M..3M-1 (end j)
    for comp in (0, 1):
        add(R, 3 * j + comp, sk * n[:, comp] / l0)
        add(R, 3 * i + comp, -sk * n[:, comp] / l0)
        for base in (M, 2 * M):
            add(base + R, 3 * j + comp, -sb * s[:, comp] / l0)
            add(base + R, 3 * i + comp, sb * s[:, comp] / l0)
    add(M + R, 3 * i + 2, np.full(M, sb))
    add(2 * M + R, 3 * j + 2, np.full(M, sb))
    B = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(3 * M, 3 * N))
    # affine part: E d0 for Voigt unit strains (xx, yy, gamma)
    c, sn = n[:, 0], n[:, 1]
    a = np.column_stack([c * c, sn * sn, c * sn])                 # n.E.n
    b = np.column_stack([-c * sn, c * sn, 0.5 * (c * c - sn * sn)])  # s.E.n
    G = np.vstack([sk * a, -sb * b, -sb * b])
    K = (B.T @ B).tocsc()
    diag = K.diagonal()
    K = K + sp.identity(3 * N, format="csc") * (reg * max(diag.mean(), 1e-300))
    lu = splu(K)
    q = lu.solve(-(B.T @ G))
    Rres = B @ q + G
    return (G.T @ Rres) / area


def isotropic_moduli(C):
    """2D Y, nu (and mu) of a nearly isotropic stiffness C (Voigt, gamma):
    C11 -> (C11 + C22)/2, Y = (C11^2 - C12^2)/C11, nu = C12/C11, plus the
    isotropy check c66_iso = (C11 - C12)/2 against C66."""
    C = np.asarray(C, float)
    c11 = 0.5 * (C[0, 0] + C[1, 1])
    c12 = 0.5 * (C[0, 1] + C[1, 0])
    return {"Y": (c11 * c11 - c12 * c12) / c11, "nu": c12 / c11, "C11": c11, "C12": c12,
            "C66": C[2, 2], "C66_iso": 0.5 * (c11 - c12),
            "anisotropy": abs(C[0, 0] - C[1, 1]) / c11}


# ---------------------------------------------------------------------------
# lattices
# ---------------------------------------------------------------------------

class Lattice:
    """A periodic disc lattice: x (N, 2), radius (N,), pairs (M, 2) 0-based,
    shift (M, 2) periodic images, box (xlo, xhi, ylo, yhi), C."""

    def __init__(self, x, radius, pairs, shift, box, C=None):
        self.x = np.asarray(x, float)
        self.radius = np.asarray(radius, float)
        self.pairs = np.asarray(pairs, np.int64)
        self.shift = np.asarray(shift, np.int64)
        self.box = tuple(float(b) for b in box)
        self.C = C

    @property
    def area(self):
        return (self.box[1] - self.box[0]) * (self.box[3] - self.box[2])

    @property
    def rho_b(self):
        return len(self.pairs) / self.area

    def d0(self):
        return beam_geometry(self.x, self.pairs, self.shift, self.box)

    def mass_per_area(self, density):
        return density * np.pi * np.sum(self.radius ** 2) / self.area

    def longest_beam(self):
        d = self.d0()
        return float(np.max(np.hypot(d[:, 0], d[:, 1])))


def make_periodic_lattice(n, C, seed=1, dmin=0.5, dmax=2.0, phi=0.84, aspect=1.0, steps=3000,
                          packing=None):
    """Random relaxed periodic packing (``lattice.random_disc_packing``) joined
    by Delaunay + C beams (``lattice.delaunay_beams_periodic``).  packing:
    an (x, radius, box) to reuse for several C."""
    from .lattice import delaunay_beams_periodic, random_disc_packing

    if packing is None:
        packing = random_disc_packing(n, dmin=dmin, dmax=dmax, phi=phi, aspect=aspect,
                                      seed=seed, steps=steps)
    x, r, box = packing
    b = delaunay_beams_periodic(x, r, C, box)
    return Lattice(x, r, b.pairs, b.shift, box, C)


def jittered_periodic_lattice(nx, ny, a=1.0, jitter=0.08, C=1.2, seed=1):
    """Jittered triangular lattice periodic in x and y (the lattice family of
    examples/creep, without its floor and platen rows): nx x ny sites of
    spacing a (ny even), each moved uniformly in [-jitter a, jitter a]^2
    (``icedem.scene.jitter_square``), radii half the nearest-neighbour
    distance (minimum image), beams Delaunay + C (Eq. 7,
    ``lattice.delaunay_beams_periodic``).  Box (0, nx a, 0, ny a sqrt(3)/2).
    The same (nx, ny, a, jitter, seed) gives the same lattice; halving a and
    doubling nx, ny gives the same physical sample at twice the resolution."""
    from scipy.spatial import cKDTree

    from .lattice import delaunay_beams_periodic
    from .scene import jitter_square, triangular_sites

    if ny % 2:
        raise ValueError(f"jittered_periodic_lattice: ny = {ny} must be even (periodic rows)")
    rng = np.random.default_rng(seed)
    L = np.array([nx * a, ny * a * np.sqrt(3.0) / 2.0])
    x = np.mod(jitter_square(triangular_sites(nx, ny, a), jitter * a, rng), L)
    d, _ = cKDTree(x, boxsize=L).query(x, k=2)
    r = 0.5 * d[:, 1]
    box = (0.0, float(L[0]), 0.0, float(L[1]))
    b = delaunay_beams_periodic(x, r, C, box)
    return Lattice(x, r, b.pairs, b.shift, box, C)


def open_in_y(lat, margin=None):
    """The lattice cut open at y = ylo: beams through the y boundary removed
    (a bar periodic in x with free top and bottom faces), box grown by
    ``margin`` (default 3 mean diameters) at both faces.  Returns (x, radius,
    pairs, box) for ``icedem.scene.write_data(..., periodic=(True, False))``;
    the sample height (the periodic box's ly) is lat.box[3] - lat.box[2]."""
    keep = lat.shift[:, 1] == 0
    if margin is None:
        margin = 6.0 * float(lat.radius.mean())
    lo = np.array([lat.box[0], lat.box[2]])
    L = np.array([lat.box[1] - lat.box[0], lat.box[3] - lat.box[2]])
    x = lo + np.mod(lat.x - lo, L)
    box = (lat.box[0], lat.box[1], lat.box[2] - margin, lat.box[3] + margin)
    return x, lat.radius, lat.pairs[keep], box


def write_lattice_data(path, lat, density=1.0, triclinic=True, max_overlap=0.02,
                       allow_isolated=False):
    """bpm/sphere data file of a periodic lattice (atom IDs = index + 1,
    bond type 1), written by ``icedem.scene.write_data`` with its checks
    (minimum image in x and y).  With triclinic=True the box has a zero xy
    tilt so that shear tests can tilt it.  A relaxed random packing keeps
    residual overlaps (below 1 % of r1 + r2 after 800 relaxation steps):
    bonded pairs may overlap by ``max_overlap`` (r1 + r2); nothing breaks
    in the moduli decks."""
    from .scene import write_data

    x, r = lat.x, lat.radius
    z = np.bincount(lat.pairs.ravel(), minlength=len(x))
    b = lat.box
    lo = np.array([b[0], b[2]])
    L = np.array([b[1] - b[0], b[3] - b[2]])
    xw = lo + np.mod(x - lo, L)
    write_data(path, xw, r, lat.pairs, b, density=density, title="ICEDEM periodic lattice",
               extra_bonds=2, extra_special=int(2 * z.max() + 8), tilt=triclinic,
               max_overlap=max_overlap, allow_isolated=allow_isolated, periodic=(True, True))
    return path


def _translational_diag(lat, ks, kb):
    d0 = lat.d0()
    l0 = np.hypot(d0[:, 0], d0[:, 1])
    k = (ks + 2.0 * kb) / l0 ** 2
    diag = np.zeros(len(lat.x))
    np.add.at(diag, lat.pairs[:, 0], k)
    np.add.at(diag, lat.pairs[:, 1], k)
    rot = np.zeros(len(lat.x))
    np.add.at(rot, lat.pairs[:, 0], kb)
    np.add.at(rot, lat.pairs[:, 1], kb)
    return diag, rot


def stable_timestep(lat, ks, kb, density, safety=0.5):
    """dt = safety * 2 / omega_max with a Gershgorin bound of the highest
    frequency (symplectic Euler is stable for omega dt < 2)."""
    m = density * np.pi * lat.radius ** 2
    inertia = 0.5 * m * lat.radius ** 2
    diag, rot = _translational_diag(lat, ks, kb)
    w2 = 2.0 * np.max(diag / m)
    if kb > 0:
        # rotation couples to translation through the lateral force: bound generously
        w2 = max(w2, 4.0 * np.max(rot / inertia))
    return float(safety * 2.0 / np.sqrt(w2))


def damping_rates(lat, ks, kb, density, dt=None):
    """Viscous damping gamma (force/velocity) of fix viscous and gamma_r
    (torque/spin) of fix viscous/sphere, about critical for the slowest
    (longest-wavelength) mode of the periodic box: gamma / <m> = 2 omega_min
    with omega_min = 2 pi c / L_max and c from Eq. 8's P-wave modulus.
    gamma_r gives the mean disc the same rate.  With dt given, both are
    capped so that the explicit damping stays stable for the lightest disc
    (rate * dt <= 0.25)."""
    from .moduli import moduli_from_beams

    _, _, mu, lam = moduli_from_beams(ks, kb, lat.rho_b)
    rhoA = lat.mass_per_area(density)
    c = np.sqrt((lam + 2.0 * mu) / rhoA)
    Lmax = max(lat.box[1] - lat.box[0], lat.box[3] - lat.box[2])
    wmin = 2.0 * np.pi * c / Lmax
    m = density * np.pi * lat.radius ** 2
    gamma = 2.0 * wmin * m.mean()
    gammar = gamma * 0.5 * np.mean(lat.radius ** 2)
    if dt is not None:
        gamma = min(gamma, 0.25 * m.min() / dt)
        gammar = min(gammar, 0.25 * np.min(0.5 * m * lat.radius ** 2) / dt)
    return float(gamma), float(gammar)


# ---------------------------------------------------------------------------
# LAMMPS measurement
# ---------------------------------------------------------------------------

MODULI_DECK = """\
# ICEDEM examples/moduli/in.moduli: one quasi-static strain-controlled test of
# a periodic beam lattice.  Variables (-var NAME VALUE):
#   data      data file (periodic, triclinic box with zero tilt)
#   ks kb     beam stiffnesses        rho   disc density (mass = pi rho r^2)
#   mode      xx | yy | xy            strain  imposed strain (gamma for xy)
#   dt        time step               gamma gammar  fix viscous / viscous/sphere
#   nchunk    steps per convergence check   maxchunk  most checks
#   tol       converged when the stress changed by less than tol (relative to
#             |sxx|+|syy|+|sxy|) over one chunk         cut  ghost cutoff
#   params    file of "variable NAME index VALUE" lines with defaults for all
#             of these (default params.lattice, read if it exists; -var wins):
#             written by examples/moduli/make_lattice.py with data.lattice
# Output: a line "MODULI mode strain sxx syy sxy steps change" (stress = -P
# from the bond virial; 2D LAMMPS divides by the area lx*ly).
variable        params index params.lattice
variable        have_params equal is_file(${params})
if "${have_params}" then "include ${params}"
dimension       2
units           si
atom_style      bpm/sphere
boundary        p p p
newton          on off
comm_modify     vel yes cutoff ${cut}
special_bonds   lj 0 1 1 coul 1 1 1
read_data       ${data}
set             group all density/disc ${rho}
bond_style      icedem/beam break no
bond_coeff      1 ${ks} ${kb} 0.0 0.0 1.0
compute         p all pressure NULL virial
variable        sxx equal -c_p[1]
variable        syy equal -c_p[2]
variable        sxy equal -c_p[4]
thermo_style    custom step ke ebond v_sxx v_syy v_sxy
thermo_modify   format float %.16g
run             0
# reference state taken; impose the affine strain on box and discs
if "${mode} == xx" then "change_box all x scale $(1.0+v_strain:%.17g) remap"
if "${mode} == yy" then "change_box all y scale $(1.0+v_strain:%.17g) remap"
if "${mode} == xy" then "change_box all xy final $(v_strain*ly:%.17g) remap"
fix             1 all icedem/nve
fix             2 all viscous ${gamma}
fix             3 all viscous/sphere ${gammar}
timestep        ${dt}
thermo          ${nchunk}
run             0
variable        oxx equal $(v_sxx:%.17g)
variable        oyy equal $(v_syy:%.17g)
variable        oxy equal $(v_sxy:%.17g)
variable        chg equal 1.0
label           relax
variable        it loop ${maxchunk}
run             ${nchunk} pre no post no
variable        chg equal $((abs(v_sxx-v_oxx)+abs(v_syy-v_oyy)+abs(v_sxy-v_oxy))/(abs(v_sxx)+abs(v_syy)+abs(v_sxy)):%.6e)
variable        oxx equal $(v_sxx:%.17g)
variable        oyy equal $(v_syy:%.17g)
variable        oxy equal $(v_sxy:%.17g)
if "${chg} < ${tol}" then "jump SELF done"
next            it
jump            SELF relax
label           done
print           "MODULI ${mode} ${strain} $(v_sxx:%.17g) $(v_syy:%.17g) $(v_sxy:%.17g) $(step) ${chg}"
"""


def _run_lmp(deck_path, variables, workdir, nprocs=1, timeout=1800):
    from .runtime import run_deck

    return run_deck(Path(deck_path), workdir, nprocs=nprocs, log="none", variables=variables,
                    timeout=timeout).output


def moduli_variables(lat, ks, kb, density=1.0, strain=1e-4, mode="xx", tol=1e-7,
                     nchunk=200, maxchunk=500, dt=None, damping=None, data="data.lattice"):
    """The ``-var`` values of ``MODULI_DECK`` for lattice ``lat``: dict NAME -> str.

    dt defaults to ``stable_timestep``, (gamma, gammar) to ``damping_rates``
    (about critical for the longest mode of the box), the ghost cutoff to
    1.6 x the longest beam (above LAMMPS' 1.5 x bond-length estimate).
    ``measure_moduli`` passes them on the command line;
    ``write_moduli_params`` writes them as the deck's params file."""
    ks, kb = float(ks), float(kb)
    if dt is None:
        dt = stable_timestep(lat, ks, kb, density)
    gamma, gammar = damping if damping is not None else damping_rates(lat, ks, kb, density, dt)
    cut = max(1.6 * lat.longest_beam(), 1e-3)
    return {"data": str(data), "ks": repr(ks), "kb": repr(kb), "rho": repr(float(density)),
            "mode": str(mode), "strain": repr(float(strain)), "dt": repr(float(dt)),
            "gamma": repr(float(gamma)), "gammar": repr(float(gammar)), "nchunk": str(nchunk),
            "maxchunk": str(maxchunk), "tol": repr(float(tol)), "cut": repr(float(cut))}


def write_moduli_params(path, variables, comment=""):
    """Write ``variables`` (``moduli_variables``) as "variable NAME index VALUE"
    lines: the params file that ``MODULI_DECK`` includes when it exists, so
    that ``lmp -in in.moduli`` runs without -var (a ``-var`` given on the
    command line still wins over an index variable)."""
    lines = [f"# {comment}"] if comment else []
    lines += [f"variable        {k} index {v}" for k, v in variables.items()]
    Path(path).write_text("\n".join(lines) + "\n")
    return path


def measure_moduli(lat, ks, kb, density=1.0, strain=1e-4, modes=("xx", "yy", "xy"),
                   nprocs=1, tol=1e-7, nchunk=200, maxchunk=500, workdir=None, deck=None,
                   dt=None, damping=None, strict=True, allow_isolated=False,
                   max_overlap=0.02):
    """Run the LAMMPS strain tests of ``MODULI_DECK`` on lattice ``lat`` and
    return a dict: C (3x3 Voigt, columns from the modes run; a missing yy
    column is copied from xx by isotropy), the isotropic Y, nu, C11, C12,
    C66 (``isotropic_moduli``), steps per test and the stresses.

    Strain: small (1e-4) so the nonlinearity of the beam law stays ~1e-4.
    Convergence: the relative stress change per chunk of nchunk steps falls
    below tol (damped dynamics converge exponentially, so the remaining error
    is of the order of tol times the decay time in chunks).  A test that
    does not converge within maxchunk chunks raises RuntimeError, or with
    strict=False is returned as it is with res["converged"][mode] = False
    (nearly floppy lattices, e.g. kb = 0 with a low coordination, creep
    towards their relaxed state very slowly).  allow_isolated: accept discs
    without a beam (rattlers of a sparse lattice, e.g. C = 1.1; they carry no
    stress), otherwise ``icedem.scene.write_data`` refuses the lattice;
    max_overlap: the largest overlap of a bonded pair it accepts, in units of
    r1 + r2 (``write_lattice_data``)."""
    var = moduli_variables(lat, ks, kb, density, strain, tol=tol, nchunk=nchunk,
                           maxchunk=maxchunk, dt=dt, damping=damping, data="data.lattice")
    dt, gamma, gammar = float(var["dt"]), float(var["gamma"]), float(var["gammar"])
    tmp = None
    if workdir is None:
        tmp = tempfile.TemporaryDirectory(prefix="icedem_moduli_")
        workdir = tmp.name
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    try:
        write_lattice_data(workdir / "data.lattice", lat, density,
                           allow_isolated=allow_isolated, max_overlap=max_overlap)
        deck_path = workdir / "in.moduli"
        deck_path.write_text(MODULI_DECK if deck is None else Path(deck).read_text())
        C = np.zeros((3, 3))
        res = {"steps": {}, "stress": {}, "converged": {}, "change": {}}
        col = {"xx": 0, "yy": 1, "xy": 2}
        for mode in modes:
            out = _run_lmp(deck_path, {**var, "mode": mode}, workdir, nprocs)
            m = re.search(r"^MODULI (\S+) (\S+) (\S+) (\S+) (\S+) (\S+) (\S+)", out, re.M)
            if not m:
                raise RuntimeError("measure_moduli: no MODULI line in the LAMMPS output:\n"
                                   + out[-2000:])
            sig = np.array([float(m.group(k)) for k in (3, 4, 5)])
            steps, chg = int(float(m.group(6))), float(m.group(7))
            res["converged"][mode] = chg < tol
            res["change"][mode] = chg
            if strict and not chg < tol:
                raise RuntimeError(f"measure_moduli: mode {mode} not converged after {steps} "
                                   f"steps (relative change {chg:g} > tol {tol:g})")
            C[:, col[mode]] = sig / strain
            res["steps"][mode] = steps
            res["stress"][mode] = sig
        if "yy" not in modes:
            C[0, 1], C[1, 1], C[2, 1] = C[1, 0], C[0, 0], 0.0
        res["C"] = C
        res.update(isotropic_moduli(C if "xy" in modes else _fill_c66(C)))
        res["dt"], res["gamma"], res["gammar"] = dt, gamma, gammar
        return res
    finally:
        if tmp is not None:
            tmp.cleanup()


def _fill_c66(C):
    C = C.copy()
    C[2, 2] = 0.25 * (C[0, 0] + C[1, 1]) - 0.5 * C[0, 1]
    return C
