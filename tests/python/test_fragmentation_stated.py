# SPDX-License-Identifier: GPL-2.0-or-later
"""The stated fragmentation analysis (issue 16, item 1): power-law range and
cut-off scaling of icedem.fragments, and the CI-sized version of
studies/fragmentation-large (a small plate that fragments, analysed with the
stated rule, PASS/FAIL lines with loose tolerances)."""

import sys
from pathlib import Path

import numpy as np
import pytest

from icedem import fragments

ROOT = Path(__file__).resolve().parents[2]
RATE = "0.02"          # 1/s: eps_dot R/(c eps_c) = 1.45 at R = 25 m
TAU_TOL = 0.5          # loose: the stated target of the large plates is 0.10
MIN_DECADES = 0.5      # the large plates' target is 2
SEEDS = (1, 2, 3, 4, 5, 6)


def _fit(tau=1.5, s0=300.0, s1=500.0, w=0.75, s_min=3.0):
    return fragments.TwoComponentFit(tau, s0, s1, w, s_min, 1000, True, 0.0)


def test_power_law_range_crossover():
    """w s^-1.5 e^{-s/s0}/Z1 against (1 - w) e^{-s/s1}/Z2: the range ends at
    the first integer where the exponential part reaches the power law
    (found here by brute force over every integer), or at s0, or at the
    largest fragment."""
    f = _fit(s0=1e5, s1=500.0, w=0.75)
    k = np.arange(3, 100001, dtype=float)
    z1 = fragments._cutoff_norm(f.tau, f.s0, f.s_min, True)
    pl = f.w * k ** -f.tau * np.exp(-k / f.s0) / z1
    ex = (1 - f.w) * fragments._exp_pmf(k, f.s1, f.s_min, True)
    first = k[np.nonzero(ex >= pl)[0][0]]
    hi, dec = fragments.power_law_range(f)
    assert 30 < first < 300
    assert abs(hi - first) <= 0.01 * first          # a 2000-point log grid
    assert dec == pytest.approx(np.log10(hi / 3.0))
    # capped by s0 when the exponential part is negligible
    hi, dec = fragments.power_law_range(_fit(s0=400.0, w=0.999))
    assert hi == pytest.approx(400.0) and dec == pytest.approx(np.log10(400 / 3))
    # capped by the largest fragment
    hi, dec = fragments.power_law_range(_fit(s0=400.0, w=0.999), s_max=50)
    assert hi == 50
    # the exponential dominates from s_min: no range
    hi, dec = fragments.power_law_range(_fit(w=0.05, s1=20.0))
    assert hi == 3.0 and dec == 0.0


def test_power_law_window():
    """s^-1.5 e^{-s/50} on s >= 1: the exponent in the window 3..10 is the
    local slope, 1.5 + s/50 averaged over the window (about 1.6), within 3
    bootstrap errors; a pure s^-1.5 sample gives 1.5; sizes outside the
    window do not count."""
    rng = np.random.default_rng(4)
    k = np.arange(1, 5001, dtype=float)
    p = k ** -1.5
    s = rng.choice(k, size=20000, p=p / p.sum())
    tau, err, n = fragments.fit_power_law_window(s, 3, 30, n_boot=50)
    assert n == np.sum((s >= 3) & (s <= 30)) and abs(tau - 1.5) < 3 * err and err < 0.05
    p = k ** -1.5 * np.exp(-k / 50.0)
    s = rng.choice(k, size=20000, p=p / p.sum())
    tau, err, _ = fragments.fit_power_law_window(s, 3, 10, n_boot=50)
    assert abs(tau - (1.5 + 6.5 / 50 * 1.0)) < 3 * err + 0.03
    assert tau > 1.55
    with pytest.raises(ValueError):
        fragments.fit_power_law_window(s, 5, 5)


def test_scaling_exponent():
    """y = 7 x^-1.3 exactly: beta = -1.3, prefactor 7; with ln-errors
    sigma the standard error of beta is sqrt(1 / sum((ln x - mean)^2 / sigma^2))."""
    x = np.array([0.003, 0.01, 0.03])
    y = 7.0 * x ** -1.3
    b, be, a = fragments.scaling_exponent(x, y)
    assert b == pytest.approx(-1.3, rel=1e-12) and a == pytest.approx(7.0, rel=1e-10)
    assert np.isnan(be)
    e = np.full(3, 0.1)
    b, be, _ = fragments.scaling_exponent(x, y * np.exp([0.1, -0.1, 0.1]), e)
    lx = np.log(x)
    assert be == pytest.approx(0.1 / np.sqrt(np.sum((lx - lx.mean()) ** 2)), rel=1e-12)
    assert abs(b + 1.3) < 3 * be
    with pytest.raises(ValueError):
        fragments.scaling_exponent([1.0, 1.0], [1.0, 2.0])


def test_fragmentation_ci_sized(tmp_path, capsys):
    """CI-sized studies/fragmentation-large: six R = 25 m plates (about
    2260 discs each, seeds 1-6) at eps_dot = 0.02 /s, i.e. the dimensionless
    rate eps_dot R/(c eps_c) = 1.45 of the lowest rate of the large plates,
    on 2 ranks; analysed with the stated rule (two-component form, s_min = 3,
    pooled) by analyze_fragments.py --stated with loose tolerances
    (|tau - 1.5| <= TAU_TOL, power law over >= MIN_DECADES decades), which
    must PASS; mass conserved; the same numbers with a zero tolerance must
    print FAIL (the check can fail).  Measured (17 Dec 2026): 117 fragments
    (about 20 per plate at this dimensionless rate, whatever the plate
    size), tau = 1.60 +- 1.24 (bootstrap), s1 = 289, power law over 0.99
    decades; 50 s on 2 shared cores.  The tolerance is loose because the
    statistics are: the test catches a plate that does not break, shatters
    (tau < 0 as at eps_dot R/(c eps_c) >= 5) or loses mass, not tau to 0.1."""
    sys.path.insert(0, str(ROOT / "examples" / "fragmentation"))
    sys.path.insert(0, str(ROOT / "studies" / "fragmentation"))
    import analyze_fragments as A
    import make_plate
    from icedem_testlib import run_lmp
    import shutil
    shutil.copy(ROOT / "examples" / "fragmentation" / "in.fragmentation", tmp_path)
    dumps = []
    for seed in SEEDS:
        make_plate.main(["--radius", "25", "--seed", str(seed), "--out", str(tmp_path / f"d.s{seed}"),
                         "--params", str(tmp_path / f"p.s{seed}")])
        _, out = run_lmp(f"variable data index d.s{seed}\nvariable params index p.s{seed}\n"
                         f"variable rate index {RATE}\nvariable tag index R25.{RATE}.s{seed}\n"
                         "include in.fragmentation\n", tmp_path, nprocs=2, name=f"in.s{seed}")
        assert "beams stopped breaking" in out and "WARNING" not in out
        dumps.append(str(tmp_path / f"frag.R25.{RATE}.s{seed}.dump"))
    capsys.readouterr()
    args = dumps + ["--stated", "--no-plot", "--n-boot", "30", "--tau-tol", str(TAU_TOL),
                    "--min-decades", str(MIN_DECADES)]
    results, n_fail = A.main(args)
    text = capsys.readouterr().out
    print(text)
    res = results[0]
    assert all(r["mass_ratio"] == pytest.approx(1.0, abs=1e-12) for r in res["runs"])
    assert len(res["sizes"]) >= 100, len(res["sizes"])      # about 22 per plate
    assert f"PASS tau R25.{RATE}" in text and f"PASS range R25.{RATE}" in text, text
    assert n_fail == 0 and "all PASS" in text
    _, n_fail = A.main(args[:-4] + ["--tau-tol", "0", "--min-decades", "9"])
    text = capsys.readouterr().out
    assert n_fail == 2 and f"FAIL tau R25.{RATE}" in text and f"FAIL range R25.{RATE}" in text
