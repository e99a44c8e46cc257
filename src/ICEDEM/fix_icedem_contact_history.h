/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(ICEDEM_CONTACT_HISTORY,FixIcedemContactHistory);
// clang-format on
#else

#ifndef LMP_FIX_ICEDEM_CONTACT_HISTORY_H
#define LMP_FIX_ICEDEM_CONTACT_HISTORY_H

#include "fix.h"

#include <unordered_map>
#include <vector>

namespace LAMMPS_NS {

// Internal fix created by pair_style icedem/contact when a type pair has
// tangential friction.  It keeps the tangential spring elongation xi of
// every contact of every owned atom:
//  - per atom (migrates, sorts, restarts): up to maxc entries (partner tag,
//    xi), column 0 holds the number of entries;
//  - aligned with the pair's full neighbour list (xi[offset[ii] + jj]),
//    filled after each neighbour build (post_neighbor) by a tag lookup and
//    written back to the atoms before they migrate (pre_exchange on rebuild
//    steps, which includes restart steps) and after a run (post_run, so
//    write_restart between runs sees it).  The force loop touches only the
//    aligned array.
// It also keeps the slip work dissipated by the friction sliders (this
// rank's share) and writes the total to restart files.

class FixIcedemContactHistory : public Fix {
 public:
  FixIcedemContactHistory(class LAMMPS *, int, char **);
  ~FixIcedemContactHistory() override;
  int setmask() override;
  void init() override;
  void setup_post_neighbor() override;
  void post_neighbor() override;
  void min_post_neighbor() override { post_neighbor(); }
  void pre_exchange() override;
  void min_pre_exchange() override { pre_exchange(); }
  void post_run() override { pre_exchange(); }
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

  // data files: section IcedemContacts, one line per atom: ID, number of
  // springs, then (partner ID, xi) for each
  void write_data_section_size(int, int &, int &) override;
  void write_data_section_pack(int, double **) override;
  void write_data_section_keyword(int, FILE *) override;
  void write_data_section(int, FILE *, int, double **, int) override;
  void read_data_section(char *, int, char *, tagint) override;
  bigint read_data_skip_lines(char *) override;
  // write the section only when some type pair has friction (pair init_style)
  void data_section(bool on) { wd_section = on ? 1 : 0; }

  // xi of the contacts of list entry ii (indexed like firstneigh[i])
  double *xi_of(int ii) { return xi + offset[ii]; }
  bool aligned() const { return valid; }

  int maxc;             // entries per atom (pair_style keyword max/contacts)
  double slip_local;    // slip work of this rank (each visit of a contact adds half)

 private:
  double **hist;    // per atom: count, then maxc pairs (partner tag, xi)
  double *xi;       // aligned with the neighbour list
  int *offset;      // per list entry ii: start of its contacts in xi
  bigint maxxi;
  int maxoffset;
  bool valid;       // xi matches the current neighbour list
  // rows read from a data file: read_data resets the new atoms' per-atom data
  // (set_arrays) after its sections, so set_arrays() puts them back
  std::vector<std::vector<double>> datarows;    // (ID, n, partner, xi, ...)
  std::unordered_map<tagint, int> datarow_of;
};

}    // namespace LAMMPS_NS

#endif
#endif
