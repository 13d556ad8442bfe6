/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac, input and stability checks

   - init:        kappa values are 0 or 1; a start with no intact particle
                  (a data file without its Kappa section, kappa never set) is an error
   - first setup: the particles have neighbours within the support 2h; the
                  particle mass agrees with rho0 * spacing^dim (not for a state
                  restored from a restart file: checked when its run began)
   - every step:  kinetic + elastic energy stay below ENERGY_BLOWUP_FACTOR times the
                  energy put in (work of the sphfrac/pull grips, energy at the
                  run start): a numerical blow-up stops with its own message
                  instead of looking like material failure
------------------------------------------------------------------------- */

#include "pair_sphfrac.h"

#include "fix_sphfrac_fluid.h"

#include "fix_sphfrac_platen.h"
#include "fix_sphfrac_pull.h"
#include "sphfrac_checks.h"
#include "sphfrac_physics.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "modify.h"
#include "neigh_list.h"
#include "update.h"

#include <climits>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace SPHFRAC_NS;

/* ----------------------------------------------------------------------
   kappa values, intact particles at the start; called from init_style()
------------------------------------------------------------------------- */

void PairSPHFrac::check_atoms()
{
  const int nlocal = atom->nlocal;
  const int *type = atom->type;
  const int *mode = atom->ivector[idx_mode];
  const int *kappa = (idx_kappa >= 0) ? atom->ivector[idx_kappa] : nullptr;

  if (kappa) {
    int nbad = 0, first = INT_MAX;
    for (int i = 0; i < nlocal; i++)
      if (!kappa_valid(kappa[i])) {
        nbad++;
        if ((int) atom->tag[i] < first) first = (int) atom->tag[i];
      }
    int nbad_all, first_all;
    MPI_Allreduce(&nbad, &nbad_all, 1, MPI_INT, MPI_SUM, world);
    if (nbad_all) {
      MPI_Allreduce(&first, &first_all, 1, MPI_INT, MPI_MIN, world);
      int val = INT_MIN, val_all;
      for (int i = 0; i < nlocal; i++)
        if ((int) atom->tag[i] == first_all) val = kappa[i];
      MPI_Allreduce(&val, &val_all, 1, MPI_INT, MPI_MAX, world);
      error->all(FLERR, "pair sphfrac: i_kappa must be 1 (intact) or 0 (fissure/failed), but {} atom(s) have "
                 "other values (atom {}: kappa = {}); check the Kappa section of the data file",
                 nbad_all, first_all, val_all);
    }
  }

  // atoms without a state yet: is any of them (or any atom with a state) intact?
  int counts[2] = {0, 0}, all[2];
  for (int i = 0; i < nlocal; i++) {
    if (mode[i] == MODE_INTACT) counts[1]++;
    if (mode[i] != MODE_UNSET) continue;
    counts[0]++;
    if (!prefailed[type[i]] && !(kappa && kappa[i] == 0)) counts[1]++;
  }
  MPI_Allreduce(counts, all, 2, MPI_INT, MPI_SUM, world);
  if (all[0] > 0 && all[1] == 0)
    error->all(FLERR, "pair sphfrac: no intact particle: every one of the {} new particles has kappa = 0 or a "
               "prefailed type, so the specimen would carry no load. A data file without its Kappa section "
               "(read_data FILE fix ID NULL Kappa), or an i_kappa that was never set (set group all i_kappa 1), "
               "gives this", all[0]);
}

/* ----------------------------------------------------------------------
   neighbours within 2h and mass vs rho0 * spacing^dim, once, at the first setup
   (intact particles; the half list gives each pair once, so the nearest
   neighbour of an atom is taken over the pairs seen on its own rank)
------------------------------------------------------------------------- */

void PairSPHFrac::check_spacing()
{
  spacing_checked = 1;
  const int ntypes = atom->ntypes;
  double **x = atom->x;
  const int *type = atom->type;
  const int *mode = atom->ivector[idx_mode];
  const int nlocal = atom->nlocal;
  const double cut2 = 4.0 * h * h;

  std::vector<double> nn(nlocal, -1.0);    // squared nearest-neighbour distance, -1 = none seen
  const int inum = list->inum;
  for (int ii = 0; ii < inum; ii++) {
    const int i = list->ilist[ii];
    if (mode[i] != MODE_INTACT) continue;
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (mode[j] != MODE_INTACT) continue;
      double r2 = 0.0;
      for (int k = 0; k < dim; k++) r2 += (x[i][k] - x[j][k]) * (x[i][k] - x[j][k]);
      if (nn[i] < 0.0 || r2 < nn[i]) nn[i] = r2;
      if (j < nlocal && (nn[j] < 0.0 || r2 < nn[j])) nn[j] = r2;
    }
  }
  // per type: intact atoms, atoms without a neighbour within 2h, sum of nearest-neighbour distances
  std::vector<double> loc(3 * (ntypes + 1), 0.0), glob(3 * (ntypes + 1), 0.0);
  for (int i = 0; i < nlocal; i++) {
    if (mode[i] != MODE_INTACT) continue;
    double *c = &loc[3 * type[i]];
    c[0] += 1.0;
    if (nn[i] < 0.0 || nn[i] >= cut2) c[1] += 1.0;
    else c[2] += sqrt(nn[i]);
  }
  MPI_Allreduce(loc.data(), glob.data(), loc.size(), MPI_DOUBLE, MPI_SUM, world);
  double n = 0.0, lonely = 0.0;
  for (int t = 1; t <= ntypes; t++) {
    n += glob[3 * t];
    lonely += glob[3 * t + 1];
  }
  if (n > 1.0 && lonely > 0.5 * n)
    error->all(FLERR, "pair sphfrac: h = {:.6g} is too small: {:.0f} of {:.0f} intact particles have no neighbour "
               "within the support radius 2h = {:.6g} (particle spacing from the mass: {:.6g}); use h of about "
               "1.2 times the spacing", h, lonely, n, 2.0 * h, dp[1]);
  for (int t = 1; t <= ntypes; t++) {
    const double nt = glob[3 * t] - glob[3 * t + 1];
    if (nt < 1.0 || !setflag[t][t]) continue;
    const double spacing = glob[3 * t + 2] / nt;
    const double ratio = mass_ratio(atom->mass[t], rho0[t], spacing, dim);
    if (!mass_consistent(ratio))
      error->all(FLERR, "pair sphfrac: type {}: the mass {:.6g} does not match rho0 * dx^{} = {:.6g} * {:.6g}^{} "
                 "= {:.6g} (dx = mean nearest-neighbour distance; ratio {:.3g}): either the mass is wrong (it "
                 "should be about {:.6g}) or rho0 is (it should be about {:.6g} = mass / dx^{}){}",
                 t, atom->mass[t], dim, rho0[t], spacing, dim, rho0[t] * pow(spacing, dim), ratio,
                 rho0[t] * pow(spacing, dim), atom->mass[t] / pow(spacing, dim), dim,
                 dim == 2 ? "; in 2D the mass is per unit thickness" : "");
  }
}

/* ----------------------------------------------------------------------
   kinetic energy against the energy put in; the reference is taken at the
   setup of every run, the check runs at every step
------------------------------------------------------------------------- */

double PairSPHFrac::grip_energy(double &work) const
{
  double kin = 0.0;
  work = 0.0;
  for (auto *f : pulls) {
    work += f->work_done();
    kin += f->grip_kinetic();
  }
  for (auto *f : platens) work += f->work_done();
  if (fluid) work += fluid->work_done();
  return kin;
}

// kinetic energy, elastic energy and mass of the local atoms from .. to-1, added to loc
void PairSPHFrac::energy_sums(int from, int to, double loc[3])
{
  double **v = atom->v;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int *mode = atom->ivector[idx_mode];
  const double *rho = atom->dvector[idx_rho];
  const double *sp[6];
  for (int k = 0; k < 6; k++) sp[k] = atom->dvector[idx_s[k]];
  double kin = 0.0, el = 0.0, mtot = 0.0;
  for (int i = from; i < to; i++) {
    const int t = type[i];
    const double m = mass[t];
    kin += particle_kinetic_energy(m, v[i]);
    mtot += m;
    if (mode[i] == MODE_INTACT) {
      double s[6];
      for (int k = 0; k < 6; k++) s[k] = sp[k][i];
      el += particle_elastic_energy(m, rho[i], s, youngs[t], poisson[t]);
    }
  }
  loc[0] += kin;
  loc[1] += el;
  loc[2] += mtot;
}

// this rank's sums (the OpenMP style adds per-thread sums in thread order)
void PairSPHFrac::energy_local(double loc[3])
{
  if (esum_ready) {
    for (int k = 0; k < 3; k++) loc[k] = esum_pack[k];
    esum_ready = 0;
    return;
  }
  loc[0] = loc[1] = loc[2] = 0.0;
  energy_sums(0, atom->nlocal, loc);
}

void PairSPHFrac::check_energy()
{
  const int setup = update->setupflag;
  double loc[3], glob[3];    // kinetic energy, elastic energy, mass
  energy_local(loc);
  MPI_Allreduce(loc, glob, 3, MPI_DOUBLE, MPI_SUM, world);
  double work;
  const double kgrip = grip_energy(work);
  if (setup) {
    energy_ref = glob[0] + glob[1];
    work_ref = work;
    return;
  }
  // floor: all particles moving at 1e-9 of the wave speed (round-off level)
  const double floor = glob[2] * (1e-9 * cpmax) * (1e-9 * cpmax);
  const double available = energy_ref + (work - work_ref) + kgrip + floor;
  if (energy_blowup(glob[0] + glob[1], available))
    error->all(FLERR, "pair sphfrac: numerical instability at step {} (time {:.6g} s): kinetic + elastic energy "
               "{:.4g} + {:.4g} J exceed {} times the energy put in, {:.4g} J (work of the sphfrac/pull grips, "
               "sphfrac/platen platens and sphfrac/fluid pressures {:.4g} J, energy at the run start {:.4g} J): this is a blow-up, not material failure; reduce the "
               "timestep (dt = {:.4g}, stable estimate {:.4g}) or, if other fixes do work on the system, use "
               "'energycheck no'", update->ntimestep, elapsed_time(), glob[0], glob[1], ENERGY_BLOWUP_FACTOR,
               available, work - work_ref, energy_ref, update->dt, dt_stable);
}
