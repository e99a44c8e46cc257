/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   pair_style icedem/contact: overlapping unbonded discs repel with the
   repulsive part of the beam law (l0 = r1 + r2, force ks eps / l0) plus
   normal damping like Eq. 3.  The law is ICEDEM::contact_force
   (icedem_kernel.h).  Bonded pairs (special weight 0) are skipped.
   Optional tangential Coulomb friction (ICEDEM::friction_force) with a
   per-contact spring kept by fix ICEDEM_CONTACT_HISTORY; then a full
   neighbour list is used and each owned atom evaluates its contacts itself
   in atom-ID order, so every copy of a contact does the same arithmetic.
------------------------------------------------------------------------- */

#include "pair_icedem_contact.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "fix_icedem_contact_history.h"
#include "icedem_internal_fix.h"
#include "icedem_names.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using ICEDEM::Vec2;

static const char *const HISTORY_ID = ICEDEM::CONTACT_HISTORY_ID;

/* ---------------------------------------------------------------------- */

PairIcedemContact::PairIcedemContact(LAMMPS *lmp) :
    Pair(lmp), ks(nullptr), gamma(nullptr), coeffs(nullptr), maxrad_type(nullptr),
    fricflag(nullptr), mu(nullptr), kt(nullptr), gt(nullptr), fcoeffs(nullptr), maxcontacts(16),
    friction(false), history(nullptr)
{
  single_enable = 1;
  restartinfo = 1;
  finitecutflag = 1;
  writedata = 1;
  // pvector: 0 = slip work dissipated by friction so far, 1 = tangential spring energy
  nextra = 2;
  pvector = new double[nextra];
  pvector[0] = pvector[1] = 0.0;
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
    memory->destroy(fricflag);
    memory->destroy(mu);
    memory->destroy(kt);
    memory->destroy(gt);
    memory->destroy(fcoeffs);
  }
  delete[] pvector;
  if (modify && modify->get_fix_by_id(HISTORY_ID)) modify->delete_fix(HISTORY_ID);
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
  memory->create(fricflag, n, n, "pair:fricflag");
  memory->create(mu, n, n, "pair:mu");
  memory->create(kt, n, n, "pair:kt");
  memory->create(gt, n, n, "pair:gt");
  memory->create(fcoeffs, n, n, "pair:fcoeffs");
  for (int i = 0; i < n; i++) {
    maxrad_type[i] = 0.0;
    for (int j = 0; j < n; j++) {
      setflag[i][j] = 0;
      ks[i][j] = gamma[i][j] = 0.0;
      coeffs[i][j] = {0.0, 0.0};
      fricflag[i][j] = 0;
      mu[i][j] = kt[i][j] = gt[i][j] = 0.0;
      fcoeffs[i][j] = {-1.0, 0.0, 0.0};
    }
  }
}

/* ---------------------------------------------------------------------- */

void PairIcedemContact::settings(int narg, char **arg)
{
  maxcontacts = 16;
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "max/contacts") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "pair_style icedem/contact: keyword max/contacts needs a value");
      maxcontacts = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (maxcontacts < 1)
        error->all(FLERR, "pair_style icedem/contact: max/contacts must be >= 1 (got {})",
                   maxcontacts);
      iarg += 2;
    } else
      error->all(FLERR, "Unknown pair_style icedem/contact keyword: {}", arg[iarg]);
  }
  // the contact history, made now (also before the box: pair_style before
  // read_data ... fix ICEDEM_CONTACT_HISTORY NULL IcedemContacts); init_style
  // removes it again when no type pair has friction
  if (!modify->get_fix_by_id(HISTORY_ID))
    ICEDEM::add_internal_fix(lmp, fmt::format("{} all {} {}", HISTORY_ID, HISTORY_ID, maxcontacts));
}

/* ----------------------------------------------------------------------
   pair_coeff I J ks gamma_n [friction mu kt [gt]]
------------------------------------------------------------------------- */

void PairIcedemContact::coeff(int narg, char **arg)
{
  if (narg < 4 || (narg > 4 && strcmp(arg[4], "friction") != 0) || narg > 8)
    error->all(FLERR,
               "pair_coeff for icedem/contact needs 4 values: I J ks gamma_n (got {}), optionally "
               "followed by: friction mu kt [gt]",
               narg);
  int fric = 0;
  double mu_one = 0.0, kt_one = 0.0, gt_one = 0.0;
  if (narg > 4) {
    if (narg < 7)
      error->all(FLERR,
                 "pair_coeff icedem/contact: keyword friction needs mu kt [gt] (got {} values)",
                 narg - 5);
    fric = 1;
    mu_one = utils::numeric(FLERR, arg[5], false, lmp);
    kt_one = utils::numeric(FLERR, arg[6], false, lmp);
    if (narg == 8) gt_one = utils::numeric(FLERR, arg[7], false, lmp);
    if (!(mu_one >= 0.0))
      error->all(FLERR, "pair_coeff icedem/contact: friction mu must be >= 0 (got {})", mu_one);
    if (!(kt_one > 0.0))
      error->all(FLERR, "pair_coeff icedem/contact: friction kt must be > 0 (got {})", kt_one);
    if (!(gt_one >= 0.0))
      error->all(FLERR, "pair_coeff icedem/contact: friction gt must be >= 0 (got {})", gt_one);
  }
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
      fricflag[i][j] = fric;
      mu[i][j] = mu_one;
      kt[i][j] = kt_one;
      gt[i][j] = gt_one;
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

  // friction: any type pair with it?  (init_one has not run yet; mixed
  // pairs have friction only if both pure types have it, see init_one)
  const int nt = atom->ntypes;
  friction = false;
  for (int i = 1; i <= nt; i++)
    for (int j = i; j <= nt; j++)
      if ((setflag[i][j] && fricflag[i][j]) ||
          (!setflag[i][j] && setflag[i][i] && setflag[j][j] && fricflag[i][i] && fricflag[j][j]))
        friction = true;

  if (!friction) {
    neighbor->add_request(this, NeighConst::REQ_SIZE);
    no_virial_fdotr_compute = 0;
    if (modify->get_fix_by_id(HISTORY_ID)) modify->delete_fix(HISTORY_ID);
    history = nullptr;
  } else {
    if (!atom->omega_flag || !atom->torque_flag)
      error->all(FLERR, "pair_style icedem/contact with friction requires atom attributes omega "
                        "and torque (atom_style bpm/sphere)");
    // full list: forces go to the owned atom only, so f dot r misses ghosts
    neighbor->add_request(this, NeighConst::REQ_SIZE | NeighConst::REQ_FULL);
    no_virial_fdotr_compute = 1;
    history = dynamic_cast<FixIcedemContactHistory *>(modify->get_fix_by_id(HISTORY_ID));
    if (history && history->maxc != maxcontacts)
      error->all(FLERR,
                 "pair_style icedem/contact: max/contacts changed from {} to {} while contact "
                 "history exists (define pair_style anew)",
                 history->maxc, maxcontacts);
    if (!history)
      history = dynamic_cast<FixIcedemContactHistory *>(modify->add_fix(
          fmt::format("{} all {} {}", HISTORY_ID, HISTORY_ID, maxcontacts)));
    if (!history) error->all(FLERR, "pair_style icedem/contact could not create its history fix");
    history->data_section(true);
  }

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
      // friction only if both types have it: mean mu and gt, kt in series
      fricflag[i][j] = fricflag[i][i] && fricflag[j][j];
      if (fricflag[i][j]) {
        mu[i][j] = 0.5 * (mu[i][i] + mu[j][j]);
        kt[i][j] = 2.0 * kt[i][i] * kt[j][j] / (kt[i][i] + kt[j][j]);
        gt[i][j] = 0.5 * (gt[i][i] + gt[j][j]);
      }
    } else if (setflag[j][i] == 0) {
      error->all(FLERR, "pair_style icedem/contact: no pair_coeff for atom types {} {}", i, j);
    }
  }
  ks[j][i] = ks[i][j];
  gamma[j][i] = gamma[i][j];
  coeffs[i][j] = coeffs[j][i] = {ks[i][j], gamma[i][j]};
  fricflag[j][i] = fricflag[i][j];
  mu[j][i] = mu[i][j];
  kt[j][i] = kt[i][j];
  gt[j][i] = gt[i][j];
  if (fricflag[i][j]) fcoeffs[i][j] = fcoeffs[j][i] = {mu[i][j], kt[i][j], gt[i][j]};
  else fcoeffs[i][j] = fcoeffs[j][i] = {-1.0, 0.0, 0.0};
  double cut = maxrad_type[i] + maxrad_type[j];
  if (cut <= 0.0) cut = 2.0 * neighbor->skin;    // no discs yet: neighbour skin only
  return cut;
}

/* ---------------------------------------------------------------------- */

void PairIcedemContact::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (friction) {
    if (!history || !history->aligned())
      error->all(FLERR, "pair_style icedem/contact: contact history is not set up");
    if (evflag) eval_friction<1>();
    else eval_friction<0>();
    pvector[0] = history->slip_local;
    return;
  }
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

/* ----------------------------------------------------------------------
   with friction: full list, every owned atom i evaluates each contact in
   atom-ID order (disc a = lower ID) and keeps only its own share, so the
   two evaluations of a pair (same rank or two ranks) are bit-identical;
   energy, virial, slip work and spring energy are tallied half per visit
------------------------------------------------------------------------- */

template <int EVFLAG> void PairIcedemContact::eval_friction()
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const double *special_lj = force->special_lj;
  // the force evaluation in the setup of a run repeats the last one of the
  // previous run: it must not advance the springs (dt = 0, nothing stored)
  const bool advance = !update->setupflag;
  const double dt = advance ? update->dt : 0.0;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  double slip = 0.0, spring = 0.0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    double *xi = history->xi_of(ii);
    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      if (special_lj[sbmask(j)] == 0.0) {    // bonded: the beam acts
        xi[jj] = 0.0;
        continue;
      }
      j &= NEIGHMASK;
      const bool ilow = tag[i] < tag[j];
      const int a = ilow ? i : j, b = ilow ? j : i;
      const double ra = radius[a], rb = radius[b];
      const Vec2 d(x[b][0] - x[a][0], x[b][1] - x[a][1]);
      const double R = ra + rb;
      if (d.squaredNorm() >= R * R) {
        xi[jj] = 0.0;    // apart: the next touch starts a fresh spring
        continue;
      }
      const Vec2 dv(v[b][0] - v[a][0], v[b][1] - v[a][1]);
      Vec2 fa;
      double e;
      if (!ICEDEM::contact_force(coeffs[type[a]][type[b]], R, d, dv, fa, e)) {
        xi[jj] = 0.0;
        continue;
      }
      const ICEDEM::FrictionCoeff &fc = fcoeffs[type[a]][type[b]];
      double ft = 0.0;
      if (fc.mu >= 0.0) {
        const Vec2 r = d / d.norm();
        const Vec2 s(-r.y(), r.x());
        const double fn = -fa.dot(r);    // repulsive normal force incl. damping
        const double vt = dv.dot(s) - (omega[a][2] * ra + omega[b][2] * rb);
        double w, xil = xi[jj];
        ft = ICEDEM::friction_force(fc, fn, vt, dt, xil, w);
        fa += ft * s;
        if (advance) {
          xi[jj] = xil;
          slip += w;
        }
        if (EVFLAG) spring += 0.5 * fc.kt * xil * xil;
      }
      // force and torque on i only
      if (ilow) {
        f[i][0] += fa.x();
        f[i][1] += fa.y();
        torque[i][2] += ra * ft;
      } else {
        f[i][0] -= fa.x();
        f[i][1] -= fa.y();
        torque[i][2] += rb * ft;
      }
      if (EVFLAG) {
        // del = x_i - x_j, force on i
        if (ilow) ev_tally_xyz_full(i, e, 0.0, fa.x(), fa.y(), 0.0, -d.x(), -d.y(), 0.0);
        else ev_tally_xyz_full(i, e, 0.0, -fa.x(), -fa.y(), 0.0, d.x(), d.y(), 0.0);
      }
    }
  }
  history->slip_local += 0.5 * slip;
  pvector[1] = 0.5 * spring;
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
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&ks[i][j], sizeof(double), 1, fp);
        fwrite(&gamma[i][j], sizeof(double), 1, fp);
        fwrite(&fricflag[i][j], sizeof(int), 1, fp);
        fwrite(&mu[i][j], sizeof(double), 1, fp);
        fwrite(&kt[i][j], sizeof(double), 1, fp);
        fwrite(&gt[i][j], sizeof(double), 1, fp);
      }
    }
}

void PairIcedemContact::write_restart_settings(FILE *fp)
{
  fwrite(&maxcontacts, sizeof(int), 1, fp);
}

void PairIcedemContact::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) utils::sfread(FLERR, &maxcontacts, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&maxcontacts, 1, MPI_INT, 0, world);
}

void PairIcedemContact::read_restart(FILE *fp)
{
  read_restart_settings(fp);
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
          utils::sfread(FLERR, &fricflag[i][j], sizeof(int), 1, fp, nullptr, error);
          utils::sfread(FLERR, &mu[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &kt[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &gt[i][j], sizeof(double), 1, fp, nullptr, error);
        }
        MPI_Bcast(&ks[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&gamma[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&fricflag[i][j], 1, MPI_INT, 0, world);
        MPI_Bcast(&mu[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&kt[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&gt[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
}

void PairIcedemContact::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    utils::print(fp, "{} {:.17g} {:.17g}", i, ks[i][i], gamma[i][i]);
    if (fricflag[i][i])
      utils::print(fp, " friction {:.17g} {:.17g} {:.17g}", mu[i][i], kt[i][i], gt[i][i]);
    utils::print(fp, "\n");
  }
}

void PairIcedemContact::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
    {
      utils::print(fp, "{} {} {:.17g} {:.17g}", i, j, ks[i][j], gamma[i][j]);
      if (fricflag[i][j])
        utils::print(fp, " friction {:.17g} {:.17g} {:.17g}", mu[i][j], kt[i][j], gt[i][j]);
      utils::print(fp, "\n");
    }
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
