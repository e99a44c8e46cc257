# SPDX-License-Identifier: GPL-2.0-or-later
"""icedem.fragments.fit_power_law against an independent implementation,
the PyPI ``powerlaw`` package (Alstott, Bullmore & Plenz 2014; in the
``test`` extra), on synthetic samples of known exponent (issue 13).

Samples (n = 5000, fixed seeds): discrete power laws P(s) = s^-tau /
zeta(tau, s_min), drawn here by inverting the exact Hurwitz-zeta survival
function on the integers s_min .. 10^6 (the mass beyond is < 1e-4 of a
sample for the exponents used), and continuous Pareto samples
s = s_min u^(-1/(tau - 1)).

Tolerances, and why:

* discrete, s_min given: both maximise the same likelihood
  sum(-tau ln s) - n ln zeta(tau, s_min) numerically; ``powerlaw``
  (``estimate_discrete=False``: the exact likelihood, not its
  ``x_min - 1/2`` approximation) stops within ~3e-5 of the optimum (scipy's
  default tolerances), icedem's bounded search within 1e-8.  |delta tau| <=
  2e-4 is 7x the observed difference and ~50x below the statistical error
  (tau - 1)/sqrt(n) >= 0.008 of these samples; mistakes of the kind this is
  to catch differ by far more (powerlaw's own x_min - 1/2 approximation
  differs by 0.002-0.2 on these samples; a normalisation from s_min + 1,
  by more).  The log-likelihoods agree to 1e-3 and icedem's is not lower
  than powerlaw's at powerlaw's tau (by more than 1e-6): it is the maximum.
* continuous, s_min given: the MLE has a closed form, which ``powerlaw``
  also uses; they agree to 1e-9 (relative).  Independently of that form,
  powerlaw's own log-likelihood is lower at tau +- 1e-3 than at icedem's tau.
* KS distance: powerlaw's D and icedem's ``ks`` use different conventions
  at the steps of the empirical CDF (one- vs two-sided limits); they agree
  within 1/n_tail + 1e-4.
* s_min chosen by both (minimal KS distance; icedem tries at most 40
  log-spaced candidates, powerlaw every distinct value) on a sample that is
  uniform below 20 and a power law above: both s_min within [15, 40] and
  the two tau within 3 icedem bootstrap errors of each other and of the
  true tau.
* the known exponent: |tau - tau_true| <= 4 (tau - 1)/sqrt(n_tail).
"""

import warnings

import numpy as np
import pytest
from scipy import special

powerlaw = pytest.importorskip("powerlaw")

from icedem.fragments import fit_power_law  # noqa: E402

N = 5000
DISCRETE = [(1.6, 1), (2.0, 1), (2.5, 3), (2.2, 10), (3.5, 2)]
CONTINUOUS = [(1.6, 1.0), (2.0, 0.5), (2.5, 3.0), (3.5, 1.0)]


def discrete_sample(tau, s_min, n, rng, s_max=10**6):
    s = np.arange(s_min, s_max + 1, dtype=float)
    sf = special.zeta(tau, s) / special.zeta(tau, s_min)   # P(S >= s), decreasing
    u = rng.random(n)
    return s[np.searchsorted(-sf, -u, side="right") - 1]    # largest s with P(S >= s) >= u


def continuous_sample(tau, s_min, n, rng):
    return s_min * (1.0 - rng.random(n)) ** (-1.0 / (tau - 1.0))


def reference(x, s_min, discrete, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return powerlaw.Power_Law(xmin=s_min, data=x, discrete=discrete,
                                  parameter_ranges={"alpha": [1.0 + 1e-6, 8.0]}, **kw)


def loglik(ref, x, alpha):
    ref.set_parameters([alpha])
    return float(np.sum(ref.loglikelihoods(x)))


@pytest.mark.parametrize("tau,s_min", DISCRETE)
def test_discrete_mle_matches_powerlaw(tau, s_min):
    x = discrete_sample(tau, s_min, N, np.random.default_rng(int(10 * tau) + s_min))
    fit = fit_power_law(x, s_min=s_min, discrete=True, n_boot=0)
    ref = reference(x, s_min, True, estimate_discrete=False)
    alpha = float(ref.alpha)
    D = float(ref.D)
    assert fit.discrete and fit.n_tail == N and fit.s_min == s_min
    assert abs(fit.tau - alpha) <= 2e-4, (fit.tau, alpha)
    assert abs(fit.tau - tau) <= 4 * (tau - 1) / np.sqrt(N)
    tail = x[x >= s_min]
    ll_ref = loglik(ref, tail, alpha)
    assert fit.loglik == pytest.approx(ll_ref, abs=1e-3)
    assert fit.loglik >= ll_ref - 1e-6
    assert abs(fit.ks - D) <= 1.0 / N + 1e-4


@pytest.mark.parametrize("tau,s_min", CONTINUOUS)
def test_continuous_mle_matches_powerlaw(tau, s_min):
    x = continuous_sample(tau, s_min, N, np.random.default_rng(int(100 * tau)))
    fit = fit_power_law(x, s_min=s_min, discrete=False, n_boot=0)
    ref = reference(x, s_min, False, force_numerical_fit=True)
    alpha = float(ref.alpha)
    D = float(ref.D)
    assert not fit.discrete and fit.n_tail == N
    assert fit.tau == pytest.approx(alpha, rel=1e-9)
    assert abs(fit.tau - tau) <= 4 * (tau - 1) / np.sqrt(N)
    ll = [loglik(ref, x, fit.tau + d) for d in (-1e-3, 0.0, 1e-3)]
    assert ll[1] > ll[0] and ll[1] > ll[2]
    assert fit.loglik == pytest.approx(ll[1], rel=1e-9)
    assert abs(fit.ks - D) <= 1.0 / N + 1e-4


def test_chosen_s_min_matches_powerlaw():
    rng = np.random.default_rng(5)
    tau = 2.3
    x = np.concatenate([rng.integers(1, 20, 3000).astype(float),
                        discrete_sample(tau, 20, 3000, rng)])
    fit = fit_power_law(x, discrete=True, n_boot=100, seed=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = powerlaw.Fit(x, discrete=True, estimate_discrete=False, verbose=False)
    assert 15 <= fit.s_min <= 40 and 15 <= ref.xmin <= 40, (fit.s_min, ref.xmin)
    assert abs(fit.tau - ref.power_law.alpha) <= 3 * fit.tau_err
    assert abs(fit.tau - tau) <= 3 * fit.tau_err
    assert 0 < fit.tau_err < 0.1
