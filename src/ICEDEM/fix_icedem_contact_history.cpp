/* ----------------------------------------------------------------------
   ICEDEM - discrete-element glacial ice for LAMMPS
   Copyright (C) 2026 the ICEDEM developers. GPL-2.0-or-later, see LICENSE.
------------------------------------------------------------------------- */

#include "fix_icedem_contact_history.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "icedem_names.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixIcedemContactHistory::FixIcedemContactHistory(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), maxc(0), slip_local(0.0), hist(nullptr), xi(nullptr), offset(nullptr),
    maxxi(0), maxoffset(0), valid(false)
{
  if (narg != 4) error->all(FLERR, "Illegal fix ICEDEM_CONTACT_HISTORY command (internal fix)");
  maxc = utils::inumeric(FLERR, arg[3], false, lmp);
  if (maxc < 1) error->all(FLERR, "fix ICEDEM_CONTACT_HISTORY: max/contacts must be >= 1");

  restart_peratom = 1;
  restart_global = 1;
  create_attribute = 1;
  maxexchange = 2 + 2 * maxc;
  wd_section = 0;    // the pair style turns the data section on once friction is in use

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; i++) set_arrays(i);
}

FixIcedemContactHistory::~FixIcedemContactHistory()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(hist);
  memory->destroy(xi);
  memory->destroy(offset);
}

int FixIcedemContactHistory::setmask()
{
  return PRE_EXCHANGE | POST_NEIGHBOR | MIN_PRE_EXCHANGE | MIN_POST_NEIGHBOR;
}

void FixIcedemContactHistory::init()
{
  if (!force->pair || !force->pair_match("^icedem/contact", 0))
    error->all(FLERR, "fix ICEDEM_CONTACT_HISTORY needs pair_style icedem/contact");
}

/* ---------------------------------------------------------------------- */

void FixIcedemContactHistory::setup_post_neighbor()
{
  post_neighbor();
}

/* ----------------------------------------------------------------------
   per-atom entries -> array aligned with the new neighbour list
------------------------------------------------------------------------- */

void FixIcedemContactHistory::post_neighbor()
{
  NeighList *list = force->pair->list;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const tagint *tag = atom->tag;

  if (inum > maxoffset) {
    maxoffset = atom->nmax > inum ? atom->nmax : inum;
    memory->destroy(offset);
    memory->create(offset, maxoffset, "icedem/contact:offset");
  }
  bigint total = 0;
  for (int ii = 0; ii < inum; ii++) total += numneigh[ilist[ii]];
  if (total > maxxi) {
    maxxi = total + total / 4 + 64;
    memory->destroy(xi);
    memory->create(xi, maxxi, "icedem/contact:xi");
  }

  bigint n = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    offset[ii] = (int) n;
    const double *h = hist[i];
    const int nh = static_cast<int>(h[0]);
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      double v = 0.0;
      if (nh > 0) {
        const double t = (double) tag[jlist[jj] & NEIGHMASK];
        for (int k = 0; k < nh; k++)
          if (h[1 + 2 * k] == t) {
            v = h[2 + 2 * k];
            break;
          }
      }
      xi[n++] = v;
    }
  }
  valid = true;
}

/* ----------------------------------------------------------------------
   aligned array -> per-atom entries (contacts with xi != 0 only: a contact
   with xi = 0 is the same as a new one)
------------------------------------------------------------------------- */

void FixIcedemContactHistory::pre_exchange()
{
  if (!valid) return;
  NeighList *list = force->pair->list;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const tagint *tag = atom->tag;

  for (int i = 0; i < atom->nlocal; i++) hist[i][0] = 0.0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    double *h = hist[i];
    const double *x = xi + offset[ii];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int nh = 0;
    for (int jj = 0; jj < jnum; jj++) {
      if (x[jj] == 0.0) continue;
      if (nh >= maxc)
        error->one(FLERR,
                   "pair_style icedem/contact: atom {} has more than {} frictional contacts with "
                   "history; increase the pair_style keyword max/contacts",
                   tag[i], maxc);
      h[1 + 2 * nh] = (double) tag[jlist[jj] & NEIGHMASK];
      h[2 + 2 * nh] = x[jj];
      nh++;
    }
    h[0] = nh;
  }
}

/* ---------------------------------------------------------------------- */

void FixIcedemContactHistory::write_restart(FILE *fp)
{
  double all = 0.0;
  MPI_Allreduce(&slip_local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0) {
    int size = sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(&all, sizeof(double), 1, fp);
  }
}

void FixIcedemContactHistory::restart(char *buf)
{
  // the total is kept on rank 0 only, so the global sum stays right
  slip_local = (comm->me == 0) ? *((double *) buf) : 0.0;
}

/* ---------------------------------------------------------------------- */

void FixIcedemContactHistory::grow_arrays(int nmax)
{
  memory->grow(hist, nmax, 1 + 2 * maxc, "icedem/contact:hist");
}

void FixIcedemContactHistory::copy_arrays(int i, int j, int /*delflag*/)
{
  memcpy(hist[j], hist[i], (1 + 2 * maxc) * sizeof(double));
}

void FixIcedemContactHistory::set_arrays(int i)
{
  hist[i][0] = 0.0;
  if (datarow_of.empty() || i >= atom->nlocal) return;
  auto it = datarow_of.find(atom->tag[i]);
  if (it == datarow_of.end()) return;
  const std::vector<double> &row = datarows[it->second];
  memcpy(hist[i], &row[1], (row.size() - 1) * sizeof(double));
  datarow_of.erase(it);
  if (datarow_of.empty()) datarows.clear();
}

int FixIcedemContactHistory::pack_exchange(int i, double *buf)
{
  const int n = 1 + 2 * static_cast<int>(hist[i][0]);
  memcpy(buf, hist[i], n * sizeof(double));
  return n;
}

int FixIcedemContactHistory::unpack_exchange(int nlocal, double *buf)
{
  const int n = 1 + 2 * static_cast<int>(buf[0]);
  memcpy(hist[nlocal], buf, n * sizeof(double));
  return n;
}

int FixIcedemContactHistory::pack_restart(int i, double *buf)
{
  const int n = 1 + 2 * static_cast<int>(hist[i][0]);
  buf[0] = n + 1;    // LAMMPS convention: first value = size including itself
  memcpy(&buf[1], hist[i], n * sizeof(double));
  return n + 1;
}

void FixIcedemContactHistory::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  const int n = static_cast<int>(extra[nlocal][m]) - 1;
  const int nh = static_cast<int>(extra[nlocal][m + 1]);
  if (nh > maxc)
    error->one(FLERR,
               "pair_style icedem/contact: restart file has {} contacts for one atom, more than "
               "max/contacts {}",
               nh, maxc);
  memcpy(hist[nlocal], &extra[nlocal][m + 1], n * sizeof(double));
}

int FixIcedemContactHistory::size_restart(int i)
{
  return 2 + 2 * static_cast<int>(hist[i][0]);
}

int FixIcedemContactHistory::maxsize_restart()
{
  return 2 + 2 * maxc;
}

double FixIcedemContactHistory::memory_usage()
{
  return (double) atom->nmax * (1 + 2 * maxc) * sizeof(double) + (double) maxxi * sizeof(double) +
      (double) maxoffset * sizeof(int);
}

/* ----------------------------------------------------------------------
   data files (LAMMPS' fix data sections): write_data writes section
   IcedemContacts; read_data FILE fix ICEDEM_CONTACT_HISTORY NULL
   IcedemContacts reads it, after pair_style icedem/contact (which makes this
   fix).  One line per atom: ID, the number n of its springs, then n pairs
   (partner ID, xi) at full precision.
------------------------------------------------------------------------- */

void FixIcedemContactHistory::write_data_section_size(int /*mth*/, int &nx, int &ny)
{
  nx = atom->nlocal;
  ny = 2 + 2 * maxc;
}

void FixIcedemContactHistory::write_data_section_pack(int /*mth*/, double **buf)
{
  for (int i = 0; i < atom->nlocal; i++) {
    buf[i][0] = ubuf(atom->tag[i]).d;
    const int nh = static_cast<int>(hist[i][0]);
    buf[i][1] = nh;
    for (int k = 0; k < 2 * nh; k++) buf[i][2 + k] = hist[i][1 + k];
  }
}

void FixIcedemContactHistory::write_data_section_keyword(int /*mth*/, FILE *fp)
{
  utils::print(fp, "\n{} # id n partner1 xi1 ...: tangential friction springs (read_data FILE "
               "fix {} NULL {})\n\n", ICEDEM::CONTACT_DATA_SECTION, id,
               ICEDEM::CONTACT_DATA_SECTION);
}

void FixIcedemContactHistory::write_data_section(int /*mth*/, FILE *fp, int n, double **buf,
                                                 int /*index*/)
{
  for (int k = 0; k < n; k++) {
    const int nh = static_cast<int>(buf[k][1]);
    std::string line = fmt::format("{} {}", (tagint) ubuf(buf[k][0]).i, nh);
    for (int c = 0; c < nh; c++)
      line += fmt::format(" {} {:.17g}", (tagint) buf[k][2 + 2 * c], buf[k][3 + 2 * c]);
    utils::print(fp, "{}\n", line);
  }
}

bigint FixIcedemContactHistory::read_data_skip_lines(char * /*keyword*/)
{
  return atom->natoms;    // one line per atom (read_data of a single file)
}

void FixIcedemContactHistory::read_data_section(char *keyword, int n, char *buf,
                                                tagint id_offset)
{
  for (int k = 0; k < n; k++) {
    char *next = strchr(buf, '\n');
    if (next) *next = '\0';
    const auto words = utils::split_words(utils::trim_comment(buf));
    if (words.size() < 2)
      error->all(FLERR, "read_data: a line of section {} needs at least ID and n: '{}'",
                 keyword, buf);
    const tagint id = utils::tnumeric(FLERR, words[0], false, lmp) + id_offset;
    const int nh = utils::inumeric(FLERR, words[1], false, lmp);
    if (nh < 0 || (int) words.size() != 2 + 2 * nh)
      error->all(FLERR, "read_data: section {}: atom {} needs 2 + 2 n = {} values, has {}",
                 keyword, id, 2 + 2 * nh, words.size());
    if (nh > maxc)
      error->all(FLERR, "read_data: section {}: atom {} has {} springs, more than pair_style "
                 "icedem/contact max/contacts {}", keyword, id, nh, maxc);
    const int i = atom->map(id);
    if (i >= 0 && i < atom->nlocal) {
      std::vector<double> row(2 + 2 * nh);
      row[0] = (double) id;
      row[1] = nh;
      for (int c = 0; c < nh; c++) {
        row[2 + 2 * c] = (double) (utils::tnumeric(FLERR, words[2 + 2 * c], false, lmp) + id_offset);
        row[3 + 2 * c] = utils::numeric(FLERR, words[3 + 2 * c], false, lmp);
      }
      memcpy(hist[i], &row[1], (row.size() - 1) * sizeof(double));
      datarow_of[id] = (int) datarows.size();
      datarows.push_back(std::move(row));
    }
    buf = next + 1;
  }
}
