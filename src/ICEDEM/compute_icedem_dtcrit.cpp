/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   compute icedem/dtcrit: an upper bound of the highest angular frequency of
   the linearised disc network (beams at their reference state, overlapping
   contacts), turned into the critical time step of fix icedem/nve.

   Per beam, in (u_a, w_a, phi_a, u_b, w_b, phi_b) with u along and w across
   the beam (doc/compute_icedem_dtcrit.md has the derivation):
     K = ks/l0^2 e e^T + kb (ja ja^T + jb jb^T),
     e  = (-1, 0, 0, 1, 0, 0), ja = (0, 1/l0, 1, 0, -1/l0, 0),
     jb = (0, 1/l0, 0, 0, -1/l0, 1);
   the damping matrix C has the same form with (s_mu l0^2, b_mu).  With
   M = diag(m, m, I, ...) the block Gershgorin theorem (2x2 translation
   block and 1x1 rotation block per disc) bounds the largest eigenvalue of
   M^-1/2 K M^-1/2 by Lambda and that of M^-1/2 C M^-1/2 by Gamma.  The
   explicit scheme with damping taken at the start of the step is stable for
   Lambda dt^2 + 2 Gamma dt < 4, i.e. dt < 4 / (Gamma + sqrt(Gamma^2 + 4 Lambda)).
------------------------------------------------------------------------- */

#include "compute_icedem_dtcrit.h"

#include "atom.h"
#include "bond.h"
#include "comm.h"
#include "error.h"
#include "fix_icedem_beam_history.h"
#include "force.h"
#include "icedem_kernel.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;


namespace {
// per-disc row sums of one matrix (stiffness or damping); see bounds()
struct Row {
  double txx, txy, tyy;    // own 2x2 translation block (not yet mass-scaled)
  double toff;             // sum of |off-diagonal blocks| of the translation row, mass-scaled
  double rdiag;            // own rotation entry (not yet divided by I)
  double roff;             // sum of |off-diagonal entries| of the rotation row, mass-scaled
};

// add one spring (axial coefficient kax [force/length], bending coefficient
// kbe [energy], reference length l0, direction rx, ry) to row i; m, I of disc
// i and j (the partner)
inline void add_spring(Row &R, double kax, double kbe, double l0, double rx, double ry, double mi,
                       double Ii, double mj, double Ij)
{
  const double kl = 2.0 * kbe / (l0 * l0);    // lateral stiffness of the bending part
  // kax r r^T + kl s s^T, s = (-ry, rx)
  R.txx += kax * rx * rx + kl * ry * ry;
  R.txy += (kax - kl) * rx * ry;
  R.tyy += kax * ry * ry + kl * rx * rx;
  const double c = kbe / l0;    // translation-rotation coupling entries
  R.toff += (kax > kl ? kax : kl) / sqrt(mi * mj) + c / sqrt(mi * Ii) + c / sqrt(mi * Ij);
  R.rdiag += kbe;
  R.roff += c / sqrt(Ii * mi) + c / sqrt(Ii * mj);
}

inline double row_bound(const Row &R, double m, double I)
{
  const double h = 0.5 * (R.txx + R.tyy), g = 0.5 * (R.txx - R.tyy);
  const double tmax = h + sqrt(g * g + R.txy * R.txy);
  const double trans = tmax / m + R.toff;
  const double rot = R.rdiag / I + R.roff;
  return trans > rot ? trans : rot;
}

// critical step of x'' = -lam x - gam x' with the explicit scheme
inline double critical_step(double lam, double gam)
{
  if (!(lam > 0.0) && !(gam > 0.0)) return INFINITY;
  return 4.0 / (gam + sqrt(gam * gam + 4.0 * lam));
}
}    // namespace

/* ---------------------------------------------------------------------- */

ComputeIcedemDtcrit::ComputeIcedemDtcrit(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), safety(1.0), dtcrit(0.0), list(nullptr), bond(nullptr),
    pair(nullptr), history(nullptr), last_step(-1)
{
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "safety") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "compute icedem/dtcrit: keyword safety needs a value");
      safety = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(safety > 0.0))
        error->all(FLERR, "compute icedem/dtcrit: safety must be > 0 (got {})", safety);
      iarg += 2;
    } else {
      error->all(FLERR, "compute icedem/dtcrit: unknown keyword {}", arg[iarg]);
    }
  }
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "compute icedem/dtcrit requires atom attributes radius and rmass "
                      "(use atom_style bpm/sphere)");

  scalar_flag = vector_flag = 1;
  size_vector = 4;
  extscalar = extvector = 0;
  for (double &v : values) v = 0.0;
  vector = values;
}

/* ---------------------------------------------------------------------- */

void ComputeIcedemDtcrit::init()
{
  bond = nullptr;
  history = nullptr;
  if (force->bond && force->bond_match("icedem/beam")) {
    bond = force->bond;
    history = FixIcedemBeamHistory::get(lmp, false);
  } else if (force->bond && comm->me == 0) {
    error->warning(FLERR, "compute icedem/dtcrit: bond style {} is not icedem/beam; its bonds "
                          "are not included", force->bond_style);
  }

  pair = force->pair_match("icedem/contact", 1);
  if (pair) {
    neighbor->add_request(this, NeighConst::REQ_FULL | NeighConst::REQ_OCCASIONAL |
                                    NeighConst::REQ_SIZE);
  } else if (force->pair && strcmp(force->pair_style, "zero") != 0 && comm->me == 0) {
    error->warning(FLERR, "compute icedem/dtcrit: pair style {} is not icedem/contact; its "
                          "contacts are not included", force->pair_style);
  }
}

void ComputeIcedemDtcrit::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

/* ----------------------------------------------------------------------
   Lambda (stiffness) and Gamma (damping) bounds over the discs of the group,
   including beams (axial part if axial, bending part if bending) and
   overlapping contacts (if axial)
------------------------------------------------------------------------- */

void ComputeIcedemDtcrit::bounds(bool axial, bool bending, double &lam, double &gam)
{
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  std::vector<Row> K(nlocal, Row{0, 0, 0, 0, 0, 0}), C(nlocal, Row{0, 0, 0, 0, 0, 0});
  auto inertia = [&](int i) { return 0.5 * rmass[i] * radius[i] * radius[i]; };

  if (bond) {
    int dim;
    const double *ks = (const double *) bond->extract("ks", dim);
    const double *kb = (const double *) bond->extract("kb", dim);
    const double *smu = (const double *) bond->extract("s_mu", dim);
    const double *bmu = (const double *) bond->extract("b_mu", dim);
    int **bondlist = neighbor->bondlist;
    const int nbondlist = neighbor->nbondlist;
    for (int n = 0; n < nbondlist; n++) {
      const int type = bondlist[n][2];
      if (type <= 0) continue;
      int a = bondlist[n][0], b = bondlist[n][1];
      double l0 = history ? history->entry_ref(n, a)[ICEDEM::REF_L0] : 0.0;
      if (tag[a] > tag[b]) std::swap(a, b);
      const double dx = x[b][0] - x[a][0], dy = x[b][1] - x[a][1];
      const double l = sqrt(dx * dx + dy * dy);
      if (!(l0 > 0.0)) l0 = l;    // not evaluated yet: stress-free now
      if (!(l0 > 0.0)) continue;
      const double rx = (l > 0.0) ? dx / l : 1.0, ry = (l > 0.0) ? dy / l : 0.0;
      const double kax = axial ? ks[type] / (l0 * l0) : 0.0;
      const double kbe = bending ? kb[type] : 0.0;
      const double cax = axial ? smu[type] : 0.0;
      const double cbe = bending ? bmu[type] : 0.0;
      const double ma = rmass[a], mb = rmass[b], Ia = inertia(a), Ib = inertia(b);
      if (a < nlocal && (mask[a] & groupbit)) {
        add_spring(K[a], kax, kbe, l0, rx, ry, ma, Ia, mb, Ib);
        add_spring(C[a], cax, cbe, l0, rx, ry, ma, Ia, mb, Ib);
      }
      if (b < nlocal && (mask[b] & groupbit)) {
        add_spring(K[b], kax, kbe, l0, rx, ry, mb, Ib, ma, Ia);
        add_spring(C[b], cax, cbe, l0, rx, ry, mb, Ib, ma, Ia);
      }
    }
  }

  if (pair && list && axial) {
    int dim;
    double **ks = (double **) pair->extract("ks", dim);
    double **gamma = (double **) pair->extract("gamma", dim);
    const int *type = atom->type;
    const double *special_lj = force->special_lj;
    if (ks && gamma) {
      for (int ii = 0; ii < list->inum; ii++) {
        const int i = list->ilist[ii];
        if (!(mask[i] & groupbit)) continue;
        const int *jlist = list->firstneigh[i];
        for (int jj = 0; jj < list->numneigh[i]; jj++) {
          int j = jlist[jj];
          if (special_lj[sbmask(j)] == 0.0) continue;    // bonded: a beam, counted above
          j &= NEIGHMASK;
          const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
          const double R = radius[i] + radius[j];
          const double rsq = dx * dx + dy * dy;
          if (rsq >= R * R || !(rsq > 0.0)) continue;
          const double l = sqrt(rsq);
          const int ti = type[i], tj = type[j];
          add_spring(K[i], ks[ti][tj] / (R * R), 0.0, R, dx / l, dy / l, rmass[i], inertia(i),
                     rmass[j], inertia(j));
          add_spring(C[i], gamma[ti][tj], 0.0, R, dx / l, dy / l, rmass[i], inertia(i),
                     rmass[j], inertia(j));
        }
      }
    }
  }

  double local[2] = {0.0, 0.0}, global[2];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double m = rmass[i], I = inertia(i);
    local[0] = MAX(local[0], row_bound(K[i], m, I));
    local[1] = MAX(local[1], row_bound(C[i], m, I));
  }
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_MAX, world);
  lam = global[0];
  gam = global[1];
}

/* ---------------------------------------------------------------------- */

void ComputeIcedemDtcrit::evaluate()
{
  if (pair && list) neighbor->build_one(list);
  double lam, gam, lax, gax, lbe, gbe;
  bounds(true, true, lam, gam);
  bounds(true, false, lax, gax);
  bounds(false, true, lbe, gbe);
  dtcrit = critical_step(lam, gam);
  values[0] = critical_step(lax, gax);
  values[1] = critical_step(lbe, gbe);
  values[2] = update->dt / dtcrit;
  values[3] = critical_step(lam, 0.0);
}

double ComputeIcedemDtcrit::compute_scalar()
{
  invoked_scalar = update->ntimestep;
  evaluate();
  scalar = safety * dtcrit;
  return scalar;
}

void ComputeIcedemDtcrit::compute_vector()
{
  invoked_vector = update->ntimestep;
  evaluate();
  vector = values;
}
