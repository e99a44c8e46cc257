"""MDAnalysis analysis classes (``AnalysisBase`` subclasses) for ICEDEM
universes made by ``icedem.io.universe``.

Each class takes an ``AtomGroup`` (the discs to analyse, e.g.
``u.select_atoms("type 1")``) or a whole ``Universe`` (all its atoms).
Per-atom columns of the frame data (``ts.data``) are taken for the atoms of
the group, in the group's order.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from MDAnalysis.analysis.base import AnalysisBase
from MDAnalysis.core.groups import AtomGroup
from MDAnalysis.core.universe import Universe

from .fragments import sizes_from_labels
from .lattice import packing_fraction

__all__ = ["FragmentAnalysis", "PackingAnalysis", "ProfileAnalysis"]


def _atoms(atomgroup):
    """The AtomGroup of an AtomGroup or Universe argument."""
    if isinstance(atomgroup, Universe):
        return atomgroup.atoms
    if isinstance(atomgroup, AtomGroup):
        return atomgroup
    raise TypeError(f"expected an MDAnalysis AtomGroup or Universe, got "
                    f"{type(atomgroup).__name__}")


def _frame_column(ts, column, ix=None):
    if column not in ts.data:
        present = " ".join(k for k in ts.data if k not in ("step", "time"))
        raise ValueError(f"column '{column}' is not in the frame data; "
                         f"columns present: {present or '(none)'}")
    v = ts.data[column]
    return v if ix is None else np.asarray(v)[ix]


class FragmentAnalysis(AnalysisBase):
    """Per-frame fragment sizes from a per-atom fragment-ID column.

    The column is ``c_frag`` of compute icedem/fragments or fragment/atom;
    ``FragmentAnalysis(u, column="c_frag").run()`` gives the calving time
    series.

    Parameters
    ----------
    atomgroup : MDAnalysis.core.groups.AtomGroup or MDAnalysis.Universe
        The discs whose fragments are counted (a Universe: all its atoms),
        e.g. from ``icedem.io.universe``.
    column : str, optional
        Per-atom fragment-ID column of the frame data (default ``c_frag``).
    **kwargs
        Passed to ``AnalysisBase`` (``verbose``).

    Attributes
    ----------
    results.sizes : list of numpy.ndarray
        Fragment sizes per frame, largest first.
    results.steps : numpy.ndarray
        Step of each frame.
    results.n_fragments, results.largest, results.calved : numpy.ndarray
        Number of fragments, largest size and total minus largest per frame.
    """

    def __init__(self, atomgroup: AtomGroup | Universe, column: str = "c_frag",
                 **kwargs: Any) -> None:
        self._ag = _atoms(atomgroup)
        super().__init__(self._ag.universe.trajectory, **kwargs)
        self._ix = self._ag.ix
        self._column = column

    def _prepare(self):
        self.results.sizes = []
        self.results.steps = []

    def _single_frame(self):
        lab = _frame_column(self._ts, self._column, self._ix)
        self.results.sizes.append(sizes_from_labels(lab))
        self.results.steps.append(int(self._ts.data.get("step", self._ts.frame)))

    def _conclude(self):
        sz = self.results.sizes
        self.results.steps = np.array(self.results.steps)
        self.results.n_fragments = np.array([len(s) for s in sz])
        self.results.largest = np.array([s[0] for s in sz])
        self.results.calved = np.array([s.sum() - s[0] for s in sz])


class PackingAnalysis(AnalysisBase):
    """Per-frame packing fraction: the sum of pi r^2 over an area.

    Parameters
    ----------
    atomgroup : MDAnalysis.core.groups.AtomGroup or MDAnalysis.Universe
        The discs (a Universe: all its atoms).
    radius_column : str, optional
        Per-atom radius column of the frame data (default ``radius``).
    area : float, optional
        Area to divide by; default the x-y area of each frame's box.
    **kwargs
        Passed to ``AnalysisBase`` (``verbose``).

    Attributes
    ----------
    results.steps : numpy.ndarray
        Step of each frame.
    results.packing_fraction : numpy.ndarray
        Packing fraction of each frame.
    """

    def __init__(self, atomgroup: AtomGroup | Universe, radius_column: str = "radius",
                 area: float | None = None, **kwargs: Any) -> None:
        self._ag = _atoms(atomgroup)
        super().__init__(self._ag.universe.trajectory, **kwargs)
        self._ix = self._ag.ix
        self._col = radius_column
        self._area = area

    def _prepare(self):
        self.results.steps = []
        self.results.packing_fraction = []

    def _single_frame(self):
        r = _frame_column(self._ts, self._col, self._ix)
        area = self._area or float(self._ts.dimensions[0] * self._ts.dimensions[1])
        self.results.packing_fraction.append(packing_fraction(r, area))
        self.results.steps.append(int(self._ts.data.get("step", self._ts.frame)))

    def _conclude(self):
        self.results.steps = np.array(self.results.steps)
        self.results.packing_fraction = np.array(self.results.packing_fraction)


def _frame_quantity(ts, name, ix):
    """x or y of the positions, vx or vy of the velocities (when MDAnalysis
    holds them), else a per-atom column of the frame data; atoms ix."""
    if name in ("x", "y"):
        return ts.positions[ix, "xy".index(name)].astype(float)
    if name in ("vx", "vy") and name not in ts.data and ts.has_velocities:
        return ts.velocities[ix, "xy".index(name[1])].astype(float)
    return np.asarray(_frame_column(ts, name, ix), dtype=float)


class ProfileAnalysis(AnalysisBase):
    """Profile of a per-disc quantity across the discs: its mean in bins of a
    coordinate, averaged over the frames (a velocity profile u(z) of a slab,
    the speed along a glacier ...).

    ``ProfileAnalysis(u, value="vx", coordinate="y", bins=20).run(start=...)``.
    Discs outside the range are left out.

    Parameters
    ----------
    atomgroup : MDAnalysis.core.groups.AtomGroup or MDAnalysis.Universe
        The discs (a Universe: all its atoms).
    value : str, optional
        Quantity averaged: ``x``, ``y``, ``vx``, ``vy`` or any per-atom
        column of the dump (default ``vx``).
    coordinate : str, optional
        Quantity binned along, same choices (default ``y``).
    bins : int or sequence of float, optional
        Number of bins over ``range``, or the bin edges (default 20).
    range : tuple of float, optional
        (lo, hi) of the bins; default the coordinate's extent in the first
        analysed frame.
    select : array_like of bool, optional
        Mask over the atoms of ``atomgroup`` (in its order) to keep.
    **kwargs
        Passed to ``AnalysisBase`` (``verbose``).

    Attributes
    ----------
    results.edges, results.centers : numpy.ndarray
        Bin edges and centres.
    results.count : numpy.ndarray
        Disc-frames per bin.
    results.mean : numpy.ndarray
        Mean of all disc-frames of a bin pooled (NaN when empty).
    results.frame_mean : numpy.ndarray
        (frames, bins) per-frame means, NaN where a bin is empty.
    results.sem : numpy.ndarray
        Standard error of the mean from the scatter of the per-frame means
        (NaN with fewer than two frames).
    results.steps : numpy.ndarray
        Step of each frame.
    """

    def __init__(self, atomgroup: AtomGroup | Universe, value: str = "vx",
                 coordinate: str = "y", bins: int | Sequence[float] = 20,
                 range: tuple[float, float] | None = None,
                 select: Sequence[bool] | np.ndarray | None = None, **kwargs: Any) -> None:
        self._ag = _atoms(atomgroup)
        super().__init__(self._ag.universe.trajectory, **kwargs)
        self._ix = self._ag.ix
        self._value = value
        self._coord = coordinate
        self._bins = bins
        self._range = range
        self._select = None if select is None else np.asarray(select, dtype=bool)

    def _prepare(self):
        if np.ndim(self._bins) == 0:
            nb = int(self._bins)
            if nb < 1:
                raise ValueError(f"bins must be at least 1, got {nb}")
            lo_hi = self._range
            if lo_hi is None:
                c = _frame_quantity(self._trajectory[self.start], self._coord, self._ix)
                if self._select is not None:
                    c = c[self._select]
                lo_hi = (float(np.min(c)), float(np.max(c)))
            lo, hi = lo_hi
            if not hi > lo:
                hi = lo + 1.0
            self.results.edges = np.linspace(lo, hi, nb + 1)
        else:
            e = np.asarray(self._bins, dtype=float)
            if e.ndim != 1 or len(e) < 2 or np.any(np.diff(e) <= 0):
                raise ValueError("bin edges must be an increasing sequence of at least 2 values")
            self.results.edges = e
        nb = len(self.results.edges) - 1
        self._sum = np.zeros(nb)
        self._cnt = np.zeros(nb)
        self._frames = []
        self.results.steps = []

    def _single_frame(self):
        c = _frame_quantity(self._ts, self._coord, self._ix)
        v = _frame_quantity(self._ts, self._value, self._ix)
        if self._select is not None:
            c, v = c[self._select], v[self._select]
        e = self.results.edges
        k = np.searchsorted(e, c, side="right") - 1
        k[c == e[-1]] = len(e) - 2          # the upper edge belongs to the last bin
        ok = (k >= 0) & (k < len(e) - 1)
        s = np.bincount(k[ok], weights=v[ok], minlength=len(e) - 1)
        n = np.bincount(k[ok], minlength=len(e) - 1).astype(float)
        self._sum += s
        self._cnt += n
        with np.errstate(invalid="ignore", divide="ignore"):
            self._frames.append(np.where(n > 0, s / np.where(n > 0, n, 1.0), np.nan))
        self.results.steps.append(int(self._ts.data.get("step", self._ts.frame)))

    def _conclude(self):
        e = self.results.edges
        self.results.centers = 0.5 * (e[1:] + e[:-1])
        self.results.count = self._cnt
        with np.errstate(invalid="ignore", divide="ignore"):
            self.results.mean = np.where(self._cnt > 0, self._sum / np.where(self._cnt > 0,
                                                                             self._cnt, 1.0),
                                         np.nan)
        fm = np.array(self._frames).reshape(len(self._frames), len(e) - 1)
        self.results.frame_mean = fm
        nf = np.sum(np.isfinite(fm), axis=0)
        sem = np.full(len(e) - 1, np.nan)
        for b in np.nonzero(nf >= 2)[0]:
            col = fm[np.isfinite(fm[:, b]), b]
            sem[b] = np.std(col, ddof=1) / np.sqrt(len(col))
        self.results.sem = sem
        self.results.steps = np.array(self.results.steps)
