/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   Plugin entry point: registers every ICEDEM style with LAMMPS.
   The registration record mirrors LAMMPS' lammpsplugin_t (src/PLUGIN),
   whose header is not installed with LAMMPS.
------------------------------------------------------------------------- */

#include "lammps.h"

#include "bond_icedem_beam.h"
#include "icedem_names.h"
#include "compute_icedem_beams.h"
#include "compute_icedem_dtcrit.h"
#include "compute_icedem_fragments.h"
#include "compute_icedem_breaks.h"
#include "fix_icedem_beam_history.h"
#include "fix_icedem_buoyancy.h"
#include "fix_icedem_contact_history.h"
#include "fix_icedem_creep.h"
#include "fix_icedem_feed.h"
#include "fix_icedem_gravity.h"
#include "fix_icedem_nve.h"
#include "fix_icedem_wall.h"
#include "icedem_create_beams.h"
#include "pair_icedem_contact.h"

#ifndef ICEDEM_LAMMPS_VERSION
#define ICEDEM_LAMMPS_VERSION "22 Jul 2025"
#endif
#ifndef ICEDEM_VERSION
#define ICEDEM_VERSION "0.2.0"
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
// creators: v1 for pair/bond/command styles, v2 (with arguments) for fix/compute
template <class T> void *create_v1(void *lmp)
{
  return (void *) new T((LAMMPS *) lmp);
}
template <class T> void *create_v2(void *lmp, int argc, char **argv)
{
  return (void *) new T((LAMMPS *) lmp, argc, argv);
}

struct Registrar {
  lammpsplugin_regfunc reg;
  void *lmp, *handle;
  template <class T> void v1(const char *style, const char *name, const char *info)
  {
    lammpsplugin_t p = record(style, name, info);
    p.creator.v1 = (lammpsplugin_factory1 *) &create_v1<T>;
    (*reg)(&p, lmp);
  }
  template <class T> void v2(const char *style, const char *name, const char *info)
  {
    lammpsplugin_t p = record(style, name, info);
    p.creator.v2 = (lammpsplugin_factory2 *) &create_v2<T>;
    (*reg)(&p, lmp);
  }
  lammpsplugin_t record(const char *style, const char *name, const char *info) const
  {
    lammpsplugin_t p;
    p.version = ICEDEM_LAMMPS_VERSION;
    p.author = "ICEDEM developers";
    p.handle = handle;
    p.style = style;
    p.name = name;
    p.info = info;
    return p;
  }
};
}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  Registrar r{(lammpsplugin_regfunc) regfunc, lmp, handle};
  r.v1<BondIcedemBeam>("bond", "icedem/beam",
                       "ICEDEM " ICEDEM_VERSION " 2D elastic beam with bending, damping");
  r.v1<PairIcedemContact>("pair", "icedem/contact",
                          "ICEDEM " ICEDEM_VERSION
                          " disc contact: repulsive beam law with normal damping");
  r.v2<FixIcedemNVE>("fix", "icedem/nve",
                     "ICEDEM " ICEDEM_VERSION " disc integrator (symplectic Euler / Verlet)");
  r.v2<FixIcedemWall>("fix", "icedem/wall",
                      "ICEDEM " ICEDEM_VERSION " walls and bed (planes or region), contact law + friction");
  r.v2<FixIcedemFeed>("fix", "icedem/feed",
                      "ICEDEM " ICEDEM_VERSION " inflow: a group pushed rigidly at a ramped speed");
  r.v2<FixIcedemGravity>("fix", "icedem/gravity",
                         "ICEDEM " ICEDEM_VERSION " gravity along -y (fix gravity G vector 0 -1 0, one pass)");
  r.v2<ComputeIcedemFragments>("compute", "icedem/fragments",
                               "ICEDEM " ICEDEM_VERSION " fragments of the beam network");
  r.v2<ComputeIcedemBeams>("compute", "icedem/beams",
                           "ICEDEM " ICEDEM_VERSION
                           " beam counts: broken, broken this step, present");
  r.v2<FixIcedemBuoyancy>("fix", "icedem/buoyancy",
                          "ICEDEM " ICEDEM_VERSION " buoyancy and water drag of discs");
  r.v2<ComputeIcedemDtcrit>("compute", "icedem/dtcrit",
                            "ICEDEM " ICEDEM_VERSION
                            " critical time step estimate (Gershgorin bound, with damping)");
  r.v2<FixIcedemCreep>("fix", "icedem/creep",
                       "ICEDEM " ICEDEM_VERSION
                       " viscous creep: stress-dependent beam breaking and re-creation");
  r.v2<ComputeIcedemBreaks>("compute", "icedem/breaks",
                            "ICEDEM " ICEDEM_VERSION
                            " break events (step, IDs, position, energy, mode) as local data");
  r.v2<FixIcedemBeamHistory>("fix", ICEDEM::BEAM_HISTORY_ID,
                             "ICEDEM " ICEDEM_VERSION " internal beam reference-state storage");
  r.v2<FixIcedemContactHistory>("fix", ICEDEM::CONTACT_HISTORY_ID,
                                "ICEDEM " ICEDEM_VERSION " internal contact friction history");
  r.v1<IcedemCreateBeams>("command", "icedem/create_beams",
                          "ICEDEM " ICEDEM_VERSION " Delaunay beams with the C rule (Eq. 7)");
}
