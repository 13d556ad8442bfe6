// Heterogeneous strength of pair sphfrac (keyword hetero, sphfrac_hetero.h): the random field's
// statistics (pure functions), and deck tests through the library interface: the per-atom factor
// is the field at the particle's position for any spacing, off is the homogeneous material bit
// for bit, 1 vs 2 MPI ranks (under mpirun -np 2) and restarts identical, bad input refused.
#include "lmp_fixture.h"

#include "sphfrac_hetero.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace sphfrac_test;
using namespace SPHFRAC_NS;
using LAMMPS_NS::LAMMPS;

// ---- the field ---------------------------------------------------------------------------------

namespace {
// the field on an n x n grid of spacing d (2D)
std::vector<double> field_grid(const HeteroField &f, int n, double d)
{
  std::vector<double> g((size_t) n * n);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      const double x[3] = {i * d, j * d, 0.0};
      g[(size_t) j * n + i] = f.gaussian(x);
    }
  return g;
}
}    // namespace

TEST(HeteroField, GaussianMeanVarianceAndCovariance)
{
  // a domain of 60 x 60 correlation lengths, 4 points per length
  const double L = 0.01, d = 0.25 * L;
  const int n = 240;
  const HeteroField f(7, L, 2);
  const std::vector<double> g = field_grid(f, n, d);
  double mean = 0.0, var = 0.0;
  for (double v : g) mean += v;
  mean /= g.size();
  for (double v : g) var += (v - mean) * (v - mean);
  var /= g.size();
  printf("[ measured ] Gaussian field: mean %.4f variance %.4f\n", mean, var);
  EXPECT_LT(std::fabs(mean), 0.05);
  EXPECT_NEAR(var, 1.0, 0.06);
  // empirical covariance along x and y at lags of k d, against exp(-r^2 / 2 L^2); the correlation
  // length by least squares of ln C = -r^2 / (2 L^2) over C > 0.1
  double sxy = 0.0, sxx = 0.0;
  for (int k = 1; k <= 10; k++) {
    double c = 0.0;
    int cnt = 0;
    for (int j = 0; j < n; j++)
      for (int i = 0; i + k < n; i++) {
        c += (g[(size_t) j * n + i] - mean) * (g[(size_t) j * n + i + k] - mean);
        c += (g[(size_t) i * n + j] - mean) * (g[(size_t) (i + k) * n + j] - mean);
        cnt += 2;
      }
    c /= cnt * var;
    const double r = k * d, expect = std::exp(-r * r / (2 * L * L));
    EXPECT_NEAR(c, expect, 0.05) << "lag " << r / L << " L";
    if (c > 0.1) {
      sxy += r * r * std::log(c);
      sxx += r * r * r * r;
    }
  }
  const double Lfit = std::sqrt(-sxx / (2.0 * sxy));
  printf("[ measured ] correlation length from the empirical covariance %.5g (given %.5g)\n", Lfit, L);
  EXPECT_NEAR(Lfit / L, 1.0, 0.08);
}

TEST(HeteroField, WeibullLawOfTheFactor)
{
  // one-point law of f = F_W^-1(Phi(g)): the field at points 3 L apart (nearly independent)
  const double L = 0.01;
  for (double m : {3.0, 10.0}) {
    const HeteroField f(11, L, 2);
    std::vector<double> s;
    for (int j = 0; j < 150; j++)
      for (int i = 0; i < 150; i++) {
        const double x[3] = {3 * L * i, 3 * L * j, 0.0};
        s.push_back(weibull_from_gaussian(f.gaussian(x), m));
      }
    double mean = 0.0, var = 0.0;
    for (double v : s) mean += v;
    mean /= s.size();
    for (double v : s) var += (v - mean) * (v - mean);
    var /= s.size();
    // Weibull plot: ln(-ln(1 - F)) = m ln f (unit scale), least squares over the ranks
    std::sort(s.begin(), s.end());
    const size_t N = s.size();
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t k = 0; k < N; k++) {
      const double F = (k + 0.5) / N, X = std::log(s[k]), Y = std::log(-std::log(1.0 - F));
      sx += X, sy += Y, sxx += X * X, sxy += X * Y;
    }
    const double mfit = (N * sxy - sx * sy) / (N * sxx - sx * sx);
    const double scale = std::exp(-(sy - mfit * sx) / N / mfit);
    printf("[ measured ] m = %g: mean %.4f (law %.4f) std %.4f (law %.4f), fitted m %.3f scale %.4f\n", m, mean,
           weibull_mean(m), std::sqrt(var), weibull_std(m), mfit, scale);
    EXPECT_NEAR(mean / weibull_mean(m), 1.0, 0.02);
    EXPECT_NEAR(std::sqrt(var) / weibull_std(m), 1.0, 0.06);
    EXPECT_NEAR(mfit / m, 1.0, 0.06);
    EXPECT_NEAR(scale, 1.0, 0.02);
  }
}

TEST(HeteroField, CopulaTailsAndDeterminism)
{
  // median of the Weibull law at g = 0; monotone and finite far into both tails
  EXPECT_NEAR(weibull_from_gaussian(0.0, 4.0), std::pow(std::log(2.0), 0.25), 1e-15);
  double prev = 0.0;
  for (double g = -9.0; g <= 9.0; g += 0.25) {
    const double v = weibull_from_gaussian(g, 5.0);
    ASSERT_TRUE(std::isfinite(v) && v > prev) << g;
    prev = v;
  }
  // lower tail: F_W(f) = Phi(g) ~ small, f^m = -ln(1 - Phi) ~ Phi
  const double phi = 0.5 * std::erfc(8.0 / std::sqrt(2.0));
  EXPECT_NEAR(std::pow(weibull_from_gaussian(-8.0, 3.0), 3.0) / phi, 1.0, 1e-9);
  // a function of the position and the seed only: two instances agree bit for bit, another
  // seed differs; in 2D z does not enter
  const HeteroField a(5, 0.02, 2), b(5, 0.02, 2), c(6, 0.02, 2);
  const double x[3] = {0.0123, -0.456, 0.0}, xz[3] = {0.0123, -0.456, 9.0};
  EXPECT_EQ(a.gaussian(x), b.gaussian(x));
  EXPECT_EQ(a.gaussian(x), a.gaussian(xz));
  EXPECT_NE(a.gaussian(x), c.gaussian(x));
  // in 3D it does
  const HeteroField a3(5, 0.02, 3);
  EXPECT_NE(a3.gaussian(x), a3.gaussian(xz));
}

// ---- the pair style ------------------------------------------------------------------------------

namespace {
const double DX = 0.005;
const std::string HETERO = "hetero weibull 3 corr 0.02 seed 9";

std::string notched(double dx, const std::string &extra, bool nonlocal)
{
  const double sigt = 1e5, kic = sigt * std::sqrt(M_PI * 3 * dx / 1.156200);
  const std::string coeff =
      "2600 17e9 0.2 " + std::to_string(sigt) + " 3e6 30" + (nonlocal ? " KIc " + std::to_string(kic) : "");
  return notched_plate_commands(dx, 6, std::string("failgroup body ") + (nonlocal ? "failure nonlocal " : "") + extra,
                                coeff);
}

struct State {
  std::vector<double> y, syy, mode, tfail;
};
State snap(LAMMPS *lmp)
{
  return {gather(lmp, "x1"), gather(lmp, "syy"), gather(lmp, "mode"), gather(lmp, "tfail")};
}
}    // namespace

TEST(Hetero, FactorIsTheFieldAtTheParticleForAnySpacing)
{
  const HeteroField f(9, 0.02, 2);
  for (double dx : {DX, 0.5 * DX}) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, notched(dx, HETERO, false) + "run 0\n");
    const std::vector<double> fs = gather(lmp, "fstrength"), x = gather(lmp, "x0"), y = gather(lmp, "x1");
    close_lammps(lmp);
    ASSERT_FALSE(fs.empty());
    for (size_t i = 0; i < fs.size(); i++) {
      const double p[3] = {x[i], y[i], 0.0};
      ASSERT_EQ(fs[i], weibull_from_gaussian(f.gaussian(p), 3.0)) << "atom " << i + 1 << " dx " << dx;
    }
  }
}

TEST(Hetero, SwitchedOnAfterAHomogeneousRunDrawsEveryFactor)
{
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, notched(DX, "", false) + "run 20\n");
  run_commands(lmp, "pair_style sphfrac h " + std::to_string(1.2 * DX) + " failgroup body " + HETERO +
                        "\npair_coeff * * 2600 17e9 0.2 100000 3e6 30\npair_coeff 2 2 2600 17e9 0.2 100000 3e6 30 "
                        "prefailed\nrun 0\n");
  const std::vector<double> fs = gather(lmp, "fstrength"), x = gather(lmp, "x0"), y = gather(lmp, "x1");
  close_lammps(lmp);
  const HeteroField f(9, 0.02, 2);
  for (size_t i = 0; i < fs.size(); i++) {
    const double p[3] = {x[i], y[i], 0.0};
    ASSERT_EQ(fs[i], weibull_from_gaussian(f.gaussian(p), 3.0)) << "atom " << i + 1;
  }
}

TEST(Hetero, OffIsTheHomogeneousMaterial)
{
  for (bool nonlocal : {false, true}) {
    State st[2];
    for (int k = 0; k < 2; k++) {
      LAMMPS *lmp = open_lammps();
      run_commands(lmp, notched(DX, k ? "hetero no" : "", nonlocal) + "run 300\n");
      st[k] = snap(lmp);
      close_lammps(lmp);
    }
    ASSERT_GT(count_failed(st[0].mode), 3);
    EXPECT_EQ(st[0].mode, st[1].mode);
    EXPECT_EQ(st[0].tfail, st[1].tfail);
    EXPECT_EQ(st[0].y, st[1].y);
    EXPECT_EQ(st[0].syy, st[1].syy);
  }
}

TEST(Hetero, ChangesWhereAndWhenParticlesFail)
{
  for (bool nonlocal : {false, true}) {
    State st[2];
    for (int k = 0; k < 2; k++) {
      LAMMPS *lmp = open_lammps();
      run_commands(lmp, notched(DX, k ? HETERO : "", nonlocal) + "run 300\n");
      st[k] = snap(lmp);
      close_lammps(lmp);
    }
    printf("[ measured ] %s: %d failed homogeneous, %d heterogeneous\n", nonlocal ? "nonlocal" : "mohr/coulomb",
           count_failed(st[0].mode), count_failed(st[1].mode));
    EXPECT_GT(count_failed(st[1].mode), 0);
    EXPECT_NE(st[0].tfail, st[1].tfail);
  }
}

TEST(Hetero, RestartSplitRunMatchesUnsplitRun)
{
  const std::string file = tmp_path("hetero.restart");
  State ref, got;
  int nf_split = 0;
  const std::string resume = "comm_modify vel yes\nneighbor 0.0015 bin\nfix nve all nve\n"
                             "fix top top sphfrac/pull 0 0.01 0 ramp 1e-4\nfix bot bot sphfrac/pull 0 -0.01 0 ramp 1e-4\n";
  run_split_at_restart(notched(DX, HETERO, true), 300, 100, resume, file, [&](LAMMPS *lmp, int part) {
    if (part == 0) ref = snap(lmp);
    if (part == 1) nf_split = count_failed(snap(lmp).mode);
    if (part == 2) got = snap(lmp);
  });
  ASSERT_GT(count_failed(ref.mode), nf_split) << "failures must happen after the restart";
  EXPECT_EQ(ref.mode, got.mode);
  EXPECT_EQ(ref.tfail, got.tfail);
  EXPECT_LT(max_abs_diff(ref.y, got.y), 1e-15);
  EXPECT_LT(max_abs_diff(ref.syy, got.syy), 1e-12 * max_abs(ref.syy));
}

TEST(Hetero, ResumedRunRefusesOtherHeteroSettings)
{
  const std::string file = tmp_path("hetero_changed.restart");
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, notched(DX, HETERO, false) + "run 10\nwrite_restart " + file + "\n");
  close_lammps(lmp);
  lmp = open_lammps();
  run_commands(lmp, "read_restart " + file + "\ncomm_modify vel yes\nfix nve all nve\n");
  const std::string msg =
      error_of(lmp, "pair_style sphfrac h 0.006 failgroup body hetero weibull 3 corr 0.02 seed 10\n"
                    "pair_coeff * * 2600 17e9 0.2 100000 3e6 30\nrun 10\n");
  close_lammps(lmp);
  std::remove(file.c_str());
  EXPECT_NE(msg.find("hetero seed: 9 in the restart, 10 now"), std::string::npos) << msg;
}

TEST(Hetero, BadInputIsRefused)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"hetero gauss", "expected no or 'weibull M corr L seed S'"},
      {"hetero weibull 3 corr 0.02", "keyword 'hetero' needs 6 value(s)"},
      {"hetero weibull 0 corr 0.02 seed 1", "homogeneity index must lie in (0, 1000]"},
      {"hetero weibull 3 corr -1 seed 1", "correlation length must be > 0"},
      {"hetero weibull 3 corr 0.02 seed 0", "expected an integer >= 1"},
      {"hetero weibull 3 length 0.02 seed 1", "expected 'hetero weibull M corr L seed S'"}};
  for (const auto &c : cases) {
    LAMMPS *lmp = open_lammps();
    const std::string msg = error_of(lmp, notched(DX, c.first, false));
    close_lammps(lmp);
    EXPECT_NE(msg.find(c.second), std::string::npos) << c.first << ": " << msg;
  }
}

TEST(Mpi, HeteroOneAndTwoRanksAgree)
{
  State serial, par;
  const int me = run_on_one_and_all_ranks(notched(DX, HETERO, true) + "run 300\n",
                                          [&](LAMMPS *lmp, bool one) { (one ? serial : par) = snap(lmp); });
  if (me == 0) {
    ASSERT_GT(count_failed(serial.mode), 3);
    EXPECT_EQ(serial.mode, par.mode);
    EXPECT_EQ(serial.tfail, par.tfail);
    EXPECT_LT(max_abs_diff(serial.y, par.y), 1e-12);
    EXPECT_LT(max_abs_diff(serial.syy, par.syy), 1e-8 * max_abs(serial.syy));
  }
}
