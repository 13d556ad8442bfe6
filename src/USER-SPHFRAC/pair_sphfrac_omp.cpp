/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac/omp

   The serial style's passes, each split over the OpenMP threads of
   LAMMPS' OPENMP package (fix omp):
     split       the half neighbour list in 2 x nthreads chunks of about
                 equal work, thread t taking chunks 2t and 2t+1 in every
                 pair loop (split_prepare, once per neighbour list)
     rate loop   half-step velocities kept, per-atom records packed and
                 the accumulators zeroed in parallel; the sums of L, M
                 and drho straight into the accumulators, the even chunks
                 first, then the odd ones, where no atom is touched by two
                 chunks that are not next to each other (atoms sorted in
                 space); otherwise into one array per thread (zeroed only
                 over the atoms its chunks touch), then reduced over atoms
                 in thread order.  Deterministic for a thread count.
     update      stress/density update and local failure check per atom;
                 the non-local failure step's per-atom parts (binning,
                 candidates, averages and localisation choices, failures)
                 through for_pieces()
     correction  correct full: the sums of M like the rate loop, the
                 inverses per atom
     force loop  records packed (with the energy check's sums and the
                 search for particles failed since the rate loop) in
                 parallel; forces into the per-thread force arrays of fix
                 omp, reduced by reduce_thr()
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
    PairSPHFrac(lmp), ThrOMP(lmp, THR_PAIR), eflag_now(0), vflag_now(0), chunk_epoch(-1), chunk_nthreads(0),
    chunk_inum(-1), chunk_ntotal(-1), direct_acc(0), acc_ranges_valid(0), esum_valid(0)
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
   the chunks of the list entries and whether the pair sums can go straight
   into acc (see pair_sphfrac_omp.h)
------------------------------------------------------------------------- */

void PairSPHFracOMP::split_prepare()
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  const int nthreads = comm->nthreads;
  const int inum = list->inum;
  if (chunk_epoch == list_epoch && chunk_nthreads == nthreads && chunk_inum == inum && chunk_ntotal == ntotal &&
      (int) chunk_ii.size() == 2 * nthreads + 1)
    return;
  chunk_epoch = list_epoch;
  chunk_nthreads = nthreads;
  chunk_inum = inum;
  chunk_ntotal = ntotal;
  acc_ranges_valid = 0;

  // the work of the entries before ii: their pairs and one per entry (pairoff[ii] + ii, which
  // grows with ii); chunk c ends where it reaches c / nchunk of the total
  const int nchunk = 2 * nthreads;
  chunk_ii.assign(nchunk + 1, inum);
  chunk_ii[0] = 0;
  const double total = (double) pairoff[inum] + inum;
  int ii = 0;
  for (int c = 1; c < nchunk; c++) {
    const double target = total * c / nchunk;
    while (ii < inum && (double) pairoff[ii] + ii < target) ii++;
    chunk_ii[c] = ii;
  }

  // the chunks in order, each atom with the first chunk that touches it: a later chunk more
  // than one past it rules the direct sums out (the rate loop and the correction sums take
  // entries of the neighbor list only)
  // (one thread: the chunks one after the other, the serial style's order)
  direct_acc = 1;
  if (nthreads < 2) return;
  touch_first.assign(ntotal, -1);
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int *_noalias first = touch_first.data();
  bool ok = true;
  for (int c = 0; c < nchunk && ok; c++) {
    auto touch = [&](int k) {
      if (k >= ntotal) return true;    // newton off: no sums into ghosts
      if (first[k] < 0) first[k] = c;
      return c - first[k] <= 1;
    };
    for (int e = chunk_ii[c]; e < chunk_ii[c + 1] && ok; e++) {
      const int i = ilist[e];
      ok = touch(i);
      const int *jlist = firstneigh[i];
      const int jnum = numneigh[i];
      for (int jj = 0; jj < jnum; jj++) ok &= touch(jlist[jj] & NEIGHMASK);
    }
  }
  direct_acc = ok ? 1 : 0;
  std::vector<int>().swap(touch_first);
}

/* ----------------------------------------------------------------------
   per-thread pair-sum accumulators (where direct_acc is 0).  acc_prepare()
   runs before the parallel region; in it, each thread gets its zeroed
   array from acc_zero_thr() and, after a barrier, adds its share of the
   atoms of all arrays into acc in thread order with acc_reduce_thr().
------------------------------------------------------------------------- */

void PairSPHFracOMP::acc_prepare()
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  const int nthreads = comm->nthreads;
  const size_t per = (size_t) acc_stride() * ntotal;
  if (nthreads > 1) acc_thr.resize(per * (nthreads - 1));
  // found by the threads in the region that follows, valid until the chunks change
  if (!acc_ranges_valid) {
    acc_lo.assign(nthreads, 0);
    acc_hi.assign(nthreads, 0);
  }
}

double *PairSPHFracOMP::acc_zero_thr(int tid)
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  if (!acc_ranges_valid) {
    // atoms of this thread's list chunks: the i and all their neighbours j
    int lo = INT_MAX, hi = 0;
    for (int ii = chunk_from(tid); ii < chunk_to(tid); ii++) {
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
  const int ntotal = force->newton_pair ? nall : nlocal;
  const int nthreads = comm->nthreads;
  rate_prepare();
  split_prepare();
  const bool direct = direct_acc;
  if (!direct) acc_prepare();

#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, nall, nthreads);
    // direct: records, half-step velocities and zeroed accumulators in one pass, as the serial
    // style; else records and half-step velocities (each thread zeroes its own array)
    if (direct) rate_pack_range(ifrom, ito, nlocal, acc, ntotal);
    else rate_pack_range(ifrom, ito, nlocal);
    pair_sums_thr(tid, direct, [this](int iifrom, int iito, double *a) { rate_range(iifrom, iito, a, true); });
  }
  if (!direct) acc_ranges_valid = 1;

  if (force->newton_pair) SPHFRAC_NS::reverse_comm_pair(comm, this);
  cache_valid = 1;
}

void PairSPHFracOMP::accumulate_pairs(const std::function<void(int, int, double *)> &pairs)
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  const int nthreads = comm->nthreads;
  split_prepare();
  const bool direct = direct_acc;
  if (!direct) acc_prepare();

#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    int from, to, tid;
    loop_setup_thr(from, to, tid, ntotal, nthreads);
    if (direct) rate_zero_range(acc, from, to);
    pair_sums_thr(tid, direct, pairs);
  }
  if (!direct) acc_ranges_valid = 1;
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
  force_prepare(false);    // bonds_stale 0 here, set by the threads
  split_prepare();
  int bad = 0;
  // the energy check follows the force loop (compute()); its per-atom sums are done here, with
  // the records where these take the atoms' velocities (not at setup)
  const bool esum = energycheck;
  const bool esum_pack = esum && v == atom->v;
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
    double *es = esum ? &esum_thr[(size_t) ESUM_STRIDE * tid] : nullptr;
    if (esum_pack) {
      force_pack_range(ifrom, ito, v, es, nlocal);
    } else {
      force_pack_range(ifrom, ito, v);
      if (esum) {
        int efrom, eto, t;
        loop_setup_thr(efrom, eto, t, nlocal, nthreads);
        energy_sums(efrom, eto, es);
      }
    }
    if (stale_bonds_in(ifrom, ito)) {
#if defined(_OPENMP)
#pragma omp atomic write
#endif
      bonds_stale = 1;
    }
    sync_threads();
    const int b = force_range(chunk_from(tid), chunk_to(tid), thr->get_f()[0], thr);
    if (b) {
#if defined(_OPENMP)
#pragma omp critical(sphfrac_omp_force)
#endif
      if (!bad || b < bad) bad = b;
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

void *PairSPHFracOMP::extract(const char *str, int &dim_out)
{
  if (strcmp(str, "omp_direct_sums") == 0) {
    dim_out = 0;
    return (void *) &direct_acc;
  }
  return PairSPHFrac::extract(str, dim_out);
}

/* ---------------------------------------------------------------------- */

double PairSPHFracOMP::memory_usage()
{
  double bytes = memory_usage_thr();
  bytes += PairSPHFrac::memory_usage();
  bytes += (double) acc_thr.capacity() * sizeof(double);
  return bytes;
}
