// pair_style sphfrac/omp (OpenMP threads of LAMMPS' OPENMP package) against the serial style through
// the library interface: 2D with local failure, crack cuts and contact, 2D with the non-local
// criterion, 2D with correct full, 3 threads with all of these, 3D with newton on and off, the
// virial, the energy check, the -sf omp / -pk omp switches, the same bits with and without virial
// steps (the pair loops on pairs of lanes vs the general loop), and (under mpirun -np 2) 2 MPI ranks
// x 2 threads with the local and the non-local criterion.  Results must agree within round-off
// (the per-thread sums are added in another order), and the failure pattern must be the same.
#include "lmp_fixture.h"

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

const double DX = 0.005;
// toughness mode (failure nonlocal): K_Ic that gives an averaging radius of 3 spacings
const std::string KIC_EXTRA = " KIc " + std::to_string(1e5 * std::sqrt(M_PI * 3 * DX / 1.156200));

struct State {
  std::vector<double> x, y, vy, sxx, syy, mode, tfail, fy;
};

State snapshot(LAMMPS *lmp)
{
  return {gather(lmp, "x0"), gather(lmp, "x1"), gather(lmp, "v1"),   gather(lmp, "sxx"),
          gather(lmp, "syy"), gather(lmp, "mode"), gather(lmp, "tfail"), gather(lmp, "f1")};
}

// weak 2D plate (sigma_t 100 kPa) pulled fast: it cracks within a few hundred steps; a fissure
// segment across part of the middle, pre-failed notch particles (type 2)
std::string plate_2d(const std::string &style, const std::string &pair_extra, const std::string &coeff_extra = "")
{
  const std::string coeff = "2600 17e9 0.2 1e5 3e6 30" + coeff_extra;
  std::string deck = notched_plate_commands(DX, 5, "failgroup body " + pair_extra, coeff);
  if (style != "sphfrac") {
    const size_t p = deck.find("pair_style sphfrac ");
    deck.replace(p, strlen("pair_style sphfrac "), "pair_style " + style + " ");
  }
  return deck + "thermo_style custom step pxx pyy pxy\nthermo 100\n";
}

std::string block_3d(const std::string &style, bool newton_on)
{
  std::ostringstream c;
  c.precision(10);
  c << (newton_on ? "newton on\n" : "newton off\n")
    << "units si\ndimension 3\nboundary f f f\natom_style atomic\natom_modify map array\ncomm_modify vel yes\n"
    << "lattice sc " << DX << " origin 0.5 0.5 0.5\nregion box block 0 6 0 10 0 5\ncreate_box 1 box\n"
    << "create_atoms 1 box\nmass * " << 2600 * DX * DX * DX << "\n"
    << "region rtop block INF INF 7 INF INF INF\nregion rbot block INF INF INF 3 INF INF\n"
    << "group top region rtop\ngroup bot region rbot\ngroup grips union top bot\ngroup body subtract all grips\n"
    << "pair_style " << style << " h " << 1.2 * DX << " failgroup body\n"
    << "pair_coeff * * 2600 17e9 0.2 1e5 3e6 30\nneighbor " << 0.3 * DX << " bin\n"
    << "timestep " << 0.25 * 1.2 * DX / 3005.0 << "\nfix nve all nve\n"
    << "fix top top sphfrac/pull 0 0.01 0 ramp 1e-4\nfix bot bot sphfrac/pull 0 -0.01 0 ramp 1e-4\n"
    << "thermo_style custom step pxx pyy pzz\nthermo 100\n";
  return c.str();
}

State run_deck(const std::vector<std::string> &args, const std::string &deck, MPI_Comm comm = MPI_COMM_WORLD,
               std::string *pair_style = nullptr, int *nthreads = nullptr, double *pyy = nullptr)
{
  LAMMPS *lmp = open_lammps(args, comm);
  run_commands(lmp, deck);
  const State s = snapshot(lmp);
  if (pair_style) *pair_style = lmp->force->pair_style;
  if (nthreads) *nthreads = lmp->comm->nthreads;
  if (pyy) *pyy = evaluate(lmp, "pyy");
  close_lammps(lmp);
  return s;
}

void expect_same(const State &a, const State &b, bool failures = true, const char *what = "serial vs threads")
{
  if (failures) {
    EXPECT_EQ(a.mode, b.mode);
    EXPECT_EQ(a.tfail, b.tfail);
  }
  EXPECT_LT(max_abs_diff(a.x, b.x), 1e-12);
  EXPECT_LT(max_abs_diff(a.y, b.y), 1e-12);
  EXPECT_LT(max_abs_diff(a.vy, b.vy), 1e-9 * max_abs(a.vy));
  EXPECT_LT(max_abs_diff(a.sxx, b.sxx), 1e-8 * max_abs(a.sxx));
  EXPECT_LT(max_abs_diff(a.syy, b.syy), 1e-8 * max_abs(a.syy));
  EXPECT_LT(max_abs_diff(a.fy, b.fy), 1e-8 * max_abs(a.fy));
  printf("[ measured ] largest differences %s: y %.3g m, vy %.3g (of %.3g), syy %.3g (of %.3g) "
         "Pa, fy %.3g (of %.3g) N\n", what, max_abs_diff(a.y, b.y), max_abs_diff(a.vy, b.vy), max_abs(a.vy),
         max_abs_diff(a.syy, b.syy), max_abs(a.syy), max_abs_diff(a.fy, b.fy), max_abs(a.fy));
}

// the same bits: failures, positions, velocities, stresses, forces
void expect_identical(const State &a, const State &b)
{
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.tfail, b.tfail);
  EXPECT_EQ(max_abs_diff(a.x, b.x), 0.0);
  EXPECT_EQ(max_abs_diff(a.y, b.y), 0.0);
  EXPECT_EQ(max_abs_diff(a.vy, b.vy), 0.0);
  EXPECT_EQ(max_abs_diff(a.sxx, b.sxx), 0.0);
  EXPECT_EQ(max_abs_diff(a.syy, b.syy), 0.0);
  EXPECT_EQ(max_abs_diff(a.fy, b.fy), 0.0);
}

}    // namespace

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

// the force loop runs on pairs of lanes except on steps that tally the virial (thermo with pressure
// every step here), which take the general loop: both must give the same bits, else results would
// depend on the thermo output
TEST(PairLoops, VirialStepsGiveTheSameBits)
{
  const auto every_step = [](std::string deck) {
    const size_t p = deck.find("thermo 100\n");
    deck.replace(p, strlen("thermo 100\n"), "thermo 1\n");
    return deck;
  };
  for (const std::string &style : {std::string("sphfrac"), std::string("sphfrac/omp")}) {
    const std::string pre = (style == "sphfrac") ? "" : "package omp 2\n";
    const std::string d2 = pre + plate_2d(style, "crackcut yes") + "run 300\n";
    const State a = run_deck({}, d2), b = run_deck({}, every_step(d2));
    ASSERT_GT(count_failed(a.mode), 5);
    for (bool newton : {true, false}) {
      const std::string d3 = pre + block_3d(style, newton) + "run 200\n";
      const State c = run_deck({}, d3), d = run_deck({}, every_step(d3));
      expect_identical(c, d);
    }
    expect_identical(a, b);
    printf("[ measured ] %s: 2D plate (%d failed) and 3D block, thermo every step vs every 100: identical\n",
           style.c_str(), count_failed(a.mode));
  }
}

namespace {

// which optimised pair loops this build and processor run (pair_sphfrac_avx2.cpp, pair_sphfrac_fma.cpp,
// pair_sphfrac_avx512.cpp: x86-64 with GCC); the features pair sphfrac checks (choose_isa)
bool cpu_has(const char *feature)
{
#if defined(__GNUC__) && !defined(__clang__) && !defined(__INTEL_LLVM_COMPILER) && defined(__x86_64__)
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2");
  const bool fma = avx2 && __builtin_cpu_supports("fma");
  if (strcmp(feature, "avx2") == 0) return avx2;
  if (strcmp(feature, "fma") == 0) return fma;
  return fma && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
#else
  (void) feature;
  return false;
#endif
}

State run_with_isa(const char *isa, const std::string &deck)
{
  setenv("SPHFRAC_ISA", isa, 1);
  const State s = run_deck({}, deck);
  unsetenv("SPHFRAC_ISA");
  return s;
}

std::vector<std::string> isa_decks()
{
  return {plate_2d("sphfrac", "crackcut yes") + "run 300\n",
          plate_2d("sphfrac", "failure nonlocal correct full", KIC_EXTRA) + "run 300\n",
          plate_2d("sphfrac", "contact 0.1") + "run 300\n",
          "package omp 2\n" + plate_2d("sphfrac/omp", "crackcut yes") + "run 300\n",
          block_3d("sphfrac", true) + "run 200\n", block_3d("sphfrac", false) + "run 200\n",
          "package omp 2\n" + block_3d("sphfrac/omp", true) + "run 200\n"};
}

}    // namespace

// the pair loops compiled for AVX2 without FMA (SPHFRAC_ISA=avx2) against the default ones: the same
// bits; where AVX2 is not available both runs take the default loops
TEST(PairLoops, AvxAndGenericLoopsGiveTheSameBits)
{
  const char *isa = cpu_has("avx2") ? "avx2" : "generic";
  const std::vector<std::string> decks = isa_decks();
  for (const std::string &deck : decks) expect_identical(run_with_isa("generic", deck), run_with_isa(isa, deck));
  printf("[ measured ] %zu decks (2D local/crackcut, nonlocal + correct full, contact, omp; 3D newton on/off, omp): "
         "default and %s loops identical\n", decks.size(), isa);
}

// the AVX2 + FMA loops (SPHFRAC_ISA=fma) and the AVX-512 loops (SPHFRAC_ISA=avx512) fuse multiplies
// and adds: the same failures and the other fields within round-off of the default loops; auto takes
// the widest set the processor has
TEST(PairLoops, FusedLoopsAgreeWithGenericLoopsWithinRoundoff)
{
  if (!cpu_has("fma")) GTEST_SKIP() << "no AVX2 + FMA loops on this build or processor";
  const bool avx512 = cpu_has("avx512");
  const std::vector<std::string> decks = isa_decks();
  int nfailed = 0;
  for (const std::string &deck : decks) {
    const State a = run_with_isa("generic", deck), b = run_with_isa("fma", deck);
    nfailed += count_failed(a.mode);
    expect_same(a, b, true, "default vs FMA loops");
    const State c = run_with_isa("auto", deck);
    if (avx512) {
      const State d = run_with_isa("avx512", deck);
      expect_same(a, d, true, "default vs AVX-512 loops");
      expect_identical(d, c);
    } else {
      expect_identical(b, c);
    }
  }
  EXPECT_GT(nfailed, 20);
  printf("[ measured ] %zu decks, %d failed particles in all: AVX2 + FMA loops%s within round-off of the default "
         "loops, the same failures; auto takes %s\n",
         decks.size(), nfailed, avx512 ? " and AVX-512 loops" : "", avx512 ? "AVX-512" : "AVX2 + FMA");
}

// the rate loop reads a near list (the list entries within the support plus a 2 % margin), built
// again when an intact particle has moved half the margin: the same bits as the whole list
// (SPHFRAC_NEARLIST=off), with builds between neighbor list builds (a block pulled fast, no
// reneighboring) and across a crack
TEST(PairLoops, NearListGivesTheSameBitsAsTheWholeList)
{
  const auto run = [](bool near, const std::string &deck, double *builds) {
    if (!near) setenv("SPHFRAC_NEARLIST", "off", 1);
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, deck);
    const State s = snapshot(lmp);
    int dim = 0;
    *builds = *static_cast<double *>(lmp->force->pair->extract("near_builds", dim));
    close_lammps(lmp);
    unsetenv("SPHFRAC_NEARLIST");
    return s;
  };
  // 300x the grip speed of block_3d: the grips move a tenth of a spacing in 300 steps
  const auto fast = [](std::string deck) {
    const std::vector<std::pair<std::string, std::string>> speeds = {
        {"sphfrac/pull 0 0.01 ", "sphfrac/pull 0 3 "}, {"sphfrac/pull 0 -0.01 ", "sphfrac/pull 0 -3 "}};
    for (const auto &sp : speeds) deck.replace(deck.find(sp.first), sp.first.size(), sp.second);
    return deck + "neigh_modify every 1000 delay 1000 check no\n";
  };
  const std::vector<std::string> decks = {fast(block_3d("sphfrac", true)) + "run 300\n",
                                          fast(block_3d("sphfrac", false)) + "run 300\n",
                                          plate_2d("sphfrac", "crackcut yes") + "run 300\n"};
  double built_3d = 0.0;
  for (size_t d = 0; d < decks.size(); d++) {
    double bn = 0.0, bf = 0.0;
    const State a = run(true, decks[d], &bn), b = run(false, decks[d], &bf);
    expect_identical(a, b);
    EXPECT_EQ(bf, 1.0);    // (the whole list: built with the neighbor list only)
    if (d < 2) {
      EXPECT_GT(count_failed(a.mode), 0);
      EXPECT_GE(bn, 3.0);
      built_3d = bn;
    }
  }
  printf("[ measured ] 3D block pulled fast (near list built %.0f times in 300 steps, one neighbor list) and 2D "
         "plate with crack cuts: near list and whole list identical\n", built_3d);
}

TEST(PairLoops, BadInstructionSetNameIsRejected)
{
  setenv("SPHFRAC_ISA", "sse9", 1);
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_2d("sphfrac", "") + "run 0\n");
  close_lammps(lmp);
  unsetenv("SPHFRAC_ISA");
  EXPECT_NE(msg.find("SPHFRAC_ISA = 'sse9' is not one of auto, generic, avx2, fma, avx512"), std::string::npos) << msg;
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
