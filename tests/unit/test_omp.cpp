// pair_style sphfrac/omp (OpenMP threads of LAMMPS' OPENMP package) against the serial style through
// the library interface: 2D with local failure, crack cuts and contact, 2D with the non-local
// criterion, 2D with correct full, 3 threads with all of these, 3D with newton on and off, the
// virial, the energy check, the -sf omp / -pk omp switches, and (under mpirun -np 2) 2 MPI ranks
// x 2 threads with the local and the non-local criterion.  Results must agree within round-off
// (the per-thread sums are added in another order), and the failure pattern must be the same.
// The sets of pair loops against each other and the virial against the forces, the threaded style
// included: test_loops.cpp (built with or without OpenMP).
#include "lmp_fixture.h"
#include "pair_decks.h"

#include "comm.h"
#include "force.h"
#include "pair.h"
#include "lammps.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace sphfrac_test;
using LAMMPS_NS::LAMMPS;

namespace {
const double DX = DECK_DX;
}

TEST(OpenMP, TwoThreadsMatchSerialWithFailureCutsAndContact)
{
  const std::string extra = "crackcut yes contact 0.1";
  double p0 = 0.0, p1 = 0.0;
  const State ser = run_deck({}, plate_2d("sphfrac", extra) + "run 300\n", MPI_COMM_WORLD, nullptr, nullptr, &p0);
  int nthr = 0;
  const State thr = run_deck({}, "package omp 2\n" + plate_2d("sphfrac/omp", extra) + "run 300\n", MPI_COMM_WORLD,
                             nullptr, &nthr, &p1);
  EXPECT_EQ(nthr, 2);
  printf("[ measured ] 2D plate: %d failed after 300 steps; pyy serial %.10g, 2 threads %.10g\n",
         count_failed(ser.mode), p0, p1);
  ASSERT_GT(count_failed(ser.mode), 5);
  expect_same(ser, thr);
  // the virial (ev_tally through the threaded tally)
  EXPECT_NEAR(p0, p1, 1e-9 * std::fabs(p0));
}

// the rate sums go straight into the accumulators where the atoms are in the order of their
// positions (the plate as created), and into per-thread arrays where the order has atoms of
// distant list chunks as neighbours (the right half of the plate created before the left half,
// kept so without LAMMPS' spatial sort): both match the serial style
TEST(OpenMP, DirectAndPerThreadSumsMatchSerial)
{
  const std::string halves = "region left block 0 10 0 24 -0.5 0.5\nregion right block 10 20 0 24 -0.5 0.5\n"
                             "create_atoms 1 region right\ncreate_atoms 1 region left\natom_modify sort 0 0.0\n";
  for (int scrambled = 0; scrambled < 2; scrambled++) {
    std::string deck = plate_2d("sphfrac", "crackcut yes") + "run 300\n";
    if (scrambled) deck.replace(deck.find("create_atoms 1 box\n"), strlen("create_atoms 1 box\n"), halves);
    const State ser = run_deck({}, deck);
    std::string tdeck = "package omp 2\n" + deck;
    tdeck.replace(tdeck.find("pair_style sphfrac "), strlen("pair_style sphfrac "), "pair_style sphfrac/omp ");
    LAMMPS *lmp = open_lammps({});
    run_commands(lmp, tdeck);
    const State thr = snapshot(lmp);
    int dim = -1;
    const int *direct = static_cast<int *>(lmp->force->pair->extract("omp_direct_sums", dim));
    ASSERT_NE(direct, nullptr);
    const int direct_sums = *direct;
    EXPECT_EQ(dim, 0);
    EXPECT_EQ(direct_sums, scrambled ? 0 : 1);
    EXPECT_EQ(lmp->comm->nthreads, 2);
    close_lammps(lmp);
    printf("[ measured ] 2D plate %s: %d failed after 300 steps, direct sums %d\n",
           scrambled ? "right half first, not sorted" : "as created", count_failed(ser.mode), direct_sums);
    ASSERT_GT(count_failed(ser.mode), 5);
    expect_same(ser, thr, true, scrambled ? "(per-thread sums)" : "(direct sums)");
  }
}

TEST(OpenMP, NonlocalCriterionMatchesSerial)
{
  // toughness mode: K_Ic with an averaging radius of 3 spacings (its non-local step: candidates,
  // averages and localisation choices per atom on the threads)
  const std::string extra = KIC_EXTRA;
  const State ser = run_deck({}, plate_2d("sphfrac", "failure nonlocal", extra) + "run 300\n");
  const State thr = run_deck({}, "package omp 2\n" + plate_2d("sphfrac/omp", "failure nonlocal", extra) + "run 300\n");
  printf("[ measured ] 2D plate, failure nonlocal: %d failed after 300 steps\n", count_failed(ser.mode));
  ASSERT_GT(count_failed(ser.mode), 3);
  expect_same(ser, thr);
}

TEST(OpenMP, CorrectFullMatchesSerial)
{
  // the corrected momentum equation: its correction pass (sums of M, inverses) threaded too
  const State ser = run_deck({}, plate_2d("sphfrac", "correct full") + "run 300\n");
  const State thr = run_deck({}, "package omp 2\n" + plate_2d("sphfrac/omp", "correct full") + "run 300\n");
  printf("[ measured ] 2D plate, correct full: %d failed after 300 steps\n", count_failed(ser.mode));
  ASSERT_GT(count_failed(ser.mode), 3);
  expect_same(ser, thr);
}

TEST(OpenMP, ThreeThreadsNonlocalCorrectFullAndCrackCuts)
{
  // 3 threads: the middle thread's list chunk shares atoms with both neighbours (the reduction of
  // the per-thread accumulators), with every threaded pass of the step at once
  const std::string extra = "failure nonlocal correct full crackcut yes";
  const State ser = run_deck({}, plate_2d("sphfrac", extra, KIC_EXTRA) + "run 300\n");
  int nthr = 0;
  const State thr = run_deck({}, "package omp 3\n" + plate_2d("sphfrac/omp", extra, KIC_EXTRA) + "run 300\n",
                             MPI_COMM_WORLD, nullptr, &nthr);
  EXPECT_EQ(nthr, 3);
  printf("[ measured ] 2D plate, 3 threads, nonlocal + correct full + crackcut: %d failed after 300 steps\n",
         count_failed(ser.mode));
  ASSERT_GT(count_failed(ser.mode), 3);
  expect_same(ser, thr);
}

TEST(OpenMP, EnergyCheckStopsTheSameBlowUp)
{
  // the energy check's per-atom sums run in the threaded force loop: at 6x the stable time step
  // (dtcheck warn lets it start) both styles stop with the instability message at the same step
  const double dt_stable = 0.3 * 1.2 * DX / 2661.0;
  std::ostringstream deck;
  deck.precision(10);
  deck << plate_commands(12, 16, DX, "dtcheck warn failgroup body")
       << "fix nve all nve\nfix top top sphfrac/pull 0 0.05 0 ramp 2e-5\nfix bot bot sphfrac/pull 0 -0.05 0 ramp 2e-5\n"
       << "timestep " << 6.0 * dt_stable << "\nrun 400\n";
  std::string msg[2];
  double step[2];
  for (int k = 0; k < 2; k++) {
    LAMMPS *lmp = k ? open_lammps({"-pk", "omp", "2", "-sf", "omp"}) : open_lammps();
    msg[k] = error_of(lmp, deck.str());
    step[k] = evaluate(lmp, "step");
    if (k) EXPECT_EQ(std::string(lmp->force->pair_style), "sphfrac/omp");
    close_lammps(lmp);
  }
  for (const auto &m : msg) EXPECT_NE(m.find("numerical instability at step"), std::string::npos) << m;
  EXPECT_EQ(step[0], step[1]);
  EXPECT_EQ(msg[0].substr(0, msg[0].find(" (time")), msg[1].substr(0, msg[1].find(" (time")));
  printf("[ measured ] 6x stable dt: serial stopped at step %.0f, 2 threads at step %.0f\n", step[0], step[1]);
}

TEST(OpenMP, ThreeDimensionalNewtonOnAndOff)
{
  for (bool newton : {true, false}) {
    const State ser = run_deck({}, block_3d("sphfrac", newton) + "run 200\n");
    const State thr = run_deck({}, "package omp 2\n" + block_3d("sphfrac/omp", newton) + "run 200\n");
    printf("[ measured ] 3D block, newton %s: %d failed after 200 steps\n", newton ? "on" : "off",
           count_failed(ser.mode));
    ASSERT_GT(max_abs(ser.fy), 0.0);
    expect_same(ser, thr);
  }
}

TEST(OpenMP, SuffixSwitchSelectsTheThreadedStyle)
{
  std::string style;
  int nthr = 0;
  const std::string deck = plate_2d("sphfrac", "") + "run 100\n";
  const State ser = run_deck({}, deck);
  const State thr = run_deck({"-pk", "omp", "2", "-sf", "omp"}, deck, MPI_COMM_WORLD, &style, &nthr);
  EXPECT_EQ(style, "sphfrac/omp");
  EXPECT_EQ(nthr, 2);
  expect_same(ser, thr);
}

TEST(OpenMP, ThreadedStyleNeedsThePackageCommand)
{
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_2d("sphfrac/omp", ""));
  close_lammps(lmp);
  EXPECT_NE(msg.find("package omp"), std::string::npos) << msg;
}

TEST(Mpi, TwoRanksTimesTwoThreadsMatchSerial)
{
  int nprocs, me;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  // local criterion with crack cuts; the non-local one (a particle chosen on the other rank is
  // marked on its owner by a reverse comm)
  for (int nl = 0; nl < 2; nl++) {
    const std::string extra = nl ? "failure nonlocal crackcut yes" : "crackcut yes";
    const std::string coeff = nl ? KIC_EXTRA : "";
    State ser;
    if (me == 0) ser = run_deck({}, plate_2d("sphfrac", extra, coeff) + "run 300\n", MPI_COMM_SELF);
    const State par = run_deck({}, "package omp 2\n" + plate_2d("sphfrac/omp", extra, coeff) + "run 300\n");
    if (me == 0) {
      printf("[ measured ] %s: %d rank(s) x 2 threads vs 1 rank serial, %d failed\n", extra.c_str(), nprocs,
             count_failed(ser.mode));
      ASSERT_GT(count_failed(ser.mode), 3);
      expect_same(ser, par);
    }
  }
}
