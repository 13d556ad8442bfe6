/* ----------------------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/platen

   fix ID group sphfrac/platen K plane px py pz nx ny nz [keyword value ...]
   fix ID group sphfrac/platen K cylinder cx cy cz R [keyword value ...]
     keywords: move vx vy vz, ramp T, offset d, damp zeta

   A rigid platen acting on the group atoms by a compression-only penalty
   contact: an atom closer than 'offset' to the platen surface is pushed out
   along the surface normal with K * overlap (+ a dashpot of the fraction
   zeta of critical damping, never pulling).  The platen moves with the
   ramped velocity (vx,vy,vz).  'plane' is the half-space behind a face
   through (px,py,pz) with the unit normal (nx,ny,nz) pointing into the
   specimen; 'cylinder' a roller of radius R with its axis along z through
   (cx,cy) (a disc in 2D).  Global vector: force on the atoms, load, travel,
   peak load, atoms in contact, contact width, elapsed time, work.
   At its first setup (not after read_restart) the fix refuses a platen that
   starts inside the specimen.
------------------------------------------------------------------------- */

#include "fix_sphfrac_platen.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;
using SPHFRAC_NS::contact_damping;
using SPHFRAC_NS::contact_force;
using SPHFRAC_NS::contact_omega_dt;

static const char SYNTAX[] = "expected 'fix ID group sphfrac/platen K plane px py pz nx ny nz [keyword value ...]' "
                             "or 'fix ID group sphfrac/platen K cylinder cx cy cz R [keyword value ...]'";

// largest omega dt = sqrt(K/m) dt allowed for the lightest atom of the group
static constexpr double OMEGA_DT_MAX = 1.0;
// overlap allowed at the start, as a fraction of the contact distance 'offset' (the penetration
// under the peak load of a test is about 1e-3 spacings, 2e-3 offsets), plus the round-off of the
// coordinates (relative to the box size)
static constexpr double START_OVERLAP_TOL = 1e-3;
static constexpr double START_OVERLAP_ROUNDOFF = 1e-12;

/* ---------------------------------------------------------------------- */

FixSPHFracPlaten::FixSPHFracPlaten(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), shape(Shape::PLANE), kn(0.0), zeta(0.0), offset(0.0), radius(0.0), speed(0.0), width(0.0),
    work(0.0), work_last(0.0), work_step(-1), overlap_checked(0)
{
  if (narg < 5) error->all(FLERR, "Illegal fix sphfrac/platen command: {}", SYNTAX);
  if (domain->box_exist == 0) error->all(FLERR, "fix sphfrac/platen needs a simulation box");
  const int dim = domain->dimension;

  kn = utils::numeric(FLERR, arg[3], false, lmp);
  if (!(kn > 0.0)) error->all(FLERR, "Illegal fix sphfrac/platen stiffness K = {}: must be > 0", kn);

  int iarg;
  for (int k = 0; k < 3; k++) pos[k] = normal[k] = vel[k] = 0.0;
  if (strcmp(arg[4], "plane") == 0) {
    shape = Shape::PLANE;
    if (narg < 11) error->all(FLERR, "Illegal fix sphfrac/platen plane: needs px py pz nx ny nz; {}", SYNTAX);
    for (int k = 0; k < 3; k++) {
      pos[k] = utils::numeric(FLERR, arg[5 + k], false, lmp);
      normal[k] = utils::numeric(FLERR, arg[8 + k], false, lmp);
    }
    const double len = sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    if (!(len > 0.0)) error->all(FLERR, "Illegal fix sphfrac/platen plane: the normal (nx,ny,nz) must not be zero");
    if (dim == 2 && normal[2] != 0.0)
      error->all(FLERR, "Illegal fix sphfrac/platen plane: nz must be 0 for dimension 2");
    for (int k = 0; k < 3; k++) normal[k] /= len;
    iarg = 11;
  } else if (strcmp(arg[4], "cylinder") == 0) {
    shape = Shape::CYLINDER;
    if (narg < 9) error->all(FLERR, "Illegal fix sphfrac/platen cylinder: needs cx cy cz R; {}", SYNTAX);
    for (int k = 0; k < 3; k++) pos[k] = utils::numeric(FLERR, arg[5 + k], false, lmp);
    radius = utils::numeric(FLERR, arg[8], false, lmp);
    if (!(radius > 0.0)) error->all(FLERR, "Illegal fix sphfrac/platen cylinder radius R = {}: must be > 0", radius);
    iarg = 9;
  } else {
    error->all(FLERR, "Illegal fix sphfrac/platen shape '{}': allowed plane, cylinder", arg[4]);
  }

  while (iarg < narg) {
    if (strcmp(arg[iarg], "move") == 0) {
      if (iarg + 3 >= narg) error->all(FLERR, "Illegal fix sphfrac/platen move: needs vx vy vz");
      for (int k = 0; k < 3; k++) vel[k] = utils::numeric(FLERR, arg[iarg + 1 + k], false, lmp);
      if (dim == 2 && vel[2] != 0.0) error->all(FLERR, "Illegal fix sphfrac/platen move: vz must be 0 for dimension 2");
      iarg += 4;
    } else if (strcmp(arg[iarg], "ramp") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "Illegal fix sphfrac/platen ramp: needs a time value");
      motion.ramp = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (motion.ramp < 0.0)
        error->all(FLERR, "Illegal fix sphfrac/platen ramp {}: the ramp time must be >= 0", motion.ramp);
      iarg += 2;
    } else if (strcmp(arg[iarg], "offset") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "Illegal fix sphfrac/platen offset: needs a distance");
      offset = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (offset < 0.0) error->all(FLERR, "Illegal fix sphfrac/platen offset {}: must be >= 0", offset);
      iarg += 2;
    } else if (strcmp(arg[iarg], "damp") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "Illegal fix sphfrac/platen damp: needs a value");
      zeta = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (zeta < 0.0 || zeta > 1.0)
        error->all(FLERR, "Illegal fix sphfrac/platen damp {}: allowed 0 <= zeta <= 1 (fraction of critical)", zeta);
      iarg += 2;
    } else {
      error->all(FLERR, "Illegal fix sphfrac/platen keyword '{}': allowed move, ramp, offset, damp", arg[iarg]);
    }
  }
  if (group->count(igroup) == 0)
    error->all(FLERR, "fix sphfrac/platen: group '{}' has no atoms", group->names[igroup]);

  speed = sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2]);
  motion.step0 = update->ntimestep;
  for (int k = 0; k < 4; k++) ftot[k] = 0.0;

  vector_flag = 1;
  size_vector = 10;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  dynamic_group_allow = 1;
}

/* ---------------------------------------------------------------------- */

int FixSPHFracPlaten::setmask()
{
  return POST_FORCE | END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

double FixSPHFracPlaten::atom_mass(int i) const
{
  return atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
}

void FixSPHFracPlaten::init()
{
  if (group->count(igroup) == 0)
    error->all(FLERR, "fix sphfrac/platen: group '{}' has no atoms", group->names[igroup]);
  // the penalty spring on the lightest atom must be resolved by the time step
  double mmin = 1e300, all;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) mmin = std::min(mmin, atom_mass(i));
  MPI_Allreduce(&mmin, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  const double wdt = contact_omega_dt(kn, all, update->dt);
  if (!(wdt <= OMEGA_DT_MAX))
    error->all(FLERR, "fix sphfrac/platen: stiffness K = {} with atom mass {} and time step {} gives "
               "omega*dt = {:.3g} > {} (unstable contact); use K <= {:.6g} or a smaller time step",
               kn, all, update->dt, wdt, OMEGA_DT_MAX, OMEGA_DT_MAX * OMEGA_DT_MAX * all / (update->dt * update->dt));
}

/* ---------------------------------------------------------------------- */

void FixSPHFracPlaten::setup(int vflag)
{
  if (!overlap_checked) check_initial_overlap();
  post_force(vflag);
}

/* ----------------------------------------------------------------------
   a platen that starts inside the specimen (atoms of the group closer than
   'offset' to its surface by more than a small tolerance) would throw them
   out with K * overlap at the first step: refused at the first setup, with
   where the face is and where the specimen surface it faces is
------------------------------------------------------------------------- */

void FixSPHFracPlaten::check_initial_overlap()
{
  overlap_checked = 1;
  const double size = std::max(domain->xprd, std::max(domain->yprd, domain->zprd));
  const double tol = START_OVERLAP_TOL * offset + START_OVERLAP_ROUNDOFF * size;
  double **x = atom->x;
  const int *mask = atom->mask;
  double n[3], overlap;
  int count = 0, count_all = 0;
  struct {
    double value;
    int rank;
  } deep = {-1e300, comm->me}, deep_all;
  int ideep = -1;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (!contact(x[i], n, overlap)) continue;
    if (overlap > tol) count++;
    if (overlap > deep.value) {
      deep.value = overlap;
      ideep = i;
    }
  }
  MPI_Allreduce(&count, &count_all, 1, MPI_INT, MPI_SUM, world);
  if (count_all == 0) return;
  MPI_Allreduce(&deep, &deep_all, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  double xd[4] = {0.0, 0.0, 0.0, 0.0};    // deepest atom: position, ID
  if (comm->me == deep_all.rank && ideep >= 0) {
    for (int k = 0; k < 3; k++) xd[k] = x[ideep][k];
    xd[3] = (double) atom->tag[ideep];
  }
  MPI_Bcast(xd, 4, MPI_DOUBLE, deep_all.rank, world);
  const double depth = deep_all.value;
  const std::string atoms = fmt::format("{} atom(s) of group '{}' lie closer than the contact distance offset = "
                                        "{:.6g} to its surface, the deepest (atom {:.0f} at ({:.6g}, {:.6g}, "
                                        "{:.6g})) by {:.6g} (allowed at the start: {:.3g})",
                                        count_all, group->names[igroup], offset, xd[3], xd[0], xd[1], xd[2], depth,
                                        tol);
  if (shape == Shape::PLANE) {
    // the face where the deepest atom would just touch it: moved back along the normal by the depth
    double s[3];
    for (int k = 0; k < 3; k++) s[k] = pos[k] - depth * normal[k];
    error->all(FLERR, "fix sphfrac/platen {}: the platen face starts inside the specimen: {}. The face passes "
               "through ({:.6g}, {:.6g}, {:.6g}) with the normal ({:.6g}, {:.6g}, {:.6g}) into the specimen; the "
               "specimen surface it faces (outermost atom + offset) is {:.6g} behind it, through ({:.6g}, {:.6g}, "
               "{:.6g}): put the face there or further out, so that the platen starts touching without "
               "overlap", id, atoms, pos[0], pos[1], pos[2], normal[0], normal[1], normal[2], depth, s[0], s[1],
               s[2]);
  }
  const double r = radius + offset - depth;    // distance of the deepest atom from the axis
  error->all(FLERR, "fix sphfrac/platen {}: the roller starts inside the specimen: {}. The roller surface is "
             "{:.6g} from the axis through ({:.6g}, {:.6g}); the specimen surface (nearest atom - offset) is "
             "{:.6g} from it: use a radius <= {:.6g} or move the axis away from the specimen, so that the roller "
             "starts touching without overlap", id, atoms, radius, pos[0], pos[1], r - offset, r - offset);
}

/* ----------------------------------------------------------------------
   contact of an atom at x: returns 1 and the unit push direction n and the
   overlap if it is within 'offset' of the platen surface (or inside it)
------------------------------------------------------------------------- */

int FixSPHFracPlaten::contact(const double *x, double *n, double &overlap) const
{
  if (shape == Shape::PLANE) {
    const double gap = (x[0] - pos[0]) * normal[0] + (x[1] - pos[1]) * normal[1] + (x[2] - pos[2]) * normal[2];
    overlap = offset - gap;
    for (int k = 0; k < 3; k++) n[k] = normal[k];
  } else {
    const double dx = x[0] - pos[0], dy = x[1] - pos[1];
    const double r = sqrt(dx * dx + dy * dy);
    if (r == 0.0) return 0;    // on the axis: no direction to push in
    overlap = radius + offset - r;
    n[0] = dx / r;
    n[1] = dy / r;
    n[2] = 0.0;
  }
  return overlap > 0.0;
}

/* ---------------------------------------------------------------------- */

void FixSPHFracPlaten::post_force(int /*vflag*/)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  // the platen moved during this step with the speed imposed at the previous one
  if (!update->setupflag) {
    const double fprev = motion.factor(update->ntimestep - 1, update->dt);
    for (int k = 0; k < 3; k++) pos[k] += update->dt * vel[k] * fprev;
    motion.advance(update->ntimestep, update->dt, speed);
  }
  const double fac = motion.factor(update->ntimestep, update->dt);
  double vp[3];
  for (int k = 0; k < 3; k++) vp[k] = fac * vel[k];

  double sum[4] = {0.0, 0.0, 0.0, 0.0};
  double n[3], overlap;
  cidx.clear();
  cforce.clear();
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (!contact(x[i], n, overlap)) continue;
    // closing speed: the atom moving into the platen relative to the platen
    const double closing = -((v[i][0] - vp[0]) * n[0] + (v[i][1] - vp[1]) * n[1] + (v[i][2] - vp[2]) * n[2]);
    const double c = (zeta > 0.0) ? contact_damping(zeta, kn, atom_mass(i)) : 0.0;
    const double fn = contact_force(overlap, kn, c, closing);
    cidx.push_back(i);
    for (int k = 0; k < 3; k++) {
      f[i][k] += fn * n[k];
      sum[k] += fn * n[k];
      cforce.push_back(fn * n[k]);
    }
    sum[3] += 1.0;
  }
  MPI_Allreduce(sum, ftot, 4, MPI_DOUBLE, MPI_SUM, world);
  // work = integral of F.v dt by the trapezoidal rule over the steps, sampled at the end of each
  // step (end_of_step()); the first sample of a run, here at its setup, has the weight 1/2 (unless
  // the last run ended at this step and took it)
  if (update->setupflag && work_step != update->ntimestep) {
    work_last = update->dt * contact_power();
    work += 0.5 * work_last;
    work_step = update->ntimestep;
  }

  // contact width: extent of the atoms in contact along the in-plane tangent of the face
  // (for a roller: perpendicular to the total force)
  double t[3] = {0.0, 0.0, 0.0};
  const double *dir = (shape == Shape::PLANE) ? normal : ftot;
  const double dlen = sqrt(dir[0] * dir[0] + dir[1] * dir[1]);
  if (dlen > 0.0) {
    t[0] = -dir[1] / dlen;
    t[1] = dir[0] / dlen;
  } else {
    t[0] = 1.0;
  }
  double ext[2] = {-1e300, -1e300}, extall[2];    // max of s and of -s
  if (ftot[3] > 0.0) {
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      if (!contact(x[i], n, overlap)) continue;
      const double s = x[i][0] * t[0] + x[i][1] * t[1] + x[i][2] * t[2];
      ext[0] = std::max(ext[0], s);
      ext[1] = std::max(ext[1], -s);
    }
    MPI_Allreduce(ext, extall, 2, MPI_DOUBLE, MPI_MAX, world);
    width = extall[0] + extall[1];
  } else {
    width = 0.0;
  }
  motion.record_peak(compute_vector(3));
}

/* ----------------------------------------------------------------------
   power of this step's contact forces: sum of F.v over the atoms in contact,
   v their velocity at the end of the step.  Taken at end_of_step(), after
   every fix has applied its forces and the integrator its second half-step:
   at post_force the fixes after this one (another platen on the same atoms,
   a grip that holds them) have not acted yet.  With fix nve, dt F_n.v_n =
   F_n.(dx_n + dx_{n+1}) / 2, dx the displacements of the steps before and
   after: the sum is the trapezoidal rule of the work along the trajectory.
------------------------------------------------------------------------- */

double FixSPHFracPlaten::contact_power() const
{
  double **v = atom->v;
  double power = 0.0, power_all = 0.0;
  for (size_t c = 0; c < cidx.size(); c++)
    for (int k = 0; k < 3; k++) power += cforce[3 * c + k] * v[cidx[c]][k];
  MPI_Allreduce(&power, &power_all, 1, MPI_DOUBLE, MPI_SUM, world);
  return power_all;
}

void FixSPHFracPlaten::end_of_step()
{
  work_last = update->dt * contact_power();
  work += work_last;
  work_step = update->ntimestep;
}

/* ----------------------------------------------------------------------
   1-3 force of the platen on the atoms, 4 load (plane: force along the normal;
   cylinder: magnitude of the force), 5 travel (distance moved), 6 peak load so far,
   7 atoms in contact, 8 contact width, 9 time since the fix was defined (kept across restarts),
   10 work done on the atoms since the fix was defined (not kept across restarts)
------------------------------------------------------------------------- */

double FixSPHFracPlaten::compute_vector(int n)
{
  switch (n) {
    case 0:
    case 1:
    case 2:
      return ftot[n];
    case 3:
      if (shape == Shape::PLANE) return ftot[0] * normal[0] + ftot[1] * normal[1] + ftot[2] * normal[2];
      return sqrt(ftot[0] * ftot[0] + ftot[1] * ftot[1] + ftot[2] * ftot[2]);
    case 4:
      return motion.disp;
    case 5:
      return motion.peak;
    case 6:
      return ftot[3];
    case 7:
      return width;
    case 8:
      return motion.elapsed;
    case 9:
      return work_done();
    default:
      return 0.0;
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHFracPlaten::write_restart(FILE *fp)
{
  double list[7] = {(double) motion.step0, motion.disp, motion.peak, motion.elapsed, pos[0], pos[1], pos[2]};
  int size = 7 * sizeof(double);
  if (comm->me == 0) {
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 7, fp);
  }
}

void FixSPHFracPlaten::restart(char *buf)
{
  double *list = (double *) buf;
  motion.step0 = (bigint) list[0];
  motion.disp = list[1];
  motion.peak = list[2];
  motion.elapsed = list[3];
  for (int k = 0; k < 3; k++) pos[k] = list[4 + k];
  // a restored platen continues a contact that may carry load (atoms inside the contact distance)
  overlap_checked = 1;
}
