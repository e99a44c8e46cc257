/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#include "fix_icedem_beam_history.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neighbor.h"
#include "update.h"

#include "icedem_kernel.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static_assert(FixIcedemBeamHistory::NHIST == 1 + ICEDEM::REF_SIZE, "history layout");

/* ---------------------------------------------------------------------- */

FixIcedemBeamHistory::FixIcedemBeamHistory(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), hist(nullptr), bslot(nullptr), maxbondlist(0)
{
  if (narg != 3) error->all(FLERR, "Illegal fix ICEDEM_BEAM_HISTORY command (internal fix)");
  nslot = atom->bond_per_atom;
  if (nslot <= 0) error->all(FLERR, "bond_style icedem/beam needs bonds per atom > 0");

  restart_peratom = 1;
  create_attribute = 1;
  maxexchange = 1 + nslot * NHIST;

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; i++) set_arrays(i);
}

/* ---------------------------------------------------------------------- */

FixIcedemBeamHistory::~FixIcedemBeamHistory()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(hist);
  memory->destroy(bslot);
}

/* ---------------------------------------------------------------------- */

int FixIcedemBeamHistory::setmask()
{
  return PRE_NEIGHBOR | POST_NEIGHBOR | MIN_POST_NEIGHBOR;
}

/* ---------------------------------------------------------------------- */

void FixIcedemBeamHistory::init()
{
  if (atom->bond_per_atom != nslot)
    error->all(FLERR,
               "bond_style icedem/beam: bonds per atom changed from {} to {} after the beam "
               "history was created; set extra/bond/per/atom before the first run",
               nslot, atom->bond_per_atom);
}

/* ----------------------------------------------------------------------
   before the first neighbour build of a run, ghosts exist: check that every
   beam partner is within the communication cutoff (else LAMMPS would only
   report "Bond atoms missing")
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::setup_pre_neighbor()
{
  const int nlocal = atom->nlocal;
  const int *num_bond = atom->num_bond;
  tagint **bond_atom = atom->bond_atom;
  int **bond_type = atom->bond_type;
  double **x = atom->x;
  const double cut = MAX(comm->cutghostuser, neighbor->cutneighmax);

  double lmax = 0.0;
  int missing = 0;
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < num_bond[i]; m++) {
      if (bond_type[i][m] <= 0) continue;
      int j = atom->map(bond_atom[i][m]);
      if (j < 0) {
        missing = 1;
        continue;
      }
      j = domain->closest_image(i, j);
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = x[j][2] - x[i][2];
      lmax = MAX(lmax, sqrt(dx * dx + dy * dy + dz * dz));
    }
  double all[2] = {lmax, (double) missing}, tmp[2] = {lmax, (double) missing};
  MPI_Allreduce(tmp, all, 2, MPI_DOUBLE, MPI_MAX, world);
  if (all[1] > 0.0 || all[0] > cut)
    error->all(FLERR,
               "bond_style icedem/beam: communication cutoff {:.6g} is shorter than the longest "
               "beam{}; use comm_modify cutoff {:.6g} (longest beam plus skin, with margin)",
               cut, all[1] > 0.0 ? " (a beam partner is not even a ghost atom)"
                                 : fmt::format(" ({:.6g})", all[0]),
               (all[0] > 0.0 ? 1.25 * all[0] : 2.0 * cut) + neighbor->skin);
}

/* ---------------------------------------------------------------------- */

int FixIcedemBeamHistory::find_slot(int i, tagint partner) const
{
  const double *h = hist[i];
  for (int m = 0; m < atom->num_bond[i]; m++)
    if (atom->bond_atom[i][m] == partner && h[m * NHIST + HTAG] == (double) partner) return m;
  return -1;
}

/* ---------------------------------------------------------------------- */

void FixIcedemBeamHistory::share_reference(int owner, int m, int partner)
{
  if (partner >= atom->nlocal) return;
  const int k = find_slot(partner, atom->tag[owner]);
  if (k < 0) return;
  memcpy(ref(partner, k), ref(owner, m), ICEDEM::REF_SIZE * sizeof(double));
}

/* ----------------------------------------------------------------------
   make slot m of atom i hold the history of bond_atom[i][m]: other commands
   (delete_bonds, create_bonds, read_data add) edit bond_atom without us, so
   find each partner's data wherever it is and reset slots that are new
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::align_slots(int i)
{
  double *h = hist[i];
  const tagint *partner = atom->bond_atom[i];
  const int nb = atom->num_bond[i];
  for (int m = 0; m < nb; m++) {
    if (h[m * NHIST + HTAG] == (double) partner[m]) continue;
    int k;
    for (k = m + 1; k < nslot; k++)
      if (h[k * NHIST + HTAG] == (double) partner[m]) break;
    if (k < nslot) {
      for (int q = 0; q < NHIST; q++) std::swap(h[m * NHIST + q], h[k * NHIST + q]);
    } else {
      for (int q = 0; q < NHIST; q++) h[m * NHIST + q] = 0.0;
      h[m * NHIST + HTAG] = (double) partner[m];
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixIcedemBeamHistory::setup_post_neighbor()
{
  post_neighbor();
}

/* ----------------------------------------------------------------------
   map neighbor->bondlist entries to slots.  The loop repeats the order in
   which LAMMPS builds the bond list (ntopo bond_all / bond_partial with
   newton_bond off), so no search is needed; each entry is verified.
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::post_neighbor()
{
  const int nbondlist = neighbor->nbondlist;
  int **bondlist = neighbor->bondlist;
  if (nbondlist > maxbondlist) {
    maxbondlist = nbondlist + nbondlist / 4 + 64;
    memory->destroy(bslot);
    memory->create(bslot, maxbondlist, "icedem/beam:bslot");
  }

  const int nlocal = atom->nlocal;
  const int *num_bond = atom->num_bond;
  tagint **bond_atom = atom->bond_atom;
  int **bond_type = atom->bond_type;

  int n = 0, bad = 0;
  for (int i = 0; i < nlocal; i++) {
    align_slots(i);
    for (int m = 0; m < num_bond[i]; m++) {
      if (bond_type[i][m] <= 0) continue;
      int j = atom->map(bond_atom[i][m]);
      if (j < 0) continue;
      j = domain->closest_image(i, j);
      if (i < j) {
        if (n >= nbondlist || bondlist[n][0] != i || bondlist[n][1] != j) {
          bad = 1;
          break;
        }
        bslot[n++] = m;
      }
    }
    if (bad) break;
  }
  if (bad || n != nbondlist)
    error->one(FLERR,
               "bond_style icedem/beam: bond list of step {} does not match the atoms' bonds "
               "(is another command editing bonds during the run?)",
               update->ntimestep);
}

/* ---------------------------------------------------------------------- */

void FixIcedemBeamHistory::grow_arrays(int nmax)
{
  memory->grow(hist, nmax, nslot * NHIST, "icedem/beam:hist");
}

void FixIcedemBeamHistory::copy_arrays(int i, int j, int /*delflag*/)
{
  memcpy(hist[j], hist[i], nslot * NHIST * sizeof(double));
}

void FixIcedemBeamHistory::set_arrays(int i)
{
  memset(hist[i], 0, nslot * NHIST * sizeof(double));
}

int FixIcedemBeamHistory::pack_exchange(int i, double *buf)
{
  const int n = atom->num_bond[i] * NHIST;
  buf[0] = n;
  memcpy(&buf[1], hist[i], n * sizeof(double));
  return n + 1;
}

int FixIcedemBeamHistory::unpack_exchange(int nlocal, double *buf)
{
  const int n = static_cast<int>(buf[0]);
  set_arrays(nlocal);
  memcpy(hist[nlocal], &buf[1], n * sizeof(double));
  return n + 1;
}

int FixIcedemBeamHistory::pack_restart(int i, double *buf)
{
  const int n = atom->num_bond[i] * NHIST;
  buf[0] = n + 1;    // LAMMPS convention: first value = size including itself
  memcpy(&buf[1], hist[i], n * sizeof(double));
  return n + 1;
}

void FixIcedemBeamHistory::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  const int n = static_cast<int>(extra[nlocal][m]) - 1;
  set_arrays(nlocal);
  memcpy(hist[nlocal], &extra[nlocal][m + 1], n * sizeof(double));
}

int FixIcedemBeamHistory::size_restart(int i)
{
  return 1 + atom->num_bond[i] * NHIST;
}

int FixIcedemBeamHistory::maxsize_restart()
{
  return 1 + nslot * NHIST;
}

double FixIcedemBeamHistory::memory_usage()
{
  return (double) atom->nmax * nslot * NHIST * sizeof(double) + (double) maxbondlist * sizeof(int);
}
