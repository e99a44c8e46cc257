/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   fix icedem/feed: an inflow boundary.  The discs of the group move
   rigidly with the velocity V (1 - exp(-t/T)) per given component, t the
   time since the fix was defined (its time origin, kept in restart files),
   and are placed at the exact integral x0 + V (t - T (1 - exp(-t/T))); a
   NULL component is integrated under the forces like fix nve (velocity
   Verlet).  Spins and orientations are left alone.

   Why not fix move variable: it evaluates its formulas every step and then
   schedules every time-dependent compute for the next step
   (Modify::addstep_compute), so with it LAMMPS asks all force styles for
   energies and virial on every step; in the glacier scene that cost 14 %
   of the step.  This fix does the same motion without the parser.
------------------------------------------------------------------------- */

#include "fix_icedem_feed.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixIcedemFeed::FixIcedemFeed(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), tramp(0.0), time_origin(0), dtv(0.0), dtf(0.0), xorig(nullptr),
    members_nlocal(-1)
{
  const char *usage = "fix ID group icedem/feed VX VY [ramp T]  (VX, VY: speed or NULL)";
  if (domain->dimension != 2)
    error->all(FLERR, "fix icedem/feed requires a 2d simulation (dimension 2)");
  if (!atom->rmass_flag)
    error->all(FLERR, "fix icedem/feed requires per-atom masses (atom_style bpm/sphere or sphere)");
  if (narg < 5) error->all(FLERR, "fix icedem/feed: too few arguments; usage: {}", usage);
  for (int k = 0; k < 2; k++) {
    pushed[k] = strcmp(arg[3 + k], "NULL") != 0;
    vel[k] = pushed[k] ? utils::numeric(FLERR, arg[3 + k], false, lmp) : 0.0;
  }
  if (!pushed[0] && !pushed[1])
    error->all(FLERR, "fix icedem/feed: both speeds are NULL: nothing to push; usage: {}", usage);
  int iarg = 5;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "ramp") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "fix icedem/feed: keyword ramp needs a time");
      tramp = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(tramp >= 0.0) || !std::isfinite(tramp))
        error->all(FLERR, "fix icedem/feed: ramp time {} must be >= 0", arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "fix icedem/feed: unknown keyword {}; usage: {}", arg[iarg], usage);
    }
  }

  time_integrate = 1;
  time_depend = 1;    // reset_timestep would move the time origin
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extvector = 0;
  maxexchange = 2;

  time_origin = update->ntimestep;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

FixIcedemFeed::~FixIcedemFeed()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(xorig);
}

int FixIcedemFeed::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE | POST_NEIGHBOR;
}

/* ----------------------------------------------------------------------
   the local indices of the group's discs, in index order: the group is a
   small part of the discs (the pushed back block), and owned atoms change
   places only when atoms migrate or are sorted (before a neighbour build:
   post_neighbor) or between runs (setup)
------------------------------------------------------------------------- */

void FixIcedemFeed::find_members()
{
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  members.clear();
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) members.push_back(i);
  members_nlocal = nlocal;
}

void FixIcedemFeed::setup(int /*vflag*/)
{
  find_members();
}

void FixIcedemFeed::setup_post_neighbor()
{
  find_members();
}

void FixIcedemFeed::post_neighbor()
{
  find_members();
}

void FixIcedemFeed::init()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

void FixIcedemFeed::reset_dt()
{
  error->all(FLERR, "fix icedem/feed: the time step cannot change while the feed runs "
                    "(its motion is a function of step * dt); unfix it and define it again");
}

/* ----------------------------------------------------------------------
   the feed's displacement and speed at time t since the origin, in the
   operation order of the formula V*(t-T*(1-exp(-t/T))) (an input deck's
   equal-style variable of it gives the same bits)
------------------------------------------------------------------------- */

void FixIcedemFeed::motion(double t, double *disp, double *speed) const
{
  for (int k = 0; k < 2; k++) {
    if (!pushed[k]) {
      disp[k] = speed[k] = 0.0;
    } else if (tramp > 0.0) {
      const double e = std::exp(-t / tramp);
      disp[k] = vel[k] * (t - tramp * (1.0 - e));
      speed[k] = vel[k] * (1.0 - e);
    } else {
      disp[k] = vel[k] * t;
      speed[k] = vel[k];
    }
  }
}

double FixIcedemFeed::elapsed() const
{
  return static_cast<double>(update->ntimestep - time_origin) * update->dt;
}

void FixIcedemFeed::initial_integrate(int /*vflag*/)
{
  double disp[2], speed[2];
  motion(elapsed(), disp, speed);
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass;
  if (members_nlocal != atom->nlocal) find_members();
  for (const int i : members) {
    double xold[3] = {x[i][0], x[i][1], x[i][2]};
    for (int k = 0; k < 2; k++) {
      if (pushed[k]) {
        v[i][k] = speed[k];
        x[i][k] = xorig[i][k] + disp[k];
      } else {
        const double dtfm = dtf / rmass[i];
        v[i][k] += dtfm * f[i][k];
        x[i][k] += dtv * v[i][k];
      }
    }
    // the origin is unwrapped: bring the disc back into the periodic box
    domain->remap_near(x[i], xold);
  }
}

void FixIcedemFeed::final_integrate()
{
  if (pushed[0] && pushed[1]) return;
  double **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass;
  if (members_nlocal != atom->nlocal) find_members();
  for (const int i : members) {
    const double dtfm = dtf / rmass[i];
    for (int k = 0; k < 2; k++)
      if (!pushed[k]) v[i][k] += dtfm * f[i][k];
  }
}

// 1, 2: displacement along x, y since the origin; 3, 4: feed speed (0 for NULL)
double FixIcedemFeed::compute_vector(int n)
{
  double disp[2], speed[2];
  motion(elapsed(), disp, speed);
  return n < 2 ? disp[n] : speed[n - 2];
}

/* ---------------------------------------------------------------------- */

void FixIcedemFeed::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  double list[1] = {static_cast<double>(time_origin)};
  int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 1, fp);
}

void FixIcedemFeed::restart(char *buf)
{
  time_origin = static_cast<bigint>(reinterpret_cast<double *>(buf)[0]);
}

void FixIcedemFeed::grow_arrays(int nmax)
{
  memory->grow(xorig, nmax, 2, "icedem/feed:xorig");
}

void FixIcedemFeed::copy_arrays(int i, int j, int /*delflag*/)
{
  xorig[j][0] = xorig[i][0];
  xorig[j][1] = xorig[i][1];
}

// a disc that joins the group's motion later (or the origin itself): its
// origin is where it would have been at t = 0
void FixIcedemFeed::set_arrays(int i)
{
  double xu[3];
  domain->unmap(atom->x[i], atom->image[i], xu);
  double disp[2], speed[2];
  motion(elapsed(), disp, speed);
  xorig[i][0] = xu[0] - disp[0];
  xorig[i][1] = xu[1] - disp[1];
}

int FixIcedemFeed::pack_exchange(int i, double *buf)
{
  buf[0] = xorig[i][0];
  buf[1] = xorig[i][1];
  return 2;
}

int FixIcedemFeed::unpack_exchange(int nlocal, double *buf)
{
  xorig[nlocal][0] = buf[0];
  xorig[nlocal][1] = buf[1];
  return 2;
}

int FixIcedemFeed::pack_restart(int i, double *buf)
{
  buf[0] = 3;
  buf[1] = xorig[i][0];
  buf[2] = xorig[i][1];
  return 3;
}

void FixIcedemFeed::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  xorig[nlocal][0] = extra[nlocal][m + 1];
  xorig[nlocal][1] = extra[nlocal][m + 2];
}

double FixIcedemFeed::memory_usage()
{
  return (double) atom->nmax * 2 * sizeof(double);
}
