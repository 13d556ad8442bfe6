// Unit tests of failure nonlocal/gmts/shear (sphfrac_failure_gmts_shear.h): the two radii (the
// window of nonlocal/gmts, the shear disc of nonlocal/shear), the trigger (directional tension
// first, then nonlocal/shear's Mohr-Coulomb check on the disc average) and the registry entry.
#include "failure_params.h"
#include "sphfrac_failure_models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace SPHFRAC_NS;

namespace {
FailureParams params(const char *model, double sigt, double coh, double phideg, double kic)
{
  return nonlocal_params(model, sigt, coh, phideg, kic);
}
}    // namespace

TEST(FailureGmtsShear, RadiiOfTheTwoChecks)
{
  const FailureParams p = params("nonlocal/gmts/shear", 1e6, 3e6, 30.0, 0.1e6);
  const FailureParams g = params("nonlocal/gmts", 1e6, 3e6, 30.0, 0.1e6);
  const FailureParams s = params("nonlocal/shear", 1e6, 3e6, 30.0, 0.1e6);
  // the tension window of nonlocal/gmts, the shear disc of nonlocal/shear: same numbers
  EXPECT_EQ(p.radius, g.radius);
  EXPECT_EQ(p.radius_shear, s.radius);
  EXPECT_EQ(p.sigt, g.sigt);
  EXPECT_EQ(p.cphi, s.cphi);
  EXPECT_EQ(p.sphi, s.sphi);
  EXPECT_GT(p.radius, p.radius_shear);    // the pair style sums both over the window's disc
  // the other criteria have no separate shear disc
  EXPECT_EQ(g.radius_shear, 0.0);
  EXPECT_EQ(s.radius_shear, 0.0);
  // from G_f as well
  FailureParams q;
  q.model = find_failure_model("nonlocal/gmts/shear");
  q.coeff[FailureNonlocal::SIGT] = 1e6;
  q.coeff[FailureNonlocal::COH] = 3e6;
  q.coeff[FailureNonlocal::GF] = 0.1e6 * 0.1e6 / 17e9;
  q.model->derive(q, FailureMaterial{17e9, 0.2, PLANE_STRESS, 2});
  EXPECT_NEAR(q.radius_shear, s.radius, 1e-12 * s.radius);
}

TEST(FailureGmtsShear, TensionByTheWindowThenShearOfTheDisc)
{
  const double c = 3e6, phi = 30.0 * SPHFRAC_PI / 180.0;
  const FailureParams p = params("nonlocal/gmts/shear", 1e6, c, 30.0, 0.1e6);
  const double ucs = mc_ucs(c, phi);
  // the window value decides tension, whatever the disc average
  EXPECT_EQ(FailureNonlocalGmtsShear::trigger(1e6, -5e6, -20e6, p), MODE_TENSILE);
  EXPECT_EQ(FailureNonlocalGmtsShear::trigger(1e6, 0.0, -2.0 * ucs, p), MODE_TENSILE);
  // below it: shear where the disc average's Mohr circle reaches the envelope (uniaxial: the UCS)
  EXPECT_EQ(FailureNonlocalGmtsShear::trigger(0.999e6, 0.0, -1.001 * ucs, p), MODE_SHEAR);
  EXPECT_EQ(FailureNonlocalGmtsShear::trigger(0.999e6, 0.0, -0.999 * ucs, p), MODE_INTACT);
  EXPECT_EQ(FailureNonlocalGmtsShear::trigger(-HUGE_VAL, 0.0, -1.001 * ucs, p), MODE_SHEAR);
  // a disc average above sigma_t is not a tension trigger here (the window is the tension check)
  EXPECT_EQ(FailureNonlocalGmtsShear::trigger(0.5e6, 1.2e6, -1e6, p), MODE_INTACT);
  // the shear part is nonlocal/shear's check of the same average wherever that is not tensile
  const FailureParams s = params("nonlocal/shear", 1e6, c, 30.0, 0.1e6);
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> u(-30e6, 2e6);
  for (int k = 0; k < 2000; k++) {
    double a = u(gen), b = u(gen);
    if (a < b) std::swap(a, b);
    FailureInput in;
    in.s1 = in.s1avg = a;
    in.s3 = in.s3avg = b;
    const int ref = FailureNonlocalShear::check(in, s);
    EXPECT_EQ(FailureNonlocalGmtsShear::trigger(-HUGE_VAL, a, b, p), ref == MODE_SHEAR ? MODE_SHEAR : MODE_INTACT);
    // and a particle decided locally is checked as under nonlocal/shear
    EXPECT_EQ(FailureNonlocalGmtsShear::check(in, p), ref);
  }
}

TEST(FailureGmtsShear, Registry)
{
  const FailureModel *m = find_failure_model("nonlocal/gmts/shear");
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->nonlocal);
  EXPECT_FALSE(m->has_intact_bound);
  EXPECT_EQ(m->kind, FAILURE_KIND_FailureNonlocalGmtsShear);
  EXPECT_EQ(m->ncoeff, find_failure_model("nonlocal/gmts")->ncoeff);
  EXPECT_TRUE(failure_uses_gmts_window(m->kind));
  EXPECT_TRUE(failure_uses_nonlocal_shear(m->kind));
  EXPECT_TRUE(failure_uses_gmts_window(FAILURE_KIND_FailureNonlocalGmts));
  EXPECT_FALSE(failure_uses_nonlocal_shear(FAILURE_KIND_FailureNonlocalGmts));
  EXPECT_FALSE(failure_uses_gmts_window(FAILURE_KIND_FailureNonlocalShear));
  EXPECT_TRUE(failure_uses_nonlocal_shear(FAILURE_KIND_FailureNonlocalShear));
  EXPECT_FALSE(failure_uses_gmts_window(FAILURE_KIND_FailureNonlocal));
  EXPECT_FALSE(failure_uses_nonlocal_shear(FAILURE_KIND_FailureNonlocal));
  // needs the toughness like the criteria it is made of
  FailureParams q = params("nonlocal/gmts/shear", 1e6, 3e6, 30.0, 0.1e6);
  q.coeff[FailureNonlocal::KIC] = 0.0;
  EXPECT_NE(m->validate(q, 1).find("KIc"), std::string::npos);
  EXPECT_NE(failure_model_names().find("nonlocal/gmts/shear"), std::string::npos);
}
