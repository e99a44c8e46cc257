/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   fix icedem/wall: rigid walls (x or y planes, or any LAMMPS region) that
   push discs with the contact law of pair_style icedem/contact, the disc
   against a body of infinite mass: l0 = r (disc radius), force ks eps / r
   with eps = (dist - r) / r, normal damping gamma on the normal relative
   velocity, and optional Coulomb friction (spring-slider with a scalar
   history xi along the tangent, lever arm r).  The force law is the shared
   kernel (icedem_kernel.h: contact_force, friction_force).
------------------------------------------------------------------------- */

#include "fix_icedem_wall.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "region.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using ICEDEM::Vec2;

static constexpr int MAXSLOT = 8;    // most region contacts per disc with friction
static constexpr int POLY_MAXSLOT = 4;    // most polyline contacts per disc with friction

/* ---------------------------------------------------------------------- */

FixIcedemWall::FixIcedemWall(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), dim(0), haslo(0), hashi(0), lo0(0.0), hi0(0.0), vlo(0.0), vhi(0.0),
    time_origin(0), idregion(nullptr), region(nullptr), region_reset(0), friction(0), nslot(0),
    xi(nullptr), wid(nullptr), eng_local(0.0), ncontact_local(0.0), slip_local(0.0),
    damp_local(0.0), vec_step_ok(0)
{
  fwall_local[0] = fwall_local[1] = 0.0;
  for (double &v : vec_all) v = 0.0;
  ccoeff = {0.0, 0.0};
  fcoeff = {0.0, 0.0, 0.0};

  if (domain->dimension != 2)
    error->all(FLERR, "fix icedem/wall requires a 2d simulation (dimension 2)");
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix icedem/wall requires atom attributes radius, omega and torque "
                      "(use atom_style bpm/sphere or sphere)");

  const std::string usage =
      "fix ID group icedem/wall ks KS gamma G [friction MU KT [GT]] "
      "xplane|yplane LO HI [move VLO VHI] | plane PX PY NX NY | polyline N X1 Y1 ... XN YN | "
      "region ID";

  // ---- coefficients
  int iarg = 3;
  if (iarg + 4 > narg || strcmp(arg[iarg], "ks") != 0 || strcmp(arg[iarg + 2], "gamma") != 0)
    error->all(FLERR, "fix icedem/wall: expected 'ks KS gamma G' after the style name; usage: {}",
               usage);
  ccoeff.ks = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
  ccoeff.gamma = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
  if (!(ccoeff.ks > 0.0)) error->all(FLERR, "fix icedem/wall: ks must be > 0 (got {})", ccoeff.ks);
  if (!(ccoeff.gamma >= 0.0))
    error->all(FLERR, "fix icedem/wall: damping gamma must be >= 0 (got {})", ccoeff.gamma);
  iarg += 4;

  if (iarg < narg && strcmp(arg[iarg], "friction") == 0) {
    if (iarg + 2 >= narg || !utils::is_double(arg[iarg + 1]) || !utils::is_double(arg[iarg + 2]))
      error->all(FLERR, "fix icedem/wall: keyword friction needs MU KT [GT] (incomplete)");
    friction = 1;
    fcoeff.mu = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    fcoeff.kt = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    iarg += 3;
    if (iarg < narg && utils::is_double(arg[iarg])) {
      fcoeff.gt = utils::numeric(FLERR, arg[iarg], false, lmp);
      iarg++;
    }
    if (!(fcoeff.mu >= 0.0))
      error->all(FLERR, "fix icedem/wall: friction coefficient mu must be >= 0 (got {})",
                 fcoeff.mu);
    if (!(fcoeff.kt > 0.0))
      error->all(FLERR, "fix icedem/wall: tangential stiffness kt must be > 0 (got {})",
                 fcoeff.kt);
    if (!(fcoeff.gt >= 0.0))
      error->all(FLERR, "fix icedem/wall: tangential damping gt must be >= 0 (got {})",
                 fcoeff.gt);
  }

  // ---- wall style
  if (iarg >= narg) error->all(FLERR, "fix icedem/wall: missing wall style; usage: {}", usage);
  if (strcmp(arg[iarg], "xplane") == 0 || strcmp(arg[iarg], "yplane") == 0) {
    wallstyle = (arg[iarg][0] == 'x') ? XPLANE : YPLANE;
    dim = (wallstyle == XPLANE) ? 0 : 1;
    if (iarg + 3 > narg)
      error->all(FLERR, "fix icedem/wall: {} needs LO HI (NULL for no wall)", arg[iarg]);
    if (strcmp(arg[iarg + 1], "NULL") != 0) {
      haslo = 1;
      lo0 = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    }
    if (strcmp(arg[iarg + 2], "NULL") != 0) {
      hashi = 1;
      hi0 = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    }
    if (!haslo && !hashi) error->all(FLERR, "fix icedem/wall: both planes are NULL");
    if (haslo && hashi && !(lo0 < hi0))
      error->all(FLERR, "fix icedem/wall: plane LO ({}) must be below HI ({})", lo0, hi0);
    iarg += 3;
  } else if (strcmp(arg[iarg], "plane") == 0) {
    // a fixed plane through (PX, PY) with normal (NX, NY) pointing to the
    // discs' side: what 'region ID plane PX PY 0 NX NY 0 side in' gives,
    // bit for bit, without the region's virtual calls per disc
    wallstyle = PLANE;
    if (iarg + 5 > narg) error->all(FLERR, "fix icedem/wall: plane needs PX PY NX NY");
    for (int k = 0; k < 2; k++) {
      ppoint[k] = utils::numeric(FLERR, arg[iarg + 1 + k], false, lmp);
      pnormal[k] = utils::numeric(FLERR, arg[iarg + 3 + k], false, lmp);
    }
    // the same arithmetic as LAMMPS' region plane (its z terms are zero)
    const double len = sqrt(pnormal[0] * pnormal[0] + pnormal[1] * pnormal[1] + 0.0 * 0.0);
    if (!(len > 0.0) || !std::isfinite(len))
      error->all(FLERR, "fix icedem/wall: plane normal ({}, {}) must be a finite nonzero vector",
                 arg[iarg + 3], arg[iarg + 4]);
    pnormal[0] /= len;
    pnormal[1] /= len;
    iarg += 5;
  } else if (strcmp(arg[iarg], "polyline") == 0) {
    // the bed y = b(x) through N points, x strictly increasing, the discs
    // above it; the first and last segments go on as rays
    wallstyle = POLYLINE;
    if (iarg + 2 > narg || !utils::is_integer(arg[iarg + 1]))
      error->all(FLERR, "fix icedem/wall: polyline needs N (an integer >= 2, the number of "
                        "points) then N pairs X Y");
    npoly = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
    if (npoly < 2)
      error->all(FLERR, "fix icedem/wall: polyline needs N >= 2 points (got N = {})", npoly);
    int nnum = 0;
    while (iarg + 2 + nnum < narg && utils::is_double(arg[iarg + 2 + nnum])) nnum++;
    for (int k = 0; k < 2 * npoly && iarg + 2 + k < narg; k++)
      if (!utils::is_double(arg[iarg + 2 + k]))
        error->all(FLERR, "fix icedem/wall: polyline {} of point {} is '{}', not a number",
                   k % 2 ? "y" : "x", k / 2 + 1, arg[iarg + 2 + k]);
    if (nnum < 2 * npoly)
      error->all(FLERR, "fix icedem/wall: polyline N = {} needs {} numbers X1 Y1 ... XN YN "
                        "after N (got {})", npoly, 2 * npoly, nnum);
    if (nnum > 2 * npoly)
      error->all(FLERR, "fix icedem/wall: polyline N = {} needs {} numbers after N, but {} "
                        "follow", npoly, 2 * npoly, nnum);
    memory->create(plx, npoly, "icedem/wall:plx");
    memory->create(ply, npoly, "icedem/wall:ply");
    for (int k = 0; k < npoly; k++) {
      plx[k] = utils::numeric(FLERR, arg[iarg + 2 + 2 * k], false, lmp);
      ply[k] = utils::numeric(FLERR, arg[iarg + 3 + 2 * k], false, lmp);
      if (!std::isfinite(plx[k]) || !std::isfinite(ply[k]))
        error->all(FLERR, "fix icedem/wall: polyline point {} ({}, {}) is not finite", k + 1,
                   plx[k], ply[k]);
      if (k > 0 && !(plx[k] > plx[k - 1]))
        error->all(FLERR, "fix icedem/wall: polyline x must increase strictly: point {} has "
                          "x = {} after x = {} (the bed is a function y = b(x))",
                   k + 1, plx[k], plx[k - 1]);
    }
    polyline_setup();
    iarg += 2 + 2 * npoly;
  } else if (strcmp(arg[iarg], "region") == 0) {
    wallstyle = REGION;
    if (iarg + 2 > narg) error->all(FLERR, "fix icedem/wall: region needs a region ID");
    region = domain->get_region_by_id(arg[iarg + 1]);
    if (!region) error->all(FLERR, "fix icedem/wall: region {} does not exist", arg[iarg + 1]);
    idregion = utils::strdup(arg[iarg + 1]);
    iarg += 2;
  } else {
    error->all(FLERR, "fix icedem/wall: unknown wall style {}; usage: {}", arg[iarg], usage);
  }

  // ---- keywords
  while (iarg < narg) {
    if (strcmp(arg[iarg], "move") == 0) {
      if (wallstyle == REGION || wallstyle == PLANE || wallstyle == POLYLINE)
        error->all(FLERR, "fix icedem/wall: keyword move is for xplane and yplane walls; a "
                          "region moves with the move/rotate keywords of the region command");
      if (iarg + 3 > narg) error->all(FLERR, "fix icedem/wall: keyword move needs VLO VHI");
      vlo = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      vhi = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      iarg += 3;
    } else {
      error->all(FLERR, "fix icedem/wall: unknown keyword {}; usage: {}", arg[iarg], usage);
    }
  }

  if (wallstyle == XPLANE || wallstyle == YPLANE) {
    if (domain->triclinic) error->all(FLERR, "fix icedem/wall planes require an orthogonal box");
    if (domain->periodicity[dim])
      error->all(FLERR, "fix icedem/wall: cannot place a {} wall in a periodic dimension",
                 dim == 0 ? "xplane" : "yplane");
    check_planes_in_box(lo0, hi0);
  }

  time_origin = update->ntimestep;

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  energy_global_flag = 1;
  restart_global = 1;
  dynamic_group_allow = 1;

  if (friction) {
    nslot = (wallstyle == REGION) ? region->tmax : (wallstyle == PLANE ? 1 : 2);
    if (wallstyle == POLYLINE) nslot = POLY_MAXSLOT;
    if (nslot < 1) nslot = 1;
    if (nslot > MAXSLOT)
      error->all(FLERR,
                 "fix icedem/wall: region {} can touch a disc at up to {} places; friction "
                 "history supports at most {}",
                 idregion, nslot, MAXSLOT);
    restart_peratom = 1;
    create_attribute = 1;
    maxexchange = 2 * nslot;
    grow_arrays(atom->nmax);
    atom->add_callback(Atom::GROW);
    atom->add_callback(Atom::RESTART);
    for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
  }
}

/* ---------------------------------------------------------------------- */

FixIcedemWall::~FixIcedemWall()
{
  if (friction) {
    atom->delete_callback(id, Atom::GROW);
    atom->delete_callback(id, Atom::RESTART);
  }
  memory->destroy(xi);
  memory->destroy(wid);
  memory->destroy(plx);
  memory->destroy(ply);
  memory->destroy(ptx);
  memory->destroy(pty);
  memory->destroy(pconvex);
  memory->destroy(binfirst);
  delete[] idregion;
}

/* ---------------------------------------------------------------------- */

int FixIcedemWall::setmask()
{
  return POST_FORCE | MIN_POST_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixIcedemWall::init()
{
  if (wallstyle == REGION) {
    Region *r = domain->get_region_by_id(idregion);
    if (!r) error->all(FLERR, "fix icedem/wall: region {} does not exist", idregion);
    if (r != region || region_reset) {
      if (region_reset)
        error->warning(FLERR, "fix icedem/wall: region {} does not match the restart file, "
                              "resetting its motion", idregion);
      region = r;
      region->reset_vel();
      region_reset = 0;
    }
    if (friction && region->tmax > nslot)
      error->all(FLERR, "fix icedem/wall: region {} changed its number of contacts", idregion);
  } else {
    double wlo, whi;
    wall_positions(wlo, whi);
    check_planes_in_box(wlo, whi);
  }
}

/* ---------------------------------------------------------------------- */

void FixIcedemWall::check_planes_in_box(double wlo, double whi)
{
  const char *name = dim == 0 ? "x" : "y";
  if (haslo && wlo < domain->boxlo[dim])
    error->all(FLERR, "fix icedem/wall: {}plane LO = {} is outside the box ({}lo = {})", name,
               wlo, name, domain->boxlo[dim]);
  if (hashi && whi > domain->boxhi[dim])
    error->all(FLERR, "fix icedem/wall: {}plane HI = {} is outside the box ({}hi = {})", name,
               whi, name, domain->boxhi[dim]);
}

void FixIcedemWall::wall_positions(double &wlo, double &whi) const
{
  const double t = (double) (update->ntimestep - time_origin) * update->dt;
  wlo = lo0 + vlo * t;
  whi = hi0 + vhi * t;
}

/* ---------------------------------------------------------------------- */

void FixIcedemWall::setup(int vflag)
{
  post_force(vflag);
  check_behind();
}

void FixIcedemWall::min_setup(int vflag)
{
  post_force(vflag);
  check_behind();
}

void FixIcedemWall::min_post_force(int vflag)
{
  post_force(vflag);
}

/* ---------------------------------------------------------------------- */

inline void FixIcedemWall::clear_slot(int i, int k)
{
  if (!friction) return;
  xi[i][k] = 0.0;
  wid[i][k] = -1;
}

/* ----------------------------------------------------------------------
   disc i against one wall: d = vector from the disc centre to the nearest
   wall point, vw = wall velocity there, k = friction-history slot.
   update_history = false (setup): forces from the stored history, which is
   left as it is, and nothing is added to the dissipated energy.
------------------------------------------------------------------------- */

void FixIcedemWall::contact(int i, int k, const Vec2 &d, const double *vw, bool update_history)
{
  double **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  const double r = atom->radius[i];
  const Vec2 dv(vw[0] - v[i][0], vw[1] - v[i][1]);
  Vec2 fa;
  double e;
  if (!ICEDEM::contact_force(ccoeff, r, d, dv, fa, e)) {
    clear_slot(i, k);
    return;
  }
  const double dt = update->dt;
  const Vec2 rhat = d / d.norm();
  if (update_history) {
    const double ldot = rhat.dot(dv);
    damp_local += ccoeff.gamma * ldot * ldot * dt;
  }
  Vec2 ftot = fa;
  if (friction) {
    const double fn = -fa.dot(rhat);    // compressive normal force (elastic + damping)
    const Vec2 s(-rhat.y(), rhat.x());
    const double vt = dv.dot(s) - omega[i][2] * r;    // the wall does not spin
    double w = 0.0, ft;
    double &x = xi[i][k];
    if (update_history) {
      // w = ft vt dt - change of the spring energy: slip and tangential
      // damping together (the kernel's exact per-step balance)
      ft = ICEDEM::friction_force(fcoeff, fn, vt, dt, x, w);
      slip_local += w;
      e += 0.5 * fcoeff.kt * x * x;
    } else {
      double xcopy = x;
      ft = ICEDEM::friction_force(fcoeff, fn, vt, 0.0, xcopy, w);
      e += 0.5 * fcoeff.kt * x * x;
    }
    ftot += ft * s;
    torque[i][2] += r * ft;
  }
  f[i][0] += ftot.x();
  f[i][1] += ftot.y();
  fwall_local[0] -= ftot.x();
  fwall_local[1] -= ftot.y();
  eng_local += e;
  ncontact_local += 1.0;
}

// a cleared slot's spring: +0.0 (not -0.0: clearing that would change a bit)
inline bool FixIcedemWall::slot_free(double x)
{
  uint64_t b;
  std::memcpy(&b, &x, sizeof(b));
  return b == 0;
}

/* ---------------------------------------------------------------------- */

// a disc outside the group (e.g. a dynamic group: off a friction patch)
// does not touch this wall: its spring history must not wait for its return
inline void FixIcedemWall::forget(int i)
{
  if (!friction) return;
  for (int k = 0; k < nslot; k++) clear_slot(i, k);
}

// a disc whose centre is on the far side of a plane wall has gone through
// it: the wall no longer acts on it and it would leave the box
// at the setup of a run every rank gets here: the first such disc is kept
// and reported collectively by setup() (error->one output can be lost in the
// abort on more than one rank); later in a run only this rank knows
void FixIcedemWall::behind(int i)
{
  if (update->setupflag) {
    if (!behind_tag) behind_tag = atom->tag[i];
    return;
  }
  const double *xi = atom->x[i];
  error->one(FLERR,
             "fix {}: disc {} at ({}, {}) is behind the {} wall (its centre crossed the wall): "
             "the wall's ks is too soft for this impact or the time step too large; use a "
             "larger ks or a smaller time step",
             id, atom->tag[i], xi[0], xi[1], plane_name());
}

const char *FixIcedemWall::plane_name() const
{
  if (wallstyle == POLYLINE) return "polyline";
  return wallstyle == XPLANE ? "xplane" : (wallstyle == YPLANE ? "yplane" : "plane");
}

void FixIcedemWall::check_behind()
{
  tagint mine = behind_tag, first = 0;
  behind_tag = 0;
  if (mine == 0) mine = MAXTAGINT;
  MPI_Allreduce(&mine, &first, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (first != MAXTAGINT)
    error->all(FLERR,
               "fix {}: disc {} starts behind the {} wall (its centre on the far side): start "
               "the discs inside the walls",
               id, first, plane_name());
}

/* ----------------------------------------------------------------------
   plane wall, first pass: busy[j] = 1 for the discs with anything to do (in
   contact or behind the plane, outside the group, or a friction history to
   clear), with post_force's distance (same operations); no branch, so that
   the loop is SIMD
------------------------------------------------------------------------- */

namespace {
struct PlaneCoeff {
  double px, py, nx, ny;
  int groupbit;
};
constexpr int PLANE_BLOCK = 256;

template <bool HIST>
ICEDEM_CLONES void plane_busy(const PlaneCoeff &c, int i0, int n, const double *__restrict x,
                              const double *__restrict radius, const int *__restrict mask,
                              const double *__restrict xi, const int *__restrict wid,
                              unsigned char *__restrict busy)
{
  for (int j = 0; j < n; j++) {
    const int i = i0 + j;
    const double dot = (x[3 * i] - c.px) * c.nx + (x[3 * i + 1] - c.py) * c.ny + x[3 * i + 2] * 0.0;
    int b = ((mask[i] & c.groupbit) == 0) | !(dot >= radius[i]);
    if (HIST) {
      uint64_t bits;
      std::memcpy(&bits, xi + i, sizeof(bits));
      b |= (wid[i] != -1) | (bits != 0);
    }
    busy[j] = (unsigned char) b;
  }
}
}    // namespace

void FixIcedemWall::post_force(int /*vflag*/)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const bool update_history = !update->setupflag;

  eng_local = 0.0;
  fwall_local[0] = fwall_local[1] = 0.0;
  ncontact_local = 0.0;
  vec_step_ok = 0;

  if (wallstyle == POLYLINE) {
    polyline_post_force(update_history);
    return;
  }

  if (wallstyle == PLANE) {
    const double vw[2] = {0.0, 0.0};
    const double px = ppoint[0], py = ppoint[1], nx = pnormal[0], ny = pnormal[1];
    // distance of the centre from the plane, > 0 on the discs' side; in the
    // operation order of region plane's (with its zero z term)
    auto plane_dot = [=](const double *xc) {
      return (xc[0] - px) * nx + (xc[1] - py) * ny + xc[2] * 0.0;
    };
    // a first pass without calls (few discs touch the bed) picks the discs
    // with anything to do: in contact, behind the plane, outside the group,
    // or with a friction history to clear; for all others the loop below
    // would only clear a free slot
    if ((int) near.size() < nlocal) near.resize(atom->nmax);
    int nnear = 0;
    if (nlocal > 0) {
      const double *x0 = x[0];
      const double *xi0 = friction ? xi[0] : nullptr;    // nslot = 1
      const int *wid0 = friction ? wid[0] : nullptr;
      const PlaneCoeff pc = {px, py, nx, ny, groupbit};
      int *list = near.data();
      unsigned char busy[PLANE_BLOCK];
      for (int i0 = 0; i0 < nlocal; i0 += PLANE_BLOCK) {
        const int n = std::min(PLANE_BLOCK, nlocal - i0);
        if (xi0) plane_busy<true>(pc, i0, n, x0, radius, mask, xi0, wid0, busy);
        else plane_busy<false>(pc, i0, n, x0, radius, mask, xi0, wid0, busy);
        for (int j = 0; j < n; j++) {
          list[nnear] = i0 + j;    // kept only if busy (no branch)
          nnear += busy[j];
        }
      }
    }
    for (int n = 0; n < nnear; n++) {
      const int i = near[n];
      if (!(mask[i] & groupbit)) {
        forget(i);
        continue;
      }
      const double dot = plane_dot(x[i]);
      if (dot < radius[i] && dot >= 0.0) {
        const Vec2 d(-(dot * nx), -(dot * ny));
        contact(i, 0, d, vw, update_history);
      } else {
        if (dot < 0.0) behind(i);
        clear_slot(i, 0);
      }
    }
    return;
  }

  if (wallstyle != REGION) {
    double wlo, whi;
    wall_positions(wlo, whi);
    const double vwlo[2] = {dim == 0 ? vlo : 0.0, dim == 1 ? vlo : 0.0};
    const double vwhi[2] = {dim == 0 ? vhi : 0.0, dim == 1 ? vhi : 0.0};
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) {
        forget(i);
        continue;
      }
      const double r = radius[i];
      for (int side = 0; side < 2; side++) {
        if (!(side ? hashi : haslo)) continue;
        // distance of the centre from the wall, > 0 on the box side
        const double dist = side ? whi - x[i][dim] : x[i][dim] - wlo;
        if (!(dist > 0.0 && dist < r)) {
          if (dist < 0.0) behind(i);
          clear_slot(i, side);
          continue;
        }
        Vec2 d(0.0, 0.0);
        d[dim] = side ? dist : -dist;
        contact(i, side, d, side ? vwhi : vwlo, update_history);
      }
    }
    return;
  }

  // region wall: current position and velocity (set_velocity acts once per step)
  const int dynamic = region->dynamic_check();
  region->prematch();
  if (dynamic) region->set_velocity();
  double vw[3] = {0.0, 0.0, 0.0};

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) {
      forget(i);
      continue;
    }
    int nc = 0;
    if (region->match(x[i][0], x[i][1], x[i][2]))
      nc = region->surface(x[i][0], x[i][1], x[i][2], radius[i]);
    if (friction && nc > nslot)
      error->one(FLERR, "fix icedem/wall: disc touches region {} at {} places (at most {})",
                 idregion, nc, nslot);
    unsigned used = 0;
    for (int ic = 0; ic < nc; ic++) {
      const auto &c = region->contact[ic];
      const Vec2 d(-c.delx, -c.dely);
      if (dynamic) region->velocity_contact(vw, x[i], ic);
      int k = 0;
      if (friction) {
        // the slot holding this wall's history, else a free one (fresh history)
        for (k = 0; k < nslot; k++)
          if (wid[i][k] == c.iwall) break;
        if (k == nslot) {
          for (k = 0; k < nslot; k++)
            if (wid[i][k] < 0 && !(used & (1u << k))) break;
          if (k == nslot) error->one(FLERR, "fix icedem/wall: no free friction-history slot");
          wid[i][k] = c.iwall;
          xi[i][k] = 0.0;
        }
        used |= 1u << k;
      }
      contact(i, k, d, vw, update_history);
    }
    // the disc has left every wall it does not touch now: forget their history
    if (friction)
      for (int k = 0; k < nslot; k++)
        if (!(used & (1u << k))) clear_slot(i, k);
  }
}

/* ---------------------------------------------------------------------- */

double FixIcedemWall::compute_scalar()
{
  double all = 0.0;
  MPI_Allreduce(&eng_local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

/* ----------------------------------------------------------------------
   1, 2 = total force on the wall(s) fx, fy; 3 = cumulative dissipated
   energy; 4 = its friction part (slip and tangential damping gt); 5 = its
   normal damping part (gamma); 6 = number of disc-wall contacts now
------------------------------------------------------------------------- */

double FixIcedemWall::compute_vector(int n)
{
  if (!vec_step_ok) {
    const double loc[5] = {fwall_local[0], fwall_local[1], slip_local, damp_local,
                           ncontact_local};
    double all[5];
    MPI_Allreduce(loc, all, 5, MPI_DOUBLE, MPI_SUM, world);
    vec_all[0] = all[0];
    vec_all[1] = all[1];
    vec_all[2] = all[2] + all[3];
    vec_all[3] = all[2];
    vec_all[4] = all[3];
    vec_all[5] = all[4];
    vec_step_ok = 1;
  }
  return vec_all[n];
}

/* ----------------------------------------------------------------------
   global restart: time origin of the planes, dissipated energy so far, and
   the region's motion state (for its velocity after a restart)
------------------------------------------------------------------------- */

void FixIcedemWall::write_restart(FILE *fp)
{
  double loc[2] = {slip_local, damp_local}, all[2];
  MPI_Allreduce(loc, all, 2, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me != 0) return;
  const double list[3] = {(double) time_origin, all[0], all[1]};
  int rlen = 0;
  if (region) region->length_restart_string(rlen);
  int n = (int) sizeof(list) + rlen;
  fwrite(&n, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 3, fp);
  if (region) region->write_restart(fp);
}

void FixIcedemWall::restart(char *buf)
{
  double list[3];
  memcpy(list, buf, sizeof(list));
  time_origin = (bigint) list[0];
  // the dissipated totals live on rank 0 (the vector sums over ranks)
  slip_local = (comm->me == 0) ? list[1] : 0.0;
  damp_local = (comm->me == 0) ? list[2] : 0.0;
  if (region) {
    int n = (int) sizeof(list);
    if (!region->restart(buf, n)) region_reset = 1;
  }
}

/* ---------------------------------------------------------------------- */

void FixIcedemWall::grow_arrays(int nmax)
{
  memory->grow(xi, nmax, nslot, "icedem/wall:xi");
  memory->grow(wid, nmax, nslot, "icedem/wall:wid");
}

void FixIcedemWall::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int k = 0; k < nslot; k++) {
    xi[j][k] = xi[i][k];
    wid[j][k] = wid[i][k];
  }
}

void FixIcedemWall::set_arrays(int i)
{
  for (int k = 0; k < nslot; k++) {
    xi[i][k] = 0.0;
    wid[i][k] = -1;
  }
}

int FixIcedemWall::pack_exchange(int i, double *buf)
{
  int m = 0;
  for (int k = 0; k < nslot; k++) {
    buf[m++] = xi[i][k];
    buf[m++] = ubuf(wid[i][k]).d;
  }
  return m;
}

int FixIcedemWall::unpack_exchange(int nlocal, double *buf)
{
  int m = 0;
  for (int k = 0; k < nslot; k++) {
    xi[nlocal][k] = buf[m++];
    wid[nlocal][k] = (int) ubuf(buf[m++]).i;
  }
  return m;
}

int FixIcedemWall::pack_restart(int i, double *buf)
{
  int m = 1;
  for (int k = 0; k < nslot; k++) {
    buf[m++] = xi[i][k];
    buf[m++] = ubuf(wid[i][k]).d;
  }
  buf[0] = m;
  return m;
}

void FixIcedemWall::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < nslot; k++) {
    xi[nlocal][k] = extra[nlocal][m++];
    wid[nlocal][k] = (int) ubuf(extra[nlocal][m++]).i;
  }
}

int FixIcedemWall::size_restart(int /*nlocal*/)
{
  return friction ? 1 + 2 * nslot : 0;
}

int FixIcedemWall::maxsize_restart()
{
  return friction ? 1 + 2 * nslot : 0;
}

double FixIcedemWall::memory_usage()
{
  if (!friction) return 0.0;
  return (double) atom->nmax * nslot * (sizeof(double) + sizeof(int));
}


/* ----------------------------------------------------------------------
   polyline wall: the bed y = b(x) through npoly points.  Segment j joins
   points j and j+1 (segment 0 and the last go on as rays).  A disc touches
   segment j where its centre projects onto the segment (from the start
   point inclusive to the end point exclusive) at a distance h, 0 <= h < r,
   on the upper side; it touches vertex k (1..npoly-2) only where the vertex
   is convex (a bump) and the centre is in the vertex's own region (past the
   end of segment k-1 and before the start of segment k), within r of it.  A
   valley vertex so gives two segment contacts, a bump one vertex contact,
   and collinear segments the plane's force.
------------------------------------------------------------------------- */

void FixIcedemWall::polyline_setup()
{
  const int nseg = npoly - 1;
  memory->create(ptx, nseg, "icedem/wall:ptx");
  memory->create(pty, nseg, "icedem/wall:pty");
  memory->create(pconvex, npoly, "icedem/wall:pconvex");
  for (int j = 0; j < nseg; j++) {
    const double dx = plx[j + 1] - plx[j], dy = ply[j + 1] - ply[j];
    const double len = sqrt(dx * dx + dy * dy);
    ptx[j] = dx / len;
    pty[j] = dy / len;
    pkmax = std::max(pkmax, len / dx);
  }
  // a centre whose height above the bed exceeds r sqrt(1 + slope^2) for the
  // steepest segment is farther than r from every segment and vertex (with a
  // margin for rounding): the quick test of the discs inside the ice
  pkmax *= 1.0 + 1.0e-9;
  for (int k = 0; k < npoly; k++) {
    pconvex[k] = 0;
    // a bump: the bed turns clockwise (downwards) at the vertex
    if (k > 0 && k < npoly - 1) pconvex[k] = (ptx[k - 1] * pty[k] - pty[k - 1] * ptx[k] < 0.0);
  }
  // uniform bins over [x_0, x_{N-1}], 4 per segment on average: bin b holds
  // the first segment whose x range reaches into it; a lookup walks on from
  // there over the (few) segments that end before x
  nbin = 4 * nseg;
  bin_x0 = plx[0];
  bin_inv = nbin / (plx[npoly - 1] - plx[0]);
  memory->create(binfirst, nbin, "icedem/wall:binfirst");
  int j = 0;
  for (int b = 0; b < nbin; b++) {
    const double xb = bin_x0 + b / bin_inv;
    while (j < nseg - 1 && plx[j + 1] < xb) j++;
    binfirst[b] = j;
  }
}

// the segment whose x range [x_j, x_{j+1}) holds x; segment 0 for x < x_0,
// the last segment for x >= x_{N-1} (the rays)
int FixIcedemWall::polyline_segment(double x) const
{
  const int nseg = npoly - 1;
  const double u = (x - bin_x0) * bin_inv;
  if (!(u >= 0.0)) return 0;
  if (u >= nbin) return nseg - 1;
  int j = binfirst[(int) u];
  while (j < nseg - 1 && plx[j + 1] <= x) j++;
  return j;
}

double FixIcedemWall::polyline_height(int i) const
{
  const double *xi = atom->x[i];
  const int j = polyline_segment(xi[0]);
  const double dx = plx[j + 1] - plx[j];
  return xi[1] - (ply[j] + (xi[0] - plx[j]) * ((ply[j + 1] - ply[j]) / dx));
}

// the friction-history slot of disc i for wall feature wallid (segment j:
// j, vertex k: npoly - 1 + k), else a free one with a fresh history
int FixIcedemWall::polyline_slot(int i, int wallid, unsigned &used)
{
  int k;
  for (k = 0; k < nslot; k++)
    if (wid[i][k] == wallid) break;
  if (k == nslot) {
    for (k = 0; k < nslot; k++)
      if (wid[i][k] < 0 && !(used & (1u << k))) break;
    if (k == nslot)
      error->one(FLERR,
                 "fix {}: disc {} touches the polyline wall at more than {} places (segments "
                 "much shorter than the disc): use fewer points", id, atom->tag[i], nslot);
    wid[i][k] = wallid;
    xi[i][k] = 0.0;
  }
  used |= 1u << k;
  return k;
}

void FixIcedemWall::polyline_post_force(bool update_history)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int nseg = npoly - 1;
  const double vw[2] = {0.0, 0.0};

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) {
      forget(i);
      continue;
    }
    const double cx = x[i][0], cy = x[i][1], r = radius[i];
    unsigned used = 0;
    const double hv = polyline_height(i);
    if (hv < 0.0) {
      behind(i);
    } else if (hv < r * pkmax) {
      // the segments whose x range meets [cx - r, cx + r]
      for (int j = polyline_segment(cx - r); j < nseg && (j == 0 || plx[j] <= cx + r); j++) {
        const double ux = cx - plx[j], uy = cy - ply[j];
        // vertex j (the start of segment j): a bump, the centre in its region
        if (j > 0 && pconvex[j]) {
          const double a0 = ux * ptx[j - 1] + uy * pty[j - 1];    // past the end of j-1
          const double a1 = ux * ptx[j] + uy * pty[j];            // before the start of j
          if (a0 >= 0.0 && a1 < 0.0 && ux * ux + uy * uy < r * r) {
            const int k = friction ? polyline_slot(i, nseg + j, used) : 0;
            contact(i, k, Vec2(-ux, -uy), vw, update_history);
          }
        }
        // segment j: the projection of the centre inside it, the centre above it
        const double t = ux * ptx[j] + uy * pty[j];
        if (j > 0 && !(t >= 0.0)) continue;
        if (j < nseg - 1) {
          const double te = (cx - plx[j + 1]) * ptx[j] + (cy - ply[j + 1]) * pty[j];
          if (!(te < 0.0)) continue;
        }
        const double h = ux * (-pty[j]) + uy * ptx[j];    // along the normal (-ty, tx)
        if (h >= 0.0 && h < r) {
          const Vec2 d(-(h * -pty[j]), -(h * ptx[j]));
          if (d.squaredNorm() > 0.0) {
            const int k = friction ? polyline_slot(i, j, used) : 0;
            contact(i, k, d, vw, update_history);
          }
        }
      }
    }
    // the disc has left every feature it does not touch now: forget their history
    if (friction)
      for (int k = 0; k < nslot; k++)
        if (!(used & (1u << k))) clear_slot(i, k);
  }
}
