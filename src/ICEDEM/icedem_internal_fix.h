/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   The internal fixes of the styles (beam history, contact history) are made
   by the style commands, also before the box exists (pair_style and
   bond_style before read_data, so that read_data ... fix ID NULL SECTION can
   fill them).  LAMMPS allows only a few fix styles before the box; these
   fixes need no box, so the box flag is raised for the moment of creation.
------------------------------------------------------------------------- */

#ifndef ICEDEM_INTERNAL_FIX_H
#define ICEDEM_INTERNAL_FIX_H

#include "domain.h"
#include "lammps.h"
#include "modify.h"

#include <string>

namespace ICEDEM {

inline LAMMPS_NS::Fix *add_internal_fix(LAMMPS_NS::LAMMPS *lmp, const std::string &args)
{
  const int box = lmp->domain->box_exist;
  lmp->domain->box_exist = 1;
  LAMMPS_NS::Fix *fix = lmp->modify->add_fix(args);
  lmp->domain->box_exist = box;
  return fix;
}

}    // namespace ICEDEM

#endif
