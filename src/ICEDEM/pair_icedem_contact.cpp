/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   pair_style icedem/contact: overlapping unbonded discs repel with the
   repulsive part of the beam law (l0 = r1 + r2, force ks eps / l0) plus
   normal damping like Eq. 3.  The law is ICEDEM::contact_force
   (icedem_kernel.h).  Bonded pairs (special weight 0) are skipped.
------------------------------------------------------------------------- */

#include "pair_icedem_contact.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using ICEDEM::Vec2;

/* ---------------------------------------------------------------------- */

PairIcedemContact::PairIcedemContact(LAMMPS *lmp) :
    Pair(lmp), ks(nullptr), gamma(nullptr), coeffs(nullptr), maxrad_type(nullptr)
{
  single_enable = 1;
  restartinfo = 1;
  finitecutflag = 1;
  writedata = 1;
}

/* ---------------------------------------------------------------------- */

PairIcedemContact::~PairIcedemContact()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(ks);
    memory->destroy(gamma);
    memory->destroy(coeffs);
    memory->destroy(maxrad_type);
  }
}

/* ---------------------------------------------------------------------- */

void PairIcedemContact::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(ks, n, n, "pair:ks");
  memory->create(gamma, n, n, "pair:gamma");
  memory->create(coeffs, n, n, "pair:coeffs");
  memory->create(maxrad_type, n, "pair:maxrad_type");
  for (int i = 0; i < n; i++) {
    maxrad_type[i] = 0.0;
    for (int j = 0; j < n; j++) {
      setflag[i][j] = 0;
      ks[i][j] = gamma[i][j] = 0.0;
      coeffs[i][j] = {0.0, 0.0};
    }
  }
}

/* ---------------------------------------------------------------------- */

void PairIcedemContact::settings(int narg, char **arg)
{
  if (narg > 0) error->all(FLERR, "Unknown pair_style icedem/contact keyword: {}", arg[0]);
}

/* ----------------------------------------------------------------------
   pair_coeff I J ks gamma_n
------------------------------------------------------------------------- */

void PairIcedemContact::coeff(int narg, char **arg)
{
  if (narg != 4)
    error->all(FLERR, "pair_coeff for icedem/contact needs 4 values: I J ks gamma_n (got {})",
               narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double ks_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double g_one = utils::numeric(FLERR, arg[3], false, lmp);
  if (!(ks_one > 0.0))
    error->all(FLERR, "pair_coeff icedem/contact: ks must be > 0 (got {})", ks_one);
  if (!(g_one >= 0.0))
    error->all(FLERR, "pair_coeff icedem/contact: damping gamma_n must be >= 0 (got {})", g_one);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      ks[i][j] = ks_one;
      gamma[i][j] = g_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

void PairIcedemContact::init_style()
{
  if (!atom->radius_flag)
    error->all(FLERR, "pair_style icedem/contact requires atom attribute radius (atom_style "
                      "bpm/sphere or sphere)");
  if (!comm->ghost_velocity)
    error->all(FLERR, "pair_style icedem/contact requires ghost velocities (comm_modify vel yes)");

  neighbor->add_request(this, NeighConst::REQ_SIZE);

  // largest radius per type: atoms present, and discs that fix pour/deposit
  // will insert later (else the cutoff of an initially empty box would be 0)
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, 0.0), all(ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++) {
    const int t = atom->type[i];
    local[t] = MAX(local[t], atom->radius[i]);
  }
  MPI_Allreduce(local.data(), all.data(), ntypes + 1, MPI_DOUBLE, MPI_MAX, world);
  for (const auto &fix : modify->get_fix_list()) {
    if (!utils::strmatch(fix->style, "^pour") && !utils::strmatch(fix->style, "^deposit"))
      continue;
    for (int t = 1; t <= ntypes; t++) {
      int itype = t;    // extract() overwrites its int & argument (sets it to 0)
      auto r = (double *) fix->extract("radius", itype);
      if (r && *r > all[t]) all[t] = *r;
    }
  }
  for (int t = 0; t <= ntypes; t++) maxrad_type[t] = all[t];
}

/* ---------------------------------------------------------------------- */

double PairIcedemContact::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    if (setflag[j][i] == 0 && setflag[i][i] && setflag[j][j]) {
      // mixing: harmonic mean of stiffness (springs in series), mean damping
      ks[i][j] = 2.0 * ks[i][i] * ks[j][j] / (ks[i][i] + ks[j][j]);
      gamma[i][j] = 0.5 * (gamma[i][i] + gamma[j][j]);
    } else if (setflag[j][i] == 0) {
      error->all(FLERR, "pair_style icedem/contact: no pair_coeff for atom types {} {}", i, j);
    }
  }
  ks[j][i] = ks[i][j];
  gamma[j][i] = gamma[i][j];
  coeffs[i][j] = coeffs[j][i] = {ks[i][j], gamma[i][j]};
  double cut = maxrad_type[i] + maxrad_type[j];
  if (cut <= 0.0) cut = 2.0 * neighbor->skin;    // no discs yet: neighbour skin only
  return cut;
}

/* ---------------------------------------------------------------------- */

void PairIcedemContact::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (evflag) {
    if (force->newton_pair) eval<1, 1>();
    else eval<1, 0>();
  } else {
    if (force->newton_pair) eval<0, 1>();
    else eval<0, 0>();
  }
}

template <int EVFLAG, int NEWTON_PAIR> void PairIcedemContact::eval()
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const double *special_lj = force->special_lj;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double radi = radius[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      if (special_lj[sbmask(j)] == 0.0) continue;    // bonded: the beam acts
      j &= NEIGHMASK;
      const Vec2 d(x[j][0] - x[i][0], x[j][1] - x[i][1]);
      const double R = radi + radius[j];
      if (d.squaredNorm() >= R * R) continue;
      const Vec2 dv(v[j][0] - v[i][0], v[j][1] - v[i][1]);
      Vec2 fi;
      double e;
      if (!ICEDEM::contact_force(coeffs[itype][type[j]], R, d, dv, fi, e)) continue;
      f[i][0] += fi.x();
      f[i][1] += fi.y();
      if (NEWTON_PAIR || j < nlocal) {
        f[j][0] -= fi.x();
        f[j][1] -= fi.y();
      }
      if (EVFLAG)
        ev_tally_xyz(i, j, nlocal, NEWTON_PAIR, e, 0.0, fi.x(), fi.y(), 0.0, -d.x(), -d.y(), 0.0);
    }
  }
  if (vflag_fdotr) virial_fdotr_compute();
}

/* ---------------------------------------------------------------------- */

double PairIcedemContact::single(int i, int j, int itype, int jtype, double rsq,
                                 double /*factor_coul*/, double factor_lj, double &fforce)
{
  fforce = 0.0;
  if (factor_lj == 0.0) return 0.0;
  double **x = atom->x, **v = atom->v;
  const double R = atom->radius[i] + atom->radius[j];
  const Vec2 d(x[j][0] - x[i][0], x[j][1] - x[i][1]);
  const Vec2 dv(v[j][0] - v[i][0], v[j][1] - v[i][1]);
  Vec2 fi;
  double e = 0.0;
  if (!ICEDEM::contact_force(coeffs[itype][jtype], R, d, dv, fi, e)) return 0.0;
  // LAMMPS convention: force on i = del * fforce with del = x_i - x_j = -d
  fforce = -fi.dot(d) / d.squaredNorm();
  return e;
}

/* ---------------------------------------------------------------------- */

void PairIcedemContact::write_restart(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&ks[i][j], sizeof(double), 1, fp);
        fwrite(&gamma[i][j], sizeof(double), 1, fp);
      }
    }
}

void PairIcedemContact::read_restart(FILE *fp)
{
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) {
          utils::sfread(FLERR, &ks[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &gamma[i][j], sizeof(double), 1, fp, nullptr, error);
        }
        MPI_Bcast(&ks[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&gamma[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
}

void PairIcedemContact::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    utils::print(fp, "{} {:.17g} {:.17g}\n", i, ks[i][i], gamma[i][i]);
}

void PairIcedemContact::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      utils::print(fp, "{} {} {:.17g} {:.17g}\n", i, j, ks[i][j], gamma[i][j]);
}

/* ----------------------------------------------------------------------
   per type pair coefficients (compute icedem/dtcrit, fix adapt)
------------------------------------------------------------------------- */

void *PairIcedemContact::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "ks") == 0) return (void *) ks;
  if (strcmp(str, "gamma") == 0) return (void *) gamma;
  return nullptr;
}
