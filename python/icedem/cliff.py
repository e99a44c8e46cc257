# SPDX-License-Identifier: GPL-2.0-or-later
"""Stability of a grounded ice cliff: the stress-limit estimate and a bisection.

The estimate follows Bassis & Walker (2012, Proc. R. Soc. A, doi:10.1098/rspa.2011.0422):
the depth-integrated longitudinal force balance at a vertical, grounded
calving front of ice thickness H in water of depth D gives the
depth-averaged longitudinal deviatoric stress

    tau_bar = rho_i g H / 4 * (1 - (rho_w / rho_i) (D / H)^2)

(cryostatic vertical stress, no shear traction on the face, the water
pressure rho_w g (D - z) on the wetted face).  The cliff is taken to fail
when tau_bar reaches the yield strength tau_c; for tensile failure in 2D
(uniaxial tension sigma_xx = sigma_t, sigma_zz = 0) tau_c = sigma_t / 2, so

    H_c = sigma_t / (rho_i g) + sqrt((sigma_t / (rho_i g))^2 + (rho_w / rho_i) D^2),

2 sigma_t / (rho_i g) for a dry cliff (111 m for 0.5 MPa).  The subaerial
height of the critical cliff is H_c - D.  examples/cliff measures H_c of
the DEM and compares (README.md there).

>>> round(critical_height(5e5), 2)
111.16
"""

from __future__ import annotations

import math
from typing import Callable

__all__ = ["G", "RHO_ICE", "RHO_WATER", "depth_averaged_stress", "critical_height",
           "bisect_critical"]

G = 9.81            # m s^-2
RHO_ICE = 917.0     # kg m^-3
RHO_WATER = 1025.0  # kg m^-3 (sea water)


def depth_averaged_stress(H: float, water_depth: float = 0.0, rho_i: float = RHO_ICE,
                          rho_w: float = RHO_WATER, g: float = G) -> float:
    """Depth-averaged longitudinal deviatoric stress at a grounded vertical cliff.

    tau_bar = rho_i g H / 4 (1 - (rho_w / rho_i) (D / H)^2), from the
    depth-integrated force balance of the front (Bassis & Walker 2012):
    integral of sigma_xx = -rho_w g D^2 / 2 with sigma_xx = 2 tau_xx -
    rho_i g (H - z).

    Parameters
    ----------
    H : float
        Ice thickness at the front (m), > 0.
    water_depth : float, optional
        Water depth D at the front (m), 0 <= D <= H.
    rho_i, rho_w : float, optional
        Ice and water density (kg/m^3).
    g : float, optional
        Gravity (m/s^2).

    Returns
    -------
    float
        tau_bar in Pa (positive = tensile deviatoric).
    """
    if not H > 0:
        raise ValueError(f"depth_averaged_stress: H = {H} must be > 0")
    if not 0 <= water_depth <= H:
        raise ValueError(f"depth_averaged_stress: water depth {water_depth} must be in [0, H]")
    return rho_i * g * H / 4.0 * (1.0 - (rho_w / rho_i) * (water_depth / H) ** 2)


def critical_height(tensile_strength: float, water_depth: float = 0.0,
                    rho_i: float = RHO_ICE, rho_w: float = RHO_WATER, g: float = G,
                    yield_strength: float | None = None) -> float:
    """Largest stable ice thickness of a grounded vertical cliff (stress limit).

    The root of tau_bar(H) = tau_c (``depth_averaged_stress``):
    H_c = 2 tau_c / (rho_i g) + sqrt((2 tau_c / (rho_i g))^2 + (rho_w / rho_i) D^2),
    with tau_c = tensile_strength / 2 (tensile failure in 2D) unless
    ``yield_strength`` is given.

    Parameters
    ----------
    tensile_strength : float
        Tensile strength sigma_t (Pa), > 0.
    water_depth : float, optional
        Water depth D at the front (m), >= 0.
    rho_i, rho_w : float, optional
        Ice and water density (kg/m^3).
    g : float, optional
        Gravity (m/s^2).
    yield_strength : float, optional
        The deviatoric yield strength tau_c (Pa) instead of sigma_t / 2.

    Returns
    -------
    float
        H_c in m (ice thickness; the subaerial cliff is H_c - D).
    """
    if not tensile_strength > 0:
        raise ValueError(f"critical_height: tensile strength {tensile_strength} must be > 0")
    if water_depth < 0:
        raise ValueError(f"critical_height: water depth {water_depth} must be >= 0")
    tau_c = 0.5 * tensile_strength if yield_strength is None else float(yield_strength)
    h = 2.0 * tau_c / (rho_i * g)
    return h + math.sqrt(h * h + (rho_w / rho_i) * water_depth ** 2)


def bisect_critical(fails: Callable[[float], bool], lo: float, hi: float,
                    rtol: float = 0.02, max_iter: int = 30) -> tuple[float, float, list]:
    """Bracket the critical value of a monotone pass/fail test by bisection.

    ``fails(lo)`` must be False and ``fails(hi)`` True (both are evaluated
    first); the bracket is halved until (hi - lo) <= rtol * lo.

    Parameters
    ----------
    fails : callable
        ``fails(H) -> bool``, e.g. one cliff simulation.
    lo, hi : float
        Initial bracket, lo < hi.
    rtol : float, optional
        Relative width at which to stop.
    max_iter : int, optional
        Largest number of bisection steps.

    Returns
    -------
    lo : float
        Largest value tested that does not fail.
    hi : float
        Smallest value tested that fails.
    history : list of tuple
        (value, failed) of every evaluation, in order.

    Raises
    ------
    ValueError
        When the initial bracket does not hold (lo fails or hi stands).
    """
    if not lo < hi:
        raise ValueError(f"bisect_critical: need lo < hi (got {lo}, {hi})")
    history = []
    for v, want in ((lo, False), (hi, True)):
        f = bool(fails(v))
        history.append((v, f))
        if f != want:
            raise ValueError(f"bisect_critical: the bracket does not hold: fails({v}) = {f}")
    for _ in range(max_iter):
        if hi - lo <= rtol * lo:
            break
        mid = 0.5 * (lo + hi)
        f = bool(fails(mid))
        history.append((mid, f))
        if f:
            hi = mid
        else:
            lo = mid
    return lo, hi, history
