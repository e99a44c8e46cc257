"""Fragment (iceberg) sizes, their distribution, power-law fits and calving
time series.

Sizes are numbers of discs per fragment by default, or any additive weight
(disc area, mass) with ``weights``.

Power-law fits follow Clauset, Shalizi & Newman, SIAM Rev. 51 (2009) 661:
maximum likelihood above s_min for

* continuous sizes, p(s) = (tau - 1)/s_min (s/s_min)^-tau (closed form
  tau = 1 + n / sum ln(s/s_min)),
* discrete sizes, p(s) = s^-tau / zeta(tau, s_min) (Hurwitz zeta; maximised
  numerically),

s_min either given or chosen to minimise the Kolmogorov-Smirnov distance,
and a bootstrap standard error (resampling the sizes >= s_min with
replacement and refitting).  Åström et al., PRL 92 (2004) 245506:

* ``fit_power_law_cutoff``: p(s) ∝ s^-tau exp(-s/s_c) on s >= s_min
  (normalised by the sum over the integers s >= s_min), s_min given or
  chosen by KS among candidates, bootstrap errors;
* ``fit_two_component``: n(s) = A s^-tau e^{-s/s0} + B e^{-s/s1} (power
  law with cut-off for the small fragments, exponential for the large ones)
  as a two-part mixture, bootstrap errors.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike
from scipy import optimize, sparse, special
from scipy.sparse import csgraph

from .lattice import index_pairs

if TYPE_CHECKING:
    from .io import DumpFrame

__all__ = ["fragment_labels", "fragment_sizes", "sizes_from_labels",
           "log_binned_distribution", "fit_power_law", "PowerLawFit",
           "fit_power_law_cutoff", "CutoffFit", "fit_two_component",
           "TwoComponentFit", "power_law_range", "scaling_exponent", "fit_power_law_window",
           "event_series",
           "calving_series", "calving_events", "FragmentAnalysis"]


def fragment_labels(n_atoms: int, beams: ArrayLike, ids: ArrayLike | None = None
                    ) -> tuple[int, np.ndarray]:
    """Connected components of the beam graph.

    Parameters
    ----------
    n_atoms : int
        Number of atoms.
    beams : array_like
        (M, 2) beams as atom IDs (with ``ids``) or 0-based indices.
    ids : array_like, optional
        Atom IDs, in the order of the atoms.

    Returns
    -------
    n_fragments : int
        Number of components (a disc without beams is one).
    labels : numpy.ndarray
        (n_atoms,) component label of each atom.
    """
    idx = index_pairs(beams, ids)
    if len(idx) and idx.max() >= n_atoms:
        raise ValueError(f"beam index {int(idx.max())} >= number of atoms {n_atoms}")
    g = sparse.coo_matrix((np.ones(len(idx)), (idx[:, 0], idx[:, 1])),
                          shape=(n_atoms, n_atoms)).tocsr()
    return csgraph.connected_components(g, directed=False)


def sizes_from_labels(labels: ArrayLike, weights: ArrayLike | None = None,
                      zero_is_single: bool = True) -> np.ndarray:
    """Fragment sizes (largest first) from per-atom fragment labels.

    For example the ``c_frag`` column of compute fragment/atom, which gives
    label 0 to every atom without bonds.

    Parameters
    ----------
    labels : array_like
        Per-atom fragment labels.
    weights : array_like, optional
        Per-atom weights (area, mass) summed per fragment; default counts.
    zero_is_single : bool, optional
        Each atom labelled 0 is its own fragment of size 1 (default) instead
        of all of them forming one fragment.

    Returns
    -------
    numpy.ndarray
        Sizes, largest first (int64 counts, or float sums of weights).
    """
    labels = np.asarray(labels).astype(np.int64).ravel()
    if zero_is_single and np.any(labels == 0):
        labels = labels.copy()
        z = np.nonzero(labels == 0)[0]
        labels[z] = -1 - np.arange(len(z))      # distinct, never a real fragment ID (> 0)
    _, inv = np.unique(labels, return_inverse=True)
    w = np.ones(len(labels)) if weights is None else np.asarray(weights, float)
    sizes = np.bincount(inv.ravel(), weights=w)
    if weights is None:
        sizes = sizes.astype(np.int64)
    return np.sort(sizes)[::-1]


def fragment_sizes(n_atoms: int, beams: ArrayLike, ids: ArrayLike | None = None,
                   weights: ArrayLike | None = None) -> np.ndarray:
    """Fragment sizes (largest first) of the connected components of a beam list.

    A disc without beams is a fragment of size 1.

    Parameters
    ----------
    n_atoms : int
        Number of atoms.
    beams : array_like
        (M, 2) beams as atom IDs (with ``ids``) or 0-based indices.
    ids : array_like, optional
        Atom IDs, in the order of the atoms.
    weights : array_like, optional
        Per-atom weights summed per fragment; default counts.

    Returns
    -------
    numpy.ndarray
        Sizes, largest first.
    """
    _, labels = fragment_labels(n_atoms, beams, ids)
    return sizes_from_labels(labels, weights, zero_is_single=False)   # 0 is a component here


def log_binned_distribution(sizes: ArrayLike, bins_per_decade: int = 5,
                            s_min: float | None = None, discrete: bool = True
                            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Logarithmically binned size distribution n(s).

    Parameters
    ----------
    sizes : array_like
        Positive fragment sizes.
    bins_per_decade : int, optional
        Bins per factor 10 of size.
    s_min : float, optional
        Sizes below it are left out.
    discrete : bool, optional
        Integer sizes: bin edges on integers, width = integers in a bin.

    Returns
    -------
    centres : numpy.ndarray
        Geometric bin centres.
    density : numpy.ndarray
        counts / (N * width), a normalised probability density (per integer
        size for discrete sizes).
    counts : numpy.ndarray
        Sizes per bin.
    edges : numpy.ndarray
        Bin edges.
    """
    s = np.asarray(sizes, float)
    if s_min is not None:
        s = s[s >= s_min]
    if len(s) == 0 or np.any(s <= 0):
        raise ValueError("log_binned_distribution: need positive sizes")
    lo, hi = s.min(), s.max()
    nb = max(1, int(np.ceil(bins_per_decade * np.log10(hi / lo) + 1e-9)))
    if discrete:
        edges = np.unique(np.floor(np.logspace(np.log10(lo), np.log10(hi + 1), nb + 1)))
        edges[-1] = max(edges[-1], hi + 1)
        width = np.diff(edges)  # integers in [e_k, e_{k+1})
    else:
        edges = np.logspace(np.log10(lo), np.log10(hi), nb + 1)
        edges[-1] *= 1 + 1e-12
        width = np.diff(edges)
    counts, _ = np.histogram(s, bins=edges)
    centres = np.sqrt(edges[:-1] * (edges[1:] - (1 if discrete else 0)).clip(edges[:-1]))
    density = counts / (len(s) * width)
    return centres, density, counts, edges


@dataclass
class PowerLawFit:
    """Result of ``fit_power_law``: p(s) ∝ s^-tau on s >= s_min.

    Attributes
    ----------
    tau : float
        Maximum-likelihood exponent.
    tau_err : float
        Bootstrap standard error (nan if n_boot = 0).
    s_min : float
        Lower end of the fitted tail.
    n_tail : int
        Sizes >= s_min.
    n_total : int
        All sizes.
    discrete : bool
        Whether the discrete (Hurwitz zeta) likelihood was used.
    ks : float
        Kolmogorov-Smirnov distance of the fit on the tail.
    loglik : float
        Log-likelihood of the tail.
    """
    tau: float
    tau_err: float  # bootstrap standard error (nan if n_boot = 0)
    s_min: float
    n_tail: int
    n_total: int
    discrete: bool
    ks: float  # Kolmogorov-Smirnov distance of the fit on the tail
    loglik: float


def _mle_tau(s, s_min, discrete, sum_log=None):
    n = len(s)
    if sum_log is None:
        sum_log = np.sum(np.log(s))
    if not discrete:
        return 1.0 + n / (sum_log - n * np.log(s_min))
    def nll(t):
        return n * np.log(special.zeta(t, s_min)) + t * sum_log
    # bounded 1D search: the likelihood is concave in tau
    res = optimize.minimize_scalar(nll, bounds=(1.0 + 1e-6, 8.0), method="bounded",
                                   options={"xatol": 1e-8})
    return float(res.x)


def _loglik(s, tau, s_min, discrete):
    if discrete:
        return float(-len(s) * np.log(special.zeta(tau, s_min)) - tau * np.sum(np.log(s)))
    return float(len(s) * np.log((tau - 1) / s_min) - tau * np.sum(np.log(s / s_min)))


def _ks(s, tau, s_min, discrete):
    s = np.sort(s)
    n = len(s)
    if discrete:
        u = np.unique(s)
        emp = np.searchsorted(s, u, side="right") / n
        model = 1.0 - special.zeta(tau, u + 1) / special.zeta(tau, s_min)
    else:
        u = s
        emp = np.arange(1, n + 1) / n
        model = 1.0 - (u / s_min) ** (1.0 - tau)
    return float(np.max(np.abs(emp - model)))


def fit_power_law(sizes: ArrayLike, s_min: float | None = None, discrete: bool | None = None,
                  n_boot: int = 200, seed: int = 0, max_candidates: int = 40,
                  min_tail: int = 20) -> PowerLawFit:
    """Maximum-likelihood power-law exponent tau of the sizes >= s_min.

    Clauset, Shalizi & Newman (2009): closed form for continuous sizes,
    the Hurwitz-zeta likelihood maximised numerically for discrete sizes.

    Parameters
    ----------
    sizes : array_like
        Positive sizes.
    s_min : float, optional
        Lower end of the tail; None: chosen among the distinct sizes (at
        most ``max_candidates``, log-spaced, keeping at least ``min_tail``
        points) by minimising the KS distance.
    discrete : bool, optional
        None: discrete if all sizes are integers.
    n_boot : int, optional
        Bootstrap resamples of the tail for ``tau_err`` (standard deviation).
    seed : int, optional
        Seed of the bootstrap.
    max_candidates : int, optional
        Most s_min candidates tried.
    min_tail : int, optional
        Fewest sizes kept above a candidate s_min.

    Returns
    -------
    PowerLawFit
        The fit.
    """
    s_all = np.asarray(sizes, float)
    if len(s_all) == 0 or np.any(s_all <= 0):
        raise ValueError("fit_power_law: need positive sizes")
    if discrete is None:
        discrete = bool(np.all(s_all == np.round(s_all)))
    if s_min is None:
        u = np.unique(s_all)
        cand = u[np.searchsorted(np.sort(s_all), u) <= len(s_all) - min_tail]
        if len(cand) == 0:
            cand = u[:1]
        if len(cand) > max_candidates:
            cand = np.unique(cand[np.unique(np.geomspace(1, len(cand), max_candidates)
                                            .astype(int) - 1)])
        best = None
        for c in cand:
            tail = s_all[s_all >= c]
            t = _mle_tau(tail, c, discrete)
            d = _ks(tail, t, c, discrete)
            if best is None or d < best[0]:
                best = (d, c)
        s_min = best[1]
    s_min = float(s_min)
    tail = s_all[s_all >= s_min]
    if len(tail) < 2:
        raise ValueError(f"fit_power_law: fewer than 2 sizes >= s_min = {s_min:g}")
    tau = _mle_tau(tail, s_min, discrete)
    err = float("nan")
    if n_boot:
        rng = np.random.default_rng(seed)
        logs = np.log(tail)
        taus = []
        for _ in range(n_boot):
            k = rng.integers(0, len(tail), len(tail))
            taus.append(_mle_tau(tail[k], s_min, discrete, sum_log=logs[k].sum()))
        err = float(np.std(taus, ddof=1))
    return PowerLawFit(float(tau), err, s_min, len(tail), len(s_all), discrete,
                       _ks(tail, tau, s_min, discrete), _loglik(tail, tau, s_min, discrete))


@dataclass
class CutoffFit:
    """Result of ``fit_power_law_cutoff``: p(s) ∝ s^-tau exp(-s/s_c) on s >= s_min.

    Attributes
    ----------
    tau : float
        Exponent.
    s_c : float
        Cut-off size.
    s_min : float
        Lower end of the fitted sizes.
    n_tail : int
        Sizes >= s_min.
    discrete : bool
        Discrete (sum over integers) or continuous normalisation.
    loglik : float
        Log-likelihood.
    tau_err : float
        Bootstrap standard deviation of tau (nan without bootstrap).
    ln_s_c_err : float
        Bootstrap standard deviation of ln s_c.
    ks : float
        KS distance of the fit on sizes >= s_min.
    n_total : int
        All sizes.
    ks_by_s_min : dict or None
        {candidate s_min: KS distance} when s_min was chosen.
    """
    tau: float
    s_c: float
    s_min: float
    n_tail: int
    discrete: bool
    loglik: float
    tau_err: float = float("nan")     # bootstrap standard deviation of tau
    ln_s_c_err: float = float("nan")  # bootstrap standard deviation of ln s_c
    ks: float = float("nan")          # KS distance of the fit on sizes >= s_min
    n_total: int = 0
    ks_by_s_min: dict | None = None   # {candidate s_min: KS distance} when s_min was chosen

    @property
    def s_c_factor(self):
        """Multiplicative bootstrap error of s_c (s_c x/÷ this factor)."""
        return float(np.exp(self.ln_s_c_err))


def _cutoff_tail_integral(tau, sc, a):
    """int_a^inf u^-tau exp(-u/sc) du = sc^(1-tau) int_{a/sc}^inf t^-tau e^-t dt,
    the inner integral in v = ln t (smooth for any tau)."""
    from scipy import integrate
    lo = np.log(a / sc)
    hi = max(np.log(60.0), lo + 1.0)
    f = lambda v: np.exp((1.0 - tau) * v - np.exp(v))  # noqa: E731
    return sc ** (1.0 - tau) * integrate.quad(f, lo, hi, limit=200)[0]


def _cutoff_norm(tau, sc, s_min, discrete, k_exact=4096):
    """Normalisation of s^-tau exp(-s/s_c) over s >= s_min: for discrete sizes
    the exact sum up to s_min + k_exact, the rest (when 60 s_c reaches beyond)
    by the midpoint rule as an integral from kmax + 1/2 (relative error
    < tau (tau+1) / (24 k_exact^2))."""
    if not discrete:
        return _cutoff_tail_integral(tau, sc, s_min)
    k0 = int(round(s_min))
    kmax = int(min(k0 + k_exact, k0 + 60.0 * sc))
    k = np.arange(k0, kmax + 1, dtype=float)
    z = np.sum(np.exp(-tau * np.log(k) - k / sc))
    if k0 + 60.0 * sc > kmax:
        z += _cutoff_tail_integral(tau, sc, kmax + 0.5)
    return z


def _cutoff_mle(n, slog, ssum, s_min, discrete, x0):
    def nll(p):
        tau, lsc = p
        if not -5.0 < tau < 10.0 or not -10.0 < lsc < 25.0:
            return 1e300
        sc = np.exp(lsc)
        z = _cutoff_norm(tau, sc, s_min, discrete)
        if not np.isfinite(z) or z <= 0:
            return 1e300
        return n * np.log(z) + tau * slog + ssum / sc

    res = optimize.minimize(nll, x0, method="Nelder-Mead",
                            options={"xatol": 1e-5, "fatol": 1e-7, "maxiter": 2000})
    return float(res.x[0]), float(np.exp(res.x[1])), float(-res.fun)


def _cutoff_ks(s, tau, sc, s_min, discrete):
    """KS distance between the sizes s (all >= s_min) and the fitted
    p(s) ∝ s^-tau exp(-s/s_c)."""
    s = np.sort(s)
    n = len(s)
    z = _cutoff_norm(tau, sc, s_min, discrete)
    if discrete:
        k = np.arange(int(round(s_min)), int(s[-1]) + 1, dtype=float)
        cdf = np.cumsum(np.exp(-tau * np.log(k) - k / sc)) / z
        u = np.unique(s)
        emp = np.searchsorted(s, u, side="right") / n
        model = cdf[(u - k[0]).astype(int)]
        # also compare just below each observed size (the CDF is a step function)
        emp_lo = np.searchsorted(s, u, side="left") / n
        model_lo = np.concatenate([[0.0], cdf])[(u - k[0]).astype(int)]
        return float(max(np.max(np.abs(emp - model)), np.max(np.abs(emp_lo - model_lo))))
    from scipy import integrate
    v = np.linspace(np.log(s_min), np.log(s[-1]), 4000)
    dens = np.exp((1.0 - tau) * v - np.exp(v) / sc)   # u p(u) in d(ln u)
    cdf = integrate.cumulative_trapezoid(dens, v, initial=0.0) / z
    model = np.interp(np.log(s), v, cdf)
    emp_hi = np.arange(1, n + 1) / n
    emp_lo = np.arange(0, n) / n
    return float(max(np.max(np.abs(emp_hi - model)), np.max(np.abs(emp_lo - model))))


def fit_power_law_cutoff(sizes: ArrayLike, s_min: float | None = 1.0,
                         discrete: bool | None = None, tau0: float = 1.5, n_boot: int = 0,
                         seed: int = 0, s_min_candidates: Sequence[float] | None = None,
                         min_tail: int = 30) -> CutoffFit:
    """Maximum likelihood for the Åström et al. (2004) form p(s) ∝ s^-tau exp(-s/s_c).

    Normalised over s >= s_min (a sum over integers for discrete sizes, an
    integral for continuous ones).

    Parameters
    ----------
    sizes : array_like
        Positive sizes.
    s_min : float or None, optional
        Lower end; None: chosen among ``s_min_candidates`` (default: the
        integers 1..10 for discrete sizes, the distinct sizes below 10
        min(sizes) otherwise), keeping at least ``min_tail`` sizes, by
        minimising the KS distance of the fit.
    discrete : bool, optional
        None: discrete if all sizes are integers.
    tau0 : float, optional
        Starting value of tau.
    n_boot : int, optional
        > 0: bootstrap standard deviations ``tau_err`` and ``ln_s_c_err``
        (sizes >= s_min resampled with replacement, s_min held).
    seed : int, optional
        Seed of the bootstrap.
    s_min_candidates : sequence of float, optional
        Candidates of s_min when it is chosen.
    min_tail : int, optional
        Fewest sizes kept above a candidate.

    Returns
    -------
    CutoffFit
        The fit.
    """
    s_all = np.asarray(sizes, float)
    if len(s_all) == 0 or np.any(s_all <= 0):
        raise ValueError("fit_power_law_cutoff: need positive sizes")
    if discrete is None:
        discrete = bool(np.all(s_all == np.round(s_all)))
    ks_by = None
    if s_min is None:
        if s_min_candidates is None:
            if discrete:
                s_min_candidates = np.arange(1, 11)
            else:
                u = np.unique(s_all)
                s_min_candidates = u[u < 10 * u[0]][:40]
        ks_by = {}
        for c in s_min_candidates:
            tail = s_all[s_all >= c]
            if len(tail) < max(min_tail, 3):
                continue
            f = fit_power_law_cutoff(tail, s_min=float(c), discrete=discrete, tau0=tau0)
            ks_by[float(c)] = f.ks
        if not ks_by:
            raise ValueError(f"fit_power_law_cutoff: no s_min candidate leaves {min_tail} sizes")
        s_min = min(ks_by, key=ks_by.get)
    s_min = float(s_min)
    s = s_all[s_all >= s_min]
    if len(s) < 3:
        raise ValueError("fit_power_law_cutoff: fewer than 3 sizes >= s_min")
    n, logs = len(s), np.log(s)
    x0 = [tau0, np.log(max(s.mean(), s_min * 2))]
    tau, sc, ll = _cutoff_mle(n, logs.sum(), s.sum(), s_min, discrete, x0)
    tau_err = lsc_err = float("nan")
    if n_boot:
        rng = np.random.default_rng(seed)
        bt, bl = [], []
        for _ in range(n_boot):
            k = rng.integers(0, n, n)
            t, c, _ = _cutoff_mle(n, logs[k].sum(), s[k].sum(), s_min, discrete,
                                  [tau, np.log(sc)])
            bt.append(t)
            bl.append(np.log(c))
        tau_err, lsc_err = float(np.std(bt, ddof=1)), float(np.std(bl, ddof=1))
    return CutoffFit(tau, sc, s_min, n, discrete, ll, tau_err, lsc_err,
                     _cutoff_ks(s, tau, sc, s_min, discrete), len(s_all), ks_by)


@dataclass
class TwoComponentFit:
    """p(s) = w s^-tau e^{-s/s0} / Z1 + (1 - w) e^{-s/s1} / Z2 on s >= s_min."""
    tau: float
    s0: float
    s1: float
    w: float           # fraction of the fragments (>= s_min) in the power-law part
    s_min: float
    n_tail: int
    discrete: bool
    loglik: float
    tau_err: float = float("nan")
    ln_s0_err: float = float("nan")
    ln_s1_err: float = float("nan")
    w_err: float = float("nan")
    ks: float = float("nan")
    n_total: int = 0

    def pmf(self, s):
        """Model probability (per integer size, or density) at sizes s >= s_min."""
        s = np.asarray(s, float)
        z1 = _cutoff_norm(self.tau, self.s0, self.s_min, self.discrete)
        return self.w * s ** -self.tau * np.exp(-s / self.s0) / z1 + \
            (1 - self.w) * _exp_pmf(s, self.s1, self.s_min, self.discrete)


def _exp_pmf(s, s1, s_min, discrete):
    if discrete:   # geometric on s_min, s_min + 1, ...
        return -np.expm1(-1.0 / s1) * np.exp(-(s - s_min) / s1)
    return np.exp(-(s - s_min) / s1) / s1


def _two_mle(u, cnt, s_min, discrete, x0):
    lu = np.log(u)

    def nll(p):
        tau, l0, l1, a = p
        if not -5 < tau < 10 or not -5 < l0 < 25 or not -5 < l1 < 25 or abs(a) > 30:
            return 1e300
        s0, s1, w = np.exp(l0), np.exp(l1), 1.0 / (1.0 + np.exp(-a))
        z1 = _cutoff_norm(tau, s0, s_min, discrete)
        if not np.isfinite(z1) or z1 <= 0:
            return 1e300
        pm = w * np.exp(-tau * lu - u / s0) / z1 + (1 - w) * _exp_pmf(u, s1, s_min, discrete)
        if np.any(pm <= 0):
            return 1e300
        return -np.sum(cnt * np.log(pm))

    best = None
    for start in x0:
        r = optimize.minimize(nll, start, method="Nelder-Mead",
                              options={"xatol": 1e-5, "fatol": 1e-7, "maxiter": 4000,
                                       "maxfev": 8000})
        if best is None or r.fun < best.fun:
            best = r
    tau, l0, l1, a = best.x
    return float(tau), float(np.exp(l0)), float(np.exp(l1)), float(1 / (1 + np.exp(-a))), \
        float(-best.fun)


def fit_two_component(sizes: ArrayLike, s_min: float = 1.0, discrete: bool | None = None,
                      n_boot: int = 0, seed: int = 0, tau0: float = 1.5) -> TwoComponentFit:
    """Maximum likelihood for Åström et al.'s (2004) two-component size distribution.

    n(s) = A s^-tau exp(-s/s0) + B exp(-s/s1), s >= s_min: a power law with
    a cut-off (crack branching and merging, small fragments) plus an
    exponential (Poisson process, large fragments), written as the mixture
    p(s) = w s^-tau e^{-s/s0}/Z1 + (1 - w) e^{-s/s1}/Z2, each part normalised
    over s >= s_min (s0 and s1 are not ordered by the fit; s0 may run to
    very large values when the power law needs no cut-off of its own).

    Parameters
    ----------
    sizes : array_like
        Positive sizes.
    s_min : float, optional
        Lower end of the fitted sizes.
    discrete : bool, optional
        None: discrete if all sizes are integers.
    n_boot : int, optional
        > 0: bootstrap standard deviations (sizes >= s_min resampled,
        s_min held).
    seed : int, optional
        Seed of the bootstrap.
    tau0 : float, optional
        Starting value of tau.

    Returns
    -------
    TwoComponentFit
        The fit.
    """
    s_all = np.asarray(sizes, float)
    if len(s_all) == 0 or np.any(s_all <= 0):
        raise ValueError("fit_two_component: need positive sizes")
    if discrete is None:
        discrete = bool(np.all(s_all == np.round(s_all)))
    s_min = float(s_min)
    s = s_all[s_all >= s_min]
    if len(s) < 8:
        raise ValueError("fit_two_component: fewer than 8 sizes >= s_min")
    u, cnt = np.unique(s, return_counts=True)
    single = fit_power_law_cutoff(s, s_min=s_min, discrete=discrete, tau0=tau0)
    big = np.log(max(np.median(s[s > np.quantile(s, 0.7)]), 2 * s_min))
    starts = [[tau0, np.log(max(single.s_c, 2.0)) - 1.0, big, 1.0],
              [single.tau, np.log(max(single.s_c, 2.0)), big, 0.0],
              [tau0, 12.0, big, 1.0],
              # w -> 1: the single form, so the result is never worse than it
              [single.tau, np.log(single.s_c), big, 12.0]]
    fit = _two_mle(u, cnt, s_min, discrete, starts)
    errs = [float("nan")] * 4
    if n_boot:
        rng = np.random.default_rng(seed)
        bs = []
        x0 = [[fit[0], np.log(fit[1]), np.log(fit[2]), np.log(fit[3] / (1 - fit[3]) + 1e-300)]]
        for _ in range(n_boot):
            ub, cb = np.unique(s[rng.integers(0, len(s), len(s))], return_counts=True)
            t, s0, s1, w, _ = _two_mle(ub, cb, s_min, discrete, x0)
            bs.append([t, np.log(s0), np.log(s1), w])
        errs = list(np.std(np.array(bs), axis=0, ddof=1))
    tau, s0, s1, w, ll = fit
    out = TwoComponentFit(tau, s0, s1, w, s_min, len(s), discrete, ll, *errs,
                          n_total=len(s_all))
    out.ks = _model_ks(s, out.pmf, s_min, discrete)
    return out


def _model_ks(s, pmf, s_min, discrete):
    s = np.sort(s)
    n = len(s)
    if discrete:
        k = np.arange(int(round(s_min)), int(s[-1]) + 1, dtype=float)
        cdf = np.cumsum(pmf(k))
        u = np.unique(s)
        i = (u - k[0]).astype(int)
        d1 = np.abs(np.searchsorted(s, u, side="right") / n - cdf[i])
        d0 = np.abs(np.searchsorted(s, u, side="left") / n - np.concatenate([[0.0], cdf])[i])
        return float(max(d1.max(), d0.max()))
    from scipy import integrate
    v = np.linspace(np.log(s_min), np.log(s[-1]), 4000)
    cdf = integrate.cumulative_trapezoid(pmf(np.exp(v)) * np.exp(v), v, initial=0.0)
    model = np.interp(np.log(s), v, cdf)
    return float(max(np.max(np.abs(np.arange(1, n + 1) / n - model)),
                     np.max(np.abs(np.arange(0, n) / n - model))))


def power_law_range(fit: TwoComponentFit, s_max: float | None = None) -> tuple[float, float]:
    """The sizes where the power-law part of a two-component fit holds.

    From ``fit.s_min`` to the smallest of: the power law's own cut-off s0,
    the first size where the exponential part's probability reaches the
    power-law part's (w s^-tau e^{-s/s0}/Z1 <= (1 - w) e^{-s/s1}/Z2), and
    ``s_max`` (e.g. the largest fragment observed).

    Parameters
    ----------
    fit : TwoComponentFit
        The fit (``fit_two_component``).
    s_max : float, optional
        Upper bound, e.g. the largest observed size.

    Returns
    -------
    s_hi : float
        Upper end of the power-law range (s_min when the exponential part
        dominates already at s_min).
    decades : float
        log10(s_hi / s_min), >= 0.
    """
    lo = float(fit.s_min)
    hi = float(fit.s0) if s_max is None else min(float(fit.s0), float(s_max))
    if hi <= lo:
        return lo, 0.0
    s = np.unique(np.round(np.geomspace(lo, hi, 2000))) if fit.discrete else \
        np.geomspace(lo, hi, 2000)
    z1 = _cutoff_norm(fit.tau, fit.s0, fit.s_min, fit.discrete)
    pl = fit.w * s ** -fit.tau * np.exp(-s / fit.s0) / z1
    ex = (1.0 - fit.w) * _exp_pmf(s, fit.s1, fit.s_min, fit.discrete)
    over = np.nonzero(ex >= pl)[0]
    if len(over):
        hi = float(s[over[0]])
    return hi, float(np.log10(hi / lo))


def fit_power_law_window(sizes: ArrayLike, lo: int, hi: int, n_boot: int = 0,
                         seed: int = 0) -> tuple[float, float, int]:
    """Exponent of a discrete power law p(s) ∝ s^-tau on the integers lo..hi only.

    Maximum likelihood with the sizes outside [lo, hi] left out and the
    normalisation summed over lo..hi (no cut-off form assumed): the local
    exponent of the distribution in that window, a diagnostic beside the
    fitted forms.

    Parameters
    ----------
    sizes : array_like
        Positive integer sizes.
    lo, hi : int
        Window, 1 <= lo < hi.
    n_boot : int, optional
        Bootstrap resamples of the sizes in the window for the error.
    seed : int, optional
        Seed of the bootstrap.

    Returns
    -------
    tau : float
        The exponent (bounded to [-5, 10]).
    tau_err : float
        Bootstrap standard deviation (nan without bootstrap).
    n : int
        Sizes in the window.
    """
    s = np.asarray(sizes, float)
    lo, hi = int(lo), int(hi)
    if not 1 <= lo < hi:
        raise ValueError("fit_power_law_window: need 1 <= lo < hi")
    s = s[(s >= lo) & (s <= hi)]
    if len(s) < 3:
        raise ValueError(f"fit_power_law_window: fewer than 3 sizes in [{lo}, {hi}]")
    lk = np.log(np.arange(lo, hi + 1, dtype=float))

    def tau_of(sum_log, n):
        def nll(t):
            return n * special.logsumexp(-t * lk) + t * sum_log
        return float(optimize.minimize_scalar(nll, bounds=(-5.0, 10.0), method="bounded",
                                              options={"xatol": 1e-8}).x)

    logs = np.log(s)
    tau = tau_of(logs.sum(), len(s))
    err = float("nan")
    if n_boot:
        rng = np.random.default_rng(seed)
        bt = [tau_of(logs[rng.integers(0, len(s), len(s))].sum(), len(s)) for _ in range(n_boot)]
        err = float(np.std(bt, ddof=1))
    return tau, err, len(s)


def scaling_exponent(x: ArrayLike, y: ArrayLike, ln_y_err: ArrayLike | None = None
                     ) -> tuple[float, float, float]:
    """Exponent beta of y ∝ x^beta by weighted least squares in log-log.

    Parameters
    ----------
    x, y : array_like
        Positive values (e.g. strain rates and cut-off sizes), at least 2.
    ln_y_err : array_like, optional
        Standard errors of ln y (e.g. a bootstrap's ``ln_s1_err``); default
        equal weights.

    Returns
    -------
    beta : float
        Slope of ln y against ln x.
    beta_err : float
        Its standard error from ``ln_y_err`` (nan without errors or with 2
        points and no errors).
    prefactor : float
        y at x = 1.
    """
    lx, ly = np.log(np.asarray(x, float)), np.log(np.asarray(y, float))
    if len(lx) < 2 or np.ptp(lx) == 0:
        raise ValueError("scaling_exponent: need at least 2 distinct x")
    if ln_y_err is None:
        w = np.ones_like(lx)
    else:
        e = np.asarray(ln_y_err, float)
        w = 1.0 / np.where(e > 0, e, np.inf) ** 2
        if not np.all(np.isfinite(e)) or np.count_nonzero(w) < 2:
            w = np.ones_like(lx)
            ln_y_err = None
    xm = np.sum(w * lx) / np.sum(w)
    sxx = np.sum(w * (lx - xm) ** 2)
    beta = float(np.sum(w * (lx - xm) * ly) / sxx)
    a = float(np.sum(w * ly) / np.sum(w) - beta * xm)
    err = float(np.sqrt(1.0 / sxx)) if ln_y_err is not None else float("nan")
    return beta, err, float(np.exp(a))


def event_series(events: np.ndarray | ArrayLike, bin_steps: int, field: str = "step",
                 start: int | None = None, stop: int | None = None
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Counts of events per step bin, e.g. the break events of ``io.read_break_events``.

    Parameters
    ----------
    events : numpy.ndarray or array_like
        Structured array (its ``field`` is used) or the event steps.
    bin_steps : int
        Width of a bin in steps.
    field : str, optional
        Field of a structured array holding the step.
    start, stop : int, optional
        Range of the bins; default the events' range.

    Returns
    -------
    edges, counts, cumulative : numpy.ndarray
        Bin edges, events per bin and their running sum.
    """
    st = np.asarray(events[field] if getattr(events, "dtype", None) is not None and
                    events.dtype.names else events)
    lo = st.min() if start is None else start
    hi = st.max() + 1 if stop is None else stop
    if len(st) == 0:
        lo, hi = start or 0, stop or 1
    edges = np.arange(lo, hi + bin_steps, bin_steps)
    counts, _ = np.histogram(st, bins=edges)
    return edges, counts, np.cumsum(counts)


def calving_series(frames: Iterable[DumpFrame], column: str = "c_frag",
                   weights: str | None = None, min_size: float = 1) -> np.ndarray:
    """Calving time series from dump frames with a fragment-ID column.

    Parameters
    ----------
    frames : iterable of icedem.io.DumpFrame
        The frames (from ``io.read_dump`` / ``io.iter_dump``).
    column : str, optional
        Per-atom fragment-ID column.
    weights : str, optional
        Per-atom column (mass, area) to measure sizes by; default counts.
    min_size : float, optional
        Smallest fragment counted in ``n_calved``.

    Returns
    -------
    numpy.ndarray
        Structured array, one row per frame: ``step``, ``n_fragments``,
        ``largest``, ``calved`` (total - largest), ``n_calved`` (fragments
        >= min_size other than the largest).
    """
    out = []
    for fr in frames:
        lab = fr.column(column)
        w = None if weights is None else fr.column(weights)
        sz = sizes_from_labels(lab, w)
        out.append((fr.step, len(sz), sz[0], sz.sum() - sz[0], int(np.sum(sz[1:] >= min_size))))
    return np.array(out, dtype=[("step", np.int64), ("n_fragments", np.int64),
                                ("largest", float), ("calved", float),
                                ("n_calved", np.int64)])


def calving_events(frames: Iterable[DumpFrame], column: str = "c_frag",
                   weights: str | None = None, first_only: bool = True) -> np.ndarray:
    """Pieces detached from the main body, each counted once, at the frame it leaves.

    The body of a frame is its largest fragment.  A calving event at frame k
    is a fragment of frame k holding discs that were in the body at frame
    k - 1 and are not now; its size is the number of those discs (or the sum
    of their ``weights`` column, e.g. an area).

    Discs are followed by atom ID, so the atoms may change between frames
    (discs inserted by an inflow, bergs deleted far from the front): a disc
    deleted simply drops out; a disc first seen outside the body never
    counts, like one outside the body in the first frame.

    Parameters
    ----------
    frames : iterable of icedem.io.DumpFrame
        Dump frames with a fragment-ID column (label 0 = a disc without
        beams, a piece of its own) and ``id`` (without it, the same atoms in
        the same order in every frame).
    column : str, optional
        The fragment-ID column.
    weights : str, optional
        Per-atom column summed as the event's ``weight``.
    first_only : bool, optional
        A disc counts only the first time it leaves the body (default): a
        piece re-joined to the body (beams re-created by creep) and detached
        again is not a new iceberg; discs outside the body in the first
        frame never count.

    Returns
    -------
    numpy.ndarray
        Structured array (step, key, size, weight, fragment): ``key`` the
        label (-1 - id for a disc without beams), ``fragment`` the whole
        fragment's disc count at that frame (it may hold discs detached
        before).
    """
    out = []
    # per atom ID: in the body one frame before, ever left it (or first seen
    # outside it), seen before
    prev_body = ever = seen = np.zeros(0, bool)
    first = True
    for fr in frames:
        lab = np.asarray(fr.column(column)).astype(np.int64)
        ids = fr.column("id").astype(np.int64) if "id" in fr.data else np.arange(len(lab))
        if len(ids) and ids.min() < 0:
            raise ValueError(f"calving_events: negative atom IDs at step {fr.step}")
        top = int(ids.max()) + 1 if len(ids) else 0
        if np.count_nonzero(np.bincount(ids, minlength=top) > 1):
            raise ValueError(f"calving_events: duplicate atom IDs at step {fr.step}")
        if top > len(seen):
            grow = top - len(seen)
            prev_body, ever, seen = (np.concatenate([a, np.zeros(grow, bool)])
                                     for a in (prev_body, ever, seen))
        keys = np.where(lab == 0, -1 - ids, lab)
        uniq, inv, counts = np.unique(keys, return_inverse=True, return_counts=True)
        inv = inv.ravel()
        in_body = inv == np.argmax(counts)
        w = None if weights is None else np.asarray(fr.column(weights), float)
        if first:
            ever[ids[~in_body]] = True
            first = False
        else:
            new = prev_body[ids] & ~in_body
            if first_only:
                new &= ~ever[ids]
            fresh = ~seen[ids]
            ever[ids[new | (fresh & ~in_body)]] = True
            if np.any(new):
                k_new = inv[new]
                n_new = np.bincount(k_new, minlength=len(uniq))
                w_new = (np.bincount(k_new, weights=w[new], minlength=len(uniq))
                         if w is not None else n_new.astype(float))
                for k in np.nonzero(n_new)[0]:
                    out.append((fr.step, int(uniq[k]), int(n_new[k]), float(w_new[k]),
                                int(counts[k])))
        seen[ids] = True
        prev_body[:] = False
        prev_body[ids[in_body]] = True
    return np.array(out, dtype=[("step", np.int64), ("key", np.int64), ("size", np.int64),
                                ("weight", float), ("fragment", np.int64)])


def __getattr__(name):
    # FragmentAnalysis lives in icedem.analysis (imports MDAnalysis, slow)
    if name == "FragmentAnalysis":
        from .analysis import FragmentAnalysis
        return FragmentAnalysis
    raise AttributeError(name)
