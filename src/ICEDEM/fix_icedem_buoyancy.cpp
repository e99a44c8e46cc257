/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   fix icedem/buoyancy: buoyancy rho_w g A_sub of the submerged circular
   segment of each disc (partial submersion exact), linear and quadratic
   water drag on velocity and linear drag on spin, for discs of the group
   below a water level that may change with time (equal-style variable).
   Gravity acts along -y (fix gravity ... vector 0 -1 0), the water surface
   is the line y = level (blocks of discs, SIMD where it can: see Wet below).
------------------------------------------------------------------------- */

#include "fix_icedem_buoyancy.h"

#include "atom.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "input.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include "icedem_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
constexpr double MY_PI = 3.14159265358979323846;

// Submerged area and buoyancy potential of a disc of radius r whose centre
// is at height d above the water line (d < 0: centre under water):
//   A = r^2 acos(d/r) - d sqrt(r^2 - d^2)        (-r < d < r)
//   U / (rho_w g) = first moment of the submerged area about the water
//                   line = 2/3 (r^2 - d^2)^(3/2) - d A,
// so that -dU/dd = rho_w g A (the buoyancy force).  Also returns the chord
// length at the water line (dA/d(-d)), used by the tests' heave frequency.
inline void submerged(double r, double d, double &area, double &moment)
{
  if (d <= -r) {
    area = MY_PI * r * r;
    moment = -d * area;
  } else {
    const double h2 = r * r - d * d;
    const double h = std::sqrt(h2);
    area = r * r * std::acos(d / r) - d * h;
    moment = (2.0 / 3.0) * h2 * h - d * area;
  }
}

// The per-step work in blocks of discs, SIMD where it can be: pass() gives
// each disc of a block the forces of a fully submerged disc (area pi r^2)
// whatever its depth, in the operations and order of the per-disc formulas;
// post_force then, disc by disc, clears them for the dry discs, puts in the
// exact segment of the few at the water line and adds to the sums (in disc
// order), and apply() adds the forces (+0.0 for a dry disc: no change, as a
// force that starts from +0.0 and is only added to is never -0.0), so every
// number is the one of a plain loop over the discs, bit for bit.
namespace Wet {
constexpr int N = 256;
struct Coeff {
  double level, wg, rho_cd, c_lin, c_spin;
};
struct Block {
  double d[N], speed[N], bx[N], by[N], em[N], tq[N];
};

template <bool LIN, bool QUAD, bool SPIN>
ICEDEM_INLINE void pass(const Coeff &c, int i0, int n, const double *__restrict x,
                        const double *__restrict v, const double *__restrict w,
                        const double *__restrict radius, Block &__restrict b)
{
  for (int j = 0; j < n; j++) {
    const int i = i0 + j;
    const double r = radius[i];
    const double d = x[3 * i + 1] - c.level;    // centre height above the water line
    const double vx = v[3 * i], vy = v[3 * i + 1];
    const double area = MY_PI * r * r;
    const double moment = -d * area;
    const double speed = std::sqrt(vx * vx + vy * vy);
    double bx = 0.0, by = c.wg * area;
    if (LIN) {
      bx -= c.c_lin * area * vx;
      by -= c.c_lin * area * vy;
    }
    if (QUAD) {
      const double k = c.rho_cd * r * speed;
      bx -= k * vx;
      by -= k * vy;
    }
    b.d[j] = d;
    b.speed[j] = speed;
    b.bx[j] = bx;
    b.by[j] = by;
    b.em[j] = c.wg * moment;
    b.tq[j] = SPIN ? c.c_spin * area * r * r * w[3 * i + 2] : 0.0;
  }
}

// a dry disc adds +0.0: no change, as a force or torque that starts from
// +0.0 (force_clear) and is only added to is never -0.0
template <bool SPIN>
ICEDEM_INLINE void apply(int i0, int n, double *__restrict f, double *__restrict t,
                         const Block &__restrict b)
{
  for (int j = 0; j < n; j++) {
    const int i = i0 + j;
    f[3 * i] += b.bx[j];
    f[3 * i + 1] += b.by[j];
    if (SPIN) t[3 * i + 2] -= b.tq[j];
  }
}

using PassFn = void (*)(const Coeff &, int, int, const double *, const double *, const double *,
                        const double *, Block &);
using ApplyFn = void (*)(int, int, double *, double *, const Block &);

#define ICEDEM_WET_PASS(L, Q, S)                                                           \
  ICEDEM_CLONES void pass_##L##Q##S(const Coeff &c, int i0, int n, const double *x,        \
                                    const double *v, const double *w, const double *r,     \
                                    Block &b)                                              \
  {                                                                                        \
    pass<L, Q, S>(c, i0, n, x, v, w, r, b);                                                \
  }
ICEDEM_WET_PASS(0, 0, 0)
ICEDEM_WET_PASS(0, 0, 1)
ICEDEM_WET_PASS(0, 1, 0)
ICEDEM_WET_PASS(0, 1, 1)
ICEDEM_WET_PASS(1, 0, 0)
ICEDEM_WET_PASS(1, 0, 1)
ICEDEM_WET_PASS(1, 1, 0)
ICEDEM_WET_PASS(1, 1, 1)
#undef ICEDEM_WET_PASS
ICEDEM_CLONES void apply_0(int i0, int n, double *f, double *t, const Block &b)
{
  apply<false>(i0, n, f, t, b);
}
ICEDEM_CLONES void apply_1(int i0, int n, double *f, double *t, const Block &b)
{
  apply<true>(i0, n, f, t, b);
}

inline PassFn pick_pass(bool lin, bool quad, bool spin)
{
  static const PassFn table[8] = {pass_000, pass_001, pass_010, pass_011,
                                  pass_100, pass_101, pass_110, pass_111};
  return table[(lin ? 4 : 0) + (quad ? 2 : 0) + (spin ? 1 : 0)];
}
}    // namespace Wet
}    // namespace

/* ---------------------------------------------------------------------- */

FixIcedemBuoyancy::FixIcedemBuoyancy(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), level(0.0), level_var(nullptr), level_ivar(-1), rho_w(0.0), grav(0.0),
    c_lin(0.0), c_quad(0.0), c_spin(0.0), computed(0)
{
  const char *usage =
      "fix ID group icedem/buoyancy LEVEL RHO_W G [drag/linear C] [drag/quadratic CD] "
      "[drag/spin C]";
  if (narg < 6) error->all(FLERR, "Illegal fix icedem/buoyancy command: expected {}", usage);
  if (domain->dimension != 2)
    error->all(FLERR, "fix icedem/buoyancy requires a 2d simulation (dimension 2)");
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "fix icedem/buoyancy requires atom attributes radius and rmass "
                      "(atom_style bpm/sphere or sphere)");

  if (utils::strmatch(arg[3], "^v_")) {
    level_var = utils::strdup(arg[3] + 2);
  } else {
    level = utils::numeric(FLERR, arg[3], false, lmp);
  }
  rho_w = utils::numeric(FLERR, arg[4], false, lmp);
  grav = utils::numeric(FLERR, arg[5], false, lmp);
  if (!(rho_w > 0.0)) error->all(FLERR, "fix icedem/buoyancy: water density must be > 0");
  if (!(grav >= 0.0))
    error->all(FLERR, "fix icedem/buoyancy: gravity magnitude must be >= 0 (it acts along -y)");

  int iarg = 6;
  while (iarg < narg) {
    double *target = nullptr;
    if (strcmp(arg[iarg], "drag/linear") == 0) target = &c_lin;
    else if (strcmp(arg[iarg], "drag/quadratic") == 0) target = &c_quad;
    else if (strcmp(arg[iarg], "drag/spin") == 0) target = &c_spin;
    else error->all(FLERR, "fix icedem/buoyancy: unknown keyword {} (expected {})", arg[iarg], usage);
    if (iarg + 1 >= narg) error->all(FLERR, "fix icedem/buoyancy: keyword {} needs a value", arg[iarg]);
    *target = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (!(*target >= 0.0))
      error->all(FLERR, "fix icedem/buoyancy: {} coefficient must be >= 0", arg[iarg]);
    iarg += 2;
  }
  if (c_spin > 0.0 && (!atom->omega_flag || !atom->torque_flag))
    error->all(FLERR, "fix icedem/buoyancy drag/spin requires atom attributes omega and torque");

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  energy_global_flag = 1;
  dynamic_group_allow = 1;
  for (int k = 0; k < 4; k++) local[k] = global[k] = 0.0;
}

FixIcedemBuoyancy::~FixIcedemBuoyancy() { delete[] level_var; }

int FixIcedemBuoyancy::setmask()
{
  return POST_FORCE | MIN_POST_FORCE;
}

void FixIcedemBuoyancy::init()
{
  if (level_var) {
    level_ivar = input->variable->find(level_var);
    if (level_ivar < 0)
      error->all(FLERR, "fix icedem/buoyancy: variable {} for the water level does not exist",
                 level_var);
    if (!input->variable->equalstyle(level_ivar))
      error->all(FLERR, "fix icedem/buoyancy: variable {} must be equal-style", level_var);
  }
}

void FixIcedemBuoyancy::setup(int vflag) { post_force(vflag); }
void FixIcedemBuoyancy::min_setup(int vflag) { post_force(vflag); }
void FixIcedemBuoyancy::min_post_force(int vflag) { post_force(vflag); }

/* ---------------------------------------------------------------------- */

void FixIcedemBuoyancy::post_force(int /*vflag*/)
{
  if (level_var) {
    modify->clearstep_compute();
    level = input->variable->compute_equal(level_ivar);
    // schedule for the next step only the computes the formula invoked:
    // Modify::addstep_compute (22 Jul 2025) schedules every time-dependent
    // compute, which makes all force styles compute energies and virial on
    // every step even for a formula of step and time alone
    for (Compute *c : modify->get_compute_list())
      if (c->timeflag && c->invoked_flag) c->addstep(update->ntimestep + 1);
  }

  const int nlocal = atom->nlocal;
  double energy = 0.0, fx = 0.0, fy = 0.0, nsub = 0.0;
  if (nlocal > 0) {
    const bool spin = c_spin > 0.0;
    const Wet::PassFn pass = Wet::pick_pass(c_lin > 0.0, c_quad > 0.0, spin);
    const Wet::ApplyFn apply = spin ? Wet::apply_1 : Wet::apply_0;
    const double *x = atom->x[0], *v = atom->v[0], *w = spin ? atom->omega[0] : nullptr;
    double *f = atom->f[0], *t = spin ? atom->torque[0] : nullptr;
    const double *radius = atom->radius;
    const int *mask = atom->mask;
    const double wg = rho_w * grav;
    // 0.5 rho_w C_D times 2 (the wetted width 2 r frac), hoisted: the same
    // product the per-disc formula forms first
    const double rho_cd = 0.5 * rho_w * c_quad * 2.0;
    const Wet::Coeff cf = {level, wg, rho_cd, c_lin, c_spin};
    Wet::Block b;
    // a disc cut by the water line: the submerged segment
    auto water_line = [&](int i, int j, double r, double d, Wet::Block &blk) {
      const double vx = v[3 * i], vy = v[3 * i + 1];
      double area, moment, k = 0.0;
      submerged(r, d, area, moment);
      if (c_quad > 0.0) {
        const double frac = area / (MY_PI * r * r);
        k = rho_cd * r * frac * blk.speed[j];
      }
      double bx = 0.0, by = wg * area;
      if (c_lin > 0.0) {
        bx -= c_lin * area * vx;
        by -= c_lin * area * vy;
      }
      if (c_quad > 0.0) {
        // quadratic drag on the wetted width 2 r frac: k = 1/2 rho_w C_D 2 r frac |v|
        bx -= k * vx;
        by -= k * vy;
      }
      blk.bx[j] = bx;
      blk.by[j] = by;
      blk.em[j] = wg * moment;
      blk.tq[j] = spin ? c_spin * area * r * r * w[3 * i + 2] : 0.0;
    };

    for (int i0 = 0; i0 < nlocal; i0 += Wet::N) {
      const int n = std::min(Wet::N, nlocal - i0);
      pass(cf, i0, n, x, v, w, radius, b);
      for (int j = 0; j < n; j++) {
        const int i = i0 + j;
        const double r = radius[i], d = b.d[j];
        if (!(mask[i] & groupbit) || d >= r) {
          // dry (or not of the group): nothing
          b.bx[j] = b.by[j] = b.em[j] = b.tq[j] = 0.0;
          continue;
        }
        if (!(d <= -r)) water_line(i, j, r, d, b);
        fx += b.bx[j];
        fy += b.by[j];
        energy += b.em[j];
        nsub += 1.0;
      }
      apply(i0, n, f, t, b);
    }
  }
  local[0] = energy;
  local[1] = fx;
  local[2] = fy;
  local[3] = nsub;
  computed = 0;
}

double FixIcedemBuoyancy::compute_scalar()
{
  if (computed != 1) {
    MPI_Allreduce(local, global, 4, MPI_DOUBLE, MPI_SUM, world);
    computed = 1;
  }
  return global[0];
}

double FixIcedemBuoyancy::compute_vector(int n)
{
  if (computed != 1) {
    MPI_Allreduce(local, global, 4, MPI_DOUBLE, MPI_SUM, world);
    computed = 1;
  }
  return global[n + 1];
}
