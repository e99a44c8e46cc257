/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.

   icedem/create_beams: Delaunay beams with the C rule (doc/model.md section 6).

   Why not compute voronoi/atom (VORONOI package, voro++)?  It works in 2d,
   but it clips every cell at the box faces of non-periodic dimensions.  Two
   discs near a free surface or a wall whose shared Voronoi edge lies beyond
   the box face then lose their Delaunay edge (measured: 21 of 881 Delaunay
   edges of a 300-disc packing missing with a 5 m margin, 44 with a tight
   box).  This command therefore builds each cell itself, without any box.

   Phases (one function each): parse the command; ghosts and the ghost
   cutoff R (candidates: the group discs within R, from bins); the
   Voronoi/Delaunay test and the C rule, decided by the owner of the
   lower-ID disc; the decisions whose partner is a ghost go to the partner's
   owner by LAMMPS' reverse communication (no all-to-all); a capacity check
   before anything changes; the edits; the report.

   Each owned disc i of the group gets its Voronoi cell, cut out of a square
   of half-size 2R (R = ghost cutoff) by the bisectors of all other group
   discs (owned or ghost) within distance R, nearest first (ties by atom ID),
   so the cell and the decision are the same on any number of ranks.  An
   edge of the cell shared with disc j is a Delaunay edge.  Points beyond R
   can only shorten a cell, never add an edge; an edge with a point at
   distance rho <= R/2 from disc i is certain to survive them.  Edges that
   are not certain (possible only at free surfaces with very flat hull
   triangles) are counted and reported with the cutoff that would make them
   certain.  Degenerate (cocircular) configurations give cell edges of
   (nearly) zero length: edges shorter than tol * d are dropped.
------------------------------------------------------------------------- */

#include "icedem_create_beams.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_icedem_beam_history.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"


#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <vector>

using namespace LAMMPS_NS;

namespace {

struct P2 {
  double x, y;
};

struct Cand {
  double d2;
  tagint tag;
  int idx;    // local index (owned or ghost)
  double x, y;    // relative to the cell's disc
};

struct Edge {
  double len;     // edge length
  double rho;     // distance of its closest point from the cell's disc
};

// Voronoi cell of a point at the origin, cut by the bisectors of the
// candidates (sorted by distance).  Returns per candidate label the longest
// edge it owns (len < 0: none).
void voronoi_cell(const std::vector<Cand> &cand, double B, std::vector<Edge> &edges)
{
  std::vector<P2> v = {{-B, -B}, {B, -B}, {B, B}, {-B, B}}, nv;
  std::vector<int> lab = {-1, -1, -1, -1}, nlab;
  v.reserve(32);
  nv.reserve(32);
  double vmax2 = 2.0 * B * B;    // largest squared vertex distance
  const int nc = (int) cand.size();
  for (int k = 0; k < nc; k++) {
    const Cand &c = cand[k];
    // a bisector at distance |p|/2 cannot cut a cell within radius |p|/2
    if (0.25 * c.d2 >= vmax2) break;
    const double h = 0.5 * c.d2;
    const int n = (int) v.size();
    bool cut = false;
    for (int q = 0; q < n; q++)
      if (v[q].x * c.x + v[q].y * c.y - h > 0.0) {
        cut = true;
        break;
      }
    if (!cut) continue;
    nv.clear();
    nlab.clear();
    for (int q = 0; q < n; q++) {
      const P2 &a = v[q], &b = v[(q + 1) % n];
      const double sa = a.x * c.x + a.y * c.y - h;
      const double sb = b.x * c.x + b.y * c.y - h;
      if (sa <= 0.0) {
        nv.push_back(a);
        nlab.push_back(lab[q]);
        if (sb > 0.0) {
          const double t = sa / (sa - sb);
          nv.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
          nlab.push_back(k);
        }
      } else if (sb <= 0.0) {
        const double t = sa / (sa - sb);
        nv.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        nlab.push_back(lab[q]);
      }
    }
    v.swap(nv);
    lab.swap(nlab);
    vmax2 = 0.0;
    for (const P2 &p : v) vmax2 = std::max(vmax2, p.x * p.x + p.y * p.y);
  }
  edges.assign(nc, Edge{-1.0, 0.0});
  const int n = (int) v.size();
  for (int q = 0; q < n; q++) {
    const int k = lab[q];
    if (k < 0) continue;
    const P2 &a = v[q], &b = v[(q + 1) % n];
    const double ex = b.x - a.x, ey = b.y - a.y;
    const double len = sqrt(ex * ex + ey * ey);
    // closest point of the segment to the origin
    double t = (len > 0.0) ? -(a.x * ex + a.y * ey) / (len * len) : 0.0;
    t = std::min(1.0, std::max(0.0, t));
    const double px = a.x + t * ex, py = a.y + t * ey;
    if (len > edges[k].len) edges[k] = {len, sqrt(px * px + py * py)};
  }
}

}    // namespace

/* ---------------------------------------------------------------------- */

IcedemCreateBeams::IcedemCreateBeams(LAMMPS *lmp) : Command(lmp), hist(nullptr) {}

/* ---------------------------------------------------------------------- */

void IcedemCreateBeams::command(int narg, char **arg)
{
  Settings s = parse(narg, arg);
  candidates(s);
  Report rep;
  const std::vector<Pair> mine = delaunay(s, rep);
  const std::vector<Edit> edits = exchange(mine);
  check_capacity(s, edits);
  apply(s, edits, rep);
}

/* ----------------------------------------------------------------------
   phase 1: the command line and the system's requirements
------------------------------------------------------------------------- */

IcedemCreateBeams::Settings IcedemCreateBeams::parse(int narg, char **arg)
{
  if (!domain->box_exist)
    error->all(FLERR, "icedem/create_beams command before simulation box is defined");
  if (narg < 3)
    error->all(FLERR, "icedem/create_beams needs: group-ID C btype [maxbeams N] [tol T]");

  Settings s;
  s.group = arg[0];
  const int igroup = group->find(arg[0]);
  if (igroup < 0) error->all(FLERR, "icedem/create_beams: group {} does not exist", arg[0]);
  s.igroup = igroup;
  s.groupbit = group->bitmask[igroup];
  s.C = utils::numeric(FLERR, arg[1], false, lmp);
  s.btype = utils::inumeric(FLERR, arg[2], false, lmp);

  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "maxbeams") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "icedem/create_beams: maxbeams needs a value");
      s.maxbeams = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (s.maxbeams < 0) error->all(FLERR, "icedem/create_beams: maxbeams must be >= 0");
      iarg += 2;
    } else if (strcmp(arg[iarg], "tol") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "icedem/create_beams: tol needs a value");
      s.tol = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(s.tol >= 0.0 && s.tol < 0.1))
        error->all(FLERR, "icedem/create_beams: tol must be in [0, 0.1) (got {})", s.tol);
      iarg += 2;
    } else {
      error->all(FLERR, "icedem/create_beams: unknown keyword {}", arg[iarg]);
    }
  }

  if (!(s.C >= 1.0))
    error->all(FLERR,
               "icedem/create_beams: C = {} < 1 would leave touching discs unjoined "
               "(Eq. 7 needs C >= 1)",
               s.C);
  if (s.C > 2.0 && comm->me == 0)
    error->warning(FLERR,
                   "icedem/create_beams: C = {} > 2 may join discs across a disc between them "
                   "(doc/model.md section 6)",
                   s.C);
  if (domain->dimension != 2)
    error->all(FLERR, "icedem/create_beams requires a 2d simulation (dimension 2)");
  if (domain->triclinic) error->all(FLERR, "icedem/create_beams requires an orthogonal box");
  if (atom->molecular != Atom::MOLECULAR || atom->bond_per_atom <= 0)
    error->all(FLERR,
               "icedem/create_beams needs bonds per atom > 0 (atom_style bpm/sphere and "
               "extra/bond/per/atom of create_box, or extra bond per atom of read_data)");
  if (!atom->radius_flag) error->all(FLERR, "icedem/create_beams needs atom attribute radius");
  if (s.btype < 1 || s.btype > atom->nbondtypes)
    error->all(FLERR, "icedem/create_beams: bond type {} out of range 1..{}", s.btype,
               atom->nbondtypes);
  if (force->newton_bond)
    error->all(FLERR, "icedem/create_beams requires newton_bond off (use: newton on off)");

  s.ngroup = group->count(igroup);
  if (s.ngroup == 0) error->all(FLERR, "icedem/create_beams: group {} has no discs", arg[0]);
  return s;
}

/* ----------------------------------------------------------------------
   phase 2: current ghosts (as create_bonds does it) and the ghost cutoff R.
   The candidates of each disc are the group discs within R, found through
   bins of size R/2 (phase 3).  An occasional full neighbour list of LAMMPS
   with cutoff R gives the same candidates but stores them: measured at 1e6
   discs (bench/create_beams_bench.py) it took 190 MB more and 40 % more
   time than the bins, so the bins stay.
------------------------------------------------------------------------- */

void IcedemCreateBeams::candidates(Settings &s)
{
  lmp->init();
  domain->pbc();
  domain->reset_box();
  comm->setup();
  s.R = std::min(comm->cutghost[0], comm->cutghost[1]);

  // the beams' history (made here if no bond_style icedem/beam has made it yet):
  // new beams get a slot marked "not yet seen", stress-free at their first evaluation
  hist = FixIcedemBeamHistory::get(lmp, true);
  if (!hist) error->all(FLERR, "icedem/create_beams could not create the beam history fix");

  double rmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & s.groupbit) rmax = std::max(rmax, atom->radius[i]);
  MPI_Allreduce(&rmax, &s.rmax, 1, MPI_DOUBLE, MPI_MAX, world);
  // R is the ghost cutoff itself (max of comm_modify cutoff and pair cutoff + skin), so
  // the advice is 2 C r_max, no skin; rounded up so that the printed value passes.
  if (!(s.R >= 2.0 * s.C * s.rmax))
    error->all(FLERR,
               "icedem/create_beams: ghost cutoff {:.6g} shorter than the longest possible beam "
               "{:.6g} = 2 C r_max; use comm_modify cutoff {:.6g} or more",
               s.R, 2.0 * s.C * s.rmax, 2.0 * s.C * s.rmax * (1.0 + 1e-5));

  // ghosts of the current positions (as create_bonds does it)
  if (neighbor->style) neighbor->setup_bins();
  comm->exchange();
  comm->borders();

}

/* ----------------------------------------------------------------------
   phase 3: cells of owned discs; a pair is decided by its lower-ID disc's
   owner (Delaunay edge, C rule)
------------------------------------------------------------------------- */

std::vector<IcedemCreateBeams::Pair> IcedemCreateBeams::delaunay(const Settings &s, Report &rep)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const double R = s.R;

  // bins of all group discs, owned and ghost
  std::vector<int> gidx;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int i = 0; i < nall; i++)
    if (mask[i] & s.groupbit) {
      gidx.push_back(i);
      for (int d = 0; d < 2; d++) {
        lo[d] = std::min(lo[d], x[i][d]);
        hi[d] = std::max(hi[d], x[i][d]);
      }
    }
  double hbin = 0.5 * R;
  int nbx = 1, nby = 1;
  if (!gidx.empty()) {
    for (;;) {
      nbx = (int) ((hi[0] - lo[0]) / hbin) + 1;
      nby = (int) ((hi[1] - lo[1]) / hbin) + 1;
      if ((double) nbx * nby <= 4.0 * gidx.size() + 1024.0) break;
      hbin *= 2.0;
    }
  }
  std::vector<int> binhead(nbx * nby, -1), next(gidx.size(), -1);
  auto binof = [&](int i, int &bx, int &by) {
    bx = std::min(nbx - 1, (int) ((x[i][0] - lo[0]) / hbin));
    by = std::min(nby - 1, (int) ((x[i][1] - lo[1]) / hbin));
  };
  for (int g = 0; g < (int) gidx.size(); g++) {
    int bx, by;
    binof(gidx[g], bx, by);
    next[g] = binhead[by * nbx + bx];
    binhead[by * nbx + bx] = g;
  }
  const int reach = (int) ceil(R / hbin);

  std::vector<Pair> mine;
  std::vector<Cand> cand;
  std::vector<Edge> edges;
  int coincident = 0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & s.groupbit)) continue;
    int bx, by;
    binof(i, bx, by);
    cand.clear();
    for (int yb = std::max(0, by - reach); yb <= std::min(nby - 1, by + reach); yb++)
      for (int xb = std::max(0, bx - reach); xb <= std::min(nbx - 1, bx + reach); xb++)
        for (int g = binhead[yb * nbx + xb]; g >= 0; g = next[g]) {
          const int k = gidx[g];
          if (tag[k] == tag[i]) continue;    // itself or a periodic image of itself
          const double dx = x[k][0] - x[i][0], dy = x[k][1] - x[i][1];
          const double d2 = dx * dx + dy * dy;
          if (d2 > R * R) continue;
          if (d2 == 0.0) {
            coincident = 1;
            continue;
          }
          cand.push_back({d2, tag[k], k, dx, dy});
        }
    std::sort(cand.begin(), cand.end(), [](const Cand &a, const Cand &b) {
      return a.d2 < b.d2 || (a.d2 == b.d2 && a.tag < b.tag);
    });
    voronoi_cell(cand, 2.0 * R, edges);
    for (int k = 0; k < (int) cand.size(); k++) {
      if (edges[k].len < 0.0) continue;
      const Cand &c = cand[k];
      if (c.tag < tag[i]) continue;    // decided by the other disc's owner
      const double d = sqrt(c.d2);
      if (edges[k].len < s.tol * d) continue;    // degenerate (cocircular) edge
      rep.ncand++;
      if (d > s.C * (radius[i] + radius[c.idx])) continue;
      if (2.0 * edges[k].rho > R) {
        rep.nuncertain++;
        rep.rho_uncertain = std::max(rep.rho_uncertain, edges[k].rho);
      }
      rep.lbeam_max = std::max(rep.lbeam_max, d);
      mine.push_back({tag[i], c.tag, c.idx});
    }
  }
  int coincident_all = 0;
  MPI_Allreduce(&coincident, &coincident_all, 1, MPI_INT, MPI_MAX, world);
  if (coincident_all)
    error->all(FLERR, "icedem/create_beams: two discs of group {} have the same centre",
               s.group);
  std::sort(mine.begin(), mine.end(), [](const Pair &a, const Pair &b) {
    return a.lo < b.lo || (a.lo == b.lo && a.hi < b.hi);
  });
  mine.erase(std::unique(mine.begin(), mine.end(),
                         [](const Pair &a, const Pair &b) { return a.lo == b.lo && a.hi == b.hi; }),
             mine.end());
  return mine;
}

/* ----------------------------------------------------------------------
   phase 4: every (owned atom, partner) edit of this rank: both sides of the
   pairs decided here whose atoms it owns, and the sides of pairs decided
   elsewhere for its atoms, received from the deciding owners through the
   ghost copies (reverse communication)
------------------------------------------------------------------------- */

std::vector<IcedemCreateBeams::Edit> IcedemCreateBeams::exchange(const std::vector<Pair> &mine)
{
  const int nlocal = atom->nlocal;
  std::vector<Edit> edits;
  std::vector<std::pair<int, tagint>> requests, received;
  for (const Pair &p : mine) {
    edits.push_back({atom->map(p.lo), p.hi, true});
    const int j = atom->map(p.hi);
    if (j >= 0 && j < nlocal) edits.push_back({j, p.lo, false});
    else requests.emplace_back(p.j, p.lo);    // on the ghost copy the decision used
  }
  hist->send_to_owners(requests, received);
  for (const auto &r : received) edits.push_back({r.first, r.second, false});
  return edits;
}

/* ----------------------------------------------------------------------
   phase 5: capacity check before anything changes
------------------------------------------------------------------------- */

void IcedemCreateBeams::check_capacity(const Settings &s, const std::vector<Edit> &edits)
{
  const int nlocal = atom->nlocal;
  std::vector<int> nnew(nlocal, 0), nspec(nlocal, 0);
  for (const Edit &e : edits) {
    if (hist->has_beam(e.i, e.partner)) continue;
    nnew[e.i]++;
    bool insp = false;
    for (int k = 0; k < atom->nspecial[e.i][0]; k++)
      if (atom->special[e.i][k] == e.partner) insp = true;
    if (!insp) nspec[e.i]++;
  }
  const int slots = atom->bond_per_atom;    // the history follows it (add_beam)
  int need[3] = {0, 0, 0};    // bond slots, special slots, beams per disc
  for (int i = 0; i < nlocal; i++) {
    if (!nnew[i]) continue;
    int active = 0;
    for (int m = 0; m < atom->num_bond[i]; m++)
      if (atom->bond_type[i][m] > 0) active++;
    need[0] = std::max(need[0], atom->num_bond[i] + nnew[i]);
    need[1] = std::max(need[1], atom->nspecial[i][2] + nspec[i]);
    need[2] = std::max(need[2], active + nnew[i]);
  }
  int need_all[3];
  MPI_Allreduce(need, need_all, 3, MPI_INT, MPI_MAX, world);
  if (need_all[0] > slots)
    error->all(FLERR,
               "icedem/create_beams: a disc needs {} bond slots, only {} exist; raise "
               "extra/bond/per/atom (create_box) or 'extra bond per atom' (read_data)",
               need_all[0], slots);
  if (need_all[1] > atom->maxspecial)
    error->all(FLERR,
               "icedem/create_beams: a disc needs {} special-list slots, only {} exist; raise "
               "extra/special/per/atom (create_box) or 'extra special per atom' (read_data)",
               need_all[1], atom->maxspecial);
  if (s.maxbeams >= 0 && need_all[2] > s.maxbeams)
    error->all(FLERR,
               "icedem/create_beams: a disc would get {} beams, more than maxbeams {}; raise "
               "maxbeams or lower C",
               need_all[2], s.maxbeams);
}

/* ----------------------------------------------------------------------
   phases 6 and 7: each owner edits its own discs; the report
------------------------------------------------------------------------- */

void IcedemCreateBeams::apply(const Settings &s, const std::vector<Edit> &edits,
                              const Report &rep)
{
  bigint created = 0, existing = 0;
  int failed = 0;
  for (const Edit &e : edits) {
    const auto r = hist->add_beam(e.i, e.partner, s.btype, nullptr);
    if (r == FixIcedemBeamHistory::ADD_OK) {
      if (e.low) created++;
    } else if (r == FixIcedemBeamHistory::ADD_EXISTS) {
      if (e.low) existing++;
    } else {
      failed = 1;
    }
  }
  int failed_all = 0;
  MPI_Allreduce(&failed, &failed_all, 1, MPI_INT, MPI_MAX, world);
  if (failed_all)
    error->all(FLERR, "icedem/create_beams: internal error, a beam found no slot after the "
                      "capacity check");

  bigint sums[4] = {created, existing, rep.ncand, rep.nuncertain}, sums_all[4];
  MPI_Allreduce(sums, sums_all, 4, MPI_LMP_BIGINT, MPI_SUM, world);
  atom->nbonds += sums_all[0];

  bigint ends = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & s.groupbit)
      for (int m = 0; m < atom->num_bond[i]; m++)
        if (atom->bond_type[i][m] > 0) ends++;
  bigint ends_all = 0;
  MPI_Allreduce(&ends, &ends_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  double lrho[2] = {rep.lbeam_max, rep.rho_uncertain}, grho[2];
  MPI_Allreduce(lrho, grho, 2, MPI_DOUBLE, MPI_MAX, world);

  if (comm->me == 0) {
    utils::logmesg(lmp,
                   "icedem/create_beams: {} new beams of type {} ({} Delaunay edges, {} with "
                   "d <= {} (r1 + r2), {} already present)\n"
                   "  {} discs in group {}, mean coordination {:.6g}, longest new beam {:.6g}\n",
                   sums_all[0], s.btype, sums_all[2], sums_all[0] + sums_all[1], s.C,
                   sums_all[1], s.ngroup, s.group, (double) ends_all / (double) s.ngroup,
                   grho[0]);
    if (sums_all[3] > 0)
      error->warning(FLERR,
                     "icedem/create_beams: {} accepted beams lie on a Voronoi edge farther than "
                     "R/2 from the disc and might not be Delaunay edges; comm_modify cutoff "
                     "{:.6g} would decide them for sure",
                     sums_all[3], 2.0 * grho[1] * 1.01);
  }
}
