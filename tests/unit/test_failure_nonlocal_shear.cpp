// Unit tests of failure nonlocal/shear (sphfrac_failure_nonlocal_shear.h): the shear ratio against
// failure_mode_cs in uniaxial and confined compression, its convexity (the bound that lets the pair
// style evaluate the average only near particles whose own ratio reaches 1), the check on the
// averaged stress and the registry entry.
#include "failure_params.h"
#include "sphfrac_failure_models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace SPHFRAC_NS;

namespace {
FailureParams shear_params(double sigt, double coh, double phideg, double kic)
{
  return nonlocal_params("nonlocal/shear", sigt, coh, phideg, kic);
}
FailureInput averaged(double s1, double s3)
{
  FailureInput in;
  in.s1 = in.s1avg = s1;
  in.s3 = in.s3avg = s3;
  return in;
}
}    // namespace

TEST(FailureNonlocalShear, RatioIsMohrCoulomb)
{
  const double c = 3e6, phi = 30.0 * SPHFRAC_PI / 180.0;
  const FailureParams p = shear_params(1e6, c, 30.0, 0.15e6);
  // uniaxial compression: q = 1 at the UCS 2c cos(phi)/(1 - sin(phi)) = 10.392 MPa
  const double ucs = mc_ucs(c, phi);
  EXPECT_NEAR(FailureNonlocalShear::ratio(0.0, -ucs, p), 1.0, 1e-12);
  EXPECT_EQ(FailureNonlocalShear::check(averaged(0.0, -0.999 * ucs), p), MODE_INTACT);
  EXPECT_EQ(FailureNonlocalShear::check(averaged(0.0, -1.001 * ucs), p), MODE_SHEAR);
  // confined: s1 = -2 MPa, strength s3 = -(ucs + 2 MPa (1 + sin)/(1 - sin)) = -(10.392 + 6) MPa
  const double s3f = -(ucs + 2e6 * (1.0 + std::sin(phi)) / (1.0 - std::sin(phi)));
  EXPECT_NEAR(FailureNonlocalShear::ratio(-2e6, s3f, p), 1.0, 1e-12);
  EXPECT_EQ(FailureNonlocalShear::check(averaged(-2e6, 0.999 * s3f), p), MODE_INTACT);
  EXPECT_EQ(FailureNonlocalShear::check(averaged(-2e6, 1.001 * s3f), p), MODE_SHEAR);
  // tension cut-off on the average: s1avg >= sigma_t is tensile, whatever the shear ratio
  EXPECT_EQ(FailureNonlocalShear::check(averaged(1.0e6, -20e6), p), MODE_TENSILE);
  EXPECT_EQ(FailureNonlocalShear::check(averaged(0.999e6, 0.0), p), MODE_INTACT);
  // the same decision as the local Mohr-Coulomb check of the same principal stresses
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-30e6, 2e6);
  for (int k = 0; k < 2000; k++) {
    double a = u(gen), b = u(gen);
    if (a < b) std::swap(a, b);
    EXPECT_EQ(FailureNonlocalShear::check(averaged(a, b), p),
              failure_mode_cs(a, b, 1e6, c, std::cos(phi), std::sin(phi)));
  }
}

TEST(FailureNonlocalShear, RatioOfAverageIsBounded)
{
  // the ratio's numerator is convex in the stress tensor: the ratio of a weighted average of
  // stresses is at most the largest ratio of the averaged stresses (2D: principal values of xx yy xy)
  const FailureParams p = shear_params(1e6, 3e6, 30.0, 0.15e6);
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-20e6, 5e6), w(0.0, 1.0);
  for (int trial = 0; trial < 500; trial++) {
    double avg[6] = {0, 0, 0, 0, 0, 0}, wsum = 0.0, qmax = -HUGE_VAL;
    for (int j = 0; j < 8; j++) {
      double s[6] = {u(gen), u(gen), 0.0, 0.5 * u(gen), 0.0, 0.0};
      double s1, s3;
      principal_extremes(s, PLANE_STRESS, s1, s3);
      qmax = std::fmax(qmax, FailureNonlocalShear::ratio(s1, s3, p));
      const double wj = w(gen);
      for (int q = 0; q < 6; q++) avg[q] += wj * s[q];
      wsum += wj;
    }
    for (int q = 0; q < 6; q++) avg[q] /= wsum;
    double a1, a3;
    principal_extremes(avg, PLANE_STRESS, a1, a3);
    EXPECT_LE(FailureNonlocalShear::ratio(a1, a3, p), qmax * (1.0 + 1e-12) + 1e-12) << trial;
  }
}

TEST(FailureNonlocalShear, Registry)
{
  const FailureModel *m = find_failure_model("nonlocal/shear");
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->nonlocal);
  EXPECT_FALSE(m->has_intact_bound);
  EXPECT_EQ(m->kind, FAILURE_KIND_FailureNonlocalShear);
  EXPECT_EQ(m->ncoeff, find_failure_model("nonlocal")->ncoeff);
  // same averaging radius as failure nonlocal: one material length for tension and shear
  const FailureParams p = shear_params(1e6, 3e6, 30.0, 0.15e6);
  EXPECT_NEAR(p.radius, nonlocal_radius(0.15e6, 1e6, 2), 1e-15);
  // needs the toughness like failure nonlocal
  FailureParams q = p;
  q.coeff[FailureNonlocal::KIC] = 0.0;
  EXPECT_NE(m->validate(q, 1).find("KIc"), std::string::npos);
  EXPECT_TRUE(nonlocal_shear_chosen_fails(1.0));
  EXPECT_FALSE(nonlocal_shear_chosen_fails(0.999));
}
