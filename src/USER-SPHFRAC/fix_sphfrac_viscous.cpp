/* ----------------------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/viscous (see fix_sphfrac_viscous.h)

   fix ID group sphfrac/viscous gamma
     gamma = damping coefficient (force/velocity units, > 0)
------------------------------------------------------------------------- */

#include "fix_sphfrac_viscous.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

FixSPHFracViscous::FixSPHFracViscous(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), gamma(0.0)
{
  if (narg != 4) error->all(FLERR, "Illegal fix sphfrac/viscous command: expected 'fix ID group sphfrac/viscous gamma'");
  gamma = utils::numeric(FLERR, arg[3], false, lmp);
  if (!(gamma > 0.0) || !std::isfinite(gamma))
    error->all(FLERR, "Illegal fix sphfrac/viscous gamma {}: must be finite and > 0", arg[3]);
  for (int &k : idx_vh) k = -1;
}

int FixSPHFracViscous::setmask()
{
  return POST_FORCE;
}

void FixSPHFracViscous::init()
{
  if (!force->pair || !force->pair_match("^sphfrac", 0))
    error->all(FLERR, "fix sphfrac/viscous needs pair_style sphfrac (its half-step velocities start a run)");
  static const char *names[3] = {"vhx", "vhy", "vhz"};
  int flag, cols;
  for (int k = 0; k < 3; k++) {
    idx_vh[k] = atom->find_custom(names[k], flag, cols);
    if (idx_vh[k] < 0 || flag != 1)
      error->all(FLERR, "fix sphfrac/viscous: per-atom field d_{} of pair sphfrac is missing", names[k]);
  }
}

void FixSPHFracViscous::setup(int /*vflag*/)
{
  // the half-step velocities of the last step (the atoms' velocities at the very first setup)
  const int nlocal = atom->nlocal;
  std::vector<double> vh(3 * (size_t) (nlocal > 0 ? nlocal : 1));
  std::vector<double *> rows(nlocal > 0 ? nlocal : 1);
  for (int i = 0; i < nlocal; i++) {
    rows[i] = &vh[3 * (size_t) i];
    for (int k = 0; k < 3; k++) rows[i][k] = atom->dvector[idx_vh[k]][i];
  }
  apply(rows.data());
}

void FixSPHFracViscous::post_force(int /*vflag*/)
{
  apply(atom->v);
}

void FixSPHFracViscous::apply(double **v)
{
  double **f = atom->f;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      f[i][0] -= gamma * v[i][0];
      f[i][1] -= gamma * v[i][1];
      f[i][2] -= gamma * v[i][2];
    }
}
