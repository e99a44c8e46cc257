# SPDX-License-Identifier: GPL-2.0-or-later
"""CI-sized proof that the material card holds (issue 14, items 2 and 5).

The three tests of examples/material (make_material.py) on a smaller sample
(8 m x 6.9 m, periodic) at one resolution pair: spacing 1 m (64 discs) and
0.5 m (256 discs), both at 0.5 of the critical time step, with the card of
real ice at -10 C (creep accelerated 1e5 times) and the measured strength law
(strength_factor "measured").  Tolerances (loose; the full proof,
studies/material, holds them at 2 %, seed scatter and 10 %):

- Y within 2 % and nu within 0.01 of the input (LAMMPS' damped relaxation,
  icedem.elastic.measure_moduli: an independent path from the card's linear
  calibration);
- the bar's tensile strength within 30 % of the input (single small samples:
  the first beam break is the peak, seed sd 13 % at 256 discs, and the
  strength law is extrapolated to 64 discs);
- Glen's n = 3 +- 1.0 at 64 discs (three shear rates, tau = 0.10-0.20 MPa, to 6
  elastic strains; measured 3.23 +- 0.40) and 3 +- 0.5 at 256 discs (two rates,
  0.12 and 0.2 MPa, to 4 elastic strains); A (n = 3) within 25 % of the card's
  A_eff at each resolution, and the two resolutions' A within 25 % of each other.
No brittle break in the creep runs.  It fails if the card's moduli, strength law
or creep mapping break (with strength_factor 1 the strength is 0.5-0.6 of the
input; with the creep calibration of a lattice with 4x the re-creation rate A
was 1.4x).
"""

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "material"))
import make_material as mm  # noqa: E402

SMALL = dict(mm.SAMPLE, nx=8, ny=8)
# shear levels per resolution: 64 discs are cheap but noisy (tau +- 5 %), 256 discs cost
# 4 x 2 as much per level; the full proof: three levels 0.10-0.20 MPa, 6 elastic strains
GLEN = {"d": dict(taus=(1.0e5, 1.4e5, 2.0e5), gmax_el=6.0, n_tol=1.0),
        "d2": dict(taus=(1.2e5, 2.0e5), gmax_el=4.0, n_tol=0.5)}


@pytest.fixture(scope="module", params=["d", "d2"])
def sample(request, tmp_path_factory):
    out = tmp_path_factory.mktemp("material_proof")
    info = mm.write(request.param, out, safeties=(0.5,), sample=SMALL)
    return request.param, out, info


def test_moduli(sample):
    res, out, info = sample
    m = mm.moduli(res, 0.5, out, info)
    print(f"{res}: Y err {m['Y'] / mm.ICE['Y'] - 1:+.2e}, nu err {m['nu'] - mm.ICE['nu']:+.2e}")
    assert m["Y"] == pytest.approx(mm.ICE["Y"], rel=0.02)
    assert m["nu"] == pytest.approx(mm.ICE["nu"], abs=0.01)


def test_tensile_strength(sample):
    res, out, info = sample
    t = mm.tension(res, 0.5, out, info)
    print(f"{res}: strength {t['strength']:.4g} Pa, bar Y {t['Y_bar']:.4g}")
    assert t["strength"] == pytest.approx(mm.ICE["tensile_strength"], rel=0.30)


_A = {}


def test_glen(sample):
    res, out, info = sample
    c = GLEN[res]
    g = mm.shear(res, 0.5, out, info, taus=c["taus"], gmax_el=c["gmax_el"])
    _A[res] = g["A"]
    print(f"{res}: n = {g['n']:.3f} +- {g['n_err']:.3f}, A/A_eff = {g['A'] / g['A_input']:.3f}")
    assert all(v["brittle"] == 0 for v in g["levels"])
    assert g["n"] == pytest.approx(3.0, abs=c["n_tol"])
    assert g["A"] == pytest.approx(g["A_input"], rel=0.25)
    if len(_A) == 2:
        assert _A["d2"] == pytest.approx(_A["d"], rel=0.25)


def test_resolution_pair_is_the_same_sample():
    """d/2 covers the same physical sample as d with 4x the discs, and d/2 on a sample L
    is the lattice of d on 2L scaled by 1/2 (why only L/d enters the strength law)."""
    a, b = mm.lattice("d"), mm.lattice("d2")
    assert a.box == pytest.approx(b.box) and len(b.x) == 4 * len(a.x)
    assert 2 * b.radius.mean() == pytest.approx(0.5 * 2 * a.radius.mean(), rel=0.01)
    big = mm.lattice("d", size=2)
    assert big.x == pytest.approx(2 * b.x, rel=1e-12, abs=1e-12)
    assert (big.pairs == b.pairs).all()
    # every disc bonded, beams periodic in x and y
    assert (np.bincount(a.pairs.ravel(), minlength=len(a.x)) > 0).all()
    assert (a.shift[:, 0] != 0).any() and (a.shift[:, 1] != 0).any()
