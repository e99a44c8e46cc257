"""Lattice statistics and the reference Delaunay + C beam rule.

Beams are given as an (M, 2) integer array of atom IDs (or 0-based indices
with ``ids=None``).  All functions are 2D.
"""

from dataclasses import dataclass

import numpy as np

from .moduli import c_C

__all__ = ["coordination", "packing_fraction", "lattice_stats", "delaunay_beams",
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


def coordination(n_atoms, beams, ids=None):
    """Per-atom number of beams z_i, its mean and histogram.

    Returns (z, mean, hist) with hist[k] = number of atoms with k beams."""
    idx = index_pairs(beams, ids)
    z = np.bincount(idx.ravel(), minlength=n_atoms)[:n_atoms]
    mean = float(z.mean()) if n_atoms else 0.0
    return z, mean, np.bincount(z)


def packing_fraction(radius, area):
    """Sum of disc areas pi r^2 over the region area."""
    if area <= 0:
        raise ValueError("packing_fraction: area must be > 0")
    r = np.asarray(radius, float)
    return float(np.pi * np.sum(r * r) / area)


def lattice_stats(radius, beams, area, ids=None):
    """Dictionary with n_atoms, n_beams, mean coordination (2 M / N), the
    coordination histogram, rho_b = M / area, c_C = rho_b <r>^2 and the
    packing fraction."""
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


def delaunay_beams(x, r, C, ids=None, tol=1e-9):
    """Reference beam rule: Delaunay edges of the disc centres with
    d <= C (r_i + r_j) (Eq. 7), using scipy.spatial.Delaunay (Qhull).

    Degenerate cases.  For cocircular points (e.g. the four corners of a
    square) the Delaunay triangulation is not unique; Qhull (options
    ``Qbb Qc Qz Q12 Qt``, scipy's 2D default) returns one of the valid
    triangulations, i.e. one of the two diagonals, depending on input order
    and rounding.  Such edges are reported in ``ambiguous`` (both
    diagonals), found with the in-circle determinant of each interior edge's
    two triangles: ``|incircle| <= tol * s^4`` with s the edge length scale.
    Collinear input (no 2D triangle) gives the chain of nearest neighbours
    along the line: Qhull cannot triangulate it, so consecutive points of
    the sorted line are used.  Duplicated points are an error.
    The comparison d <= C (r_i + r_j) is done in float64 without tolerance.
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
