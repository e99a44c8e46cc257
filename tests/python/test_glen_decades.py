# SPDX-License-Identifier: GPL-2.0-or-later
"""Glen's law over two decades of stress, CI size (issue 16, item 2; doc/model.md §3, §8).

The CI-sized version of ``studies/creep-glen/glen.py --decades`` (a 128 x 80
block there): the creep block of examples/creep (creeplib.py) at 16 x 10 discs,
five stresses tau = 0.0025 .. 0.25 (two decades, factor sqrt(10) apart), for
m = 0, 1, 2.  nu0 is scaled per level (creeplib.scaled_nu0: the same mean event
rate 0.005 per beam at every level; with one nu0 the event rate would span
4m decades), so rate / nu0 is fitted (quasi-static time rescaling).

Assertions (loose; the measured numbers of this test are in the study README):
- n = 2m + 1 within 0.15 for each m, with a standard error below 0.1 (so m = 1
  is told from n = 1 or 5 by > 10 errors, and an m-independent n fails);
- no brittle break at any level of the range (all flow is creep);
- above the range the model leaves the law: at tau = 0.5 (m = 1) brittle breaks
  appear (a brittle threshold that never acts would fail this).
The seeds are fixed, so the outcome is deterministic.  Measured: n = 1.002 +- 0.024, 2.992 +-
0.027, 5.022 +- 0.026; 59 brittle breaks at tau = 0.5; 72 s wall for the file on the shared
machine at load 6 (about a third of a core).
"""

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "creep"))   # creeplib: the scene of the example

from creeplib import (Params, creep_deck, glen_fit, make_lattice, run_deck,  # noqa: E402
                      scaled_nu0, steady_rate, thermo_table)

TAUS = [0.0025, 0.0079, 0.025, 0.079, 0.25]
T = 300.0
TOL = 0.15


def run_level(tmp_path_factory, lat, m, tau, gmax=0.03):
    p = Params(nx=16, ny=10, m=m, nu0=scaled_nu0(tau, m))
    wd = tmp_path_factory.mktemp(f"m{m:g}_tau{tau:g}")
    steps = int(round(T / p.dt))
    out = run_deck(creep_deck(p, lat, tau, steps, thermo_every=50, gmax=gmax), wd, lat)
    th = thermo_table(out)
    t = th["v_t"]
    rate, err = (steady_rate(t, th["v_gamma"], 5 * p.ramp)[:2] if np.sum(t >= 5 * p.ramp) >= 16
                 else (np.nan, np.nan))
    return dict(tau=tau, nu0=p.nu0, rate=rate, err=err, brittle=int(th["v_brittle"][-1]))


@pytest.fixture(scope="module")
def lattice():
    return make_lattice(Params(nx=16, ny=10))


@pytest.fixture(scope="module", params=[0.0, 1.0, 2.0], ids=["m0", "m1", "m2"])
def series(request, tmp_path_factory, lattice):
    m = request.param
    return m, [run_level(tmp_path_factory, lattice, m, tau) for tau in TAUS]


def test_exponent_is_2m_plus_1_over_two_decades(series):
    m, rows = series
    tau = [r["tau"] for r in rows]
    assert max(tau) / min(tau) >= 100 * (1 - 1e-9)
    fit = glen_fit(tau, [r["rate"] / r["nu0"] for r in rows], [r["err"] / r["nu0"] for r in rows])
    print(f"m = {m:g}: n = {fit['n']:.3f} +- {fit['n_err']:.3f} (chi2 {fit['chi2']:.1f}/{fit['dof']})")
    assert fit["n_err"] < 0.1, fit
    assert abs(fit["n"] - (2 * m + 1)) < TOL, fit


def test_no_brittle_break_in_the_range(series):
    m, rows = series
    assert [r["brittle"] for r in rows] == [0] * len(rows), (m, rows)


def test_brittle_breaks_above_the_range(tmp_path_factory, lattice):
    r = run_level(tmp_path_factory, lattice, 1.0, 0.5)
    print(r)
    assert r["brittle"] >= 10, r
