// Decks and comparisons shared by the tests of the pair loops (test_loops.cpp: every set of loops
// against the generic one, the virial against the forces) and of the threaded style (test_omp.cpp).
#ifndef SPHFRAC_TEST_PAIR_DECKS_H
#define SPHFRAC_TEST_PAIR_DECKS_H

#include "lammps.h"

#include <mpi.h>

#include <string>
#include <vector>

namespace sphfrac_test {

extern const double DECK_DX;
// toughness mode (failure nonlocal): K_Ic that gives an averaging radius of 3 spacings
extern const std::string KIC_EXTRA;

// the fields the comparisons look at, sorted by atom ID
struct State {
  std::vector<double> x, y, vy, sxx, syy, mode, tfail, fy;
};
State snapshot(LAMMPS_NS::LAMMPS *lmp);

// weak 2D plate (sigma_t 100 kPa) pulled fast: it cracks within a few hundred steps; pre-failed
// notch particles (type 2); style "sphfrac" or "sphfrac/omp"; thermo every 100 steps
std::string plate_2d(const std::string &style, const std::string &pair_extra, const std::string &coeff_extra = "");
// weak 3D block (6 x 10 x 5, simple cubic) pulled along y, newton on or off
std::string block_3d(const std::string &style, bool newton_on);

// run a deck in a fresh instance and take its snapshot; optionally the pair style's name, the
// number of threads and thermo's pyy at the end
State run_deck(const std::vector<std::string> &args, const std::string &deck, MPI_Comm comm = MPI_COMM_WORLD,
               std::string *pair_style = nullptr, int *nthreads = nullptr, double *pyy = nullptr);
// the same deck with the loops of one instruction set (SPHFRAC_ISA)
State run_with_isa(const char *isa, const std::string &deck);

// the same failures and the other fields within round-off
void expect_same(const State &a, const State &b, bool failures = true, const char *what = "serial vs threads");
// the same bits: failures, positions, velocities, stresses, forces
void expect_identical(const State &a, const State &b);

// whether this build and processor run the optimised loops of "avx2", "fma" or "avx512" (the
// features pair sphfrac checks in choose_isa; GCC on x86-64 only)
bool cpu_has(const char *feature);

}    // namespace sphfrac_test

#endif
