/* ----------------------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/fluid (see fix_sphfrac_fluid.h)

   fix ID group sphfrac/fluid pressure K P [pressure K2 P2 ...] [ramp T]
     K = fissure index, 1 = the first line of pair sphfrac's fissure file
     P = pressure (Pa, compression of the faces positive)
     T = ramp time (s): p(t) = P min(t / T, 1), t from the fix's first step
     inject K Q0 = inject at the rate Q0 (m^3/s; 2D: m^2/s per unit thickness)
       into fissure K; the cluster of K (every fissure and crack cut connected
       to it) holds one pressure from the fluid's volume balance
     modulus Kf = bulk modulus of the injected fluid (Pa, default 2.2e9)
     storage Vs = storage volume filled with the fluid at p = 0 (m^3; 2D m^2)
   global vector: p and V of each 'pressure' fissure, in order; with inject,
     then the cluster's p, V (opening), V_injected, the number of wet cracked
     particles and of wet fissures
------------------------------------------------------------------------- */

#include "fix_sphfrac_fluid.h"

#include "sphfrac_crackface.h"
#include "sphfrac_fluid_balance.h"

#include "atom.h"
#include "memory.h"

#include "comm.h"
#include "sphfrac_compat.h"
#include "error.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixSPHFracFluid::FixSPHFracFluid(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), wet(nullptr), t_ramp(0.0), t_start(-1.0), work(0.0), inject_fissure(-1), q_inject(0.0),
    k_fluid(2.2e9), v_storage(0.0), p_cluster(0.0), v_cluster(0.0), v_injected(0.0), p_ready(0), comm_which(0)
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
    } else if (strcmp(arg[iarg], "inject") == 0) {
      if (iarg + 2 >= narg)
        error->all(FLERR, "Illegal fix sphfrac/fluid inject: expected 'inject <fissure index> <rate Q0>'");
      const int k = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      q_inject = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (k < 1)
        error->all(FLERR, "Illegal fix sphfrac/fluid inject {}: the fissure index counts the lines of the "
                   "fissure file from 1", k);
      if (!(q_inject >= 0.0) || !std::isfinite(q_inject))
        error->all(FLERR, "Illegal fix sphfrac/fluid inject {} {}: the rate must be finite and >= 0", k, q_inject);
      inject_fissure = k - 1;
      iarg += 3;
    } else if (strcmp(arg[iarg], "modulus") == 0 || strcmp(arg[iarg], "storage") == 0) {
      const bool ismod = (arg[iarg][0] == 'm');
      if (iarg + 1 >= narg) error->all(FLERR, "Illegal fix sphfrac/fluid {}: expected a value", arg[iarg]);
      const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (ismod && !(v > 0.0 && std::isfinite(v)))
        error->all(FLERR, "Illegal fix sphfrac/fluid modulus {}: the bulk modulus must be finite and > 0", v);
      if (!ismod && !(v >= 0.0 && std::isfinite(v)))
        error->all(FLERR, "Illegal fix sphfrac/fluid storage {}: the storage volume must be finite and >= 0", v);
      (ismod ? k_fluid : v_storage) = v;
      iarg += 2;
    } else {
      error->all(FLERR, "Illegal fix sphfrac/fluid keyword '{}': allowed pressure, ramp, inject, modulus, storage",
                 arg[iarg]);
    }
  }
  if (named.empty() && inject_fissure < 0)
    error->all(FLERR, "Illegal fix sphfrac/fluid command: expected 'pressure <fissure> <p>' or 'inject <fissure> "
               "<Q0>'");
  for (int m : named)
    if (m == inject_fissure)
      error->all(FLERR, "Illegal fix sphfrac/fluid: fissure {} is injected into, its pressure follows the fluid "
                 "and cannot also be prescribed", m + 1);
  vector_flag = 1;
  size_vector = 2 * (int) named.size() + (injecting() ? 5 : 0);
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  if (injecting()) {
    restart_peratom = 1;
    // per-atom output: 1 for a wet cracked particle (its crack is in the injected cluster), else 0
    peratom_flag = 1;
    size_peratom_cols = 0;
    peratom_freq = 1;
    comm_forward = 1;
    comm_reverse = 1;
    FixSPHFracFluid::grow_arrays(atom->nmax);
    atom->add_callback(Atom::GROW);
    atom->add_callback(Atom::RESTART);
    for (int i = 0; i < atom->nmax; i++) wet[i] = 0.0;
  }
}

FixSPHFracFluid::~FixSPHFracFluid()
{
  if (injecting()) {
    atom->delete_callback(id, Atom::GROW);
    atom->delete_callback(id, Atom::RESTART);
  }
  memory->destroy(wet);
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
  if (inject_fissure >= nfissures)
    error->all(FLERR, "fix {} sphfrac/fluid: injected fissure {} is not in pair sphfrac's fissure file ({} "
               "fissures)", id, inject_fissure + 1, nfissures);
  if (injecting()) {
    // a restart file's marks are kept where they fit the fissures
    if ((int) fissure_wet.size() != nfissures) fissure_wet.assign(nfissures, 0);
    fissure_wet[inject_fissure] = 1;
  }
  p_now.assign(nfissures, 0.0);
  p_last.assign(nfissures, 0.0);
  volume.assign(nfissures, 0.0);
}

// the volumes of this step (summed over ranks); off setup, the work of the pressures over the last
// step (trapezoidal: the mean pressure times the change of volume)
void FixSPHFracFluid::set_volumes(const std::vector<double> &v, bool setup)
{
  // (the wet fissures' work is the cluster's, set_cluster_volume)
  if (!setup && v.size() == volume.size())
    for (size_t k = 0; k < v.size(); k++)
      if (!fissure_is_wet((int) k)) work += 0.5 * (p_last[k] + p_now[k]) * (v[k] - volume[k]);
  volume = v;
  p_last = p_now;
}

void FixSPHFracFluid::begin_step(double t, bool setup)
{
  if (t_start < 0.0) t_start = t;
  for (size_t m = 0; m < named.size(); m++)
    p_now[named[m]] = SPHFRAC_NS::ramped(target[m], t - t_start, t_ramp);
  if (!injecting()) return;
  // the pressure of a step from the opening at the end of the last one; a setup keeps the pressure
  // the last step had (a resumed or split run continues it exactly)
  if (!(setup && p_ready)) {
    v_injected = q_inject * (t - t_start);
    p_cluster = SPHFRAC_NS::fluid_pressure(v_injected, v_cluster, v_storage, k_fluid);
    p_ready = 1;
  }
  for (size_t k = 0; k < p_now.size(); k++)
    if (fissure_wet[k]) p_now[k] = p_cluster;
}

void FixSPHFracFluid::set_cluster_volume(double v, bool setup)
{
  if (!setup) work += p_cluster * (v - v_cluster);
  v_cluster = v;
}

int FixSPHFracFluid::count_wet() const
{
  int n = 0, all = 0;
  for (int i = 0; i < atom->nlocal; i++) n += (wet[i] > 0.0);
  MPI_Allreduce(&n, &all, 1, MPI_INT, MPI_SUM, world);
  return all;
}

void FixSPHFracFluid::cluster_work(int nall)
{
  touched.assign(nall, 0.0);
  near_mark.assign(nall, 0.0);
}

void FixSPHFracFluid::forward_marks(int which)
{
  comm_which = which;
  SPHFRAC_NS::forward_comm_fix(comm, this);
}

void FixSPHFracFluid::reverse_marks(int which)
{
  comm_which = which;
  SPHFRAC_NS::reverse_comm_fix(comm, this);
}

int FixSPHFracFluid::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  const double *a = (comm_which == COMM_WET) ? wet : (comm_which == COMM_TOUCHED) ? touched.data() : near_mark.data();
  for (int k = 0; k < n; k++) buf[k] = a[list[k]];
  return n;
}

void FixSPHFracFluid::unpack_forward_comm(int n, int first, double *buf)
{
  double *a = (comm_which == COMM_WET) ? wet : (comm_which == COMM_TOUCHED) ? touched.data() : near_mark.data();
  for (int k = 0; k < n; k++) a[first + k] = buf[k];
}

int FixSPHFracFluid::pack_reverse_comm(int n, int first, double *buf)
{
  const double *a = (comm_which == COMM_TOUCHED) ? touched.data() : near_mark.data();
  for (int k = 0; k < n; k++) buf[k] = a[first + k];
  return n;
}

void FixSPHFracFluid::unpack_reverse_comm(int n, int *list, double *buf)
{
  double *a = (comm_which == COMM_TOUCHED) ? touched.data() : near_mark.data();
  for (int k = 0; k < n; k++)
    if (buf[k] > a[list[k]]) a[list[k]] = buf[k];
}

double FixSPHFracFluid::memory_usage()
{
  return injecting() ? (double) atom->nmax * sizeof(double) : 0.0;
}

void FixSPHFracFluid::grow_arrays(int nmax)
{
  memory->grow(wet, nmax, "sphfrac/fluid:wet");
  vector_atom = wet;
}

void FixSPHFracFluid::copy_arrays(int i, int j, int /*delflag*/)
{
  wet[j] = wet[i];
}

int FixSPHFracFluid::pack_exchange(int i, double *buf)
{
  buf[0] = wet[i];
  return 1;
}

int FixSPHFracFluid::unpack_exchange(int nlocal, double *buf)
{
  wet[nlocal] = buf[0];
  return 1;
}

int FixSPHFracFluid::pack_restart(int i, double *buf)
{
  // the first value is the number of values of this fix, as LAMMPS' per-atom restart expects
  buf[0] = 2;
  buf[1] = wet[i];
  return 2;
}

void FixSPHFracFluid::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  wet[nlocal] = extra[nlocal][m + 1];
}

int FixSPHFracFluid::size_restart(int /*nlocal*/)
{
  return 2;
}

int FixSPHFracFluid::maxsize_restart()
{
  return 2;
}

double FixSPHFracFluid::compute_vector(int n)
{
  const int nn = 2 * (int) named.size();
  if (n >= nn) {
    switch (n - nn) {
      case 0: return p_cluster;
      case 1: return v_cluster;
      case 2: return v_injected;
      case 3: return count_wet();
      default: {
        int nf = 0;
        for (char w : fissure_wet) nf += (w != 0);
        return nf;
      }
    }
  }
  const int k = named[n / 2];
  return (n % 2 == 0) ? pressure_of(k) : volume_of(k);
}

// the start of the ramp, so that a resumed run continues it; with injection also the cluster's
// pressure, opening and injected volume and the wet fissures
void FixSPHFracFluid::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    std::vector<double> list = {t_start};
    if (injecting()) {
      list.insert(list.end(), {p_cluster, v_cluster, v_injected, (double) p_ready, work,
                               (double) fissure_wet.size()});
      for (char w : fissure_wet) list.push_back(w);
    }
    const int size = (int) (list.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list.data(), sizeof(double), list.size(), fp);
  }
}

void FixSPHFracFluid::restart(char *buf)
{
  const double *d = (const double *) buf;
  t_start = d[0];
  if (!injecting()) return;
  p_cluster = d[1];
  v_cluster = d[2];
  v_injected = d[3];
  p_ready = (int) d[4];
  work = d[5];
  fissure_wet.assign((size_t) d[6], 0);
  for (size_t k = 0; k < fissure_wet.size(); k++) fissure_wet[k] = (char) d[7 + k];
}
