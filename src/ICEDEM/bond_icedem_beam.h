/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef BOND_CLASS
// clang-format off
BondStyle(icedem/beam,BondIcedemBeam);
// clang-format on
#else

#ifndef LMP_BOND_ICEDEM_BEAM_H
#define LMP_BOND_ICEDEM_BEAM_H

#include "bond.h"
#include "icedem_kernel.h"

#include <vector>

namespace LAMMPS_NS {

class FixIcedemBeamHistory;

class BondIcedemBeam : public Bond {
 public:
  BondIcedemBeam(class LAMMPS *);
  ~BondIcedemBeam() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double equilibrium_distance(int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  double single(int, double, int, int, double &) override;
  void *extract(const char *, int &) override;


  // what the 5th coefficient (threshold) limits
  ICEDEM::BreakMeasure criterion() const { return static_cast<ICEDEM::BreakMeasure>(crit); }
  // coefficients of bond type t: ks, kb, s_mu, b_mu, and the 5th (E_c or threshold)
  const ICEDEM::BeamCoeff &coeff(int t) const { return coeffs[t]; }
  double coeff5(int t) const { return ecrit[t]; }
  // beam energies of one step (fix icedem/creep): ask for the step; the force
  // evaluation of that step keeps them per bond-list entry; energies(step)
  // gives them while the bond list is unchanged, else nullptr
  void request_energies(bigint step);
  const double *energies(bigint step) const;

 protected:
  double *ks, *kb, *smu, *bmu, *ecrit;
  ICEDEM::BeamCoeff *coeffs;    // per type, packed for the force loop
  double *lmax_type;            // longest reference length per type (for comm)
  bool damped;                  // any type with damping > 0
  int crit;                     // ICEDEM::BreakMeasure: what the threshold limits
  double *threshold;            // per type: energy, strain or stress at which a beam
                                // breaks; with break no: the |strain| blow-up limit 1
  FixIcedemBeamHistory *history;
  tagint zerolen[2] = {0, 0};   // a zero-length beam met during setup (reported collectively)
  bigint noverlap = 0;          // new beams between overlapping discs (warned at setup)
  double maxoverlap = 0.0;
  std::vector<tagint> ghostbreaks;    // (low, high) IDs of this step's breaks with a ghost end
  std::vector<tagint> allbreaks;      // the same, gathered from all ranks (repair)
  std::vector<int> gcounts, gdispls;
  bool repair_off;                    // testing only: ICEDEM_TEST_NO_REPAIR
  bigint nrepaired;                   // copies broken by the repair on this rank
  double *benergy;                    // beam energies per bond-list entry (on request)
  int maxbenergy;
  bigint energy_step, benergy_step, benergy_build;

  void allocate();
  FixIcedemBeamHistory *ensure_history();
  template <int EVFLAG, bool DAMP, int CRIT> void eval();
  template <int EVFLAG, bool DAMP, int CRIT>
  void slow_beam(int n, int a, int b, const ICEDEM::BeamBlockIn &in, int k, double *ben);
  void over_threshold(int n, int a, int b, int type, const ICEDEM::BeamResult &r,
                      const ICEDEM::Vec2 &d);
  void break_one(int n, int a, int b, int type, const ICEDEM::BeamResult &r,
                 const ICEDEM::Vec2 &d);
  void repair();
  static void add_forces(double *f0, double *t0, int a, int b, int nlocal, double fx, double fy,
                         double ta, double tb);
  bool set_reference(int n, int i1, int i2);
  void tally(int a, int b, int nlocal, double ebond, const ICEDEM::Vec2 &fa,
             const ICEDEM::Vec2 &d);
};

}    // namespace LAMMPS_NS

#endif
#endif
