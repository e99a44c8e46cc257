/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(ICEDEM_BEAM_HISTORY,FixIcedemBeamHistory);
// clang-format on
#else

#ifndef LMP_FIX_ICEDEM_BEAM_HISTORY_H
#define LMP_FIX_ICEDEM_BEAM_HISTORY_H

#include "fix.h"

#include <unordered_map>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

// one broken beam, as reported by compute icedem/breaks
struct IcedemBreakEvent {
  bigint step;
  tagint id1, id2;    // lower, higher atom ID
  double x, y;        // midpoint of the beam
  double energy;      // elastic energy at break
  int mode;           // 1 tension, 2 compression, 3 bending
};

// Internal fix created by bond_style icedem/beam.  It stores the reference
// state of every beam per atom and per bond slot (same order as
// atom->bond_atom), so it migrates with the atoms, survives sorting and
// write_restart/read_restart, and maps each entry of neighbor->bondlist to
// its slot after every neighbour build.
//
// Storage: per atom one row of nslot slots, nslot the largest number of
// bonds any owned atom of this rank has had (not atom->bond_per_atom: the
// spare capacity a data file declares costs nothing until a beam uses it).
// A row holds the slots' reference states (REF_SIZE doubles each,
// icedem_kernel.h) and after them the slots' partner atom IDs (tagint,
// packed), which detect slots that other commands such as delete_bonds or
// create_bonds have reshuffled.  A slot with l0 = 0 is "not yet seen": the
// bond style sets it stress-free.  The force loop reads the reference of a
// bond-list entry in place, through a pointer to its slot set at the
// neighbour build (entry_ref_ptrs); others through the slot index (entry_ref).
// The slots are re-aligned with the bonds by partner ID at the setup of a run
// and, at a neighbour build, for the discs whose bond count changed.

class FixIcedemBeamHistory : public Fix {
 public:
  static constexpr int NREF = 5;    // ICEDEM::REF_SIZE (checked in the .cpp)

  FixIcedemBeamHistory(class LAMMPS *, int, char **);
  ~FixIcedemBeamHistory() override;
  int setmask() override;
  void init() override;
  void pre_exchange() override;
  void setup_pre_exchange() override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void min_post_neighbor() override { post_neighbor(); }
  void setup_pre_neighbor() override;
  void pre_force(int) override;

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

  // data files: section IcedemBeams, one line per beam (lower ID, higher ID,
  // l0, the end directions at both ends in the lab frame)
  void write_data_section_size(int, int &, int &) override;
  void write_data_section_pack(int, double **) override;
  void write_data_section_keyword(int, FILE *) override;
  void write_data_section(int, FILE *, int, double **, int) override;
  void read_data_section(char *, int, char *, tagint) override;
  bigint read_data_skip_lines(char *) override;

  // the history fix of this LAMMPS instance; with create, made if missing
  // (also before the box exists: bond_style before read_data)
  static FixIcedemBeamHistory *get(class LAMMPS *, bool create);

  // ---- reference state ----------------------------------------------------
  // reference (REF_SIZE values) of bond-list entry n, whose owned atom is
  // i1 = bondlist[n][0]: in place, in i1's slot
  const double *entry_ref(int n, int i1) const { return hist[i1] + bslot[n] * NREF; }
  const double *entry_ref(int n) const;
  // the same for a loop over the entries: entry n's reference at
  // entry_ref_ptrs()[n] (set at each neighbour build; valid until rows move:
  // beams added, atoms migrate)
  const double *const *entry_ref_ptrs() const { return bref; }
  // per entry 1 if atom2 has the lower ID (is disc a)
  const char *entry_swap() const { return bswap; }
  // first sight of the beam of entry n (owned atom i1, partner i2): store its
  // reference in the owned atom's slot and the partner's (if owned)
  void set_reference(int n, int i1, int i2, const double *ref);
  // reference of the bond in slot m of owned atom i (read-only; m < stored(i))
  const double *ref(int i, int m) const { return hist[i] + m * NREF; }
  // slots of atom i that hold history (its bonds beyond them are new)
  int stored(int i) const;
  // slot of atom i that holds the bond to partner tag, or -1
  int find_slot(int i, tagint partner) const;
  // first bond-list entry of owned atom i (entries with bondlist[k][0] == i follow)
  int first_entry(int i) const { return firstentry[i]; }

  // ---- topology edits: the one place that breaks and adds beams -----------
  // break the beam of bondlist entry n between local/ghost atoms a and b
  // (a = lower ID): turn it off in the bond list and in both owned atoms,
  // make the pair a contact from the next step on.  Either end may be a
  // ghost image of an owned atom.  Returns true on the rank that owns the
  // lower-ID atom (where the break is counted and its event recorded).
  // in_forces: the break happens in a force evaluation, after the pair
  // forces of the step (see fresh below).
  bool break_beam(int n, int a, int b, bool in_forces);
  // break the beam between atoms lo < hi wherever this rank holds it (the
  // bond-list entries of its owned ends); returns true on the rank that owns
  // lo (where the break is counted), false also if no active beam was found
  bool break_pair(tagint lo, tagint hi);
  enum AddResult { ADD_OK = 0, ADD_EXISTS, ADD_NO_BOND_SLOT, ADD_NO_SPECIAL_SLOT };
  // append a beam of type btype from owned atom i to partner (atom ID): bond
  // arrays, 1-2 special list and history slot, with reference ref (REF_SIZE
  // values) or "not yet seen" (nullptr: stress-free at its first
  // evaluation).  Nothing changes unless ADD_OK is returned.  With
  // newton_bond off both owners add their side; the caller counts the beam
  // once in atom->nbonds and forces a neighbour rebuild before the next
  // force evaluation.
  AddResult add_beam(int i, tagint partner, int btype, const double *ref);
  // true if owned atom i has an active beam to partner
  bool has_beam(int i, tagint partner) const;

  // ---- icedem/create_beams: decisions travel to the partners' owners -------
  // requests: (local index of an atom this rank holds as a ghost, partner ID)
  // received: (owned atom, partner ID) for the owned atoms of this rank.
  // One reverse communication (variable size), no all-to-all.
  void send_to_owners(const std::vector<std::pair<int, tagint>> &requests,
                      std::vector<std::pair<int, tagint>> &received);
  int pack_reverse_comm_size(int, int) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // ---- break events (compute icedem/breaks) ------------------------------
  // recorded only while wanted (set by that compute)
  void want_events(bool on);
  bool events_wanted() const { return want_ev; }
  void record_event(const IcedemBreakEvent &ev) { events.push_back(ev); }
  const std::vector<IcedemBreakEvent> &recorded_events() const { return events; }
  void clear_events() { events.clear(); }    // keeps the capacity

 private:
  double **hist;    // per atom: row(nslot) values (refs, then packed partner IDs)
  int *nbal;        // per atom: num_bond when its slots were last aligned (-1: never)
  int *bslot;       // per bondlist entry: slot index in the owning atom
  double **bref;    // per bondlist entry: its reference, hist[i1] + bslot * NREF
  char *bswap;      // per bondlist entry: 1 if atom2 has the lower ID (is disc a)
  int nslot;        // slots per atom row (grows with the atoms' bonds, never shrinks)
  std::vector<IcedemBreakEvent> events;
  bool want_ev;
  std::unordered_map<int, std::vector<tagint>> relay;    // send_to_owners: per local atom
  int maxbondlist;
  int *firstentry;    // per owned atom: its first bond-list entry (or -1)
  int maxfirst;
  bigint nbroken_total;    // beams broken since the fix was created (counted once each)
  bigint nbroken_step;     // beams broken during step laststep
  bigint laststep;
  int nbroken_pending;     // owned slots turned off, not yet removed (pre_exchange)
  // records of section IcedemBeams for owned atoms: read_data resets the new
  // atoms' per-atom data (set_arrays) after its sections, so set_arrays()
  // puts them back (once each)
  struct DataRecord {
    tagint self, partner;
    double ref[NREF];
  };
  std::vector<DataRecord> datarec;
  bool datarec_sorted = false;
  size_t datarec_used = 0;
  // pairs (lower ID, higher ID) whose beam broke in the force evaluation of
  // step fresh_step: they are contacts from the next step on.  A run that
  // starts at fresh_step (in the same process, or from a restart file written
  // then) evaluates that step again: the pair style must skip them once more.
  std::vector<tagint> fresh;
  bigint fresh_step = -1;
  bool fresh_marked = false;
  // row layout
  static int tag_words(int n) { return (n * (int) sizeof(tagint) + 7) / 8; }
  static int row(int n) { return n * NREF + tag_words(n); }
  double *slot_ref(int i, int m) { return hist[i] + m * NREF; }
  tagint slot_tag(int i, int m) const;
  void set_slot_tag(int i, int m, tagint t);
  void clear_slot(int i, int m);
  void move_slot(int i, int from, int to);
  void swap_slots(int i, int m, int k);
  int pack_row(int i, double *buf);
  int unpack_row(int i, const double *buf);
  void ensure_slots(int n);
  void ensure_slots_for_bonds();
  void set_special_bits(int i, tagint partner, bool on);
  void align_slots(int i);
  void remove_special(int i, tagint partner);
};

}    // namespace LAMMPS_NS

#endif
#endif
