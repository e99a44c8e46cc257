/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(icedem/dtcrit,ComputeIcedemDtcrit);
// clang-format on
#else

#ifndef LMP_COMPUTE_ICEDEM_DTCRIT_H
#define LMP_COMPUTE_ICEDEM_DTCRIT_H

#include "compute.h"

namespace LAMMPS_NS {

// compute ID group icedem/dtcrit [safety S]
//   scalar: S * estimated critical time step of fix icedem/nve
//   vector: [1] axial springs only (beam ks + contacts, with their damping)
//           [2] bending only (beam kb, with b_mu)
//           [3] dt / dtcrit (current timestep over the unscaled estimate)
//           [4] estimate without any damping
class ComputeIcedemDtcrit : public Compute {
 public:
  ComputeIcedemDtcrit(class LAMMPS *, int, char **);
  void init() override;
  void init_list(int, class NeighList *) override;
  double compute_scalar() override;
  void compute_vector() override;

 private:
  double safety;
  double values[4];
  double dtcrit;                 // unscaled combined estimate
  class NeighList *list;
  class Bond *bond;              // bond_style icedem/beam or null
  class Pair *pair;              // pair_style icedem/contact or null
  class FixIcedemBeamHistory *history;
  bigint last_step;

  void evaluate();
  // global Gershgorin bounds of M^-1/2 K M^-1/2 and M^-1/2 C M^-1/2
  void bounds(bool axial, bool bending, double &lam, double &gam);
};

}    // namespace LAMMPS_NS

#endif
#endif
