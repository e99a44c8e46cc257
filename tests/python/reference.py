"""Independent numpy reference of the ICEDEM beam (doc/model.md §2) and integrator (§5).

Written on purpose unlike the C++ kernel (src/ICEDEM/icedem_kernel.h), so that a
shared mistake is unlikely:

- rotations are plain angles, not unit complex numbers; the beam direction is
  alpha = atan2(dy, dx) and the end rotations are
  theta_k = wrap(phi_k - alpha - beta_k), wrapped with np.mod into [-pi, pi);
- beta_k = phi_k - alpha is recorded when the beam is created (the stress-free
  reference of its first evaluation), together with l0 = |d|;
- forces and torques follow from the energy E and the Rayleigh dissipation
  function R by the chain rule over the generalised coordinates (l, alpha, theta_k):
      E = 1/2 ks eps^2 + 1/2 kb (theta_1^2 + theta_2^2),     eps = (l - l0)/l0
      R = 1/2 s_mu ldot^2 + 1/2 b_mu (thetadot_1^2 + thetadot_2^2)
      force on x_j  = -(dE/dl + dR/dldot) grad_j l - (dE/dalpha + dR/dalphadot) grad_j alpha
      torque on k   = -(dE/dtheta_k + dR/dthetadot_k)
  with grad_2 l = rhat, grad_2 alpha = shat / l (and the negatives for disc 1),
  dtheta_k/dalpha = -1.  The lateral damping couple of doc/model.md §2 is the alpha
  part of R; everything is vectorised over beams with np.add.at.
- pairs are evaluated in tag order: disc 1 of a beam is the one with the lower ID.

Discs: m = pi rho r^2, I = m r^2 / 2 (unit depth).
Integrators (doc/model.md §5, as fix icedem/nve does them step by step):
- symplectic Euler: v += dt F/m, x += dt v, w += dt T/I, phi += dt w, then new forces
  from the new (x, v, phi, w);
- velocity Verlet: half kick, drift, forces from (x_new, v_half, phi_new, w_half)
  (the velocities that exist when LAMMPS computes forces), half kick.
"""

from dataclasses import dataclass

import numpy as np


def wrap(a):
    """Angle(s) wrapped into [-pi, pi)."""
    return np.mod(np.asarray(a, float) + np.pi, 2.0 * np.pi) - np.pi


def wrap_angle(a):
    """Angle(s) wrapped into (-pi, pi] via the complex exponential (cross-check of wrap)."""
    return np.angle(np.exp(1j * np.asarray(a, float)))


def disc_mass(radius, rho):
    return np.pi * rho * np.asarray(radius, float) ** 2


def disc_inertia(radius, rho):
    r = np.asarray(radius, float)
    return 0.5 * disc_mass(r, rho) * r ** 2


@dataclass
class Beams:
    """Beams between discs i[k] < j[k] (0-based indices in ID order) and their reference."""
    i: np.ndarray
    j: np.ndarray
    l0: np.ndarray
    beta1: np.ndarray
    beta2: np.ndarray
    ks: float
    kb: float
    smu: float = 0.0
    bmu: float = 0.0


def make_beams(x, phi, pairs, ks, kb, smu=0.0, bmu=0.0):
    """Stress-free beams for the configuration (x, phi); pairs are 0-based (any order)."""
    pairs = np.asarray(pairs, int).reshape(-1, 2)
    i = pairs.min(axis=1)  # lower ID is disc 1
    j = pairs.max(axis=1)
    x = np.asarray(x, float)
    phi = np.asarray(phi, float)
    d = x[j] - x[i]
    alpha = np.arctan2(d[:, 1], d[:, 0])
    return Beams(i=i, j=j, l0=np.hypot(d[:, 0], d[:, 1]), beta1=phi[i] - alpha,
                 beta2=phi[j] - alpha, ks=float(ks), kb=float(kb), smu=float(smu),
                 bmu=float(bmu))


def beam_state(beams, x, phi):
    """Per-beam l, eps, alpha, theta1, theta2."""
    d = x[beams.j] - x[beams.i]
    l = np.hypot(d[:, 0], d[:, 1])
    alpha = np.arctan2(d[:, 1], d[:, 0])
    eps = (l - beams.l0) / beams.l0
    th1 = wrap(phi[beams.i] - alpha - beams.beta1)
    th2 = wrap(phi[beams.j] - alpha - beams.beta2)
    return l, eps, alpha, th1, th2


def beam_energy(beams, x, phi):
    """Total elastic energy of all beams (Eq. 1)."""
    _, eps, _, th1, th2 = beam_state(beams, np.asarray(x, float), np.asarray(phi, float))
    return float(np.sum(0.5 * beams.ks * eps ** 2 + 0.5 * beams.kb * (th1 ** 2 + th2 ** 2)))


def beam_forces(beams, x, v, phi, omega, damping=True):
    """Forces (N, 2), torques (N,) and elastic energy of all beams."""
    x = np.asarray(x, float)
    v = np.asarray(v, float)
    phi = np.asarray(phi, float)
    omega = np.asarray(omega, float)
    n = len(x)
    l, eps, alpha, th1, th2 = beam_state(beams, x, phi)
    d = x[beams.j] - x[beams.i]
    rhat = np.stack([np.cos(alpha), np.sin(alpha)], axis=1)
    shat = np.stack([-np.sin(alpha), np.cos(alpha)], axis=1)

    dE_dl = beams.ks * eps / beams.l0
    dE_dth1 = beams.kb * th1
    dE_dth2 = beams.kb * th2
    dE_dalpha = -(dE_dth1 + dE_dth2)  # dtheta_k / dalpha = -1
    dR_dldot = np.zeros_like(l)
    dR_dthd1 = np.zeros_like(l)
    dR_dthd2 = np.zeros_like(l)
    if damping and (beams.smu != 0.0 or beams.bmu != 0.0):
        dv = v[beams.j] - v[beams.i]
        ldot = np.sum(rhat * dv, axis=1)
        alphadot = np.sum(shat * dv, axis=1) / l
        dR_dldot = beams.smu * ldot
        dR_dthd1 = beams.bmu * (omega[beams.i] - alphadot)
        dR_dthd2 = beams.bmu * (omega[beams.j] - alphadot)
    dR_dalphadot = -(dR_dthd1 + dR_dthd2)

    gl = dE_dl + dR_dldot          # generalised force conjugate to l (with sign)
    ga = dE_dalpha + dR_dalphadot  # ... to alpha
    # grad_2 l = rhat, grad_2 alpha = shat / l; disc 1 gets the negatives
    f2 = -(gl[:, None] * rhat) - (ga / l)[:, None] * shat
    forces = np.zeros((n, 2))
    np.add.at(forces, beams.j, f2)
    np.add.at(forces, beams.i, -f2)
    torques = np.zeros(n)
    np.add.at(torques, beams.i, -(dE_dth1 + dR_dthd1))
    np.add.at(torques, beams.j, -(dE_dth2 + dR_dthd2))
    energy = float(np.sum(0.5 * beams.ks * eps ** 2 + 0.5 * beams.kb * (th1 ** 2 + th2 ** 2)))
    return forces, torques, energy


@dataclass
class State:
    x: np.ndarray      # (N, 2)
    v: np.ndarray      # (N, 2)
    phi: np.ndarray    # (N,)
    omega: np.ndarray  # (N,)

    def copy(self):
        return State(self.x.copy(), self.v.copy(), self.phi.copy(), self.omega.copy())


def integrate(beams, state, radius, rho, dt, nsteps, scheme="euler", damping=True,
              every=None):
    """Integrate nsteps; returns the final State (and a list of states every `every` steps)."""
    m = disc_mass(radius, rho)
    inertia = disc_inertia(radius, rho)
    s = state.copy()
    f, t, _ = beam_forces(beams, s.x, s.v, s.phi, s.omega, damping)
    history = []
    for step in range(1, nsteps + 1):
        if scheme == "euler":
            s.v = s.v + dt * f / m[:, None]
            s.x = s.x + dt * s.v
            s.omega = s.omega + dt * t / inertia
            s.phi = s.phi + dt * s.omega
            f, t, _ = beam_forces(beams, s.x, s.v, s.phi, s.omega, damping)
        elif scheme == "verlet":
            h = 0.5 * dt
            s.v = s.v + h * f / m[:, None]
            s.omega = s.omega + h * t / inertia
            s.x = s.x + dt * s.v
            s.phi = s.phi + dt * s.omega
            f, t, _ = beam_forces(beams, s.x, s.v, s.phi, s.omega, damping)
            s.v = s.v + h * f / m[:, None]
            s.omega = s.omega + h * t / inertia
        else:
            raise ValueError(scheme)
        if every and step % every == 0:
            history.append(s.copy())
    return (s, history) if every else s


def kinetic_energy(radius, rho, v, omega):
    m = disc_mass(radius, rho)
    return float(0.5 * np.sum(m * np.sum(np.asarray(v) ** 2, axis=1))
                 + 0.5 * np.sum(disc_inertia(radius, rho) * np.asarray(omega) ** 2))


def linear_momentum(radius, rho, v):
    return np.sum(disc_mass(radius, rho)[:, None] * np.asarray(v, float), axis=0)


def angular_momentum(radius, rho, x, v, omega):
    """z angular momentum about the origin: sum m (x vy - y vx) + I omega."""
    m = disc_mass(radius, rho)
    x = np.asarray(x, float)
    v = np.asarray(v, float)
    orbital = m * (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0])
    return float(np.sum(orbital) + np.sum(disc_inertia(radius, rho) * np.asarray(omega)))
