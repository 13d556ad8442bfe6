/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac/omp

   The serial style's passes, each split over the OpenMP threads of
   LAMMPS' OPENMP package (fix omp):
     rate loop   half-step velocities kept and per-atom records packed in
                 parallel; the half neighbour list in one fixed chunk per
                 thread; the sums of L, M and drho into one array per
                 thread (zeroed only over the atoms its chunk touches),
                 then reduced over atoms in thread order (deterministic
                 for a thread count)
     update      stress/density update and local failure check per atom;
                 the non-local failure step's per-atom parts (binning,
                 candidates, averages and localisation choices, failures)
                 through for_pieces()
     correction  correct full: the sums of M like the rate loop, the
                 inverses per atom
     force loop  records packed in parallel; forces into the per-thread
                 force arrays of fix omp, reduced by reduce_thr(); the
                 sums of the energy check per thread in the same region
   MPI communication stays on one thread.
------------------------------------------------------------------------- */

#include "pair_sphfrac_omp.h"

#include "sphfrac_compat.h"

#include "atom.h"
#include "comm.h"
#include "force.h"
#include "neigh_list.h"
#include "suffix.h"

#include <climits>
#include <cstring>

#if defined(_OPENMP)
#include <omp.h>
#endif

using namespace LAMMPS_NS;

namespace {
// doubles per thread of the energy sums (3 used; a cache line each, no false sharing)
constexpr int ESUM_STRIDE = 8;
}    // namespace

/* ---------------------------------------------------------------------- */

PairSPHFracOMP::PairSPHFracOMP(LAMMPS *lmp) :
    PairSPHFrac(lmp), ThrOMP(lmp, THR_PAIR), eflag_now(0), vflag_now(0), acc_epoch(-1), acc_nthreads(0),
    acc_inum(-1), acc_ntotal(-1), acc_ranges_valid(0), esum_valid(0)
{
  suffix_flag |= Suffix::OMP;
  respa_enable = 0;
}

/* ---------------------------------------------------------------------- */

void PairSPHFracOMP::compute(int eflag, int vflag)
{
  eflag_now = eflag;
  vflag_now = vflag;
  PairSPHFrac::compute(eflag, vflag);
}

/* ----------------------------------------------------------------------
   per-atom work on the threads: thread t runs f on its fixed chunk
------------------------------------------------------------------------- */

int PairSPHFracOMP::work_pieces() const
{
  return comm->nthreads;
}

void PairSPHFracOMP::for_pieces(int n, const std::function<void(int, int, int)> &f)
{
  const int nthreads = comm->nthreads;
  if (nthreads < 2) {
    f(0, n, 0);
    return;
  }
#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    int from, to, tid;
    loop_setup_thr(from, to, tid, n, nthreads);
    f(from, to, tid);
  }
}

/* ----------------------------------------------------------------------
   per-thread pair-sum accumulators.  acc_prepare() runs before the parallel
   region; in it, each thread gets its zeroed array from acc_zero_thr() and,
   after a barrier, adds its share of the atoms of all arrays into acc in
   thread order with acc_reduce_thr().
------------------------------------------------------------------------- */

void PairSPHFracOMP::acc_prepare()
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  const int nthreads = comm->nthreads;
  const size_t per = (size_t) acc_stride() * ntotal;
  if (nthreads > 1) acc_thr.resize(per * (nthreads - 1));
  acc_ranges_valid = (acc_epoch == list_epoch && acc_nthreads == nthreads && acc_inum == list->inum &&
                      acc_ntotal == ntotal && (int) acc_lo.size() == nthreads);
  if (!acc_ranges_valid) {
    // found by the threads in this region, valid until the neighbor list changes
    acc_lo.assign(nthreads, 0);
    acc_hi.assign(nthreads, 0);
    acc_epoch = list_epoch;
    acc_nthreads = nthreads;
    acc_inum = list->inum;
    acc_ntotal = ntotal;
  }
}

double *PairSPHFracOMP::acc_zero_thr(int tid)
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  const int nthreads = comm->nthreads;
  if (!acc_ranges_valid) {
    // atoms of this thread's list chunk: the i and all their neighbours j
    int iifrom, iito, t;
    loop_setup_thr(iifrom, iito, t, list->inum, nthreads);
    int lo = INT_MAX, hi = 0;
    for (int ii = iifrom; ii < iito; ii++) {
      const int i = list->ilist[ii];
      lo = MIN(lo, i);
      hi = MAX(hi, i + 1);
      const int *jlist = list->firstneigh[i];
      const int jnum = list->numneigh[i];
      for (int jj = 0; jj < jnum; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        lo = MIN(lo, j);
        hi = MAX(hi, j + 1);
      }
    }
    hi = MIN(hi, ntotal);    // newton off: no sums into ghosts
    if (lo >= hi) lo = hi = 0;
    acc_lo[tid] = lo;
    acc_hi[tid] = hi;
  }
  double *a = (tid == 0) ? acc : acc_thr.data() + (size_t) acc_stride() * ntotal * (tid - 1);
  rate_zero_range(a, acc_lo[tid], acc_hi[tid]);
  return a;
}

void PairSPHFracOMP::acc_reduce_thr(int tid)
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  const int nthreads = comm->nthreads;
  const size_t st = acc_stride();
  // atoms with work: those outside thread 0's range and those also summed by another thread, all
  // in [0, lo0) and [wlo, ntotal); these are split evenly over the threads (the result of an atom
  // does not depend on which thread adds it)
  const int lo0 = acc_lo[0], hi0 = acc_hi[0];
  int wlo = hi0;
  for (int t = 1; t < nthreads; t++)
    if (acc_hi[t] > acc_lo[t]) wlo = MIN(wlo, acc_lo[t]);
  wlo = MAX(wlo, lo0);
  const int nwork = lo0 + (ntotal - wlo);
  int from, to, t;
  loop_setup_thr(from, to, t, nwork, nthreads);
  (void) tid;
  for (int w = from; w < to; w++) {
    const int k = (w < lo0) ? w : wlo + (w - lo0);
    double *_noalias dst = acc + st * k;
    // acc[k] = thread 0's sum (acc itself, where it summed) + the other threads' sums, in thread
    // order; the first term copied
    bool have = (k >= lo0 && k < hi0);
    for (int t2 = 1; t2 < nthreads; t2++) {
      if (k < acc_lo[t2] || k >= acc_hi[t2]) continue;
      const double *_noalias src = acc_thr.data() + st * ((size_t) ntotal * (t2 - 1) + k);
      if (have)
        for (size_t q = 0; q < st; q++) dst[q] += src[q];
      else
        for (size_t q = 0; q < st; q++) dst[q] = src[q];
      have = true;
    }
    if (!have)
      for (size_t q = 0; q < st; q++) dst[q] = 0.0;
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHFracOMP::run_rate()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int nthreads = comm->nthreads;
  const int inum = list->inum;
  rate_prepare();
  acc_prepare();

#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, nall, nthreads);
    rate_pack_range(ifrom, ito, MIN(ito, nlocal));    // with the half-step velocities
    double *a = acc_zero_thr(tid);
    sync_threads();
    loop_setup_thr(ifrom, ito, tid, inum, nthreads);
    rate_range(ifrom, ito, a, true);
    sync_threads();
    acc_reduce_thr(tid);
  }

  if (force->newton_pair) SPHFRAC_NS::reverse_comm_pair(comm, this);
  cache_valid = 1;
}

void PairSPHFracOMP::accumulate_pairs(const std::function<void(int, int, double *)> &pairs)
{
  const int nthreads = comm->nthreads;
  const int inum = list->inum;
  acc_prepare();

#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, inum, nthreads);
    double *a = acc_zero_thr(tid);
    sync_threads();
    pairs(ifrom, ito, a);
    sync_threads();
    acc_reduce_thr(tid);
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHFracOMP::run_update()
{
  const int nlocal = atom->nlocal;
  const int nthreads = comm->nthreads;
  update_begin();
  int bad = 0;
  double lmax_bad = 0.0;

#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, nlocal, nthreads);
    double lm = 0.0;
    const int b = update_range(ifrom, ito, lm);
    if (b) {
#if defined(_OPENMP)
#pragma omp critical(sphfrac_omp_update)
#endif
      if (!bad || b < bad) {
        bad = b;
        lmax_bad = lm;
      }
    }
  }
  if (bad) blowup_error(bad - 1, lmax_bad);
  update_finish();
}

/* ---------------------------------------------------------------------- */

void PairSPHFracOMP::run_force(double **v)
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int nthreads = comm->nthreads;
  const int inum = list->inum;
  force_prepare();
  int bad = 0;
  // the energy check follows the force loop (compute()); its per-atom sums are done here
  const bool esum = energycheck;
  esum_valid = 0;
  if (esum) esum_thr.assign((size_t) ESUM_STRIDE * nthreads, 0.0);

#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, nall, nthreads);
    ThrData *thr = fix->get_thr(tid);
    thr->timer(Timer::START);
    ev_setup_thr(eflag_now, vflag_now, nall, eatom, vatom, nullptr, thr);
    force_pack_range(ifrom, ito, v);
    sync_threads();
    loop_setup_thr(ifrom, ito, tid, inum, nthreads);
    const int b = force_range(ifrom, ito, thr->get_f()[0], thr);
    if (b) {
#if defined(_OPENMP)
#pragma omp critical(sphfrac_omp_force)
#endif
      if (!bad || b < bad) bad = b;
    }
    if (esum) {
      loop_setup_thr(ifrom, ito, tid, nlocal, nthreads);
      energy_sums(ifrom, ito, &esum_thr[(size_t) ESUM_STRIDE * tid]);
    }
    thr->timer(Timer::PAIR);
    reduce_thr(this, eflag_now, vflag_now, thr);
  }
  esum_valid = esum;
  if (bad) nonfinite_error(bad - 1);
}

// the per-thread sums of the force region, added in thread order
void PairSPHFracOMP::energy_local(double loc[3])
{
  if (!esum_valid) {
    const int n = work_pieces();
    esum_thr.assign((size_t) ESUM_STRIDE * n, 0.0);
    for_pieces(atom->nlocal,
               [this](int from, int to, int piece) { energy_sums(from, to, &esum_thr[(size_t) ESUM_STRIDE * piece]); });
  }
  esum_valid = 0;
  loc[0] = loc[1] = loc[2] = 0.0;
  const int n = (int) esum_thr.size() / ESUM_STRIDE;
  for (int t = 0; t < n; t++)
    for (int k = 0; k < 3; k++) loc[k] += esum_thr[(size_t) ESUM_STRIDE * t + k];
}

/* ---------------------------------------------------------------------- */

void PairSPHFracOMP::tally_pair(int i, int j, int nlocal, int newton, double fx, double fy, double fz, double dx,
                                double dy, double dz, void *thr)
{
  ev_tally_xyz_thr(this, i, j, nlocal, newton, 0.0, 0.0, fx, fy, fz, dx, dy, dz, static_cast<ThrData *>(thr));
}

/* ---------------------------------------------------------------------- */

double PairSPHFracOMP::memory_usage()
{
  double bytes = memory_usage_thr();
  bytes += PairSPHFrac::memory_usage();
  bytes += (double) acc_thr.capacity() * sizeof(double);
  return bytes;
}
