"""MDAnalysis analysis classes (``AnalysisBase`` subclasses) for ICEDEM
universes made by ``icedem.io.universe``."""

import numpy as np
from MDAnalysis.analysis.base import AnalysisBase

from .fragments import sizes_from_labels
from .lattice import packing_fraction

__all__ = ["FragmentAnalysis", "PackingAnalysis"]


def _frame_column(ts, column):
    if column not in ts.data:
        present = " ".join(k for k in ts.data if k not in ("step", "time"))
        raise ValueError(f"column '{column}' is not in the frame data; "
                         f"columns present: {present or '(none)'}")
    return ts.data[column]


class FragmentAnalysis(AnalysisBase):
    """Per-frame fragment sizes from a per-atom fragment-ID column
    (``c_frag`` of compute fragment/atom).

    ``FragmentAnalysis(u, column="c_frag").run()``; results: ``sizes`` (list
    of arrays, largest first), ``steps``, ``n_fragments``, ``largest``,
    ``calved`` (total minus largest): the calving time series.
    """

    def __init__(self, universe, column="c_frag", **kwargs):
        super().__init__(universe.trajectory, **kwargs)
        self._column = column

    def _prepare(self):
        self.results.sizes = []
        self.results.steps = []

    def _single_frame(self):
        lab = _frame_column(self._ts, self._column)
        self.results.sizes.append(sizes_from_labels(lab))
        self.results.steps.append(int(self._ts.data.get("step", self._ts.frame)))

    def _conclude(self):
        sz = self.results.sizes
        self.results.steps = np.array(self.results.steps)
        self.results.n_fragments = np.array([len(s) for s in sz])
        self.results.largest = np.array([s[0] for s in sz])
        self.results.calved = np.array([s.sum() - s[0] for s in sz])


class PackingAnalysis(AnalysisBase):
    """Per-frame packing fraction (sum of pi r^2 over the box area, or a
    fixed ``area``) from the radius column.  Results: ``steps``,
    ``packing_fraction``."""

    def __init__(self, universe, radius_column="radius", area=None, **kwargs):
        super().__init__(universe.trajectory, **kwargs)
        self._col = radius_column
        self._area = area

    def _prepare(self):
        self.results.steps = []
        self.results.packing_fraction = []

    def _single_frame(self):
        r = _frame_column(self._ts, self._col)
        area = self._area or float(self._ts.dimensions[0] * self._ts.dimensions[1])
        self.results.packing_fraction.append(packing_fraction(r, area))
        self.results.steps.append(int(self._ts.data.get("step", self._ts.frame)))

    def _conclude(self):
        self.results.steps = np.array(self.results.steps)
        self.results.packing_fraction = np.array(self.results.packing_fraction)
