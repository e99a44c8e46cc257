"""Elastic moduli of a beam lattice: Eq. 8 of Riikila et al. (2015) and helpers.

With rho_b beams per unit area (2D, unit depth), axial stiffness ks and
bending stiffness kb (both energies, see ``bond_style icedem/beam``), the
affine-strain estimate of the paper (doc/model.md section 7) is

    mu     = rho_b (ks/8 + kb/4)
    lambda = rho_b (ks/8 - kb/4)
    Y      = rho_b ks (ks + 2 kb) / (3 ks + 2 kb)
    nu     = (ks - 2 kb) / (3 ks + 2 kb)

These are 2D moduli (force per length for a disc of unit depth: with
SI units and unit depth they are Pa).  Y and nu are the 2D Young's modulus
and Poisson ratio, Y = 4 mu (lambda + mu) / (lambda + 2 mu) and
nu = lambda / (lambda + 2 mu).  Because kb >= 0 and ks > 0 the lattice can
only reach -1 < nu <= 1/3.

Eq. 8 assumes affine strain; a settled random network relaxes non-affinely
and is softer (doc/model.md section 7), so these numbers are a starting point
for a calibration, not the measured moduli of a lattice.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["moduli_from_beams", "beams_from_moduli", "rho_b", "rho_b_from_cC",
           "c_C", "p_wave_speed", "lame_from_young"]

NU_MAX = 1.0 / 3.0
NU_MIN = -1.0


def moduli_from_beams(ks: ArrayLike, kb: ArrayLike, rho_b: ArrayLike
                      ) -> tuple[float | np.ndarray, ...]:
    """Eq. 8: the 2D moduli of a lattice of beams.

    Works element-wise on numpy arrays.

    Parameters
    ----------
    ks : float or array_like
        Axial beam stiffness (> 0, an energy).
    kb : float or array_like
        Bending beam stiffness (>= 0, an energy).
    rho_b : float or array_like
        Beams per unit area (> 0).

    Returns
    -------
    Y, nu, mu, lam : float or numpy.ndarray
        2D Young's modulus, Poisson ratio and Lame constants.

    Raises
    ------
    ValueError
        For ks <= 0, kb < 0 or rho_b <= 0.
    """
    ks = np.asarray(ks, float)
    kb = np.asarray(kb, float)
    rho_b = np.asarray(rho_b, float)
    if np.any(ks <= 0):
        raise ValueError("moduli_from_beams: ks must be > 0")
    if np.any(kb < 0):
        raise ValueError("moduli_from_beams: kb must be >= 0")
    if np.any(rho_b <= 0):
        raise ValueError("moduli_from_beams: rho_b (beams per unit area) must be > 0")
    mu = rho_b * (ks / 8.0 + kb / 4.0)
    lam = rho_b * (ks / 8.0 - kb / 4.0)
    Y = rho_b * ks * (ks + 2.0 * kb) / (3.0 * ks + 2.0 * kb)
    nu = (ks - 2.0 * kb) / (3.0 * ks + 2.0 * kb)
    return _scalar(Y), _scalar(nu), _scalar(mu), _scalar(lam)


def beams_from_moduli(Y: ArrayLike, nu: ArrayLike, rho_b: ArrayLike
                      ) -> tuple[float | np.ndarray, float | np.ndarray]:
    """Eq. 8 inverted: the beam stiffnesses that give Y and nu.

    ks = 2 Y / (rho_b (1 - nu)),   kb = Y (1 - 3 nu) / (rho_b (1 - nu^2))

    Parameters
    ----------
    Y : float or array_like
        2D Young's modulus (> 0).
    nu : float or array_like
        2D Poisson ratio, -1 < nu <= 1/3.
    rho_b : float or array_like
        Beams per unit area (> 0).

    Returns
    -------
    ks, kb : float or numpy.ndarray
        Axial and bending stiffness (kb = 0 for nu = 1/3).

    Raises
    ------
    ValueError
        For nu > 1/3 (would need kb < 0: the beam lattice cannot be that
        incompressible), nu <= -1 (ks would be infinite or negative), Y <= 0
        or rho_b <= 0.
    """
    Y = np.asarray(Y, float)
    nu = np.asarray(nu, float)
    rho_b = np.asarray(rho_b, float)
    if np.any(nu > NU_MAX + 1e-15):
        raise ValueError(
            f"beams_from_moduli: nu = {_fmt(nu)} is above the limit nu <= 1/3 of the beam "
            "lattice (Eq. 8: nu = (ks - 2 kb)/(3 ks + 2 kb) with kb >= 0); "
            "choose nu <= 1/3")
    if np.any(nu <= NU_MIN):
        raise ValueError(
            f"beams_from_moduli: nu = {_fmt(nu)} is at or below the limit nu > -1 "
            "(ks = 2 Y/(rho_b (1 - nu)) needs nu > -1)")
    if np.any(Y <= 0):
        raise ValueError("beams_from_moduli: Y must be > 0")
    if np.any(rho_b <= 0):
        raise ValueError("beams_from_moduli: rho_b (beams per unit area) must be > 0")
    ks = 2.0 * Y / (rho_b * (1.0 - nu))
    kb = Y * (1.0 - 3.0 * nu) / (rho_b * (1.0 - nu * nu))
    kb = np.where(np.abs(kb) < 1e-15 * ks, 0.0, kb)  # nu = 1/3 exactly -> kb = 0
    return _scalar(ks), _scalar(kb)


def rho_b(n_beams: int | float, area: float) -> float:
    """Beams per unit area, rho_b = n_beams / area.

    Parameters
    ----------
    n_beams : int or float
        Number of beams.
    area : float
        Area of the region (> 0).

    Returns
    -------
    float
        rho_b.
    """
    if area <= 0:
        raise ValueError("rho_b: area must be > 0")
    return float(n_beams) / float(area)


def c_C(rho: float, radius: ArrayLike) -> float:
    """Dimensionless beam density c_C = rho_b <r>^2.

    doc/model.md section 7: rho_b = c_C / r^2, with <r> the mean disc radius.

    Parameters
    ----------
    rho : float
        Beams per unit area rho_b.
    radius : float or array_like
        Disc radii (or one mean radius).

    Returns
    -------
    float
        c_C.
    """
    return float(rho) * float(np.mean(np.asarray(radius, float))) ** 2


def rho_b_from_cC(cC: float, radius: ArrayLike) -> float:
    """Beams per unit area rho_b = c_C / <r>^2.

    Parameters
    ----------
    cC : float
        Dimensionless beam density c_C.
    radius : float or array_like
        Disc radii (or one mean radius).

    Returns
    -------
    float
        rho_b.
    """
    return float(cC) / float(np.mean(np.asarray(radius, float))) ** 2


def lame_from_young(Y: float, nu: float) -> tuple[float, float]:
    """2D Lame constants from the 2D Young's modulus and Poisson ratio.

    mu = Y / (2 (1 + nu)), lam = Y nu / (1 - nu^2).

    Parameters
    ----------
    Y : float
        2D Young's modulus.
    nu : float
        2D Poisson ratio, -1 < nu < 1.

    Returns
    -------
    mu, lam : float
        Shear modulus and first Lame constant.
    """
    Y = float(Y)
    nu = float(nu)
    if not (-1.0 < nu < 1.0):
        raise ValueError("lame_from_young: 2D Poisson ratio must satisfy -1 < nu < 1")
    return Y / (2.0 * (1.0 + nu)), Y * nu / (1.0 - nu * nu)


def p_wave_speed(Y: float, nu: float, rho_area: float) -> float:
    """2D P-wave speed sqrt((lambda + 2 mu)/rho_A) = sqrt(Y / (rho_A (1 - nu^2))).

    Parameters
    ----------
    Y : float
        2D Young's modulus.
    nu : float
        2D Poisson ratio.
    rho_area : float
        Mass per unit area of the lattice (sum of disc masses / area; for
        discs of density rho and packing fraction phi, rho_A = rho phi).

    Returns
    -------
    float
        The P-wave speed.
    """
    if rho_area <= 0:
        raise ValueError("p_wave_speed: rho_area (mass per unit area) must be > 0")
    mu, lam = lame_from_young(Y, nu)
    return float(np.sqrt((lam + 2.0 * mu) / rho_area))


def _scalar(a):
    a = np.asarray(a)
    return float(a) if a.ndim == 0 else a


def _fmt(a):
    a = np.asarray(a)
    return f"{float(a):g}" if a.ndim == 0 else np.array2string(a)
