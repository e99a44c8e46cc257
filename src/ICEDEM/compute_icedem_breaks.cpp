/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   compute icedem/breaks: the break events of bond_style icedem/beam as a
   local array for dump local.  The bond style records each break once (on
   the rank owning the lower-ID atom) into the beam history fix; this compute
   hands those events out and empties the store at each invocation.
------------------------------------------------------------------------- */

#include "compute_icedem_breaks.h"

#include "error.h"
#include "fix_icedem_beam_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;

static constexpr int NCOL = 7;

ComputeIcedemBreaks::ComputeIcedemBreaks(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), history(nullptr)
{
  if (narg != 3)
    error->all(FLERR,
               "compute icedem/breaks takes no arguments (compute ID group icedem/breaks)");
  local_flag = 1;
  size_local_rows = 0;
  size_local_cols = NCOL;
  array_local = nullptr;
}

ComputeIcedemBreaks::~ComputeIcedemBreaks()
{
  memory->destroy(array_local);
  if (modify) {
    auto fix = FixIcedemBeamHistory::get(lmp, false);
    if (fix) fix->want_events(false);
  }
}

void ComputeIcedemBreaks::init()
{
  if (!force->bond || !utils::strmatch(force->bond_style, "^icedem/beam"))
    error->all(FLERR, "compute icedem/breaks requires bond_style icedem/beam");
  if (modify->get_compute_by_style("^icedem/breaks$").size() > 1)
    error->all(FLERR, "Only one compute icedem/breaks may be defined (each invocation takes "
                      "the events recorded since the previous one)");
  history = FixIcedemBeamHistory::get(lmp, false);
  if (!history) error->all(FLERR, "compute icedem/breaks: the beams' history is missing");
  history->want_events(true);
}

/* ----------------------------------------------------------------------
   the events since the previous invocation (older ones were handed out
   then and dropped); the array grows only when more events arrive at once
------------------------------------------------------------------------- */

void ComputeIcedemBreaks::compute_local()
{
  invoked_local = update->ntimestep;
  const auto &ev = history->recorded_events();
  const int n = (int) ev.size();
  if (n > nmax) {
    nmax = n + n / 2 + 16;
    memory->destroy(array_local);
    memory->create(array_local, nmax, NCOL, "icedem/breaks:array_local");
  }
  for (int k = 0; k < n; k++) {
    double *row = array_local[k];
    row[0] = (double) ev[k].step;
    row[1] = (double) ev[k].id1;
    row[2] = (double) ev[k].id2;
    row[3] = ev[k].x;
    row[4] = ev[k].y;
    row[5] = ev[k].energy;
    row[6] = (double) ev[k].mode;
  }
  size_local_rows = n;
  history->clear_events();    // keeps its capacity: no allocation per step
}

double ComputeIcedemBreaks::memory_usage()
{
  return (double) nmax * NCOL * sizeof(double) +
      (history ? (double) history->recorded_events().capacity() * sizeof(IcedemBreakEvent) : 0.0);
}
