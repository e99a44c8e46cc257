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

#include <utility>
#include <vector>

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

 private:
  struct Settings {
    const char *group = nullptr;
    int igroup = -1, groupbit = 0, btype = 1, maxbeams = -1;
    double C = 0.0, tol = 1.0e-9;
    bigint ngroup = 0;
    double R = 0.0, rmax = 0.0;    // ghost cutoff, largest disc radius of the group
  };
  struct Pair {
    tagint lo, hi;
    int j;    // local index of hi's image (owned or ghost) in the decision
  };
  struct Edit {
    int i;    // owned atom
    tagint partner;
    bool low;    // i is the lower ID (counts the beam)
  };
  struct Report {
    bigint ncand = 0, nuncertain = 0;
    double rho_uncertain = 0.0, lbeam_max = 0.0;
  };
  class FixIcedemBeamHistory *hist;

  Settings parse(int, char **);
  void candidates(Settings &);
  std::vector<Pair> delaunay(const Settings &, Report &);
  std::vector<Edit> exchange(const std::vector<Pair> &);
  void check_capacity(const Settings &, const std::vector<Edit> &);
  void apply(const Settings &, const std::vector<Edit> &, const Report &);
};

}    // namespace LAMMPS_NS

#endif
#endif
