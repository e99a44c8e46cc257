/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   icedem/write_beams and icedem/read_beams: the beam reference state in a
   text file next to a data file.  write_data stores the bonds but not the
   beams' reference (l0, e^{-i beta_a}, e^{-i beta_b}, kept by the internal
   fix ICEDEM_BEAM_HISTORY) and, for atom_style bpm/sphere, not the discs'
   orientation either, so a re-read lattice would be stress-free in its
   deformed state.  The file holds both, in full precision (%.17g), so
   read_data + icedem/read_beams gives the same forces as before.
------------------------------------------------------------------------- */

#include "icedem_beam_state.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_icedem_beam_history.h"
#include "modify.h"
#include "update.h"

#include "icedem_kernel.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

using namespace LAMMPS_NS;

static const char HISTORY_ID[] = "ICEDEM_BEAM_HISTORY";
static constexpr int BCOLS = 3 + ICEDEM::REF_SIZE;    // id_low id_high type + reference
static constexpr int OCOLS = 5;                       // id qw qx qy qz

namespace {
struct PairHash {
  size_t operator()(const std::pair<tagint, tagint> &p) const
  {
    return std::hash<long long>()(((long long) p.first << 32) ^ (long long) p.second);
  }
};

// gather variable-length double arrays on rank 0
std::vector<double> gather0(MPI_Comm world, int me, int nprocs, const std::vector<double> &mine)
{
  int n = (int) mine.size();
  std::vector<int> counts(nprocs), displs(nprocs);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  int tot = 0;
  if (me == 0)
    for (int p = 0; p < nprocs; p++) {
      displs[p] = tot;
      tot += counts[p];
    }
  std::vector<double> all(me == 0 ? std::max(tot, 1) : 1);
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
              0, world);
  all.resize(me == 0 ? tot : 0);
  return all;
}
}    // namespace

/* ---------------------------------------------------------------------- */

IcedemWriteBeams::IcedemWriteBeams(LAMMPS *lmp) : Command(lmp) {}

void IcedemWriteBeams::command(int narg, char **arg)
{
  if (narg != 1) error->all(FLERR, "icedem/write_beams needs exactly one argument: file name");
  if (atom->molecular != Atom::MOLECULAR)
    error->all(FLERR, "icedem/write_beams needs a system with bonds (atom_style bpm/sphere)");
  auto *hist = dynamic_cast<FixIcedemBeamHistory *>(modify->get_fix_by_id(HISTORY_ID));

  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  std::vector<double> beams, orient;
  for (int i = 0; i < nlocal; i++) {
    for (int m = 0; m < atom->num_bond[i]; m++) {
      const tagint p = atom->bond_atom[i][m];
      if (atom->bond_type[i][m] <= 0 || tag[i] > p) continue;
      beams.push_back((double) tag[i]);
      beams.push_back((double) p);
      beams.push_back((double) atom->bond_type[i][m]);
      // a slot whose partner tag does not match is not aligned yet: not seen
      const bool ok = hist && hist->hist[i][m * FixIcedemBeamHistory::NHIST +
                                            FixIcedemBeamHistory::HTAG] == (double) p;
      for (int q = 0; q < ICEDEM::REF_SIZE; q++) beams.push_back(ok ? hist->ref(i, m)[q] : 0.0);
    }
    if (atom->quat_flag) {
      orient.push_back((double) tag[i]);
      for (int q = 0; q < 4; q++) orient.push_back(atom->quat[i][q]);
    }
  }
  const int me = comm->me, nprocs = comm->nprocs;
  std::vector<double> ball = gather0(world, me, nprocs, beams);
  std::vector<double> oall = gather0(world, me, nprocs, orient);

  if (me == 0) {
    const size_t nb = ball.size() / BCOLS, no = oall.size() / OCOLS;
    std::vector<size_t> bo(nb), oo(no);
    for (size_t k = 0; k < nb; k++) bo[k] = k;
    for (size_t k = 0; k < no; k++) oo[k] = k;
    std::sort(bo.begin(), bo.end(), [&](size_t a, size_t b) {
      const double *x = &ball[a * BCOLS], *y = &ball[b * BCOLS];
      return x[0] < y[0] || (x[0] == y[0] && x[1] < y[1]);
    });
    std::sort(oo.begin(), oo.end(),
              [&](size_t a, size_t b) { return oall[a * OCOLS] < oall[b * OCOLS]; });
    FILE *fp = fopen(arg[0], "w");
    if (!fp) error->one(FLERR, "icedem/write_beams: cannot open file {}: {}", arg[0],
                        utils::getsyserror());
    utils::print(fp,
                 "# ICEDEM beam state (icedem/write_beams), timestep {}; read with "
                 "icedem/read_beams after read_data\n\n{} beams\n{} discs\n\n"
                 "Beams # id_low id_high type l0 ua_c ua_s ub_c ub_s\n\n",
                 update->ntimestep, nb, no);
    for (size_t k : bo) {
      const double *b = &ball[k * BCOLS];
      utils::print(fp, "{} {} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", (bigint) b[0],
                   (bigint) b[1], (int) b[2], b[3], b[4], b[5], b[6], b[7]);
    }
    utils::print(fp, "\nOrientations # id qw qx qy qz\n\n");
    for (size_t k : oo) {
      const double *o = &oall[k * OCOLS];
      utils::print(fp, "{} {:.17g} {:.17g} {:.17g} {:.17g}\n", (bigint) o[0], o[1], o[2], o[3],
                   o[4]);
    }
    fclose(fp);
    utils::logmesg(lmp, "icedem/write_beams: {} beams, {} disc orientations to {}\n", nb, no,
                   arg[0]);
  }
}

/* ---------------------------------------------------------------------- */

IcedemReadBeams::IcedemReadBeams(LAMMPS *lmp) : Command(lmp) {}

void IcedemReadBeams::command(int narg, char **arg)
{
  if (narg != 1) error->all(FLERR, "icedem/read_beams needs exactly one argument: file name");
  if (atom->molecular != Atom::MOLECULAR || atom->bond_per_atom <= 0)
    error->all(FLERR, "icedem/read_beams needs a system with bonds (read_data first)");
  if (atom->map_style == Atom::MAP_NONE) error->all(FLERR, "icedem/read_beams needs an atom map");

  const int me = comm->me;
  std::vector<double> bvals, ovals;
  bigint counts[2] = {-1, -1};
  if (me == 0) {
    FILE *fp = fopen(arg[0], "r");
    if (!fp) error->one(FLERR, "icedem/read_beams: cannot open file {}: {}", arg[0],
                        utils::getsyserror());
    char line[1024];
    int section = 0;    // 0 header, 1 beams, 2 orientations
    long lineno = 0;
    while (fgets(line, sizeof(line), fp)) {
      lineno++;
      std::string s = utils::trim(utils::trim_comment(line));
      if (s.empty()) continue;
      const std::vector<std::string> w = utils::split_words(s);
      if (w[0] == "Beams") { section = 1; continue; }
      if (w[0] == "Orientations") { section = 2; continue; }
      if (section == 0) {
        if (w.size() == 2 && w[1] == "beams") counts[0] = utils::bnumeric(FLERR, w[0], false, lmp);
        else if (w.size() == 2 && w[1] == "discs")
          counts[1] = utils::bnumeric(FLERR, w[0], false, lmp);
        else
          error->one(FLERR, "icedem/read_beams: {} line {}: unknown header line '{}'", arg[0],
                     lineno, s);
        continue;
      }
      const int ncol = (section == 1) ? BCOLS : OCOLS;
      if ((int) w.size() != ncol)
        error->one(FLERR, "icedem/read_beams: {} line {}: expected {} values, found {}", arg[0],
                   lineno, ncol, w.size());
      std::vector<double> &dst = (section == 1) ? bvals : ovals;
      for (const auto &t : w) dst.push_back(utils::numeric(FLERR, t, false, lmp));
    }
    fclose(fp);
    if (counts[0] < 0 || counts[1] < 0)
      error->one(FLERR, "icedem/read_beams: {} lacks the 'N beams' / 'N discs' header lines",
                 arg[0]);
    if ((bigint) (bvals.size() / BCOLS) != counts[0] || (bigint) (ovals.size() / OCOLS) != counts[1])
      error->one(FLERR, "icedem/read_beams: {} announces {} beams and {} discs but holds {} and {}",
                 arg[0], counts[0], counts[1], bvals.size() / BCOLS, ovals.size() / OCOLS);
  }
  MPI_Bcast(counts, 2, MPI_LMP_BIGINT, 0, world);
  bvals.resize(counts[0] * BCOLS);
  ovals.resize(counts[1] * OCOLS);
  if (counts[0]) MPI_Bcast(bvals.data(), (int) bvals.size(), MPI_DOUBLE, 0, world);
  if (counts[1]) MPI_Bcast(ovals.data(), (int) ovals.size(), MPI_DOUBLE, 0, world);

  // the history fix is normally created by bond_style icedem/beam at its first init
  auto *hist = dynamic_cast<FixIcedemBeamHistory *>(modify->get_fix_by_id(HISTORY_ID));
  if (!hist)
    hist = dynamic_cast<FixIcedemBeamHistory *>(
        modify->add_fix(fmt::format("{} all {}", HISTORY_ID, HISTORY_ID)));
  if (!hist) error->all(FLERR, "icedem/read_beams could not create the beam history fix");

  const int nb = (int) counts[0];
  std::unordered_map<std::pair<tagint, tagint>, int, PairHash> index;
  index.reserve(2 * nb + 1);
  for (int k = 0; k < nb; k++) {
    const tagint a = (tagint) bvals[k * BCOLS], b = (tagint) bvals[k * BCOLS + 1];
    if (!index.emplace(std::make_pair(std::min(a, b), std::max(a, b)), k).second)
      error->all(FLERR, "icedem/read_beams: beam {}-{} appears twice in {}", a, b, arg[0]);
  }

  const int nlocal = atom->nlocal;
  const tagint *tag = atom->tag;
  const int NH = FixIcedemBeamHistory::NHIST;
  std::vector<char> matched(std::max(nb, 1), 0);
  bigint missing = 0, badtype = 0;
  tagint ex[4] = {0, 0, 0, 0};    // examples: missing pair, wrong-type pair
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      if (atom->bond_type[i][m] <= 0) continue;
      const tagint p = atom->bond_atom[i][m];
      auto it = index.find(std::make_pair(std::min(tag[i], p), std::max(tag[i], p)));
      if (it == index.end()) {
        if (tag[i] < p) {
          missing++;
          ex[0] = tag[i];
          ex[1] = p;
        }
        continue;
      }
      const double *b = &bvals[it->second * BCOLS];
      if ((int) b[2] != atom->bond_type[i][m]) {
        badtype++;
        ex[2] = tag[i];
        ex[3] = p;
        continue;
      }
      if (tag[i] < p) matched[it->second] = 1;
      double *h = &hist->hist[i][m * NH];
      h[FixIcedemBeamHistory::HTAG] = (double) p;
      for (int q = 0; q < ICEDEM::REF_SIZE; q++) h[FixIcedemBeamHistory::HREF + q] = b[3 + q];
    }
  bigint lsum[2] = {missing, badtype}, gsum[2];
  MPI_Allreduce(lsum, gsum, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  tagint gex[4];
  MPI_Allreduce(ex, gex, 4, MPI_LMP_TAGINT, MPI_MAX, world);
  if (gsum[0])
    error->all(FLERR, "icedem/read_beams: {} beams of the system are not in {} (e.g. {}-{})",
               gsum[0], arg[0], gex[0], gex[1]);
  if (gsum[1])
    error->all(FLERR, "icedem/read_beams: {} beams have another bond type in {} (e.g. {}-{})",
               gsum[1], arg[0], gex[2], gex[3]);
  std::vector<char> matched_all(matched.size(), 0);
  MPI_Allreduce(matched.data(), matched_all.data(), (int) matched.size(), MPI_CHAR, MPI_MAX, world);
  bigint nmatched = 0;
  int first = -1;
  for (int k = 0; k < nb; k++) {
    if (matched_all[k]) nmatched++;
    else if (first < 0) first = k;
  }
  if (nmatched != nb)
    error->all(FLERR, "icedem/read_beams: {} beams of {} are not in the system (e.g. {}-{})",
               nb - nmatched, arg[0], (bigint) bvals[first * BCOLS],
               (bigint) bvals[first * BCOLS + 1]);

  // orientations: every disc of the file must exist, every disc with beams must be listed
  bigint nfound = 0, nodir = 0;
  if (counts[1] > 0 && !atom->quat_flag)
    error->all(FLERR, "icedem/read_beams: {} has disc orientations but the atom style has no "
                      "quat (use atom_style bpm/sphere)", arg[0]);
  std::vector<char> listed(nlocal, 0);
  for (bigint k = 0; k < counts[1]; k++) {
    const double *o = &ovals[k * OCOLS];
    const int i = atom->map((tagint) o[0]);
    if (i < 0 || i >= nlocal) continue;
    for (int q = 0; q < 4; q++) atom->quat[i][q] = o[1 + q];
    listed[i] = 1;
    nfound++;
  }
  for (int i = 0; i < nlocal; i++)
    if (!listed[i] && atom->num_bond[i] > 0) nodir++;
  bigint osum[2] = {nfound, nodir}, ogsum[2];
  MPI_Allreduce(osum, ogsum, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  if (ogsum[0] != counts[1])
    error->all(FLERR, "icedem/read_beams: {} discs of {} are not in the system",
               counts[1] - ogsum[0], arg[0]);
  if (ogsum[1])
    error->all(FLERR, "icedem/read_beams: {} discs with beams have no orientation in {}",
               ogsum[1], arg[0]);

  if (me == 0)
    utils::logmesg(lmp, "icedem/read_beams: reference state of {} beams, {} disc orientations "
                        "from {}\n", nb, counts[1], arg[0]);
}
