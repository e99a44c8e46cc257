/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(icedem/gravity,FixIcedemGravity);
// clang-format on
#else

#ifndef LMP_FIX_ICEDEM_GRAVITY_H
#define LMP_FIX_ICEDEM_GRAVITY_H

#include "fix.h"

namespace LAMMPS_NS {

// Gravity G along -y on the discs of the group (2d): the forces of
// fix gravity G vector 0 -1 0, bit for bit, in one pass over flat arrays;
// its energy (the scalar) is summed when asked for, not on every step.
class FixIcedemGravity : public Fix {
 public:
  FixIcedemGravity(class LAMMPS *, int, char **);
  int setmask() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;

 private:
  double magnitude;
  double xacc, yacc, zacc;    // as fix gravity forms them: magnitude x unit vector
  bigint energy_step;         // step whose energy egrav_all holds (-1: none)
  double egrav_all;
};

}    // namespace LAMMPS_NS

#endif
#endif
