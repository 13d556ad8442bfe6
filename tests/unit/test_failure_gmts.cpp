// Unit tests of failure nonlocal/gmts (sphfrac_failure_gmts.h): the calibration of the window
// radius, the directional window maximum on a particle lattice (uniform stress, a mode-I and a
// mode-II tip field), the gate by the particle's own stress, the choice cone and the registry entry.
#include "sphfrac_failure_models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace SPHFRAC_NS;

namespace {
// neighbours of a particle at the origin on a square lattice of spacing dx (rotated by rot),
// within R (bell weight), with the stress field f(x, y, s[3])
template <class F> std::vector<GmtsSample> lattice(double dx, double R, double rot, F f)
{
  std::vector<GmtsSample> out;
  const int n = (int) std::ceil(R / dx) + 1;
  const double c = std::cos(rot), s = std::sin(rot);
  for (int i = -n; i <= n; i++)
    for (int j = -n; j <= n; j++) {
      if (i == 0 && j == 0) continue;
      const double x = dx * (c * i - s * j), y = dx * (s * i + c * j);
      const double r2 = x * x + y * y;
      if (r2 >= R * R) continue;
      double st[3];
      f(x, y, st);
      out.push_back({x, y, nonlocal_weight(r2, R * R) * dx * dx, st[0], st[1], st[2], 0});
    }
  return out;
}
}    // namespace

TEST(FailureGmts, RadiusFactor)
{
  // recomputed constant (tools/sphfraclib/mixedmode.py window_radius_factor: 1.579187)
  EXPECT_NEAR(gmts_radius_factor(), GMTS_RADIUS_FACTOR, 2e-6);
  EXPECT_NEAR(gmts_radius(0.1e6, 1e6), GMTS_RADIUS_FACTOR * 0.01 / SPHFRAC_PI, 1e-15);
}

TEST(FailureGmts, UniformStressGivesPrincipalStress)
{
  // sigma_1 = 2 MPa along x (crack plane normal to x: crack direction theta = 90 or 270 deg)
  for (double rot : {0.0, 0.3, 0.7}) {
    auto s = lattice(1.0, 4.0, rot, [](double, double, double *st) {
      st[0] = 2e6;
      st[1] = -1e6;
      st[2] = 0.0;
    });
    double th;
    const double v = gmts_window_max(s.data(), s.size(), th);
    EXPECT_NEAR(v, 2e6, 1e-6);
    EXPECT_NEAR(std::fabs(std::sin(th)), 1.0, 1e-9);
    double t[6];
    gmts_normal_tensor(th, t);
    EXPECT_NEAR(std::fabs(t[0]), 1.0, 1e-9);    // crack normal along x
  }
}

TEST(FailureGmts, GatedByOwnStress)
{
  // a particle below sigma_t does not fire whatever its window says; at sigma_t the window decides
  EXPECT_EQ(gmts_gated_value(3e6, 0.9e6, 1e6), 0.9e6);
  EXPECT_EQ(gmts_gated_value(0.5e6, 0.9e6, 1e6), 0.5e6);
  EXPECT_EQ(gmts_gated_value(0.8e6, 1.2e6, 1e6), 0.8e6);
  EXPECT_EQ(gmts_gated_value(1.1e6, 1.0e6, 1e6), 1.1e6);
  double th;
  EXPECT_EQ(gmts_window_max(nullptr, 0, th), -HUGE_VAL);    // nothing ahead in any direction
}

TEST(FailureGmts, TipFieldsOnALattice)
{
  // the singular fields of a tip at (-dx/2, 0) (crack along -x), K chosen so that the calibrated
  // window reaches sigma_t = 1 at theta = 0 in mode I: K = sqrt(2 pi R_w) / (C_r g_I(0))
  const double ell = 1.0, Rw = GMTS_RADIUS_FACTOR * ell;
  const double K = std::sqrt(SPHFRAC_PI * ell);    // K_Ic for sigma_t = 1
  for (int mode = 1; mode <= 2; mode++) {
    double vals[3], ths[3];
    int q = 0;
    for (double dx : {0.1, 0.05, 0.025}) {
      auto field = [&](double x, double y, double *st) {
        const double X = x + 0.5 * dx, r = std::hypot(X, y), p = std::atan2(y, X);
        const double f = K / std::sqrt(2.0 * SPHFRAC_PI * r), c = std::cos(0.5 * p), sn = std::sin(0.5 * p);
        if (mode == 1) {
          st[0] = f * c * (1 - sn * std::sin(1.5 * p));
          st[1] = f * c * (1 + sn * std::sin(1.5 * p));
          st[2] = f * c * sn * std::cos(1.5 * p);
        } else {
          st[0] = -f * sn * (2 + c * std::cos(1.5 * p));
          st[1] = f * sn * c * std::cos(1.5 * p);
          st[2] = f * c * (1 - sn * std::sin(1.5 * p));
        }
      };
      auto s = lattice(dx, Rw, 0.0, field);
      vals[q] = gmts_window_max(s.data(), s.size(), ths[q]);
      q++;
    }
    if (mode == 1) {
      EXPECT_NEAR(vals[2], 1.0, 0.06) << vals[0] << " " << vals[1] << " " << vals[2];
      EXPECT_NEAR(std::sin(ths[2]), 0.0, 0.02);
    } else {
      // K_IIc / K_Ic of the window: 0.89 (continuum, tools/sphfraclib/mixedmode.py), MTS 0.866;
      // the crack kinks 70-75 deg below the crack plane (theta0 < 0 for K_II > 0)
      EXPECT_GT(vals[2], 1.0 / 0.95);
      EXPECT_LT(vals[2], 1.0 / 0.80);
      const double deg = ths[2] * 180.0 / SPHFRAC_PI - 360.0;
      EXPECT_NEAR(deg, -72.0, 5.0) << deg;
    }
  }
}

TEST(FailureGmts, TipFieldOnRotatedLattices)
{
  // mode II tip at the origin's left (crack along -x), lattices rotated by 0 ... 40 degrees about
  // the particle: the window maximum and its direction do not depend on the orientation
  const double ell = 1.0, Rw = GMTS_RADIUS_FACTOR * ell, K = std::sqrt(SPHFRAC_PI * ell), dx = 0.05;
  double v0 = 0.0, t0 = 0.0;
  for (double deg : {0.0, 10.0, 25.0, 40.0}) {
    auto s = lattice(dx, Rw, deg * SPHFRAC_PI / 180.0, [&](double x, double y, double *st) {
      const double X = x + 0.5 * dx, r = std::hypot(X, y), p = std::atan2(y, X);
      const double f = K / std::sqrt(2.0 * SPHFRAC_PI * r), c = std::cos(0.5 * p), sn = std::sin(0.5 * p);
      st[0] = -f * sn * (2 + c * std::cos(1.5 * p));
      st[1] = f * sn * c * std::cos(1.5 * p);
      st[2] = f * c * (1 - sn * std::sin(1.5 * p));
    });
    double th;
    const double v = gmts_window_max(s.data(), s.size(), th);
    if (deg == 0.0) {
      v0 = v;
      t0 = th;
    }
    EXPECT_NEAR(v / v0, 1.0, 0.02) << deg;
    EXPECT_NEAR(th, t0, 2.0 * SPHFRAC_PI / 180.0) << deg;
  }
}

TEST(FailureGmts, ChoiceConeAndRegistry)
{
  const GmtsSample ahead{1.0, 0.5, 1.0, 0, 0, 0, 0}, side{0.2, 1.0, 1.0, 0, 0, 0, 0}, behind{-1.0, 0.0, 1.0, 0, 0, 0, 0};
  EXPECT_TRUE(gmts_in_choice_cone(ahead, 0.0));
  EXPECT_FALSE(gmts_in_choice_cone(side, 0.0));
  EXPECT_FALSE(gmts_in_choice_cone(behind, 0.0));
  EXPECT_TRUE(gmts_in_choice_cone(behind, SPHFRAC_PI));
  const FailureModel *g = find_failure_model("nonlocal/gmts");
  ASSERT_NE(g, nullptr);
  EXPECT_TRUE(g->nonlocal);
  EXPECT_EQ(g->kind, FAILURE_KIND_FailureNonlocalGmts);
  EXPECT_EQ(g->ncoeff, find_failure_model("nonlocal")->ncoeff);
  FailureParams p;
  p.model = g;
  p.coeff[FailureNonlocal::SIGT] = 1e6;
  p.coeff[FailureNonlocal::KIC] = 0.1e6;
  const FailureMaterial mat{17e9, 0.2, 1, 2};
  g->derive(p, mat);
  EXPECT_NEAR(p.radius, gmts_radius(0.1e6, 1e6), 1e-15);
  EXPECT_EQ(p.sigt, 1e6);
}
