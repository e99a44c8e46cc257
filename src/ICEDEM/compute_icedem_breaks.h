/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(icedem/breaks,ComputeIcedemBreaks);
// clang-format on
#else

#ifndef LMP_COMPUTE_ICEDEM_BREAKS_H
#define LMP_COMPUTE_ICEDEM_BREAKS_H

#include "compute.h"

namespace LAMMPS_NS {

// compute ID group icedem/breaks: local array of the beams broken since the
// previous invocation, 7 columns: step id1 id2 x y energy mode
class ComputeIcedemBreaks : public Compute {
 public:
  ComputeIcedemBreaks(class LAMMPS *, int, char **);
  ~ComputeIcedemBreaks() override;
  void init() override;
  void compute_local() override;
  double memory_usage() override;

 private:
  int nmax;
  class FixIcedemBeamHistory *history;
};

}    // namespace LAMMPS_NS

#endif
#endif
