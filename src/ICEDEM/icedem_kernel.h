/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   The beam and contact force laws of the model (doc/model.md §2, §4),
   free of any LAMMPS type, so that the bond, pair and wall styles share one
   implementation and the C++ unit tests can check it on its own.

   Conventions
   - A beam joins disc a (lower atom ID) and disc b (higher atom ID);
     d = x_b - x_a, dv = v_b - v_a.  Evaluating in this order makes every
     rank that holds a copy of the beam do bit-identical arithmetic.
   - Disc rotations are unit complex numbers z = (cos phi, sin phi), so end
     rotations need one atan2 per end and no angle wrapping (fmod).
   - The returned force is the force on disc a; disc b gets its negative.
------------------------------------------------------------------------- */

#ifndef ICEDEM_KERNEL_H
#define ICEDEM_KERNEL_H

#include <Eigen/Core>
#include <cmath>

namespace ICEDEM {

// functions of the beam block kernel are inlined into each SIMD version of
// their caller (a call would run the baseline build); GCC and Clang honour it
#if defined(__GNUC__)
#define ICEDEM_INLINE inline __attribute__((always_inline))
#else
#define ICEDEM_INLINE inline
#endif

// a function compiled for AVX-512 and AVX2 (+FMA) besides the baseline; the
// loader picks the best one the CPU has (GCC function multi-versioning), so a
// plugin built on one machine runs on any x86-64 (-ffp-contract=off: every
// version does the same arithmetic).  Other compilers get the plain build.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__ELF__) && \
    !defined(ICEDEM_NO_CLONES)
#define ICEDEM_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define ICEDEM_CLONES
#endif

using Vec2 = Eigen::Matrix<double, 2, 1, Eigen::DontAlign>;

// ---- unit complex numbers as rotations -----------------------------------

inline Vec2 cmul(const Vec2 &p, const Vec2 &q)
{
  return Vec2(p.x() * q.x() - p.y() * q.y(), p.x() * q.y() + p.y() * q.x());
}
inline Vec2 cconj(const Vec2 &p) { return Vec2(p.x(), -p.y()); }

// rotation about z stored as quaternion (qw, 0, 0, qz) = (cos phi/2, 0, 0, sin phi/2)
inline Vec2 rot_from_quat(double qw, double qz) { return Vec2(qw * qw - qz * qz, 2.0 * qw * qz); }
inline Vec2 rot_from_angle(double phi) { return Vec2(std::cos(phi), std::sin(phi)); }

// ---- beam (Eqs. 1-4) -------------------------------------------------------

struct BeamCoeff {
  double ks;     // axial stiffness (energy)
  double kb;     // bending stiffness (energy)
  double smu;    // axial damping
  double bmu;    // bending damping
};

// Reference state of one beam, fixed when it is created.  It is stored as the
// per-beam history in this layout: l0, then e^{-i beta_a} and e^{-i beta_b}.
enum BeamRefIndex { REF_L0 = 0, REF_UA_C, REF_UA_S, REF_UB_C, REF_UB_S, REF_SIZE };

struct BeamResult {
  Vec2 fa;          // force on disc a (disc b: -fa)
  double ta, tb;    // torques (z) on discs a and b
  double energy;    // elastic energy, Eq. 1
  double eps;       // axial strain
  double tha, thb;  // end rotations theta_a, theta_b in (-pi, pi]
};

// Stress-free reference for the current configuration: l0 = |d|, theta = 0.
// Returns false for a beam of zero length (no direction, no reference).
inline bool beam_reference(const Vec2 &d, const Vec2 &za, const Vec2 &zb, double *ref)
{
  const double l = d.norm();
  if (!(l > 0.0)) return false;
  const Vec2 r = d / l;    // e^{i alpha}
  // theta_k = phi_k - alpha - beta_k = 0  =>  e^{-i beta_k} = e^{-i phi_k} e^{i alpha}
  const Vec2 ua = cmul(cconj(za), r);
  const Vec2 ub = cmul(cconj(zb), r);
  ref[REF_L0] = l;
  ref[REF_UA_C] = ua.x();
  ref[REF_UA_S] = ua.y();
  ref[REF_UB_C] = ub.x();
  ref[REF_UB_S] = ub.y();
  return true;
}

// arg(c + i s) in (-pi, pi] of a unit complex number.  Beams in ice turn
// little, so small angles take a branch-free series instead of a libm call:
// for c > 0, |s| < 1/8 and |c + i s| = 1, arg = asin(s) = sum_k a_k s^(2k+1)
// with a_k = binom(2k, k) / (4^k (2k + 1)); the terms up to k = 9 leave a
// remainder below 2e-19 relative (under one ulp).  Anything else -> atan2.
// The polynomial p(z) = a_1 + a_2 z + ... + a_9 z^8 is evaluated in Estrin's
// scheme (pairs, then powers z^2, z^4, z^8), which has a dependency chain of
// about 5 multiply/add steps instead of Horner's 16: in the beam loop this
// chain was the longest one.  All terms are positive (no cancellation), so p
// keeps a relative rounding error of a few ulp, and since s z p <= 0.003 s
// that adds < 1e-18 relative to the result: the final rounding of s + s z p
// dominates, as with Horner (kernel test Rotation.UnitArgSeriesMatchesAtan2).
// unit_arg_series() is the series with its range as a mask (no branch: the
// SIMD beam block takes it for every beam and flags the ones outside).
ICEDEM_INLINE double unit_arg_series(double c, double s, bool &valid)
{
  const double z = s * s;
  valid = (c > 0.0) & (z < 0.015625) & (std::fabs(c * c + z - 1.0) < 1.0e-12);
  const double z2 = z * z, z4 = z2 * z2;
  const double p01 = 0x1.5555555555555p-3 + 0x1.3333333333333p-4 * z;    // a_1 = 1/6, a_2
  const double p23 = 0x1.6db6db6db6db7p-5 + 0x1.f1c71c71c71c7p-6 * z;    // a_3, a_4
  const double p45 = 0x1.6e8ba2e8ba2e9p-6 + 0x1.1c4ec4ec4ec4fp-6 * z;    // a_5, a_6
  const double p67 = 0x1.c99999999999ap-7 + 0x1.7a87878787878p-7 * z;    // a_7, a_8
  const double p03 = p01 + z2 * p23;
  const double p47 = p45 + z2 * p67;
  const double p = p03 + z4 * (p47 + z4 * 0x1.3fde50d79435ep-7);    // a_9
  return s + s * z * p;
}

inline double unit_arg(double c, double s)
{
  bool valid;
  const double a = unit_arg_series(c, s, valid);
  return valid ? a : std::atan2(s, c);
}

// end rotation theta = arg(z e^{-i alpha} e^{-i beta}) in (-pi, pi]
inline double end_rotation(const Vec2 &z, const Vec2 &rconj, double uc, double us)
{
  const Vec2 p = cmul(z, rconj);
  return unit_arg(p.x() * uc - p.y() * us, p.x() * us + p.y() * uc);
}

// Forces, torques and energy of one beam.  DAMP = false skips the damping
// terms entirely (a scene without damping pays nothing for them).
//   f_a = (ks eps / l0 + smu ldot) r - ((kb (th_a + th_b) + bmu (thd_a + thd_b)) / l) s
//   t_k = -kb th_k - bmu thd_k,   thd_k = omega_k - alphadot
template <bool DAMP>
inline void beam_force(const BeamCoeff &c, const double *ref, const Vec2 &d, const Vec2 &dv,
                       const Vec2 &za, const Vec2 &zb, double wa, double wb, BeamResult &out)
{
  const double rsq = d.squaredNorm();
  const double l = std::sqrt(rsq);
  const double inv_l = 1.0 / l;
  const Vec2 r = d * inv_l;
  const Vec2 s(-r.y(), r.x());
  const Vec2 rconj(r.x(), -r.y());
  const double l0 = ref[REF_L0];

  const double eps = (l - l0) / l0;
  const double tha = end_rotation(za, rconj, ref[REF_UA_C], ref[REF_UA_S]);
  const double thb = end_rotation(zb, rconj, ref[REF_UB_C], ref[REF_UB_S]);

  double fr = c.ks * eps / l0;
  double ft = c.kb * (tha + thb);
  double ta = -c.kb * tha;
  double tb = -c.kb * thb;
  if (DAMP) {
    const double ldot = r.dot(dv);
    const double adot = (d.x() * dv.y() - d.y() * dv.x()) / rsq;
    const double tda = wa - adot;
    const double tdb = wb - adot;
    fr += c.smu * ldot;
    ft += c.bmu * (tda + tdb);
    ta -= c.bmu * tda;
    tb -= c.bmu * tdb;
  }
  out.fa = fr * r - (ft * inv_l) * s;
  out.ta = ta;
  out.tb = tb;
  out.eps = eps;
  out.tha = tha;
  out.thb = thb;
  out.energy = 0.5 * c.ks * eps * eps + 0.5 * c.kb * (tha * tha + thb * thb);
}

// ---- the breaking measure (doc/model.md §3) ------------------------------------
//
// The quantity compared with a beam's threshold, by criterion: elastic energy
// (Eq. 1), axial strain, the largest tensile fibre stress of a beam of width
// l0 and unit depth, (ks eps + 6 kb max|theta|) / l0^2, or |strain| (no
// breaking: the blow-up limit).  The 0 * energy terms make a non-finite end
// rotation fail the test (measure <= threshold) under every criterion.

enum BreakMeasure { MEASURE_NONE = 0, MEASURE_ENERGY, MEASURE_STRAIN, MEASURE_STRESS };

template <int CRIT>
ICEDEM_INLINE double break_measure(double energy, double eps, double tha, double thb, double ks,
                            double kb, double l0)
{
  if (CRIT == MEASURE_ENERGY) return energy;
  if (CRIT == MEASURE_STRAIN) return eps + 0.0 * energy;
  if (CRIT == MEASURE_STRESS) {
    const double ta = std::fabs(tha), tb = std::fabs(thb);
    const double th = (ta > tb) ? ta : tb;
    return (ks * eps + 6.0 * kb * th) / (l0 * l0) + 0.0 * energy;
  }
  return std::fabs(eps) + 0.0 * energy;
}

// ---- the beam law for a block of beams (vectorisable) ----------------------
//
// The same arithmetic as beam_force() and break_measure(), for BEAM_BLOCK
// beams held as separate arrays (structure of arrays), so that the compiler
// evaluates several beams per SIMD instruction.  The small-angle series of
// unit_arg() is taken for every beam without a branch.  slow[k] != 0 marks a
// beam that needs the caller's attention: the series does not hold (an end
// rotation beyond ~7 deg, a non-unit rotation, a non-finite value) or the
// beam is beyond its threshold thr[k]; the caller evaluates such a beam again
// with beam_force() (which falls back to atan2) and decides.  Where
// slow[k] == 0 the outputs equal beam_force()'s bit for bit, provided the
// compiler does not contract multiply-adds (-ffp-contract=off, set by
// CMakeLists.txt): then a beam gives the same forces in any SIMD lane, in
// the scalar fall-back and on every rank (kernel tests BeamBlock.*).

constexpr int BEAM_BLOCK = 64;


struct alignas(64) BeamBlockIn {
  double dx[BEAM_BLOCK], dy[BEAM_BLOCK], dvx[BEAM_BLOCK], dvy[BEAM_BLOCK];
  double zac[BEAM_BLOCK], zas[BEAM_BLOCK], zbc[BEAM_BLOCK], zbs[BEAM_BLOCK];
  double wa[BEAM_BLOCK], wb[BEAM_BLOCK];
  double l0[BEAM_BLOCK], uac[BEAM_BLOCK], uas[BEAM_BLOCK], ubc[BEAM_BLOCK], ubs[BEAM_BLOCK];
  double ks[BEAM_BLOCK], kb[BEAM_BLOCK], smu[BEAM_BLOCK], bmu[BEAM_BLOCK], thr[BEAM_BLOCK];

  // entry k as a harmless beam (unit length, unstrained): pads a short block
  void pad(int k)
  {
    dx[k] = l0[k] = zac[k] = zbc[k] = uac[k] = ubc[k] = thr[k] = 1.0;
    dy[k] = dvx[k] = dvy[k] = zas[k] = zbs[k] = wa[k] = wb[k] = uas[k] = ubs[k] = 0.0;
    ks[k] = kb[k] = smu[k] = bmu[k] = 0.0;
  }
};

struct alignas(64) BeamBlockOut {
  double fx[BEAM_BLOCK], fy[BEAM_BLOCK], ta[BEAM_BLOCK], tb[BEAM_BLOCK];
  double eps[BEAM_BLOCK], tha[BEAM_BLOCK], thb[BEAM_BLOCK], energy[BEAM_BLOCK];
  double slow[BEAM_BLOCK];
};

template <bool DAMP, int CRIT>
ICEDEM_INLINE void beam_block(const BeamBlockIn &__restrict in, BeamBlockOut &__restrict out)
{
#if defined(__GNUC__)
#pragma GCC ivdep
#endif
  for (int k = 0; k < BEAM_BLOCK; k++) {
    const double dx = in.dx[k], dy = in.dy[k];
    const double rsq = dx * dx + dy * dy;
    const double l = std::sqrt(rsq);
    const double inv_l = 1.0 / l;
    const double rx = dx * inv_l, ry = dy * inv_l;
    const double l0 = in.l0[k];
    const double eps = (l - l0) / l0;
    // p = z e^{-i alpha}, then arg(p e^{-i beta}); rconj = (rx, -ry)
    const double pac = in.zac[k] * rx + in.zas[k] * ry;
    const double pas = in.zas[k] * rx - in.zac[k] * ry;
    const double pbc = in.zbc[k] * rx + in.zbs[k] * ry;
    const double pbs = in.zbs[k] * rx - in.zbc[k] * ry;
    bool va, vb;
    const double tha = unit_arg_series(pac * in.uac[k] - pas * in.uas[k],
                                       pac * in.uas[k] + pas * in.uac[k], va);
    const double thb = unit_arg_series(pbc * in.ubc[k] - pbs * in.ubs[k],
                                       pbc * in.ubs[k] + pbs * in.ubc[k], vb);
    const double ksk = in.ks[k], kbk = in.kb[k];
    double fr = ksk * eps / l0;
    double ft = kbk * (tha + thb);
    double ta = -kbk * tha;
    double tb = -kbk * thb;
    if (DAMP) {
      const double dvx = in.dvx[k], dvy = in.dvy[k];
      const double ldot = rx * dvx + ry * dvy;
      const double adot = (dx * dvy - dy * dvx) / rsq;
      const double tda = in.wa[k] - adot;
      const double tdb = in.wb[k] - adot;
      fr += in.smu[k] * ldot;
      ft += in.bmu[k] * (tda + tdb);
      ta -= in.bmu[k] * tda;
      tb -= in.bmu[k] * tdb;
    }
    const double fl = ft * inv_l;
    const double energy = 0.5 * ksk * eps * eps + 0.5 * kbk * (tha * tha + thb * thb);
    const double measure = break_measure<CRIT>(energy, eps, tha, thb, ksk, kbk, l0);
    // s = (-ry, rx): fa = fr r - fl s
    out.fx[k] = fr * rx + fl * ry;
    out.fy[k] = fr * ry - fl * rx;
    out.ta[k] = ta;
    out.tb[k] = tb;
    out.eps[k] = eps;
    out.tha[k] = tha;
    out.thb[k] = thb;
    out.energy[k] = energy;
    out.slow[k] = (va & vb & (measure <= in.thr[k])) ? 0.0 : 1.0;
  }
}

// ---- creep (doc/model.md §3): probability of an event in a check interval ------
//
// p = 1 - exp(-x) for an event rate nu over a time dt, x = nu dt >= 0.  Creep
// rates are small per check (x << 1), so small x take the series
// x (1 - x/2 + x^2/6 - x^3/24), whose remainder x^4/120 relative is below
// 1.4e-17 (under one ulp) for x < 2e-4; anything else calls expm1.
inline double event_probability(double x)
{
  if (x < 2.0e-4) return x * (1.0 - x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0))));
  return -std::expm1(-x);
}

// ---- contact (doc/model.md §4): the repulsive part of the beam law ------------

struct ContactCoeff {
  double ks;     // same axial stiffness as the beam
  double gamma;  // normal damping, like Eq. 3
};

// Overlap force between discs of summed radius R (l0 = R).  Returns false if
// they do not touch.  fa is the force on disc a; energy = 1/2 ks eps^2.
inline bool contact_force(const ContactCoeff &c, double R, const Vec2 &d, const Vec2 &dv, Vec2 &fa,
                          double &energy)
{
  const double rsq = d.squaredNorm();
  if (rsq >= R * R || !(rsq > 0.0)) return false;
  const double l = std::sqrt(rsq);
  const Vec2 r = d / l;
  const double eps = (l - R) / R;
  const double fr = c.ks * eps / R + c.gamma * r.dot(dv);
  fa = fr * r;
  energy = 0.5 * c.ks * eps * eps;
  return true;
}

// ---- tangential Coulomb friction (doc/model.md §4, an option) -----------------
//
// Spring-slider of Cundall & Strack in 2D.  The tangent of a contact is
// s = r rotated by +90 deg (r = unit vector from disc a to disc b), so the
// tangential spring elongation is one scalar xi along s that turns with the
// contact and needs no rotation of the history.  With contact-point lever
// arms ra, rb (the disc radii) the tangential slip velocity of b relative to
// a at the contact is
//     vt = dv . s - (wa ra + wb rb).
// Each step xi += vt dt; trial force on a along s: ft = kt xi + gt vt; if
// |ft| > mu fn the contact slides: ft = mu fn sign(ft) and xi is reset so the
// spring holds that force (xi = (ft - gt vt) / kt).  Disc a gets ft s and
// torque ra ft, disc b gets -ft s and torque rb ft.  Returns ft; slip_work is
// the energy dissipated in this step by slider and damper, defined by the
// discrete balance  slip_work = ft vt dt - (1/2 kt xi_new^2 - 1/2 kt xi_old^2)
// (work of ft on the relative motion minus the spring energy change), so
// that spring energy + dissipated work account exactly for that work.
// With dt = 0 (a repeated evaluation) a force within 1e-12 relative of the
// cap counts as capped (see below).

struct FrictionCoeff {
  double mu;    // Coulomb coefficient
  double kt;    // tangential spring stiffness (force / length)
  double gt;    // tangential viscous damping (force / velocity), 0 = none
};

inline double friction_force(const FrictionCoeff &c, double fn, double vt, double dt, double &xi,
                             double &slip_work)
{
  const double xi_old = xi;
  xi += vt * dt;
  double ft = c.kt * xi + c.gt * vt;
  const double fmax = c.mu * (fn > 0.0 ? fn : 0.0);
  // dt = 0: the repeat of the last evaluation (setup of a run, after a run
  // or a restart at that step).  A slider capped then holds
  // xi = (fs - gt vt) / kt, and kt xi + gt vt comes back within rounding of
  // fs: take it as capped, so the repeat gives the force of that step.
  const double lim = (dt == 0.0) ? fmax * (1.0 - 1.0e-12) : fmax;
  if (std::fabs(ft) > lim) {
    const double fs = std::copysign(fmax, ft);
    xi = (fs - c.gt * vt) / c.kt;
    ft = fs;
  }
  slip_work = ft * vt * dt - 0.5 * c.kt * (xi - xi_old) * (xi + xi_old);
  return ft;
}

}    // namespace ICEDEM

#endif
