/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(icedem/nve,FixIcedemNVE);
// clang-format on
#else

#ifndef LMP_FIX_ICEDEM_NVE_H
#define LMP_FIX_ICEDEM_NVE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixIcedemNVE : public Fix {
 public:
  FixIcedemNVE(class LAMMPS *, int, char **);
  ~FixIcedemNVE() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override { return 2; }
  int maxsize_restart() override { return 2; }
  double memory_usage() override;

 protected:
  enum Scheme { EULER, VERLET };
  int scheme;
  double dt;
  double *phi;    // absolute (unwrapped) rotation angle of each disc

  void set_quat(int i);
  void turn_quat(double *q, double dphi);
  [[noreturn]] void unstable(int i, double dx, double dy, double dphi);
};

}    // namespace LAMMPS_NS

#endif
#endif
