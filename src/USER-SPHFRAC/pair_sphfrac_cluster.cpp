/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac, the fluid cluster of fix sphfrac/fluid
   inject: which fissures and crack cuts of failed particles the injected
   fluid has reached (sphfrac_fluid_balance.h).  One sweep per step, before
   the stress update (so that the failure check sees the cluster's pore
   pressure on the faces of its cuts), across MPI ranks:
     wet marks of the ghosts (forward)  ->  touched (face pairs of wet cuts,
     reverse max + forward)  ->  near (adjacent pairs of the neighbor list,
     reverse max + forward)  ->  new wet cracked particles (local) and
     fissures (global max)  ->  wet marks of the ghosts (forward).
   At setup the marks are not advanced (a split or resumed run continues
   the one sweep per step of an unbroken run), only made known to the ghosts.
------------------------------------------------------------------------- */

#include "pair_sphfrac.h"

#include "atom.h"
#include "fix_sphfrac_fluid.h"
#include "neigh_list.h"
#include "sphfrac_fluid_balance.h"
#include "sphfrac_physics.h"

#include <cmath>
#include <vector>

using namespace LAMMPS_NS;
using namespace SPHFRAC_NS;

// two particles are adjacent (the fluid passes from one to the other) within this many spacings
static constexpr double CLUSTER_ADJACENT = 1.5;

void PairSPHFrac::fluid_cluster(int setup)
{
  if (!fluid || !fluid->injecting()) return;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  double **x = atom->x;
  const int *type = atom->type;
  const int *mode = atom->ivector[idx_mode];
  const int *ilist = list->ilist;
  int **firstneigh = list->firstneigh;
  fluid->cluster_work(nall);
  fluid->forward_marks(FixSPHFracFluid::COMM_WET);

  // the face pairs as (i, j, owner)
  const size_t npairs = face_ii.size();
  std::vector<int> pi(npairs), pj(npairs), who(npairs);
  for (size_t m = 0; m < npairs; m++) {
    const int ii = face_ii[m], jj = face_jj[m];
    pi[m] = ilist[ii];
    pj[m] = firstneigh[pi[m]][jj] & NEIGHMASK;
    who[m] = facewho[pairoff[ii] + jj];
  }
  cluster_touch(npairs, pi.data(), pj.data(), who.data(), fluid->fissure_wet.data(), fluid->wet, nall,
                fluid->touched.data());
  fluid->reverse_marks(FixSPHFracFluid::COMM_TOUCHED);
  fluid->forward_marks(FixSPHFracFluid::COMM_TOUCHED);

  // adjacent pairs with a touched end
  const double *tch = fluid->touched.data();
  std::vector<int> ai, aj;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = ilist[ii];
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(tch[i] > 0.0) && !(tch[j] > 0.0)) continue;
      const double d0 = CLUSTER_ADJACENT * 0.5 * (dp[type[i]] + dp[type[j]]);
      double r2 = 0.0;
      for (int k = 0; k < dim; k++) r2 += (x[i][k] - x[j][k]) * (x[i][k] - x[j][k]);
      if (r2 < d0 * d0) {
        ai.push_back(i);
        aj.push_back(j);
      }
    }
  }
  cluster_near(nall, tch, ai.size(), ai.data(), aj.data(), fluid->near_mark.data());
  fluid->reverse_marks(FixSPHFracFluid::COMM_NEAR);
  fluid->forward_marks(FixSPHFracFluid::COMM_NEAR);
  if (setup) return;

  // the cracked particles (with a crack plane) may become wet; fissures by a face pair's near end
  std::vector<char> cracked(nlocal, 0);
  for (int i = 0; i < nlocal; i++) cracked[i] = (mode[i] == MODE_TENSILE || mode[i] == MODE_SHEAR);
  std::vector<char> fis = fluid->fissure_wet;
  cluster_wet(npairs, pi.data(), pj.data(), who.data(), fluid->near_mark.data(), cracked.data(), nlocal,
              fluid->wet, fis.data());
  if (!fis.empty())
    MPI_Allreduce(fis.data(), fluid->fissure_wet.data(), (int) fis.size(), MPI_CHAR, MPI_MAX, world);
  fluid->forward_marks(FixSPHFracFluid::COMM_WET);
}
