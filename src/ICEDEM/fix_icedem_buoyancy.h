/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(icedem/buoyancy,FixIcedemBuoyancy);
// clang-format on
#else

#ifndef LMP_FIX_ICEDEM_BUOYANCY_H
#define LMP_FIX_ICEDEM_BUOYANCY_H

#include "fix.h"

namespace LAMMPS_NS {

// Buoyancy and water drag on discs below a water level (doc/model.md §4).
class FixIcedemBuoyancy : public Fix {
 public:
  FixIcedemBuoyancy(class LAMMPS *, int, char **);
  ~FixIcedemBuoyancy() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void post_force(int) override;
  void min_post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;

 private:
  double level;             // water level (y), current
  char *level_var;          // equal-style variable for the level, or null
  int level_ivar;
  double rho_w, grav;       // water density, gravity (positive, acting along -y)
  double c_lin, c_quad, c_spin;
  double local[4], global[4];    // energy, force x, force y, submerged discs
  int computed;
};

}    // namespace LAMMPS_NS

#endif
#endif
