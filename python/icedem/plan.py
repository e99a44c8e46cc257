# SPDX-License-Identifier: GPL-2.0-or-later
"""Plan a run: domain, resolution and simulated time -> discs, time step, steps, wall time.

The speed-accuracy trade in physical terms (issue 14, item 3; doc/material.md,
"Planning a run").  The number of discs follows from the area and the mean
disc diameter d of a jittered triangular lattice (the scene layer's,
``icedem.scene.jittered_triangular``); the time step is the material card's
(``icedem.material.make_card`` on a sample patch of the same lattice:
safety x the critical step of ``compute icedem/dtcrit``), so it scales with
d sqrt(rho/Y); the wall time is discs x steps over a rate in disc-steps per
second per core, either the benchmark's (doc/benchmarks.md) or one measured
on this machine now (``measure_rate``), times a factor for the scene's
physics beyond the beam lattice.

>>> p = make_plan(width=600.0, height=120.0, diameter=4.0, time=60.0, cores=2)  # doctest: +SKIP
>>> print(p.summary())                                                      # doctest: +SKIP
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .material import GLEN_FACTOR_MEASURED

if TYPE_CHECKING:
    from .io import LoopTime

__all__ = ["Plan", "PlanError", "make_plan", "measure_rate", "time_run", "BENCH_RATE", "SCENE_FACTOR",
           "EFFICIENCY", "ACCURACY", "lattice_density", "strength_accuracy"]

# disc-steps per second per core of a bare beam lattice: bench/in.icedem on the 2-core
# development VM, 40 000 discs, 1000 steps, 1 rank: 4.90 s (doc/benchmarks.md, 17 Dec 2026),
# i.e. 8.2e6, less the 5-8 % that the in-place beam history cost when this was set
# (paired runs; 1.6-3.2 % since the alignment change, so 7.7e6 is now ~4 % low; kept:
# the plan's check against real runs in doc/material.md used it)
BENCH_RATE = 7.7e6
# whole scene against the bare lattice, per disc and core: the glacier (contacts with
# friction, creep every 225 steps, buoyancy, walls, fragments, melt and export of calved
# pieces, balance, dumps) runs at 0.91-0.93 of the bare deck's disc-steps/s on 2 ranks
# (bench/scene_cost.py --variants full,bare, four interleaved rounds, twice, 18 Dec
# 05:03-05:09, the 900 m glacier; 0.91-0.92 paired on 1 rank; 0.81-0.83 in the same
# session before the cheaper buoyancy, wall, feed and fix icedem/gravity; 0.72 before
# fix icedem/feed and the bed plane: doc/benchmarks.md)
SCENE_FACTOR = {"bare": 1.0, "full": 0.9}
# parallel efficiency per core: 0.89-0.96 measured from 1 to 2 ranks at 1e5 discs
# (doc/benchmarks.md); beyond 2 cores not measured (the same value is assumed)
EFFICIENCY = {1: 1.0, 2: 0.92}
EFFICIENCY_MORE = 0.92
# what the resolution gives, as measured (doc/material.md, doc/accuracy.md)
ACCURACY = {
    "moduli": "card on its own lattice: Y within 0.04 %, nu within 1e-4 at d and d/2 and "
              "0.5 or 0.25 of the critical step (examples/material, periodic jittered "
              "triangular lattice, linear calibration); the same card on another lattice "
              "seed: Y -10.5 % / +6.3 % (300 discs, tests/python/test_material.py); Eq. 8 "
              "alone (non-periodic lattice): 8-22 % softer (doc/moduli.md)",
    "glen": "n = 3.00-3.13 (+- 0.06-0.16) at d and d/2, 0.5 and 0.25 of the critical step; "
            "A within 10 % of the card's (0.91-1.03) with the glen factor "
            f"{GLEN_FACTOR_MEASURED} of that "
            "lattice (examples/material), 1.35-1.45 x without it (also in examples/creep's "
            "block with the card's settings); lattice seeds scatter "
            "A by 7 % at 256 discs (one of three at +11 %), 1 % at 1024",
    "time step": "quasi-static moduli and the bar's strength do not depend on it (0.2 % "
                 "between 0.5 and 0.25); oscillation frequencies run fast by h^2/24: +0.7 % "
                 "at 0.2, +4.7 % at 0.5 of the critical step (doc/accuracy.md); creep needs "
                 "RATE dt <= 0.02 (the card's acceleration_max)",
}


def strength_accuracy(n_discs: int) -> str:
    """The plan's strength line: the measured weakest-link law at n_discs.

    Parameters
    ----------
    n_discs : int
        Discs of the planned body.

    Returns
    -------
    str
        S(N) of ``icedem.material.STRENGTH_LAW`` and the strength factor that
        corrects it, with the measured scatter.
    """
    from . import material
    L = material.STRENGTH_LAW
    S = L["S0"] * (n_discs / L["N0"]) ** (-L["beta"])
    extra = " (extrapolated: measured at 256-1024 discs)" if not 200 <= n_discs <= 1100 else ""
    return (f"a uniformly pulled body of {n_discs} discs breaks at {S:.3f} of the mean-field "
            f"threshold{extra}: strength_factor 'measured' = {1 / S:.3f} corrects it; one "
            "sample scatters by 13 % (seeds), the law holds within 6 % at d, d/2 and a third "
            "resolution (examples/material)")


class PlanError(ValueError):
    """A plan input that cannot be planned (negative size, no time, ...)."""


def lattice_density(diameter: float) -> float:
    """Discs per unit area of a triangular lattice of spacing ``diameter``.

    Parameters
    ----------
    diameter : float
        Mean disc diameter d = lattice spacing (m).

    Returns
    -------
    float
        2 / (sqrt(3) d^2), discs per m^2.
    """
    return 2.0 / (math.sqrt(3.0) * diameter * diameter)


@dataclass
class Plan:
    """A planned run: its size, time step, cost and the accuracy of its resolution."""
    width: float
    height: float
    diameter: float
    time: float
    cores: int
    scene: str
    n_discs: int
    n_beams: int
    dt_crit: float
    dt: float
    steps: int
    disc_steps: float
    rate_per_core: float
    rate_source: str
    scene_factor: float
    efficiency: float
    wall_s: float
    card: dict = field(default_factory=dict)
    accuracy: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """The plan as a plain dict (JSON-ready)."""
        return asdict(self)

    def summary(self) -> str:
        """The plan as text, one quantity a line."""
        h = self.wall_s / 3600.0
        wall = f"{self.wall_s:.3g} s" if self.wall_s < 3600 else f"{h:.3g} h"
        lines = [
            f"domain {self.width:g} m x {self.height:g} m, mean disc diameter {self.diameter:g} m",
            f"discs            {self.n_discs}  (about {self.n_beams} beams)",
            f"time step        {self.dt:.4g} s  (= {self.dt / self.dt_crit:g} x critical "
            f"{self.dt_crit:.4g} s, material card)",
            f"simulated time   {self.time:g} s  -> {self.steps} steps, "
            f"{self.disc_steps:.3g} disc-steps",
            f"rate             {self.rate_per_core:.3g} disc-steps/s per core ({self.rate_source})"
            f" x scene '{self.scene}' {self.scene_factor:g} x efficiency {self.efficiency:g}",
            f"wall time        {wall} on {self.cores} core(s)",
            "accuracy of this resolution (measured so far):",
        ]
        lines += [f"  {k}: {v}" for k, v in self.accuracy.items()]
        return "\n".join(lines)


def _sample_lattice(diameter: float, seed: int = 1, cells: int = 16):
    """A square patch of the scene layer's jittered triangular lattice, with beams."""
    from . import material, scene
    L = cells * diameter
    x, r = scene.jittered_triangular(lambda X, Y: (X >= 0) & (X < L) & (Y >= 0) & (Y < L),
                                     (0.0, L, 0.0, L), a=diameter, seed=seed)
    pairs = scene.join_beams(x, r, 1.2)
    ids = np.arange(1, len(x) + 1)
    keep = np.bincount(pairs.ravel(), minlength=len(x)) > 0
    if not keep.all():    # a disc without a beam: drop it (the card refuses rattlers)
        new = -np.ones(len(x), np.int64)
        new[keep] = np.arange(keep.sum())
        x, r, ids = x[keep], r[keep], ids[keep]
        pairs = new[pairs]
        pairs = pairs[(pairs >= 0).all(axis=1)]
    box = (-diameter, L + diameter, -diameter, L + diameter)
    return material.LatticeGeometry(x, r, ids, pairs, np.zeros_like(pairs), box,
                                    (False, False), f"jittered triangular d = {diameter:g} m")


def time_run(diameter: float = 1.0, n_side: int = 60, steps: int = 400, cores: int = 1,
             workdir: str | Path | None = None) -> LoopTime:
    """Run a bare ice lattice and return LAMMPS' loop time of it.

    A jittered triangular lattice of ``n_side`` x ``n_side`` spacings (ice
    from the material card: beams, contacts, ``fix icedem/nve``) runs
    ``steps`` steps.

    Parameters
    ----------
    diameter : float, optional
        Disc diameter (m); the cost per disc-step hardly depends on it.
    n_side : int, optional
        Lattice cells per side (about 1.15 n_side^2 discs).
    steps : int, optional
        Steps timed.
    cores : int, optional
        MPI ranks.
    workdir : str or Path, optional
        Folder for the data file and deck (default: a temporary one).

    Returns
    -------
    icedem.io.LoopTime
        seconds, procs, steps and atoms of the run.
    """
    from . import io, material, runtime, scene
    lat = _sample_lattice(diameter, cells=n_side)
    card = material.make_card(lat, Y=9e9, nu=0.3, rho=917.0, tensile_strength=1e6, T=263.15,
                              stiffness="eq8")
    with tempfile.TemporaryDirectory() as tmp:
        wd = Path(workdir) if workdir else Path(tmp)
        wd.mkdir(parents=True, exist_ok=True)
        scene.write_data(wd / "data.plan", lat.x, lat.radius, lat.pairs, lat.box,
                         title="icedem plan: rate sample", extra_bonds=2)
        card.write_include(wd / "material.in", creep=False)
        deck = scene.deck_header(boundary="f f p", cutoff=f"{card.comm_cutoff:.6g}") + f"""
read_data data.plan
include material.in
fix 1 all icedem/nve
velocity all create 1e-9 1 loop geom
thermo {steps}
run {steps}
"""
        res = runtime.run_deck(deck, wd, nprocs=cores, name="in.plan", log="none")
        return io.loop_times(res.output)[-1]


def measure_rate(diameter: float = 1.0, n_side: int = 60, steps: int = 400, cores: int = 1,
                 workdir: str | Path | None = None) -> float:
    """Disc-steps per second per core of a bare ice lattice, measured now on this machine.

    One ``time_run``; its loop time gives the rate.

    Parameters
    ----------
    diameter, n_side, steps, cores, workdir
        As for ``time_run``.

    Returns
    -------
    float
        disc-steps / s / core.
    """
    t = time_run(diameter, n_side, steps, cores, workdir)
    return t.atoms * t.steps / (t.seconds * cores)


def make_plan(width: float, height: float, diameter: float, time: float, cores: int = 1,
              scene: str = "full", rate: float | None = None, Y: float = 9.0e9,
              nu: float = 0.3, rho: float = 917.0, tensile_strength: float = 1.0e6,
              damping: float = 0.1, safety: float = 0.5, seed: int = 1) -> Plan:
    """Discs, time step, steps and wall time of a run, with the accuracy of its resolution.

    Parameters
    ----------
    width, height : float
        Size of the ice (m); its area sets the number of discs.
    diameter : float
        Mean disc diameter (m), the resolution.
    time : float
        Simulated time (s).
    cores : int, optional
        MPI ranks (one per core).
    scene : {"full", "bare"}, optional
        "full": contacts, creep, buoyancy, walls, fragments, dumps (the
        glacier's cost per disc); "bare": a beam lattice only.
    rate : float, optional
        Disc-steps per second per core of a bare lattice; default
        ``BENCH_RATE`` (the benchmark); ``measure_rate()`` measures it here.
    Y, nu, rho, tensile_strength, damping, safety : float, optional
        Material card inputs (SI; ``icedem.material.make_card``).
    seed : int, optional
        Seed of the sample lattice.

    Returns
    -------
    Plan
    """
    for name, v in (("width", width), ("height", height), ("diameter", diameter),
                    ("time", time)):
        if not (v > 0 and math.isfinite(v)):
            raise PlanError(f"plan: {name} must be a positive number (got {v!r})")
    if int(cores) != cores or cores < 1:
        raise PlanError(f"plan: cores must be a whole number >= 1 (got {cores!r})")
    if scene not in SCENE_FACTOR:
        raise PlanError(f"plan: scene must be one of {', '.join(SCENE_FACTOR)} (got {scene!r})")
    if diameter > min(width, height) / 3:
        raise PlanError(f"plan: diameter {diameter:g} m leaves fewer than 3 discs across the "
                        f"{min(width, height):g} m side")
    if rate is not None and not rate > 0:
        raise PlanError(f"plan: rate must be positive (got {rate!r})")
    from . import material
    lat = _sample_lattice(diameter, seed=seed)
    card = material.make_card(lat, Y=Y, nu=nu, rho=rho, tensile_strength=tensile_strength,
                              T=263.15, damping=damping, safety=safety, stiffness="eq8")
    n = int(round(width * height * lattice_density(diameter)))
    beams_per_disc = len(lat.pairs) / len(lat.x)
    steps = int(math.ceil(time / card.dt))
    eff = EFFICIENCY.get(int(cores), EFFICIENCY_MORE)
    r = BENCH_RATE if rate is None else float(rate)
    src = "benchmark, doc/benchmarks.md" if rate is None else "measured here"
    wall = n * steps / (r * SCENE_FACTOR[scene] * eff * cores)
    keep = ("ks", "kb", "break_threshold", "dt_crit", "dt", "comm_cutoff")
    return Plan(width=float(width), height=float(height), diameter=float(diameter),
                time=float(time), cores=int(cores), scene=scene, n_discs=n,
                n_beams=int(round(n * beams_per_disc)), dt_crit=card.dt_crit, dt=card.dt,
                steps=steps, disc_steps=float(n) * steps, rate_per_core=r, rate_source=src,
                scene_factor=SCENE_FACTOR[scene], efficiency=eff, wall_s=wall,
                card={k: getattr(card, k) for k in keep},
                accuracy={**ACCURACY, "strength": strength_accuracy(n)})
