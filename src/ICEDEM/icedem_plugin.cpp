/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   Plugin entry point: registers every ICEDEM style with LAMMPS.
   The registration record mirrors LAMMPS' lammpsplugin_t (src/PLUGIN),
   whose header is not installed with LAMMPS.
------------------------------------------------------------------------- */

#include "lammps.h"

#include "bond_icedem_beam.h"
#include "compute_icedem_beams.h"
#include "fix_icedem_beam_history.h"
#include "fix_icedem_nve.h"
#include "pair_icedem_contact.h"

#ifndef ICEDEM_LAMMPS_VERSION
#define ICEDEM_LAMMPS_VERSION "22 Jul 2025"
#endif
#ifndef ICEDEM_VERSION
#define ICEDEM_VERSION "0.1.0"
#endif

using namespace LAMMPS_NS;

extern "C" {
typedef void *(lammpsplugin_factory1)(void *);
typedef void *(lammpsplugin_factory2)(void *, int, char **);

typedef struct {
  const char *version;
  const char *style;
  const char *name;
  const char *info;
  const char *author;
  union {
    lammpsplugin_factory1 *v1;
    lammpsplugin_factory2 *v2;
  } creator;
  void *handle;
} lammpsplugin_t;

typedef void (*lammpsplugin_regfunc)(lammpsplugin_t *, void *);
}

namespace {
template <class T> void *style_creator(void *lmp)
{
  return (void *) new T((LAMMPS *) lmp);
}
template <class T> void *fix_creator(void *lmp, int argc, char **argv)  // also computes
{
  return (void *) new T((LAMMPS *) lmp, argc, argv);
}

const char AUTHOR[] = "ICEDEM developers";
}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = ICEDEM_LAMMPS_VERSION;
  plugin.author = AUTHOR;
  plugin.handle = handle;

  plugin.style = "bond";
  plugin.name = "icedem/beam";
  plugin.info = "ICEDEM " ICEDEM_VERSION " 2D elastic beam with bending, damping";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &style_creator<BondIcedemBeam>;
  (*reg)(&plugin, lmp);

  plugin.style = "pair";
  plugin.name = "icedem/contact";
  plugin.info = "ICEDEM " ICEDEM_VERSION " disc contact: repulsive beam law with normal damping";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &style_creator<PairIcedemContact>;
  (*reg)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "icedem/nve";
  plugin.info = "ICEDEM " ICEDEM_VERSION " disc integrator (symplectic Euler / Verlet)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_creator<FixIcedemNVE>;
  (*reg)(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "icedem/beams";
  plugin.info = "ICEDEM " ICEDEM_VERSION " beam counts: broken, broken this step, present";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_creator<ComputeIcedemBeams>;
  (*reg)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "ICEDEM_BEAM_HISTORY";
  plugin.info = "ICEDEM " ICEDEM_VERSION " internal beam reference-state storage";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_creator<FixIcedemBeamHistory>;
  (*reg)(&plugin, lmp);
}
