/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   Fragments of the beam network.  LAMMPS' compute fragment/atom walks the
   special lists with a work stack of nmax entries that holds an atom once
   per bond end that reaches it before it is visited; on a dense lattice of
   one large fragment (5-6 beams per disc, more than nmax/5 discs) that
   stack overruns its allocation.  This compute needs no stack: union-find
   with path halving over the active beams (type > 0, so beams broken in
   this step no longer join their discs), all images of one atom merged
   through its canonical index atom->map(tag).
------------------------------------------------------------------------- */

#include "compute_icedem_fragments.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;

ComputeIcedemFragments::ComputeIcedemFragments(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), label(nullptr), parent(nullptr), rootmin(nullptr)
{
  if (narg != 3)
    error->all(FLERR, "compute icedem/fragments takes no arguments "
                      "(compute ID group icedem/fragments)");
  if (atom->molecular != Atom::MOLECULAR || !atom->num_bond)
    error->all(FLERR, "compute icedem/fragments requires an atom style with bonds "
                      "(atom_style bpm/sphere)");
  peratom_flag = 1;
  size_peratom_cols = 0;
  scalar_flag = 1;
  extscalar = 0;
  comm_forward = 1;
}

ComputeIcedemFragments::~ComputeIcedemFragments()
{
  memory->destroy(label);
  memory->destroy(parent);
  memory->destroy(rootmin);
}

void ComputeIcedemFragments::init()
{
  if (atom->tag_enable == 0)
    error->all(FLERR, "compute icedem/fragments requires atom IDs");
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "compute icedem/fragments requires an atom map (atom_modify map yes)");
}

int ComputeIcedemFragments::find(int i)
{
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void ComputeIcedemFragments::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(label);
    memory->destroy(parent);
    memory->destroy(rootmin);
    memory->create(label, nmax, "icedem/fragments:label");
    memory->create(parent, nmax, "icedem/fragments:parent");
    memory->create(rootmin, nmax, "icedem/fragments:rootmin");
    vector_atom = label;
  }

  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const tagint *tag = atom->tag;
  const int *mask = atom->mask;
  const int *num_bond = atom->num_bond;
  int **bond_type = atom->bond_type;
  tagint **bond_atom = atom->bond_atom;

  // canonical index of every image: the one atom->map() returns for its ID
  for (int i = 0; i < nall; i++) {
    parent[i] = i;
    label[i] = (mask[i] & groupbit) ? (double) tag[i] : 0.0;
  }
  for (int i = 0; i < nall; i++) {
    const int c = atom->map(tag[i]);
    if (c >= 0 && c != i) {
      const int a = find(i), b = find(c);
      if (a != b) parent[a < b ? b : a] = a < b ? a : b;
    }
  }
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int m = 0; m < num_bond[i]; m++) {
      if (bond_type[i][m] <= 0) continue;
      const int k = atom->map(bond_atom[i][m]);
      if (k < 0 || !(mask[k] & groupbit)) continue;
      const int a = find(i), b = find(k);
      if (a != b) parent[a < b ? b : a] = a < b ? a : b;
    }
  }
  for (int i = 0; i < nall; i++) parent[i] = find(i);

  // smallest label per set; ghosts bring the labels their owners found
  while (true) {
    for (int i = 0; i < nall; i++) rootmin[i] = 1.0e300;
    for (int i = 0; i < nall; i++)
      if (mask[i] & groupbit) {
        const int r = parent[i];
        if (label[i] < rootmin[r]) rootmin[r] = label[i];
      }
    int change = 0;
    for (int i = 0; i < nall; i++)
      if (mask[i] & groupbit) {
        const double v = rootmin[parent[i]];
        if (v != label[i]) {
          label[i] = v;
          if (i < nlocal) change = 1;
        }
      }
    comm->forward_comm(this);
    // a ghost whose owner knows a smaller label changes its set next round
    for (int i = nlocal; i < nall && !change; i++)
      if ((mask[i] & groupbit) && label[i] < rootmin[parent[i]]) change = 1;
    int anychange = 0;
    MPI_Allreduce(&change, &anychange, 1, MPI_INT, MPI_MAX, world);
    if (!anychange) break;
  }
}

double ComputeIcedemFragments::compute_scalar()
{
  invoked_scalar = update->ntimestep;
  if (invoked_peratom != update->ntimestep) compute_peratom();
  bigint n = 0, all = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && label[i] == (double) atom->tag[i]) n++;
  MPI_Allreduce(&n, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  scalar = (double) all;
  return scalar;
}

int ComputeIcedemFragments::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  for (int k = 0; k < n; k++) buf[k] = label[list[k]];
  return n;
}

void ComputeIcedemFragments::unpack_forward_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++)
    if (buf[k] < label[first + k]) label[first + k] = buf[k];
}

double ComputeIcedemFragments::memory_usage()
{
  return (double) nmax * (2 * sizeof(double) + sizeof(int));
}
