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
#include "sphfrac_team_schedule.h"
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
  // pair-sum accumulators of the pieces 1 .. n-1 of the pair loops (piece 0 uses the serial array
  // acc); each sized for the atoms of this step, reduced into acc after the loop.  Piece p's list
  // entries (a fixed chunk) touch only the atoms [acc_lo[p], acc_hi[p]) (its i and their
  // neighbours j; found once per neighbor list): only that range is zeroed and reduced
  std::vector<double> acc_thr;
  std::vector<int> acc_lo, acc_hi;
  int acc_epoch, acc_nthreads, acc_inum, acc_ntotal;
  int acc_ranges_valid;
  void acc_prepare();
  double *acc_zero_piece(int p);
  int acc_reduce_from() const;
  void acc_reduce_atoms(int kfrom, int kto, int wlo);
  // the stress update, in the rate loop's region where no reverse comm comes between (update_done)
  int update_done = 0;
  int update_bad = 0;
  double update_lmax_bad = 0.0;
  void update_block(int from, int to);
  // energy check: kinetic energy, elastic energy and mass per thread, summed in the force region
  std::vector<double> esum_thr;
  int esum_valid;
  // the work sharing of the parallel regions and how their threads wait (OMP_WAIT_POLICY)
  SPHFRAC_NS::TeamSchedule team;
  SPHFRAC_NS::TeamWait team_wait;
  void end_region(int k);
};

}    // namespace LAMMPS_NS

#endif
#endif
