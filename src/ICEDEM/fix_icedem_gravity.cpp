/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   fix icedem/gravity: gravity G along -y in a 2d run, the forces of LAMMPS'
   fix gravity G vector 0 -1 0 with the same operations (so the same bits),
   in one pass over the flat force array.  Why: in the glacier scene fix
   gravity cost about 3 % of the step (a pass over double** arrays with a
   per-atom energy sum that is only read at thermo steps); here the energy
   is summed, in the same disc order and from the same positions, only when
   compute_scalar() asks for it (positions do not change between a step's
   forces and its output).  Documentation: doc/fix_icedem_gravity.md.
------------------------------------------------------------------------- */

#include "fix_icedem_gravity.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "update.h"

#include "icedem_kernel.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
// f += m a for the discs of the group (a select, so that the loop is SIMD:
// a disc outside the group keeps its force bits)
ICEDEM_CLONES void add_gravity(int n, const int *__restrict mask, int groupbit,
                               const double *__restrict rmass, double *__restrict f, double ax,
                               double ay, double az)
{
  for (int i = 0; i < n; i++) {
    const bool in = (mask[i] & groupbit) != 0;
    const double m = rmass[i];
    const double f0 = f[3 * i], f1 = f[3 * i + 1], f2 = f[3 * i + 2];
    f[3 * i] = in ? f0 + m * ax : f0;
    f[3 * i + 1] = in ? f1 + m * ay : f1;
    f[3 * i + 2] = in ? f2 + m * az : f2;
  }
}
}    // namespace

FixIcedemGravity::FixIcedemGravity(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), magnitude(0.0), xacc(0.0), yacc(0.0), zacc(0.0), energy_step(-1),
    egrav_all(0.0)
{
  if (narg != 4) error->all(FLERR, "fix icedem/gravity: expected fix ID group icedem/gravity G");
  if (domain->dimension != 2)
    error->all(FLERR, "fix icedem/gravity requires a 2d simulation (dimension 2)");
  if (!atom->rmass_flag)
    error->all(FLERR, "fix icedem/gravity requires per-atom masses (atom_style bpm/sphere or sphere)");
  magnitude = utils::numeric(FLERR, arg[3], false, lmp);
  // fix gravity's vector style in 2d: unit vector (x, y)/sqrt(x^2 + y^2) of
  // (0, -1), times the magnitude
  const double xdir = 0.0, ydir = -1.0;
  const double length = std::sqrt(xdir * xdir + ydir * ydir);
  xacc = magnitude * (xdir / length);
  yacc = magnitude * (ydir / length);
  zacc = magnitude * 0.0;

  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
  energy_global_flag = 1;
  dynamic_group_allow = 1;
}

int FixIcedemGravity::setmask()
{
  return POST_FORCE;
}

void FixIcedemGravity::setup(int vflag)
{
  post_force(vflag);
}

void FixIcedemGravity::post_force(int /*vflag*/)
{
  energy_step = -1;
  const int nlocal = atom->nlocal;
  if (nlocal == 0) return;
  add_gravity(nlocal, atom->mask, groupbit, atom->rmass, atom->f[0], xacc, yacc, zacc);
}

/* ----------------------------------------------------------------------
   potential energy in the gravity field, -sum m a.x, as fix gravity sums it
   (disc order, the same formula) from the positions of the last forces
------------------------------------------------------------------------- */

double FixIcedemGravity::compute_scalar()
{
  if (energy_step != update->ntimestep) {
    const double *x = atom->nlocal ? atom->x[0] : nullptr;
    const double *rmass = atom->rmass;
    const int *mask = atom->mask;
    double egrav = 0.0;
    for (int i = 0; i < atom->nlocal; i++)
      if (mask[i] & groupbit)
        egrav -= rmass[i] * (xacc * x[3 * i] + yacc * x[3 * i + 1] + zacc * x[3 * i + 2]);
    MPI_Allreduce(&egrav, &egrav_all, 1, MPI_DOUBLE, MPI_SUM, world);
    energy_step = update->ntimestep;
  }
  return egrav_all;
}
