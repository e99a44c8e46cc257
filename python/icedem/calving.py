# SPDX-License-Identifier: GPL-2.0-or-later
"""Calving analysis of a glacier run: front position, calving events,
event-size and waiting-time statistics, pictures (``icedem calving``).

Input: the frames of a ``dump custom`` with a fragment-ID column (``c_frag``
of compute icedem/fragments; label 0 = a disc without beams), ``x y radius``
and, for the damage pictures, the beams per disc (``c_nb`` of compute
nbond/atom).  Times are t = (step - first step) dt.

Definitions (the numbers of ``results.json`` follow them):

* **Body**: the largest fragment of a frame (each disc with label 0 is a
  fragment of its own).
* **Front position** ``front_position``: the body's discs are cut into
  horizontal bands of height ``band`` (default 4 median radii); in each
  band the front is the largest x + r of the body's discs; x_front is the
  median of the band fronts, over the bands above the water line when
  ``water`` is given (the subaerial cliff), else over all bands, leaving out
  bands whose front lies more than ``reach`` (default 3 cliff heights)
  behind the farthest one (the surface of a glacier that is thicker upstream
  ends those bands there).  The median over bands ignores a single
  protruding disc or a thin tongue and, for a vertical face, equals the face.  ``front_max`` (the largest x + r of the
  body) is kept as well.
* **Pieces** (``icedem.fragments.calving_events``): a fragment holding discs
  that were in the body one frame before, counted at the frame it is first
  seen (dump-interval resolution), each disc only the first time it leaves
  (a piece re-joined to the front and detached again is not counted twice);
  discs outside the body in the first frame never count.  Pieces of fewer
  than ``min_piece`` discs are debris: left out before grouping, so that a
  dribble of single discs does not chain events together.
* **Events** ``group_events``: the pieces, sorted by time, are grouped by
  single linkage: a piece leaving within ``window`` seconds of the previous
  piece joins its event.  Event time = its first piece's time; size = the
  discs leaving (or their area, sum of pi r^2); events of fewer than
  ``min_size`` discs are dropped after grouping.  Consecutive events are
  therefore more than ``window`` apart.  The front drop of an event is
  x_front at the frame before its first piece minus x_front at the frame
  of its last piece (the advance in between included).
* **Size distribution** ``bootstrap_power_law``: discrete power law p(s) =
  s^-tau / zeta(tau, s_min) above s_min (continuous form for areas),
  maximum likelihood (``icedem.fragments.fit_power_law``), s_min fixed or
  chosen by the smallest Kolmogorov-Smirnov distance; errors by the
  bootstrap: the events are resampled with replacement and the whole fit
  (s_min choice included when it was chosen) repeated; the standard error
  is the standard deviation of the resampled tau, the interval their
  percentiles.  The analytic MLE error (tau - 1)/sqrt(n_tail) is reported
  beside it.
* **Waiting times** ``fit_waiting_times``: differences of consecutive event
  times; exponential p(dt) = lambda exp(-lambda (dt - w)) for dt > w, with
  the shift w = ``window`` (no two events are closer than the window);
  maximum likelihood 1/lambda = <dt> - w; bootstrap errors of the mean, of
  lambda and of the coefficient of variation CV = std/mean (a Poisson
  process has CV of dt - w equal to 1; periodic calving CV -> 0, clustered
  calving CV > 1).
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np
from numpy.typing import ArrayLike

from .fragments import PowerLawFit, calving_events, fit_power_law

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .io import DumpFrame

__all__ = ["body_mask", "front_position", "front_series", "detachments", "group_events",
           "waiting_times", "bootstrap_power_law", "SizeFit", "fit_waiting_times", "melt_residue",
           "WaitingTimeFit", "analyze_calving", "CalvingResult", "plot_front", "plot_events",
           "plot_waiting_times", "plot_snapshots", "default_snapshot_frames", "write_report",
           "PIECE_DTYPE", "EVENT_DTYPE", "FRONT_DTYPE"]

#: rows of ``front_series``
FRONT_DTYPE = np.dtype([("step", np.int64), ("time", float), ("front", float),
                        ("front_max", float), ("body", np.int64), ("body_area", float)])
#: rows of ``detachments`` (``fragments.calving_events`` plus the time)
PIECE_DTYPE = np.dtype([("step", np.int64), ("time", float), ("key", np.int64),
                        ("size", np.int64), ("weight", float), ("fragment", np.int64)])
#: rows of ``group_events``
EVENT_DTYPE = np.dtype([("step", np.int64), ("time", float), ("t_end", float),
                        ("n_pieces", np.int64), ("size", np.int64), ("area", float),
                        ("largest_piece", np.int64), ("front_drop", float)])


# ---------------------------------------------------------------------------
# front position

def body_mask(frame: DumpFrame, column: str = "c_frag") -> np.ndarray:
    """Discs of the main body (the largest fragment) of one frame.

    Parameters
    ----------
    frame : icedem.io.DumpFrame
        The frame, with the fragment-ID ``column`` (label 0: a disc without
        beams, a fragment of its own).
    column : str, optional
        Fragment-ID column.

    Returns
    -------
    numpy.ndarray
        (N,) bool, True for the discs of the largest fragment.
    """
    lab = np.asarray(frame.column(column)).astype(np.int64)
    if len(lab) == 0:
        return np.zeros(0, bool)
    ids = (frame.column("id").astype(np.int64) if "id" in frame.data
           else np.arange(1, len(lab) + 1))
    keys = np.where(lab == 0, -1 - ids, lab)
    uniq, inv, counts = np.unique(keys, return_inverse=True, return_counts=True)
    return inv.ravel() == np.argmax(counts)


def front_position(frame: DumpFrame, column: str = "c_frag", water: float | None = None,
                   band: float | None = None, radius: str = "radius",
                   body: ArrayLike | None = None, reach: float | None = None) -> float:
    """Front position x_front of the main body in one frame.

    The median over horizontal bands of the band's largest x + r of the
    body's discs (bands above ``water`` only, when given), over the bands of
    the cliff: a band whose front lies more than ``reach`` behind the
    farthest band front is the surface of ice upstream (a surface higher
    upstream than at the front ends such bands there), not the cliff.

    Parameters
    ----------
    frame : icedem.io.DumpFrame
        The frame (``x``, ``y``, ``radius`` and the fragment column).
    column : str, optional
        Fragment-ID column.
    water : float, optional
        Water level: only the body's discs with y >= water (the subaerial
        cliff) are used.
    band : float, optional
        Height of a band; default 4 times the median radius of the body.
    radius : str, optional
        Radius column.
    body : array_like of bool, optional
        The body's discs (default ``body_mask(frame, column)``).
    reach : float, optional
        Bands whose front lies more than ``reach`` behind the farthest band
        front are left out; default 3 times the height of the discs used
        (from ``water``, or from the lowest disc, to the highest disc's top):
        an overhang of the cliff is shorter than that, the upstream surface
        much farther back.

    Returns
    -------
    float
        x_front; nan when no disc of the body lies above ``water``.
    """
    m = body_mask(frame, column) if body is None else np.asarray(body, bool)
    x = frame.column("x")[m]
    y = frame.column("y")[m]
    r = frame.column(radius)[m]
    if water is not None:
        keep = y >= water
        x, y, r = x[keep], y[keep], r[keep]
    if len(x) == 0:
        return float("nan")
    h = 4.0 * float(np.median(r)) if band is None else float(band)
    if not h > 0:
        raise ValueError(f"front_position: band height must be > 0 (got {h:g})")
    if reach is None:
        base = float(water) if water is not None else float(np.min(y - r))
        reach = 3.0 * (float(np.max(y + r)) - base)
    if not reach >= 0:
        raise ValueError(f"front_position: reach must be >= 0 (got {reach:g})")
    k = np.floor((y - y.min()) / h).astype(np.int64)
    edge = np.full(k.max() + 1, -np.inf)
    np.maximum.at(edge, k, x + r)
    edge = edge[np.isfinite(edge)]
    return float(np.median(edge[edge >= edge.max() - reach]))


def front_series(frames: Sequence[DumpFrame], dt: float, column: str = "c_frag",
                 water: float | None = None, band: float | None = None,
                 radius: str = "radius") -> np.ndarray:
    """Front position and body size per frame.

    Parameters
    ----------
    frames : sequence of icedem.io.DumpFrame
        The frames.
    dt : float
        Time step (s): time = (step - first step) dt.
    column : str, optional
        Fragment-ID column.
    water : float, optional
        Water level (as in ``front_position``).
    band : float, optional
        Band height (as in ``front_position``).
    radius : str, optional
        Radius column.

    Returns
    -------
    numpy.ndarray
        Structured array (``FRONT_DTYPE``): step, time, front (x_front),
        front_max (largest x + r of the body), body (discs), body_area
        (sum of pi r^2).
    """
    out = np.zeros(len(frames), FRONT_DTYPE)
    if not len(frames):
        return out
    step0 = frames[0].step
    for k, fr in enumerate(frames):
        m = body_mask(fr, column)
        r = fr.column(radius)
        out[k] = (fr.step, (fr.step - step0) * dt,
                  front_position(fr, column, water, band, radius, body=m),
                  float(np.max(fr.column("x")[m] + r[m])) if m.any() else np.nan,
                  int(m.sum()), float(np.sum(np.pi * r[m] ** 2)))
    return out


# ---------------------------------------------------------------------------
# pieces and events

def detachments(frames: Sequence[DumpFrame], dt: float, column: str = "c_frag",
                radius: str = "radius", first_only: bool = True) -> np.ndarray:
    """The pieces leaving the body, with their time and area.

    ``icedem.fragments.calving_events`` with the disc area pi r^2 as the
    weight.

    Parameters
    ----------
    frames : sequence of icedem.io.DumpFrame
        The frames (not changed).
    dt : float
        Time step (s): time = (step - first step) dt.
    column : str, optional
        Fragment-ID column.
    radius : str, optional
        Radius column (the area of a piece is the sum of pi r^2 of the discs
        that left).
    first_only : bool, optional
        Each disc counts only the first time it leaves the body.

    Returns
    -------
    numpy.ndarray
        Structured array (``PIECE_DTYPE``): step, time, key, size (discs),
        weight (area), fragment.
    """
    from .io import DumpFrame

    if not len(frames):
        return np.zeros(0, PIECE_DTYPE)
    withw = [DumpFrame(fr.step, fr.box, list(fr.columns) + ["_area"],
                       {**fr.data, "_area": np.pi * fr.column(radius) ** 2}, fr.path)
             for fr in frames]
    ev = calving_events(withw, column=column, weights="_area", first_only=first_only)
    out = np.zeros(len(ev), PIECE_DTYPE)
    for name in ev.dtype.names:
        out[name] = ev[name]
    out["time"] = (ev["step"] - frames[0].step) * dt
    return out


def melt_residue(frames: Sequence[DumpFrame], pieces: np.ndarray, max_size: int = 2,
                 reach: float = 1.25, column: str = "c_frag",
                 radius: str = "radius") -> np.ndarray:
    """Which pieces a melt step freed rather than fracture (melt residue).

    A deck that melts the body's face by deleting discs (``delete_atoms ...
    bond yes``) also deletes their beams, and a face disc whose last beams
    went with a melted neighbour leaves the body without any fracture.  A
    disc melted between frames k - 1 and k is one in the body at frame
    k - 1 and absent at frame k.  A piece of at most ``max_size`` discs
    leaving at frame k is melt residue when one of its discs was, at frame
    k - 1, within ``reach`` (r_i + r_j) of a disc melted in that interval
    (beams join discs up to C (r_i + r_j), C = 1.2 in the ICEDEM lattices).
    Larger pieces always count as calving (a block whose last hold melted
    calves); a frame interval holds one melt step in the decks of
    examples/glacier.

    Parameters
    ----------
    frames : sequence of icedem.io.DumpFrame
        The frames of ``detachments`` (with ``id``, x, y, the radius and the
        fragment columns).
    pieces : numpy.ndarray
        ``detachments(frames, ...)``.
    max_size : int, optional
        Largest piece (discs) that can be melt residue; 0: none is.
    reach : float, optional
        Neighbour distance in units of r_i + r_j (> 0).
    column, radius : str, optional
        Fragment-ID and radius columns.

    Returns
    -------
    numpy.ndarray
        (len(pieces),) bool, True for melt residue.
    """
    from scipy.spatial import cKDTree

    if not reach > 0:
        raise ValueError(f"melt_residue: reach must be > 0 (got {reach})")
    out = np.zeros(len(pieces), bool)
    if max_size < 1 or not len(pieces):
        return out
    steps = np.array([fr.step for fr in frames])
    for k in np.unique(pieces["step"][pieces["size"] <= max_size]):
        j = int(np.searchsorted(steps, k))
        if j == 0 or j >= len(steps) or steps[j] != k:
            continue
        prev, cur = frames[j - 1], frames[j]
        pid = prev.column("id").astype(np.int64)
        cid = cur.column("id").astype(np.int64)
        body = body_mask(prev, column)
        melted = body & ~np.isin(pid, cid)
        if not melted.any():
            continue
        px = np.column_stack([prev.column("x"), prev.column("y")])
        pr = np.asarray(prev.column(radius), float)
        mx, mr = px[melted], pr[melted]
        tree = cKDTree(mx)
        lab = np.asarray(cur.column(column)).astype(np.int64)
        keys = np.where(lab == 0, -1 - cid, lab)
        was_body = np.isin(cid, pid[body])
        for n in np.nonzero((pieces["step"] == k) & (pieces["size"] <= max_size))[0]:
            mine = cid[(keys == pieces["key"][n]) & was_body]
            for q in np.nonzero(np.isin(pid, mine))[0]:
                near = np.asarray(tree.query_ball_point(px[q], reach * (pr[q] + mr.max())), int)
                if np.any(np.hypot(*(px[q] - mx[near]).T) < reach * (pr[q] + mr[near])):
                    out[n] = True
                    break
    return out


def group_events(pieces: np.ndarray, window: float, min_size: float = 1,
                 min_piece: float = 1, grouping: str = "chain") -> np.ndarray:
    """Group the pieces into calving events by a time window.

    ``grouping="chain"`` (default): single linkage in time: the pieces,
    sorted by time, start a new event where the gap to the previous piece
    exceeds ``window``.  ``grouping="bins"``: consecutive windows
    [k w, (k + 1) w) of the pieces' time (from the first frame): the pieces
    of one window form one event (a burst longer than a window is several
    events).

    Parameters
    ----------
    pieces : numpy.ndarray
        Structured array with fields ``time``, ``step``, ``size`` and
        ``weight`` (``detachments``).
    window : float
        Pieces leaving within ``window`` seconds of each other form one
        event (>= 0).
    min_size : float, optional
        Events of fewer discs are dropped (after grouping).
    min_piece : float, optional
        Pieces of fewer discs are debris, left out before grouping.
    grouping : {"chain", "bins"}, optional
        How pieces join an event (above).

    Returns
    -------
    numpy.ndarray
        Structured array (``EVENT_DTYPE``), one row per event in time
        order: step and time of the first piece, t_end (time of the last
        piece), n_pieces, size (discs), area (sum of the pieces' weights),
        largest_piece (discs), front_drop (nan here; ``analyze_calving``
        fills it).
    """
    if window < 0:
        raise ValueError(f"group_events: window must be >= 0 (got {window:g})")
    if grouping not in ("chain", "bins"):
        raise ValueError(f"group_events: grouping must be 'chain' or 'bins' (got {grouping!r})")
    if grouping == "bins" and not window > 0:
        raise ValueError("group_events: grouping 'bins' needs a window > 0")
    p = pieces[pieces["size"] >= min_piece]
    p = p[np.argsort(p["time"], kind="stable")]
    if len(p) == 0:
        return np.zeros(0, EVENT_DTYPE)
    if grouping == "bins":
        # the window of each piece (1e-9 relative slack: times are steps * dt)
        k = np.floor(p["time"] / window * (1 + 1e-12) + 1e-9).astype(np.int64)
        start = np.concatenate([[True], np.diff(k) > 0])
    else:
        # a gap longer than the window starts an event (1e-9 relative slack:
        # times are steps * dt, a gap of exactly the window joins)
        start = np.concatenate([[True], np.diff(p["time"]) > window * (1 + 1e-9)])
    gid = np.cumsum(start) - 1
    n = gid[-1] + 1
    out = np.zeros(n, EVENT_DTYPE)
    first = np.nonzero(start)[0]
    last = np.concatenate([first[1:], [len(p)]]) - 1
    out["step"] = p["step"][first]
    out["time"] = p["time"][first]
    out["t_end"] = p["time"][last]
    out["n_pieces"] = np.bincount(gid, minlength=n)
    out["size"] = np.bincount(gid, weights=p["size"], minlength=n).round().astype(np.int64)
    out["area"] = np.bincount(gid, weights=p["weight"], minlength=n)
    big = np.zeros(n, np.int64)
    np.maximum.at(big, gid, p["size"])
    out["largest_piece"] = big
    out["front_drop"] = np.nan
    return out[out["size"] >= min_size]


def waiting_times(events: np.ndarray) -> np.ndarray:
    """Waiting times between consecutive events.

    Parameters
    ----------
    events : numpy.ndarray
        Structured array with a ``time`` field (``group_events``), or the
        event times.

    Returns
    -------
    numpy.ndarray
        Differences of the sorted event times (one fewer than the events).
    """
    t = np.asarray(events["time"] if getattr(events, "dtype", None) is not None and
                   events.dtype.names else events, float)
    return np.diff(np.sort(t))


# ---------------------------------------------------------------------------
# fits with bootstrap errors

@dataclass
class SizeFit:
    """Power-law fit of the event sizes with bootstrap errors (``bootstrap_power_law``).

    Attributes
    ----------
    tau : float
        Maximum-likelihood exponent of p(s) ∝ s^-tau, s >= s_min.
    tau_se : float
        Bootstrap standard error (standard deviation of the resampled tau).
    tau_lo, tau_hi : float
        Bootstrap percentile interval of ``level``.
    level : float
        Level of the interval (0.9: the 5th and 95th percentiles).
    tau_se_mle : float
        Analytic MLE error (tau - 1)/sqrt(n_tail).
    s_min : float
        Lower end of the fitted sizes.
    s_min_rule : str
        ``"ks"`` (smallest Kolmogorov-Smirnov distance) or ``"fixed"``.
    n_tail : int
        Events with size >= s_min.
    n_total : int
        All events.
    discrete : bool
        Discrete (Hurwitz zeta) or continuous likelihood.
    ks : float
        KS distance of the fit on the tail.
    n_boot : int
        Bootstrap resamples used (refits that fail or give an infinite tau,
        a resampled tail all at s_min, left out).
    tau_se_fixed : float
        Bootstrap standard error with s_min held at its value (the tail
        resampled only): equal to ``tau_se`` for a fixed s_min; for the KS
        rule the difference is the share of the s_min choice.
    s_min_lo, s_min_hi : float
        Range of s_min chosen in the resamples (equal to s_min when fixed).
    fit : icedem.fragments.PowerLawFit
        The fit itself (``plot.plot_size_distribution`` draws it).
    lr_exp : float
        Log-likelihood ratio R = ln L(power law) - ln L(exponential) on the
        tail (Clauset et al. 2009, section 5): > 0 favours the power law.
        The exponential is p(s) ∝ exp(-(s - s_min)/m) on s >= s_min
        (geometric for discrete sizes), m by maximum likelihood.
    lr_exp_p : float
        Vuong's two-sided p-value of R (small: the sign of R is
        significant).
    """
    tau: float
    tau_se: float
    tau_lo: float
    tau_hi: float
    level: float
    tau_se_mle: float
    s_min: float
    s_min_rule: str
    n_tail: int
    n_total: int
    discrete: bool
    ks: float
    n_boot: int
    tau_se_fixed: float
    s_min_lo: float
    s_min_hi: float
    fit: PowerLawFit = field(repr=False)
    lr_exp: float = float("nan")
    lr_exp_p: float = float("nan")


def _lr_power_exponential(tail, tau, s_min, discrete):
    """Vuong test of the power law against the exponential on the tail."""
    from scipy import special

    x = np.asarray(tail, float)
    n = len(x)
    m = float(np.mean(x - s_min))
    if n < 2 or not m > 0:
        return float("nan"), float("nan")
    if discrete:
        lp = -tau * np.log(x) - np.log(special.zeta(tau, s_min))
        q = m / (1.0 + m)                    # geometric: P(s) = (1 - q) q^(s - s_min)
        le = np.log1p(-q) + (x - s_min) * np.log(q)
    else:
        lp = np.log((tau - 1) / s_min) - tau * np.log(x / s_min)
        le = -np.log(m) - (x - s_min) / m
    d = lp - le
    R = float(d.sum())
    sd = float(d.std())
    p = float(special.erfc(abs(R) / (np.sqrt(2 * n) * sd))) if sd > 0 else float("nan")
    return R, p


def bootstrap_power_law(sizes: ArrayLike, s_min: float | None = None,
                        discrete: bool | None = None, n_boot: int = 1000, seed: int = 0,
                        level: float = 0.9, min_tail: int = 10) -> SizeFit:
    """Power law above s_min with bootstrap errors from resampled events.

    The fit is ``icedem.fragments.fit_power_law``.  Each resample draws
    ``len(sizes)`` sizes with replacement and repeats the fit: with a fixed
    ``s_min`` only the exponent is refitted; with ``s_min=None`` the KS
    choice of s_min is repeated too, so the error includes it.

    Parameters
    ----------
    sizes : array_like
        Positive event sizes.
    s_min : float, optional
        Fixed lower end; None: the smallest KS distance (at least
        ``min_tail`` sizes above it).
    discrete : bool, optional
        None: discrete if all sizes are integers.
    n_boot : int, optional
        Resamples (0: no errors, nan).
    seed : int, optional
        Seed of the resampling.
    level : float, optional
        Level of the percentile interval.
    min_tail : int, optional
        Fewest sizes above a KS candidate s_min.

    Returns
    -------
    SizeFit
        Exponent, errors and the fit.
    """
    s = np.asarray(sizes, float)
    if discrete is None:
        discrete = bool(len(s) and np.all(s == np.round(s)))
    mt = min(min_tail, max(2, len(s) // 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        fit = fit_power_law(s, s_min=s_min, discrete=discrete, n_boot=0, min_tail=mt)
    taus, smins = [], []
    rng = np.random.default_rng(seed)
    for _ in range(n_boot):
        b = s[rng.integers(0, len(s), len(s))]
        try:
            # a resampled tail all at s_min has no finite continuous MLE: left out
            with np.errstate(divide="ignore", invalid="ignore"):
                f = fit_power_law(b, s_min=s_min, discrete=discrete, n_boot=0, min_tail=mt)
        except ValueError:           # fewer than 2 resampled sizes >= s_min
            continue
        if np.isfinite(f.tau):
            taus.append(f.tau)
            smins.append(f.s_min)
    taus = np.array(taus)
    q = (0.5 * (1 - level), 0.5 * (1 + level))
    if len(taus) >= 2:
        se = float(np.std(taus, ddof=1))
        lo, hi = (float(v) for v in np.quantile(taus, q))
        slo, shi = float(np.min(smins)), float(np.max(smins))
    else:
        se = lo = hi = float("nan")
        slo = shi = fit.s_min
    se_fixed = se
    if s_min is None and n_boot and fit.n_tail >= 2:
        # the same fit with s_min held: fragments.fit_power_law's own bootstrap
        with np.errstate(divide="ignore", invalid="ignore"):
            se_fixed = fit_power_law(s, s_min=fit.s_min, discrete=discrete, n_boot=n_boot,
                                     seed=seed + 1).tau_err
    lr, lr_p = _lr_power_exponential(s[s >= fit.s_min], fit.tau, fit.s_min, fit.discrete)
    return SizeFit(fit.tau, se, lo, hi, level, (fit.tau - 1) / np.sqrt(fit.n_tail), fit.s_min,
                   "fixed" if s_min is not None else "ks", fit.n_tail, fit.n_total,
                   fit.discrete, fit.ks, len(taus), float(se_fixed), slo, shi, fit, lr, lr_p)


@dataclass
class WaitingTimeFit:
    """Shifted exponential fit of the waiting times (``fit_waiting_times``).

    p(dt) = rate exp(-rate (dt - shift)) for dt > shift.

    Attributes
    ----------
    n : int
        Waiting times.
    mean : float
        Mean waiting time <dt>.
    mean_se : float
        Bootstrap standard error of the mean.
    mean_lo, mean_hi : float
        Bootstrap percentile interval of the mean.
    std : float
        Standard deviation of the waiting times.
    cv : float
        Coefficient of variation std/mean.
    cv_se : float
        Bootstrap standard error of cv.
    cv_excess : float
        std/(mean - shift): 1 for a Poisson process seen through the window.
    shift : float
        The shift w (the window of the grouping).
    rate : float
        Maximum likelihood lambda = 1/(mean - shift).
    rate_se : float
        Bootstrap standard error of the rate.
    ks : float
        KS distance between the waiting times and the fitted exponential.
    level : float
        Level of the interval.
    n_boot : int
        Bootstrap resamples.
    """
    n: int
    mean: float
    mean_se: float
    mean_lo: float
    mean_hi: float
    std: float
    cv: float
    cv_se: float
    cv_excess: float
    shift: float
    rate: float
    rate_se: float
    ks: float
    level: float
    n_boot: int


def fit_waiting_times(waits: ArrayLike, shift: float = 0.0, n_boot: int = 1000, seed: int = 0,
                      level: float = 0.9) -> WaitingTimeFit:
    """Exponential fit of waiting times above a shift, with bootstrap errors.

    Maximum likelihood of p(dt) = lambda exp(-lambda (dt - shift)), dt >
    shift: 1/lambda = <dt> - shift.  The bootstrap resamples the waiting
    times with replacement.

    Parameters
    ----------
    waits : array_like
        Waiting times (at least 2).
    shift : float, optional
        Least possible waiting time (the grouping window).
    n_boot : int, optional
        Resamples (0: errors nan).
    seed : int, optional
        Seed of the resampling.
    level : float, optional
        Level of the percentile interval of the mean.

    Returns
    -------
    WaitingTimeFit
        Mean, CV, rate and their errors, KS distance.
    """
    w = np.asarray(waits, float)
    if len(w) < 2:
        raise ValueError(f"fit_waiting_times: need at least 2 waiting times (got {len(w)})")
    mean, std = float(w.mean()), float(w.std(ddof=1))
    ex = mean - shift
    rate = 1.0 / ex if ex > 0 else float("inf")
    nan = float("nan")
    mse = mlo = mhi = cse = rse = nan
    if n_boot:
        rng = np.random.default_rng(seed)
        b = w[rng.integers(0, len(w), (n_boot, len(w)))]
        bm = b.mean(axis=1)
        bs = b.std(axis=1, ddof=1)
        mse = float(np.std(bm, ddof=1))
        mlo, mhi = (float(v) for v in np.quantile(bm, (0.5 * (1 - level), 0.5 * (1 + level))))
        cse = float(np.std(bs / bm, ddof=1))
        with np.errstate(divide="ignore"):
            br = 1.0 / (bm - shift)
        br = br[np.isfinite(br) & (br > 0)]
        rse = float(np.std(br, ddof=1)) if len(br) > 1 else nan
    ws = np.sort(w)
    n = len(ws)
    model = 1.0 - np.exp(-rate * np.clip(ws - shift, 0, None)) if np.isfinite(rate) else \
        np.ones(n)
    ks = float(max(np.max(np.arange(1, n + 1) / n - model), np.max(model - np.arange(n) / n)))
    return WaitingTimeFit(n, mean, mse, mlo, mhi, std, std / mean, cse,
                          std / ex if ex > 0 else nan, float(shift), rate, rse, ks,
                          level, int(n_boot))


# ---------------------------------------------------------------------------
# the whole analysis

@dataclass
class CalvingResult:
    """Everything ``analyze_calving`` measured; ``to_dict()`` for JSON.

    Attributes
    ----------
    settings : dict
        The options used (dt, window, min_size, ...).
    front : numpy.ndarray
        ``front_series`` rows.
    pieces : numpy.ndarray
        ``detachments`` rows (all pieces, debris included).
    events : numpy.ndarray
        ``group_events`` rows.
    waits : numpy.ndarray
        Waiting times between the events.
    size_fit : SizeFit or None
        Fit of the event sizes (None: too few events, see ``notes``).
    wait_fit : WaitingTimeFit or None
        Fit of the waiting times.
    numbers : dict
        Summary numbers (front advance, calved area, breaks ...).
    notes : list of str
        Why a fit is missing, warnings about the settings.
    """
    settings: dict
    front: np.ndarray
    pieces: np.ndarray
    events: np.ndarray
    waits: np.ndarray
    size_fit: SizeFit | None
    wait_fit: WaitingTimeFit | None
    numbers: dict
    notes: list

    def event_sizes(self) -> np.ndarray:
        """The sizes the fit used: discs or areas (``settings['size_by']``).

        Returns
        -------
        numpy.ndarray
            One size per event.
        """
        return (self.events["area"] if self.settings["size_by"] == "area"
                else self.events["size"]).astype(float)

    def to_dict(self) -> dict:
        """The result as plain JSON types.

        Returns
        -------
        dict
            settings, definitions, numbers, fits, notes and the tables
            (front series, events, waiting times) as lists.
        """
        def table(a):
            return {n: a[n].tolist() for n in a.dtype.names}

        def fit(f):
            if f is None:
                return None
            d = asdict(f)
            d.pop("fit", None)
            return d

        return _jsonable({
            "settings": self.settings,
            "definitions": DEFINITIONS,
            "numbers": self.numbers,
            "size_fit": fit(self.size_fit),
            "wait_fit": fit(self.wait_fit),
            "notes": self.notes,
            "front": table(self.front),
            "events": table(self.events),
            "waiting_times": self.waits.tolist(),
        })

    def summary(self) -> str:
        """A few lines with the main numbers.

        Returns
        -------
        str
            The summary printed by ``icedem calving``.
        """
        s, nb = self.settings, self.numbers
        lines = [f"frames: {nb['frames']} ({nb['discs']} discs), t = 0 .. {nb['duration']:.4g} s, "
                 f"dump interval {nb['dump_interval']:.4g} s"]
        f0, f1 = nb["front_start"], nb["front_end"]
        lines.append(f"front x_front: {f0:.4g} -> {f1:.4g} (net {f1 - f0:+.4g}; trend "
                     f"{nb['front_trend']:+.4g} per s); range {nb['front_min']:.4g} .. "
                     f"{nb['front_max']:.4g}")
        lines.append(f"pieces leaving the body: {nb['pieces']} ({nb['pieces_debris']} debris "
                     f"below {s['min_piece']:g} discs), {nb['calved_discs']} discs, "
                     f"{nb['calved_area']:.4g} area")
        if s.get("melt_residue_max", 0):
            lines.append(f"melt residue (pieces of <= {s['melt_residue_max']} discs freed by a "
                         f"melt step, not calving): {nb['melt_residue_pieces']} pieces, "
                         f"{nb['melt_residue_discs']} discs")
        lines.append(f"calving events (window {s['window']:g} s, >= {s['min_size']:g} discs): "
                     f"{nb['events']}; sizes {nb['event_size_min']} .. {nb['event_size_max']} "
                     f"discs, median {nb['event_size_median']:g}")
        if self.size_fit is not None:
            f = self.size_fit
            lines.append(f"size distribution ({s['size_by']}): tau = {f.tau:.3f} +- "
                         f"{f.tau_se:.3f} (bootstrap, {f.n_boot}; s_min held: +- "
                         f"{f.tau_se_fixed:.3f}; {100 * f.level:.0f}% interval "
                         f"{f.tau_lo:.3f} .. {f.tau_hi:.3f}; MLE error {f.tau_se_mle:.3f}), "
                         f"s >= s_min = {f.s_min:g} ({f.s_min_rule}), {f.n_tail} of "
                         f"{f.n_total} events, KS {f.ks:.3f}; against an exponential: "
                         f"R = {f.lr_exp:.2f}, p = {f.lr_exp_p:.2g}")
        if self.wait_fit is not None:
            w = self.wait_fit
            lines.append(f"waiting times: {w.n}, mean {w.mean:.4g} +- {w.mean_se:.2g} s, CV "
                         f"{w.cv:.3f} +- {w.cv_se:.3f} (of dt - w: {w.cv_excess:.3f}); "
                         f"exponential above w = {w.shift:g} s: rate {w.rate:.4g} +- "
                         f"{w.rate_se:.2g} /s, KS {w.ks:.3f}")
        if "breaks" in nb:
            lines.append(f"broken beams: {nb['breaks']}")
        lines += [f"note: {n}" for n in self.notes]
        return "\n".join(lines)


DEFINITIONS = {
    "body": "largest fragment of a frame (label 0 discs: one fragment each)",
    "front": "median over horizontal bands (height 'band', default 4 median radii; only "
             "bands above the water level when given) of the largest x + r of the body's "
             "discs in the band; front_max = largest x + r of the body",
    "piece": "fragment holding discs that were in the body one frame before (each disc "
             "counted the first time it leaves), seen at the first frame after it left",
    "debris": "pieces of fewer than min_piece discs: left out before grouping",
    "melt_residue": "pieces of at most melt_residue_max discs, one of whose discs was within "
                    "1.25 (r_i + r_j) of a disc deleted from the body (melted) since the "
                    "previous frame: freed by the melt, not by fracture; left out before "
                    "grouping (melt_residue_max 0: none)",
    "event": "pieces grouped by single linkage in time: a piece leaving within 'window' s "
             "of the previous one joins its event; time = first piece; size = discs (area "
             "= sum of pi r^2) leaving; events below min_size discs dropped; front_drop = "
             "x_front at the frame before the first piece - x_front at the last piece's",
    "size_fit": "power law p(s) ~ s^-tau above s_min (discrete Hurwitz-zeta likelihood for "
                "discs, continuous for areas), maximum likelihood; s_min fixed or by the "
                "smallest KS distance; bootstrap over events (fit repeated, s_min choice "
                "included), standard error = std of the resampled tau, percentile interval; "
                "lr_exp = ln L(power law) - ln L(exponential above s_min) on the tail, "
                "lr_exp_p = Vuong's p-value",
    "wait_fit": "waiting times = differences of event times (multiples of the dump "
                "interval: times are those of the frames); exponential p(dt) = rate "
                "exp(-rate (dt - w)), dt > w, w = window; 1/rate = mean - w; bootstrap "
                "errors; CV = std/mean",
}


def _jsonable(o):
    if isinstance(o, dict):
        return {str(k): _jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, np.generic):
        o = o.item()
    if isinstance(o, float) and not np.isfinite(o):
        return None
    return o


def analyze_calving(frames: Sequence[DumpFrame], dt: float, window: float,
                    min_size: float = 1, min_piece: float = 1, water: float | None = None,
                    band: float | None = None, size_by: str = "discs",
                    s_min: float | None = None, n_boot: int = 1000, seed: int = 0,
                    level: float = 0.9, min_tail: int = 10, min_events: int = 10,
                    column: str = "c_frag", radius: str = "radius",
                    breaks: np.ndarray | None = None, grouping: str = "chain",
                    melt_residue_max: int = 0) -> CalvingResult:
    """Front position, calving events, size and waiting-time fits of a run.

    Parameters
    ----------
    frames : sequence of icedem.io.DumpFrame
        The dump frames (same time step between them or not).
    dt : float
        Time step of the run (s).
    window : float
        Grouping window of the events (s), see ``group_events``.
    min_size : float, optional
        Smallest event kept (discs).
    min_piece : float, optional
        Pieces below this many discs are debris (not grouped).
    water : float, optional
        Water level for the front (bands above it).
    band : float, optional
        Band height of the front.
    size_by : str, optional
        ``"discs"`` (discrete fit of the disc counts) or ``"area"``
        (continuous fit of the areas).
    s_min : float, optional
        Fixed s_min of the size fit; None: KS choice.
    n_boot : int, optional
        Bootstrap resamples of both fits.
    seed : int, optional
        Seed of the bootstrap.
    level : float, optional
        Level of the bootstrap intervals.
    min_tail : int, optional
        Fewest events above a KS candidate s_min.
    min_events : int, optional
        Fewest events for the size fit (and events - 1 waiting times for
        the waiting-time fit: at least 2).
    column : str, optional
        Fragment-ID column.
    radius : str, optional
        Radius column.
    breaks : numpy.ndarray, optional
        Break events (``io.read_break_events``), counted in ``numbers``.
    grouping : {"chain", "bins"}, optional
        Event grouping of ``group_events``; the waiting-time fit is shifted
        by the window for "chain" (no two events closer), by 0 for "bins".
    melt_residue_max : int, optional
        Pieces of at most this many discs freed by a melt step
        (``melt_residue``) are melt, not calving: left out before grouping
        and counted in ``numbers["melt_residue_pieces"]``; 0 (default): off.

    Returns
    -------
    CalvingResult
        All tables, fits and numbers.
    """
    if size_by not in ("discs", "area"):
        raise ValueError(f"size_by must be 'discs' or 'area' (got {size_by!r})")
    if not len(frames):
        raise ValueError("analyze_calving: no frames")
    if not dt > 0:
        raise ValueError(f"analyze_calving: dt must be > 0 (got {dt})")
    notes = []
    front = front_series(frames, dt, column, water, band, radius)
    pieces = detachments(frames, dt, column, radius)
    residue = melt_residue(frames, pieces, melt_residue_max, column=column, radius=radius)
    events = group_events(pieces[~residue], window, min_size, min_piece, grouping)
    waits = waiting_times(events)
    steps = np.array([fr.step for fr in frames])
    if len(events):
        # front retreat of an event: x_front at the frame before its first
        # piece minus x_front at the frame of its last piece
        k0 = np.searchsorted(steps, events["step"])
        k1 = np.searchsorted(steps, steps[0] + np.rint(events["t_end"] / dt).astype(np.int64))
        k1 = np.minimum(k1, len(steps) - 1)
        events["front_drop"] = front["front"][np.maximum(k0 - 1, 0)] - front["front"][k1]
    dump_dt = float(np.median(np.diff(steps)) * dt) if len(steps) > 1 else float("nan")
    if len(steps) > 1 and window < dump_dt:
        notes.append(f"window {window:g} s is shorter than the dump interval {dump_dt:g} s: "
                     "pieces of different frames are always different events")
    settings = dict(dt=dt, window=window, grouping=grouping, min_size=min_size, min_piece=min_piece,
                    melt_residue_max=melt_residue_max, water=water,
                    band=band, size_by=size_by, s_min=s_min, n_boot=n_boot, seed=seed,
                    level=level, min_tail=min_tail, min_events=min_events, column=column)
    sizes = events["area"] if size_by == "area" else events["size"]
    size_fit = wait_fit = None
    if len(events) >= max(min_events, 3):
        try:
            size_fit = bootstrap_power_law(sizes.astype(float), s_min=s_min,
                                           discrete=size_by == "discs", n_boot=n_boot,
                                           seed=seed, level=level, min_tail=min_tail)
        except ValueError as e:
            notes.append(f"no size fit: {e}")
    else:
        notes.append(f"no size fit: {len(events)} events (fewer than {max(min_events, 3)})")
    if len(waits) >= 2:
        wait_fit = fit_waiting_times(waits, shift=window if grouping == "chain" else 0.0,
                                     n_boot=n_boot, seed=seed,
                                     level=level)
    else:
        notes.append(f"no waiting-time fit: {len(waits)} waiting times")
    if len(events):
        dur = events["t_end"] - events["time"]
        if dur.max() > 10 * max(window, dump_dt if np.isfinite(dump_dt) else 0):
            notes.append(f"the longest event lasts {dur.max():.3g} s (> 10 windows): pieces "
                         "chain into long events; raise min_piece or shorten the window")
    t = front["time"]
    ok = np.isfinite(front["front"])
    trend = (float(np.polyfit(t[ok], front["front"][ok], 1)[0]) if ok.sum() >= 2 and
             np.ptp(t[ok]) > 0 else float("nan"))
    fr_ok = front["front"][ok] if ok.any() else np.array([np.nan])
    duration = float(t[-1])
    nb = dict(frames=len(frames), discs=int(frames[0].n_atoms), duration=duration,
              dump_interval=dump_dt,
              front_start=float(fr_ok[0]), front_end=float(fr_ok[-1]),
              front_min=float(np.min(fr_ok)), front_max=float(np.max(fr_ok)),
              front_trend=trend,
              pieces=int(len(pieces)),
              pieces_debris=int(np.sum(pieces["size"][~residue] < min_piece)),
              melt_residue_pieces=int(residue.sum()),
              melt_residue_discs=int(pieces["size"][residue].sum()),
              single_disc_pieces=int(np.sum(pieces["size"] == 1)),
              calved_discs=int(pieces["size"].sum()),
              calved_area=float(pieces["weight"].sum()),
              calving_rate_area=float(pieces["weight"].sum() / duration) if duration > 0
              else float("nan"),
              events=int(len(events)),
              event_size_min=int(events["size"].min()) if len(events) else 0,
              event_size_max=int(events["size"].max()) if len(events) else 0,
              event_size_median=float(np.median(events["size"])) if len(events) else 0.0,
              event_area_total=float(events["area"].sum()),
              event_duration_max=float((events["t_end"] - events["time"]).max())
              if len(events) else 0.0,
              event_rate=float(len(events) / duration) if duration > 0 else float("nan"),
              front_drop_median=float(np.nanmedian(events["front_drop"]))
              if len(events) and np.isfinite(events["front_drop"]).any() else float("nan"))
    if breaks is not None:
        nb["breaks"] = int(len(breaks))
        if "mode" in (breaks.dtype.names or ()):
            nb["breaks_by_mode"] = {name: int(np.sum(breaks["mode"] == m))
                                    for m, name in ((1, "tension"), (2, "compression"),
                                                    (3, "bending"))}
    return CalvingResult(settings, front, pieces, events, waits, size_fit, wait_fit, nb, notes)


# ---------------------------------------------------------------------------
# pictures

def _fig(ax, figsize):
    import matplotlib.pyplot as plt

    if ax is None:
        return plt.subplots(figsize=figsize)
    return ax.figure, ax


def _save(fig, out, dpi):
    import matplotlib.pyplot as plt

    if out is not None:
        fig.savefig(out, dpi=dpi, bbox_inches="tight")
        plt.close(fig)


def plot_front(result: CalvingResult, ax: Any = None, out: str | os.PathLike | None = None,
               dpi: int = 120) -> Figure:
    """Front position against time, with the event times marked.

    Parameters
    ----------
    result : CalvingResult
        From ``analyze_calving``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into.
    out : str or os.PathLike, optional
        Image file to save to (the figure is then closed).
    dpi : int, optional
        Resolution.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    fig, ax = _fig(ax, (6.5, 3.5))
    f = result.front
    ax.plot(f["time"], f["front"], "o-", ms=2.5, lw=1, label="x_front (median of band fronts)")
    ax.plot(f["time"], f["front_max"], "-", lw=0.7, color="0.5", label="largest x + r of body")
    for k, t in enumerate(result.events["time"]):
        ax.axvline(t, color="tab:red", lw=0.6, alpha=0.5, label="calving event" if k == 0
                   else None)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("front position x")
    ax.legend(fontsize=7)
    _save(fig, out, dpi)
    return fig


def plot_events(result: CalvingResult, breaks: np.ndarray | None = None,
                out: str | os.PathLike | None = None, dpi: int = 120) -> Figure:
    """Calving-event time series: event sizes as stems, cumulative calved area.

    Parameters
    ----------
    result : CalvingResult
        From ``analyze_calving``.
    breaks : numpy.ndarray, optional
        Break events (``io.read_break_events``): their cumulative count is
        drawn too.
    out : str or os.PathLike, optional
        Image file to save to.
    dpi : int, optional
        Resolution.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.5, 5), sharex=True)
    ev = result.events
    if len(ev):
        a1.stem(ev["time"], ev["size"], basefmt=" ")
        a1.set_yscale("log")
        a1.set_ylim(0.7, None)
    a1.set_ylabel("event size (discs)")
    a1.set_title(f"{len(ev)} events (window {result.settings['window']:g} s)", fontsize=9)
    t = result.front["time"]
    p = result.pieces
    cum = np.array([p["weight"][p["time"] <= tt].sum() for tt in t])
    a2.plot(t, cum, "-", label="calved area (all pieces, cumulative)")
    a2.set_ylabel("area")
    a2.set_xlabel("time (s)")
    if breaks is not None and len(breaks):
        a3 = a2.twinx()
        step0 = int(result.front["step"][0])
        tb = np.sort((breaks["step"] - step0) * result.settings["dt"])
        a3.plot(tb, np.arange(1, len(tb) + 1), "k--", lw=0.8, label="broken beams")
        a3.set_ylabel("broken beams (cumulative)")
        a3.legend(loc="center right", fontsize=7)
    a2.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    _save(fig, out, dpi)
    return fig


def plot_waiting_times(result: CalvingResult, ax: Any = None,
                       out: str | os.PathLike | None = None, dpi: int = 120) -> Figure:
    """Waiting-time distribution (survival function) with the exponential fit.

    P(waiting time > dt) of the measured waiting times on a log scale
    against dt, and exp(-rate (dt - w)) of the fit.

    Parameters
    ----------
    result : CalvingResult
        From ``analyze_calving``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into.
    out : str or os.PathLike, optional
        Image file to save to.
    dpi : int, optional
        Resolution.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    fig, ax = _fig(ax, (5, 4))
    w = np.sort(result.waits)
    n = len(w)
    if n:
        ax.step(w, 1.0 - np.arange(n) / n, where="post", label=f"data ({n} waiting times)")
    f = result.wait_fit
    if f is not None and np.isfinite(f.rate):
        x = np.linspace(f.shift, max(w.max(), f.shift + 1e-12), 200)
        ax.plot(x, np.exp(-f.rate * (x - f.shift)), "--",
                label=f"exponential: mean {f.mean:.3g} ± {f.mean_se:.2g} s, CV {f.cv:.2f}")
    ax.set_yscale("log")
    ax.set_xlabel("waiting time dt (s)")
    ax.set_ylabel("P(waiting time > dt)")
    ax.legend(fontsize=7)
    _save(fig, out, dpi)
    return fig


def plot_snapshots(frames: Sequence[DumpFrame], indices: Sequence[int], color_by: str = "fragment",
                   dt: float | None = None, box: Sequence[float] | None = None,
                   water: float | None = None, column: str = "c_frag",
                   damage_column: str = "c_nb", out: str | os.PathLike | None = None,
                   dpi: int = 90) -> Figure:
    """Snapshots of chosen frames, one panel each (``plot.plot_frame``).

    Fragment colours stay with their fragment over the panels (body grey);
    damage is against the first frame of ``frames``.

    Parameters
    ----------
    frames : sequence of icedem.io.DumpFrame
        All frames (the first is the damage reference).
    indices : sequence of int
        Frames drawn (negative: from the end).
    color_by : str, optional
        ``fragment``, ``damage``, ``speed`` or a column (``plot.frame_colors``).
    dt : float, optional
        Time step: the titles show the time.
    box : sequence of float, optional
        (xlo, xhi, ylo, yhi).
    water : float, optional
        Water level drawn as a line.
    column : str, optional
        Fragment-ID column.
    damage_column : str, optional
        Beams-per-disc column (damage = 1 - nb/nb0).
    out : str or os.PathLike, optional
        Image file to save to.
    dpi : int, optional
        Resolution.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    import matplotlib.pyplot as plt

    from .plot import FragmentColors, plot_frame

    idx = [i % len(frames) for i in indices]
    refs = _damage_references(frames, idx, damage_column) if color_by == "damage" else {}
    if box is not None:
        aspect = (box[3] - box[2]) / max(box[1] - box[0], 1e-300)
    else:
        aspect = 0.4
    h = min(max(7.5 * aspect, 1.6), 6.0) + 0.6
    fig, axes = plt.subplots(len(idx), 1, figsize=(8, h * len(idx)), squeeze=False)
    colors = FragmentColors()
    step0 = frames[0].step
    for ax, k in zip(axes[:, 0], idx):
        fr = frames[k]
        tt = f"t = {(fr.step - step0) * dt:.3g} s, " if dt else ""
        plot_frame(fr, color_by, ax=ax, column=column, damage_column=damage_column,
                   reference=refs.get(k, frames[0]), colors=colors, box=box, linewidth=0.05,
                   title=f"{color_by}: {tt}step {fr.step} (frame {k})")
        if water is not None:
            ax.axhline(water, color="tab:blue", lw=0.8)
    fig.tight_layout()
    _save(fig, out, dpi)
    return fig


def _damage_references(frames, idx, column):
    """{frame index: reference frame} for the damage of frames whose atoms
    differ from the first frame's: nb0 of a disc is its beam count in the
    first frame it appears in."""
    from .io import DumpFrame

    ids0 = frames[0].data.get("id")
    out = {}
    need = [k for k in idx if ids0 is None or len(frames[k].data.get("id", ())) != len(ids0)
            or np.any(frames[k].data["id"] != ids0)]
    if not need or ids0 is None:
        return out
    first_id, first_nb = np.zeros(0), np.zeros(0)
    for fr in frames[:max(need) + 1]:
        ids = fr.column("id")
        fresh = ~np.isin(ids, first_id)
        first_id = np.concatenate([first_id, ids[fresh]])
        first_nb = np.concatenate([first_nb, fr.column(column)[fresh]])
    order = np.argsort(first_id)
    first_id, first_nb = first_id[order], first_nb[order]
    for k in need:
        ids = frames[k].column("id")
        nb0 = first_nb[np.searchsorted(first_id, ids)]
        out[k] = DumpFrame(frames[k].step, frames[k].box, ["id", column],
                           {"id": ids, column: nb0})
    return out


def _default_box(frames, result, column="c_frag"):
    """Region around the front: from 1.5 ice thicknesses behind the
    smallest front to 2 thicknesses beyond the largest."""
    f0 = frames[0]
    m = body_mask(f0, column)
    y, r = f0["y"], f0["radius"]
    ylo = float(min(fr["y"].min() - fr["radius"].max() for fr in (frames[0], frames[-1])))
    yhi = float((y + r).max())
    H = float(np.ptp(y[m])) + 2 * float(r.max()) if m.any() else yhi - ylo
    fr_ok = result.front["front_max"][np.isfinite(result.front["front_max"])]
    xmin = float(np.min(fr_ok)) - 1.5 * H
    xmax = float(np.max(fr_ok)) + 2.0 * H
    xlo = max(xmin, float(min(fr["x"].min() for fr in (frames[0], frames[-1]))) - r.max())
    xhi = min(xmax, max(float((fr["x"] + fr["radius"]).max()) for fr in frames) + 0.1 * H)
    return (xlo, xhi, ylo, yhi + 0.05 * H)


def default_snapshot_frames(result: CalvingResult, n_frames: int) -> list:
    """Frames worth a snapshot: the first, before and at the largest event, the last.

    Parameters
    ----------
    result : CalvingResult
        From ``analyze_calving``.
    n_frames : int
        Number of frames.

    Returns
    -------
    list of int
        Sorted frame indices.
    """
    picks = [0, n_frames - 1]
    if len(result.events):
        k = int(np.argmax(result.events["size"]))
        at = int(np.searchsorted(result.front["step"], result.events["step"][k]))
        picks += [max(at - 1, 0), min(at, n_frames - 1)]
    return sorted(set(picks))


def write_report(result: CalvingResult, frames: Sequence[DumpFrame], out_dir: str | os.PathLike,
                 snapshot_frames: Sequence[int] | None = None, animation: bool = True,
                 box: Sequence[float] | None = None, every: int = 1,
                 breaks: np.ndarray | None = None, damage_column: str = "c_nb",
                 anim_name: str = "calving.gif", dpi: int = 90) -> dict:
    """Write the figures and ``results.json`` of a calving analysis into a folder.

    Files: ``front.png``, ``events.png``, ``sizes.png`` (log-binned event
    sizes with the fit), ``waiting_times.png``, ``snapshots_fragment.png``,
    ``snapshots_damage.png`` (when the frames hold ``damage_column``), the
    animation ``calving.gif`` and ``results.json``.

    Parameters
    ----------
    result : CalvingResult
        From ``analyze_calving``.
    frames : sequence of icedem.io.DumpFrame
        The frames analysed.
    out_dir : str or os.PathLike
        Folder (created).
    snapshot_frames : sequence of int, optional
        Frames of the snapshots; default ``default_snapshot_frames``.
    animation : bool, optional
        Write the animation (``plot.animate``, coloured by fragment).
    box : sequence of float, optional
        (xlo, xhi, ylo, yhi) of snapshots and animation; default a region
        around the front.
    every : int, optional
        Every K-th frame in the animation.
    breaks : numpy.ndarray, optional
        Break events, drawn in ``events.png``.
    damage_column : str, optional
        Beams-per-disc column.
    anim_name : str, optional
        File name of the animation (``.gif``, or ``.mp4`` with ffmpeg).
    dpi : int, optional
        Resolution of the snapshots and the animation.

    Returns
    -------
    dict
        {name: path} of the files written.
    """
    import matplotlib.pyplot as plt

    from .plot import animate, plot_size_distribution

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {}
    s = result.settings
    files["front"] = out / "front.png"
    plot_front(result, out=files["front"])
    files["events"] = out / "events.png"
    plot_events(result, breaks=breaks, out=files["events"])
    sizes = result.event_sizes()
    files["sizes"] = out / "sizes.png"
    if len(sizes):
        fig = plot_size_distribution(sizes, fit=result.size_fit.fit if result.size_fit else None,
                                     discrete=s["size_by"] == "discs",
                                     title=f"calving events (window {s['window']:g} s)")
        if result.size_fit is not None:
            f = result.size_fit
            fig.axes[0].text(0.03, 0.03, f"bootstrap: ± {f.tau_se:.3f}, "
                             f"{100 * f.level:.0f}% [{f.tau_lo:.3f}, {f.tau_hi:.3f}]",
                             transform=fig.axes[0].transAxes, fontsize=7)
        fig.axes[0].set_xlabel("event size s (" + ("discs" if s["size_by"] == "discs"
                                                      else "area") + ")")
    else:
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.text(0.5, 0.5, "no calving events", ha="center", transform=ax.transAxes)
    fig.savefig(files["sizes"], dpi=120, bbox_inches="tight")
    plt.close(fig)
    files["waiting_times"] = out / "waiting_times.png"
    plot_waiting_times(result, out=files["waiting_times"])

    if box is None:
        box = _default_box(frames, result, s["column"])
    picks = (default_snapshot_frames(result, len(frames)) if snapshot_frames is None
             else list(snapshot_frames))
    for how in ("fragment", "damage"):
        if how == "damage" and damage_column not in frames[0].data:
            continue
        files[f"snapshots_{how}"] = out / f"snapshots_{how}.png"
        plot_snapshots(frames, picks, how, dt=s["dt"], box=box, water=s["water"],
                       column=s["column"], damage_column=damage_column,
                       out=files[f"snapshots_{how}"], dpi=dpi)
    if animation:
        files["animation"] = out / anim_name
        water = s["water"]

        def line(ax, fr):
            if water is not None:
                ax.axhline(water, color="tab:blue", lw=0.8)

        animate(list(frames), files["animation"], color_by="fragment", every=every, fps=6,
                column=s["column"], box=box, dt=s["dt"], dpi=max(40, dpi - 30),
                linewidth=0.0, on_frame=line)
    files["results"] = out / "results.json"
    d = result.to_dict()
    d["files"] = {k: v.name for k, v in files.items()}
    d["snapshot_frames"] = picks
    with open(files["results"], "w") as fh:
        json.dump(d, fh, indent=1)
    return {k: str(v) for k, v in files.items()}
