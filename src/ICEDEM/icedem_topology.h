/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   Beam topology edits shared by the commands and fixes that create beams
   (icedem/create_beams, fix icedem/creep): append a beam to an owned atom's
   bond list, its 1-2 special list and its history slot.  With newton_bond
   off both atoms store the beam, so a caller adds it once on each side (the
   owner of each atom does its own side) and counts it once in atom->nbonds.
------------------------------------------------------------------------- */

#ifndef ICEDEM_TOPOLOGY_H
#define ICEDEM_TOPOLOGY_H

#include "lmptype.h"

namespace LAMMPS_NS {
class Atom;
class FixIcedemBeamHistory;
}    // namespace LAMMPS_NS

namespace ICEDEM {

enum AddBeamResult { ADD_OK = 0, ADD_EXISTS, ADD_NO_BOND_SLOT, ADD_NO_SPECIAL_SLOT };

// true if owned atom i already has an active beam to partner
bool has_beam(const LAMMPS_NS::Atom *atom, int i, LAMMPS_NS::tagint partner);

// Append a beam of type btype from owned atom i to partner (atom ID).  The
// new history slot (if hist is given) is marked "not yet seen", so the bond
// style makes the beam stress-free when it first evaluates it.  Nothing is
// changed unless ADD_OK is returned.  The caller must force a neighbour
// rebuild before the next force evaluation (bond list, special bits).
AddBeamResult add_beam(LAMMPS_NS::Atom *atom, LAMMPS_NS::FixIcedemBeamHistory *hist, int i,
                       LAMMPS_NS::tagint partner, int btype);

}    // namespace ICEDEM

#endif
