/* ----------------------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/insitu (see fix_sphfrac_insitu.h)

   fix ID group sphfrac/insitu keyword value ...
     sxx V, syy V, szz V, sxy V, sxz V, syz V = in-situ stress components
       (Pa, tension positive: compression is negative; unset ones are 0)
     surface auto | none | GROUP-ID = the atoms that carry the balancing forces:
       auto (default) = the atoms of the fix group within 'depth' of the
       faces of the group's bounding box (non-periodic directions only)
     depth D = auto surface depth (default: 2h of pair sphfrac)
   global vector (3): the sum of the balancing forces (x y z)
------------------------------------------------------------------------- */

#include "fix_sphfrac_insitu.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "pair.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const STRESS_WORDS[6] = {"sxx", "syy", "szz", "sxy", "sxz", "syz"};

FixSPHFracInsitu::FixSPHFracInsitu(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), surface_bit(0), surface_auto(1), depth(-1.0), balanced(0), fbal(nullptr)
{
  for (double &s : sigma0) s = 0.0;
  for (double &f : ftot) f = 0.0;
  int nset = 0;
  int iarg = 3;
  while (iarg < narg) {
    int comp = -1;
    for (int k = 0; k < 6; k++)
      if (strcmp(arg[iarg], STRESS_WORDS[k]) == 0) comp = k;
    if (iarg + 1 >= narg)
      error->all(FLERR, "Illegal fix sphfrac/insitu {}: expected a value after it", arg[iarg]);
    if (comp >= 0) {
      const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!std::isfinite(v)) error->all(FLERR, "Illegal fix sphfrac/insitu {} {}: must be finite", arg[iarg], v);
      if (domain->dimension == 2 && (comp == 4 || comp == 5) && v != 0.0)
        error->all(FLERR, "Illegal fix sphfrac/insitu {} {}: a 2D stress has no xz or yz shear", arg[iarg], v);
      sigma0[comp] = v;
      nset++;
    } else if (strcmp(arg[iarg], "surface") == 0) {
      if (strcmp(arg[iarg + 1], "auto") == 0) {
        surface_auto = 1;
        surface_bit = 0;
      } else if (strcmp(arg[iarg + 1], "none") == 0) {
        surface_auto = 0;
        surface_bit = 0;
      } else {
        const int ig = group->find(arg[iarg + 1]);
        if (ig < 0)
          error->all(FLERR, "Illegal fix sphfrac/insitu surface {}: no such group (or 'auto', 'none')", arg[iarg + 1]);
        surface_auto = 0;
        surface_bit = group->bitmask[ig];
      }
    } else if (strcmp(arg[iarg], "depth") == 0) {
      depth = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(depth > 0.0)) error->all(FLERR, "Illegal fix sphfrac/insitu depth {}: must be > 0", depth);
    } else {
      error->all(FLERR, "Illegal fix sphfrac/insitu keyword '{}': allowed sxx syy szz sxy sxz syz surface depth",
                 arg[iarg]);
    }
    iarg += 2;
  }
  if (nset == 0)
    error->all(FLERR, "Illegal fix sphfrac/insitu command: expected at least one stress component (sxx V ...)");
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 1;
  restart_global = 1;
  restart_peratom = 1;
  FixSPHFracInsitu::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; i++)
    for (int k = 0; k < 3; k++) fbal[i][k] = 0.0;
}

FixSPHFracInsitu::~FixSPHFracInsitu()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(fbal);
}

int FixSPHFracInsitu::setmask()
{
  return POST_FORCE;
}

void FixSPHFracInsitu::init()
{
  if (!force->pair || !force->pair_match("^sphfrac", 0))
    error->all(FLERR, "fix {} sphfrac/insitu needs pair_style sphfrac (it sets the pair style's initial stress)", id);
  if (depth < 0.0) {
    int dim = 0;
    const double *h = (const double *) force->pair->extract("h", dim);
    if (!h) error->all(FLERR, "fix {} sphfrac/insitu: the pair style does not report its smoothing length h", id);
    depth = 2.0 * (*h);
  }
}

bool FixSPHFracInsitu::initial_stress(int i, double *s) const
{
  if (!(atom->mask[i] & groupbit)) return false;
  for (int k = 0; k < 6; k++) s[k] = sigma0[k];
  return true;
}

bool FixSPHFracInsitu::in_surface(int i, const double *lo, const double *hi) const
{
  if (!surface_auto) return (atom->mask[i] & surface_bit) != 0;
  if (!(atom->mask[i] & groupbit)) return false;
  const double *x = atom->x[i];
  for (int k = 0; k < domain->dimension; k++) {
    if (domain->periodicity[k]) continue;
    if (x[k] - lo[k] < depth || hi[k] - x[k] < depth) return true;
  }
  return false;
}

// at the first setup the force of the pair style on the atoms at rest under sigma_0 is what the
// balancing forces cancel (the other fixes that add forces come after this one or add none at rest)
void FixSPHFracInsitu::setup(int vflag)
{
  if (!balanced) {
    double minmax[6];
    group->bounds(igroup, minmax);
    const double lo[3] = {minmax[0], minmax[2], minmax[4]}, hi[3] = {minmax[1], minmax[3], minmax[5]};
    double **f = atom->f;
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal; i++) {
      const bool on = in_surface(i, lo, hi);
      for (int k = 0; k < 3; k++) fbal[i][k] = on ? -f[i][k] : 0.0;
      if (domain->dimension == 2) fbal[i][2] = 0.0;
    }
    balanced = 1;
  }
  post_force(vflag);
}

void FixSPHFracInsitu::post_force(int /*vflag*/)
{
  double **f = atom->f;
  const int nlocal = atom->nlocal;
  double sum[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < nlocal; i++)
    for (int k = 0; k < 3; k++) {
      f[i][k] += fbal[i][k];
      sum[k] += fbal[i][k];
    }
  MPI_Allreduce(sum, ftot, 3, MPI_DOUBLE, MPI_SUM, world);
}

double FixSPHFracInsitu::compute_vector(int n)
{
  return ftot[n];
}

// whether the balancing forces were measured: a resumed run keeps them (per atom) and does not
// measure again in a deformed state
void FixSPHFracInsitu::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    const int size = sizeof(double);
    const double b = balanced;
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(&b, sizeof(double), 1, fp);
  }
}

void FixSPHFracInsitu::restart(char *buf)
{
  double b;
  memcpy(&b, buf, sizeof(double));
  balanced = (b != 0.0);
}

double FixSPHFracInsitu::memory_usage()
{
  return 3.0 * atom->nmax * sizeof(double);
}

void FixSPHFracInsitu::grow_arrays(int nmax)
{
  memory->grow(fbal, nmax, 3, "sphfrac/insitu:fbal");
}

void FixSPHFracInsitu::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int k = 0; k < 3; k++) fbal[j][k] = fbal[i][k];
}

int FixSPHFracInsitu::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < 3; k++) buf[k] = fbal[i][k];
  return 3;
}

int FixSPHFracInsitu::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < 3; k++) fbal[nlocal][k] = buf[k];
  return 3;
}

int FixSPHFracInsitu::pack_restart(int i, double *buf)
{
  // the first value is the number of values of this fix, as LAMMPS' per-atom restart expects
  buf[0] = 4;
  for (int k = 0; k < 3; k++) buf[1 + k] = fbal[i][k];
  return 4;
}

void FixSPHFracInsitu::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < 3; k++) fbal[nlocal][k] = extra[nlocal][m++];
}

int FixSPHFracInsitu::size_restart(int /*nlocal*/)
{
  return 4;
}

int FixSPHFracInsitu::maxsize_restart()
{
  return 4;
}
