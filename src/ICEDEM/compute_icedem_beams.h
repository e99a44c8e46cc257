/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(icedem/beams,ComputeIcedemBeams);
// clang-format on
#else

#ifndef LMP_COMPUTE_ICEDEM_BEAMS_H
#define LMP_COMPUTE_ICEDEM_BEAMS_H

#include "compute.h"

namespace LAMMPS_NS {

// compute ID group icedem/beams: global vector of beam counts
//   [1] beams broken so far, [2] beams broken in the current step,
//   [3] beams present now
class ComputeIcedemBeams : public Compute {
 public:
  ComputeIcedemBeams(class LAMMPS *, int, char **);
  void init() override;
  void compute_vector() override;

 private:
  double values[3];
};

}    // namespace LAMMPS_NS

#endif
#endif
