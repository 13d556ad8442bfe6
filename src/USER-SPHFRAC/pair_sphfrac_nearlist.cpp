/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac, the near list of the rate loop

   The entries of the half neighbor list closer than the support 2h plus a
   small margin (near_off, near_j, near_pos; see pair_sphfrac.h), built again
   with the neighbor list and when an intact particle moved more than half
   the margin: update_near_list(), near_moved().
------------------------------------------------------------------------- */

#include "pair_sphfrac.h"

#include "sphfrac_physics.h"

#include "atom.h"
#include "neigh_list.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace SPHFRAC_NS;

/* ----------------------------------------------------------------------
   the near list of the rate loop (see pair_sphfrac.h)
------------------------------------------------------------------------- */

// margin beyond the support, as a fraction of 2h: a narrow shell, so that the list entries of the
// neighbor skin (0.3 spacings and more) mostly stay out, and builds are rare (an intact particle
// moving 1 % of 2h since the last one)
static constexpr double NEAR_MARGIN = 0.02;

bool PairSPHFrac::near_moved() const
{
  const double half = 0.5 * NEAR_MARGIN * 2.0 * h, lim2 = half * half;
  double **x = atom->x;
  const int *mode = atom->ivector[idx_mode];
  const int nall = atom->nlocal + atom->nghost;
  if ((int) near_x0.size() < 3 * nall) return true;
  bool moved = false;
  // (failed particles enter no pair of the rate loop: their motion does not matter)
  for (int i = 0; i < nall; i++) {
    const double dx = x[i][0] - near_x0[3 * i], dy = x[i][1] - near_x0[3 * i + 1], dz = x[i][2] - near_x0[3 * i + 2];
    moved |= (mode[i] == MODE_INTACT) & (dx * dx + dy * dy + dz * dz > lim2);
  }
  return moved;
}

void PairSPHFrac::update_near_list()
{
  if (near_epoch == list_epoch && (near_all || !near_moved())) return;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double **x = atom->x;
  const int nall = atom->nlocal + atom->nghost;
  const double rn = 2.0 * h * (1.0 + NEAR_MARGIN), rn2 = near_enabled ? rn * rn : INFINITY;
  // the pairs cut by a fissure or crack (paircut, list-aligned) are left out of the near list, not
  // of the whole list (SPHFRAC_NEARLIST=off: the rate loop tests them)
  const bool cuts = !seg.empty() || crackcut > 0.0;
  const unsigned char *cut = (near_enabled && cuts) ? paircut.data() : nullptr;
  near_off.assign(inum + 1, 0);
  near_j.resize(pairoff[inum]);
  near_pos.resize(pairoff[inum]);
  int n = 0, nclose = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int *jlist = firstneigh[i];
    const unsigned char *cut_i = cut ? cut + pairoff[ii] : nullptr;
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const bool close = (dx * dx + dy * dy + dz * dz < rn2);
      near_j[n] = j;
      near_pos[n] = jj;
      nclose += close;
      n += close && !(cut_i && cut_i[jj]);
    }
    near_off[ii + 1] = n;
  }
  // (positions need no watch where the margin left nothing out)
  near_all = (nclose == pairoff[inum]);
  near_cuts = (cut != nullptr);
  if (!near_all) {
    near_x0.resize(3 * (size_t) nall);
    for (int i = 0; i < nall; i++)
      for (int k = 0; k < 3; k++) near_x0[3 * i + k] = x[i][k];
  }
  near_epoch = list_epoch;
  near_builds++;
}
