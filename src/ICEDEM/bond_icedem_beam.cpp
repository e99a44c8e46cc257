/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   bond_style icedem/beam: the 2D elastic beam of Riikila et al. (2015),
   Eqs. 1-4, with axial and bending damping.  The force law lives in
   icedem_kernel.h; this file is the LAMMPS plumbing around it.
------------------------------------------------------------------------- */

#include "bond_icedem_beam.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_icedem_beam_history.h"
#include "icedem_beam_geometry.h"
#include "icedem_names.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>

using namespace LAMMPS_NS;
using ICEDEM::BEAM_BLOCK;
using ICEDEM::BeamBlockIn;
using ICEDEM::BeamBlockOut;
using ICEDEM::BeamResult;
using ICEDEM::Vec2;

/* ---------------------------------------------------------------------- */

BondIcedemBeam::BondIcedemBeam(LAMMPS *lmp) :
    Bond(lmp), ks(nullptr), kb(nullptr), smu(nullptr), bmu(nullptr), ecrit(nullptr),
    coeffs(nullptr), lmax_type(nullptr), damped(false), crit(ICEDEM::MEASURE_ENERGY),
    threshold(nullptr), history(nullptr), repair_off(false), nrepaired(0), benergy(nullptr),
    maxbenergy(0), energy_step(-1), benergy_step(-1), benergy_build(-1)
{
  partial_flag = 1;
  writedata = 1;
  single_extra = 4;    // l0, strain, theta1, theta2 (theta1 at the lower atom ID)
  svector = new double[single_extra];
}

/* ---------------------------------------------------------------------- */

BondIcedemBeam::~BondIcedemBeam()
{
  delete[] svector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(ks);
    memory->destroy(kb);
    memory->destroy(smu);
    memory->destroy(bmu);
    memory->destroy(ecrit);
    memory->destroy(lmax_type);
    memory->destroy(threshold);
    delete[] coeffs;
  }
  memory->destroy(benergy);
  // the beam history fix stays: a bond_style command given again (another
  // break mode, say) keeps every beam's reference state
}

/* ----------------------------------------------------------------------
   the internal fix that holds the beams' reference state, made by the
   bond_style command (also before the box: see FixIcedemBeamHistory::get);
   after read_restart the style is made without settings(): init_style()
   calls this
------------------------------------------------------------------------- */

FixIcedemBeamHistory *BondIcedemBeam::ensure_history()
{
  auto fix = FixIcedemBeamHistory::get(lmp, true);
  if (!fix) error->all(FLERR, "bond_style icedem/beam could not create its history fix");
  return fix;
}

/* ---------------------------------------------------------------------- */

void BondIcedemBeam::allocate()
{
  allocated = 1;
  const int np1 = atom->nbondtypes + 1;
  memory->create(setflag, np1, "bond:setflag");
  memory->create(ks, np1, "bond:ks");
  memory->create(kb, np1, "bond:kb");
  memory->create(smu, np1, "bond:smu");
  memory->create(bmu, np1, "bond:bmu");
  memory->create(ecrit, np1, "bond:ecrit");
  memory->create(lmax_type, np1, "bond:lmax_type");
  memory->create(threshold, np1, "bond:threshold");
  coeffs = new ICEDEM::BeamCoeff[np1];
  for (int i = 0; i < np1; i++) {
    setflag[i] = 0;
    ks[i] = kb[i] = smu[i] = bmu[i] = ecrit[i] = lmax_type[i] = threshold[i] = 0.0;
    coeffs[i] = {0.0, 0.0, 0.0, 0.0};
  }
}

/* ---------------------------------------------------------------------- */

// bond_style icedem/beam [break energy|strain|stress|no]

void BondIcedemBeam::settings(int narg, char **arg)
{
  crit = ICEDEM::MEASURE_ENERGY;
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "break") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR,
                   "bond_style icedem/beam: keyword break needs energy, strain, stress or no");
      if (strcmp(arg[iarg + 1], "energy") == 0) crit = ICEDEM::MEASURE_ENERGY;
      else if (strcmp(arg[iarg + 1], "strain") == 0) crit = ICEDEM::MEASURE_STRAIN;
      else if (strcmp(arg[iarg + 1], "stress") == 0) crit = ICEDEM::MEASURE_STRESS;
      else if (strcmp(arg[iarg + 1], "no") == 0) crit = ICEDEM::MEASURE_NONE;
      else
        error->all(FLERR, "bond_style icedem/beam: break {} unknown (use energy, strain, stress or no)",
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown bond_style icedem/beam keyword: {}", arg[iarg]);
    }
  }
  history = ensure_history();
}

/* ----------------------------------------------------------------------
   bond_coeff T ks kb s_mu b_mu E_c
------------------------------------------------------------------------- */

void BondIcedemBeam::coeff(int narg, char **arg)
{
  if (narg != 6)
    error->all(FLERR,
               "bond_coeff for icedem/beam needs 6 values: type ks kb s_mu b_mu E_c (got {})",
               narg);
  if (!allocated) allocate();

  int ilo, ihi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, ilo, ihi, error);
  const double ks_one = utils::numeric(FLERR, arg[1], false, lmp);
  const double kb_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double smu_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double bmu_one = utils::numeric(FLERR, arg[4], false, lmp);
  const double ec_one = utils::numeric(FLERR, arg[5], false, lmp);

  if (!(ks_one > 0.0)) error->all(FLERR, "bond_coeff icedem/beam: ks must be > 0 (got {})", ks_one);
  if (!(kb_one >= 0.0)) error->all(FLERR, "bond_coeff icedem/beam: kb must be >= 0 (got {})", kb_one);
  if (!(smu_one >= 0.0))
    error->all(FLERR, "bond_coeff icedem/beam: axial damping s_mu must be >= 0 (got {})", smu_one);
  if (!(bmu_one >= 0.0))
    error->all(FLERR, "bond_coeff icedem/beam: bending damping b_mu must be >= 0 (got {})",
               bmu_one);
  if (!(ec_one > 0.0))
    error->all(FLERR, "bond_coeff icedem/beam: breaking threshold (E_c, or strain or stress "
                      "with break strain|stress) must be > 0 (got {})", ec_one);

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    ks[i] = ks_one;
    kb[i] = kb_one;
    smu[i] = smu_one;
    bmu[i] = bmu_one;
    ecrit[i] = ec_one;
    coeffs[i] = {ks_one, kb_one, smu_one, bmu_one};
    setflag[i] = 1;
    count++;
  }
  if (count == 0) error->all(FLERR, "Incorrect args for bond coefficients");
}

/* ---------------------------------------------------------------------- */

void BondIcedemBeam::init_style()
{
  if (domain->dimension != 2)
    error->all(FLERR, "bond_style icedem/beam requires a 2d simulation (dimension 2)");
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "bond_style icedem/beam requires atom attributes radius, omega and torque "
               "(use atom_style bpm/sphere)");
  if (!atom->quat_flag)
    error->all(FLERR,
               "bond_style icedem/beam requires atom attribute quat to track disc rotations "
               "(use atom_style bpm/sphere)");
  if (force->bond != this)
    error->all(FLERR, "bond_style icedem/beam cannot be used as a sub-style of bond_style hybrid");
  if (force->newton_bond)
    error->all(FLERR, "bond_style icedem/beam requires newton_bond off (use: newton on off)");
  const double *lj = force->special_lj, *cl = force->special_coul;
  if (lj[1] != 0.0 || lj[2] != 1.0 || lj[3] != 1.0 || cl[1] != 1.0 || cl[2] != 1.0 ||
      cl[3] != 1.0)
    error->all(FLERR,
               "bond_style icedem/beam requires special_bonds lj 0 1 1 coul 1 1 1 "
               "(now lj {} {} {} coul {} {} {})",
               lj[1], lj[2], lj[3], cl[1], cl[2], cl[3]);
  if (!comm->ghost_velocity)
    error->all(FLERR,
               "bond_style icedem/beam requires ghost velocities and spins (use comm_modify vel "
               "yes)");

  // refresh the kernel's copy: fix adapt edits ks/kb/s_mu/b_mu via extract()
  // and then calls reinit() -> init() -> init_style()
  damped = false;
  for (int t = 1; t <= atom->nbondtypes; t++) {
    coeffs[t] = {ks[t], kb[t], smu[t], bmu[t]};
    if (smu[t] > 0.0 || bmu[t] > 0.0) damped = true;
    threshold[t] = (crit == ICEDEM::MEASURE_NONE) ? 1.0 : ecrit[t];
  }

  repair_off = false;
#ifdef ICEDEM_TEST_KNOBS
  // a test build only (cmake -DICEDEM_TEST_KNOBS=ON; doc: "Testing knobs"):
  // ICEDEM_TEST_PERTURB_THRESHOLD="RANK REL" scales the thresholds on one MPI
  // rank by (1 + REL), so the two copies of a beam across a rank boundary can
  // disagree; ICEDEM_TEST_NO_REPAIR=1 turns the agreement repair off
  if (const char *s = getenv("ICEDEM_TEST_NO_REPAIR")) repair_off = (atoi(s) != 0);
  if (const char *s = getenv("ICEDEM_TEST_PERTURB_THRESHOLD")) {
    int rank = -1;
    double rel = 0.0;
    if (sscanf(s, "%d %lg", &rank, &rel) == 2 && rank == comm->me && crit != ICEDEM::MEASURE_NONE)
      for (int t = 1; t <= atom->nbondtypes; t++) threshold[t] *= 1.0 + rel;
  }
#endif

  history = ensure_history();

  // longest reference length per type, cached for Comm::get_comm_cutoff()
  const int ntypes = atom->nbondtypes;
  std::vector<double> lmax(ntypes + 1, 0.0), all(ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < history->stored(i); m++) {
      const int t = atom->bond_type[i][m];
      if (t > 0 && t <= ntypes) lmax[t] = MAX(lmax[t], history->ref(i, m)[ICEDEM::REF_L0]);
    }
  MPI_Allreduce(lmax.data(), all.data(), ntypes + 1, MPI_DOUBLE, MPI_MAX, world);
  for (int t = 0; t <= ntypes; t++) lmax_type[t] = all[t];
}

/* ----------------------------------------------------------------------
   the block kernel, compiled for AVX-512 and AVX2 (+FMA) besides the
   baseline; the loader picks the best one the CPU has (GCC function
   multi-versioning), so a plugin built on one machine runs on any x86-64.
   Other compilers and CPUs get the plain build.
------------------------------------------------------------------------- */

// (ICEDEM_CLONES: icedem_kernel.h)

namespace {
template <bool DAMP, int CRIT> void block_kernel(const BeamBlockIn &in, BeamBlockOut &out);
#define ICEDEM_BLOCK_KERNEL(DAMP, CRIT)                                                   \
  ICEDEM_CLONES void block_kernel_##DAMP##_##CRIT(const BeamBlockIn &in, BeamBlockOut &out) \
  {                                                                                       \
    ICEDEM::beam_block<DAMP, CRIT>(in, out);                                              \
  }                                                                                       \
  template <> void block_kernel<DAMP, CRIT>(const BeamBlockIn &in, BeamBlockOut &out)     \
  {                                                                                       \
    block_kernel_##DAMP##_##CRIT(in, out);                                                \
  }
ICEDEM_BLOCK_KERNEL(true, 0)
ICEDEM_BLOCK_KERNEL(true, 1)
ICEDEM_BLOCK_KERNEL(true, 2)
ICEDEM_BLOCK_KERNEL(true, 3)
ICEDEM_BLOCK_KERNEL(false, 0)
ICEDEM_BLOCK_KERNEL(false, 1)
ICEDEM_BLOCK_KERNEL(false, 2)
ICEDEM_BLOCK_KERNEL(false, 3)
#undef ICEDEM_BLOCK_KERNEL
}    // namespace

/* ---------------------------------------------------------------------- */

void BondIcedemBeam::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
#define ICEDEM_EVAL(C)                                     \
  if (evflag) {                                            \
    if (damped) eval<1, true, C>();                        \
    else eval<1, false, C>();                              \
  } else {                                                 \
    if (damped) eval<0, true, C>();                        \
    else eval<0, false, C>();                              \
  }
  switch (crit) {
    case ICEDEM::MEASURE_ENERGY: ICEDEM_EVAL(ICEDEM::MEASURE_ENERGY); break;
    case ICEDEM::MEASURE_STRAIN: ICEDEM_EVAL(ICEDEM::MEASURE_STRAIN); break;
    case ICEDEM::MEASURE_STRESS: ICEDEM_EVAL(ICEDEM::MEASURE_STRESS); break;
    default: ICEDEM_EVAL(ICEDEM::MEASURE_NONE); break;
  }
#undef ICEDEM_EVAL

  // rank agreement: with newton_bond off each rank decides on its own copy of
  // a beam; a break that involved a ghost end is made known to all ranks, and
  // a rank whose copy survived breaks it too (one int reduced per step)
  if (crit != ICEDEM::MEASURE_NONE && comm->nprocs > 1 && !repair_off) {
    int nmine = (int) ghostbreaks.size(), nall = 0;
    MPI_Allreduce(&nmine, &nall, 1, MPI_INT, MPI_SUM, world);
    if (nall) repair();
  }
  ghostbreaks.clear();

  // at the start of a run: warn about new beams between overlapping discs
  if (update->setupflag) {
    tagint zmine = zerolen[0], zall = 0;
    MPI_Allreduce(&zmine, &zall, 1, MPI_LMP_TAGINT, MPI_MAX, world);
    if (zall) {
      tagint bmine = (zerolen[0] == zall) ? zerolen[1] : 0, ball = 0;
      MPI_Allreduce(&bmine, &ball, 1, MPI_LMP_TAGINT, MPI_MAX, world);
      error->all(FLERR, "bond_style icedem/beam: beam between atoms {} and {} has zero length",
                 zall < ball ? zall : ball, zall < ball ? ball : zall);
    }
    bigint mine = noverlap, all = 0;
    double ovall = 0.0;
    MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    MPI_Allreduce(&maxoverlap, &ovall, 1, MPI_DOUBLE, MPI_MAX, world);
    if (all && comm->me == 0)
      error->warning(FLERR,
                     "bond_style icedem/beam: {} beams join discs that overlap by more than 10% "
                     "of their radius sum (largest {:.0f}%); if such a beam breaks, the contact "
                     "pair style releases that overlap energy at once (check the lattice)",
                     all, 100.0 * ovall);
    noverlap = 0;
    maxoverlap = 0.0;
  }
}

/* ----------------------------------------------------------------------
   one beam's forces and torques on its owned ends (force on disc a: +fa,
   on disc b: -fa); f0, t0 = atom->f[0], atom->torque[0]
------------------------------------------------------------------------- */

inline void BondIcedemBeam::add_forces(double *f0, double *t0, int a, int b, int nlocal,
                                       double fx, double fy, double ta, double tb)
{
  if (a < nlocal) {
    f0[3 * a] += fx;
    f0[3 * a + 1] += fy;
    t0[3 * a + 2] += ta;
  }
  if (b < nlocal) {
    f0[3 * b] -= fx;
    f0[3 * b + 1] -= fy;
    t0[3 * b + 2] += tb;
  }
}

/* ----------------------------------------------------------------------
   the force loop.  CRIT picks the quantity compared with the threshold;
   one compare per beam catches breaking, blow-up (|strain| > 1 with break
   no) and non-finite values alike (a NaN fails the <= test); the 0 * E term
   makes a non-finite end rotation reach the test under every criterion.
------------------------------------------------------------------------- */

template <int EVFLAG, bool DAMP, int CRIT> void BondIcedemBeam::eval()
{
  const int nlocal = atom->nlocal;
  const int nbondlist = neighbor->nbondlist;
  if (nbondlist == 0) return;
  const int *bl = neighbor->bondlist[0];    // rows of (atom1, atom2, type), one block
  double *f0 = atom->f[0], *t0 = atom->torque[0];
  const double *x0 = atom->x[0], *v0 = atom->v[0], *w0 = atom->omega[0], *q0 = atom->quat[0];
  const char *bsw = history->entry_swap();
  const double *const *bref = history->entry_ref_ptrs();    // entry n's reference
  // a creep fix checks at the end of this step: keep the beam energies
  double *ben = nullptr;
  if (energy_step == update->ntimestep) {
    if (nbondlist > maxbenergy) {
      maxbenergy = nbondlist + nbondlist / 64 + 64;
      memory->destroy(benergy);
      memory->create(benergy, maxbenergy, "icedem/beam:benergy");
    }
    ben = benergy;
  }

  // three passes per block of beams: gather the inputs into arrays (the
  // per-atom arrays read through their contiguous blocks, x[0] + 3 i, ...),
  // evaluate the beam law and the breaking measure on the whole block in
  // SIMD lanes, then scatter the forces beam by beam in bond-list order; a
  // beam the kernel marks slow (large rotation, beyond its threshold,
  // non-finite) is evaluated again by the scalar law and handled there
  constexpr int PREFETCH = 16;
  BeamBlockIn in;
  BeamBlockOut out;
  int bn[BEAM_BLOCK], ba[BEAM_BLOCK], bb[BEAM_BLOCK];

  int n = 0;
  while (n < nbondlist) {
    int m = 0;
    for (; n < nbondlist && m < BEAM_BLOCK; n++) {
      const int type = bl[3 * n + 2];
      if (type <= 0) continue;
      const int i1 = bl[3 * n];
      const int i2 = bl[3 * n + 1];
#if defined(__GNUC__)
      // the far end of the beam PREFETCH entries ahead is a random access
      // (the near end, atom1, runs through the atoms in order)
      if (n + PREFETCH < nbondlist) {
        const int j = bl[3 * (n + PREFETCH) + 1];
        __builtin_prefetch(x0 + 3 * j);
        __builtin_prefetch(v0 + 3 * j);
        __builtin_prefetch(w0 + 3 * j + 2);
        __builtin_prefetch(q0 + 4 * j);
        // the entry's reference, in the row of its owned atom
        __builtin_prefetch(bref[n + PREFETCH]);
      }
#endif
      // disc a is the one with the lower ID, from the entry's flag set at the
      // last neighbour build (a compare of the tags here would need both
      // ends' IDs from memory, and a branch on their random order mispredicts)
      const int sw = -static_cast<int>(bsw[n]);
      const int a = i1 ^ ((i1 ^ i2) & sw), b = i1 ^ i2 ^ a;
      const double *ref = bref[n];
      if (ref[ICEDEM::REF_L0] == 0.0 && !set_reference(n, i1, i2)) continue;
      const double *xa = x0 + 3 * a, *xb = x0 + 3 * b;
      const double *va = v0 + 3 * a, *vb = v0 + 3 * b;
      in.dx[m] = xb[0] - xa[0];
      in.dy[m] = xb[1] - xa[1];
      in.dvx[m] = vb[0] - va[0];
      in.dvy[m] = vb[1] - va[1];
      const Vec2 za = ICEDEM::rot_from_quat(q0[4 * a], q0[4 * a + 3]);
      const Vec2 zb = ICEDEM::rot_from_quat(q0[4 * b], q0[4 * b + 3]);
      in.zac[m] = za.x();
      in.zas[m] = za.y();
      in.zbc[m] = zb.x();
      in.zbs[m] = zb.y();
      in.wa[m] = w0[3 * a + 2];
      in.wb[m] = w0[3 * b + 2];
      in.l0[m] = ref[ICEDEM::REF_L0];
      in.uac[m] = ref[ICEDEM::REF_UA_C];
      in.uas[m] = ref[ICEDEM::REF_UA_S];
      in.ubc[m] = ref[ICEDEM::REF_UB_C];
      in.ubs[m] = ref[ICEDEM::REF_UB_S];
      const ICEDEM::BeamCoeff &c = coeffs[type];
      in.ks[m] = c.ks;
      in.kb[m] = c.kb;
      in.smu[m] = c.smu;
      in.bmu[m] = c.bmu;
      in.thr[m] = threshold[type];
      bn[m] = n;
      ba[m] = a;
      bb[m] = b;
      m++;
    }
    if (m == 0) break;
    for (int k = m; k < BEAM_BLOCK; k++) in.pad(k);
    block_kernel<DAMP, CRIT>(in, out);

    for (int k = 0; k < m; k++) {
      const int a = ba[k], b = bb[k];
      if (out.slow[k] != 0.0) {
        slow_beam<EVFLAG, DAMP, CRIT>(bn[k], a, b, in, k, ben);
        continue;
      }
      if (bl[3 * bn[k] + 2] <= 0) continue;    // broken in this block as an earlier entry's twin
      if (ben) ben[bn[k]] = out.energy[k];
      add_forces(f0, t0, a, b, nlocal, out.fx[k], out.fy[k], out.ta[k], out.tb[k]);
      if (EVFLAG)
        tally(a, b, nlocal, out.energy[k], Vec2(out.fx[k], out.fy[k]), Vec2(in.dx[k], in.dy[k]));
    }
  }
  if (ben) {
    benergy_step = update->ntimestep;
    benergy_build = neighbor->ncalls;
  }
}

/* ----------------------------------------------------------------------
   a beam the block kernel marked slow: the scalar law (atan2 beyond the
   series' range), then the threshold test; breaks or stops if it fails
------------------------------------------------------------------------- */

template <int EVFLAG, bool DAMP, int CRIT>
void BondIcedemBeam::slow_beam(int n, int a, int b, const BeamBlockIn &in, int k, double *ben)
{
  const int type = neighbor->bondlist[n][2];
  if (type <= 0) return;    // broken in this block as the twin of an earlier entry
  const int nlocal = atom->nlocal;
  const Vec2 d(in.dx[k], in.dy[k]);
  const Vec2 dv(in.dvx[k], in.dvy[k]);
  const Vec2 za(in.zac[k], in.zas[k]), zb(in.zbc[k], in.zbs[k]);
  BeamResult r;
  ICEDEM::beam_force<DAMP>(coeffs[type], history->entry_ref(n), d, dv,
                           za, zb, in.wa[k], in.wb[k], r);
  const double measure = ICEDEM::break_measure<CRIT>(r.energy, r.eps, r.tha, r.thb,
                                                     coeffs[type].ks, coeffs[type].kb, in.l0[k]);
  // brittle breaking: a beam beyond its threshold breaks and exerts no force
  if (!(measure <= threshold[type])) {
    over_threshold(n, a, b, type, r, d);
    return;
  }
  if (ben) ben[n] = r.energy;
  add_forces(atom->f[0], atom->torque[0], a, b, nlocal, r.fa.x(), r.fa.y(), r.ta, r.tb);
  if (EVFLAG) tally(a, b, nlocal, r.energy, r.fa, d);
}

/* ----------------------------------------------------------------------
   a beam failed the threshold test: stop on non-finite values or (break
   no) a blow-up, else break it.  Kept out of line: the force loop only
   pays for it when something happens.
------------------------------------------------------------------------- */

void BondIcedemBeam::over_threshold(int n, int a, int b, int type, const BeamResult &r,
                                    const Vec2 &d)
{
  const tagint *tag = atom->tag;
  if (!std::isfinite(r.eps) || !std::isfinite(r.tha) || !std::isfinite(r.thb) ||
      !std::isfinite(r.energy))
    error->one(FLERR,
               "bond_style icedem/beam: beam between atoms {} and {} has non-finite strain {} or "
               "end rotations {} {} at step {}: the run blew up (time step too large?)",
               tag[a], tag[b], r.eps, r.tha, r.thb, update->ntimestep);
  if (crit == ICEDEM::MEASURE_NONE)
    error->one(FLERR,
               "bond_style icedem/beam: beam between atoms {} and {} has strain {:.6g} (|strain| "
               "> 1) at step {} with break no: the run is unstable (time step too large?)",
               tag[a], tag[b], r.eps, update->ntimestep);
  if (a >= atom->nlocal || b >= atom->nlocal) {
    ghostbreaks.push_back(tag[a]);
    ghostbreaks.push_back(tag[b]);
  }
  break_one(n, a, b, type, r, d);
}

/* ----------------------------------------------------------------------
   turn the beam off; the rank owning the lower-ID atom records the event
------------------------------------------------------------------------- */

void BondIcedemBeam::break_one(int n, int a, int b, int type, const BeamResult &r,
                               const Vec2 &d)
{
  if (!history->break_beam(n, a, b, true) || !history->events_wanted()) return;
  const int ia = (a < atom->nlocal) ? a : atom->map(atom->tag[a]);
  double **x = atom->x;
  IcedemBreakEvent ev;
  ev.step = update->ntimestep;
  ev.id1 = atom->tag[a];
  ev.id2 = atom->tag[b];
  ev.x = x[ia][0] + 0.5 * d.x();
  ev.y = x[ia][1] + 0.5 * d.y();
  ev.energy = r.energy;
  const double eaxial = 0.5 * ks[type] * r.eps * r.eps;
  const double ebend = 0.5 * kb[type] * (r.tha * r.tha + r.thb * r.thb);
  ev.mode = 3;
  if (eaxial >= ebend && r.eps > 0.0) ev.mode = 1;
  else if (eaxial >= ebend && r.eps < 0.0) ev.mode = 2;
  history->record_event(ev);
}

/* ----------------------------------------------------------------------
   repair (after all beam forces of the step): gather the (low, high) IDs of
   every break that involved a ghost end; a rank whose copy of such a beam is
   still active breaks it too and takes back the force, torque, energy and
   virial that copy gave its owned atoms in this step, so that both copies
   stopped acting in the same step and no beam survives on one atom only
------------------------------------------------------------------------- */

void BondIcedemBeam::repair()
{
  const int nprocs = comm->nprocs;
  gcounts.resize(nprocs);
  gdispls.resize(nprocs);
  int nmine = (int) ghostbreaks.size();
  MPI_Allgather(&nmine, 1, MPI_INT, gcounts.data(), 1, MPI_INT, world);
  int total = 0;
  for (int p = 0; p < nprocs; p++) {
    gdispls[p] = total;
    total += gcounts[p];
  }
  allbreaks.resize(total);
  MPI_Allgatherv(ghostbreaks.data(), nmine, MPI_LMP_TAGINT, allbreaks.data(), gcounts.data(),
                 gdispls.data(), MPI_LMP_TAGINT, world);

  double **f = atom->f, **torque = atom->torque;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  BeamResult r;
  for (int k = 0; k + 1 < total; k += 2) {
    const tagint ids[2] = {allbreaks[k], allbreaks[k + 1]};
    for (int e = 0; e < 2; e++) {
      const int i = atom->map(ids[e]);
      if (i < 0 || i >= nlocal) continue;
      for (int n = history->first_entry(i); n < nbondlist && bondlist[n][0] == i; n++) {
        const int type = bondlist[n][2];
        if (type <= 0 || tag[bondlist[n][1]] != ids[1 - e]) continue;
        const ICEDEM::BeamEnds be = ICEDEM::beam_ends(atom, bondlist[n][0], bondlist[n][1]);
        const int a = be.a, b = be.b;
        const Vec2 &d = be.d;
        ICEDEM::beam_eval(coeffs[type], history->entry_ref(n, i), be, damped, r);
        // take back what this copy gave (x - y == x + (-y): the same bits)
        add_forces(f[0], torque[0], a, b, nlocal, -r.fa.x(), -r.fa.y(), -r.ta, -r.tb);
        if (evflag) tally(a, b, nlocal, -r.energy, -r.fa, d);
        break_one(n, a, b, type, r, d);
        nrepaired++;
      }
    }
  }
}

/* ----------------------------------------------------------------------
   first sight of a beam: make it stress-free in the current configuration
------------------------------------------------------------------------- */

bool BondIcedemBeam::set_reference(int n, int i1, int i2)
{
  const ICEDEM::BeamEnds be = ICEDEM::beam_ends(atom, i1, i2);
  double ref[ICEDEM::REF_SIZE];
  if (!ICEDEM::beam_reference(be.d, be.za, be.zb, ref)) {
    // at the start of a run every rank reaches compute(): report it once,
    // collectively, after the loop (error->one output can be lost in the
    // abort on more than one rank); later in a run only this rank knows
    if (update->setupflag) {
      if (!zerolen[0]) {
        zerolen[0] = atom->tag[be.a];
        zerolen[1] = atom->tag[be.b];
      }
      return false;
    }
    error->one(FLERR, "bond_style icedem/beam: beam between atoms {} and {} has zero length",
               atom->tag[be.a], atom->tag[be.b]);
  }
  history->set_reference(n, i1, i2, ref);
  // a beam that joins overlapping discs holds them apart; if it breaks, the
  // contact pair style releases the overlap at once (counted, warned at setup)
  if (atom->radius_flag && be.a < atom->nlocal) {
    const double rsum = atom->radius[be.a] + atom->radius[be.b];
    if (ref[ICEDEM::REF_L0] < 0.9 * rsum) {
      noverlap++;
      const double ov = 1.0 - ref[ICEDEM::REF_L0] / rsum;
      if (ov > maxoverlap) maxoverlap = ov;
    }
  }
  return true;
}

/* ----------------------------------------------------------------------
   beam energies of a step, per bond-list entry, for fix icedem/creep: a fix
   asks for the step it will need; the force evaluation of that step keeps
   them; they are valid for that step until the bond list is rebuilt
------------------------------------------------------------------------- */

void BondIcedemBeam::request_energies(bigint step)
{
  energy_step = step;
}

const double *BondIcedemBeam::energies(bigint step) const
{
  return (benergy && benergy_step == step && benergy_build == neighbor->ncalls) ? benergy
                                                                                  : nullptr;
}

/* ----------------------------------------------------------------------
   energy and virial; with newton_bond off each owned atom gets half.
   The lateral force makes r x f asymmetric: the xy entry is symmetrised.
------------------------------------------------------------------------- */

void BondIcedemBeam::tally(int a, int b, int nlocal, double ebond, const Vec2 &fa, const Vec2 &d)
{
  const double wa = (a < nlocal) ? 0.5 : 0.0;
  const double wb = (b < nlocal) ? 0.5 : 0.0;
  if (eflag_either) {
    if (eflag_global) energy += (wa + wb) * ebond;
    if (eflag_atom) {
      if (a < nlocal) eatom[a] += 0.5 * ebond;
      if (b < nlocal) eatom[b] += 0.5 * ebond;
    }
  }
  if (vflag_either) {
    // del = x_a - x_b = -d, force on a = fa
    double vv[6];
    vv[0] = -d.x() * fa.x();
    vv[1] = -d.y() * fa.y();
    vv[2] = 0.0;
    vv[3] = -0.5 * (d.x() * fa.y() + d.y() * fa.x());
    vv[4] = 0.0;
    vv[5] = 0.0;
    if (vflag_global)
      for (int k = 0; k < 6; k++) virial[k] += (wa + wb) * vv[k];
    if (vflag_atom) {
      for (int k = 0; k < 6; k++) {
        if (a < nlocal) vatom[a][k] += 0.5 * vv[k];
        if (b < nlocal) vatom[b][k] += 0.5 * vv[k];
      }
    }
  }
}

/* ---------------------------------------------------------------------- */

double BondIcedemBeam::equilibrium_distance(int i)
{
  return (lmax_type && i >= 0 && i <= atom->nbondtypes) ? lmax_type[i] : 0.0;
}

/* ---------------------------------------------------------------------- */

void BondIcedemBeam::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  const int n = atom->nbondtypes + 1;
  fwrite(&ks[1], sizeof(double), n - 1, fp);
  fwrite(&kb[1], sizeof(double), n - 1, fp);
  fwrite(&smu[1], sizeof(double), n - 1, fp);
  fwrite(&bmu[1], sizeof(double), n - 1, fp);
  fwrite(&ecrit[1], sizeof(double), n - 1, fp);
}

/* ---------------------------------------------------------------------- */

void BondIcedemBeam::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int n = atom->nbondtypes;
  if (comm->me == 0) {
    utils::sfread(FLERR, &ks[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &kb[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &smu[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &bmu[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &ecrit[1], sizeof(double), n, fp, nullptr, error);
  }
  MPI_Bcast(&ks[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&kb[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&smu[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&bmu[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&ecrit[1], n, MPI_DOUBLE, 0, world);
  for (int i = 1; i <= n; i++) {
    coeffs[i] = {ks[i], kb[i], smu[i], bmu[i]};
    setflag[i] = 1;
  }
}

/* ----------------------------------------------------------------------
   the bond_style keywords (read_restart restores the style without calling
   settings()): every keyword of settings() must be written here
------------------------------------------------------------------------- */

void BondIcedemBeam::write_restart_settings(FILE *fp)
{
  fwrite(&crit, sizeof(int), 1, fp);
}

void BondIcedemBeam::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) utils::sfread(FLERR, &crit, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&crit, 1, MPI_INT, 0, world);
  if (crit < ICEDEM::MEASURE_NONE || crit > ICEDEM::MEASURE_STRESS)
    error->all(FLERR, "bond_style icedem/beam: restart file holds an unknown break mode {}",
               crit);
}

/* ---------------------------------------------------------------------- */

void BondIcedemBeam::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->nbondtypes; i++)
    utils::print(fp, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i, ks[i], kb[i], smu[i],
                 bmu[i], ecrit[i]);
}

/* ----------------------------------------------------------------------
   elastic energy of one beam for compute bond/local; fforce is the axial
   force divided by the distance (LAMMPS convention).  svector holds
   l0, strain, theta at the lower atom ID, theta at the higher atom ID.
------------------------------------------------------------------------- */

double BondIcedemBeam::single(int type, double /*rsq*/, int i, int j, double &fforce)
{
  fforce = 0.0;
  for (int k = 0; k < single_extra; k++) svector[k] = 0.0;
  if (!history) return 0.0;

  const tagint *tag = atom->tag;
  int owner = i, slot = (i < atom->nlocal) ? history->find_slot(i, tag[j]) : -1;
  if (slot < 0 && j < atom->nlocal) {
    owner = j;
    slot = history->find_slot(j, tag[i]);
  }
  if (slot < 0) return 0.0;
  const double *ref = history->ref(owner, slot);
  if (ref[ICEDEM::REF_L0] == 0.0) return 0.0;    // not yet evaluated

  ICEDEM::BeamEnds be = ICEDEM::beam_ends(atom, i, j);
  double dx = be.d.x(), dy = be.d.y(), dz = 0.0;
  domain->minimum_image(FLERR, dx, dy, dz);
  be.d = Vec2(dx, dy);
  const Vec2 &d = be.d;
  BeamResult r;
  ICEDEM::beam_eval(coeffs[type], ref, be, false, r);

  const double l = d.norm();
  fforce = -(ks[type] * r.eps / ref[ICEDEM::REF_L0]) / l;
  svector[0] = ref[ICEDEM::REF_L0];
  svector[1] = r.eps;
  svector[2] = r.tha;
  svector[3] = r.thb;
  return r.energy;
}

/* ---------------------------------------------------------------------- */

void *BondIcedemBeam::extract(const char *str, int &dim)
{
  dim = 1;
  if (strcmp(str, "ks") == 0) return (void *) ks;
  if (strcmp(str, "kb") == 0) return (void *) kb;
  if (strcmp(str, "s_mu") == 0) return (void *) smu;
  if (strcmp(str, "b_mu") == 0) return (void *) bmu;
  if (strcmp(str, "E_c") == 0) return (void *) ecrit;
  return nullptr;
}
