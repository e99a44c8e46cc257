/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(icedem/create_beams,IcedemCreateBeams);
// clang-format on
#else

#ifndef LMP_ICEDEM_CREATE_BEAMS_H
#define LMP_ICEDEM_CREATE_BEAMS_H

#include "command.h"

namespace LAMMPS_NS {

// icedem/create_beams group-ID C btype [maxbeams N] [tol T]
//
// Joins the discs of a group with beams of type btype along the edges of the
// Delaunay triangulation of their centres, accepted when d <= C (r1 + r2)
// (Riikila et al. 2015, Eq. 7).  The triangulation is the dual of the
// Voronoi diagram: each owned disc's Voronoi cell is cut out of a large
// square by the bisectors of all group discs (owned or ghost) within the
// ghost cutoff, nearest first; its edges name the Delaunay neighbours.
class IcedemCreateBeams : public Command {
 public:
  IcedemCreateBeams(class LAMMPS *);
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
