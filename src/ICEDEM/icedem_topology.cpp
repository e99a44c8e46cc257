/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#include "icedem_topology.h"

#include "atom.h"
#include "fix_icedem_beam_history.h"

using namespace LAMMPS_NS;

namespace ICEDEM {

bool has_beam(const Atom *atom, int i, tagint partner)
{
  const int nb = atom->num_bond[i];
  for (int m = 0; m < nb; m++)
    if (atom->bond_atom[i][m] == partner && atom->bond_type[i][m] > 0) return true;
  return false;
}

AddBeamResult add_beam(Atom *atom, FixIcedemBeamHistory *hist, int i, tagint partner, int btype)
{
  if (has_beam(atom, i, partner)) return ADD_EXISTS;
  const int m = atom->num_bond[i];
  if (m >= atom->bond_per_atom) return ADD_NO_BOND_SLOT;
  if (hist && m >= hist->nslot) return ADD_NO_BOND_SLOT;

  // 1-2 special list: insert after the existing 1-2 entries, shift 1-3/1-4
  int *ns = atom->nspecial[i];
  tagint *sp = atom->special[i];
  bool special_present = false;
  for (int k = 0; k < ns[0]; k++)
    if (sp[k] == partner) special_present = true;
  if (!special_present) {
    if (ns[2] >= atom->maxspecial) return ADD_NO_SPECIAL_SLOT;
    for (int q = ns[2]; q > ns[0]; q--) sp[q] = sp[q - 1];
    sp[ns[0]] = partner;
    ns[0]++;
    ns[1]++;
    ns[2]++;
  }

  atom->bond_type[i][m] = btype;
  atom->bond_atom[i][m] = partner;
  atom->num_bond[i] = m + 1;

  if (hist) {
    // fresh slot: partner tag set, reference "not yet seen" (l0 = 0); also
    // forget any stale copy of an earlier beam to the same partner further
    // down the slots, so align_slots() cannot pick it up
    double *h = hist->hist[i];
    const int NH = FixIcedemBeamHistory::NHIST;
    for (int k = m + 1; k < hist->nslot; k++)
      if (h[k * NH + FixIcedemBeamHistory::HTAG] == (double) partner)
        h[k * NH + FixIcedemBeamHistory::HTAG] = 0.0;
    for (int q = 0; q < NH; q++) h[m * NH + q] = 0.0;
    h[m * NH + FixIcedemBeamHistory::HTAG] = (double) partner;
  }
  return ADD_OK;
}

}    // namespace ICEDEM
