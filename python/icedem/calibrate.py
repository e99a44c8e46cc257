"""Calibration of the beam stiffnesses ks, kb to a target Young's modulus and
Poisson ratio measured on the real (non-affine) lattice (doc/model.md section 7).

Eq. 8 assumes affine strain; a random lattice is softer and has a higher nu.
``calibrate`` starts from Eq. 8 inverted and corrects ks, kb with the
measured moduli until both are within ``tol`` of the target.

The update uses the structure of the problem: the measured moduli are
homogeneous of degree one in (ks, kb), so nu depends only on t = kb/ks and
log Y = log ks + g(t).  Each iteration measures (Y, nu) once and
- moves t by a secant step on nu(t) (the first step uses Eq. 8's slope
  d nu/dt = -8/(3 + 2t)^2),
- sets ks so that log Y hits the target, with g(t_new) predicted from the
  measured g(t) plus the change of g between t and t_new (secant when two
  measurements exist, Eq. 8 otherwise).
"""

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .moduli import NU_MAX, beams_from_moduli

__all__ = ["calibrate", "Calibration", "save_calibration", "CalibrationError"]


class CalibrationError(RuntimeError):
    pass


@dataclass
class Calibration:
    ks: float
    kb: float
    target_Y: float
    target_nu: float
    Y: float              # measured with the final ks, kb
    nu: float
    rho_b: float
    iterations: int
    converged: bool
    history: list = field(default_factory=list)   # (ks, kb, Y, nu) per measurement

    @property
    def softening(self):
        """Y measured / Y of Eq. 8 at the Eq. 8 starting point (first
        measurement): how much softer the lattice is than Eq. 8."""
        return self.history[0][2] / self.target_Y


def _nu8(t):
    return (1.0 - 2.0 * t) / (3.0 + 2.0 * t)


def _dnu8(t):
    return -8.0 / (3.0 + 2.0 * t) ** 2


def _g8(t, rho_b):
    return math.log(rho_b * (1.0 + 2.0 * t) / (3.0 + 2.0 * t))


def _measured(m):
    if isinstance(m, dict):
        return float(m["Y"]), float(m["nu"])
    Y, nu = m[0], m[1]
    return float(Y), float(nu)


def _within(Y, nu, tY, tnu, tol, nu_floor):
    return abs(Y / tY - 1.0) <= tol and abs(nu - tnu) <= tol * max(abs(tnu), nu_floor)


def calibrate(target_Y, target_nu, measure, rho_b, tol=0.02, max_iter=8, nu_floor=0.05,
              log=None):
    """Find ks, kb whose MEASURED moduli are within tol of the target.

    target_Y, target_nu: 2D Young's modulus and Poisson ratio wanted.
    measure(ks, kb): runs the lattice test and returns (Y, nu) or a dict with
    keys "Y", "nu" (e.g. a closure over ``icedem.elastic.measure_moduli``).
    rho_b: beams per unit area of the lattice (for the Eq. 8 start).
    tol: relative tolerance on Y and on nu (nu: relative to
    max(|target_nu|, nu_floor), so a target nu near 0 keeps a sensible
    absolute tolerance).  log: optional callable(str) for progress.

    Returns a Calibration; raises CalibrationError when the target nu is
    above what the lattice reaches with kb = 0, or when it does not converge
    within max_iter measurements.
    """
    if target_Y <= 0:
        raise ValueError("calibrate: target_Y must be > 0")
    if target_nu > NU_MAX:
        raise ValueError(f"calibrate: target_nu = {target_nu} > 1/3 cannot be reached by a "
                         "beam lattice (Eq. 8 needs kb >= 0; a real lattice reaches a little "
                         "more, but start below 1/3)")
    ks, kb = beams_from_moduli(target_Y, target_nu, rho_b)
    ks, kb = float(ks), float(kb)
    hist = []
    prev = None
    for it in range(1, max_iter + 1):
        Y, nu = _measured(measure(ks, kb))
        hist.append((ks, kb, Y, nu))
        if log:
            log(f"calibrate: iteration {it}: ks = {ks:.10g} kb = {kb:.10g} -> Y = {Y:.10g} "
                f"({Y / target_Y - 1:+.4%}), nu = {nu:.10g} (target {target_nu:g})")
        if _within(Y, nu, target_Y, target_nu, tol, nu_floor):
            return Calibration(ks, kb, target_Y, target_nu, Y, nu, rho_b, it, True, hist)
        t = kb / ks
        g = math.log(Y / ks)
        if prev is not None and abs(t - prev[0]) > 1e-12 * max(t, 1.0):
            tp, nup, gp = prev
            dnu = (nu - nup) / (t - tp)
            dg = (g - gp) / (t - tp)
        else:
            dnu, dg = _dnu8(t), None
        if not dnu < 0:
            dnu = _dnu8(t)  # nu(t) decreases; guard against a noisy secant
        t_new = t + (target_nu - nu) / dnu
        if t_new < 0.0:
            if t == 0.0:
                raise CalibrationError(
                    f"calibrate: target nu = {target_nu} is above the lattice's nu = {nu:.6g} "
                    "at kb = 0; this lattice cannot be that incompressible")
            t_new = 0.0
        g_new = g + (dg * (t_new - t) if dg is not None else _g8(t_new, rho_b) - _g8(t, rho_b))
        prev = (t, nu, g)
        ks = target_Y / math.exp(g_new)
        kb = t_new * ks
    raise CalibrationError(f"calibrate: no convergence within {max_iter} measurements; "
                           f"last Y = {hist[-1][2]:g}, nu = {hist[-1][3]:g}")


def save_calibration(cal, json_path=None, include_path=None, bond_type=1, smu=0.0, bmu=0.0,
                     ecrit=1.0e300, comment=""):
    """Write the calibrated coefficients: a JSON file (everything in the
    Calibration) and/or a LAMMPS include file with the line
    ``bond_coeff T ks kb s_mu b_mu E_c`` (read it with ``include FILE``)."""
    if json_path is not None:
        d = asdict(cal)
        d["bond_coeff"] = [bond_type, cal.ks, cal.kb, smu, bmu, ecrit]
        Path(json_path).write_text(json.dumps(d, indent=2) + "\n")
    if include_path is not None:
        lines = [f"# ICEDEM calibrated beam coefficients {comment}".rstrip(),
                 f"# target Y = {cal.target_Y!r} nu = {cal.target_nu!r}; measured Y = {cal.Y!r} "
                 f"nu = {cal.nu!r} after {cal.iterations} measurements; rho_b = {cal.rho_b!r}",
                 f"bond_coeff {bond_type} {cal.ks!r} {cal.kb!r} {float(smu)!r} {float(bmu)!r} "
                 f"{float(ecrit)!r}"]
        Path(include_path).write_text("\n".join(lines) + "\n")
