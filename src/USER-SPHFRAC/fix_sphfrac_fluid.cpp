/* ----------------------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/fluid (see fix_sphfrac_fluid.h)

   fix ID group sphfrac/fluid pressure K P [pressure K2 P2 ...] [ramp T]
     K = fissure index, 1 = the first line of pair sphfrac's fissure file
     P = pressure (Pa, compression of the faces positive)
     T = ramp time (s): p(t) = P min(t / T, 1), t from the fix's first step
   global vector: p and V of each 'pressure' fissure, in order
------------------------------------------------------------------------- */

#include "fix_sphfrac_fluid.h"

#include "sphfrac_crackface.h"

#include "comm.h"
#include "error.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixSPHFracFluid::FixSPHFracFluid(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), t_ramp(0.0), t_start(-1.0), work(0.0)
{
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "pressure") == 0) {
      if (iarg + 2 >= narg)
        error->all(FLERR, "Illegal fix sphfrac/fluid pressure: expected 'pressure <fissure index> <pressure>'");
      const int k = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      const double p = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (k < 1)
        error->all(FLERR, "Illegal fix sphfrac/fluid pressure {}: the fissure index counts the lines of the "
                   "fissure file from 1", k);
      if (!std::isfinite(p)) error->all(FLERR, "Illegal fix sphfrac/fluid pressure {} {}: must be finite", k, p);
      for (int m : named)
        if (m == k - 1) error->all(FLERR, "Illegal fix sphfrac/fluid: fissure {} is given twice", k);
      named.push_back(k - 1);
      target.push_back(p);
      iarg += 3;
    } else if (strcmp(arg[iarg], "ramp") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "Illegal fix sphfrac/fluid ramp: expected a time");
      t_ramp = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (t_ramp < 0.0) error->all(FLERR, "Illegal fix sphfrac/fluid ramp {}: must be >= 0", t_ramp);
      iarg += 2;
    } else {
      error->all(FLERR, "Illegal fix sphfrac/fluid keyword '{}': allowed pressure, ramp", arg[iarg]);
    }
  }
  if (named.empty())
    error->all(FLERR, "Illegal fix sphfrac/fluid command: expected at least one 'pressure <fissure> <p>'");
  vector_flag = 1;
  size_vector = 2 * (int) named.size();
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
}

int FixSPHFracFluid::setmask()
{
  // the pressures are set by pair sphfrac (begin_step) on the steps it computes
  return 0;
}

void FixSPHFracFluid::attach(int nfissures)
{
  for (int k : named)
    if (k >= nfissures)
      error->all(FLERR, "fix {} sphfrac/fluid: fissure {} is not in pair sphfrac's fissure file ({} fissures)", id,
                 k + 1, nfissures);
  p_now.assign(nfissures, 0.0);
  p_last.assign(nfissures, 0.0);
  volume.assign(nfissures, 0.0);
}

// the volumes of this step (summed over ranks); off setup, the work of the pressures over the last
// step (trapezoidal: the mean pressure times the change of volume)
void FixSPHFracFluid::set_volumes(const std::vector<double> &v, bool setup)
{
  if (!setup && v.size() == volume.size())
    for (size_t k = 0; k < v.size(); k++) work += 0.5 * (p_last[k] + p_now[k]) * (v[k] - volume[k]);
  volume = v;
  p_last = p_now;
}

void FixSPHFracFluid::begin_step(double t)
{
  if (t_start < 0.0) t_start = t;
  for (size_t m = 0; m < named.size(); m++)
    p_now[named[m]] = SPHFRAC_NS::ramped(target[m], t - t_start, t_ramp);
}

double FixSPHFracFluid::compute_vector(int n)
{
  const int k = named[n / 2];
  return (n % 2 == 0) ? pressure_of(k) : volume_of(k);
}

// the start of the ramp, so that a resumed run continues it
void FixSPHFracFluid::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    const int size = sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(&t_start, sizeof(double), 1, fp);
  }
}

void FixSPHFracFluid::restart(char *buf)
{
  memcpy(&t_start, buf, sizeof(double));
}
