/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(icedem/contact,PairIcedemContact);
// clang-format on
#else

#ifndef LMP_PAIR_ICEDEM_CONTACT_H
#define LMP_PAIR_ICEDEM_CONTACT_H

#include "icedem_kernel.h"
#include "pair.h"

namespace LAMMPS_NS {

class PairIcedemContact : public Pair {
 public:
  PairIcedemContact(class LAMMPS *);
  ~PairIcedemContact() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void *extract(const char *, int &) override;

 protected:
  double **ks, **gamma;
  ICEDEM::ContactCoeff **coeffs;
  double *maxrad_type;    // largest radius per atom type (atoms present or to be poured)

  // tangential friction (pair_coeff keyword friction), off unless requested
  int **fricflag;                    // 1 = type pair has friction
  double **mu, **kt, **gt;
  ICEDEM::FrictionCoeff **fcoeffs;   // kernel copy; mu < 0 = no friction
  int maxcontacts;                   // pair_style keyword max/contacts
  bool friction;                     // some type pair has friction (set in init_style)
  class FixIcedemContactHistory *history;

  void allocate();
  template <int EVFLAG, int NEWTON_PAIR> void eval();
  template <int EVFLAG> void eval_friction();
};

}    // namespace LAMMPS_NS

#endif
#endif
