"""Slab on a slope with Glen creep against the Nye profile (issue 6, doc/model.md §8), reduced size.

The scene of examples/slab (slablib.py): the creep-calibration lattice of
examples/creep (24 discs periodic in x, here 16 rows: frozen bed row + 15
mobile rows, H = 13.4), free top surface, gravity along x only, basal shear
stress tau_b = 0.1, fix icedem/creep m = 1, nu0 = 0.3 (the calibrated
gamma_dot = 2 A tau^n, A = 0.00762, n = 3).  The steady row velocities u(z)
(slopes of the row centres of mass over t = 200-2500) are compared with
the Nye profile for the calibrated A and n.

Measured at this size (deterministic: one rank, fixed seeds; 30-55 s on one busy
core): u_s / Nye = 0.858, normalised shape max deviation from 1 - (1 - z/H)^4
= 0.116, profile fit n = 2.07 (rms 2 % of u_s), surface velocities of the two
window halves within 6 %, no brittle break.  The full example reaches a max
deviation of 5.6 % (whole-block A; 6.9 % and 5.6 % for the interior A) only at
47 and 63 mobile rows; the deficit
here is the basal layer (between the frozen row and the first mobile row),
which shears at about half the calibrated rate, a loss of about 2h/H = 13 % of
u_s (studies/slab-nye/README.md).  Tolerances therefore:
- u_s within 20 % of Nye with the calibrated A, n (a linear law with the same
  basal rate would give twice the Nye n = 3 surface velocity, a 100 % error);
- normalised shape within 0.15 of the n = 3 shape (measured 0.116, expected
  to shrink with H; the n = 1 shape is 0.18 away from the measured one and up
  to 0.25 from the n = 3 shape);
- the n fitted to the profile in [1.6, 3.5] (rules out a linear, n = 1, profile;
  measured 2.07 here, 2.55 at N = 47);
- u increases with z (within 1 % of u_s: the top rows carry almost no stress);
- steady: the two window halves give u_s within 12 %; creep only (no brittle
  break), beam count within 2 % of the initial.
Checked to fail: the same run with a linear creep law (m = 0, nu0 = 0.003,
about the same rate at tau = 0.1) gives shape deviation 0.305, fitted n = 1.0
and u_s / Nye = 1.21.

Against the interior-layer calibration (studies/creep-glen/results.json["interior_m1"],
glen.py --interior: A = 0.00790 with n = 3, the layer next to the frozen floor at
f1 = 0.54 of the interior rate):
- the basal layer of the slab (frozen row to first mobile row) creeps at f1 of the
  interior law within 15 % (measured 0.49-0.52 at N = 15-63, 0.51 here): the same
  boundary layer as the calibration block's floor, not a slab artefact;
- with that floor layer in the prediction, u_s within 15 % of it (0.927 here,
  0.914 at T = 4000; without the floor factor 0.828 here, outside).
The discrete profile and deviation helpers are checked on exact cases.
The elastic bed (issue 16 item 3; slablib.Slab.sub_rows) keeps the basal layer's deficit
(test_elastic_bed_keeps_the_basal_boundary_layer).
"""

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "slab"))

from slablib import (Slab, compare_interior, deviations, interior_calibration,  # noqa: E402
                     profile, run)


@pytest.fixture(scope="module")
def slab(tmp_path_factory):
    s = Slab(nx=24, ny=16, tau_b=0.1, T=2500.0, t0=200.0, thermo_every=1000)
    res, _ = run(s, tmp_path_factory.mktemp("slab"))
    print({k: res[k] for k in ("surface_ratio_cal", "dev_cal", "shape_dev_n3", "shape_dev_n1", "fit",
                               "loop_s")})
    return res


def test_surface_velocity_against_nye(slab):
    assert abs(slab["surface_ratio_cal"] - 1.0) < 0.20, slab["surface_ratio_cal"]


def test_profile_shape_is_nye_like(slab):
    assert slab["shape_dev_n3"] < 0.15, slab["shape_dev_n3"]
    assert 1.6 <= slab["fit"]["n"] <= 3.5, slab["fit"]
    assert slab["fit"]["rms_rel"] < 0.04, slab["fit"]


def test_velocity_increases_with_height(slab):
    u = np.asarray(slab["u"])
    assert u[0] == pytest.approx(0.0, abs=1e-12)       # frozen bed
    assert u[-1] > 0
    assert np.all(np.diff(u) > -0.01 * u[-1]), np.diff(u) / u[-1]


def test_steady_creep_flow(slab):
    h1, h2 = slab["u_half1"][-1], slab["u_half2"][-1]
    assert abs(h2 - h1) < 0.12 * slab["u"][-1], (h1, h2)
    assert slab["brittle"] == 0
    b0 = slab["beams0"]
    assert slab["beams_min"] >= 0.98 * b0 and slab["beams_max"] <= 1.02 * b0


def test_profile_helpers_exact():
    # uniform stress: linear profile h * A2 * tau^n * k; floor factor only on the first layer
    u = profile([0.1] * 4, 0.5, 2.0, 3.0)
    assert np.allclose(u, 0.5 * 2.0 * 1e-3 * np.arange(5))
    uf = profile([0.1] * 4, 0.5, 2.0, 3.0, basal=(0.5,))
    assert np.allclose(np.diff(uf), [0.5e-3, 1e-3, 1e-3, 1e-3])
    d = deviations(u, uf)
    assert d["max"] == pytest.approx(0.5e-3 / u[-1])        # the offset of the first layer
    assert d["max_above_basal"] == pytest.approx(0.0, abs=1e-15)
    assert d["surface_ratio"] == pytest.approx(4.0 / 3.5)


def test_basal_layer_matches_calibration_floor_layer(slab):
    cal = interior_calibration()
    c = compare_interior(slab, cal)
    print({k: (v["max"], v["surface_ratio"]) for k, v in c.items() if isinstance(v, dict) and "max" in v},
          c["basal_rate_over_interior_law"], c["cal"])
    assert abs(c["basal_rate_over_interior_law"] / c["cal"]["f1"] - 1.0) < 0.15, c
    assert abs(c["nye_int_n3_floor1"]["surface_ratio"] - 1.0) < 0.15, c["nye_int_n3_floor1"]["surface_ratio"]


@pytest.fixture(scope="module")
def slab_elastic_bed(tmp_path_factory):
    """The same slab (N = 15, same lattice rows) on an elastic bed: 4 rows of the same lattice
    below the bed row (slablib.Slab.sub_rows), the lowest frozen, none of their beams creeping."""
    s = Slab(nx=24, ny=16, tau_b=0.1, T=2500.0, t0=200.0, thermo_every=1000, sub_rows=4)
    res, _ = run(s, tmp_path_factory.mktemp("slab_sub"))
    print({k: res[k] for k in ("surface_ratio_cal", "u_bed", "natoms", "natoms_slab", "loop_s")})
    return res


def test_elastic_bed_keeps_the_basal_boundary_layer(slab, slab_elastic_bed):
    """issue 16 item 3: the basal layer's deficit is not the bed's positional constraint.  With an
    elastic, movable bed row the bed row stays put on average (|u_bed| < 1 % of u_s, a no-slip
    bed; measured 0.6 %) and the basal layer creeps about as slowly as on the frozen bed (ratio
    to the frozen bed's within 0.75-1.35; measured 0.595 / 0.508 = 1.17 here, the rotating bed's
    gain; at N = 47 two paired seeds give 0.555 against 0.558 for the rotating bed), still below
    0.8 of the interior law: a boundary layer of creep next to non-creeping material, not the
    bed row's positional constraint (studies/slab-nye/README.md).  46 s loop on the loaded
    machine (load 6), 97 s for this and the frozen-bed fixture together."""
    cal = interior_calibration()
    ce, cf = compare_interior(slab_elastic_bed, cal), compare_interior(slab, cal)
    be, bf = ce["basal_rate_over_interior_law"], cf["basal_rate_over_interior_law"]
    print(f"basal layer / interior law: elastic bed {be:.3f}, frozen bed {bf:.3f}; "
          f"u_bed/u_s {slab_elastic_bed['u_bed'] / slab_elastic_bed['u'][-1]:.2e}")
    assert slab_elastic_bed["natoms"] == slab_elastic_bed["natoms_slab"] + 4 * 24
    assert abs(slab_elastic_bed["u_bed"]) < 0.01 * slab_elastic_bed["u"][-1]
    assert slab_elastic_bed["brittle"] == 0
    assert 0.75 < be / bf < 1.35, (be, bf)
    assert be < 0.8, be
