/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   One beam's geometry read from LAMMPS' per-atom arrays, with its ends in
   atom-ID order (disc a = the lower ID) as the force loop takes them, so
   that every rank holding a copy of the beam does the same arithmetic.
   Used by every evaluation outside the block kernel: the scalar path,
   single(), the first-sight reference, the rank repair and fix icedem/creep.
------------------------------------------------------------------------- */

#ifndef ICEDEM_BEAM_GEOMETRY_H
#define ICEDEM_BEAM_GEOMETRY_H

#include "atom.h"
#include "icedem_kernel.h"

#include <utility>

namespace ICEDEM {

struct BeamEnds {
  int a, b;          // local indices, a = lower atom ID
  Vec2 d, dv;        // x_b - x_a, v_b - v_a
  Vec2 za, zb;       // disc rotations e^{i phi} from the quaternions
  double wa, wb;     // spins
};

inline BeamEnds beam_ends(const LAMMPS_NS::Atom *atom, int i, int j)
{
  BeamEnds e;
  if (atom->tag[i] > atom->tag[j]) std::swap(i, j);
  e.a = i;
  e.b = j;
  double **x = atom->x, **v = atom->v, **omega = atom->omega, **quat = atom->quat;
  e.d = Vec2(x[j][0] - x[i][0], x[j][1] - x[i][1]);
  e.dv = Vec2(v[j][0] - v[i][0], v[j][1] - v[i][1]);
  e.za = rot_from_quat(quat[i][0], quat[i][3]);
  e.zb = rot_from_quat(quat[j][0], quat[j][3]);
  e.wa = omega[i][2];
  e.wb = omega[j][2];
  return e;
}

// the beam law on these ends (damped or not: the damping needs dv and spins)
inline void beam_eval(const BeamCoeff &c, const double *ref, const BeamEnds &e, bool damped,
                      BeamResult &r)
{
  if (damped) beam_force<true>(c, ref, e.d, e.dv, e.za, e.zb, e.wa, e.wb, r);
  else beam_force<false>(c, ref, e.d, Vec2(0.0, 0.0), e.za, e.zb, 0.0, 0.0, r);
}

}    // namespace ICEDEM

#endif
