"""A small Glen's-law fit with fix icedem/creep (issue 5, doc/model.md §3 and §8).

The scene of examples/creep (creeplib.py), smaller: a block of discs,
periodic in x, frozen bottom row, top row loaded by a constant total shear
force (fix aveforce), so the shear stress tau is exact.  Creep breaking
nu = nu0 (E/E_c)^m with m = 1 and re-creation of stress-free beams make it
flow; the steady shear rate is the slope of gamma(t) after the elastic
transient.  The mean-field prediction is n = 2m + 1 = 3.

Assertions (numbers from the full benchmark in studies/creep-glen/README.md):
- the rate grows monotonically with tau, every level by much more than its error;
- the fitted exponent n (weighted least squares of log rate vs log tau) is within
  3 +- 0.5, and its standard error is below 0.25 (so the test resolves n; a
  linear law n = 1, the m = 0 result, or n = 5 fail by many errors);
- steadiness: no brittle breaks at these stresses (all flow is creep), and the
  beam count stays within 3 % of the initial one (re-creation keeps up).
The seeds are fixed, so the outcome is deterministic (measured: n = 3.085 +- 0.070,
16 s CPU); the band 3 +- 0.5 is about 7 standard errors wide on either side.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "creep"))   # creeplib: the scene of the example

from creeplib import (Params, creep_deck, glen_fit, make_lattice, run_deck,  # noqa: E402
                      steady_rate, thermo_table)

TAUS = [0.05, 0.08, 0.125, 0.2]
T = 1500.0


@pytest.fixture(scope="module")
def glen(tmp_path_factory):
    p = Params(nx=16, ny=10, m=1.0, nu0=0.3)
    lat = make_lattice(p)
    rows = []
    for tau in TAUS:
        wd = tmp_path_factory.mktemp(f"tau{tau:g}")
        steps = int(round(T / p.dt))
        out = run_deck(creep_deck(p, lat, tau, steps, thermo_every=500, gmax=0.03), wd, lat)
        th = thermo_table(out)
        rate, err, _ = steady_rate(th["v_t"], th["v_gamma"], 5 * p.ramp)
        rows.append(dict(tau=tau, rate=rate, err=err, brittle=th["v_brittle"][-1],
                         beams0=th["c_beams[3]"][0], beams=th["c_beams[3]"]))
    return rows


def test_rate_monotonic_in_stress(glen):
    r = np.array([g["rate"] for g in glen])
    e = np.array([g["err"] for g in glen])
    assert np.all(r > 0)
    d = np.diff(r)
    assert np.all(d > 3 * np.hypot(e[1:], e[:-1])), (r, e)


def test_glen_exponent_m1(glen):
    fit = glen_fit([g["tau"] for g in glen], [g["rate"] for g in glen], [g["err"] for g in glen])
    print(f"n = {fit['n']:.3f} +- {fit['n_err']:.3f}, chi2/dof = {fit['chi2']:.1f}/{fit['dof']}")
    assert fit["n_err"] < 0.25, fit
    assert abs(fit["n"] - 3.0) < 0.5, fit


def test_flow_is_creep_not_damage(glen):
    for g in glen:
        assert g["brittle"] == 0, g["tau"]
        b = np.asarray(g["beams"])
        assert np.all(np.abs(b - g["beams0"]) <= 0.03 * g["beams0"]), (g["tau"], b.min(), b.max())
