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
  // pair-sum accumulators of threads 1 .. n-1 (thread 0 uses the serial array acc); each sized for
  // the atoms of this step, reduced into acc after the loop.  Thread t's list entries (a fixed
  // chunk) touch only the atoms [acc_lo[t], acc_hi[t]) (its i and their neighbours j; found once
  // per neighbor list): only that range is zeroed and reduced
  std::vector<double> acc_thr;
  std::vector<int> acc_lo, acc_hi;
  int acc_epoch, acc_nthreads, acc_inum, acc_ntotal;
  int acc_ranges_valid;
  void acc_prepare();
  double *acc_zero_thr(int tid);
  void acc_reduce_thr(int tid);
  // energy check: kinetic energy, elastic energy and mass per thread, summed in the force region
  std::vector<double> esum_thr;
  int esum_valid;
};

}    // namespace LAMMPS_NS

#endif
#endif
