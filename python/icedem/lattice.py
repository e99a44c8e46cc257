"""Lattice statistics and the reference Delaunay + C beam rule.

Beams are given as an (M, 2) integer array of atom IDs (or 0-based indices
with ``ids=None``).  All functions are 2D.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .moduli import c_C

__all__ = ["coordination", "packing_fraction", "lattice_stats", "delaunay_beams",
           "delaunay_beams_periodic", "PeriodicBeams", "random_disc_packing",
           "DelaunayBeams", "index_pairs"]


def index_pairs(beams, ids=None):
    """Beams (M, 2) of atom IDs -> 0-based row indices into arrays ordered
    like ``ids``.  ids=None: the beams already hold 0-based indices."""
    b = np.asarray(beams, dtype=np.int64).reshape(-1, 2)
    if ids is None:
        return b
    ids = np.asarray(ids, dtype=np.int64)
    order = np.argsort(ids)
    pos = np.searchsorted(ids[order], b)
    pos = np.clip(pos, 0, len(ids) - 1)
    idx = order[pos]
    if len(b) and np.any(ids[idx] != b):
        bad = b[ids[idx] != b][0]
        raise ValueError(f"beam atom ID {int(bad)} is not among the atom IDs")
    return idx


def coordination(n_atoms: int, beams: ArrayLike, ids: ArrayLike | None = None
                 ) -> tuple[np.ndarray, float, np.ndarray]:
    """Per-atom number of beams z_i, its mean and histogram.

    Parameters
    ----------
    n_atoms : int
        Number of atoms.
    beams : array_like
        (M, 2) beams as atom IDs (with ``ids``) or 0-based indices.
    ids : array_like, optional
        Atom IDs in the order of the result.

    Returns
    -------
    z : numpy.ndarray
        (n_atoms,) beams per atom.
    mean : float
        Mean coordination.
    hist : numpy.ndarray
        hist[k] = number of atoms with k beams.
    """
    idx = index_pairs(beams, ids)
    z = np.bincount(idx.ravel(), minlength=n_atoms)[:n_atoms]
    mean = float(z.mean()) if n_atoms else 0.0
    return z, mean, np.bincount(z)


def packing_fraction(radius: ArrayLike, area: float) -> float:
    """Packing fraction: the sum of disc areas pi r^2 over the region area.

    Parameters
    ----------
    radius : array_like
        Disc radii.
    area : float
        Region area (> 0).

    Returns
    -------
    float
        The packing fraction.
    """
    if area <= 0:
        raise ValueError("packing_fraction: area must be > 0")
    r = np.asarray(radius, float)
    return float(np.pi * np.sum(r * r) / area)


def lattice_stats(radius: ArrayLike, beams: ArrayLike, area: float,
                  ids: ArrayLike | None = None) -> dict:
    """Summary statistics of a beam lattice.

    Parameters
    ----------
    radius : array_like
        Disc radii (N,).
    beams : array_like
        (M, 2) beams as atom IDs (with ``ids``) or 0-based indices.
    area : float
        Region area.
    ids : array_like, optional
        Atom IDs in the order of ``radius``.

    Returns
    -------
    dict
        ``n_atoms``, ``n_beams``, ``z_mean`` (2 M / N), ``z_hist`` (the
        coordination histogram), ``rho_b`` = M / area, ``c_C`` = rho_b <r>^2
        and ``packing_fraction``.
    """
    r = np.asarray(radius, float)
    b = np.asarray(beams).reshape(-1, 2)
    z, zmean, hist = coordination(len(r), b, ids)
    rho = len(b) / float(area)
    return {"n_atoms": len(r), "n_beams": len(b), "z_mean": zmean, "z_hist": hist,
            "rho_b": rho, "c_C": c_C(rho, r) if len(r) else float("nan"),
            "packing_fraction": packing_fraction(r, area)}


@dataclass
class DelaunayBeams:
    """Result of ``delaunay_beams``.

    pairs: (M, 2) accepted pairs (sorted rows, i < j, lexicographic order),
    as atom IDs if ids were given, else 0-based indices.
    edges: all Delaunay edges before the C filter (same convention).
    ambiguous: Delaunay edges whose quadrilateral is cocircular within the
    tolerance, together with their flipped diagonal (each row is one pair):
    another correct Delaunay triangulation may contain the other diagonal
    instead.  Compare beam sets only outside these pairs.
    """

    pairs: np.ndarray
    edges: np.ndarray
    ambiguous: np.ndarray


def delaunay_beams(x: ArrayLike, r: ArrayLike, C: float, ids: ArrayLike | None = None,
                   tol: float = 1e-9) -> DelaunayBeams:
    """Reference beam rule: Delaunay edges of the disc centres with d <= C (r_i + r_j).

    Eq. 7, using scipy.spatial.Delaunay (Qhull).  Degenerate cases: for
    cocircular points (e.g. the four corners of a square) the Delaunay
    triangulation is not unique; Qhull (options ``Qbb Qc Qz Q12 Qt``,
    scipy's 2D default) returns one of the valid triangulations, i.e. one of
    the two diagonals, depending on input order and rounding.  Such edges
    are reported in ``ambiguous`` (both diagonals), found with the in-circle
    determinant of each interior edge's two triangles: ``|incircle| <= tol *
    s^4`` with s the edge length scale.  Collinear input (no 2D triangle)
    gives the chain of nearest neighbours along the line: Qhull cannot
    triangulate it, so consecutive points of the sorted line are used.
    The comparison d <= C (r_i + r_j) is done in float64 without tolerance.

    Parameters
    ----------
    x : array_like
        (N, 2) disc centres (further columns are ignored).
    r : array_like
        (N,) disc radii.
    C : float
        Beam rule factor (>= 1).
    ids : array_like, optional
        Atom IDs; the result then holds IDs instead of 0-based indices.
    tol : float, optional
        Relative tolerance of the cocircularity test.

    Returns
    -------
    DelaunayBeams
        ``pairs`` (accepted), ``edges`` (all Delaunay edges), ``ambiguous``.

    Raises
    ------
    ValueError
        For C < 1 or duplicated disc centres.
    """
    from scipy.spatial import Delaunay, QhullError

    x = np.asarray(x, float)[:, :2]
    r = np.asarray(r, float)
    n = len(x)
    if C < 1.0:
        raise ValueError(f"delaunay_beams: C = {C} < 1 would not join touching discs")
    if n < 2:
        e = np.zeros((0, 2), np.int64)
        return DelaunayBeams(e, e, e)
    if len(np.unique(x, axis=0)) != n:
        raise ValueError("delaunay_beams: duplicated disc centres")
    amb = []
    try:
        tri = Delaunay(x)
        s = tri.simplices
        edges = np.vstack([s[:, [0, 1]], s[:, [1, 2]], s[:, [2, 0]]])
        # cocircular checks on interior edges
        for t in range(len(s)):
            for k in range(3):
                nb = tri.neighbors[t, k]
                if nb < t:  # -1 (hull) or already visited
                    continue
                a, b = s[t, (k + 1) % 3], s[t, (k + 2) % 3]
                c = s[t, k]
                d = [v for v in s[nb] if v != a and v != b][0]
                if _cocircular(x[a], x[b], x[c], x[d], tol):
                    amb += [(a, b), (c, d)]
    except QhullError:
        order = np.lexsort((x[:, 1], x[:, 0]))
        edges = np.column_stack([order[:-1], order[1:]])
    edges = _unique_pairs(edges)
    dist = np.hypot(*(x[edges[:, 1]] - x[edges[:, 0]]).T)
    keep = dist <= C * (r[edges[:, 0]] + r[edges[:, 1]])
    pairs = edges[keep]
    ambiguous = _unique_pairs(np.array(amb, np.int64).reshape(-1, 2))
    if ids is not None:
        ids = np.asarray(ids, np.int64)
        pairs, edges, ambiguous = (_unique_pairs(ids[p]) for p in (pairs, edges, ambiguous))
    return DelaunayBeams(pairs, edges, ambiguous)


def _cocircular(a, b, c, d, tol):
    m = np.array([[*(p - d), np.dot(p - d, p - d)] for p in (a, b, c)])
    scale = max(np.max(np.abs(m[:, :2])), 1e-300)
    return abs(np.linalg.det(m)) <= tol * scale ** 4


def _unique_pairs(e):
    e = np.sort(np.asarray(e, np.int64).reshape(-1, 2), axis=1)
    if len(e) == 0:
        return e
    return np.unique(e, axis=0)


# ---------------------------------------------------------------------------
# periodic lattices (elastic moduli, P-wave tests)
# ---------------------------------------------------------------------------

@dataclass
class PeriodicBeams:
    """Result of ``delaunay_beams_periodic``.

    pairs: (M, 2) accepted pairs (0-based indices or atom IDs, i < j);
    shift: (M, 2) integer image of the second disc, so that the beam vector
    is d = x[j] + shift * L - x[i] (it is also the minimum image);
    edges, edge_shift: all periodic Delaunay edges before the C filter
    (a periodic triangulation of N points has exactly 3 N edges).
    """

    pairs: np.ndarray
    shift: np.ndarray
    edges: np.ndarray
    edge_shift: np.ndarray


def delaunay_beams_periodic(x, r, C, box, ids=None):
    """Delaunay + C rule (Eq. 7) for discs in a periodic orthogonal box.

    box = (xlo, xhi, ylo, yhi).  The centres are wrapped into the box,
    replicated 3 x 3, triangulated with scipy.spatial.Delaunay; the edges with
    at least one end in the central cell are mapped back to (i, j, image).
    An edge whose image is not the minimum image (box too small: shorter
    than twice an edge) or a pair joined through two images is an error,
    because LAMMPS computes bonds with the minimum image convention.
    Cocircular ties are resolved by Qhull as in ``delaunay_beams`` (not
    reported here; random packings have none).
    """
    from scipy.spatial import Delaunay

    x = np.asarray(x, float)[:, :2]
    r = np.asarray(r, float)
    n = len(x)
    if C < 1.0:
        raise ValueError(f"delaunay_beams_periodic: C = {C} < 1 would not join touching discs")
    if n < 3:
        raise ValueError("delaunay_beams_periodic: needs at least 3 discs")
    lo = np.array([box[0], box[2]], float)
    L = np.array([box[1] - box[0], box[3] - box[2]], float)
    xw = lo + np.mod(x - lo, L)
    img = np.array([(a, b) for a in (-1, 0, 1) for b in (-1, 0, 1)], np.int64)
    rep = np.concatenate([xw + k * L for k in img])
    rid = np.tile(np.arange(n), len(img))
    rimg = np.repeat(img, n, axis=0)
    s = Delaunay(rep).simplices
    e = np.vstack([s[:, [0, 1]], s[:, [1, 2]], s[:, [2, 0]]])
    central = np.all(rimg[e] == 0, axis=2)
    keep = central.any(axis=1)
    e = e[keep]
    # orient: put the central end first
    swap = ~np.all(rimg[e[:, 0]] == 0, axis=1)
    e[swap] = e[swap][:, ::-1]
    i, j = rid[e[:, 0]], rid[e[:, 1]]
    sh = rimg[e[:, 1]]
    # canonical order i < j (i == j cannot happen with a box longer than an edge)
    flip = i > j
    i, j = np.where(flip, j, i), np.where(flip, i, j)
    sh = np.where(flip[:, None], -sh, sh)
    if np.any(i == j):
        raise ValueError("delaunay_beams_periodic: a disc is joined to its own image; "
                         "the box is too small")
    # shift relative to the wrapped positions -> relative to the input positions
    sh = sh + (np.floor((x[i] - lo) / L) - np.floor((x[j] - lo) / L)).astype(np.int64)
    key = np.column_stack([i, j, sh])
    key = np.unique(key, axis=0)
    pij = key[:, :2]
    if len(np.unique(pij, axis=0)) != len(pij):
        raise ValueError("delaunay_beams_periodic: a pair is joined through two periodic "
                         "images; the box is too small")
    edges, eshift = pij, key[:, 2:]
    d = x[edges[:, 1]] + eshift * L - x[edges[:, 0]]
    if np.any(np.abs(d) >= 0.5 * L):
        raise ValueError("delaunay_beams_periodic: an edge is longer than half the box; "
                         "LAMMPS' minimum image would join another image")
    dist = np.hypot(d[:, 0], d[:, 1])
    ok = dist <= C * (r[edges[:, 0]] + r[edges[:, 1]])
    pairs, shift = edges[ok], eshift[ok]
    if ids is not None:
        ids = np.asarray(ids, np.int64)
        if np.any(np.diff(ids) <= 0):
            raise ValueError("delaunay_beams_periodic: ids must be increasing")
        pairs, edges = ids[pairs], ids[edges]
    return PeriodicBeams(pairs, shift, edges, eshift)


def random_disc_packing(n, dmin=0.5, dmax=2.0, phi=0.84, aspect=1.0, seed=1, steps=3000,
                        distribution="uniform"):
    """A periodic, relaxed random packing of n discs (2D).

    Diameters uniform in [dmin, dmax] (``distribution="uniform"``, the
    paper's default) are placed at random in a periodic box of aspect ratio
    Lx/Ly = aspect sized for the packing fraction phi, then their overlaps
    are relaxed by gradient descent on the harmonic overlap energy
    sum (r_i + r_j - d_ij)^2 / 2 (FIRE-like inertia, fixed box).  Near or
    above jamming (phi ~ 0.84 for this size range) the result is a
    disordered, nearly touching packing with small residual overlaps.

    Returns (x, radius, box) with box = (0, Lx, 0, Ly).  Deterministic for a
    given seed.
    """
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(seed)
    if distribution != "uniform":
        raise ValueError("random_disc_packing: only distribution='uniform' is implemented")
    rad = 0.5 * rng.uniform(dmin, dmax, n)
    area = np.pi * np.sum(rad ** 2) / phi
    Ly = np.sqrt(area / aspect)
    L = np.array([aspect * Ly, Ly])
    x = rng.uniform(0, 1, (n, 2)) * L
    v = np.zeros_like(x)
    dt, alpha = 0.1, 0.1
    cut = 2.0 * rad.max()
    for _ in range(steps):
        x = np.mod(x, L)
        tree = cKDTree(x, boxsize=L)
        p = tree.query_pairs(cut, output_type="ndarray")
        d = x[p[:, 1]] - x[p[:, 0]]
        d -= np.round(d / L) * L
        dist = np.hypot(d[:, 0], d[:, 1])
        ov = rad[p[:, 0]] + rad[p[:, 1]] - dist
        m = ov > 0
        if not np.any(m):
            break
        fp = (ov[m] / dist[m])[:, None] * d[m]
        f = np.zeros_like(x)
        np.add.at(f, p[m, 1], fp)
        np.add.at(f, p[m, 0], -fp)
        # FIRE-style: mix velocity towards the force, reset on uphill motion
        pw = np.sum(f * v)
        if pw < 0:
            v[:] = 0.0
        else:
            fn, vn = np.linalg.norm(f), np.linalg.norm(v)
            if fn > 0:
                v = (1 - alpha) * v + alpha * vn * f / fn
        v += dt * f
        x = x + dt * v
    x = np.mod(x, L)
    return x, rad, (0.0, float(L[0]), 0.0, float(L[1]))
