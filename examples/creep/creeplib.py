"""Glen's-law creep benchmark of fix icedem/creep: lattice, decks, runs, fits.

Scene (see README.md): a block of discs, periodic in x, between a frozen
bottom row (type 2) and a top row (type 3) that carries a constant total
shear force F = tau * Lx (fix aveforce: the top row moves as one rigid
platen in x and y, free to slide and to dilate).  The shear stress tau is
therefore exact and constant; the shear strain is
gamma = (x_cm(top) - x_cm(bottom) - initial) / H.

Units are dimensionless: disc spacing a = 1, areal density 1, k_s = 100.
Everything the scripts need is in this file (numpy, scipy, the icedem
package and the lmp of this environment).
"""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from icedem.io import read_log
from icedem.lattice import delaunay_beams
from icedem.runtime import run_deck as _run_deck
from icedem.scene import deck_header
from icedem.scene import write_data as write_scene

# ----------------------------------------------------------------------------
# parameters


@dataclass
class Params:
    nx: int = 24                 # discs per row (periodic direction)
    ny: int = 16                 # rows (first = frozen floor, last = loaded platen)
    jitter: float = 0.08         # position noise (fraction of the spacing)
    C: float = 1.2               # beam rule d <= C (r1 + r2)
    seed: int = 1                # lattice seed
    ks: float = 100.0
    kb: float = 20.0
    smu: float = 6.0             # axial beam damping (about half the critical value)
    bmu: float = 0.5             # bending damping
    gamma_n: float = 6.0         # contact normal damping
    Ec: float = 0.005            # brittle threshold (energy): beam strain 1 %
    nu0: float = 0.1             # creep prefactor
    m: float = 1.0               # creep exponent of E/E_c
    cnew: float = 1.2            # creation range factor (= C: recreate the lattice rule)
    rate: float = 2.0            # creation rate
    nevery: int = 10             # creep check interval
    dt: float = 0.01
    ramp: float = 20.0           # load ramp time
    creep_seed: int = 4711
    bed_rotate: bool = False     # frozen floor row: positions fixed, rotation free (bed_lines)
    sub_rows: int = 0            # rows of an elastic substrate prepended below row 0 (make_lattice)
    rough_row0: bool = False     # row 0 keeps its y jitter (not flat; the slab's rough bed)
    extra: dict = field(default_factory=dict)


# ----------------------------------------------------------------------------
# lattice


def make_lattice(p: Params):
    """Jittered triangular lattice, periodic in x.

    Radii = half the distance to the nearest neighbour (minimum image in x),
    so each disc touches its nearest neighbour and the sizes are polydisperse.
    Beams: Delaunay edges (icedem.lattice.delaunay_beams on three copies of the
    block side by side, so the periodic seam is triangulated like the
    interior) with d <= C (r1 + r2).  Returns dict(x, r, types, bonds, box, Lx, H).

    p.sub_rows = b > 0: b more rows of the same lattice below (a substrate; the
    slab's elastic bed, slablib), drawn from their own random stream (seed +
    100003) so that rows b .. b + ny - 1 are the rows 0 .. ny - 1 of the lattice
    without substrate (same jitter, row b flat like the old row 0 unless p.rough_row0); the bottom
    row is flat, type 2; the whole lattice has b + ny rows, H its full height.
    """
    rng = np.random.default_rng(p.seed)
    a, h = 1.0, np.sqrt(3.0) / 2.0
    b = p.sub_rows
    x = np.array([[(i + 0.5 * (j % 2)) * a, j * h] for j in range(p.ny) for i in range(p.nx)])
    x += rng.uniform(-p.jitter, p.jitter, x.shape)
    if not p.rough_row0:
        x[: p.nx, 1] = 0.0                           # flat floor and platen rows
    x[-p.nx:, 1] = (p.ny - 1) * h
    if b:
        rs = np.random.default_rng(p.seed + 100003)
        xs = np.array([[(i + 0.5 * (j % 2)) * a, j * h] for j in range(-b, 0) for i in range(p.nx)])
        xs += rs.uniform(-p.jitter, p.jitter, xs.shape)
        xs[: p.nx, 1] = -b * h
        x = np.concatenate([xs, x]) + [0.0, b * h]
    nrow = p.ny + b
    n = p.nx * nrow
    Lx = p.nx * a
    tiles = np.concatenate([x + [s * Lx, 0.0] for s in (-1, 0, 1)])
    # radii: half nearest-neighbour distance (k-d tree for the neighbour, the distance itself
    # evaluated as before, so the radii are bit-identical to the dense all-pairs minimum)
    _, nb = cKDTree(tiles).query(x, k=2)
    j = np.where(np.arange(n)[:, None] + n == nb, -1, nb)        # drop self (middle copy)
    j = np.array([row[row >= 0][0] for row in j])
    r = 0.5 * np.linalg.norm(x - tiles[j], axis=1)
    res = delaunay_beams(tiles, np.tile(r, 3), p.C)
    pairs = set()
    for i, j in np.asarray(res.pairs):
        if n <= i < 2 * n or n <= j < 2 * n:        # an edge touching the middle copy
            a_, b_ = i % n, j % n
            if a_ != b_:
                pairs.add((min(a_, b_), max(a_, b_)))
    bonds = sorted(pairs)
    types = np.ones(n, int)
    types[: p.nx] = 2
    types[-p.nx:] = 3
    margin = 3.0
    box = (-0.25 * a, Lx - 0.25 * a, -margin, (nrow - 1) * h + margin)
    x[:, 0] = (x[:, 0] - box[0]) % Lx + box[0]
    return dict(x=x, r=r, types=types, bonds=bonds, box=box, Lx=float(Lx), H=float((nrow - 1) * h))


def write_data(path, lat, extra_bonds=8, extra_special=40):
    """The data file (icedem.scene.write_data), checked: every disc has a
    beam, the floor and platen rows are bonded like the interior, no bonded
    pair overlaps (minimum image in x)."""
    types = np.asarray(lat["types"])
    return write_scene(path, lat["x"], lat["r"], np.asarray(lat["bonds"], np.int64).reshape(-1, 2),
                       lat["box"], types=types, ntypes=3, title="ICEDEM creep block",
                       extra_bonds=extra_bonds, extra_special=extra_special,
                       boundary={"floor": types == 2, "platen": types == 3},
                       periodic=(True, False))


def coordination_max(lat):
    z = np.zeros(len(lat["x"]), int)
    for i, j in lat["bonds"]:
        z[i] += 1
        z[j] += 1
    return int(z.max())


# ----------------------------------------------------------------------------
# decks

HEADER = deck_header(boundary="p f p", cutoff=3.0) + """read_data data.lat
set group all density/disc 1.0
group bot type 2
group top type 3
group mobile subtract all bot
variable ntop equal count(top)
variable Lx equal lx
variable H0 equal {H!r}
pair_style icedem/contact
pair_coeff * * {ks} {gamma_n}
bond_style icedem/beam break energy
bond_coeff 1 {ks} {kb} {smu} {bmu} {Ec}
timestep {dt}
fix nve mobile icedem/nve
{bedfix}compute beams all icedem/beams
run 0
variable gx0 equal $(xcm(top,x)-xcm(bot,x):%.15g)
"""


def bed_lines(bed_rotate, group="bot"):
    """Deck lines for the frozen floor row.  Default (bed_rotate False): the row is not
    integrated at all (discs neither move nor rotate).  bed_rotate True: the row is
    integrated by its own fix icedem/nve whose forces are zeroed every step by fix
    setforce (the torque is left alone), so the discs keep their positions (v = 0 from
    read_data, F = 0 at every step) and rotate freely under the beam torques.  Also defines
    c_bedmove (max displacement of a floor disc, a check that they do not translate) and
    c_bedphi (mean rotation angle of the floor discs)."""
    if not bed_rotate:
        return ""
    return (f"fix nvebed {group} icedem/nve\n"
            f"fix pinbed {group} setforce 0.0 0.0 NULL\n"
            f"compute beddisp {group} displace/atom\n"
            f"compute bedmove {group} reduce max c_beddisp[4]\n"
            f"compute bedphi {group} reduce ave f_nvebed\n")


def bed_thermo(bed_rotate):
    return " c_bedmove c_bedphi" if bed_rotate else ""


def _fmt(p, lat, **kw):
    d = dict(vars(p))
    d.update(H=float(lat["H"]), bedfix=bed_lines(p.bed_rotate), **kw)
    return d


def rows_output(nx, every, fname="rows.dat"):
    """Deck lines writing the centre of mass x of every row (rows = blocks of nx
    consecutive atom IDs, row 0 = the frozen floor) every `every` steps to fname.
    compute com/chunk uses unwrapped coordinates, so x(t) is continuous across
    the periodic boundary."""
    return (f"variable row atom floor((id-1)/{nx})+1\n"
            "compute rows all chunk/atom v_row nchunk once ids once compress no\n"
            "compute com all com/chunk rows\n"
            f"fix rowx all ave/time {every} 1 {every} c_com[1] mode vector file {fname} format \" %.12g\"\n")


def creep_deck(p: Params, lat, tau, steps, thermo_every=200, maxbeams=None, gmax=0.05, rows_every=None):
    """Constant shear stress tau on the top platen (ramped over p.ramp).
    rows_every: also write the row centres of mass to rows.dat (rows_output)."""
    if maxbeams is None:
        maxbeams = coordination_max(lat)
    creep = (f"fix creep all icedem/creep {p.nevery} seed {p.creep_seed} break {p.nu0} "
             f"exponent {p.m}")
    if p.rate > 0:
        creep += f" create {p.cnew} {p.rate} maxbeams {maxbeams}"
    deck = HEADER.format(**_fmt(p, lat)) + f"""
variable tau equal {tau!r}
variable ramp equal {p.ramp!r}
variable fx equal v_tau*v_Lx/v_ntop*ternary(elapsed*dt<v_ramp,elapsed*dt/v_ramp,1.0)
fix load top aveforce v_fx 0.0 NULL
{creep}
variable gamma equal (xcm(top,x)-xcm(bot,x)-v_gx0)/v_H0
variable dy equal (xcm(top,y)-xcm(bot,y)-v_H0)/v_H0
variable t equal elapsed*dt
variable brittle equal c_beams[1]-f_creep[1]
variable gabs equal abs(v_gamma)
fix halt all halt {thermo_every} v_gabs > {gmax} error continue
{rows_output(p.nx, rows_every) if rows_every else ""}thermo_style custom step v_t v_gamma v_dy ke ebond c_beams[3] f_creep[1] f_creep[2] v_brittle{bed_thermo(p.bed_rotate)}
thermo_modify format float %.10g norm no
thermo {thermo_every}
run {steps}
"""
    return deck


def rate_deck(p: Params, lat, rate, strain, thermo_every=100, creep=True, maxbeams=None):
    """Constant shear strain rate: the top platen moves at vx = rate * H (fix move);
    the shear stress is minus the lattice force on the platen over Lx."""
    if maxbeams is None:
        maxbeams = coordination_max(lat)
    steps = int(round(strain / rate / p.dt))
    cr = ""
    if creep:
        cr = (f"fix creep all icedem/creep {p.nevery} seed {p.creep_seed} break {p.nu0} "
              f"exponent {p.m} create {p.cnew} {p.rate} maxbeams {maxbeams}")
    else:
        cr = "fix creep all icedem/creep 1000000 seed 1 break 0.0"
    hdr = HEADER.format(**_fmt(p, lat)).replace(
        "fix nve mobile icedem/nve", "group inner subtract mobile top\nfix nve inner icedem/nve")
    return hdr + f"""
fix drive top move linear {float(rate * lat['H'])!r} 0.0 0.0
{cr}
compute ftop top reduce sum fx
variable tau equal -c_ftop/v_Lx
variable gamma equal (xcm(top,x)-xcm(bot,x)-v_gx0)/v_H0
variable t equal elapsed*dt
variable brittle equal c_beams[1]-f_creep[1]
thermo_style custom step v_t v_gamma v_tau ke ebond c_beams[3] f_creep[1] f_creep[2] v_brittle
thermo_modify format float %.10g norm no
thermo {thermo_every}
run {steps}
""", steps


def e_ratio(tau):
    """Mean E/E_c of the beams of the block at shear stress tau (measured: about 0.01 at
    tau = 0.1, growing as tau^2 in the elastic lattice)."""
    return 0.01 * (tau / 0.1) ** 2


def scaled_nu0(tau, m, nu_target=0.005):
    """nu0 giving the mean creep event rate nu_target per beam at stress tau (the scaled
    series: in the quasi-static limit gamma_dot = nu0 f(tau) exactly, so rate / nu0 is fitted;
    with one nu0 for all levels the event rate would change by tau^(2m)).  6 digits."""
    return float(f"{nu_target / e_ratio(tau) ** m:.6g}")


# ----------------------------------------------------------------------------
# running and parsing


def run_deck(deck, workdir, lat, timeout=3600, log="log.lammps"):
    """Write data.lat and in.creep in workdir, run lmp there (icedem.runtime.run_deck);
    return the screen output."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    write_data(workdir / "data.lat", lat)
    return _run_deck(deck, workdir, name="in.creep", log=log, timeout=timeout).output


def thermo_table(output):
    """The last thermo block: dict column -> array."""
    return read_log(output).last()


def loop_time(output):
    """Seconds of the last run loop (nan without any)."""
    return read_log(output).loop_time


# ----------------------------------------------------------------------------
# analysis


def steady_rate(t, g, t_start, nblocks=4):
    """Steady strain rate: least-squares slope of gamma(t) for t >= t_start.

    Uncertainty: the strain grows by discrete, correlated events, so the
    residuals of one fit are not independent; the error is the standard error
    of the slopes of nblocks consecutive blocks of the window (batch means).
    Also returned: the slopes of the first and second half (steadiness).
    """
    sel = t >= t_start
    t, g = t[sel], g[sel]
    slope = np.polyfit(t, g, 1)[0]
    blocks = np.array_split(np.arange(len(t)), nblocks)
    bs = np.array([np.polyfit(t[b], g[b], 1)[0] for b in blocks])
    err = bs.std(ddof=1) / np.sqrt(nblocks)
    halves = [np.polyfit(t[b], g[b], 1)[0] for b in np.array_split(np.arange(len(t)), 2)]
    return slope, err, halves


def glen_fit(tau, rate, err):
    """Weighted least squares of log(rate) = log(A') + n log(tau).

    Weights from the relative rate errors; the reported standard errors are
    the larger of the weighted-fit errors and those scaled by sqrt(chi2/dof)
    (so a poor fit inflates them).  Returns dict(n, n_err, A, A_err_rel, chi2, dof).
    """
    tau, rate, err = map(np.asarray, (tau, rate, err))
    X = np.log(tau)
    Y = np.log(rate)
    s = np.maximum(err / rate, 1e-3)
    w = 1.0 / s**2
    M = np.vstack([np.ones_like(X), X]).T
    cov = np.linalg.inv(M.T @ (M * w[:, None]))
    beta = cov @ (M.T @ (w * Y))
    res = Y - M @ beta
    chi2 = float(np.sum(w * res**2))
    dof = len(X) - 2
    scale = max(1.0, chi2 / dof) if dof > 0 else 1.0
    se = np.sqrt(np.diag(cov) * scale)
    return dict(n=float(beta[1]), n_err=float(se[1]), lnA=float(beta[0]), lnA_err=float(se[0]),
                A=float(np.exp(beta[0])), chi2=chi2, dof=dof)


# ----------------------------------------------------------------------------
# per-layer rates (interior calibration)


def read_rows(path):
    """The fix ave/time file of rows_output: (steps, X) with X[i, k] = x_cm of row k at steps[i]."""
    lines = [ln.split() for ln in Path(path).read_text().splitlines() if not ln.startswith("#")]
    steps, xs, k = [], [], 0
    while k < len(lines):
        step, nrow = int(lines[k][0]), int(lines[k][1])
        steps.append(step)
        xs.append([float(v[1]) for v in lines[k + 1:k + 1 + nrow]])
        k += 1 + nrow
    return np.array(steps), np.array(xs)


def layer_rates(t, X, t_start, skip_bot=1, skip_top=1, h=np.sqrt(3.0) / 2.0, nblocks=4):
    """Shear rates of the layers of the block from the row centres of mass.

    Layer k (k = 1 .. nrows-1) lies between rows k-1 and k (nominal thickness
    h); its rate is (u_k - u_{k-1}) / h with u_k the steady velocity of row k
    (least-squares slope of x_k(t) for t >= t_start).  The interior rate skips
    skip_bot layers above the frozen floor and skip_top layers below the
    platen: gamma_int(t) = (x_top'(t) - x_bot'(t)) / (nlayers h) with
    bot' = skip_bot, top' = nrows-1-skip_top, i.e. the mean of the interior
    layers' rates; its error and halves from steady_rate (batch means).
    Returns dict(layer=[rates], layer_err, interior, interior_err,
    interior_halves, whole (floor to platen, the same as the thermo gamma),
    whole_err, skip_bot, skip_top, n_interior)."""
    nrows = X.shape[1]
    lay, lay_e = [], []
    for k in range(1, nrows):
        r, e, _ = steady_rate(t, (X[:, k] - X[:, k - 1]) / h, t_start, nblocks)
        lay.append(float(r))
        lay_e.append(float(e))
    b, top = skip_bot, nrows - 1 - skip_top
    nl = top - b
    ri, ei, hi = steady_rate(t, (X[:, top] - X[:, b]) / (nl * h), t_start, nblocks)
    rw, ew, _ = steady_rate(t, (X[:, -1] - X[:, 0]) / ((nrows - 1) * h), t_start, nblocks)
    return dict(layer=lay, layer_err=lay_e, interior=float(ri), interior_err=float(ei),
                interior_halves=[float(v) for v in hi], whole=float(rw), whole_err=float(ew),
                skip_bot=skip_bot, skip_top=skip_top, n_interior=nl)


def a_fixed_n(tau, rate, err, n=3.0):
    """A of gamma_dot = 2 A tau^n with n fixed: weighted mean of log(rate / tau^n)
    (weights (rate/err)^2), as in glen.py's scaling(); the relative error is the
    larger of the weighted-mean error and the scatter-scaled one."""
    tau, rate, err = map(np.asarray, (tau, rate, err))
    y = np.log(rate) - n * np.log(tau)
    w = (rate / err) ** 2
    m = float(np.sum(w * y) / np.sum(w))
    se = 1.0 / np.sqrt(np.sum(w))
    if len(y) > 1:
        chi2 = float(np.sum(w * (y - m) ** 2))
        se *= np.sqrt(max(1.0, chi2 / (len(y) - 1)))
    return dict(A=float(np.exp(m) / 2), A_err_rel=float(se), n=n)
