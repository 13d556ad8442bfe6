/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac, cut pairs

   - the fissure file of pair_style's 'fissures' keyword (2D segments or 3D
     discs), read by rank 0 and broadcast: read_fissure_file()
   - fissure cuts: the pairs of the neighbor list whose segment crosses a
     fissure, bit 1 of paircut, built with the list: build_pair_cuts()
   - crack cuts (crackcut): the pairs crossing the crack plane of a failed
     particle, bit 2 of paircut, built with the list and when a particle
     cracked: count_cracked(), build_crack_cuts()
------------------------------------------------------------------------- */

#include "pair_sphfrac.h"

#include "sphfrac_failure.h"
#include "sphfrac_geometry.h"
#include "sphfrac_physics.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "utils.h"

#include <cmath>
#include <cstdio>
#include <cstring>

using namespace LAMMPS_NS;
using namespace SPHFRAC_NS;

/* ----------------------------------------------------------------------
   fissure file: '#' comments, then either lines 'x1 y1 x2 y2' (2D segments;
   in 3D extruded along z) or lines 'xc yc zc nx ny nz R' (3D discs: centre,
   normal, radius), not mixed
------------------------------------------------------------------------- */

void PairSPHFrac::read_fissure_file(const std::string &file)
{
  seg.clear();
  segstride = 4;
  int nseg = 0;
  int err = 0;
  std::string errmsg;
  if (comm->me == 0) {
    FILE *fp = fopen(file.c_str(), "r");
    if (!fp) {
      err = 1;
      errmsg = fmt::format("cannot open fissure file '{}': {}", file, utils::getsyserror());
    } else {
      char line[1024];
      int lineno = 0, kind = 0;
      while (fgets(line, sizeof(line), fp)) {
        lineno++;
        char *hash = strchr(line, '#');
        if (hash) *hash = '\0';
        double v[7];
        char extra[2];
        const int nread = sscanf(line, "%lg %lg %lg %lg %lg %lg %lg %1s", &v[0], &v[1], &v[2], &v[3], &v[4],
                                 &v[5], &v[6], extra);
        if (nread <= 0) continue;
        if (nread != 4 && nread != 7) {
          err = 1;
          errmsg = fmt::format("fissure file '{}' line {}: expected 4 numbers 'x1 y1 x2 y2' (segment) or 7 "
                               "numbers 'xc yc zc nx ny nz R' (3D disc)", file, lineno);
          break;
        }
        if (kind && nread != kind) {
          err = 1;
          errmsg = fmt::format("fissure file '{}' line {}: {} numbers after lines with {}; segments and discs "
                               "cannot be mixed", file, lineno, nread, kind);
          break;
        }
        kind = nread;
        bool finite = true;
        for (int k = 0; k < kind; k++) finite = finite && std::isfinite(v[k]);
        if (!finite) {
          err = 1;
          errmsg = fmt::format("fissure file '{}' line {}: coordinates must be finite numbers", file, lineno);
          break;
        }
        if (kind == 7 && domain->dimension != 3) {
          err = 1;
          errmsg = fmt::format("fissure file '{}' line {}: disc fissures (7 numbers) need dimension 3", file,
                               lineno);
          break;
        }
        if (kind == 7 && !SPHFRAC_NS::normalise_disc(v)) {
          err = 1;
          errmsg = fmt::format("fissure file '{}' line {}: disc needs a non-zero normal and a radius > 0", file,
                               lineno);
          break;
        }
        for (int k = 0; k < kind; k++) seg.push_back(v[k]);
      }
      fclose(fp);
      if (kind) segstride = kind;
    }
    nseg = seg.size() / segstride;
  }
  MPI_Bcast(&err, 1, MPI_INT, 0, world);
  if (err) {
    int n = errmsg.size() + 1;
    MPI_Bcast(&n, 1, MPI_INT, 0, world);
    std::vector<char> buf(n);
    if (comm->me == 0) memcpy(buf.data(), errmsg.c_str(), n);
    MPI_Bcast(buf.data(), n, MPI_CHAR, 0, world);
    error->all(FLERR, "Illegal pair_style sphfrac fissures: {}", buf.data());
  }
  MPI_Bcast(&nseg, 1, MPI_INT, 0, world);
  MPI_Bcast(&segstride, 1, MPI_INT, 0, world);
  seg.resize(segstride * nseg);
  if (nseg) MPI_Bcast(seg.data(), segstride * nseg, MPI_DOUBLE, 0, world);
  if (comm->me == 0)
    utils::logmesg(lmp, "pair sphfrac: read {} fissure {} from {}\n", nseg,
                   segstride == 7 ? "discs" : "segments", file);
}

/* ----------------------------------------------------------------------
   flag neighbor pairs whose connecting segment crosses a fissure;
   done when the neighbor list is rebuilt (positions move little in between)
------------------------------------------------------------------------- */

void PairSPHFrac::build_pair_cuts()
{
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double **x = atom->x;
  const int nall = atom->nlocal + atom->nghost;
  const int nseg = seg.size() / segstride;
  const bool discs = (segstride == SPHFRAC_NS::DISC_STRIDE);

  // per atom: is it within reach (cutoff + skin) of any fissure?
  const double reach = 2.0 * h + neighbor->skin;
  const double reach2 = reach * reach;
  std::vector<unsigned char> near(nall, 0);
  for (int i = 0; i < nall; i++)
    for (int k = 0; k < nseg; k++) {
      const double *s = &seg[segstride * k];
      if ((discs ? SPHFRAC_NS::point_disc_dist2(x[i], s)
                 : point_segment_dist2(x[i][0], x[i][1], s[0], s[1], s[2], s[3])) < reach2) {
        near[i] = 1;
        break;
      }
    }

  paircut.assign(pairoff[inum], 0);
  if (near_cuts) near_epoch = -1;    // (the near list leaves out the cut pairs)
  if (faces_on()) facewho.assign(pairoff[inum], FACE_NONE);
  else facewho.clear();
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!near[i]) continue;
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!near[j]) continue;
      for (int k = 0; k < nseg; k++) {
        const double *s = &seg[segstride * k];
        if (discs ? SPHFRAC_NS::segment_crosses_disc(x[i], x[j], s)
                  : segments_cross(x[i][0], x[i][1], x[j][0], x[j][1], s[0], s[1], s[2], s[3])) {
          paircut[pairoff[ii] + jj] = 1;
          if (!facewho.empty()) facewho[pairoff[ii] + jj] = k;
          break;
        }
      }
    }
  }
}

/* ----------------------------------------------------------------------
   crack cuts (crackcut): a failed particle k with a crack normal stops the
   pairs whose segment crosses its crack plane within crackcut spacings of
   it (cracking particles / visibility).  Kept as bit 2 of paircut, rebuilt
   when the neighbor list is rebuilt or a particle (local or ghost) cracked.
------------------------------------------------------------------------- */

int PairSPHFrac::count_cracked()
{
  const int nall = atom->nlocal + atom->nghost;
  const int *mode = atom->ivector[idx_mode];
  std::vector<int> part(work_pieces(), 0);
  for_pieces(nall, [&](int from, int to, int piece) {
    int n = 0;
    for (int i = from; i < to; i++) n += (mode[i] == MODE_TENSILE || mode[i] == MODE_SHEAR);
    part[piece] = n;
  });
  int n = 0;
  for (int c : part) n += c;
  return n;
}

void PairSPHFrac::build_crack_cuts()
{
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double **x = atom->x;
  const int *type = atom->type;
  const int *mode = atom->ivector[idx_mode];
  const int nall = atom->nlocal + atom->nghost;
  const double *cn[3] = {atom->dvector[idx_cn[0]], atom->dvector[idx_cn[1]], atom->dvector[idx_cn[2]]};

  if ((int) paircut.size() != pairoff[inum]) paircut.assign(pairoff[inum], 0);
  for (auto &c : paircut) c &= ~2;
  // where the near list leaves out the cut pairs: built again before the next rate loop
  if (near_cuts) near_epoch = -1;
  // the face pairs of crack cuts are found again (those of fissures stay)
  if (!faces_on()) facewho.clear();
  else if ((int) facewho.size() != pairoff[inum]) facewho.assign(pairoff[inum], FACE_NONE);
  else
    for (auto &w : facewho)
      if (w <= -2) w = FACE_NONE;
  ncracked_built = count_cracked();
  if (ncracked_built == 0) return;

  // cracked particles with a normal, binned
  std::vector<int> cracked;
  double amax = 0.0;
  for (int k = 0; k < nall; k++) {
    if (!(mode[k] == MODE_TENSILE || mode[k] == MODE_SHEAR)) continue;
    if (cn[0][k] == 0.0 && cn[1][k] == 0.0 && cn[2][k] == 0.0) continue;
    cracked.push_back(k);
    amax = MAX(amax, crackcut * dp[type[k]]);
  }
  if (cracked.empty()) return;
  const double reach = 2.0 * h + neighbor->skin + amax;
  const double reach2 = reach * reach;
  double lo[3] = {x[cracked[0]][0], x[cracked[0]][1], x[cracked[0]][2]}, hi[3] = {lo[0], lo[1], lo[2]};
  for (int k : cracked)
    for (int d = 0; d < 3; d++) {
      lo[d] = MIN(lo[d], x[k][d]);
      hi[d] = MAX(hi[d], x[k][d]);
    }
  int nb[3];
  long ntot = 1;
  for (int d = 0; d < 3; d++) {
    nb[d] = (d < dim) ? (int) floor((hi[d] - lo[d]) / reach) + 1 : 1;
    ntot *= nb[d];
  }
  std::vector<int> head(ntot, -1), next(cracked.size(), -1);
  auto cellof = [&](const double *p, int c[3]) {
    for (int d = 0; d < 3; d++) c[d] = (d < dim) ? (int) floor((p[d] - lo[d]) / reach) : 0;
  };
  for (int q = (int) cracked.size() - 1; q >= 0; q--) {
    int c[3];
    cellof(x[cracked[q]], c);
    const long b = ((long) c[2] * nb[1] + c[1]) * nb[0] + c[0];
    next[q] = head[b];
    head[b] = q;
  }
  // per atom i of the list: the cracked particles within reach
  std::vector<int> near;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (mode[i] != MODE_INTACT) continue;
    near.clear();
    int c[3];
    cellof(x[i], c);
    for (int cz = MAX(0, c[2] - 1); cz <= MIN(nb[2] - 1, c[2] + 1); cz++)
      for (int cy = MAX(0, c[1] - 1); cy <= MIN(nb[1] - 1, c[1] + 1); cy++)
        for (int cx = MAX(0, c[0] - 1); cx <= MIN(nb[0] - 1, c[0] + 1); cx++)
          for (int q = head[((long) cz * nb[1] + cy) * nb[0] + cx]; q >= 0; q = next[q]) {
            const int k = cracked[q];
            const double dx = x[i][0] - x[k][0], dy = x[i][1] - x[k][1], dz = x[i][2] - x[k][2];
            if (dx * dx + dy * dy + dz * dz < reach2) near.push_back(k);
          }
    if (near.empty()) continue;
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (mode[j] != MODE_INTACT) continue;
      for (int k : near) {
        const double nk[3] = {cn[0][k], cn[1][k], cn[2][k]};
        if (pair_crosses_crack(x[i], x[j], x[k], nk, crackcut * dp[type[k]])) {
          paircut[pairoff[ii] + jj] |= 2;
          if (!facewho.empty() && facewho[pairoff[ii] + jj] == FACE_NONE) facewho[pairoff[ii] + jj] = -(k + 2);
          break;
        }
      }
    }
  }
}
