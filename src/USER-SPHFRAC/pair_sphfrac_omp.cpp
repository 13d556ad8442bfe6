/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac/omp

   The serial style's passes over the OpenMP threads of LAMMPS' OPENMP
   package (fix omp), one parallel region per pass, its stages shared out by
   a TeamSchedule (sphfrac_team_schedule.h): per-atom work in blocks taken by
   whichever thread is free, the pair loops in one piece per thread of the
   fixed chunks of the neighbour list, taken by the first free thread, and
   waits that spin briefly and then sleep.  A thread that is preempted or
   starts late therefore does not stall the others, and no thread burns a
   core that the thread it waits for needs.
     rate loop   records packed (blocks); the pieces, each summing L, M and
                 drho into its own array (piece 0: acc; zeroed only over the
                 atoms its chunk touches); then the arrays reduced over atoms
                 in piece order (blocks)
     update      stress/density update and local failure check (blocks);
                 the non-local failure step's per-atom parts through
                 for_pieces()
     correction  correct full: the sums of M like the rate loop, the
                 inverses per atom
     force loop  records packed (blocks); the pieces, piece p into the
                 per-thread force array p of fix omp; the sums of the energy
                 check per piece of the local atoms; reduce_thr()
   The partial sums of piece p are those thread p summed with fixed chunks,
   added in piece order: results are the same bits whichever thread ran
   which piece.  MPI communication stays on one thread.
------------------------------------------------------------------------- */

#include "pair_sphfrac_omp.h"

#include "sphfrac_compat.h"

#include "atom.h"
#include "comm.h"
#include "force.h"
#include "neigh_list.h"
#include "suffix.h"

#include <climits>
#include <cstdlib>
#include <cstring>

#if defined(_OPENMP)
#include <omp.h>
#endif

using namespace LAMMPS_NS;
using SPHFRAC_NS::team_piece_range;

namespace {
// doubles per thread of the energy sums (3 used; a cache line each, no false sharing)
constexpr int ESUM_STRIDE = 8;
// atoms per block of the per-atom stages: small enough that a late thread leaves little for the
// others to wait for, large enough that taking a block (one atomic add) costs nothing
constexpr int PACK_BLOCK = 1024;
constexpr int UPDATE_BLOCK = 512;
constexpr int REDUCE_BLOCK = 1024;

int thread_id()
{
#if defined(_OPENMP)
  return omp_get_thread_num();
#else
  return 0;
#endif
}

// threads of the current parallel region (the pieces do not depend on it: a smaller team, e.g.
// with OMP_DYNAMIC, runs them all)
int team_size()
{
#if defined(_OPENMP)
  return omp_get_num_threads();
#else
  return 1;
#endif
}
}    // namespace

/* ---------------------------------------------------------------------- */

PairSPHFracOMP::PairSPHFracOMP(LAMMPS *lmp) :
    PairSPHFrac(lmp), ThrOMP(lmp, THR_PAIR), eflag_now(0), vflag_now(0), acc_epoch(-1), acc_nthreads(0),
    acc_inum(-1), acc_ntotal(-1), acc_ranges_valid(0), esum_valid(0),
    team_wait(SPHFRAC_NS::team_wait_from_env(getenv("OMP_WAIT_POLICY")))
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
   per-atom work on the threads: piece p (the fixed chunk p of n) by the
   first free thread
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
  team.begin(nthreads, team_wait);
#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    team.pieces(0, nthreads, thread_id(), [&](int p) {
      int from, to;
      team_piece_range(p, n, nthreads, from, to);
      f(from, to, p);
    });
    end_region(1);
  }
}

/* ----------------------------------------------------------------------
   per-piece pair-sum accumulators.  acc_prepare() runs before the parallel
   region; in it, piece p gets its zeroed array from acc_zero_piece(p) and,
   once all pieces are done, the atoms are reduced in blocks by
   acc_reduce_block() (every array added into acc in piece order).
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
    // found by the pieces in this region, valid until the neighbor list changes
    acc_lo.assign(nthreads, 0);
    acc_hi.assign(nthreads, 0);
    acc_epoch = list_epoch;
    acc_nthreads = nthreads;
    acc_inum = list->inum;
    acc_ntotal = ntotal;
  }
}

double *PairSPHFracOMP::acc_zero_piece(int p)
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  const int nthreads = comm->nthreads;
  if (!acc_ranges_valid) {
    // atoms of this piece's list chunk: the i and all their neighbours j
    int iifrom, iito;
    team_piece_range(p, list->inum, nthreads, iifrom, iito);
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
    acc_lo[p] = lo;
    acc_hi[p] = hi;
  }
  double *a = (p == 0) ? acc : acc_thr.data() + (size_t) acc_stride() * ntotal * (p - 1);
  rate_zero_range(a, acc_lo[p], acc_hi[p]);
  return a;
}

// the atoms with work: those outside piece 0's range and those also summed by another piece, all
// in [0, lo0) and [wlo, ntotal) (after the pieces found their ranges); returns wlo
int PairSPHFracOMP::acc_reduce_from() const
{
  const int nthreads = comm->nthreads;
  const int lo0 = acc_lo[0], hi0 = acc_hi[0];
  int wlo = hi0;
  for (int t = 1; t < nthreads; t++)
    if (acc_hi[t] > acc_lo[t]) wlo = MIN(wlo, acc_lo[t]);
  return MAX(wlo, lo0);
}

// atoms kfrom .. kto-1: acc[k] = piece 0's sum (acc itself, where it summed) + the other pieces'
// sums, in piece order, the first term copied (the atoms with work only; wlo: acc_reduce_from())
void PairSPHFracOMP::acc_reduce_atoms(int kfrom, int kto, int wlo)
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  const int nthreads = comm->nthreads;
  const size_t st = acc_stride();
  const int lo0 = acc_lo[0], hi0 = acc_hi[0];
  for (int k = kfrom; k < kto; k++) {
    if (k >= lo0 && k < wlo) {
      k = wlo - 1;    // [lo0, wlo): piece 0's sums alone, already in acc
      continue;
    }
    double *_noalias dst = acc + st * k;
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

// end of a parallel region: the threads meet in a wait that sleeps, so that the region's own
// join (the OpenMP runtime's barrier) does not spin for a late thread; with
// OMP_WAIT_POLICY=passive that barrier sleeps by itself
void PairSPHFracOMP::end_region(int k)
{
  if (team_wait != SPHFRAC_NS::TeamWait::SLEEP) team.barrier(k, team_size());
}

/* ----------------------------------------------------------------------
   rate loop.  Where no reverse communication follows it (newton off, or
   one rank without ghosts), the stress update runs in the same region:
   each block of atoms is reduced and then updated by the same thread, and
   run_update() only finishes (the blow-up check, the non-local step).
------------------------------------------------------------------------- */

void PairSPHFracOMP::run_rate()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : nlocal;
  const int nthreads = comm->nthreads;
  const int inum = list->inum;
  const bool with_update = !force->newton_pair || (comm->nprocs == 1 && atom->nghost == 0);
  rate_prepare();
  acc_prepare();
  if (with_update) update_begin();
  update_bad = 0;
  update_lmax_bad = 0.0;
  team.begin(nthreads, team_wait);

#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    const int tid = thread_id();
    // with the half-step velocities
    team.blocks(0, nall, PACK_BLOCK, [&](int from, int to) { rate_pack_range(from, to, MIN(to, nlocal)); });
    team.wait(0);
    team.pieces(1, nthreads, tid, [&](int p) {
      double *a = acc_zero_piece(p);
      int iifrom, iito;
      team_piece_range(p, inum, nthreads, iifrom, iito);
      rate_range(iifrom, iito, a, true);
    });
    team.wait(1);
    const int wlo = acc_reduce_from();
    if (with_update)
      team.blocks(2, ntotal, UPDATE_BLOCK, [&](int from, int to) {
        acc_reduce_atoms(from, to, wlo);
        update_block(from, MIN(to, nlocal));
      });
    else
      team.blocks(2, ntotal, REDUCE_BLOCK, [&](int from, int to) { acc_reduce_atoms(from, to, wlo); });
    end_region(3);
  }

  if (force->newton_pair && !with_update) SPHFRAC_NS::reverse_comm_pair(comm, this);
  cache_valid = 1;
  update_done = with_update;
}

void PairSPHFracOMP::accumulate_pairs(const std::function<void(int, int, double *)> &pairs)
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  const int nthreads = comm->nthreads;
  const int inum = list->inum;
  acc_prepare();
  team.begin(nthreads, team_wait);

#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    team.pieces(0, nthreads, thread_id(), [&](int p) {
      double *a = acc_zero_piece(p);
      int iifrom, iito;
      team_piece_range(p, inum, nthreads, iifrom, iito);
      pairs(iifrom, iito, a);
    });
    team.wait(0);
    const int wlo = acc_reduce_from();
    team.blocks(1, ntotal, REDUCE_BLOCK, [&](int from, int to) { acc_reduce_atoms(from, to, wlo); });
    end_region(2);
  }
}

// the stress update of local atoms from .. to-1 on this thread; the first blow-up of all blocks
// (the lowest atom index, as the serial style finds it) is kept for run_update()
void PairSPHFracOMP::update_block(int from, int to)
{
  if (from >= to) return;
  double lm = 0.0;
  const int b = update_range(from, to, lm);
  if (b) {
#if defined(_OPENMP)
#pragma omp critical(sphfrac_omp_update)
#endif
    if (!update_bad || b < update_bad) {
      update_bad = b;
      update_lmax_bad = lm;
    }
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHFracOMP::run_update()
{
  const int nlocal = atom->nlocal;
  const int nthreads = comm->nthreads;
  if (!update_done) {
    update_begin();
    update_bad = 0;
    update_lmax_bad = 0.0;
    team.begin(nthreads, team_wait);
#if defined(_OPENMP)
#pragma omp parallel
#endif
    {
      team.blocks(0, nlocal, UPDATE_BLOCK, [&](int from, int to) { update_block(from, to); });
      end_region(1);
    }
  }
  update_done = 0;
  if (update_bad) blowup_error(update_bad - 1, update_lmax_bad);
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
  team.begin(nthreads, team_wait);

#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    const int tid = thread_id();
    ThrData *mine = fix->get_thr(tid);
    mine->timer(Timer::START);
    team.blocks(0, nall, PACK_BLOCK, [&](int from, int to) { force_pack_range(from, to, v); });
    team.wait(0);
    // piece p: the forces of list chunk p into the force array of thread p (its tallies too)
    team.pieces(1, nthreads, tid, [&](int p) {
      ThrData *thr = fix->get_thr(p);
      ev_setup_thr(eflag_now, vflag_now, nall, eatom, vatom, nullptr, thr);
      int iifrom, iito;
      team_piece_range(p, inum, nthreads, iifrom, iito);
      const int b = force_range(iifrom, iito, thr->get_f()[0], thr);
      if (b) {
#if defined(_OPENMP)
#pragma omp critical(sphfrac_omp_force)
#endif
        if (!bad || b < bad) bad = b;
      }
    });
    if (esum)
      team.pieces(2, nthreads, tid, [&](int p) {
        int from, to;
        team_piece_range(p, nlocal, nthreads, from, to);
        energy_sums(from, to, &esum_thr[(size_t) ESUM_STRIDE * p]);
      });
    mine->timer(Timer::PAIR);
    // every thread reduces (reduce_thr: the force arrays of all threads, their virials, per-atom
    // tallies) once all are here, so that its barriers do not spin for a late thread
    end_region(3);
    reduce_thr(this, eflag_now, vflag_now, mine);
    end_region(4);
  }
  esum_valid = esum;
  if (bad) nonfinite_error(bad - 1);
}

// the per-piece sums of the force region, added in piece order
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
