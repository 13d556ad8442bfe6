/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac/omp
   OpenMP-threaded pair_style sphfrac (needs LAMMPS with the OPENMP package:
   'package omp N' or the '-sf omp' command-line switch)
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// only where LAMMPS has the OPENMP package (LMP_OPENMP: LAMMPS' own builds; SPHFRAC_HAVE_OMP: this
// project's CMake build)
#if defined(LMP_OPENMP) || defined(SPHFRAC_HAVE_OMP)
// clang-format off
PairStyle(sphfrac/omp,PairSPHFracOMP);
// clang-format on
#endif
#else

#ifndef LMP_PAIR_SPHFRAC_OMP_H
#define LMP_PAIR_SPHFRAC_OMP_H

#include "pair_sphfrac.h"
#include "thr_omp.h"

#include <vector>

namespace LAMMPS_NS {

class PairSPHFracOMP : public PairSPHFrac, public ThrOMP {
 public:
  PairSPHFracOMP(class LAMMPS *);
  void compute(int, int) override;
  double memory_usage() override;
  // "omp_direct_sums" (int): 1 where the rate and correction sums of the last step went straight
  // into the accumulators, 0 where into per-thread arrays (see below)
  void *extract(const char *, int &) override;

 protected:
  void run_rate() override;
  void run_update() override;
  void run_force(double **v) override;
  void tally_pair(int i, int j, int nlocal, int newton, double fx, double fy, double fz, double dx, double dy,
                  double dz, void *thr) override;
  int work_pieces() const override;
  void for_pieces(int n, const std::function<void(int, int, int)> &f) override;
  void accumulate_pairs(const std::function<void(int, int, double *)> &pairs) override;
  void energy_local(double loc[3]) override;

 private:
  int eflag_now, vflag_now;
  // the list entries in 2 * nthreads chunks of about equal work (entries plus pairs), boundaries
  // chunk_ii; thread t takes chunks 2t and 2t+1 in every pair loop.  direct_acc: no atom is
  // touched (as i or j) by two chunks that are not next to each other, so the pair sums go
  // straight into acc, the even chunks first, then the odd ones (with atoms sorted in space, as
  // LAMMPS keeps them, a chunk's neighbours lie in the chunks next to it).  Found once per
  // neighbor list.
  std::vector<int> chunk_ii;
  std::vector<int> touch_first;
  int chunk_epoch, chunk_nthreads, chunk_inum, chunk_ntotal, direct_acc;
  void split_prepare();
  int chunk_from(int tid) const { return chunk_ii[2 * tid]; }
  int chunk_to(int tid) const { return chunk_ii[2 * tid + 2]; }
  // where direct_acc is 0: the pair sums of threads 1 .. n-1 into arrays of their own (thread 0
  // uses acc), sized for the atoms of this step, reduced into acc after the loop.  Thread t's
  // chunks touch only the atoms [acc_lo[t], acc_hi[t]) (found once per neighbor list): only that
  // range is zeroed and reduced
  std::vector<double> acc_thr;
  std::vector<int> acc_lo, acc_hi;
  int acc_ranges_valid;
  void acc_prepare();
  double *acc_zero_thr(int tid);
  void acc_reduce_thr(int tid);
  // thread tid's part of a pass of pair sums pairs(iifrom, iito, a), inside the parallel region,
  // after the accumulators of the direct path were zeroed: direct, its even chunk, a barrier, its
  // odd chunk, straight into acc; else into its own zeroed array, reduced into acc
  template <class Pairs> void pair_sums_thr(int tid, bool direct, const Pairs &pairs)
  {
    if (direct) {
      sync_threads();
      pairs(chunk_ii[2 * tid], chunk_ii[2 * tid + 1], acc);
      sync_threads();
      pairs(chunk_ii[2 * tid + 1], chunk_ii[2 * tid + 2], acc);
    } else {
      double *a = acc_zero_thr(tid);
      sync_threads();
      pairs(chunk_from(tid), chunk_to(tid), a);
      sync_threads();
      acc_reduce_thr(tid);
    }
  }
  // energy check: kinetic energy, elastic energy and mass per thread, summed in the force region
  std::vector<double> esum_thr;
  int esum_valid;
};

}    // namespace LAMMPS_NS

#endif
#endif
