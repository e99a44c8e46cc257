/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   Unit tests of the beam and contact force laws in icedem_kernel.h on
   their own (no LAMMPS).  Reference: doc/model.md §2 and §4.

   Energy of a beam: E = 1/2 ks eps^2 + 1/2 kb (th_a^2 + th_b^2) with
   eps = (l - l0)/l0 and th_k = phi_k - alpha - beta_k.  Everything below is
   checked against that energy (finite differences) or against closed forms
   for simple motions, never against the kernel's own intermediate values.

   Random cases use a fixed-seed std::mt19937, so a failure reproduces.
------------------------------------------------------------------------- */

#include "icedem_kernel.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

using ICEDEM::BeamCoeff;
using ICEDEM::BeamResult;
using ICEDEM::ContactCoeff;
using ICEDEM::Vec2;

namespace {

constexpr double PI = 3.14159265358979323846;

double cross(const Vec2 &a, const Vec2 &b) { return a.x() * b.y() - a.y() * b.x(); }
Vec2 rotate(const Vec2 &v, double q)
{
  const double c = std::cos(q), s = std::sin(q);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}
Vec2 perp(const Vec2 &v) { return Vec2(-v.y(), v.x()); }
// the representative of angle t in (-pi, pi]
double wrap(double t)
{
  double w = std::remainder(t, 2.0 * PI);
  if (w <= -PI) w += 2.0 * PI;
  return w;
}

// state of the two discs of one beam
struct Pair {
  Vec2 xa, xb, va, vb;
  double phia, phib, wa, wb;
};

struct Rng {
  std::mt19937 gen;
  explicit Rng(unsigned seed) : gen(seed) {}
  double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); }
  Vec2 vec(double lo, double hi) { return Vec2(uni(lo, hi), uni(lo, hi)); }
  BeamCoeff coeff()
  {
    return {uni(1.0, 10.0), uni(0.1, 5.0), uni(0.1, 2.0), uni(0.1, 2.0)};
  }
  // a reference configuration: any position, length 0.5..2.5, any angles
  Pair reference()
  {
    Pair p;
    p.xa = vec(-5.0, 5.0);
    p.xb = p.xa + rotate(Vec2(uni(0.5, 2.5), 0.0), uni(-PI, PI));
    p.phia = uni(-PI, PI);
    p.phib = uni(-PI, PI);
    p.va = p.vb = Vec2(0.0, 0.0);
    p.wa = p.wb = 0.0;
    return p;
  }
  // a deformed state of that reference: strain up to 10 %, beam axis turned
  // up to 0.4 rad, discs turned up to 0.8 rad (by default), so |theta| < 1.2
  // < pi stays away from the wrap; random velocities and spins
  Pair deform(const Pair &ref, double axis_turn = 0.4, double disc_turn = 0.8)
  {
    Pair p = ref;
    const Vec2 d0 = ref.xb - ref.xa;
    const Vec2 shift = vec(-1.0, 1.0);
    p.xa = ref.xa + shift;
    p.xb = p.xa + rotate(d0 * (1.0 + uni(-0.1, 0.1)), uni(-axis_turn, axis_turn));
    p.phia = ref.phia + uni(-disc_turn, disc_turn);
    p.phib = ref.phib + uni(-disc_turn, disc_turn);
    p.va = vec(-1.0, 1.0);
    p.vb = vec(-1.0, 1.0);
    p.wa = uni(-2.0, 2.0);
    p.wb = uni(-2.0, 2.0);
    return p;
  }
};

using Ref = std::array<double, ICEDEM::REF_SIZE>;

Ref make_ref(const Pair &p)
{
  Ref ref{};
  const bool ok = ICEDEM::beam_reference(p.xb - p.xa, ICEDEM::rot_from_angle(p.phia),
                                         ICEDEM::rot_from_angle(p.phib), ref.data());
  EXPECT_TRUE(ok);
  return ref;
}

template <bool DAMP> BeamResult eval(const BeamCoeff &c, const Ref &ref, const Pair &p)
{
  BeamResult r;
  ICEDEM::beam_force<DAMP>(c, ref.data(), p.xb - p.xa, p.vb - p.va,
                           ICEDEM::rot_from_angle(p.phia), ICEDEM::rot_from_angle(p.phib), p.wa,
                           p.wb, r);
  return r;
}

double energy(const BeamCoeff &c, const Ref &ref, const Pair &p)
{
  return eval<false>(c, ref, p).energy;
}

constexpr int NRANDOM = 500;

}    // namespace

// ---- reference state ------------------------------------------------------

TEST(BeamReference, StressFreeForRandomConfigurations)
{
  Rng rng(1);
  for (int n = 0; n < NRANDOM; n++) {
    const BeamCoeff c = rng.coeff();
    Pair p = rng.reference();
    const Ref ref = make_ref(p);
    const double l = (p.xb - p.xa).norm();
    EXPECT_DOUBLE_EQ(ref[ICEDEM::REF_L0], l);
    // e^{-i beta} are unit complex numbers
    EXPECT_NEAR(std::hypot(ref[ICEDEM::REF_UA_C], ref[ICEDEM::REF_UA_S]), 1.0, 1e-14);
    EXPECT_NEAR(std::hypot(ref[ICEDEM::REF_UB_C], ref[ICEDEM::REF_UB_S]), 1.0, 1e-14);

    // with zero velocities both variants see the same stress-free state;
    // scales: force ~ (ks + kb)/l, torque ~ kb, energy ~ ks + kb; round-off
    // in theta (one atan2 of a product of unit numbers) is a few 1e-16
    const BeamResult r0 = eval<false>(c, ref, p);
    const BeamResult r1 = eval<true>(c, ref, p);
    for (const BeamResult &r : {r0, r1}) {
      EXPECT_NEAR(r.eps, 0.0, 1e-15);
      EXPECT_NEAR(r.tha, 0.0, 1e-14);
      EXPECT_NEAR(r.thb, 0.0, 1e-14);
      EXPECT_NEAR(r.fa.norm(), 0.0, 1e-13 * (c.ks + c.kb) / l);
      EXPECT_NEAR(r.ta, 0.0, 1e-13 * c.kb);
      EXPECT_NEAR(r.tb, 0.0, 1e-13 * c.kb);
      EXPECT_NEAR(r.energy, 0.0, 1e-26 * (c.ks + c.kb));
    }

    // the same reference after a rigid translation and rotation of the pair
    // (discs turned with the axis): still stress-free
    const double q = rng.uni(-PI, PI);
    const Vec2 t = rng.vec(-3.0, 3.0);
    Pair m = p;
    m.xa = rotate(p.xa, q) + t;
    m.xb = rotate(p.xb, q) + t;
    m.phia += q;
    m.phib += q;
    const BeamResult rm = eval<false>(c, ref, m);
    EXPECT_NEAR(rm.eps, 0.0, 1e-14);
    EXPECT_NEAR(rm.tha, 0.0, 1e-13);
    EXPECT_NEAR(rm.thb, 0.0, 1e-13);
    EXPECT_NEAR(rm.fa.norm(), 0.0, 1e-12 * (c.ks + c.kb) / l);
    EXPECT_NEAR(rm.ta, 0.0, 1e-12 * c.kb);
    EXPECT_NEAR(rm.tb, 0.0, 1e-12 * c.kb);
  }
}

TEST(BeamReference, ZeroLengthHasNoReference)
{
  Ref ref;
  ref.fill(-7.0);
  EXPECT_FALSE(ICEDEM::beam_reference(Vec2(0.0, 0.0), ICEDEM::rot_from_angle(0.3),
                                      ICEDEM::rot_from_angle(-1.0), ref.data()));
  EXPECT_DOUBLE_EQ(ref[ICEDEM::REF_L0], -7.0);    // untouched
  // a very short beam still gets one
  EXPECT_TRUE(ICEDEM::beam_reference(Vec2(0.0, 1e-100), ICEDEM::rot_from_angle(0.3),
                                     ICEDEM::rot_from_angle(-1.0), ref.data()));
  EXPECT_DOUBLE_EQ(ref[ICEDEM::REF_L0], 1e-100);
}

// ---- rotations as unit complex numbers ------------------------------------

TEST(Rotation, QuaternionAndAngleAgree)
{
  Rng rng(2);
  for (int n = 0; n < NRANDOM; n++) {
    // unwrapped angles, as fix icedem/nve accumulates them
    const double phi = rng.uni(-1000.0, 1000.0);
    const Vec2 z = ICEDEM::rot_from_angle(phi);
    const Vec2 zq = ICEDEM::rot_from_quat(std::cos(0.5 * phi), std::sin(0.5 * phi));
    // q and -q are the same rotation
    const Vec2 zm = ICEDEM::rot_from_quat(-std::cos(0.5 * phi), -std::sin(0.5 * phi));
    EXPECT_NEAR((z - zq).norm(), 0.0, 1e-12);
    EXPECT_NEAR((z - zm).norm(), 0.0, 1e-12);
    EXPECT_NEAR(z.norm(), 1.0, 1e-15);
    // composition adds angles
    const double psi = rng.uni(-PI, PI);
    const Vec2 zz = ICEDEM::cmul(z, ICEDEM::rot_from_angle(psi));
    EXPECT_NEAR((zz - ICEDEM::rot_from_angle(phi + psi)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((ICEDEM::cmul(z, ICEDEM::cconj(z)) - Vec2(1.0, 0.0)).norm(), 0.0, 1e-15);
  }
}

// ---- closed forms -----------------------------------------------------------

TEST(BeamForce, AxialStretchGivesKsEpsOverL0AlongR)
{
  Rng rng(3);
  for (int n = 0; n < 200; n++) {
    const BeamCoeff c = rng.coeff();
    const Pair p0 = rng.reference();
    const Ref ref = make_ref(p0);
    const double l0 = ref[ICEDEM::REF_L0];
    const Vec2 r = (p0.xb - p0.xa) / l0;
    const double eps = rng.uni(-0.2, 0.2);
    Pair p = p0;
    p.xb = p.xa + (1.0 + eps) * l0 * r;    // stretch along the axis, no turn
    const BeamResult res = eval<false>(c, ref, p);
    const double f = c.ks * eps / l0;
    EXPECT_NEAR(res.eps, eps, 1e-13);
    // force on a along +r (pulled towards b) when stretched
    EXPECT_NEAR(res.fa.dot(r), f, 1e-12 * c.ks / l0);
    EXPECT_NEAR(cross(r, res.fa), 0.0, 1e-12 * (c.ks + c.kb) / l0);
    EXPECT_NEAR(res.ta, 0.0, 1e-12 * c.kb);
    EXPECT_NEAR(res.tb, 0.0, 1e-12 * c.kb);
    EXPECT_NEAR(res.energy, 0.5 * c.ks * eps * eps, 1e-12 * c.ks * eps * eps + 1e-25);
    if (eps > 0.01) {
      EXPECT_GT(res.fa.dot(r), 0.0);
    }
    if (eps < -0.01) {
      EXPECT_LT(res.fa.dot(r), 0.0);
    }
  }
}

TEST(BeamForce, PureEndRotationGivesTorqueAndLateralForce)
{
  Rng rng(4);
  for (int n = 0; n < 200; n++) {
    const BeamCoeff c = rng.coeff();
    const Pair p0 = rng.reference();
    const Ref ref = make_ref(p0);
    const double l = ref[ICEDEM::REF_L0];
    const Vec2 r = (p0.xb - p0.xa) / l, s = perp(r);
    const double th = rng.uni(-3.0, 3.0);

    // turn disc a only
    Pair p = p0;
    p.phia += th;
    BeamResult res = eval<false>(c, ref, p);
    EXPECT_NEAR(res.tha, th, 1e-12);
    EXPECT_NEAR(res.thb, 0.0, 1e-12);
    EXPECT_NEAR(res.ta, -c.kb * th, 1e-12 * c.kb);
    EXPECT_NEAR(res.tb, 0.0, 1e-12 * c.kb);
    // lateral force kb theta / l: -s on a, +s on b (b gets -fa)
    EXPECT_NEAR(res.fa.dot(s), -c.kb * th / l, 1e-12 * c.kb / l);
    EXPECT_NEAR(res.fa.dot(r), 0.0, 1e-12 * c.ks / l);
    EXPECT_NEAR(res.energy, 0.5 * c.kb * th * th, 1e-12 * c.kb);

    // turn disc b only
    p = p0;
    p.phib += th;
    res = eval<false>(c, ref, p);
    EXPECT_NEAR(res.tha, 0.0, 1e-12);
    EXPECT_NEAR(res.thb, th, 1e-12);
    EXPECT_NEAR(res.ta, 0.0, 1e-12 * c.kb);
    EXPECT_NEAR(res.tb, -c.kb * th, 1e-12 * c.kb);
    EXPECT_NEAR((-res.fa).dot(s), c.kb * th / l, 1e-12 * c.kb / l);
    EXPECT_NEAR(res.fa.dot(r), 0.0, 1e-12 * c.ks / l);

    // equal turns of both (a "C" bend): torques add up in the lateral force
    p = p0;
    p.phia += th;
    p.phib += th;
    res = eval<false>(c, ref, p);
    EXPECT_NEAR(res.fa.dot(s), -2.0 * c.kb * th / l, 2e-12 * c.kb / l);
    // opposite turns (an "S" bend): no lateral force
    p.phib = p0.phib - th;
    res = eval<false>(c, ref, p);
    EXPECT_NEAR(res.fa.norm(), 0.0, 1e-12 * (c.ks + c.kb) / l);
    EXPECT_NEAR(res.ta, -c.kb * th, 1e-12 * c.kb);
    EXPECT_NEAR(res.tb, c.kb * th, 1e-12 * c.kb);
  }
}

TEST(BeamForce, TurningTheAxisIsMinusEndRotation)
{
  // move b sideways so the axis turns by dalpha, discs fixed: th_a = th_b = -dalpha
  Rng rng(5);
  for (int n = 0; n < 200; n++) {
    const BeamCoeff c = rng.coeff();
    const Pair p0 = rng.reference();
    const Ref ref = make_ref(p0);
    const double da = rng.uni(-1.0, 1.0);
    Pair p = p0;
    p.xb = p.xa + rotate(p0.xb - p0.xa, da);
    const BeamResult res = eval<false>(c, ref, p);
    EXPECT_NEAR(res.tha, -da, 1e-12);
    EXPECT_NEAR(res.thb, -da, 1e-12);
    EXPECT_NEAR(res.eps, 0.0, 1e-13);
    EXPECT_NEAR(res.ta, c.kb * da, 1e-12 * c.kb);
    EXPECT_NEAR(res.tb, c.kb * da, 1e-12 * c.kb);
  }
}

// ---- forces are the gradient of the energy ---------------------------------

TEST(BeamForce, ForcesAndTorquesAreMinusEnergyGradient)
{
  Rng rng(6);
  const double h = 1e-5;
  for (int n = 0; n < NRANDOM; n++) {
    const BeamCoeff c = rng.coeff();
    const Pair p0 = rng.reference();
    const Ref ref = make_ref(p0);
    const Pair p = rng.deform(p0);
    const BeamResult res = eval<false>(c, ref, p);

    // central differences of E in the 6 coordinates (x_a, y_a, x_b, y_b, phi_a, phi_b)
    double g[6];
    for (int k = 0; k < 6; k++) {
      Pair pp = p, pm = p;
      switch (k) {
        case 0: pp.xa.x() += h; pm.xa.x() -= h; break;
        case 1: pp.xa.y() += h; pm.xa.y() -= h; break;
        case 2: pp.xb.x() += h; pm.xb.x() -= h; break;
        case 3: pp.xb.y() += h; pm.xb.y() -= h; break;
        case 4: pp.phia += h; pm.phia -= h; break;
        case 5: pp.phib += h; pm.phib -= h; break;
      }
      g[k] = -(energy(c, ref, pp) - energy(c, ref, pm)) / (2.0 * h);
    }
    const double kern[6] = {res.fa.x(), res.fa.y(), -res.fa.x(), -res.fa.y(), res.ta, res.tb};
    // relative to the size of the generalised force of this configuration
    // (truncation error ~ h^2 = 1e-10, round-off ~ 1e-16 E / h ~ 1e-11)
    double scale = 0.0;
    for (double v : kern) scale += v * v;
    scale = std::sqrt(scale);
    ASSERT_GT(scale, 1e-6);
    for (int k = 0; k < 6; k++) EXPECT_NEAR(kern[k], g[k], 1e-6 * scale) << "coordinate " << k;

    // and the energy itself is Eq. 1 of the strain and end rotations that
    // follow from the geometry
    const Vec2 d = p.xb - p.xa, d0 = p0.xb - p0.xa;
    const double l0 = d0.norm();
    const double eps = (d.norm() - l0) / l0;
    const double dalpha = std::atan2(cross(d0, d), d0.dot(d));
    const double tha = wrap((p.phia - p0.phia) - dalpha);
    const double thb = wrap((p.phib - p0.phib) - dalpha);
    EXPECT_NEAR(res.eps, eps, 1e-13);
    EXPECT_NEAR(res.tha, tha, 1e-12);
    EXPECT_NEAR(res.thb, thb, 1e-12);
    const double e = 0.5 * c.ks * eps * eps + 0.5 * c.kb * (tha * tha + thb * thb);
    EXPECT_NEAR(res.energy, e, 1e-11 * (c.ks + c.kb));
  }
}

// ---- conservation laws --------------------------------------------------------

TEST(BeamForce, NewtonThirdLawAndAngularMomentumWithDamping)
{
  Rng rng(7);
  for (int n = 0; n < NRANDOM; n++) {
    const BeamCoeff c = rng.coeff();
    const Pair p0 = rng.reference();
    const Ref ref = make_ref(p0);
    const Pair p = rng.deform(p0);
    for (int damp = 0; damp < 2; damp++) {
      const BeamResult res = damp ? eval<true>(c, ref, p) : eval<false>(c, ref, p);
      const Vec2 fa = res.fa, fb = -res.fa;    // force on b, as the bond style applies it
      // total torque about the origin: x_a x f_a + x_b x f_b + t_a + t_b
      const double ltot = cross(p.xa, fa) + cross(p.xb, fb) + res.ta + res.tb;
      const double lrel = cross(p.xb - p.xa, fb) + res.ta + res.tb;
      const double scale =
          std::fabs(res.ta) + std::fabs(res.tb) + (p.xa.norm() + p.xb.norm()) * fa.norm();
      ASSERT_GT(scale, 0.0);
      EXPECT_NEAR(ltot, 0.0, 1e-13 * scale) << "damp " << damp;
      EXPECT_NEAR(lrel, 0.0, 1e-13 * scale) << "damp " << damp;
    }
  }
}

TEST(BeamForce, DampingPowerIsNegativeAndMatchesDissipation)
{
  Rng rng(8);
  for (int n = 0; n < NRANDOM; n++) {
    const BeamCoeff c = rng.coeff();
    const Pair p0 = rng.reference();
    const Ref ref = make_ref(p0);
    const Pair p = rng.deform(p0);
    const BeamResult el = eval<false>(c, ref, p);
    const BeamResult all = eval<true>(c, ref, p);

    // rates from the geometry: ldot = d/dt |d|, alphadot = d/dt atan2(d)
    const Vec2 d = p.xb - p.xa, dv = p.vb - p.va;
    const double dt = 1e-6;
    const Vec2 dp = d + dt * dv, dm = d - dt * dv;
    const double ldot = (dp.norm() - dm.norm()) / (2.0 * dt);
    const double adot = std::atan2(cross(dm, dp), dm.dot(dp)) / (2.0 * dt);
    const double tda = p.wa - adot, tdb = p.wb - adot;
    const double dissipation = -c.smu * ldot * ldot - c.bmu * (tda * tda + tdb * tdb);

    auto power = [&](const BeamResult &r) {
      return r.fa.dot(p.va) - r.fa.dot(p.vb) + r.ta * p.wa + r.tb * p.wb;
    };
    const double pdamp = power(all) - power(el);
    const double scale = c.smu * ldot * ldot + c.bmu * (tda * tda + tdb * tdb) +
        std::fabs(power(el)) + 1e-300;
    EXPECT_LE(pdamp, 1e-12 * scale);
    EXPECT_NEAR(pdamp, dissipation, 1e-8 * scale);    // ~ dt^2 of the rates

    // the elastic part is conservative: its power is -dE/dt along the motion
    Pair pp = p, pm = p;
    pp.xa += dt * p.va; pp.xb += dt * p.vb; pp.phia += dt * p.wa; pp.phib += dt * p.wb;
    pm.xa -= dt * p.va; pm.xb -= dt * p.vb; pm.phia -= dt * p.wa; pm.phib -= dt * p.wb;
    const double dEdt = (energy(c, ref, pp) - energy(c, ref, pm)) / (2.0 * dt);
    EXPECT_NEAR(power(el), -dEdt, 1e-7 * (std::fabs(dEdt) + (c.ks + c.kb) * 1e-3));
  }
}

TEST(BeamForce, DampingVanishesForRigidMotion)
{
  // translation plus rigid rotation at rate W: ldot = 0 and th_k dot = 0
  Rng rng(9);
  for (int n = 0; n < 200; n++) {
    const BeamCoeff c = rng.coeff();
    const Pair p0 = rng.reference();
    const Ref ref = make_ref(p0);
    Pair p = rng.deform(p0);
    const double W = rng.uni(-3.0, 3.0);
    const Vec2 vc = rng.vec(-2.0, 2.0), xc = rng.vec(-2.0, 2.0);
    p.va = vc + W * perp(p.xa - xc);
    p.vb = vc + W * perp(p.xb - xc);
    p.wa = p.wb = W;
    const BeamResult el = eval<false>(c, ref, p);
    const BeamResult all = eval<true>(c, ref, p);
    const double l = (p.xb - p.xa).norm();
    EXPECT_NEAR((all.fa - el.fa).norm(), 0.0, 1e-12 * (c.smu + c.bmu / l) * (std::fabs(W) + 1));
    EXPECT_NEAR(all.ta - el.ta, 0.0, 1e-12 * c.bmu * (std::fabs(W) + 1));
    EXPECT_NEAR(all.tb - el.tb, 0.0, 1e-12 * c.bmu * (std::fabs(W) + 1));
  }
}

TEST(BeamForce, AxialAndBendingDampingClosedForms)
{
  Rng rng(10);
  for (int n = 0; n < 200; n++) {
    const BeamCoeff c = rng.coeff();
    const Pair p0 = rng.reference();
    const Ref ref = make_ref(p0);
    const double l = ref[ICEDEM::REF_L0];
    const Vec2 r = (p0.xb - p0.xa) / l, s = perp(r);

    // b separates along the axis at rate u: f_a = smu u r (drag towards b)
    Pair p = p0;
    const double u = rng.uni(-2.0, 2.0);
    p.vb = p.va + u * r;
    BeamResult res = eval<true>(c, ref, p);
    EXPECT_NEAR(res.fa.dot(r), c.smu * u, 1e-12 * c.smu * 2.0);
    EXPECT_NEAR(res.fa.dot(s), 0.0, 1e-12 * (c.smu + c.bmu / l) * 2.0);
    EXPECT_NEAR(res.ta, 0.0, 1e-12 * c.bmu);

    // disc a spins at w, nothing else moves: t_a = -bmu w, lateral bmu w / l
    p = p0;
    const double w = rng.uni(-2.0, 2.0);
    p.wa = w;
    res = eval<true>(c, ref, p);
    EXPECT_NEAR(res.ta, -c.bmu * w, 1e-12 * c.bmu * 2.0);
    EXPECT_NEAR(res.tb, 0.0, 1e-12 * c.bmu * 2.0);
    EXPECT_NEAR(res.fa.dot(s), -c.bmu * w / l, 1e-12 * c.bmu / l * 2.0);
    EXPECT_NEAR(res.fa.dot(r), 0.0, 1e-12 * c.smu * 2.0);
  }
}

// ---- symmetry ----------------------------------------------------------------

TEST(BeamForce, InvariantUnderGlobalRotation)
{
  Rng rng(11);
  for (int n = 0; n < NRANDOM; n++) {
    const BeamCoeff c = rng.coeff();
    const Pair p0 = rng.reference();
    const Pair p = rng.deform(p0);
    const double q = rng.uni(-PI, PI);
    const Vec2 t = rng.vec(-10.0, 10.0);
    // rotate the whole history: reference and current state, velocities too
    auto turn = [&](const Pair &x) {
      Pair y = x;
      y.xa = rotate(x.xa, q) + t;
      y.xb = rotate(x.xb, q) + t;
      y.va = rotate(x.va, q);
      y.vb = rotate(x.vb, q);
      y.phia = x.phia + q;
      y.phib = x.phib + q;
      return y;
    };
    const Ref ref = make_ref(p0);
    const Ref refq = make_ref(turn(p0));
    // e^{-i beta_k} = e^{-i (phi_k - alpha)} does not change under rotation
    for (int k = 0; k < ICEDEM::REF_SIZE; k++) EXPECT_NEAR(ref[k], refq[k], 1e-13) << k;

    const BeamResult r = eval<true>(c, ref, p);
    const BeamResult rq = eval<true>(c, refq, turn(p));
    const double fs = r.fa.norm() + 1e-12;
    EXPECT_NEAR((rq.fa - rotate(r.fa, q)).norm(), 0.0, 1e-11 * fs);
    EXPECT_NEAR(rq.ta, r.ta, 1e-11 * (std::fabs(r.ta) + 1.0));
    EXPECT_NEAR(rq.tb, r.tb, 1e-11 * (std::fabs(r.tb) + 1.0));
    EXPECT_NEAR(rq.energy, r.energy, 1e-11 * (r.energy + 1e-3));
    EXPECT_NEAR(rq.eps, r.eps, 1e-12);
    EXPECT_NEAR(rq.tha, r.tha, 1e-11);
    EXPECT_NEAR(rq.thb, r.thb, 1e-11);
  }
}

TEST(BeamForce, EndRotationWrapsIntoMinusPiPi)
{
  Rng rng(12);
  const BeamCoeff c{2.0, 3.0, 0.0, 0.0};
  for (int n = 0; n < 200; n++) {
    const Pair p0 = rng.reference();
    const Ref ref = make_ref(p0);
    // turns close to +-pi and beyond, plus whole extra turns of phi
    const double dth[] = {PI - 1e-6, -PI + 1e-6, PI + 1e-6, -PI - 1e-6, PI + 0.3, -PI - 0.3,
                          2.0 * PI - 0.1, 3.0 * PI + 0.2};
    for (double th : dth) {
      const int turns = static_cast<int>(rng.uni(-5.0, 5.0));
      Pair p = p0;
      p.phia += th + 2.0 * PI * turns;
      const BeamResult res = eval<false>(c, ref, p);
      const double want = wrap(th);
      EXPECT_GT(res.tha, -PI);
      EXPECT_LE(res.tha, PI);
      EXPECT_NEAR(res.tha, want, 1e-9) << "turn " << th;
      EXPECT_NEAR(res.ta, -c.kb * want, 1e-9 * c.kb);
      EXPECT_NEAR(res.energy, 0.5 * c.kb * want * want, 1e-8 * c.kb);
      EXPECT_NEAR(res.thb, 0.0, 1e-12);
    }
  }
  // just either side of pi: the energy is continuous, the torque flips sign
  const Pair p0 = rng.reference();
  const Ref ref = make_ref(p0);
  Pair pl = p0, pr = p0;
  pl.phia += PI - 1e-7;
  pr.phia += PI + 1e-7;
  const BeamResult rl = eval<false>(c, ref, pl), rr = eval<false>(c, ref, pr);
  EXPECT_NEAR(rl.energy, rr.energy, 1e-5);
  EXPECT_NEAR(rl.ta, -c.kb * PI, 1e-6);
  EXPECT_NEAR(rr.ta, c.kb * PI, 1e-6);
}

TEST(BeamForce, NoDampVariantEqualsDampWithZeroCoefficients)
{
  Rng rng(13);
  for (int n = 0; n < NRANDOM; n++) {
    BeamCoeff c = rng.coeff();
    const Pair p0 = rng.reference();
    const Ref ref = make_ref(p0);
    const Pair p = rng.deform(p0);
    // DAMP = false ignores velocities even with nonzero coefficients
    const BeamResult r0 = eval<false>(c, ref, p);
    Pair still = p;
    still.va = still.vb = Vec2(0.0, 0.0);
    still.wa = still.wb = 0.0;
    const BeamResult rs = eval<true>(c, ref, still);
    c.smu = c.bmu = 0.0;
    const BeamResult r1 = eval<true>(c, ref, p);
    for (const BeamResult &r : {r1, rs}) {
      EXPECT_DOUBLE_EQ(r.fa.x(), r0.fa.x());
      EXPECT_DOUBLE_EQ(r.fa.y(), r0.fa.y());
      EXPECT_DOUBLE_EQ(r.ta, r0.ta);
      EXPECT_DOUBLE_EQ(r.tb, r0.tb);
      EXPECT_DOUBLE_EQ(r.energy, r0.energy);
      EXPECT_DOUBLE_EQ(r.eps, r0.eps);
      EXPECT_DOUBLE_EQ(r.tha, r0.tha);
      EXPECT_DOUBLE_EQ(r.thb, r0.thb);
    }
    // and the damped result really differs when the coefficients are on
    const BeamResult rd = eval<true>(rng.coeff(), ref, p);
    EXPECT_GT((rd.fa - r0.fa).norm() + std::fabs(rd.ta - r0.ta), 1e-6);
  }
}

// ---- contact ------------------------------------------------------------------

TEST(Contact, NoForceAtOrBeyondTouching)
{
  Rng rng(14);
  const ContactCoeff c{5.0, 0.7};
  for (int n = 0; n < 200; n++) {
    const double R = rng.uni(0.5, 3.0);
    const Vec2 r = rotate(Vec2(1.0, 0.0), rng.uni(-PI, PI));
    const Vec2 dv = rng.vec(-1.0, 1.0);
    Vec2 fa(123.0, 456.0);
    double e = -1.0;
    EXPECT_FALSE(ICEDEM::contact_force(c, R, R * r * (1.0 + rng.uni(0.0, 1.0)), dv, fa, e));
    EXPECT_FALSE(ICEDEM::contact_force(c, R, Vec2(2.0 * R, 0.0), dv, fa, e));
    EXPECT_FALSE(ICEDEM::contact_force(c, R, Vec2(R, 0.0), dv, fa, e));    // exactly touching
    EXPECT_FALSE(ICEDEM::contact_force(c, R, Vec2(0.0, 0.0), dv, fa, e));  // coincident
    // just inside: touching, tiny repulsion
    Vec2 f;
    ASSERT_TRUE(ICEDEM::contact_force({5.0, 0.0}, R, Vec2(R * (1.0 - 1e-9), 0.0), dv, f, e));
    EXPECT_LT(f.x(), 0.0);
    EXPECT_NEAR(f.x(), -5.0 * 1e-9 / R, 1e-15);
  }
}

TEST(Contact, RepulsionEnergyAndDampingSign)
{
  Rng rng(15);
  for (int n = 0; n < NRANDOM; n++) {
    const double ks = rng.uni(1.0, 10.0), gamma = rng.uni(0.1, 2.0);
    const double R = rng.uni(0.5, 3.0);
    const double eps = -rng.uni(1e-3, 0.3);
    const Vec2 r = rotate(Vec2(1.0, 0.0), rng.uni(-PI, PI));
    const Vec2 d = R * (1.0 + eps) * r;
    Vec2 f0, f;
    double e0, e;
    ASSERT_TRUE(ICEDEM::contact_force({ks, 0.0}, R, d, Vec2(0.0, 0.0), f0, e0));
    // f_a = ks eps / R r, pointing from b to a (repulsive)
    EXPECT_NEAR((f0 - ks * eps / R * r).norm(), 0.0, 1e-12 * ks / R);
    EXPECT_LT(f0.dot(r), 0.0);
    EXPECT_NEAR(e0, 0.5 * ks * eps * eps, 1e-12 * ks * eps * eps);

    // force = -dE/dx_a by central differences
    const double h = 1e-6 * R;
    for (int k = 0; k < 2; k++) {
      Vec2 dp = d, dm = d;
      dp[k] -= h;    // x_a + h  =>  d - h
      dm[k] += h;
      Vec2 ft;
      double ep, em;
      ASSERT_TRUE(ICEDEM::contact_force({ks, 0.0}, R, dp, Vec2(0.0, 0.0), ft, ep));
      ASSERT_TRUE(ICEDEM::contact_force({ks, 0.0}, R, dm, Vec2(0.0, 0.0), ft, em));
      EXPECT_NEAR(f0[k], -(ep - em) / (2.0 * h), 1e-6 * f0.norm());
    }

    // damping: approaching discs (ldot < 0) push apart harder, separating
    // ones less; the damping force never does positive work
    const Vec2 dv = rng.vec(-1.0, 1.0);
    ASSERT_TRUE(ICEDEM::contact_force({ks, gamma}, R, d, dv, f, e));
    const double ldot = r.dot(dv);
    EXPECT_NEAR((f - f0 - gamma * ldot * r).norm(), 0.0, 1e-12 * (ks / R + gamma));
    EXPECT_DOUBLE_EQ(e, e0);
    if (ldot < 0.0) {
      EXPECT_LT(f.dot(r), f0.dot(r));
    }
    if (ldot > 0.0) {
      EXPECT_GT(f.dot(r), f0.dot(r));
    }
    const double pdamp = -(f - f0).dot(dv);    // f.v_a + (-f).v_b
    EXPECT_LE(pdamp, 1e-14);
    EXPECT_NEAR(pdamp, -gamma * ldot * ldot, 1e-12 * (gamma + 1.0));
  }
}

TEST(Contact, IsTheRepulsivePartOfTheBeamLaw)
{
  // a compressed beam of l0 = R with no turn has the same axial force
  Rng rng(16);
  for (int n = 0; n < 200; n++) {
    const double ks = rng.uni(1.0, 10.0), R = rng.uni(0.5, 3.0), gamma = rng.uni(0.0, 2.0);
    const Vec2 r = rotate(Vec2(1.0, 0.0), rng.uni(-PI, PI));
    Ref ref{};
    ASSERT_TRUE(ICEDEM::beam_reference(R * r, Vec2(1.0, 0.0), Vec2(1.0, 0.0), ref.data()));
    const Vec2 d = R * (1.0 - rng.uni(1e-3, 0.3)) * r;
    const Vec2 dv = rng.uni(-1.0, 1.0) * r;    // axial motion only
    BeamResult b;
    ICEDEM::beam_force<true>({ks, 1.0, gamma, 0.0}, ref.data(), d, dv, Vec2(1.0, 0.0),
                             Vec2(1.0, 0.0), 0.0, 0.0, b);
    Vec2 f;
    double e;
    ASSERT_TRUE(ICEDEM::contact_force({ks, gamma}, R, d, dv, f, e));
    EXPECT_NEAR((f - b.fa).norm(), 0.0, 1e-12 * (ks / R + gamma));
    EXPECT_NEAR(e, b.energy, 1e-12 * ks);
  }
}

// The small-angle series of unit_arg() equals atan2 to round-off on its whole
// range (|theta| < asin(1/8)), and large or non-unit arguments go to atan2.
TEST(Rotation, UnitArgSeriesMatchesAtan2)
{
  std::mt19937 gen(4242);
  std::uniform_real_distribution<double> u(-0.1254, 0.1254);
  double worst = 0.0;
  for (int k = 0; k < 200000; k++) {
    const double th = u(gen);
    const double c = std::cos(th), s = std::sin(th);
    const double ref = std::atan2(s, c);
    const double err = std::fabs(ICEDEM::unit_arg(c, s) - ref);
    worst = std::max(worst, err / std::max(std::fabs(ref), 1e-300));
  }
  EXPECT_LT(worst, 4.0e-16);
  EXPECT_DOUBLE_EQ(ICEDEM::unit_arg(1.0, 0.0), 0.0);
  // outside the series' range: exactly atan2
  for (double th : {0.2, -0.7, 2.5, -3.1, M_PI}) {
    const double c = std::cos(th), s = std::sin(th);
    EXPECT_EQ(ICEDEM::unit_arg(c, s), std::atan2(s, c));
  }
  // a non-unit vector is not a rotation the series may assume
  EXPECT_EQ(ICEDEM::unit_arg(0.5, 0.05), std::atan2(0.05, 0.5));
}

// Estrin evaluation of the series (shorter dependency chain than Horner): still
// within one ulp of glibc atan2 over the whole series range, and odd in s.
TEST(Rotation, UnitArgSeriesWithinOneUlp)
{
  std::mt19937 gen(777);
  std::uniform_real_distribution<double> u(-0.1254, 0.1254);
  int over = 0;
  for (int k = 0; k < 200000; k++) {
    const double th = (k % 4 == 0) ? u(gen) * 1e-4 : u(gen);
    const double c = std::cos(th), s = std::sin(th);
    const double ref = std::atan2(s, c);
    const double got = ICEDEM::unit_arg(c, s);
    const double ulp = std::nextafter(std::fabs(ref), INFINITY) - std::fabs(ref);
    if (std::fabs(got - ref) > ulp) over++;
    EXPECT_EQ(ICEDEM::unit_arg(c, -s), -got);
  }
  EXPECT_EQ(over, 0);
}

// ---- tangential friction (friction_force) ------------------------------------------
// Spring-slider law, written out here: xi_trial = xi + vt dt, ft = kt xi_trial +
// gt vt; if |ft| > mu max(fn, 0): ft = mu fn sign(ft), xi = (ft - gt vt) / kt.
// slip_work = ft vt dt - (1/2 kt xi_new^2 - 1/2 kt xi_old^2).

TEST(Friction, StickIsSpringPlusDashpotAndAdvancesXi)
{
  const ICEDEM::FrictionCoeff c{0.5, 200.0, 3.0};
  const double fn = 10.0, vt = 0.02, dt = 1e-3;
  double xi = 1e-3, w = -1.0;
  const double ft = ICEDEM::friction_force(c, fn, vt, dt, xi, w);
  EXPECT_DOUBLE_EQ(xi, 1e-3 + 0.02e-3);
  EXPECT_NEAR(ft, 200.0 * 1.02e-3 + 3.0 * 0.02, 1e-15);
  EXPECT_LT(std::fabs(ft), c.mu * fn);    // really sticking: 0.264 < 5
  // discrete balance; with gt the damper dissipates gt vt^2 dt plus O(dt^2)
  EXPECT_NEAR(w, ft * vt * dt - 0.5 * c.kt * (xi * xi - 1e-6), 1e-18);
  EXPECT_GT(w, 0.0);
}

TEST(Friction, SlipIsCappedAtMuFnWithSignAndXiReset)
{
  const ICEDEM::FrictionCoeff c{0.3, 1000.0, 2.0};
  const double fn = 4.0, dt = 1e-3;
  for (double sgn : {1.0, -1.0}) {
    const double vt = sgn * 0.5;
    double xi = sgn * 1.1e-3, w = 0.0;    // trial 1000 * 1.6e-3 + 1 = 2.6 > 1.2
    const double ft = ICEDEM::friction_force(c, fn, vt, dt, xi, w);
    EXPECT_DOUBLE_EQ(ft, sgn * 0.3 * 4.0);
    EXPECT_NEAR(c.kt * xi + c.gt * vt, ft, 1e-14);
    EXPECT_NEAR(xi, sgn * (1.2 - 1.0) / 1000.0, 1e-17);
    EXPECT_NEAR(w, ft * vt * dt - 0.5 * c.kt * (xi * xi - 1.1e-3 * 1.1e-3), 1e-17);
    EXPECT_GT(w, 0.0);
  }
}

TEST(Friction, NoNormalLoadNoTangentialForce)
{
  const ICEDEM::FrictionCoeff c{0.5, 100.0, 1.0};
  for (double fn : {0.0, -3.0}) {
    double xi = 2e-3, w = -1.0;
    const double ft = ICEDEM::friction_force(c, fn, 0.7, 1e-3, xi, w);
    EXPECT_EQ(ft, 0.0);
    EXPECT_NEAR(xi, -0.7 / 100.0, 1e-17);    // spring reset to hold kt xi + gt vt = 0
    // the spring energy it held is released as dissipation
    EXPECT_NEAR(w, 0.5 * 100.0 * (4e-6 - xi * xi), 1e-15);
  }
  // mu = 0: frictionless, same
  double xi = 1e-3, w = 0.0;
  EXPECT_EQ(ICEDEM::friction_force({0.0, 50.0, 0.0}, 5.0, 0.3, 1e-3, xi, w), 0.0);
  EXPECT_EQ(xi, 0.0);
  EXPECT_NEAR(w, 0.5 * 50.0 * 1e-6, 1e-18);
}

// gt = 0: the spring-slider dissipates, never creates, energy step by step, in
// stick (w = 1/2 kt (vt dt)^2 > 0, the first-order rule's own dissipation) and in
// slip; over a random history the summed slip work plus the final spring energy
// is the summed ft vt dt to round-off.
TEST(Friction, SlipWorkIsNonNegativeAndBalancesWithoutDamper)
{
  std::mt19937 gen(77);
  std::uniform_real_distribution<double> uv(-1.0, 1.0), uf(-2.0, 10.0);
  const ICEDEM::FrictionCoeff c{0.4, 500.0, 0.0};
  const double dt = 1e-3;
  double xi = 0.0, work = 0.0, diss = 0.0;
  int nstick = 0, nslip = 0;
  for (int k = 0; k < 20000; k++) {
    const double vt = uv(gen) * (k % 7 == 0 ? 5.0 : 0.05);
    const double fn = uf(gen);
    const double xi_old = xi;
    double w;
    const double ft = ICEDEM::friction_force(c, fn, vt, dt, xi, w);
    EXPECT_GE(w, 0.0) << "step " << k;
    EXPECT_NEAR(w, ft * vt * dt - 0.5 * c.kt * (xi * xi - xi_old * xi_old), 1e-15);
    EXPECT_LE(std::fabs(ft), c.mu * std::max(fn, 0.0) * (1 + 1e-15));
    if (std::fabs(ft) < c.mu * fn * (1 - 1e-12)) {
      nstick++;
      EXPECT_NEAR(w, 0.5 * c.kt * vt * vt * dt * dt, 1e-15);
    } else {
      nslip++;
    }
    work += ft * vt * dt;
    diss += w;
  }
  EXPECT_GT(nstick, 1000);
  EXPECT_GT(nslip, 1000);
  EXPECT_NEAR(diss + 0.5 * c.kt * xi * xi, work, 1e-12 * std::max(1.0, std::fabs(work)));
}

// ---- the block (SIMD) form of the beam law ---------------------------------

namespace {
// a random beam (Rng::reference, deformed with the discs turned by up to
// maxrot and the axis by up to 0.3 maxrot) and its inputs in entry k of a block
struct BeamCase {
  BeamCoeff c;
  Ref ref;
  Pair p;
};
BeamCase random_beam(Rng &g, double maxrot)
{
  BeamCase b;
  b.c = g.coeff();
  const Pair r = g.reference();
  b.ref = make_ref(r);
  b.p = g.deform(r, 0.3 * maxrot, maxrot);
  return b;
}
void put(ICEDEM::BeamBlockIn &in, int k, const BeamCase &b)
{
  const Vec2 d = b.p.xb - b.p.xa, dv = b.p.vb - b.p.va;
  const Vec2 za = ICEDEM::rot_from_angle(b.p.phia), zb = ICEDEM::rot_from_angle(b.p.phib);
  in.dx[k] = d.x();
  in.dy[k] = d.y();
  in.dvx[k] = dv.x();
  in.dvy[k] = dv.y();
  in.zac[k] = za.x();
  in.zas[k] = za.y();
  in.zbc[k] = zb.x();
  in.zbs[k] = zb.y();
  in.wa[k] = b.p.wa;
  in.wb[k] = b.p.wb;
  in.l0[k] = b.ref[ICEDEM::REF_L0];
  in.uac[k] = b.ref[ICEDEM::REF_UA_C];
  in.uas[k] = b.ref[ICEDEM::REF_UA_S];
  in.ubc[k] = b.ref[ICEDEM::REF_UB_C];
  in.ubs[k] = b.ref[ICEDEM::REF_UB_S];
  in.ks[k] = b.c.ks;
  in.kb[k] = b.c.kb;
  in.smu[k] = b.c.smu;
  in.bmu[k] = b.c.bmu;
  in.thr[k] = 1e300;
}
template <bool DAMP, int CRIT = ICEDEM::MEASURE_ENERGY> void check_block_against_scalar()
{
  Rng g(4242);
  int nsmall = 0, nlarge = 0;
  for (int rep = 0; rep < 50; rep++) {
    ICEDEM::BeamBlockIn in;
    ICEDEM::BeamBlockOut out;
    BeamCase cases[ICEDEM::BEAM_BLOCK];
    for (int k = 0; k < ICEDEM::BEAM_BLOCK; k++) {
      // end rotations up to 3 deg (series range: 7 deg) or 20..170 deg
      const double maxrot = (g.uni(0.0, 1.0) < 0.2) ? g.uni(0.35, 2.95) : 0.05;
      cases[k] = random_beam(g, maxrot);
      put(in, k, cases[k]);
    }
    ICEDEM::beam_block<DAMP, CRIT>(in, out);
    for (int k = 0; k < ICEDEM::BEAM_BLOCK; k++) {
      const BeamCase &b = cases[k];
      const BeamResult r = eval<DAMP>(b.c, b.ref, b.p);
      const bool beyond = std::fabs(r.tha) > 0.1257 || std::fabs(r.thb) > 0.1257;
      if (beyond) {
        // arcsin(1/8) = 0.12533: the series is not valid there, the block must say so
        EXPECT_NE(out.slow[k], 0.0) << "rep " << rep << " k " << k;
        nlarge++;
        continue;
      }
      if (out.slow[k] != 0.0) continue;    // just inside the limit: a fall-back is allowed
      nsmall++;
      const double fscale = r.fa.norm() + b.c.ks, tscale = std::fabs(r.ta) + b.c.kb;
      EXPECT_NEAR(out.fx[k], r.fa.x(), 1e-13 * fscale);
      EXPECT_NEAR(out.fy[k], r.fa.y(), 1e-13 * fscale);
      EXPECT_NEAR(out.ta[k], r.ta, 1e-13 * tscale);
      EXPECT_NEAR(out.tb[k], r.tb, 1e-13 * tscale);
      EXPECT_NEAR(out.eps[k], r.eps, 1e-15);
      EXPECT_NEAR(out.tha[k], r.tha, 1e-15);
      EXPECT_NEAR(out.thb[k], r.thb, 1e-15);
      EXPECT_NEAR(out.energy[k], r.energy, 1e-13 * (r.energy + 1e-3));
    }
  }
  EXPECT_GT(nsmall, 2000);    // most beams took the series ...
  EXPECT_GT(nlarge, 300);     // ... and the large rotations were all flagged
}
}    // namespace

TEST(BeamBlock, MatchesScalarLawDamped) { check_block_against_scalar<true>(); }
TEST(BeamBlock, MatchesScalarLawUndamped) { check_block_against_scalar<false>(); }
TEST(BeamBlock, MatchesScalarLawStressCriterion)
{
  check_block_against_scalar<true, ICEDEM::MEASURE_STRESS>();
}

TEST(BreakMeasure, ClosedForms)
{
  // energy, strain, |strain| and the fibre stress (ks eps + 6 kb max|th|)/l0^2
  const double e = 2.5, eps = -0.01, tha = 0.02, thb = -0.03, ks = 100.0, kb = 4.0, l0 = 0.5;
  EXPECT_EQ(ICEDEM::break_measure<ICEDEM::MEASURE_ENERGY>(e, eps, tha, thb, ks, kb, l0), e);
  EXPECT_EQ(ICEDEM::break_measure<ICEDEM::MEASURE_STRAIN>(e, eps, tha, thb, ks, kb, l0), eps);
  EXPECT_EQ(ICEDEM::break_measure<ICEDEM::MEASURE_NONE>(e, eps, tha, thb, ks, kb, l0), 0.01);
  EXPECT_NEAR(ICEDEM::break_measure<ICEDEM::MEASURE_STRESS>(e, eps, tha, thb, ks, kb, l0),
              (100.0 * -0.01 + 6.0 * 4.0 * 0.03) / 0.25, 1e-14);
  // a non-finite end rotation fails the threshold test under every criterion
  const double nan = std::nan("");
  EXPECT_FALSE(ICEDEM::break_measure<ICEDEM::MEASURE_STRAIN>(nan, eps, nan, thb, ks, kb, l0) <= 1.0);
  EXPECT_FALSE(ICEDEM::break_measure<ICEDEM::MEASURE_NONE>(nan, eps, nan, thb, ks, kb, l0) <= 1.0);
}

TEST(BeamBlock, BeyondThresholdIsSlowAndOnlyThat)
{
  // two identical stretched beams, one with a threshold just below its energy
  Rng g(7);
  ICEDEM::BeamBlockIn in;
  ICEDEM::BeamBlockOut out;
  for (int k = 0; k < ICEDEM::BEAM_BLOCK; k++) in.pad(k);
  const BeamCase b = random_beam(g, 0.02);
  put(in, 5, b);
  put(in, 6, b);
  const BeamResult r = eval<true>(b.c, b.ref, b.p);
  ASSERT_GT(r.energy, 0.0);
  in.thr[5] = std::nextafter(r.energy, 0.0);
  in.thr[6] = r.energy;    // measure <= thr: holds
  ICEDEM::beam_block<true, ICEDEM::MEASURE_ENERGY>(in, out);
  EXPECT_NE(out.slow[5], 0.0);
  EXPECT_EQ(out.slow[6], 0.0);
  EXPECT_EQ(out.energy[6], r.energy);
}

TEST(BeamBlock, PaddingEntryExertsNothing)
{
  ICEDEM::BeamBlockIn in;
  ICEDEM::BeamBlockOut out;
  for (int k = 0; k < ICEDEM::BEAM_BLOCK; k++) in.pad(k);
  ICEDEM::beam_block<true, ICEDEM::MEASURE_ENERGY>(in, out);
  for (int k = 0; k < ICEDEM::BEAM_BLOCK; k++) {
    EXPECT_EQ(out.slow[k], 0.0);
    EXPECT_EQ(out.fx[k], 0.0);
    EXPECT_EQ(out.fy[k], 0.0);
    EXPECT_EQ(out.ta[k], 0.0);
    EXPECT_EQ(out.energy[k], 0.0);
  }
}

TEST(BeamBlock, NonFiniteInputIsFlagged)
{
  // a NaN position must not slip through as a valid series result
  ICEDEM::BeamBlockIn in;
  ICEDEM::BeamBlockOut out;
  for (int k = 0; k < ICEDEM::BEAM_BLOCK; k++) in.pad(k);
  in.dx[3] = std::nan("");
  in.zac[7] = 1.5;    // not a unit rotation
  ICEDEM::beam_block<false, ICEDEM::MEASURE_STRAIN>(in, out);
  EXPECT_NE(out.slow[3], 0.0);
  EXPECT_NE(out.slow[7], 0.0);
  EXPECT_EQ(out.slow[4], 0.0);
}

// ---- creep event probability ------------------------------------------------

TEST(Creep, EventProbabilityIsOneMinusExp)
{
  // against expm1 (an independent libm evaluation) over the series range and
  // beyond; below 2e-4 the series must agree to an ulp or two
  for (double x : {0.0, 1e-300, 1e-12, 3.3e-9, 1e-6, 5e-5, 1.99e-4, 2e-4, 1e-3, 0.1, 1.0, 30.0}) {
    const double ref = -std::expm1(-x);
    EXPECT_NEAR(ICEDEM::event_probability(x), ref, 3e-16 * ref) << "x = " << x;
  }
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> lg(-14.0, std::log10(2e-4));
  for (int k = 0; k < 100000; k++) {
    const double x = std::pow(10.0, lg(gen));
    const double ref = -std::expm1(-x);
    ASSERT_NEAR(ICEDEM::event_probability(x), ref, 3e-16 * ref) << "x = " << x;
  }
  EXPECT_EQ(ICEDEM::event_probability(0.0), 0.0);
}
