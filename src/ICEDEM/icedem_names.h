/* -*- c++ -*- ----------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   Internal names shared by the styles.  The fix IDs are part of restart
   files (LAMMPS matches per-atom restart data by fix ID and style) and of
   the read_data command users write, so they never change.
------------------------------------------------------------------------- */

#ifndef ICEDEM_NAMES_H
#define ICEDEM_NAMES_H

namespace ICEDEM {

// internal fix of bond_style icedem/beam: the beams' reference state
constexpr const char *BEAM_HISTORY_ID = "ICEDEM_BEAM_HISTORY";
// its data-file section (write_data; read_data FILE fix ICEDEM_BEAM_HISTORY NULL IcedemBeams)
constexpr const char *BEAM_DATA_SECTION = "IcedemBeams";
// internal fix of pair_style icedem/contact: the tangential friction springs
constexpr const char *CONTACT_HISTORY_ID = "ICEDEM_CONTACT_HISTORY";

// its data-file section (read_data FILE fix ICEDEM_CONTACT_HISTORY NULL IcedemContacts)
constexpr const char *CONTACT_DATA_SECTION = "IcedemContacts";

// What the 5th coefficient of bond_style icedem/beam limits is
// ICEDEM::BreakMeasure of icedem_kernel.h (MEASURE_NONE, _ENERGY, _STRAIN, _STRESS).

}    // namespace ICEDEM

#endif
