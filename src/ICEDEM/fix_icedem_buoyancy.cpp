/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   fix icedem/buoyancy: buoyancy rho_w g A_sub of the submerged circular
   segment of each disc (partial submersion exact), linear and quadratic
   water drag on velocity and linear drag on spin, for discs of the group
   below a water level that may change with time (equal-style variable).
   Gravity acts along -y (fix gravity ... vector 0 -1 0), the water surface
   is the line y = level.  Discs entirely above water cost one compare.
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

  const double *x = atom->x[0], *v = atom->v[0], *w = atom->omega[0];
  double *f = atom->f[0], *t = atom->torque[0];
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double wg = rho_w * grav;
  // 0.5 rho_w C_D times 2 (the wetted width 2 r frac), hoisted: the same
  // product the per-disc formula forms first
  const double rho_cd = 0.5 * rho_w * c_quad * 2.0;

  double energy = 0.0, fx = 0.0, fy = 0.0, nsub = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double r = radius[i];
    const double d = x[3 * i + 1] - level;    // centre height above the water line
    if (d >= r) continue;                     // dry: nothing to do
    const double vx = v[3 * i], vy = v[3 * i + 1];
    double area, moment, k = 0.0;
    if (d <= -r) {
      // under water: the whole disc (area / (pi r^2) = 1 exactly)
      area = MY_PI * r * r;
      moment = -d * area;
      if (c_quad > 0.0) k = rho_cd * r * std::sqrt(vx * vx + vy * vy);
    } else {
      submerged(r, d, area, moment);
      if (c_quad > 0.0) {
        const double frac = area / (MY_PI * r * r);
        k = rho_cd * r * frac * std::sqrt(vx * vx + vy * vy);
      }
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
    if (c_spin > 0.0) t[3 * i + 2] -= c_spin * area * r * r * w[3 * i + 2];
    f[3 * i] += bx;
    f[3 * i + 1] += by;
    fx += bx;
    fy += by;
    energy += wg * moment;
    nsub += 1.0;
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
