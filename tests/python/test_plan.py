"""icedem.plan / `icedem plan`: discs, time step, steps and wall time of a run
(issue 14, item 3), checked against independent counts and real runs."""

import math
import subprocess
import sys

import numpy as np
import pytest

from icedem import material, plan, scene


def test_disc_count_matches_the_scene_layer():
    """lattice_density x area against the discs the scene layer places."""
    d, W, H = 2.0, 200.0, 80.0
    x, r = scene.jittered_triangular(lambda X, Y: (X >= 0) & (X < W) & (Y >= 0) & (Y < H),
                                     (0.0, W, 0.0, H), a=d, seed=3)
    p = plan.make_plan(W, H, d, time=1.0)
    assert p.n_discs == pytest.approx(len(x), rel=0.02)
    assert plan.lattice_density(1.0) == pytest.approx(2 / math.sqrt(3))


def test_time_step_is_the_cards_and_scales_with_d_and_wave_speed():
    """dt is the material card's on the sample lattice; it scales as d sqrt(rho / Y)."""
    p1 = plan.make_plan(100.0, 100.0, 1.0, time=1.0)
    lat = plan._sample_lattice(1.0)
    card = material.make_card(lat, Y=9e9, nu=0.3, rho=917.0, tensile_strength=1e6,
                              T=263.15, stiffness="eq8")
    assert p1.dt == card.dt and p1.dt == pytest.approx(0.5 * p1.dt_crit)
    p2 = plan.make_plan(100.0, 100.0, 2.0, time=1.0)
    assert p2.dt / p1.dt == pytest.approx(2.0, rel=1e-9)      # same lattice, scaled
    p3 = plan.make_plan(100.0, 100.0, 1.0, time=1.0, Y=9e9 / 4)
    assert p3.dt / p1.dt == pytest.approx(2.0, rel=1e-9)
    # the order of magnitude of an axial spring: sqrt(m / k) with m = rho pi r^2,
    # k = ks / l0^2 of the card; dt_crit is a fraction of 2 sqrt(m / k)
    m = 917.0 * math.pi * 0.25
    assert 0.1 < p1.dt_crit / (2 * math.sqrt(m / card.ks)) < 1.0


def test_wall_time_arithmetic():
    p = plan.make_plan(300.0, 60.0, 3.0, time=20.0, cores=2, scene="full", rate=5e6)
    steps = math.ceil(20.0 / p.dt)
    assert p.steps == steps
    expect = p.n_discs * steps / (5e6 * plan.SCENE_FACTOR["full"] * plan.EFFICIENCY[2] * 2)
    assert p.wall_s == pytest.approx(expect, rel=1e-12)
    bare = plan.make_plan(300.0, 60.0, 3.0, time=20.0, cores=2, scene="bare", rate=5e6)
    assert bare.wall_s / p.wall_s == pytest.approx(plan.SCENE_FACTOR["full"])
    text = p.summary()
    for word in ("discs", "time step", "steps", "wall time", "moduli", "glen"):
        assert word in text


@pytest.mark.parametrize("kw, words", [
    (dict(width=-1.0), "width"),
    (dict(time=0.0), "time"),
    (dict(cores=0), "cores"),
    (dict(scene="everything"), "scene"),
    (dict(diameter=50.0), "fewer than 3 discs"),
    (dict(rate=-3.0), "rate"),
])
def test_bad_inputs(kw, words):
    args = dict(width=100.0, height=100.0, diameter=1.0, time=1.0)
    args.update(kw)
    with pytest.raises(plan.PlanError, match=words):
        plan.make_plan(**args)


def test_cli():
    out = subprocess.run([sys.executable, "-m", "icedem.cli", "plan", "--width", "600",
                          "--height", "120", "--diameter", "4", "--time", "60", "--cores", "2"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "discs            5196" in out.stdout and "wall time" in out.stdout
    bad = subprocess.run([sys.executable, "-m", "icedem.cli", "plan", "--width", "600",
                          "--height", "120", "--diameter", "4", "--time", "-1"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "time must be a positive number" in bad.stderr


def test_predicted_wall_time_against_three_real_runs(tmp_path):
    """The rate measured on one run predicts the loop time of three others
    (other sizes and lengths) within a factor 2 (the bound is loose for a
    shared machine: under a load of 5-7 on 2 cores the runs took 1.6-2.4x
    the prediction; a plan that counted discs or steps wrong would be off
    by far more).  The rate is measured again just before each run: on the shared
    machine the load changes within seconds (one calibration for all three once
    gave 0.46, 0.96, 0.49)."""
    ratios = []
    for n_side, steps in ((35, 1000), (70, 250), (50, 800)):
        rate = plan.measure_rate(n_side=50, steps=500, workdir=tmp_path / f"cal{n_side}")
        t = plan.time_run(n_side=n_side, steps=steps, workdir=tmp_path / f"r{n_side}")
        ratios.append((t.atoms * t.steps / rate) / t.seconds)
    assert all(0.5 < q < 2.0 for q in ratios), ratios
    assert np.std(np.log(ratios)) < 0.4


def test_plan_prints_the_measured_strength_law():
    """The plan's strength line is the weakest-link law of examples/material at the
    plan's disc count (S(N) = 0.520 (N/256)^-0.078), and the other lines carry the
    measured moduli and Glen numbers."""
    from icedem import material
    p = plan.make_plan(16, 13.9, 1.0, 1.0)
    S = 0.520 * (p.n_discs / 256) ** -0.078
    assert f"{S:.3f} of the mean-field" in p.accuracy["strength"]
    assert f"{material.measured_strength_factor(p.n_discs):.3f}" in p.accuracy["strength"]
    assert "extrapolated" not in p.accuracy["strength"]
    big = plan.make_plan(600, 120, 4, 1.0)
    assert "extrapolated" in big.accuracy["strength"]
    assert "0.04 %" in p.accuracy["moduli"] and "glen factor" in p.accuracy["glen"]
    assert "strength" in p.summary()
