"""Creep of a parallel-sided slab on a slope against the Nye profile (doc/model.md §8).

Scene (see README.md): the jittered triangular lattice of examples/creep
(creeplib.make_lattice, same beam law, damping, creep and creation settings,
so the Glen law calibrated there, gamma_dot = 2 A tau^n, applies), periodic
in x, bottom row frozen (no-slip bed), top surface free.  Gravity acts only
along x (the slope-parallel component g_x = g sin(theta)); the normal
component is left out (with a free surface it would only add a lithostatic
pressure, which the calibration did not have either).  The shear stress at
height z is then tau(z) = g_x M(z)/L_x, M(z) = mass above z, and the steady
velocity is u(z) = int_0^z 2 A tau^n dz'.  For uniform areal density rho_A
this is Nye's profile
    u(z) = 2A/(n+1) (rho_A g_x)^n [H^(n+1) - (H - z)^(n+1)].

Discrete bookkeeping: z = 0 at the frozen row, mobile rows k = 1..N at
z_k = k h (h = sqrt(3)/2); the layer between rows k-1 and k carries the
weight of rows k..N, so the continuum slab equivalent to the lattice has
H = (N + 1/2) h and rho_A = M_mobile / (L_x N h) (each row owns a layer of
thickness h).  The measured u_k is the slope of the centre of mass x(t) of
row k over the steady window (unwrapped coordinates), error from batch means.
"""

import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "creep"))

from icedem.scene import deck_header  # noqa: E402
from creeplib import (Params, bed_lines, bed_thermo, coordination_max, loop_time,  # noqa: E402
                      make_lattice, run_deck, thermo_table)

# Calibration of examples/creep/README.md (m = 1, nu0 = 0.3, fixed series)
A_CAL = 0.00762          # n fixed to 3: gamma_dot = 2 A tau^3
N_CAL = 3.0
PREF_FIT = 0.0156        # free fit: gamma_dot = 0.0156 tau^3.01
N_FIT = 3.01


@dataclass
class Slab:
    nx: int = 24
    ny: int = 16             # rows including the frozen bed row
    tau_b: float = 0.1       # basal shear stress rho_A g_x H (continuum)
    T: float = 2000.0        # run time (time units)
    t0: float = 200.0        # start of the steady window
    ramp: float = 20.0       # gravity ramp time
    nu0: float = 0.3
    seed: int = 1            # lattice seed (creeplib.make_lattice; the calibration block uses 1)
    thermo_every: int = 500
    bed_rotate: bool = False  # bed row: positions fixed, rotation free (creeplib.bed_lines)
    sub_rows: int = 0         # elastic bed: this many rows of the same lattice below the bed row
                              # (the bottom one frozen; they do not creep); the bed row (z = 0)
                              # then moves and rotates, bonded to the substrate (see deck)
    rough_bed: bool = False   # the bed row keeps the lattice's y jitter (else flat)
    sub_tether: float = 0.0   # > 0: the substrate creeps like the slab, its discs (bed row included)
                              # tied to their sites by springs of this stiffness (fix spring/self)


def params(s: Slab) -> Params:
    return Params(nx=s.nx, ny=s.ny, nu0=s.nu0, m=1.0, seed=s.seed, ramp=s.ramp, bed_rotate=s.bed_rotate,
                  sub_rows=s.sub_rows, rough_row0=s.rough_bed)


def geometry(s: Slab, lat):
    """Row masses, heights and the equivalent continuum slab."""
    h = np.sqrt(3.0) / 2.0
    N = s.ny - 1
    mass = np.pi * lat["r"][s.sub_rows * s.nx:] ** 2  # density/disc 1.0; bed row and slab only
    mrow = mass.reshape(s.ny, s.nx).sum(axis=1)       # rows are contiguous id blocks
    Lx = lat["Lx"]
    M = mrow[1:].sum()
    H = (N + 0.5) * h
    rhoA = M / (Lx * N * h)
    gx = s.tau_b / (rhoA * H)
    z = np.arange(s.ny) * h
    return dict(h=h, N=N, mrow=mrow, Lx=Lx, M=M, H=H, rhoA=rhoA, gx=gx, z=z)


def deck(s: Slab, lat, geo):
    """The LAMMPS deck.  Frozen bed (default): row 0 not integrated, rows 1..N mobile
    (gravity, creep).  s.bed_rotate: row 0 rotates (creeplib.bed_lines).  s.sub_rows = b > 0
    (elastic bed): the lattice has b more rows below the bed row; the lowest is frozen, the
    others and the bed row are integrated without gravity; the creep fix acts on the bed row
    and the slab (group creepers), so the beams inside the substrate and those joining it to
    the bed row never creep or re-form (they stay elastic) while the bed row's beams to
    row 1 creep like any slab beam; gravity acts on the slab rows 1..N (group slab)."""
    p = params(s)
    steps = int(round(s.T / p.dt))
    b = s.sub_rows
    if b and s.bed_rotate:
        raise ValueError("sub_rows and bed_rotate exclude each other (the elastic bed row rotates anyway)")
    if b and s.sub_tether > 0:     # creeping substrate held in place by springs
        groups = (f"group slab id > {(b + 1) * s.nx}\n"
                  f"group tethered id <> {s.nx + 1} {(b + 1) * s.nx}\n"
                  f"fix tether tethered spring/self {s.sub_tether!r} xy\n")
        grav, creep_group = "slab", "mobile"
    elif b:
        groups = (f"group slab id > {(b + 1) * s.nx}\n"
                  f"group creepers id > {b * s.nx}\n")
        grav, creep_group = "slab", "creepers"
    else:
        groups, grav, creep_group = "", "mobile", "all"
    return f"""# slab on a slope: Glen creep against Nye (examples/slab)
{deck_header(boundary="p f p", cutoff=3.0)}read_data data.lat
set group all density/disc 1.0
group bot type 2
group mobile subtract all bot
{groups}variable row atom floor((id-1)/{s.nx})+1
compute rows all chunk/atom v_row nchunk once ids once compress no
compute com all com/chunk rows
pair_style icedem/contact
pair_coeff * * {p.ks} {p.gamma_n}
bond_style icedem/beam break energy
bond_coeff 1 {p.ks} {p.kb} {p.smu} {p.bmu} {p.Ec}
timestep {p.dt}
fix nve mobile icedem/nve
{bed_lines(s.bed_rotate)}compute beams all icedem/beams
variable t equal elapsed*dt
variable gx equal {float(geo['gx'])!r}*ternary(v_t<{s.ramp!r},v_t/{s.ramp!r},1.0)
fix grav {grav} gravity v_gx vector 1 0 0
fix creep {creep_group} icedem/creep {p.nevery} seed {p.creep_seed} break {p.nu0} exponent {p.m} create {p.cnew} {p.rate} maxbeams {coordination_max(lat)}
variable brittle equal c_beams[1]-f_creep[1]
variable ymax equal bound(mobile,ymax)
fix rowx all ave/time {s.thermo_every} 1 {s.thermo_every} c_com[1] mode vector file rows.dat
thermo_style custom step v_t ke ebond c_beams[3] f_creep[1] f_creep[2] v_brittle v_ymax{bed_thermo(s.bed_rotate)}
thermo_modify format float %.10g norm no
thermo {s.thermo_every}
run {steps}
"""


def predicted(geo, A2, n):
    """Discrete steady profile u_k = sum_j h * A2 tau_j^n (A2 = 2A), tau_j = g M_{>=j}/Lx."""
    above = np.cumsum(geo["mrow"][::-1])[::-1]        # mass of rows >= k
    tau = geo["gx"] * above[1:] / geo["Lx"]           # layer between rows k-1 and k, k = 1..N
    du = geo["h"] * A2 * tau ** n
    return np.concatenate([[0.0], np.cumsum(du)]), tau


def nye(z, geo, A, n):
    H = geo["H"]
    return 2 * A / (n + 1) * (geo["rhoA"] * geo["gx"]) ** n * (H ** (n + 1) - (H - z) ** (n + 1))


def add_rows(th, path, ny, dt):
    """Row centres of mass x(t) from the fix ave/time file into th as v_x<k> (k = row, 0 = bed),
    on the thermo steps (both are written every thermo_every steps)."""
    lines = [ln.split() for ln in Path(path).read_text().splitlines() if not ln.startswith("#")]
    steps, xs, k = [], [], 0
    while k < len(lines):
        step, nrow = int(lines[k][0]), int(lines[k][1])
        steps.append(step)
        xs.append([float(v[1]) for v in lines[k + 1:k + 1 + nrow]])
        k += 1 + nrow
    steps, xs = np.array(steps), np.array(xs)
    idx = np.searchsorted(steps, np.rint(th["Step"]).astype(int))
    ok = (idx < len(steps)) & (steps[np.minimum(idx, len(steps) - 1)] == np.rint(th["Step"]))
    for key in list(th):
        th[key] = th[key][ok]
    for r in range(ny):
        th[f"v_x{r}"] = xs[idx[ok], r]


def velocities(th, t0, nblocks=4):
    t = th["v_t"]
    sel = t >= t0
    ks = sorted(int(c[3:]) for c in th if c.startswith("v_x"))
    u, e = [], []
    for k in ks:
        x = th[f"v_x{k}"][sel]
        tt = t[sel]
        u.append(np.polyfit(tt, x, 1)[0])
        bl = [np.polyfit(tt[b], x[b], 1)[0] for b in np.array_split(np.arange(len(tt)), nblocks)]
        e.append(np.std(bl, ddof=1) / np.sqrt(nblocks))
    return np.array(u), np.array(e)


def fit_glen(geo, u):
    """Fit A and n to the measured profile: unweighted least squares of the
    discrete profile over rows 1..N (every row counts equally, like the max-deviation
    measure), grid in n, linear in A."""
    best = None
    for n in np.linspace(1.0, 5.0, 801):
        shape, _ = predicted(geo, 1.0, n)
        A2 = np.dot(shape[1:], u[1:]) / np.dot(shape[1:], shape[1:])
        r = np.sum((u[1:] - A2 * shape[1:]) ** 2)
        if best is None or r < best[0]:
            best = (r, n, A2)
    return dict(n=float(best[1]), A=float(best[2] / 2), rms_rel=float(np.sqrt(best[0] / (len(u) - 1)) / u[-1]))


def shape_deviation(z, u, H, n):
    """max |u/u_s - (1 - (1 - z/H)^(n+1))| over the mobile rows (continuum Nye shape)."""
    zz = np.asarray(z) / H
    return float(np.max(np.abs(np.asarray(u) / u[-1] - (1 - (1 - zz) ** (n + 1)))))


def run(s: Slab, workdir):
    p = params(s)
    lat = make_lattice(p)
    geo = geometry(s, lat)
    d = deck(s, lat, geo)
    t0 = time.time()
    out = run_deck(d, workdir, lat, timeout=7200)
    wall = time.time() - t0
    return analyse(s, workdir, out, wall, lat, geo)


def analyse(s: Slab, workdir, out=None, wall=None, lat=None, geo=None):
    """Profile, fits and counts of a finished run in workdir (out: its screen output; default
    workdir/log.lammps, so a stored run can be analysed again).  Returns (result dict, thermo)."""
    p = params(s)
    if lat is None:
        lat = make_lattice(p)
        geo = geometry(s, lat)
    if out is None:
        out = Path(workdir) / "log.lammps"
    th = thermo_table(out)
    add_rows(th, Path(workdir) / "rows.dat", s.ny + s.sub_rows, p.dt)
    b = s.sub_rows
    if b:      # rows of the substrate off; the bed row is row 0, velocities relative to it
        ub, _ = velocities({"v_t": th["v_t"], "v_x0": th[f"v_x{b}"]}, s.t0)
        xs = {k: th.pop(f"v_x{k}") for k in range(s.ny + b)}
        for k in range(s.ny):
            th[f"v_x{k}"] = xs[k + b] - xs[b]
    u, e = velocities(th, s.t0)
    u_cal, tau = predicted(geo, 2 * A_CAL, N_CAL)
    u_fitlaw, _ = predicted(geo, PREF_FIT, N_FIT)
    fit = fit_glen(geo, u)
    tmid = 0.5 * (s.t0 + s.T)
    u1, _ = velocities({k: v[th["v_t"] <= tmid] for k, v in th.items()}, s.t0, nblocks=2)
    u2, _ = velocities(th, tmid, nblocks=2)
    u_fit, _ = predicted(geo, 2 * fit["A"], fit["n"])
    us = u[-1]
    res = dict(
        slab=vars(s), nx=s.nx, ny=s.ny, N=geo["N"], H=geo["H"], rhoA=geo["rhoA"], gx=geo["gx"],
        tau_b=float(tau[0]), z=geo["z"].tolist(), u=u.tolist(), u_err=e.tolist(),
        u_half1=u1.tolist(), u_half2=u2.tolist(), tau_layers=tau.tolist(),
        u_nye_cal=u_cal.tolist(), u_nye_fitlaw=u_fitlaw.tolist(), u_fit=u_fit.tolist(),
        u_nye_continuum=nye(geo["z"], geo, A_CAL, N_CAL).tolist(),
        dev_cal=float(np.max(np.abs(u - u_cal)) / us),
        dev_fitlaw=float(np.max(np.abs(u - u_fitlaw)) / us),
        dev_fit=float(np.max(np.abs(u - u_fit)) / us),
        shape_dev_n3=shape_deviation(geo["z"], u, geo["H"], 3.0),
        shape_dev_n1=shape_deviation(geo["z"], u, geo["H"], 1.0),
        surface_ratio_cal=float(us / u_cal[-1]),
        fit=fit,
        basal_strain=float(u[1] / geo["h"] * s.T),
        brittle=float(th["v_brittle"][-1]), creep_breaks=float(th["f_creep[1]"][-1]),
        created=float(th["f_creep[2]"][-1]),
        beams0=float(th["c_beams[3]"][0]), beams_end=float(th["c_beams[3]"][-1]),
        beams_min=float(th["c_beams[3]"].min()), beams_max=float(th["c_beams[3]"].max()),
        ymax0=float(th["v_ymax"][0]), ymax_end=float(th["v_ymax"][-1]),
        loop_s=loop_time(out), wall_s=float("nan") if wall is None else wall, natoms=len(lat["x"]),
        steps=int(round(s.T / p.dt)))
    if b:
        res.update(u_bed=float(ub[0]), natoms_slab=s.nx * s.ny)
    if s.bed_rotate:
        res.update(bed_move_max=float(th["c_bedmove"].max()), bed_phi_end=float(th["c_bedphi"][-1]),
                   bed_phi=th["c_bedphi"].tolist())
    return res, th


# ----------------------------------------------------------------------------
# comparison with the interior-layer calibration (studies/creep-glen, glen.py --interior)

# the results of the creep study, one file keyed by run tag; "interior_m1" is the calibration
INTERIOR_JSON = HERE.parents[1] / "studies" / "creep-glen" / "results.json"
INTERIOR_KEY = "interior_m1"


def interior_calibration(path=INTERIOR_JSON, skip="1_1"):
    """Glen law of the interior layers of the creep calibration block (layers next to the
    frozen floor and the platen excluded: skip "1_1"), and the floor-layer factors
    f_k = (rate of layer k above the frozen floor) / (interior rate) per stress level.
    Returns dict(A3 (n = 3 fixed), prefactor and n of the free fit, tau, f1, f2).
    Accepts a glen.py result (dict), or a JSON file holding one result or the study's
    results.json (then its "interior_m1" entry)."""
    import json
    if isinstance(path, dict):
        r = path
    else:
        r = json.loads(Path(path).read_text())
        if "interior" not in r:
            r = r[INTERIOR_KEY]
    f = r["interior"][skip]
    tau = np.array([row["tau"] for row in r["rows"]])
    lay = np.array([row["layers"][skip]["layer"] for row in r["rows"]])
    ri = np.array([row["layers"][skip]["interior"] for row in r["rows"]])
    return dict(A3=f["A3"], A3_err_rel=f["A3_err_rel"], prefactor=f["prefactor"], n=f["n"],
                n_err=f["n_err"], A3_whole=r["interior"]["whole"]["A3"], tau=tau.tolist(),
                f1=(lay[:, 0] / ri).tolist(), f2=(lay[:, 1] / ri).tolist(), skip=skip)


def floor_factor(cal, tau_b, k=1):
    """f_k of the calibration at the slab's basal stress (log-linear interpolation in tau)."""
    return float(np.interp(np.log(tau_b), np.log(cal["tau"]), cal[f"f{k}"]))


def profile(tau_layers, h, A2, n, basal=()):
    """Discrete steady profile u_k = sum_{j<=k} h * A2 tau_j^n * f_j, f_j = basal[j-1] for the
    first len(basal) layers above the bed (measured boundary-layer factors), 1 above."""
    tau = np.asarray(tau_layers)
    f = np.ones_like(tau)
    f[:len(basal)] = basal
    return np.concatenate([[0.0], np.cumsum(h * A2 * tau ** n * f)])


def deviations(u, u_pred):
    """max_k |u_k - u_pred,k| / u_s over all mobile rows k = 1..N (the basal layer included:
    every row counts), the row where it occurs, the rms, u_s / u_pred,s, and the deviation
    of the profile above the basal layer: max_k |(u_k - u_1) - (u_pred,k - u_pred,1)| / u_s
    for k = 2..N (the bed taken at the first mobile row)."""
    u, p = np.asarray(u), np.asarray(u_pred)
    d = (u - p)[1:] / u[-1]
    k = int(np.argmax(np.abs(d)))
    d1 = ((u[2:] - u[1]) - (p[2:] - p[1])) / u[-1]
    return dict(max=float(np.abs(d).max()), row=k + 1, rms=float(np.sqrt(np.mean(d ** 2))),
                surface_ratio=float(u[-1] / p[-1]), max_above_basal=float(np.abs(d1).max()))


def compare_interior(res, cal):
    """All comparisons of one slab result (studies/slab-nye/results.json, keys slab_ny*) with the interior calibration."""
    h = float(res["z"][1] - res["z"][0])
    tau, u = res["tau_layers"], res["u"]
    f1 = floor_factor(cal, res["tau_b"], 1)
    f2 = floor_factor(cal, res["tau_b"], 2)
    preds = {
        "nye_int_n3": profile(tau, h, 2 * cal["A3"], 3.0),
        "nye_int_free": profile(tau, h, cal["prefactor"], cal["n"]),
        "nye_int_n3_floor1": profile(tau, h, 2 * cal["A3"], 3.0, basal=(f1,)),
        "nye_int_n3_floor2": profile(tau, h, 2 * cal["A3"], 3.0, basal=(f1, f2)),
        "nye_whole_n3": np.asarray(res["u_nye_cal"]),
    }
    out = {k: dict(deviations(u, v), u_pred=v.tolist()) for k, v in preds.items()}
    out["cal"] = dict(A3=cal["A3"], prefactor=cal["prefactor"], n=cal["n"], f1=f1, f2=f2, skip=cal["skip"])
    out["basal_rate_over_interior_law"] = float((u[1] / h) / (2 * cal["A3"] * tau[0] ** 3))
    return out
