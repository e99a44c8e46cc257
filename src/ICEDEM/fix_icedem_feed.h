/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(icedem/feed,FixIcedemFeed);
// clang-format on
#else

#ifndef LMP_FIX_ICEDEM_FEED_H
#define LMP_FIX_ICEDEM_FEED_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

// A rigidly pushed group of discs (an inflow boundary): the given velocity
// components follow V (1 - exp(-t/T)) from the fix's time origin (T = 0: V
// from the start), the positions the exact integral; a NULL component is
// integrated under the forces (velocity Verlet).  Spins are not changed.
class FixIcedemFeed : public Fix {
 public:
  FixIcedemFeed(class LAMMPS *, int, char **);
  ~FixIcedemFeed() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;
  double compute_vector(int) override;

  void write_restart(FILE *) override;
  void restart(char *) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override { return 3; }
  int maxsize_restart() override { return 3; }
  double memory_usage() override;

 private:
  int pushed[2];        // 1: component moved by the feed, 0: integrated (NULL)
  double vel[2];        // feed speeds V
  double tramp;         // ramp time T (0: none)
  bigint time_origin;   // step at which the feed starts (t = 0)
  double dtv, dtf;
  double **xorig;       // per atom: unwrapped position at the time origin (pushed components)
  std::vector<int> members;    // local indices of the group's discs (find_members)
  int members_nlocal;          // nlocal when members was found

  void find_members();

  void motion(double t, double *disp, double *speed) const;
  double elapsed() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
