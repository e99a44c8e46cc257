/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#ifdef COMMAND_CLASS
// clang-format off
CommandStyle(icedem/write_beams,IcedemWriteBeams);
CommandStyle(icedem/read_beams,IcedemReadBeams);
// clang-format on
#else

#ifndef LMP_ICEDEM_BEAM_STATE_H
#define LMP_ICEDEM_BEAM_STATE_H

#include "command.h"

namespace LAMMPS_NS {

// icedem/write_beams FILE: the reference state of every beam (one line per
// beam: id_low id_high type l0 ua_c ua_s ub_c ub_s) and every disc's
// orientation quaternion (which data files of atom_style bpm/sphere omit).
class IcedemWriteBeams : public Command {
 public:
  IcedemWriteBeams(class LAMMPS *);
  void command(int, char **) override;
};

// icedem/read_beams FILE: restore what write_beams wrote into the beams and
// discs of the current system (created by read_data); every beam of the
// file must exist in the system and vice versa.
class IcedemReadBeams : public Command {
 public:
  IcedemReadBeams(class LAMMPS *);
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
