/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(icedem/wall,FixIcedemWall);
// clang-format on
#else

#ifndef LMP_FIX_ICEDEM_WALL_H
#define LMP_FIX_ICEDEM_WALL_H

#include "fix.h"
#include "icedem_kernel.h"

#include <vector>

namespace LAMMPS_NS {

class FixIcedemWall : public Fix {
 public:
  FixIcedemWall(class LAMMPS *, int, char **);
  ~FixIcedemWall() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void post_force(int) override;
  void min_post_force(int) override;
  double compute_scalar() override;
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
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

 protected:
  enum WallStyle { XPLANE, YPLANE, REGION, PLANE, POLYLINE };
  int wallstyle;
  int dim;                      // 0 (xplane) or 1 (yplane)
  int haslo, hashi;             // plane walls present
  double lo0, hi0;              // plane positions at time_origin
  double vlo, vhi;              // plane velocities along +x (+y)
  bigint time_origin;           // time step at which the planes are at lo0, hi0
  double ppoint[2], pnormal[2];    // plane: a point on it, unit normal (towards the discs)
  char *idregion;
  class Region *region;
  int region_reset;             // restart data of the region did not match

  ICEDEM::ContactCoeff ccoeff;
  ICEDEM::FrictionCoeff fcoeff;
  int friction;
  int nslot;                    // friction-history slots per atom
  double **xi;                  // tangential spring elongation per slot
  int **wid;                    // wall id of a slot (-1 = free)

  // this rank's sums: this step (energy, force on the walls) and cumulative
  double eng_local, fwall_local[2], ncontact_local;
  double slip_local, damp_local;    // cumulative dissipated energy
  double vec_all[6];
  int vec_step_ok;

  void wall_positions(double &wlo, double &whi) const;
  void check_planes_in_box(double wlo, double whi);
  void clear_slot(int i, int k);
  static bool slot_free(double x);
  std::vector<int> near;            // plane: the discs post_force has to look at
  void forget(int i);
  void behind(int i);
  void check_behind();
  const char *plane_name() const;
  tagint behind_tag = 0;            // first disc found behind a plane wall at setup
  void contact(int i, int k, const ICEDEM::Vec2 &d, const double *vw, bool update_history);

  // polyline wall: vertices (x strictly increasing), per segment the unit
  // tangent and normal (towards the ice, above), per vertex whether it is
  // convex (a bump); uniform x bins -> first segment reaching into the bin
  int npoly = 0;                        // number of vertices (>= 2)
  double *plx = nullptr, *ply = nullptr;         // vertices
  double *ptx = nullptr, *pty = nullptr;         // segment unit tangents (npoly - 1)
  int *pconvex = nullptr;               // vertex k (1..npoly-2) is a bump
  double pkmax = 1.0;                   // max over segments of sqrt(1 + slope^2)
  int nbin = 0;
  double bin_x0 = 0.0, bin_inv = 0.0;
  int *binfirst = nullptr;              // bin -> first segment whose x range reaches it
  void polyline_setup();
  int polyline_segment(double x) const;    // the segment whose x range holds x (rays at the ends)
  double polyline_height(int i) const;     // y - b(x) of disc i's centre
  int polyline_slot(int i, int wallid, unsigned &used);
  void polyline_post_force(bool update_history);
};

}    // namespace LAMMPS_NS

#endif
#endif
