/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(icedem/fragments,ComputeIcedemFragments);
// clang-format on
#else

#ifndef LMP_COMPUTE_ICEDEM_FRAGMENTS_H
#define LMP_COMPUTE_ICEDEM_FRAGMENTS_H

#include "compute.h"

namespace LAMMPS_NS {

// compute ID group icedem/fragments: per-atom fragment ID (the smallest atom
// ID of the discs joined to it by active beams, through any chain of beams
// within the group; a disc without beams is its own fragment) and, as a
// global scalar, the number of fragments.  Union-find on each rank over
// owned and ghost discs, then minimum labels exchanged with the ghosts until
// no rank changes one (a few rounds: one per rank boundary a fragment spans).
class ComputeIcedemFragments : public Compute {
 public:
  ComputeIcedemFragments(class LAMMPS *, int, char **);
  ~ComputeIcedemFragments() override;
  void init() override;
  void compute_peratom() override;
  double compute_scalar() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

 private:
  int nmax;
  double *label;    // per atom (owned + ghost)
  int *parent;      // union-find forest over owned + ghost indices
  double *rootmin;  // per root: smallest label of its members
  int find(int);
};

}    // namespace LAMMPS_NS

#endif
#endif
