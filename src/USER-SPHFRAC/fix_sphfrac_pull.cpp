/* ----------------------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/pull

   fix ID group sphfrac/pull vx vy vz [ramp T] [area A|auto]

   Each step the velocity of the group atoms is set to ramp(t)*(vx,vy,vz)
   (NULL leaves a component free) and their force in the imposed
   components is zeroed, after the internal force on the group has been
   summed.  Use together with fix nve on all atoms.  The reaction force
   is the force the grip applies to the specimen, R = -sum(f_internal);
   the nominal stress is R.n / A with n the outward direction of the grip
   (from the box centre towards the grip, along the imposed velocity):
   tension positive, compression negative.  The displacement is along n.
------------------------------------------------------------------------- */

#include "fix_sphfrac_pull.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixSPHFracPull::FixSPHFracPull(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), speed(0.0), vn(0.0), area(0.0), work(0.0), gmass(0.0)
{
  vnow[0] = vnow[1] = vnow[2] = 0.0;
  if (narg < 6)
    error->all(FLERR, "Illegal fix sphfrac/pull command: expected 'fix ID group sphfrac/pull vx vy vz "
               "[ramp T] [area A|auto]'");
  if (domain->box_exist == 0) error->all(FLERR, "fix sphfrac/pull needs a simulation box");

  for (int k = 0; k < 3; k++) {
    const char *s = arg[3 + k];
    if (strcmp(s, "NULL") == 0) {
      vset[k] = 0;
      vel[k] = 0.0;
    } else {
      vset[k] = 1;
      vel[k] = utils::numeric(FLERR, s, false, lmp);
    }
  }
  if (domain->dimension == 2 && vset[2] && vel[2] != 0.0)
    error->all(FLERR, "Illegal fix sphfrac/pull command: vz must be 0 or NULL for dimension 2");
  if (!vset[0] && !vset[1] && !vset[2])
    error->all(FLERR, "Illegal fix sphfrac/pull command: at least one of vx vy vz must be a number, not NULL");

  int iarg = 6;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "ramp") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "Illegal fix sphfrac/pull ramp: needs a time value");
      motion.ramp = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (motion.ramp < 0.0)
        error->all(FLERR, "Illegal fix sphfrac/pull ramp {}: the ramp time must be >= 0", motion.ramp);
      iarg += 2;
    } else if (strcmp(arg[iarg], "area") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "Illegal fix sphfrac/pull area: needs a value or 'auto'");
      if (strcmp(arg[iarg + 1], "auto") == 0) area = 0.0;
      else {
        area = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!(area > 0.0)) error->all(FLERR, "Illegal fix sphfrac/pull area {}: must be > 0 or 'auto'", area);
      }
      iarg += 2;
    } else {
      error->all(FLERR, "Illegal fix sphfrac/pull keyword '{}': allowed ramp, area", arg[iarg]);
    }
  }

  speed = sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2]);
  if (group->count(igroup) == 0)
    error->all(FLERR, "fix sphfrac/pull: group '{}' has no atoms", group->names[igroup]);

  // n: unit vector along the imposed velocity (along the first imposed axis for a held grip),
  // oriented outwards, from the box centre towards the grip, so that tension is positive at
  // both ends whether the grip pulls or pushes
  for (int k = 0; k < 3; k++) nvec[k] = (speed > 0.0) ? vel[k] / speed : 0.0;
  if (speed == 0.0) {
    for (int k = 0; k < 3; k++)
      if (vset[k]) {
        nvec[k] = 1.0;
        break;
      }
  }
  double sum[3] = {0.0, 0.0, 0.0}, all[3];
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit)
      for (int k = 0; k < 3; k++) sum[k] += x[i][k];
  MPI_Allreduce(sum, all, 3, MPI_DOUBLE, MPI_SUM, world);
  const double natoms = group->count(igroup);
  double outward = 0.0;
  for (int k = 0; k < 3; k++) outward += nvec[k] * (all[k] / natoms - 0.5 * (domain->boxlo[k] + domain->boxhi[k]));
  if (outward < 0.0)
    for (int k = 0; k < 3; k++) nvec[k] = -nvec[k];
  vn = vel[0] * nvec[0] + vel[1] * nvec[1] + vel[2] * nvec[2];
  if (area == 0.0) {
    int naxes = 0;
    for (int k = 0; k < 3; k++) naxes += (fabs(nvec[k]) > 0.0);
    if (naxes != 1)
      error->all(FLERR, "Illegal fix sphfrac/pull command: 'area auto' needs a velocity along x, y or z; "
                 "give 'area A' for an oblique pull");
  }

  // 'area auto': the box cross-section perpendicular to the pull, when the fix is defined
  if (area == 0.0) area = cross_section();

  motion.step0 = update->ntimestep;
  fsum[0] = fsum[1] = fsum[2] = 0.0;
  fall[0] = fall[1] = fall[2] = 0.0;
  fprev[0] = fprev[1] = fprev[2] = 0.0;

  vector_flag = 1;
  size_vector = 10;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  dynamic_group_allow = 0;
}

/* ---------------------------------------------------------------------- */

int FixSPHFracPull::setmask()
{
  return POST_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixSPHFracPull::init()
{
  if (group->count(igroup) == 0)
    error->all(FLERR, "fix sphfrac/pull: group '{}' has no atoms", group->names[igroup]);
  gmass = group->mass(igroup);
  check_other_pulls();
}

/* ----------------------------------------------------------------------
   two sphfrac/pull fixes on the same group fight over its velocity
------------------------------------------------------------------------- */

void FixSPHFracPull::check_other_pulls()
{
  for (int k = 0; k < modify->nfix; k++) {
    Fix *f = modify->fix[k];
    if (f == this) break;    // the first fix of a pair warns, once
    if (strcmp(f->style, style) == 0 && f->igroup == igroup && comm->me == 0)
      error->warning(FLERR, "fix sphfrac/pull {} and {} act on the same group '{}': the later one overrides "
                     "the velocity and both report the same reaction; use one fix per grip", f->id, id,
                     group->names[igroup]);
  }
}

double FixSPHFracPull::grip_kinetic() const
{
  double v2 = 0.0;
  for (int k = 0; k < 3; k++)
    if (vset[k]) v2 += vnow[k] * vnow[k];
  return 0.5 * gmass * v2;
}

/* ---------------------------------------------------------------------- */

void FixSPHFracPull::setup(int vflag)
{
  post_force(vflag);
}

/* ---------------------------------------------------------------------- */

void FixSPHFracPull::post_force(int /*vflag*/)
{
  double **v = atom->v;
  double **f = atom->f;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  // the grip moved during this step with the speed imposed at the previous one
  const int moved = !update->setupflag;
  if (moved) motion.advance(update->ntimestep, update->dt, vn);

  double vprev[3] = {vnow[0], vnow[1], vnow[2]};
  const double fac = motion.factor(update->ntimestep, update->dt);
  for (int k = 0; k < 3; k++) vnow[k] = fac * vel[k];

  fsum[0] = fsum[1] = fsum[2] = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int k = 0; k < 3; k++) {
      fsum[k] += f[i][k];
      if (vset[k]) {
        f[i][k] = 0.0;
        v[i][k] = vnow[k];
      }
    }
  }
  // reaction and running peak of the nominal stress (every step, so no peak is missed)
  MPI_Allreduce(fsum, fall, 3, MPI_DOUBLE, MPI_SUM, world);
  // work of the grip on the rest of the system over the step that ended: the reaction (-internal
  // force) by the trapezoidal rule, times the grip's displacement in the step (the velocity it
  // imposed at the last step), as fix sphfrac/platen integrates its contact force
  if (moved)
    for (int k = 0; k < 3; k++)
      if (vset[k]) work -= update->dt * 0.5 * (fprev[k] + fall[k]) * vprev[k];
  for (int k = 0; k < 3; k++) fprev[k] = fall[k];
  const double stress = -(fall[0] * nvec[0] + fall[1] * nvec[1] + fall[2] * nvec[2]) / area;
  motion.record_peak(stress);
}

/* ---------------------------------------------------------------------- */

double FixSPHFracPull::cross_section() const
{
  int axis = 0;
  for (int k = 0; k < 3; k++)
    if (fabs(nvec[k]) > 0.0) axis = k;
  const double *prd = domain->prd;
  if (domain->dimension == 2) return (axis == 0) ? prd[1] : prd[0];    // unit thickness
  if (axis == 0) return prd[1] * prd[2];
  if (axis == 1) return prd[0] * prd[2];
  return prd[0] * prd[1];
}

/* ----------------------------------------------------------------------
   1-3 reaction force, 4 reaction along n, 5 nominal stress,
   6 grip displacement along n, 7 cross-section area, 8 peak nominal stress so far,
   9 time since the fix was defined (kept across restarts),
   10 work done by the grip on the system since the fix was defined (not kept across restarts)
------------------------------------------------------------------------- */

double FixSPHFracPull::compute_vector(int n)
{
  const double rn = -(fall[0] * nvec[0] + fall[1] * nvec[1] + fall[2] * nvec[2]);
  switch (n) {
    case 0:
    case 1:
    case 2:
      return -fall[n];
    case 3:
      return rn;
    case 4:
      return rn / area;
    case 5:
      return motion.disp;
    case 6:
      return area;
    case 7:
      return motion.peak;
    case 8:
      return motion.elapsed;
    case 9:
      return work;
    default:
      return 0.0;
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHFracPull::write_restart(FILE *fp)
{
  double list[5] = {(double) motion.step0, motion.disp, area, motion.peak, motion.elapsed};
  int size = 5 * sizeof(double);
  if (comm->me == 0) {
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 5, fp);
  }
}

void FixSPHFracPull::restart(char *buf)
{
  double *list = (double *) buf;
  motion.step0 = (bigint) list[0];
  motion.disp = list[1];
  area = list[2];
  motion.peak = list[3];
  motion.elapsed = list[4];
}
