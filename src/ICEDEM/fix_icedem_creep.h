/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(icedem/creep,FixIcedemCreep);
// clang-format on
#else

#ifndef LMP_FIX_ICEDEM_CREEP_H
#define LMP_FIX_ICEDEM_CREEP_H

#include "fix.h"
#include "icedem_kernel.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class FixIcedemBeamHistory;
class BondIcedemBeam;

// fix ID group icedem/creep N seed SEED [break NU0] [exponent M]
//                             [create CNEW RATE] [maxbeams NB] [btype T]
//
// Viscous part of the ICEDEM model (doc/model.md §3): every N steps each active
// beam breaks with probability 1 - exp(-nu N dt), nu = nu0 (E/E_c)^m, and
// unbonded pairs of the group with d <= CNEW (r1 + r2) form a new stress-free
// beam with probability 1 - exp(-RATE N dt), at most NB beams per disc.
// Random numbers come from a hash of (lower ID, higher ID, step, seed), so
// results do not depend on the number of MPI ranks and restarts continue the
// same sequence.
//
// When edits take effect: the check of step s (a multiple of N) is decided at
// the end of step s, on the positions and beam energies of step s, and its
// breaks and new beams are applied at the start of step s + 1 (post_integrate,
// before that step's forces).  So the forces of step s always include the
// beams as they were during step s, whether the run goes on, a new run
// starts at s, or a run continues from a restart or data file written at s:
// a fresh fix whose first run starts at a check step s > 0 decides the
// check of step s in its setup (same positions, energies and hash).

class FixIcedemCreep : public Fix {
 public:
  FixIcedemCreep(class LAMMPS *, int, char **);
  ~FixIcedemCreep() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup(int) override;
  void post_integrate() override;
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

  // uniform double in [0, 1) from the counter-based hash (exposed for tests)
  static double uniform(uint64_t seed, int64_t lo, int64_t hi, int64_t step, uint64_t stream);

 private:
  double nu0, mexp;
  double eref;                // energy scale E_c of the rate (0: the bond type's 5th coefficient)           // breaking: rate prefactor and exponent m
  double cnew, rate;          // creation: range factor and rate
  int maxbeams, btype;        // creation: cap per disc, bond type of new beams
  uint64_t seed;
  bool do_break, do_create;

  double rmax;                // largest disc radius in the group (at init)
  double cut_create;          // CNEW * 2 rmax: cutoff of the candidate list
  bigint nbroken_total, ncreated_total;    // identical on all ranks
  bigint checked_step;     // step of the last check decided by this fix (-1: none)
  bigint pending_step;     // step whose decided edits are not applied yet (-1: none)
  bigint npending[2];      // breaks, creations decided at pending_step (all ranks)

  BondIcedemBeam *bond;
  FixIcedemBeamHistory *history;
  class NeighList *list;
  std::vector<double> thresh;    // per atom (owned + ghost): largest hash that may form
  struct Cand {
    double u;                    // the pair's uniform number
    tagint partner;
    int j;                       // local index of the (closest) image
  };
  std::vector<Cand> cand;        // passing candidates of all owned atoms
  std::vector<int> cfirst;       // per owned atom: its first entry in cand (+ end)
  std::vector<int> pos;          // per owned atom: its index in the creation list (or -1)
  // decided edits, applied at the start of the next step: beams to break as
  // (lower ID, higher ID) pairs held by this rank (sorted, unique), and new
  // beams of owned atoms with their stress-free reference of the check step
  std::vector<std::pair<tagint, tagint>> pend_break;
  struct NewBeam {
    tagint self, partner;
    double ref[ICEDEM::REF_SIZE];
  };
  std::vector<NewBeam> pend_create;
  std::vector<int> npbreak;      // per owned atom: its beams in pend_break (creation capacity)
  int cache_mode = 0;            // testing only, ICEDEM_TEST_ENERGY_CACHE: 1 off, 2 doubled

  void decide();
  void apply();
  void creep_break();
  bigint create_beams();
  bool is_bonded(int i, tagint partner) const;
  bool pending_break(tagint a, tagint b) const;
  bool decides_in_setup(bigint step) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
