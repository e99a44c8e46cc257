/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#include "compute_icedem_beams.h"

#include "error.h"
#include "fix_icedem_beam_history.h"
#include "force.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeIcedemBeams::ComputeIcedemBeams(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "compute icedem/beams takes no arguments (compute ID group icedem/beams)");
  vector_flag = 1;
  size_vector = 3;
  extvector = 1;
  vector = values;
  values[0] = values[1] = values[2] = 0.0;
}

void ComputeIcedemBeams::init()
{
  if (!force->bond || !utils::strmatch(force->bond_style, "^icedem/beam"))
    error->all(FLERR, "compute icedem/beams requires bond_style icedem/beam");
}

void ComputeIcedemBeams::compute_vector()
{
  invoked_vector = update->ntimestep;
  auto fix = FixIcedemBeamHistory::get(lmp, false);
  if (!fix) error->all(FLERR, "compute icedem/beams: the beams' history is missing (no run yet?)");
  for (int k = 0; k < 3; k++) values[k] = fix->compute_vector(k);
}
