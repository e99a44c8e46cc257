/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#include "fix_icedem_beam_history.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "modify.h"
#include "output.h"
#include "update.h"

#include "icedem_kernel.h"
#include "icedem_internal_fix.h"
#include "icedem_names.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr double BIG = 1.0e300;
// first value of the fix's global restart data: the layout of its per-atom rows
static constexpr double RESTART_FORMAT = -2.0;

static_assert(FixIcedemBeamHistory::NREF == ICEDEM::REF_SIZE, "history layout");

/* ---------------------------------------------------------------------- */

FixIcedemBeamHistory::FixIcedemBeamHistory(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), hist(nullptr), nbal(nullptr), bslot(nullptr), bref(nullptr), bswap(nullptr),
    want_ev(false), maxbondlist(0),
    firstentry(nullptr), maxfirst(0), nbroken_total(0),
    nbroken_step(0), laststep(-1), nbroken_pending(0)
{
  if (narg != 3) error->all(FLERR, "Illegal fix ICEDEM_BEAM_HISTORY command (internal fix)");
  // the rows grow with the atoms' bonds (ensure_slots): none yet
  nslot = 0;

  restart_peratom = 1;
  restart_global = 1;
  create_attribute = 1;
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;
  maxexchange = 1 + row(atom->bond_per_atom);
  wd_section = 1;

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; i++) set_arrays(i);
}

/* ---------------------------------------------------------------------- */

FixIcedemBeamHistory::~FixIcedemBeamHistory()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(hist);
  memory->destroy(nbal);
  memory->destroy(bslot);
  memory->sfree(bref);
  memory->destroy(bswap);
  memory->destroy(firstentry);
}

/* ---------------------------------------------------------------------- */

int FixIcedemBeamHistory::setmask()
{
  return PRE_EXCHANGE | PRE_NEIGHBOR | POST_NEIGHBOR | MIN_POST_NEIGHBOR | PRE_FORCE | END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixIcedemBeamHistory::init()
{
  datarec.clear();    // a later set_arrays() is for a new atom, not one of read_data's
  datarec.shrink_to_fit();
  datarec_used = 0;
  if (atom->bond_per_atom <= 0) error->all(FLERR, "bond_style icedem/beam needs bonds per atom > 0");
  // buffers of atom exchange and restart files: room for a full row
  maxexchange = 1 + row(atom->bond_per_atom);
}

/* ----------------------------------------------------------------------
   rows of n slots (an atom has more bonds than the rows hold): the rows are
   laid out anew, slots kept.  The width only grows; it follows the bonds
   the atoms have, so a data file's spare bond capacity costs nothing here
   until beams fill it (fix icedem/creep, icedem/create_beams).
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::ensure_slots(int n)
{
  if (n <= nslot) return;
  const int nmax = atom->nmax;
  double **old = hist;
  hist = nullptr;
  memory->create(hist, nmax > 0 ? nmax : 1, row(n), "icedem/beam:hist");
  for (int i = 0; i < nmax; i++) {
    memset(hist[i], 0, row(n) * sizeof(double));
    if (!old) continue;
    memcpy(hist[i], old[i], (size_t) nslot * NREF * sizeof(double));
    memcpy(hist[i] + n * NREF, old[i] + nslot * NREF, nslot * sizeof(tagint));
  }
  memory->destroy(old);
  nslot = n;
  maxexchange = 1 + row(MAX(nslot, atom->bond_per_atom));
}

void FixIcedemBeamHistory::ensure_slots_for_bonds()
{
  const int *num_bond = atom->num_bond;
  int most = 0;
  for (int i = 0; i < atom->nlocal; i++) most = MAX(most, num_bond[i]);
  ensure_slots(most);
}

int FixIcedemBeamHistory::stored(int i) const
{
  return MIN(atom->num_bond[i], nslot);
}

tagint FixIcedemBeamHistory::slot_tag(int i, int m) const
{
  tagint t;
  memcpy(&t, reinterpret_cast<const char *>(hist[i] + nslot * NREF) + m * sizeof(tagint),
         sizeof(tagint));
  return t;
}

void FixIcedemBeamHistory::set_slot_tag(int i, int m, tagint t)
{
  memcpy(reinterpret_cast<char *>(hist[i] + nslot * NREF) + m * sizeof(tagint), &t,
         sizeof(tagint));
}

void FixIcedemBeamHistory::clear_slot(int i, int m)
{
  memset(slot_ref(i, m), 0, NREF * sizeof(double));
  set_slot_tag(i, m, 0);
}

void FixIcedemBeamHistory::move_slot(int i, int from, int to)
{
  memcpy(slot_ref(i, to), slot_ref(i, from), NREF * sizeof(double));
  set_slot_tag(i, to, slot_tag(i, from));
}

void FixIcedemBeamHistory::swap_slots(int i, int m, int k)
{
  double *a = slot_ref(i, m), *b = slot_ref(i, k);
  for (int q = 0; q < NREF; q++) std::swap(a[q], b[q]);
  const tagint t = slot_tag(i, m);
  set_slot_tag(i, m, slot_tag(i, k));
  set_slot_tag(i, k, t);
}

// the stored slots of atom i as one message: count k, k references, k IDs.
// The slots are aligned with the atom's bonds first: a command run since
// the last neighbour build (delete_atoms ... bond yes moves an atom's last
// bond into the place of a removed one) may have moved a bond beyond the
// first num_bond slots, and only those travel.
int FixIcedemBeamHistory::pack_row(int i, double *buf)
{
  ensure_slots(atom->num_bond[i]);
  align_slots(i);
  const int k = stored(i);
  buf[0] = k;
  if (k == 0) return 1;
  memcpy(&buf[1], hist[i], (size_t) k * NREF * sizeof(double));
  memcpy(&buf[1 + k * NREF], hist[i] + nslot * NREF, k * sizeof(tagint));
  return 1 + row(k);
}

int FixIcedemBeamHistory::unpack_row(int i, const double *buf)
{
  const int k = static_cast<int>(buf[0]);
  ensure_slots(k);
  set_arrays(i);
  if (k == 0) return 1;
  memcpy(hist[i], &buf[1], (size_t) k * NREF * sizeof(double));
  memcpy(hist[i] + nslot * NREF, &buf[1 + k * NREF], k * sizeof(tagint));
  return 1 + row(k);
}

/* ----------------------------------------------------------------------
   before the first neighbour build of a run, ghosts exist: check that every
   beam partner is within the communication cutoff (else LAMMPS would only
   report "Bond atoms missing")
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::setup_pre_neighbor()
{
  const int nlocal = atom->nlocal;
  const int *num_bond = atom->num_bond;
  tagint **bond_atom = atom->bond_atom;
  int **bond_type = atom->bond_type;
  const tagint *tag = atom->tag;
  double **x = atom->x;
  const double cut = MAX(comm->cutghostuser, neighbor->cutneighmax);

  double lmax = 0.0;
  tagint miss[2] = {0, 0};    // a beam whose partner is not here (owned atom, partner)
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < num_bond[i]; m++) {
      if (bond_type[i][m] <= 0) continue;
      int j = atom->map(bond_atom[i][m]);
      // (a map entry of a deleted atom may be stale: check the index and tag)
      if (j < 0 || j >= nlocal + atom->nghost || tag[j] != bond_atom[i][m]) {
        if (!miss[0] || tag[i] < miss[0]) {
          miss[0] = tag[i];
          miss[1] = bond_atom[i][m];
        }
        continue;
      }
      j = domain->closest_image(i, j);
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = x[j][2] - x[i][2];
      lmax = MAX(lmax, sqrt(dx * dx + dy * dy + dz * dz));
    }
  double all = 0.0;
  MPI_Allreduce(&lmax, &all, 1, MPI_DOUBLE, MPI_MAX, world);

  // a partner that is not even a ghost: either it no longer exists (lost),
  // or it is farther than the ghost cutoff (say how far)
  tagint first = miss[0] ? miss[0] : MAXTAGINT, firstall = 0;
  MPI_Allreduce(&first, &firstall, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (firstall != MAXTAGINT) {
    tagint pair[2] = {0, 0}, pairall[2] = {0, 0};
    if (miss[0] == firstall) {
      pair[0] = miss[0];
      pair[1] = miss[1];
    }
    MPI_Allreduce(pair, pairall, 2, MPI_LMP_TAGINT, MPI_MAX, world);
    // the owners of the two atoms give their positions
    double pos[4] = {-BIG, -BIG, -BIG, -BIG}, posall[4];
    for (int e = 0; e < 2; e++) {
      const int k = atom->map(pairall[e]);
      if (k >= 0 && k < nlocal && tag[k] == pairall[e]) {
        pos[2 * e] = x[k][0];
        pos[2 * e + 1] = x[k][1];
      }
    }
    MPI_Allreduce(pos, posall, 4, MPI_DOUBLE, MPI_MAX, world);
    if (posall[2] == -BIG)
      error->all(FLERR,
                 "bond_style icedem/beam: atom {} of the beam between atoms {} and {} does not "
                 "exist (lost: it left the box through a non-periodic boundary, or was deleted "
                 "without its beams)", pairall[1], MIN(pairall[0], pairall[1]),
                 MAX(pairall[0], pairall[1]));
    double dx = posall[2] - posall[0], dy = posall[3] - posall[1], dz = 0.0;
    domain->minimum_image(FLERR, dx, dy, dz);
    const double len = sqrt(dx * dx + dy * dy);
    error->all(FLERR,
               "bond_style icedem/beam: the beam between atoms {} and {} is {:.6g} long, beyond "
               "the communication cutoff {:.6g} (atom {} is not a ghost of atom {}'s rank); use "
               "comm_modify cutoff {:.6g} or larger (beam length plus skin, with margin)",
               MIN(pairall[0], pairall[1]), MAX(pairall[0], pairall[1]), len, cut, pairall[1],
               pairall[0], 1.25 * MAX(len, all) + neighbor->skin);
  }
  if (all > cut)
    error->all(FLERR,
               "bond_style icedem/beam: communication cutoff {:.6g} is shorter than the longest "
               "beam ({:.6g}); use comm_modify cutoff {:.6g} (longest beam plus skin, with margin)",
               cut, all, 1.25 * all + neighbor->skin);
}

/* ---------------------------------------------------------------------- */

int FixIcedemBeamHistory::find_slot(int i, tagint partner) const
{
  const int k = stored(i);
  for (int m = 0; m < k; m++)
    if (atom->bond_atom[i][m] == partner && slot_tag(i, m) == partner) return m;
  return -1;
}

/* ---------------------------------------------------------------------- */

const double *FixIcedemBeamHistory::entry_ref(int n) const
{
  return entry_ref(n, neighbor->bondlist[n][0]);
}

void FixIcedemBeamHistory::set_reference(int n, int i1, int i2, const double *r)
{
  const size_t bytes = ICEDEM::REF_SIZE * sizeof(double);
  memcpy(slot_ref(i1, bslot[n]), r, bytes);
  // with both ends owned (a beam through a periodic boundary: two entries)
  // the partner's slot is set too, so its entry finds the reference set
  if (i2 >= atom->nlocal) return;
  const int k = find_slot(i2, atom->tag[i1]);
  if (k >= 0) memcpy(slot_ref(i2, k), r, bytes);
}

/* ----------------------------------------------------------------------
   make slot m of atom i hold the history of bond_atom[i][m]: other commands
   (delete_bonds, create_bonds, read_data add) edit bond_atom without us, so
   find each partner's data wherever it is and reset slots that are new
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::align_slots(int i)
{
  // (the rows hold every bond of the owned atoms: ensure_slots_for_bonds)
  const tagint *partner = atom->bond_atom[i];
  const int nb = atom->num_bond[i];
  for (int m = 0; m < nb; m++) {
    if (slot_tag(i, m) == partner[m]) continue;
    int k;
    for (k = m + 1; k < nslot; k++)
      if (slot_tag(i, k) == partner[m]) break;
    if (k < nslot) {
      swap_slots(i, m, k);
    } else {
      clear_slot(i, m);
      set_slot_tag(i, m, partner[m]);
    }
  }
}

/* ---------------------------------------------------------------------- */


/* ----------------------------------------------------------------------
   map neighbor->bondlist entries to slots.  The loop repeats the order in
   which LAMMPS builds the bond list (ntopo bond_all / bond_partial with
   newton_bond off), so no search is needed; each entry is verified.
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::post_neighbor()
{
  const int nbondlist = neighbor->nbondlist;
  int **bondlist = neighbor->bondlist;
  if (nbondlist > maxbondlist) {
    maxbondlist = nbondlist + nbondlist / 64 + 64;    // beams mostly break: little margin
    memory->destroy(bslot);
    memory->sfree(bref);
    memory->destroy(bswap);
    memory->create(bslot, maxbondlist, "icedem/beam:bslot");
    // (memory->create refuses arrays of pointers)
    bref = static_cast<double **>(
        memory->smalloc((bigint) maxbondlist * sizeof(double *), "icedem/beam:bref"));
    memory->create(bswap, maxbondlist, "icedem/beam:bswap");
  }
  if (atom->nlocal > maxfirst) {
    maxfirst = atom->nmax;
    memory->destroy(firstentry);
    memory->create(firstentry, maxfirst, "icedem/beam:firstentry");
  }

  const int nlocal = atom->nlocal;
  const int *num_bond = atom->num_bond;
  tagint **bond_atom = atom->bond_atom;
  int **bond_type = atom->bond_type;

  // The bond list holds, for each owned atom i in order and its bonds m in
  // order, the active ones whose closest partner image j has i < j.  So the
  // entries of atom i match its bonds in order: entry n belongs to bond m if
  // it starts at i and its partner carries tag bond_atom[i][m]; a bond with
  // no entry was skipped for i > j (its copy is in the partner's entries).
  // This needs neither atom->map nor domain->closest_image (which were 5 % of
  // the run time); the partner tag and the total count are still checked.
  const tagint *tag = atom->tag;
  ensure_slots_for_bonds();
  int n = 0, bad = 0;
  for (int i = 0; i < nlocal; i++) {
    // slots stay aligned with the bonds through this fix's own edits, sorting
    // and migration; a disc whose bond count changed since its last alignment
    // (beams broken or added, a new or migrated disc: -1) is aligned again.
    // Checking every disc at every build would read every row's partner IDs,
    // a cache miss per disc (4-5 % of the benchmark run)
    if (nbal[i] != num_bond[i]) {
      align_slots(i);
      nbal[i] = num_bond[i];
    }
    firstentry[i] = n;
    for (int m = 0; m < num_bond[i] && n < nbondlist; m++) {
      if (bond_type[i][m] <= 0) continue;
      if (bondlist[n][0] != i) break;    // no more entries of atom i
      if (tag[bondlist[n][1]] != bond_atom[i][m]) continue;
      if (bondlist[n][2] != bond_type[i][m]) {
        bad = 1;
        break;
      }
      bslot[n] = m;
      bref[n] = hist[i] + m * NREF;
      bswap[n] = (tag[i] > bond_atom[i][m]) ? 1 : 0;
      n++;
    }
    if (bad) break;
  }
  if (bad || n != nbondlist)
    error->one(FLERR,
               "bond_style icedem/beam: bond list of step {} does not match the atoms' bonds "
               "(is another command editing bonds during the run?)",
               update->ntimestep);
}

/* ---------------------------------------------------------------------- */

void FixIcedemBeamHistory::grow_arrays(int nmax)
{
  if (nslot > 0) memory->grow(hist, nmax, row(nslot), "icedem/beam:hist");
  memory->grow(nbal, nmax, "icedem/beam:nbal");
}

void FixIcedemBeamHistory::copy_arrays(int i, int j, int /*delflag*/)
{
  if (nslot > 0) memcpy(hist[j], hist[i], row(nslot) * sizeof(double));
  nbal[j] = nbal[i];
}

void FixIcedemBeamHistory::set_arrays(int i)
{
  if (nslot > 0) memset(hist[i], 0, row(nslot) * sizeof(double));
  nbal[i] = -1;
  if (datarec.empty() || i >= atom->nlocal) return;
  // after read_data (both passes): atom i's bonds are known, so its lines of
  // section IcedemBeams go into the matching slots, and every bond must have
  // one (and every line a bond)
  if (!datarec_sorted) {
    std::stable_sort(datarec.begin(), datarec.end(),
                     [](const DataRecord &p, const DataRecord &q) { return p.self < q.self; });
    datarec_sorted = true;
  }
  const tagint self = atom->tag[i];
  auto first = std::lower_bound(datarec.begin(), datarec.end(), self,
                                [](const DataRecord &p, tagint t) { return p.self < t; });
  auto last = first;
  while (last != datarec.end() && last->self == self) ++last;
  const int nrec = (int) (last - first);
  for (auto it = first; it != last; ++it) {
    bool bonded = false;
    for (int m = 0; m < atom->num_bond[i]; m++)
      if (atom->bond_atom[i][m] == it->partner && atom->bond_type[i][m] != 0) bonded = true;
    if (!bonded)
      error->one(FLERR, "read_data: section {} has a beam between atoms {} and {}, which the "
                 "Bonds section does not have", ICEDEM::BEAM_DATA_SECTION, MIN(self, it->partner),
                 MAX(self, it->partner));
  }
  ensure_slots(atom->num_bond[i]);
  for (int m = 0; m < atom->num_bond[i]; m++) {
    if (atom->bond_type[i][m] == 0) continue;
    const tagint partner = atom->bond_atom[i][m];
    auto it = first;
    while (it != last && it->partner != partner) ++it;
    if (it == last)
      error->one(FLERR, "read_data: the beam between atoms {} and {} has no line in section {}",
                 MIN(self, partner), MAX(self, partner), ICEDEM::BEAM_DATA_SECTION);
    set_slot_tag(i, m, partner);
    memcpy(slot_ref(i, m), it->ref, sizeof(it->ref));
  }
  // all lines placed: later new atoms (another read_data, create_atoms) start empty
  datarec_used += nrec;
  if (datarec_used >= datarec.size()) {
    datarec.clear();
    datarec_used = 0;
  }
}

int FixIcedemBeamHistory::pack_exchange(int i, double *buf)
{
  return pack_row(i, buf);
}

int FixIcedemBeamHistory::unpack_exchange(int nlocal, double *buf)
{
  nbal[nlocal] = -1;
  return unpack_row(nlocal, buf);
}

int FixIcedemBeamHistory::pack_restart(int i, double *buf)
{
  // LAMMPS convention: first value = size including itself, then the row
  const int n = pack_row(i, &buf[1]);
  buf[0] = n + 1;
  return n + 1;
}

void FixIcedemBeamHistory::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  nbal[nlocal] = -1;
  unpack_row(nlocal, &extra[nlocal][m + 1]);
}

int FixIcedemBeamHistory::size_restart(int i)
{
  return 2 + row(atom->num_bond[i]);    // what pack_row writes (rows widened to the bonds)
}

int FixIcedemBeamHistory::maxsize_restart()
{
  return 2 + row(atom->bond_per_atom);
}

double FixIcedemBeamHistory::memory_usage()
{
  return (double) atom->nmax * row(nslot) * sizeof(double) +
      (double) atom->nmax * sizeof(int) +
      (double) maxbondlist * (sizeof(int) + sizeof(double *) + sizeof(char));
}

/* ----------------------------------------------------------------------
   breaking.  The bond list entry and the owned atoms' slots get type 0 at
   once (the force loop skips them); the slots are removed from the atoms'
   arrays in the next pre_exchange, before the bond list is rebuilt, so the
   slot indices of the current bond list stay valid until then.
------------------------------------------------------------------------- */

bool FixIcedemBeamHistory::break_beam(int n, int a, int b, bool in_forces)
{
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  bondlist[n][2] = 0;
  if (update->ntimestep != laststep) {
    laststep = update->ntimestep;
    nbroken_step = 0;
  }
  if (fresh_step != update->ntimestep) {
    fresh_step = update->ntimestep;
    fresh.clear();
  }
  if (in_forces) {
    fresh.push_back(MIN(tag[a], tag[b]));
    fresh.push_back(MAX(tag[a], tag[b]));
  }
  // an end that is a ghost here may be the periodic image of an owned atom
  // (both atoms owned, beam through a periodic boundary): use the owned copy
  int ends[2] = {a, b};
  for (int e = 0; e < 2; e++)
    if (ends[e] >= nlocal) {
      const int i = atom->map(tag[ends[e]]);
      ends[e] = (i >= 0 && i < nlocal) ? i : -1;
    }
  const bool low_owned = ends[0] >= 0;
  if (low_owned) {
    nbroken_total++;    // counted by the rank that owns the lower-ID atom
    nbroken_step++;
  }
  const tagint tags[2] = {tag[a], tag[b]};
  for (int e = 0; e < 2; e++) {
    const int i = ends[e];
    if (i < 0) continue;
    const tagint partner = tags[1 - e];
    for (int m = 0; m < atom->num_bond[i]; m++)
      if (atom->bond_atom[i][m] == partner && atom->bond_type[i][m] > 0) {
        atom->bond_type[i][m] = 0;
        nbroken_pending++;
      }
    // with both atoms owned here, a beam through a periodic boundary has a
    // second bond-list entry (owned by the other atom): turn it off too
    for (int k = firstentry[i]; k < nbondlist && bondlist[k][0] == i; k++)
      if (tag[bondlist[k][1]] == partner) bondlist[k][2] = 0;
    remove_special(i, partner);
    set_special_bits(i, partner, false);
  }
  return low_owned;
}

/* ---------------------------------------------------------------------- */

bool FixIcedemBeamHistory::break_pair(tagint lo, tagint hi)
{
  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  const tagint ids[2] = {lo, hi};
  for (int e = 0; e < 2; e++) {
    const int i = atom->map(ids[e]);
    if (i < 0 || i >= nlocal) continue;
    for (int n = firstentry[i]; n < nbondlist && bondlist[n][0] == i; n++) {
      if (bondlist[n][2] <= 0 || tag[bondlist[n][1]] != ids[1 - e]) continue;
      int a = bondlist[n][0], b = bondlist[n][1];
      if (tag[a] > tag[b]) std::swap(a, b);
      return break_beam(n, a, b, false);
    }
  }
  return false;
}

/* ---------------------------------------------------------------------- */

void FixIcedemBeamHistory::remove_special(int i, tagint partner)
{
  int *ns = atom->nspecial[i];
  tagint *sp = atom->special[i];
  for (int k = 0; k < ns[0]; k++) {
    if (sp[k] != partner) continue;
    for (int q = k; q < ns[2] - 1; q++) sp[q] = sp[q + 1];
    ns[0]--;
    ns[1]--;
    ns[2]--;
    return;
  }
}

/* ----------------------------------------------------------------------
   the pair was stored in the neighbour lists with special bits (weight 0):
   clear them (on = false) so the contact pair style sees it from the next
   step on, or set the 1-2 bit again (on = true).  Only lists that hold every
   owned atom (not skip lists) are edited.
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::set_special_bits(int i, tagint partner, bool on)
{
  const tagint *tag = atom->tag;
  for (int k = 0; k < neighbor->nlist; k++) {
    NeighList *list = neighbor->lists[k];
    if (!list || list->copy || list->inum != atom->nlocal || !list->firstneigh) continue;
    int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj];
      if (tag[j & NEIGHMASK] != partner) continue;
      if (on) jlist[jj] = (j & NEIGHMASK) | (1 << SBBITS);
      else if (j >> SBBITS & 3) jlist[jj] = j & NEIGHMASK;
    }
  }
}

/* ----------------------------------------------------------------------
   fresh breaks: a run starting at the step they happened in skips their
   contacts in that step's forces, as the uninterrupted run did (its pair
   forces came before the bond forces that broke them); from the next step
   on they are contacts
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::setup_post_neighbor()
{
  post_neighbor();
  fresh_marked = false;
  if (fresh_step != update->ntimestep) return;
  const int nlocal = atom->nlocal;
  for (size_t k = 0; k + 1 < fresh.size(); k += 2)
    for (int e = 0; e < 2; e++) {
      const int i = atom->map(fresh[k + e]);
      if (i >= 0 && i < nlocal) set_special_bits(i, fresh[k + 1 - e], true);
    }
  fresh_marked = true;
}

void FixIcedemBeamHistory::pre_force(int /*vflag*/)
{
  if (!fresh_marked) return;
  const int nlocal = atom->nlocal;
  for (size_t k = 0; k + 1 < fresh.size(); k += 2)
    for (int e = 0; e < 2; e++) {
      const int i = atom->map(fresh[k + e]);
      if (i < 0 || i >= nlocal) continue;
      // a pair bonded again since (fix icedem/creep) keeps its special bits
      const tagint partner = fresh[k + 1 - e];
      bool bonded = false;
      for (int q = 0; q < atom->nspecial[i][0]; q++)
        if (atom->special[i][q] == partner) bonded = true;
      if (!bonded) set_special_bits(i, partner, false);
    }
  fresh_marked = false;
}

/* ----------------------------------------------------------------------
   before atoms migrate and the bond list is rebuilt: remove turned-off
   (type 0) beams from the owned atoms, history slots moved alike
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Broken beams stay in the atoms' bond arrays (type 0) until the next
   neighbour build.  A restart file or data file written before that would
   carry them, and read_restart/read_data would put those pairs back into the
   special lists (no contact between them).  So remove them right before a
   restart file is written during a run (end_of_step of that step; the slots
   of the current bond list are re-derived) and at the end of every run.
   The condition depends only on the step, so every rank takes part in the
   collective count of pre_exchange().
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::end_of_step()
{
  if (output->next_restart != update->ntimestep) return;
  pre_exchange();
  // slots may have moved: map the live bond-list entries to them again
  int **bondlist = neighbor->bondlist;
  const tagint *tag = atom->tag;
  for (int n = 0; n < neighbor->nbondlist; n++) {
    if (bondlist[n][2] <= 0) continue;
    const int i = bondlist[n][0];
    const int m = find_slot(i, tag[bondlist[n][1]]);
    if (m >= 0) {
      bslot[n] = m;
      bref[n] = hist[i] + m * NREF;
    }
  }
}

void FixIcedemBeamHistory::post_run()
{
  pre_exchange();
}

void FixIcedemBeamHistory::setup_pre_exchange()
{
  // commands between runs (delete_atoms, delete_bonds, create_bonds) edit the
  // atoms' bonds without this fix: align the slots before atoms migrate or
  // removed beams are compacted (both keep only the first num_bond slots)
  ensure_slots_for_bonds();
  for (int i = 0; i < atom->nlocal; i++) {
    align_slots(i);
    nbal[i] = atom->num_bond[i];
  }
  nbroken_pending = 1;    // a restart file may hold beams broken before it was written
  pre_exchange();
}

void FixIcedemBeamHistory::pre_exchange()
{
  int removed = 0;
  if (nbroken_pending) {
    ensure_slots_for_bonds();    // bonds added since (create_bonds) have rows
    int *num_bond = atom->num_bond;
    int **bond_type = atom->bond_type;
    tagint **bond_atom = atom->bond_atom;
    // stable: the remaining beams keep their order, so the order of an atom's
    // beams (and of the bond list) does not depend on when the removal runs
    // (a run boundary, a restart, a neighbour build) relative to new beams
    for (int i = 0; i < atom->nlocal; i++) {
      const int nb = num_bond[i];
      int w = 0;
      for (int m = 0; m < nb; m++) {
        if (bond_type[i][m] == 0) continue;
        if (w != m) {
          bond_type[i][w] = bond_type[i][m];
          bond_atom[i][w] = bond_atom[i][m];
          move_slot(i, m, w);
        }
        w++;
      }
      for (int m = w; m < nb; m++) clear_slot(i, m);
      removed += nb - w;
      num_bond[i] = w;
    }
    nbroken_pending = 0;
  }
  int all = 0;
  MPI_Allreduce(&removed, &all, 1, MPI_INT, MPI_SUM, world);
  atom->nbonds -= all / 2;    // newton_bond off: both atoms held a copy
}

/* ----------------------------------------------------------------------
   1 = beams broken in total, 2 = broken in the current step, 3 = beams now
------------------------------------------------------------------------- */

double FixIcedemBeamHistory::compute_vector(int k)
{
  bigint local = 0, all = 0;
  if (k == 0) local = nbroken_total;
  else if (k == 1) local = (laststep == update->ntimestep) ? nbroken_step : 0;
  else {
    const tagint *tag = atom->tag;
    for (int i = 0; i < atom->nlocal; i++)
      for (int m = 0; m < atom->num_bond[i]; m++)
        if (atom->bond_type[i][m] > 0 && tag[i] < atom->bond_atom[i][m]) local++;
  }
  MPI_Allreduce(&local, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return (double) all;
}

/* ---------------------------------------------------------------------- */

void FixIcedemBeamHistory::write_restart(FILE *fp)
{
  bigint all = 0;
  MPI_Allreduce(&nbroken_total, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  // the fresh breaks of this step (see setup_post_neighbor), from all ranks
  std::vector<double> mine;
  if (fresh_step == update->ntimestep)
    for (tagint t : fresh) mine.push_back((double) t);
  const int nprocs = comm->nprocs;
  int nmine = (int) mine.size();
  std::vector<int> counts(nprocs), displs(nprocs);
  MPI_Gather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  int total = 0;
  if (comm->me == 0)
    for (int p = 0; p < nprocs; p++) {
      displs[p] = total;
      total += counts[p];
    }
  std::vector<double> pairs(total > 0 ? total : 1);
  MPI_Gatherv(mine.data(), nmine, MPI_DOUBLE, pairs.data(), counts.data(), displs.data(),
              MPI_DOUBLE, 0, world);
  if (comm->me == 0) {
    std::vector<std::pair<double, double>> uniq;
    for (int k = 0; k + 1 < total; k += 2) uniq.emplace_back(pairs[k], pairs[k + 1]);
    std::sort(uniq.begin(), uniq.end());
    uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
    std::vector<double> list = {RESTART_FORMAT, (double) all, (double) uniq.size()};
    for (const auto &p : uniq) {
      list.push_back(p.first);
      list.push_back(p.second);
    }
    int size = (int) (list.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list.data(), sizeof(double), list.size(), fp);
  }
}

void FixIcedemBeamHistory::restart(char *buf)
{
  // the total is kept on rank 0 only, so the global sum stays right
  const double *list = (const double *) buf;
  // (ICEDEM 0.3 wrote no format mark, its total first, and other per-atom rows)
  if (list[0] != RESTART_FORMAT)
    error->all(FLERR, "read_restart: this restart file was written by ICEDEM 0.3 or older, whose "
               "beam history has another layout; continue from a data file instead (write_data "
               "with that version, then read_data ... fix {} NULL {})", id,
               ICEDEM::BEAM_DATA_SECTION);
  nbroken_total = (comm->me == 0) ? (bigint) list[1] : 0;
  const bigint npairs = (bigint) list[2];
  fresh.clear();
  for (bigint k = 0; k < 2 * npairs; k++) fresh.push_back((tagint) list[3 + k]);
  fresh_step = npairs ? update->ntimestep : -1;
}

/* ----------------------------------------------------------------------
   data files.  write_data writes section IcedemBeams (LAMMPS' fix data
   sections); read_data reads it with the keyword
     read_data FILE fix ICEDEM_BEAM_HISTORY NULL IcedemBeams
   after bond_style icedem/beam (given before read_data).  One line for
   each bond of the Bonds section (the same selection as write_data's: type
   not 0, written by the lower ID): lower ID, higher ID, l0 and the beam's
   rest direction at each end in the lab frame, z_k u_k.  l0 = 0 marks a
   beam not evaluated yet.  Data files of atom_style bpm/sphere do not hold
   the discs' orientations and read_data sets them to the identity, so the
   lab frame is the body frame after reading.
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::write_data_section_size(int /*mth*/, int &nx, int &ny)
{
  const tagint *tag = atom->tag;
  nx = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++)
      if (atom->bond_type[i][m] != 0 && atom->bond_atom[i][m] > tag[i]) nx++;
  ny = 2 + ICEDEM::REF_SIZE;
}

void FixIcedemBeamHistory::write_data_section_pack(int /*mth*/, double **buf)
{
  const tagint *tag = atom->tag;
  ensure_slots_for_bonds();
  for (int i = 0; i < atom->nlocal; i++) align_slots(i);    // (see pack_row)
  double **quat = atom->quat;
  int n = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      const tagint partner = atom->bond_atom[i][m];
      if (atom->bond_type[i][m] == 0 || partner <= tag[i]) continue;
      buf[n][0] = ubuf(tag[i]).d;
      buf[n][1] = ubuf(partner).d;
      for (int q = 0; q < ICEDEM::REF_SIZE; q++) buf[n][2 + q] = 0.0;
      const int j = atom->map(partner);    // any image: only its orientation is used
      const double *r = (m < nslot && slot_tag(i, m) == partner) ? ref(i, m) : nullptr;
      if (r && r[ICEDEM::REF_L0] > 0.0 && j >= 0) {
        // atom i has the lower ID (disc a)
        const ICEDEM::Vec2 za = ICEDEM::rot_from_quat(quat[i][0], quat[i][3]);
        const ICEDEM::Vec2 zb = ICEDEM::rot_from_quat(quat[j][0], quat[j][3]);
        const ICEDEM::Vec2 ua =
            ICEDEM::cmul(za, ICEDEM::Vec2(r[ICEDEM::REF_UA_C], r[ICEDEM::REF_UA_S]));
        const ICEDEM::Vec2 ub =
            ICEDEM::cmul(zb, ICEDEM::Vec2(r[ICEDEM::REF_UB_C], r[ICEDEM::REF_UB_S]));
        buf[n][2 + ICEDEM::REF_L0] = r[ICEDEM::REF_L0];
        buf[n][2 + ICEDEM::REF_UA_C] = ua.x();
        buf[n][2 + ICEDEM::REF_UA_S] = ua.y();
        buf[n][2 + ICEDEM::REF_UB_C] = ub.x();
        buf[n][2 + ICEDEM::REF_UB_S] = ub.y();
      }
      n++;
    }
}

void FixIcedemBeamHistory::write_data_section_keyword(int /*mth*/, FILE *fp)
{
  utils::print(fp, "\n{} # id1 id2 l0 u1_c u1_s u2_c u2_s: beam rest state, lab frame "
               "(read_data FILE fix {} NULL {})\n\n", ICEDEM::BEAM_DATA_SECTION, id, ICEDEM::BEAM_DATA_SECTION);
}

void FixIcedemBeamHistory::write_data_section(int /*mth*/, FILE *fp, int n, double **buf,
                                              int /*index*/)
{
  for (int k = 0; k < n; k++)
    utils::print(fp, "{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n",
                 (tagint) ubuf(buf[k][0]).i, (tagint) ubuf(buf[k][1]).i, buf[k][2], buf[k][3],
                 buf[k][4], buf[k][5], buf[k][6]);
}

bigint FixIcedemBeamHistory::read_data_skip_lines(char * /*keyword*/)
{
  // one line per bond of the file (read_data of a single file: its header's count)
  return atom->nbonds;
}

void FixIcedemBeamHistory::read_data_section(char *keyword, int n, char *buf, tagint id_offset)
{
  const int nlocal = atom->nlocal;
  for (int k = 0; k < n; k++) {
    char *next = strchr(buf, '\n');
    if (next) *next = '\0';
    const auto words = utils::split_words(utils::trim_comment(buf));
    if ((int) words.size() != 2 + ICEDEM::REF_SIZE)
      error->one(FLERR, "read_data: section {} needs {} values per line (id1 id2 l0 u1_c u1_s "
                 "u2_c u2_s), got {}: '{}'", keyword, 2 + ICEDEM::REF_SIZE, words.size(), buf);
    const tagint id1 = utils::tnumeric(FLERR, words[0], false, lmp) + id_offset;
    const tagint id2 = utils::tnumeric(FLERR, words[1], false, lmp) + id_offset;
    double v[ICEDEM::REF_SIZE];
    for (int q = 0; q < ICEDEM::REF_SIZE; q++) v[q] = utils::numeric(FLERR, words[2 + q], false, lmp);
    const tagint ids[2] = {MIN(id1, id2), MAX(id1, id2)};
    if (id1 > id2) {    // the ends' roles follow the IDs
      std::swap(v[ICEDEM::REF_UA_C], v[ICEDEM::REF_UB_C]);
      std::swap(v[ICEDEM::REF_UA_S], v[ICEDEM::REF_UB_S]);
    }
    for (int e = 0; e < 2; e++) {
      const int i = atom->map(ids[e]);
      if (i < 0 || i >= nlocal) continue;
      const tagint partner = ids[1 - e];
      // read_data reads fix sections in its first pass, before it stores the
      // bonds, and resets the new atoms' per-atom data after its sections:
      // keep the line, set_arrays() puts it into the atom's slot
      DataRecord rec;
      rec.self = ids[e];
      rec.partner = partner;
      memcpy(rec.ref, v, sizeof(v));
      datarec.push_back(rec);
      datarec_sorted = false;
    }
    buf = next + 1;
  }
}

/* ----------------------------------------------------------------------
   the history fix of this instance; made by the bond_style command, also
   before the box exists (icedem_internal_fix.h)
------------------------------------------------------------------------- */

FixIcedemBeamHistory *FixIcedemBeamHistory::get(LAMMPS *lmp, bool create)
{
  auto fix = dynamic_cast<FixIcedemBeamHistory *>(lmp->modify->get_fix_by_id(ICEDEM::BEAM_HISTORY_ID));
  if (fix || !create) return fix;
  return dynamic_cast<FixIcedemBeamHistory *>(ICEDEM::add_internal_fix(
      lmp, fmt::format("{} all {}", ICEDEM::BEAM_HISTORY_ID, ICEDEM::BEAM_HISTORY_ID)));
}

void FixIcedemBeamHistory::want_events(bool on)
{
  want_ev = on;
  if (!on) events.clear();
}

/* ---------------------------------------------------------------------- */

bool FixIcedemBeamHistory::has_beam(int i, tagint partner) const
{
  const int nb = atom->num_bond[i];
  for (int m = 0; m < nb; m++)
    if (atom->bond_atom[i][m] == partner && atom->bond_type[i][m] > 0) return true;
  return false;
}

FixIcedemBeamHistory::AddResult FixIcedemBeamHistory::add_beam(int i, tagint partner, int btype,
                                                               const double *r)
{
  if (has_beam(i, partner)) return ADD_EXISTS;
  const int m = atom->num_bond[i];
  if (m >= atom->bond_per_atom) return ADD_NO_BOND_SLOT;

  // 1-2 special list: insert after the existing 1-2 entries, shift 1-3/1-4
  int *ns = atom->nspecial[i];
  tagint *sp = atom->special[i];
  bool special_present = false;
  for (int k = 0; k < ns[0]; k++)
    if (sp[k] == partner) special_present = true;
  if (!special_present) {
    if (ns[2] >= atom->maxspecial) return ADD_NO_SPECIAL_SLOT;
    for (int q = ns[2]; q > ns[0]; q--) sp[q] = sp[q - 1];
    sp[ns[0]] = partner;
    ns[0]++;
    ns[1]++;
    ns[2]++;
  }

  ensure_slots(m + 1);
  atom->bond_type[i][m] = btype;
  atom->bond_atom[i][m] = partner;
  atom->num_bond[i] = m + 1;

  // the slot: partner tag and reference (or "not yet seen", l0 = 0); also
  // forget any stale copy of an earlier beam to the same partner further
  // down the slots, so align_slots() cannot pick it up
  for (int k = m + 1; k < nslot; k++)
    if (slot_tag(i, k) == partner) set_slot_tag(i, k, 0);
  clear_slot(i, m);
  set_slot_tag(i, m, partner);
  if (r) memcpy(slot_ref(i, m), r, ICEDEM::REF_SIZE * sizeof(double));
  return ADD_OK;
}

/* ----------------------------------------------------------------------
   icedem/create_beams: a beam decided by the owner of its lower-ID atom
   whose partner is a ghost there must reach the partner's owner.  The
   requests sit on the ghost copies and go back along LAMMPS' reverse
   communication (variable size): a copy relayed through another rank (a
   ghost cutoff longer than a subdomain) arrives there on a ghost and moves
   on in a later swap.  Cost: the ghosts' requests only, no all-to-all.
------------------------------------------------------------------------- */

void FixIcedemBeamHistory::send_to_owners(const std::vector<std::pair<int, tagint>> &requests,
                                          std::vector<std::pair<int, tagint>> &received)
{
  relay.clear();
  for (const auto &r : requests) relay[r.first].push_back(r.second);
  comm->reverse_comm_variable(this);
  received.clear();
  for (const auto &kv : relay)
    if (kv.first < atom->nlocal)
      for (tagint t : kv.second) received.emplace_back(kv.first, t);
  relay.clear();
  // the same order on any run (unordered_map's order is not)
  std::sort(received.begin(), received.end());
  received.erase(std::unique(received.begin(), received.end()), received.end());
}

int FixIcedemBeamHistory::pack_reverse_comm_size(int n, int first)
{
  int size = 0;
  for (int i = first; i < first + n; i++) {
    auto it = relay.find(i);
    size += 1 + (it == relay.end() ? 0 : (int) it->second.size());
  }
  return size;
}

int FixIcedemBeamHistory::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    auto it = relay.find(i);
    if (it == relay.end()) {
      buf[m++] = 0.0;
      continue;
    }
    buf[m++] = (double) it->second.size();
    for (tagint t : it->second) buf[m++] = ubuf(t).d;
    relay.erase(it);    // handed on: the ghost keeps no copy
  }
  return m;
}

void FixIcedemBeamHistory::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int cnt = (int) buf[m++];
    if (!cnt) continue;
    auto &v = relay[list[k]];
    for (int c = 0; c < cnt; c++) v.push_back((tagint) ubuf(buf[m++]).i);
  }
}
