# SPDX-License-Identifier: GPL-2.0-or-later
"""Scenes: disc lattices, geometry cuts, beams and the one bpm/sphere writer.

A scene is a set of 2D discs (centres ``x`` (N, 2), radii ``r`` (N,)) and
the beams that join them (``beams`` (M, 2), 0-based indices into ``x``;
the data file gets atom IDs = index + 1).  This module holds the pieces
that the example generators, the benchmarks and the tests share:

- lattice builders: ``triangular_sites`` (+ ``jitter_square`` /
  ``jitter_disc``), ``jittered_triangular``, ``random_packing``;
- radii: ``radii_half_nearest``, ``radii_grow``;
- geometry cuts (masks of the discs to keep): ``cut_rectangle``,
  ``cut_notch``, ``cut_glacier`` (surface and bed profiles);
- profiles: ``read_profile`` (a two-column table x y), ``check_profiles``
  (the surface above the bed), ``polyline_profile`` and ``polyline_distance``
  (the bed of ``fix icedem/wall polyline``: rays beyond the ends);
- joining: ``join_beams`` (Delaunay + C rule, Eq. 7, from
  ``icedem.lattice.delaunay_beams``), ``join_within`` (distance rule);
- boundary groups: ``edge_groups``, ``profile_groups``;
- guarantees: ``check_scene`` (no disc without a beam, boundary rows bonded
  like the interior, no overlapping bonded pair), run by ``write_data`` on
  every file it writes;
- ``write_data`` (atom_style bpm/sphere) and ``deck_header``.

Join the beams over the final cut (cut first, then ``join_beams``): the
Delaunay rule then bonds the discs of a cut face to each other and to the
ice behind them like interior discs.  Discs touching a wall (bed, back
wall) must not get radii clipped far below their neighbours', or the C
rule no longer bonds them; ``check_scene`` catches both defects.
"""

from __future__ import annotations

import os
from typing import Callable, Iterable, Mapping, Sequence, Union

import numpy as np
from numpy.typing import ArrayLike

from .lattice import delaunay_beams

__all__ = ["SceneError", "triangular_sites", "jitter_square", "jitter_disc",
           "jittered_triangular", "random_packing", "radii_half_nearest", "radii_grow",
           "cut_rectangle", "cut_notch", "cut_glacier", "read_profile", "check_profiles",
           "polyline_profile", "polyline_distance", "relax_bed_row", "join_beams", "join_within",
           "edge_groups", "profile_groups", "check_scene", "write_data", "deck_header",
           "MIN_BOUNDARY_RATIO", "MAX_OVERLAP"]

#: a boundary row of a triangular lattice keeps 4 of the 6 interior neighbours
#: (ratio 2/3); a boundary group whose mean coordination is below this
#: fraction of the interior mean is under-bonded
MIN_BOUNDARY_RATIO = 0.6
#: largest allowed overlap of a bonded pair, (r1 + r2 - d) / (r1 + r2)
MAX_OVERLAP = 1e-6

SQRT3_2 = np.sqrt(3.0) / 2.0

#: a profile y(x): a constant, a function of x, or (K, 2) points (x, y)
Profile = Union[float, Callable[[np.ndarray], np.ndarray], ArrayLike]


class SceneError(ValueError):
    """A scene breaks one of the guarantees of ``check_scene``."""


# ---------------------------------------------------------------------------
# lattice builders
# ---------------------------------------------------------------------------

def triangular_sites(nx: int, ny: int, a: float = 1.0, shift: Sequence[float] = (0.0, 0.0),
                     order: str = "rows") -> np.ndarray:
    """Sites of a triangular lattice with horizontal rows.

    Site (i, j) is at ``(a (i + (j % 2) / 2 + shift[0]), h (j + shift[1]))``
    with the row spacing h = a sqrt(3)/2 (odd rows shifted by a/2).

    Parameters
    ----------
    nx, ny : int
        Sites per row and number of rows.
    a : float, optional
        Lattice spacing.
    shift : sequence of float, optional
        Position of site (0, 0) in units of (a, h).
    order : {"rows", "columns"}, optional
        ``"rows"``: index k = j nx + i (row by row); ``"columns"``: k = i ny + j.

    Returns
    -------
    numpy.ndarray
        (nx ny, 2) site positions.
    """
    if order == "rows":
        j, i = np.divmod(np.arange(nx * ny), nx)
    elif order == "columns":
        i, j = np.divmod(np.arange(nx * ny), ny)
    else:
        raise ValueError(f"triangular_sites: order must be 'rows' or 'columns', not {order!r}")
    h = a * SQRT3_2
    return np.column_stack([a * (i + 0.5 * (j % 2) + shift[0]), h * (j + shift[1])])


def jitter_square(x: ArrayLike, amount: float, rng: np.random.Generator) -> np.ndarray:
    """Move each site by a random vector uniform in the square [-amount, amount]^2.

    Parameters
    ----------
    x : array_like
        (N, 2) sites.
    amount : float
        Half width of the square (length units).
    rng : numpy.random.Generator
        Random generator (one ``uniform`` draw of shape (N, 2)).

    Returns
    -------
    numpy.ndarray
        The moved sites.
    """
    x = np.asarray(x, float)
    return x + rng.uniform(-amount, amount, x.shape)


def jitter_disc(x: ArrayLike, amount: float, rng: np.random.Generator) -> np.ndarray:
    """Move each site by a random vector uniform in a disc of radius ``amount``.

    Parameters
    ----------
    x : array_like
        (N, 2) sites.
    amount : float
        Radius of the disc (length units).
    rng : numpy.random.Generator
        Random generator (draws the N angles, then the N radii).

    Returns
    -------
    numpy.ndarray
        The moved sites.
    """
    x = np.asarray(x, float)
    phi = rng.uniform(0, 2 * np.pi, len(x))
    rr = amount * np.sqrt(rng.uniform(0, 1, len(x)))
    return x + np.column_stack([rr * np.cos(phi), rr * np.sin(phi)])


def jittered_triangular(mask: Callable[[np.ndarray, np.ndarray], np.ndarray],
                        extent: Sequence[float], a: float = 1.0, jitter: float = 0.15,
                        seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Jittered triangular lattice over a region, radii half the nearest distance.

    Sites of spacing ``a`` cover ``extent`` (with one site of margin), each is
    moved uniformly in a disc of radius ``jitter * a`` (``jitter_disc``), and
    the discs where ``mask(x, y)`` is true are kept.  Radii: half the distance
    to the nearest other centre (no two discs overlap, each touches one).

    Parameters
    ----------
    mask : callable
        ``mask(x, y) -> bool array``: the region (applied after the jitter).
    extent : sequence of float
        (xlo, xhi, ylo, yhi) the sites must cover.
    a : float, optional
        Lattice spacing.
    jitter : float, optional
        Jitter radius as a fraction of ``a``.
    seed : int, optional
        Seed of ``numpy.random.default_rng``.

    Returns
    -------
    x : numpy.ndarray
        (N, 2) disc centres.
    r : numpy.ndarray
        (N,) radii.
    """
    rng = np.random.default_rng(seed)
    h = a * SQRT3_2
    xlo, xhi, ylo, yhi = extent
    js = np.arange(int(np.floor(ylo / h)) - 1, int(np.ceil(yhi / h)) + 2)
    pts = []
    for j in js:
        xs = np.arange(np.floor(xlo / a) - 1, np.ceil(xhi / a) + 2) * a + 0.5 * a * (j % 2)
        pts.append(np.column_stack([xs, np.full(len(xs), j * h)]))
    x = jitter_disc(np.vstack(pts), jitter * a, rng)
    x = x[mask(x[:, 0], x[:, 1])]
    return x, radii_half_nearest(x)


def random_packing(n: int, dmin: float = 0.5, dmax: float = 2.0, phi: float = 0.84,
                   aspect: float = 1.0, seed: int = 1, steps: int = 3000
                   ) -> tuple[np.ndarray, np.ndarray, tuple[float, float, float, float]]:
    """A relaxed random packing of ``n`` discs in a periodic box.

    Wraps ``icedem.lattice.random_disc_packing`` (diameters uniform in
    [dmin, dmax], packing fraction ``phi``, overlaps relaxed by gradient
    descent).

    Parameters
    ----------
    n : int
        Number of discs.
    dmin, dmax : float, optional
        Diameter range.
    phi : float, optional
        Packing fraction.
    aspect : float, optional
        Box aspect ratio Lx / Ly.
    seed : int, optional
        Random seed.
    steps : int, optional
        Relaxation steps.

    Returns
    -------
    x : numpy.ndarray
        (n, 2) centres (in the box).
    r : numpy.ndarray
        (n,) radii.
    box : tuple of float
        (0, Lx, 0, Ly).
    """
    from .lattice import random_disc_packing

    return random_disc_packing(n, dmin, dmax, phi, aspect, seed, steps)


# ---------------------------------------------------------------------------
# radii
# ---------------------------------------------------------------------------

def radii_half_nearest(x: ArrayLike) -> np.ndarray:
    """Radii equal to half the distance to the nearest other centre.

    Parameters
    ----------
    x : array_like
        (N, 2) centres (N >= 2).

    Returns
    -------
    numpy.ndarray
        (N,) radii; no two discs overlap.
    """
    from scipy.spatial import cKDTree

    x = np.asarray(x, float)
    d, _ = cKDTree(x).query(x, k=2)
    return 0.5 * d[:, 1]


def radii_grow(x: ArrayLike, rng: np.random.Generator, wall: ArrayLike | None = None,
               sweeps: int = 6, k: int = 9, shrink: float = 0.999999) -> np.ndarray:
    """Polydisperse radii: each disc grows until it touches its closest neighbour.

    Start at half the nearest-neighbour distance (capped by ``wall``), then
    ``sweeps`` times, in a random order, set ``r_i = max(r_i, min(min_j (d_ij - r_j),
    wall_i))`` over the ``k - 1`` nearest neighbours.  No two discs overlap and
    no disc crosses a wall; most touch two or more neighbours.

    Parameters
    ----------
    x : array_like
        (N, 2) centres.
    rng : numpy.random.Generator
        Draws the order of each sweep (``rng.permutation``).
    wall : array_like, optional
        (N,) largest radius a wall allows each disc (its distance to the wall).
    sweeps : int, optional
        Number of growth sweeps.
    k : int, optional
        Neighbours considered (including the disc itself).
    shrink : float, optional
        Final factor on all radii (keeps touching discs a rounding error apart).

    Returns
    -------
    numpy.ndarray
        (N,) radii.
    """
    from scipy.spatial import cKDTree

    x = np.asarray(x, float)
    d, nb = cKDTree(x).query(x, k=k)
    wall = np.full(len(x), np.inf) if wall is None else np.asarray(wall, float)
    r = np.minimum(0.5 * d[:, 1], wall)
    for _ in range(sweeps):
        for i in rng.permutation(len(x)):
            r[i] = max(r[i], min(float(np.min(d[i, 1:] - r[nb[i, 1:]])), wall[i]))
    return r * shrink


# ---------------------------------------------------------------------------
# geometry cuts (masks of the discs to keep)
# ---------------------------------------------------------------------------

def cut_rectangle(x: ArrayLike, xlo: float, xhi: float, ylo: float, yhi: float) -> np.ndarray:
    """Mask of the centres inside the closed rectangle [xlo, xhi] x [ylo, yhi].

    Parameters
    ----------
    x : array_like
        (N, 2) centres.
    xlo, xhi, ylo, yhi : float
        The rectangle.

    Returns
    -------
    numpy.ndarray
        (N,) bool, True = keep.
    """
    x = np.asarray(x, float)
    return (x[:, 0] >= xlo) & (x[:, 0] <= xhi) & (x[:, 1] >= ylo) & (x[:, 1] <= yhi)


def cut_notch(x: ArrayLike, front: float, depth: float, y_centre: float, height: float
              ) -> np.ndarray:
    """Mask of the centres outside a rectangular notch cut into a front.

    The notch removes the centres with ``x > front - depth`` and
    ``|y - y_centre| < height / 2`` (a melt notch at the water line of a cliff
    at ``x = front``).  ``depth <= 0`` or ``height <= 0`` keeps everything.

    Parameters
    ----------
    x : array_like
        (N, 2) centres.
    front : float
        x of the cliff.
    depth, height : float
        Notch depth (into the ice) and height.
    y_centre : float
        Height of the notch centre.

    Returns
    -------
    numpy.ndarray
        (N,) bool, True = keep.
    """
    x = np.asarray(x, float)
    if depth <= 0 or height <= 0:
        return np.ones(len(x), bool)
    return ~((x[:, 0] > front - depth) & (np.abs(x[:, 1] - y_centre) < height / 2))


def _profile(p):
    if callable(p):
        return p
    if np.isscalar(p):
        return lambda u: np.full(np.shape(u), float(p))
    pts = np.asarray(p, float)
    return lambda u: np.interp(u, pts[:, 0], pts[:, 1])


def cut_glacier(x: ArrayLike, surface: Profile, bed: Profile, front: float | None = None,
                back: float | None = None, r: ArrayLike | None = None) -> np.ndarray:
    """Mask of the centres inside a glacier between a bed and a surface profile.

    Keeps ``bed(x) + r <= y <= surface(x) - r`` (with ``r = 0`` unless radii
    are given, then the whole disc lies between the profiles) and
    ``back <= x <= front`` where given.

    Parameters
    ----------
    x : array_like
        (N, 2) centres.
    surface, bed : float, callable or array_like
        Profiles y(x): a constant, a function of x, or (K, 2) points (x, y)
        (linear interpolation, constant beyond the ends).
    front, back : float, optional
        x of the cliff and of the back end.
    r : array_like, optional
        (N,) radii: keep only discs wholly inside.

    Returns
    -------
    numpy.ndarray
        (N,) bool, True = keep.
    """
    x = np.asarray(x, float)
    rr = 0.0 if r is None else np.asarray(r, float)
    s, b = _profile(surface), _profile(bed)
    keep = (x[:, 1] - rr >= b(x[:, 0])) & (x[:, 1] + rr <= s(x[:, 0]))
    if front is not None:
        keep &= x[:, 0] + rr <= front
    if back is not None:
        keep &= x[:, 0] - rr >= back
    return keep


# ---------------------------------------------------------------------------
# profiles
# ---------------------------------------------------------------------------

def read_profile(path: str | os.PathLike) -> np.ndarray:
    """Read a profile table: two columns x y per line, ``#`` starts a comment.

    Parameters
    ----------
    path : str or os.PathLike
        The table (blank lines and comments are skipped; any order of x).

    Returns
    -------
    numpy.ndarray
        (K, 2) points (x, y), sorted by x, K >= 2.

    Raises
    ------
    SceneError
        With the file name and the reason: the file is missing or unreadable,
        an entry is not a number, a line does not hold two columns, fewer than
        two rows, or an x appears twice.
    """
    try:
        with open(path) as fh:
            text = fh.read()
    except OSError as e:
        raise SceneError(f"{path}: cannot read the profile table ({e.strerror or e})") from None
    rows, lines = [], []
    for k, line in enumerate(text.splitlines(), 1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if len(words) != 2:
            raise SceneError(f"{path}, line {k}: {len(words)} columns, need two (x y)")
        try:
            xy = [float(w) for w in words]
        except ValueError:
            bad = next(w for w in words if not _is_float(w))
            raise SceneError(f"{path}, line {k}: {bad!r} is not a number") from None
        if not all(np.isfinite(xy)):
            raise SceneError(f"{path}, line {k}: {line.strip()!r} is not finite")
        rows.append(xy)
        lines.append(k)
    if len(rows) < 2:
        raise SceneError(f"{path}: {len(rows)} rows, need at least two (x y)")
    p = np.array(rows, float)
    order = np.argsort(p[:, 0], kind="stable")
    p, ln = p[order], np.asarray(lines)[order]
    rep = np.flatnonzero(np.diff(p[:, 0]) == 0.0)
    if len(rep):
        j = int(rep[0])
        raise SceneError(f"{path}: x = {p[j, 0]:g} appears twice (lines {ln[j]} and "
                         f"{ln[j + 1]}); a profile is a function y(x)")
    return p


def _is_float(w):
    try:
        float(w)
        return True
    except ValueError:
        return False


def polyline_profile(pts: ArrayLike) -> Callable[[np.ndarray], np.ndarray]:
    """The profile y(x) through points, the first and last segments continued as rays.

    The bed of ``fix icedem/wall polyline`` (``cut_glacier``'s point profiles
    are constant beyond the ends instead).

    Parameters
    ----------
    pts : array_like
        (K, 2) points (x, y), x strictly increasing, K >= 2.

    Returns
    -------
    callable
        y(x) for an array of x.
    """
    p = np.asarray(pts, float)
    sl = np.diff(p[:, 1]) / np.diff(p[:, 0])

    def y(u):
        u = np.asarray(u, float)
        j = np.clip(np.searchsorted(p[:, 0], u, side="right") - 1, 0, len(p) - 2)
        return p[j, 1] + (u - p[j, 0]) * sl[j]
    return y


def polyline_distance(x: ArrayLike, pts: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance of centres from a polyline (rays beyond the ends) and its direction.

    Parameters
    ----------
    x : array_like
        (N, 2) centres.
    pts : array_like
        (K, 2) points (x, y), x strictly increasing, K >= 2.

    Returns
    -------
    d : numpy.ndarray
        (N,) distance to the nearest point of the polyline, > 0 above it
        (y > y(x) of ``polyline_profile``), < 0 below.
    n : numpy.ndarray
        (N, 2) unit vector from that nearest point to the centre (for a
        centre below, from the centre to it: the direction up to the line).
    """
    x = np.asarray(x, float).reshape(-1, 2)
    p = np.asarray(pts, float)
    a, b = p[:-1], p[1:]
    t = b - a
    L2 = np.einsum("ij,ij->i", t, t)
    u = np.einsum("nkj,kj->nk", x[:, None, :] - a[None], t) / L2
    lo = np.zeros(len(a))
    hi = np.ones(len(a))
    lo[0], hi[-1] = -np.inf, np.inf          # the rays
    u = np.clip(u, lo, hi)
    q = a[None] + u[..., None] * t[None]      # (N, K-1, 2) nearest points per segment
    dv = x[:, None, :] - q
    dist = np.hypot(dv[..., 0], dv[..., 1])
    k = np.argmin(dist, axis=1)
    i = np.arange(len(x))
    dmin, vec = dist[i, k], dv[i, k]
    above = x[:, 1] >= polyline_profile(p)(x[:, 0])
    sign = np.where(above, 1.0, -1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        n = sign[:, None] * vec / dmin[:, None]
    # a centre on the line: the normal of its segment
    on = ~(dmin > 0.0)
    if np.any(on):
        tk = t[k[on]] / np.sqrt(L2[k[on]])[:, None]
        n[on] = np.c_[-tk[:, 1], tk[:, 0]]
    return sign * dmin, n


def relax_bed_row(x: ArrayLike, pts: ArrayLike, a: float, band: float = 3.0,
                  iters: int = 200, fixed: ArrayLike | None = None) -> np.ndarray:
    """Even out a lattice next to a bed that is not horizontal: the bed row at a/2, the rest relaxed.

    A horizontal triangular lattice cut by a sloping or kinked bed leaves a
    ragged bed row (rows end where they cross the bed): discs too close
    together and gaps that the C rule does not bond.  This keeps the discs
    of the lowest row (within 1.3 a of the bed and no disc within 1.2 a more
    than 0.4 a closer to it) at exactly ``a / 2`` from the bed (the bed row;
    of two discs closer than 0.7 a, one is removed first, not a bed-row one) and relaxes the discs within ``band`` a of the bed as a
    network of springs of rest length a along the Delaunay edges shorter
    than 1.5 a (Jacobi steps, the edges found again every 10 steps), half
    of the steps before and half after a disc is put into the middle of each
    gap of the bed row wider than 1.45 a; no disc comes closer than a / 2
    to the bed.  The discs farther than ``band``
    a stay where they are.

    Parameters
    ----------
    x : array_like
        (N, 2) centres, all above the bed.
    pts : array_like
        (K, 2) the bed polyline (rays beyond the ends), as ``polyline_distance``.
    a : float
        Lattice spacing.
    band : float, optional
        Thickness of the relaxed zone above the bed, in units of a.
    iters : int, optional
        Relaxation steps.
    fixed : array_like, optional
        (N,) bool: discs that keep their x (e.g. the column at a back wall).

    Returns
    -------
    numpy.ndarray
        (M, 2) the centres: those kept in their original order, then the
        bed-row discs put into gaps.
    """
    from scipy.spatial import cKDTree

    x = np.array(x, float)
    fixed = np.zeros(len(x), bool) if fixed is None else np.asarray(fixed, bool).copy()
    d, nv = polyline_distance(x, pts)
    # the bed row: the discs within 1.3 a of the bed with no disc within 1.2 a
    # that is more than 0.4 a closer to the bed (the lowest disc of each column;
    # where a lattice row has just ended at the bed the row above takes its place)
    cand = np.flatnonzero(d < 1.3 * a)
    tree = cKDTree(x)
    row = np.zeros(len(x), bool)
    for i, nb in zip(cand, tree.query_ball_point(x[cand], 1.2 * a)):
        row[i] = not np.any(d[nb] < d[i] - 0.4 * a)
    x[row] += (0.5 * a - d[row])[:, None] * nv[row]
    d[row] = 0.5 * a
    # crowding: of two discs closer than 0.7 a keep the bed-row one, else the lower
    drop = np.zeros(len(x), bool)
    order = np.lexsort((d, ~row))
    rank = np.empty(len(x), int)
    rank[order] = np.arange(len(x))
    for i, j in sorted(cKDTree(x).query_pairs(0.7 * a), key=lambda p: min(rank[p[0]], rank[p[1]])):
        if drop[i] or drop[j] or min(d[i], d[j]) > band * a:
            continue
        drop[j if rank[i] < rank[j] else i] = True
    keep = ~drop
    x, d, row, fixed = x[keep], d[keep], row[keep], fixed[keep]
    x0f = x[fixed, 0].copy()
    x = _relax(x, pts, a, row, d < band * a, fixed, x0f, d < (band + 2.0) * a, iters // 2)
    # holes in the bed row (the staggered rows end at the bed half a spacing
    # apart): a bed-row disc in the middle of each gap wider than 1.45 a, the
    # discs closer than 0.7 a to it removed; then relax again
    ir = np.flatnonzero(row)
    ir = ir[np.argsort(x[ir, 0])]
    gap = np.linalg.norm(np.diff(x[ir], axis=0), axis=1)
    new = 0.5 * (x[ir[:-1]] + x[ir[1:]])[gap > 1.45 * a]
    if len(new):
        near = cKDTree(new).query(x, k=1)[0] < 0.7 * a
        near &= ~row
        x, row, fixed = x[~near], row[~near], fixed[~near]
        x = np.r_[x, new]
        row = np.r_[row, np.ones(len(new), bool)]
        fixed = np.r_[fixed, np.zeros(len(new), bool)]
    d = polyline_distance(x, pts)[0]
    return _relax(x, pts, a, row, d < band * a, fixed, x0f, d < (band + 2.0) * a,
                  iters - iters // 2)


def _relax(x, pts, a, row, mobile, fixed, x0f, zone, iters):
    """Jacobi steps of the springs of ``relax_bed_row``; the bed row pinned at a/2."""
    from scipy.spatial import Delaunay

    x = x.copy()
    zone = np.flatnonzero(zone)
    for it in range(iters):
        if it % 10 == 0:
            tri = Delaunay(x[zone])
            e = np.concatenate([tri.simplices[:, [0, 1]], tri.simplices[:, [1, 2]],
                                tri.simplices[:, [2, 0]]])
            e = np.unique(np.sort(zone[e], axis=1), axis=0)
            L = np.linalg.norm(x[e[:, 1]] - x[e[:, 0]], axis=1)
            edges = e[L < 1.5 * a]
            deg = np.bincount(edges.ravel(), minlength=len(x)).astype(float)
        v = x[edges[:, 1]] - x[edges[:, 0]]
        L = np.linalg.norm(v, axis=1)
        f = ((L - a) / L)[:, None] * v
        disp = np.zeros_like(x)
        np.add.at(disp, edges[:, 0], f)
        np.add.at(disp, edges[:, 1], -f)
        disp /= np.maximum(deg, 1.0)[:, None]
        disp[~mobile] = 0.0
        disp[fixed, 0] = 0.0
        x += 0.5 * disp
        m = np.flatnonzero(mobile)
        dm, nm = polyline_distance(x[m], pts)
        pin = row[m] | (dm < 0.5 * a)
        x[m[pin]] += (0.5 * a - dm[pin])[:, None] * nm[pin]
        x[fixed, 0] = x0f
    return x


def check_profiles(surface: Profile, bed: Profile, back: float, front: float,
                   at: ArrayLike = ()) -> None:
    """Check that the surface lies above the bed from ``back`` to ``front``.

    Piecewise-linear profiles ((K, 2) points) are checked exactly, at the
    ends and at every point of either table in between; a function of x is
    also sampled at 1001 points (give its kinks as ``at``).

    Parameters
    ----------
    surface, bed : float, callable or array_like
        Profiles as in ``cut_glacier``.
    back, front : float
        The x range of the glacier.
    at : array_like, optional
        More x at which to check (those in the range), e.g. the kinks of a
        profile given as a function.

    Raises
    ------
    SceneError
        Naming the first x where the surface is not above the bed, with both
        heights.
    """
    xs = [np.array([back, front], float), np.linspace(back, front, 1001)]
    extra = np.asarray(at, float).ravel()
    xs.append(extra[(extra > back) & (extra < front)])
    for p in (surface, bed):
        if not callable(p) and not np.isscalar(p):
            px = np.asarray(p, float)[:, 0]
            xs.append(px[(px > back) & (px < front)])
    u = np.unique(np.concatenate(xs))
    s, b = _profile(surface)(u), _profile(bed)(u)
    bad = np.flatnonzero(~(s > b))
    if len(bad):
        j = int(bad[0])
        raise SceneError(f"the surface is not above the bed at x = {u[j]:g} (surface y = "
                         f"{s[j]:g}, bed y = {b[j]:g})")


# ---------------------------------------------------------------------------
# joining
# ---------------------------------------------------------------------------

def join_beams(x: ArrayLike, r: ArrayLike, C: float) -> np.ndarray:
    """Beams by the Delaunay + C rule (Eq. 7): Delaunay edges with d <= C (r1 + r2).

    Parameters
    ----------
    x : array_like
        (N, 2) centres of the final (cut) scene.
    r : array_like
        (N,) radii.
    C : float
        Beam rule factor (>= 1).

    Returns
    -------
    numpy.ndarray
        (M, 2) 0-based pairs, i < j, lexicographic order.
    """
    return delaunay_beams(x, r, C).pairs


def join_within(x: ArrayLike, dmax: float) -> np.ndarray:
    """Beams between all pairs of centres closer than ``dmax`` (d < dmax).

    Parameters
    ----------
    x : array_like
        (N, 2) centres.
    dmax : float
        Distance limit (strict).

    Returns
    -------
    numpy.ndarray
        (M, 2) 0-based pairs, i < j, lexicographic order.
    """
    from scipy.spatial import cKDTree

    x = np.asarray(x, float)
    p = cKDTree(x).query_pairs(dmax, output_type="ndarray")
    if len(p) == 0:
        return np.zeros((0, 2), np.int64)
    p = np.sort(p, axis=1)
    d = np.hypot(*(x[p[:, 1]] - x[p[:, 0]]).T)
    p = p[d < dmax]
    return p[np.lexsort((p[:, 1], p[:, 0]))].astype(np.int64)


# ---------------------------------------------------------------------------
# boundary groups
# ---------------------------------------------------------------------------

def edge_groups(x: ArrayLike, width: float | Mapping[str, float],
                sides: Iterable[str] = ("bed", "surface", "front", "back")
                ) -> dict[str, np.ndarray]:
    """Discs within ``width`` of the extreme centres on each side.

    Parameters
    ----------
    x : array_like
        (N, 2) centres.
    width : float or mapping of str to float
        Width of a boundary row (less than the distance to the next row),
        one for all sides or per side.
    sides : iterable of str, optional
        Any of ``"bed"`` (lowest y), ``"surface"`` (highest y), ``"front"``
        (highest x), ``"back"`` (lowest x).

    Returns
    -------
    dict of str to numpy.ndarray
        Side -> (N,) bool mask.
    """
    x = np.asarray(x, float)
    out = {}
    for s in sides:
        w = width[s] if isinstance(width, Mapping) else width
        if s == "bed":
            out[s] = x[:, 1] < x[:, 1].min() + w
        elif s == "surface":
            out[s] = x[:, 1] > x[:, 1].max() - w
        elif s == "front":
            out[s] = x[:, 0] > x[:, 0].max() - w
        elif s == "back":
            out[s] = x[:, 0] < x[:, 0].min() + w
        else:
            raise ValueError(f"edge_groups: unknown side {s!r}")
    return out


def profile_groups(x: ArrayLike, width: float, surface: Profile | None = None,
                   bed: Profile | None = None,
                   front: float | None = None) -> dict[str, np.ndarray]:
    """Discs within ``width`` of a surface profile, a bed profile and a front.

    Parameters
    ----------
    x : array_like
        (N, 2) centres.
    width : float
        Width of a boundary row.
    surface, bed : float, callable or array_like, optional
        Profiles as in ``cut_glacier``.
    front : float, optional
        x of the cliff.

    Returns
    -------
    dict of str to numpy.ndarray
        ``"surface"``, ``"bed"``, ``"front"`` (those given) -> (N,) bool mask.
    """
    x = np.asarray(x, float)
    out = {}
    if bed is not None:
        out["bed"] = x[:, 1] - _profile(bed)(x[:, 0]) < width
    if surface is not None:
        out["surface"] = _profile(surface)(x[:, 0]) - x[:, 1] < width
    if front is not None:
        out["front"] = x[:, 0] > front - width
    return out


# ---------------------------------------------------------------------------
# guarantees
# ---------------------------------------------------------------------------

def _ids_text(idx, most=20):
    idx = [int(i) + 1 for i in idx]
    s = ", ".join(map(str, idx[:most]))
    return s + (f", ... ({len(idx) - most} more)" if len(idx) > most else "")


def check_scene(x: ArrayLike, r: ArrayLike, beams: ArrayLike, *,
                allow_isolated: bool = False,
                boundary: Mapping[str, ArrayLike] | None = None,
                min_boundary_ratio: float = MIN_BOUNDARY_RATIO,
                max_overlap: float | None = MAX_OVERLAP,
                box: Sequence[float] | None = None,
                periodic: Sequence[bool] = (False, False)) -> dict:
    """Check the guarantees of a scene; raise ``SceneError`` on the first broken one.

    1. Every beam joins two different discs, no beam twice.
    2. No disc without a beam (unless ``allow_isolated``): the error names the
       count and the atom IDs.
    3. Each boundary group (e.g. bed, surface, front rows) is bonded like the
       interior: its mean coordination is at least ``min_boundary_ratio``
       times the mean coordination of the discs in no boundary group.
       Corner discs (in two groups or more) count for neither group.
    4. No bonded pair overlaps by more than ``max_overlap`` (r1 + r2)
       (``None``: not checked); distances use the minimum image along the
       ``periodic`` axes of ``box``.

    Parameters
    ----------
    x : array_like
        (N, 2) centres.
    r : array_like
        (N,) radii.
    beams : array_like
        (M, 2) 0-based pairs.
    allow_isolated : bool, optional
        Accept discs without a beam.
    boundary : mapping of str to array_like, optional
        Name -> (N,) bool mask or index array of a boundary group.
    min_boundary_ratio : float, optional
        Least mean coordination of a boundary group over the interior's.
    max_overlap : float or None, optional
        Largest relative overlap (r1 + r2 - d) / (r1 + r2) of a bonded pair.
    box : sequence of float, optional
        (xlo, xhi, ylo, yhi), needed with ``periodic``.
    periodic : sequence of bool, optional
        Periodic x, y.

    Returns
    -------
    dict
        ``n_atoms``, ``n_beams``, ``z`` (per disc), ``z_mean``, ``isolated``
        (indices), ``z_interior`` and ``z_boundary`` (name -> mean, count).

    Raises
    ------
    SceneError
        When a guarantee does not hold.
    """
    x = np.asarray(x, float)[:, :2]
    r = np.asarray(r, float)
    n = len(x)
    b = np.asarray(beams, np.int64).reshape(-1, 2)
    if len(r) != n:
        raise SceneError(f"{n} centres but {len(r)} radii")
    if len(b):
        if b.min() < 0 or b.max() >= n:
            raise SceneError(f"a beam refers to a disc index outside 0..{n - 1}")
        if np.any(b[:, 0] == b[:, 1]):
            k = int(np.nonzero(b[:, 0] == b[:, 1])[0][0])
            raise SceneError(f"beam {k + 1} joins disc {int(b[k, 0]) + 1} to itself")
        s = np.sort(b, axis=1)
        if len(np.unique(s, axis=0)) != len(s):
            raise SceneError("a pair of discs is joined by two beams")
    z = np.bincount(b.ravel(), minlength=n)[:n]
    iso = np.nonzero(z == 0)[0]
    if len(iso) and not allow_isolated:
        raise SceneError(f"{len(iso)} of {n} discs have no beam (atom IDs {_ids_text(iso)}); "
                         "pass allow_isolated=True if that is intended")
    stats = {"n_atoms": n, "n_beams": len(b), "z": z,
             "z_mean": float(z.mean()) if n else 0.0, "isolated": iso,
             "z_interior": float("nan"), "z_boundary": {}}
    if boundary:
        masks = {}
        for name, g in boundary.items():
            g = np.asarray(g)
            m = g.astype(bool) if g.dtype == bool else np.isin(np.arange(n), g)
            masks[name] = m
        count = np.sum(list(masks.values()), axis=0)
        inner = count == 0
        if inner.any():
            zi = float(z[inner].mean())
            stats["z_interior"] = zi
            for name, m in masks.items():
                m = m & (count == 1)        # corners (in two groups) are neither
                if not m.any():
                    continue
                zb = float(z[m].mean())
                stats["z_boundary"][name] = (zb, int(m.sum()))
                if zb < min_boundary_ratio * zi:
                    low = np.nonzero(m & (z <= 1))[0]
                    raise SceneError(
                        f"boundary {name!r} is under-bonded: mean coordination {zb:.2f} over "
                        f"{int(m.sum())} discs against {zi:.2f} in the interior (ratio "
                        f"{zb / zi:.2f} < {min_boundary_ratio})"
                        + (f"; {len(low)} of its discs have 0 or 1 beam (atom IDs "
                           f"{_ids_text(low)})" if len(low) else ""))
    if max_overlap is not None and len(b):
        d = x[b[:, 1]] - x[b[:, 0]]
        if any(periodic):
            if box is None:
                raise ValueError("check_scene: periodic needs the box")
            L = np.array([box[1] - box[0], box[3] - box[2]], float)
            for k in range(2):
                if periodic[k]:
                    d[:, k] -= L[k] * np.round(d[:, k] / L[k])
        dist = np.hypot(d[:, 0], d[:, 1])
        rs = r[b[:, 0]] + r[b[:, 1]]
        ov = (rs - dist) / rs
        bad = np.nonzero(ov > max_overlap)[0]
        if len(bad):
            k = bad[np.argmax(ov[bad])]
            raise SceneError(f"{len(bad)} bonded pairs overlap by more than {max_overlap:g} "
                             f"(r1 + r2); worst: atoms {int(b[k, 0]) + 1} and {int(b[k, 1]) + 1}, "
                             f"overlap {ov[k]:.3g} (r1 + r2)")
        stats["max_overlap"] = float(ov.max())
    return stats


# ---------------------------------------------------------------------------
# the data-file writer and the deck header
# ---------------------------------------------------------------------------

def _fmt(v, spec):
    return repr(float(v)) if spec == "r" else format(float(v), spec)


def write_data(path: str | os.PathLike, x: ArrayLike, radius: ArrayLike,
               beams: ArrayLike = (), box: Sequence[float] | None = None, *,
               types: ArrayLike | None = None, ntypes: int | None = None,
               density: float = 1.0, vel: ArrayLike | None = None,
               bond_types: ArrayLike | None = None, nbondtypes: int = 1,
               extra_bonds: int = 4, extra_special: int = 8,
               title: str = "ICEDEM scene", tilt: bool = False,
               fmt: str = "r", box_fmt: str = "r",
               allow_isolated: bool = False,
               boundary: Mapping[str, ArrayLike] | None = None,
               min_boundary_ratio: float = MIN_BOUNDARY_RATIO,
               max_overlap: float | None = MAX_OVERLAP,
               periodic: Sequence[bool] = (False, False)) -> dict:
    """Write a LAMMPS data file for atom_style bpm/sphere, after ``check_scene``.

    Atom IDs are index + 1, molecule 1, z = 0.  Sections: Atoms
    (``id mol type diameter density x y z``), Velocities (if ``vel``:
    ``id vx vy 0 0 0 wz``) and Bonds (if any beam).

    Parameters
    ----------
    path : str or os.PathLike
        Output file.
    x : array_like
        (N, 2) centres.
    radius : array_like
        (N,) radii.
    beams : array_like, optional
        (M, 2) 0-based pairs (written in the given order).
    box : sequence of float, optional
        (xlo, xhi, ylo, yhi); default: 10 radii of margin around the discs.
    types : array_like, optional
        (N,) atom types (default 1).
    ntypes : int, optional
        Number of atom types (default the largest type).
    density : float, optional
        The density column (set the disc mass in the deck with
        ``set group all density/disc RHO``).
    vel : array_like, optional
        (N, 3) vx, vy, omega_z.
    bond_types : array_like, optional
        (M,) bond types (default 1).
    nbondtypes : int, optional
        Number of bond types.
    extra_bonds, extra_special : int, optional
        ``extra bond per atom`` and ``extra special per atom``.
    title : str, optional
        First line.
    tilt : bool, optional
        Write a zero ``xy xz yz`` tilt line (a triclinic box a deck can shear).
    fmt, box_fmt : str, optional
        Float format of atom/velocity values and of the box: ``"r"`` (repr,
        exact round trip) or a format spec such as ``".10g"``.
    allow_isolated, boundary, min_boundary_ratio, max_overlap, periodic
        Passed to ``check_scene`` (with the box).

    Returns
    -------
    dict
        The statistics of ``check_scene``.

    Raises
    ------
    SceneError
        When the scene breaks a guarantee (nothing is written then).
    """
    x = np.asarray(x, float)
    radius = np.asarray(radius, float)
    n = len(x)
    b = np.asarray(beams, np.int64).reshape(-1, 2)
    if box is None:
        m = 10 * radius.max()
        box = (x[:, 0].min() - m, x[:, 0].max() + m, x[:, 1].min() - m, x[:, 1].max() + m)
    box = [float(v) for v in box]
    stats = check_scene(x, radius, b, allow_isolated=allow_isolated, boundary=boundary,
                        min_boundary_ratio=min_boundary_ratio, max_overlap=max_overlap,
                        box=box, periodic=periodic)
    types = np.ones(n, int) if types is None else np.asarray(types, int)
    if ntypes is None:
        ntypes = int(types.max()) if n else 1
    f = lambda v: _fmt(v, fmt)        # noqa: E731
    fb = lambda v: _fmt(v, box_fmt)   # noqa: E731
    lines = [title, "", f"{n} atoms", f"{len(b)} bonds", f"{ntypes} atom types",
             f"{nbondtypes} bond types", f"{extra_bonds} extra bond per atom",
             f"{extra_special} extra special per atom", "",
             f"{fb(box[0])} {fb(box[1])} xlo xhi", f"{fb(box[2])} {fb(box[3])} ylo yhi",
             "-0.5 0.5 zlo zhi"]
    if tilt:
        lines.append("0.0 0.0 0.0 xy xz yz")
    lines += ["", "Atoms # bpm/sphere", ""]
    dens = repr(float(density))
    lines += [f"{k + 1} 1 {int(types[k])} {f(2 * radius[k])} {dens} {f(x[k, 0])} {f(x[k, 1])} 0.0"
              for k in range(n)]
    if vel is not None:
        v = np.asarray(vel, float)
        lines += ["", "Velocities", ""]
        lines += [f"{k + 1} {f(v[k, 0])} {f(v[k, 1])} 0.0 0.0 0.0 {f(v[k, 2])}" for k in range(n)]
    if len(b):
        bt = np.ones(len(b), int) if bond_types is None else np.asarray(bond_types, int)
        lines += ["", "Bonds", ""]
        lines += [f"{m + 1} {int(bt[m])} {int(i) + 1} {int(j) + 1}" for m, (i, j) in enumerate(b)]
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return stats


def deck_header(boundary: str = "p p p", cutoff: float | str | None = None,
                units: str = "si") -> str:
    """The settings every ICEDEM deck needs before ``read_data``.

    ``dimension 2``, ``atom_style bpm/sphere``, ``newton on off`` (bpm bonds
    need newton_bond off), ``comm_modify vel yes`` (ghost velocities for the
    beam damping) and ``special_bonds lj 0 1 1 coul 1 1 1`` (no pair force
    between bonded discs, the full pair force between discs two or three
    beams apart).

    Parameters
    ----------
    boundary : str, optional
        The ``boundary`` command's argument.
    cutoff : float or str, optional
        Ghost cutoff (``comm_modify ... cutoff``): a number, or text such as
        ``"${cut}"``; default LAMMPS'.
    units : str, optional
        LAMMPS units.

    Returns
    -------
    str
        The commands, one a line, ending with a newline.
    """
    cut = f" cutoff {cutoff}" if cutoff else ""
    return (f"dimension 2\nunits {units}\natom_style bpm/sphere\nboundary {boundary}\n"
            f"newton on off\ncomm_modify vel yes{cut}\nspecial_bonds lj 0 1 1 coul 1 1 1\n")
