// Unit tests of the pure physics functions of USER-SPHFRAC.
#include "sphfrac_kernels.h"
#include "sphfrac_physics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

using namespace SPHFRAC_NS;

// integral of W over the plane / space by the midpoint rule in polar / spherical shells
static double kernel_integral(int kernel, int dim, double h)
{
  const int n = 20000;
  const double rmax = 2.0 * h, dr = rmax / n;
  double sum = 0.0;
  for (int k = 0; k < n; k++) {
    const double r = (k + 0.5) * dr;
    const double shell = (dim == 2) ? 2.0 * SPHFRAC_PI * r : 4.0 * SPHFRAC_PI * r * r;
    sum += kernel_value(kernel, dim, r, h) * shell * dr;
  }
  return sum;
}

TEST(Kernel, NormalisedIn2DAnd3D)
{
  for (int kernel : {KERNEL_CUBIC, KERNEL_WENDLAND})
    for (int dim : {2, 3}) EXPECT_NEAR(kernel_integral(kernel, dim, 0.0036), 1.0, 1e-6) << kernel << " " << dim;
}

TEST(Kernel, CompactSupportIsTwoH)
{
  const double h = 0.01;
  for (int kernel : {KERNEL_CUBIC, KERNEL_WENDLAND}) {
    EXPECT_GT(kernel_value(kernel, 2, 1.999 * h, h), 0.0);
    EXPECT_EQ(kernel_value(kernel, 2, 2.0 * h, h), 0.0);
    EXPECT_EQ(kernel_deriv(kernel, 3, 2.5 * h, h), 0.0);
  }
}

TEST(Kernel, DerivativeMatchesFiniteDifference)
{
  const double h = 0.003;
  for (int kernel : {KERNEL_CUBIC, KERNEL_WENDLAND})
    for (double q : {0.1, 0.5, 0.99, 1.01, 1.5, 1.9}) {
      const double r = q * h, e = 1e-7 * h;
      const double fd = (kernel_value(kernel, 2, r + e, h) - kernel_value(kernel, 2, r - e, h)) / (2 * e);
      EXPECT_NEAR(kernel_deriv(kernel, 2, r, h), fd, 1e-6 * std::fabs(fd) + 1e-3) << kernel << " q=" << q;
      EXPECT_LT(kernel_deriv(kernel, 2, r, h), 0.0);
    }
}

TEST(Kernel, CubicValueAtOrigin)
{
  const double h = 2.0;
  EXPECT_NEAR(kernel_value(KERNEL_CUBIC, 2, 0.0, h), 10.0 / (7.0 * SPHFRAC_PI * 4.0), 1e-14);
  EXPECT_NEAR(kernel_value(KERNEL_WENDLAND, 3, 0.0, h), 21.0 / (16.0 * SPHFRAC_PI * 8.0), 1e-14);
}

TEST(Elastic, ConstantsFromTheMethodNotes)
{
  const Elastic ps = elastic_constants(17e9, 0.2, 2500.0, PLANE_STRESS);
  const Elastic pe = elastic_constants(17e9, 0.2, 2500.0, PLANE_STRAIN);
  EXPECT_NEAR(ps.lambda, 3.54e9, 0.01e9);
  EXPECT_NEAR(pe.lambda, 4.72e9, 0.01e9);
  EXPECT_NEAR(ps.G, 7.08e9, 0.01e9);
  EXPECT_NEAR(ps.cp, 2661.0, 1.0);
  EXPECT_NEAR(pe.cp, 2749.0, 1.0);
  // plane-stress P-wave modulus is E/(1-nu^2)
  EXPECT_NEAR(ps.lambda + 2 * ps.G, 17e9 / (1 - 0.04), 1.0);
}

TEST(StressRate, UniaxialStressInPlaneStress)
{
  // strain rates of a uniaxial stress state: d_yy = r, d_xx = -nu r
  const double E = 17e9, nu = 0.2, r = 1e-3;
  const Elastic el = elastic_constants(E, nu, 2600.0, PLANE_STRESS);
  double L[3][3] = {{-nu * r, 0, 0}, {0, r, 0}, {0, 0, 0}};
  double s[6] = {0, 0, 0, 0, 0, 0}, ds[6];
  stress_rate(L, s, el, PLANE_STRESS, ds);
  EXPECT_NEAR(ds[1], E * r, 1e-6 * E * r);
  EXPECT_NEAR(ds[0], 0.0, 1e-9 * E * r);
  EXPECT_EQ(ds[2], 0.0);
}

TEST(StressRate, PlaneStrainOutOfPlaneStress)
{
  const Elastic el = elastic_constants(17e9, 0.2, 2600.0, PLANE_STRAIN);
  double L[3][3] = {{1e-3, 0, 0}, {0, 2e-3, 0}, {0, 0, 0}};
  double s[6] = {0, 0, 0, 0, 0, 0}, ds[6];
  stress_rate(L, s, el, PLANE_STRAIN, ds);
  EXPECT_NEAR(ds[2], 0.2 * (ds[0] + ds[1]), 1e-6 * ds[2]);
}

TEST(StressRate, JaumannSpinRotatesWithoutChangingInvariants)
{
  // pure rigid rotation: stress must rotate, keeping trace and the principal values
  const Elastic el = elastic_constants(17e9, 0.2, 2600.0, PLANE_STRESS);
  const double w = 1.0, dt = 1e-5;
  double L[3][3] = {{0, w, 0}, {-w, 0, 0}, {0, 0, 0}};
  double s[6] = {3e6, -1e6, 0, 0.5e6, 0, 0};
  double p1, p2, th;
  principal_2d(s[0], s[1], s[3], p1, p2, th);
  const int nstep = 10000;    // rotate by 0.1 rad
  for (int n = 0; n < nstep; n++) {
    double ds[6];
    stress_rate(L, s, el, PLANE_STRESS, ds);
    for (int k = 0; k < 6; k++) s[k] += dt * ds[k];
  }
  double q1, q2, th2;
  principal_2d(s[0], s[1], s[3], q1, q2, th2);
  EXPECT_NEAR(q1, p1, 1e-4 * p1);
  EXPECT_NEAR(q2, p2, 1e-4 * std::fabs(p2));
  EXPECT_NEAR(std::fabs(th2 - th), 0.1, 1e-4);
}

TEST(StressRate, ThreeDimensionalMatchesPlaneStrainInPlane)
{
  const Elastic e3 = elastic_constants(17e9, 0.2, 2600.0, SOLID_3D);
  const Elastic e2 = elastic_constants(17e9, 0.2, 2600.0, PLANE_STRAIN);
  double L[3][3] = {{1e-3, 2e-4, 0}, {-5e-4, -3e-4, 0}, {0, 0, 0}};
  double s[6] = {1e6, -2e6, 0.2e6, 3e5, 0, 0}, d3[6], d2[6];
  stress_rate(L, s, e3, SOLID_3D, d3);
  stress_rate(L, s, e2, PLANE_STRAIN, d2);
  for (int k : {0, 1, 3}) EXPECT_NEAR(d3[k], d2[k], 1e-6 * std::fabs(d2[k]) + 1e-3) << k;
  EXPECT_NEAR(d3[4], 0.0, 1e-9);
}

TEST(Kernel, BranchFreeInsideEqualsKernelEval)
{
  // the pair loops' select-based evaluation gives the same bits as kernel_eval inside the support
  const double h = 0.0036;
  for (int kernel : {KERNEL_CUBIC, KERNEL_WENDLAND})
    for (int dim : {2, 3}) {
      const double norm = kernel_norm(kernel, dim, h);
      for (int k = 0; k <= 4000; k++) {
        const double q = 2.0 * k / 4000.0;
        double w1, d1, w2, d2;
        kernel_eval(kernel, q, norm, 1.0 / h, w1, d1);
        kernel_eval_inside(kernel, q, norm, 1.0 / h, w2, d2);
        EXPECT_EQ(w1, w2) << kernel << " q=" << q;
        EXPECT_EQ(d1, d2) << kernel << " q=" << q;
      }
    }
}

TEST(Principal, ValuesWithoutAngleEqualPrincipal2d)
{
  const double cases[][3] = {{2.0, 0.0, 1.0}, {-3e6, 1e5, 2e6}, {0.0, 0.0, 0.0}, {1e6, 1e6, -4e5}};
  for (const auto &c : cases) {
    double s1, s2, th, v1, v2;
    principal_2d(c[0], c[1], c[2], s1, s2, th);
    principal_2d_values(c[0], c[1], c[2], v1, v2);
    EXPECT_EQ(s1, v1);
    EXPECT_EQ(s2, v2);
  }
}

TEST(Failure, FrictionAngleCacheFollowsTheAngle)
{
  // alternating friction angles (two materials): every call sees the cos/sin of its own angle
  const double coh = 3e6, st = 1e6;
  for (int rep = 0; rep < 3; rep++)
    for (double deg : {30.0, 0.0, 45.0, 30.0}) {
      const double phi = deg * SPHFRAC_PI / 180.0;
      double c, s;
      cos_sin_cached(phi, c, s);
      EXPECT_EQ(c, std::cos(phi));
      EXPECT_EQ(s, std::sin(phi));
      // just inside and just outside the Mohr-Coulomb envelope at mean stress 2e7 (compression)
      const double env = coh * std::cos(phi) + 2e7 * std::sin(phi);
      EXPECT_EQ(failure_mode(-2e7 + 0.999 * env, -2e7 - 0.999 * env, st, coh, phi), MODE_INTACT) << deg;
      EXPECT_EQ(failure_mode(-2e7 + 1.001 * env, -2e7 - 1.001 * env, st, coh, phi), MODE_SHEAR) << deg;
    }
}

TEST(Principal, TwoDimensionalValues)
{
  double s1, s2, th;
  principal_2d(2.0, 0.0, 1.0, s1, s2, th);
  EXPECT_NEAR(s1, 1.0 + std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s2, 1.0 - std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(th, SPHFRAC_PI / 8.0, 1e-12);
  principal_2d(0.0, 5.0, 0.0, s1, s2, th);
  EXPECT_NEAR(s1, 5.0, 1e-12);
  EXPECT_NEAR(std::fabs(th), SPHFRAC_PI / 2.0, 1e-12);
}

TEST(Principal, JacobiDiagonalisesSymmetric3x3)
{
  const double A[3][3] = {{4, 1, -2}, {1, 2, 0.5}, {-2, 0.5, -1}};
  double ev[3], V[3][3];
  jacobi_sym3(A, ev, V);
  EXPECT_NEAR(ev[0] + ev[1] + ev[2], 5.0, 1e-10);
  for (int k = 0; k < 3; k++)
    for (int a = 0; a < 3; a++) {
      double av = 0.0;
      for (int b = 0; b < 3; b++) av += A[a][b] * V[b][k];
      EXPECT_NEAR(av, ev[k] * V[a][k], 1e-10);
    }
  double smax, smin;
  const double s[6] = {4, 2, -1, 1, -2, 0.5};
  principal_extremes(s, SOLID_3D, smax, smin);
  EXPECT_NEAR(smax, std::max(ev[0], std::max(ev[1], ev[2])), 1e-10);
  EXPECT_NEAR(smin, std::min(ev[0], std::min(ev[1], ev[2])), 1e-10);
}

// reference: the artificial stress from the Jacobi eigen-decomposition
static void artificial_stress_jacobi(const double s[6], double rho, double eps, double r[6])
{
  const double f = -eps / (rho * rho);
  double A[3][3] = {{s[0], s[3], s[4]}, {s[3], s[1], s[5]}, {s[4], s[5], s[2]}};
  double ev[3], V[3][3];
  jacobi_sym3(A, ev, V);
  double R[3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double sum = 0.0;
      for (int k = 0; k < 3; k++) sum += V[a][k] * ((ev[k] > 0.0) ? f * ev[k] : 0.0) * V[b][k];
      R[a][b] = sum;
    }
  const double out[6] = {R[0][0], R[1][1], R[2][2], R[0][1], R[0][2], R[1][2]};
  for (int k = 0; k < 6; k++) r[k] = out[k];
}

// reproducible uniform numbers in [-1, 1) (64-bit LCG) for the randomised comparisons below
struct Uniform11 {
  unsigned long long state;
  double operator()()
  {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return ((state >> 11) * (1.0 / 9007199254740992.0)) * 2.0 - 1.0;
  }
};

TEST(Principal, ClosedFormEigenvaluesMatchJacobi)
{
  // random symmetric stresses of all sign patterns, near-uniaxial, near-degenerate and diagonal ones
  Uniform11 rnd{12345};
  double worst_ev = 0.0, worst_as = 0.0;
  for (int n = 0; n < 20000; n++) {
    double s[6];
    const int kind = n % 5;
    for (int k = 0; k < 6; k++) s[k] = 1e6 * rnd();
    if (kind == 1) for (int k = 3; k < 6; k++) s[k] *= 1e-9;                 // nearly diagonal
    if (kind == 2) { s[1] = s[0] * (1 + 1e-12); s[3] = s[4] = s[5] = 1e-3; } // near double root
    if (kind == 3) { s[0] = 2e6; s[1] = s[2] = 1e-4 * rnd(); s[3] = s[4] = s[5] = 1e-3 * rnd(); }
    if (kind == 4) s[3] = s[4] = s[5] = 0.0;                                 // diagonal
    double A[3][3] = {{s[0], s[3], s[4]}, {s[3], s[1], s[5]}, {s[4], s[5], s[2]}};
    double evj[3], V[3][3], ev[3];
    jacobi_sym3(A, evj, V);
    std::sort(evj, evj + 3, [](double a, double b) { return a > b; });
    sym3_eigenvalues(s, ev);
    double norm = 0.0;
    for (int k = 0; k < 6; k++) norm = std::max(norm, std::fabs(s[k]));
    for (int k = 0; k < 3; k++) worst_ev = std::max(worst_ev, std::fabs(ev[k] - evj[k]) / norm);
    if (kind == 4) for (int k = 0; k < 3; k++) EXPECT_EQ(ev[k], evj[k]);
    double r[6], rj[6];
    artificial_stress(s, 2600.0, 0.3, SOLID_3D, r);
    artificial_stress_jacobi(s, 2600.0, 0.3, rj);
    const double scale = 0.3 * norm / (2600.0 * 2600.0);
    for (int k = 0; k < 6; k++) worst_as = std::max(worst_as, std::fabs(r[k] - rj[k]) / scale);
  }
  printf("[ measured ] closed form vs Jacobi: eigenvalues %.3g, artificial stress %.3g (relative to |s|)\n",
         worst_ev, worst_as);
  EXPECT_LT(worst_ev, 1e-13);
  EXPECT_LT(worst_as, 1e-9);
}

// symmetric test stresses (layout xx yy zz xy xz yz) of many kinds, R diag(l) R^T with a random
// rotation R where rotated: general entries, diagonal, double and triple roots, all negative, all
// positive, mixed signs with one eigenvalue near zero (the definite / indefinite boundary), near
// uniaxial, zero; scaled over 1e-3 .. 1e9
static void test_stress(Uniform11 &rnd, int kind, double s[6])
{
  const double scale = std::pow(10.0, -3.0 + 12.0 * 0.5 * (rnd() + 1.0));
  double l[3] = {rnd(), rnd(), rnd()};
  bool rotate = true;
  switch (kind) {
    case 0: for (int k = 0; k < 6; k++) s[k] = scale * rnd(); return;
    case 1: rotate = false; break;
    case 2: l[1] = l[0]; break;
    case 3: l[1] = l[2] = l[0]; break;
    case 4: for (double &x : l) x = -std::fabs(x) - 1e-3; break;
    case 5: for (double &x : l) x = std::fabs(x) + 1e-3; break;
    case 6: l[0] = std::fabs(l[0]) + 0.1; l[1] = -std::fabs(l[1]) - 0.1; l[2] = 1e-13 * rnd(); break;
    case 7: l[0] = 1.0; l[1] = 1e-3 * rnd(); l[2] = 1e-3 * rnd(); break;
    default: for (int k = 0; k < 6; k++) s[k] = 0.0; return;
  }
  double q[4] = {rnd(), rnd(), rnd(), rnd()};
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double &x : q) x /= qn;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                    {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                    {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  if (!rotate)
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) R[a][b] = (a == b) ? 1.0 : 0.0;
  double S[3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double sum = 0.0;
      for (int k = 0; k < 3; k++) sum += R[a][k] * scale * l[k] * R[b][k];
      S[a][b] = sum;
    }
  s[0] = S[0][0]; s[1] = S[1][1]; s[2] = S[2][2];
  s[3] = 0.5 * (S[0][1] + S[1][0]); s[4] = 0.5 * (S[0][2] + S[2][0]); s[5] = 0.5 * (S[1][2] + S[2][1]);
}
static constexpr int TEST_STRESS_KINDS = 9;

static bool same_bits(const double *a, const double *b, int n)
{
  return std::memcmp(a, b, sizeof(double) * n) == 0;
}

TEST(Principal, EigenBoundsHoldForTheComputedEigenvalues)
{
  Uniform11 rnd{4242};
  int n = 0;
  double tight = 0.0;
  for (int k = 0; k < 40000; k++) {
    double s[6], ev[3], hi, lo;
    const int kind = k % TEST_STRESS_KINDS;
    test_stress(rnd, kind, s);
    sym3_eigenvalues(s, ev);
    ASSERT_TRUE(sym3_eigen_bounds(s, hi, lo)) << k;
    n++;
    for (int q = 0; q < 3; q++) {
      EXPECT_LE(ev[q], hi) << k;
      EXPECT_GE(ev[q], lo) << k;
    }
    // Gershgorin: exact for diagonal matrices up to the margin
    double sum = std::fabs(s[0]) + std::fabs(s[1]) + std::fabs(s[2]);
    for (int q = 3; q < 6; q++) sum += 2.0 * std::fabs(s[q]);
    if (kind == 1) {
      EXPECT_NEAR(hi, ev[0], 2e-10 * sum);
      EXPECT_NEAR(lo, ev[2], 2e-10 * sum);
    }
    tight = std::max(tight, (hi - ev[0]) / sum);
  }
  EXPECT_EQ(n, 40000);
  printf("[ measured ] eigenvalue bounds: %d matrices, largest gap hi - ev[0] = %.3g of sum |s|\n", n, tight);
  // deviatoric parts down to 1e-69 (absolute) on a large mean stress: the bounds still hold
  for (int k = 0; k < 2000; k++) {
    double s[6], ev[3], hi, lo;
    const double mean = 1e6 * rnd(), d = std::pow(10.0, -69.0 + 70.0 * 0.5 * (rnd() + 1.0));
    for (int q = 0; q < 6; q++) s[q] = (q < 3 ? mean : 0.0) + d * rnd();
    sym3_eigenvalues(s, ev);
    ASSERT_TRUE(sym3_eigen_bounds(s, hi, lo)) << k;
    EXPECT_LE(ev[0], hi) << k;
    EXPECT_GE(ev[2], lo) << k;
  }
  // no bounds where they could not be trusted: a deviatoric part below 1e-70, huge or non-finite
  // entries; diagonal ones are always exact
  double hi, lo, ev[3];
  const double flat[6] = {1e6, 1e6, 1e6, 1e-100, 2e-100, -1e-100};
  sym3_eigenvalues(flat, ev);
  EXPECT_FALSE(sym3_eigen_bounds(flat, hi, lo));
  const double tiny[6] = {1e-150, 0, 0, 1e-151, 0, 0}, huge[6] = {1e150, 0, 0, 0, 0, 0};
  const double bad[6] = {1.0, NAN, 0, 0, 0, 0}, inf[6] = {INFINITY, 0, 0, 0, 0, 0};
  EXPECT_FALSE(sym3_eigen_bounds(tiny, hi, lo));
  EXPECT_FALSE(sym3_eigen_bounds(huge, hi, lo));
  EXPECT_FALSE(sym3_eigen_bounds(bad, hi, lo));
  EXPECT_FALSE(sym3_eigen_bounds(inf, hi, lo));
  const double tinydiag[6] = {1e-300, -2e-300, 0, 0, 0, 0};
  ASSERT_TRUE(sym3_eigen_bounds(tinydiag, hi, lo));
  sym3_eigenvalues(tinydiag, ev);
  EXPECT_EQ(ev[0], 1e-300);
  EXPECT_EQ(ev[2], -2e-300);
  EXPECT_GE(hi, ev[0]);
  EXPECT_LE(lo, ev[2]);
}

TEST(Principal, EigenvaluesStayFiniteForTinyAndHugeStresses)
{
  // far ahead of the loading wave of a large specimen the stress is tiny, but not zero: 1e-82 Pa
  // (this one, from a 180^3 block after 18 steps) made the fourth powers of the eigenvector's
  // cross products underflow, and the eigenvalues and the artificial stress NaN
  const double wave_tail[6] = {3.52e-82, 8.07e-82, 2.32e-82, -2.64e-82, 4.98e-84, -9.97e-84};
  double ev[3], r[6], smax, smin;
  sym3_eigenvalues(wave_tail, ev);
  const double A[3][3] = {{wave_tail[0], wave_tail[3], wave_tail[4]},
                          {wave_tail[3], wave_tail[1], wave_tail[5]},
                          {wave_tail[4], wave_tail[5], wave_tail[2]}};
  double evj[3], V[3][3];
  jacobi_sym3(A, evj, V);
  std::sort(evj, evj + 3, [](double a, double b) { return a > b; });
  for (int k = 0; k < 3; k++) EXPECT_NEAR(ev[k], evj[k], 1e-13 * 8.07e-82) << k;
  artificial_stress(wave_tail, 2600.0, 0.3, SOLID_3D, r);
  for (int k = 0; k < 6; k++) EXPECT_TRUE(std::isfinite(r[k])) << k;
  principal_extremes_artificial(wave_tail, 2600.0, 0.3, SOLID_3D, smax, smin, r);
  EXPECT_EQ(smax, ev[0]);
  EXPECT_EQ(smin, ev[2]);
  for (int k = 0; k < 6; k++) EXPECT_TRUE(std::isfinite(r[k])) << k;

  // scaling by a power of two is exact: a stress far outside the working range gives the scaled
  // eigenvalues of the same stress inside it, bit for bit, and the same artificial stress
  Uniform11 rnd{4242};
  for (int n = 0; n < 2000; n++) {
    double s[6];
    for (int k = 0; k < 6; k++) s[k] = 1e6 * rnd();
    double ev0[3], r0[6];
    sym3_eigenvalues(s, ev0);
    artificial_stress(s, 2600.0, 0.3, SOLID_3D, r0);
    for (int e : {-1050, -900, -300, 300, 900}) {
      double ss[6], evs[3], rs[6];
      for (int k = 0; k < 6; k++) ss[k] = std::ldexp(s[k], e);
      sym3_eigenvalues(ss, evs);
      artificial_stress(ss, 2600.0, 0.3, SOLID_3D, rs);
      for (int k = 0; k < 3; k++) {
        ASSERT_TRUE(std::isfinite(evs[k])) << n << " " << e;
        // (below 2^-1022 the entries themselves are rounded: there the eigenvalues to their precision)
        if (e > -1000) EXPECT_EQ(evs[k], std::ldexp(ev0[k], e)) << n << " " << e << " " << k;
        else EXPECT_NEAR(evs[k], std::ldexp(ev0[k], e), std::ldexp(1e-6 * 1e6, e) + 1e-320) << n << " " << k;
      }
      for (int k = 0; k < 6; k++) {
        ASSERT_TRUE(std::isfinite(rs[k])) << n << " " << e;
        if (e > -1000) EXPECT_EQ(rs[k], std::ldexp(r0[k], e)) << n << " " << e << " " << k;
      }
    }
  }

  // a nearly isotropic stress: the deviator (1e-100) far below the mean (1e6); before the rows of
  // the eigenvector problem were scaled, NaN
  const double flat[6] = {1e6, 1e6, 1e6, 1e-100, 2e-100, -1e-100};
  sym3_eigenvalues(flat, ev);
  for (int k = 0; k < 3; k++) EXPECT_DOUBLE_EQ(ev[k], 1e6) << k;
  artificial_stress(flat, 2600.0, 0.3, SOLID_3D, r);
  for (int k = 0; k < 6; k++) EXPECT_TRUE(std::isfinite(r[k])) << k;
}

// artificial_stress() without the shortcut of definite stresses: the eigenvalues, then the branches
static void artificial_stress_eigen(const double s[6], double rho, double eps, double r[6])
{
  double ev[3];
  sym3_eigenvalues(s, ev);
  artificial_stress_sym3(s, ev, -eps / (rho * rho), r);
}

TEST(ArtificialStress, DefiniteShortcutGivesTheSameBits)
{
  // the shortcut (all principal values provably positive: f s; none positive: 0) gives exactly what
  // the eigenvalue branches give, on definite, near-definite, degenerate and indefinite stresses
  Uniform11 rnd{99};
  int pos = 0, neg = 0, n = 0;
  for (int k = 0; k < 40000; k++) {
    double s[6], r[6], re[6], hi, lo;
    test_stress(rnd, k % TEST_STRESS_KINDS, s);
    const double rho = 2000.0 + 1000.0 * rnd();
    artificial_stress(s, rho, 0.3, SOLID_3D, r);
    artificial_stress_eigen(s, rho, 0.3, re);
    EXPECT_TRUE(same_bits(r, re, 6)) << k;
    n++;
    if (sym3_eigen_bounds(s, hi, lo)) {
      pos += lo > 0.0;
      neg += hi <= 0.0;
    }
  }
  printf("[ measured ] artificial stress: %d stresses, shortcut taken for %d positive definite ones and %d "
         "with no positive principal value\n", n, pos, neg);
  EXPECT_GT(pos, 4000);
  EXPECT_GT(neg, 4000);
}

TEST(ArtificialStress, WithPrincipalExtremesGivesTheSameBits)
{
  // one eigen-decomposition for the failure check and the artificial stress: the same bits as
  // principal_extremes() and artificial_stress() apart, 3D and both 2D states
  Uniform11 rnd{2027};
  for (int planar : {SOLID_3D, PLANE_STRESS, PLANE_STRAIN})
    for (int k = 0; k < 30000; k++) {
      double s[6];
      test_stress(rnd, k % TEST_STRESS_KINDS, s);
      if (planar == PLANE_STRESS) s[2] = s[4] = s[5] = 0.0;
      if (planar == PLANE_STRAIN) s[4] = s[5] = 0.0;
      const double rho = 2600.0 * (1.0 + 0.01 * rnd());
      double smax, smin, r[6], smax2, smin2, r2[6];
      principal_extremes_artificial(s, rho, 0.3, planar, smax, smin, r);
      principal_extremes(s, planar, smax2, smin2);
      artificial_stress(s, rho, 0.3, planar, r2);
      EXPECT_TRUE(same_bits(&smax, &smax2, 1)) << planar << " " << k;
      EXPECT_TRUE(same_bits(&smin, &smin2, 1)) << planar << " " << k;
      EXPECT_TRUE(same_bits(r, r2, 6)) << planar << " " << k;
    }
}

TEST(Correction, UsableIn3DMatchesJacobiCriterion)
{
  // random correction matrices around the identity, a free face and a corner; the decision of the
  // Gershgorin / closed-form test equals the one from the Jacobi eigenvalues (away from ties)
  Uniform11 rnd{777};
  int agree = 0, n = 0;
  for (int k = 0; k < 20000; k++) {
    const double base[3] = {1.0, 0.5 + 0.5 * (k % 3 == 1), 0.25 + 0.75 * (k % 3 != 2)};
    const double amp = (k % 4 == 0) ? 0.05 : 0.4;
    double M[3][3];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) M[a][b] = (a == b ? base[a] : 0.0) + amp * rnd();
    double S[3][3], ev[3], V[3][3];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) S[a][b] = 0.5 * (M[a][b] + M[b][a]);
    jacobi_sym3(S, ev, V);
    const double lmin = std::min(ev[0], std::min(ev[1], ev[2]));
    if (std::fabs(lmin - 0.2) < 1e-12) continue;
    n++;
    agree += (correction_usable(3, M, 0.2) == (lmin >= 0.2));
  }
  EXPECT_EQ(agree, n);
  EXPECT_GT(n, 19000);
}

TEST(Principal, PlaneStressIncludesZeroOutOfPlane)
{
  double smax, smin;
  const double s[6] = {2e6, 1e6, 0, 0, 0, 0};
  principal_extremes(s, PLANE_STRESS, smax, smin);
  EXPECT_EQ(smax, 2e6);
  EXPECT_EQ(smin, 0.0);
}

TEST(Failure, TensionCutOff)
{
  const double st = 1e6, c = 3e6, phi = 30.0 * SPHFRAC_PI / 180.0;
  EXPECT_EQ(failure_mode(0.99e6, 0.0, st, c, phi), MODE_INTACT);
  EXPECT_EQ(failure_mode(1.0e6, 0.0, st, c, phi), MODE_TENSILE);
  EXPECT_EQ(failure_mode(1.5e6, -20e6, st, c, phi), MODE_TENSILE);    // tension checked first
}

TEST(Failure, MohrCoulombShearAtUCS)
{
  const double st = 1e9, c = 3e6, phi = 30.0 * SPHFRAC_PI / 180.0;
  const double ucs = mc_ucs(c, phi);
  EXPECT_NEAR(ucs, 2 * c * std::cos(phi) / (1 - std::sin(phi)), 1e-6);
  EXPECT_NEAR(ucs, 10.392e6, 0.001e6);
  EXPECT_EQ(failure_mode(0.0, -0.999 * ucs, st, c, phi), MODE_INTACT);
  EXPECT_EQ(failure_mode(0.0, -1.001 * ucs, st, c, phi), MODE_SHEAR);
  // confinement raises the strength: sigma1 = -ucs - 3*p at confinement p (tan^2(45+phi/2) = 3)
  EXPECT_EQ(failure_mode(-1e6, -ucs - 2.9e6, st, c, phi), MODE_INTACT);
  EXPECT_EQ(failure_mode(-1e6, -ucs - 3.1e6, st, c, phi), MODE_SHEAR);
  // pure shear tau = c at phi = 0
  EXPECT_EQ(failure_mode(0.99 * c, -0.99 * c, st, c, 0.0), MODE_INTACT);
  EXPECT_EQ(failure_mode(1.01 * c, -1.01 * c, st, c, 0.0), MODE_SHEAR);
}

TEST(ArtificialStress, OnlyTensilePrincipalStresses)
{
  double r[6];
  const double s_comp[6] = {-1e6, -2e6, 0, 3e5, 0, 0};
  artificial_stress(s_comp, 2600.0, 0.3, PLANE_STRESS, r);
  for (int k = 0; k < 6; k++) EXPECT_NEAR(r[k], 0.0, 1e-20);
  const double s_t[6] = {1e6, 0, 0, 0, 0, 0};
  artificial_stress(s_t, 2000.0, 0.3, PLANE_STRESS, r);
  EXPECT_NEAR(r[0], -0.3 * 1e6 / 4e6, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(r[3], 0.0, 1e-12);
  // rotated state: 2D and 3D agree
  const double s_r[6] = {1e6, -5e5, 0, 4e5, 0, 0};
  double r2[6], r3[6];
  artificial_stress(s_r, 2600.0, 0.3, PLANE_STRESS, r2);
  artificial_stress(s_r, 2600.0, 0.3, SOLID_3D, r3);
  for (int k : {0, 1, 3}) EXPECT_NEAR(r2[k], r3[k], 1e-9 * std::fabs(r2[0]));
  EXPECT_LT(r2[0], 0.0);
}

TEST(Matrix, InverseTwoAndThree)
{
  const double M2[3][3] = {{2, 1, 0}, {1, 3, 0}, {0, 0, 0}};
  double I2[3][3];
  ASSERT_TRUE(invert(2, M2, I2));
  EXPECT_NEAR(I2[0][0], 0.6, 1e-12);
  EXPECT_NEAR(I2[0][1], -0.2, 1e-12);
  const double M3[3][3] = {{4, 1, -2}, {1, 2, 0.5}, {-2, 0.5, -1}};
  double I3[3][3];
  ASSERT_TRUE(invert(3, M3, I3));
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double sum = 0.0;
      for (int k = 0; k < 3; k++) sum += M3[a][k] * I3[k][b];
      EXPECT_NEAR(sum, a == b ? 1.0 : 0.0, 1e-12);
    }
  const double S[3][3] = {{1, 2, 0}, {2, 4, 0}, {0, 0, 0}};
  EXPECT_FALSE(invert(2, S, I2));
}

TEST(Geometry, SegmentCrossingAndDistance)
{
  EXPECT_TRUE(segments_cross(0, 0, 1, 1, 0, 1, 1, 0));
  EXPECT_FALSE(segments_cross(0, 0, 1, 0, 0, 1, 1, 1));
  EXPECT_FALSE(segments_cross(0, 0, 0.4, 0.4, 0, 1, 1, 0));
  EXPECT_TRUE(segments_cross(0.5, -1, 0.5, 1, 0, 0, 1, 0));
  EXPECT_NEAR(point_segment_dist2(0.5, 1.0, 0, 0, 1, 0), 1.0, 1e-15);
  EXPECT_NEAR(point_segment_dist2(2.0, 0.0, 0, 0, 1, 0), 1.0, 1e-15);
}

TEST(Correction, UsableOnlyForWellSpreadNeighbourhoods)
{
  const double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double face[3][3] = {{0.5, 0, 0}, {0, 1.0, 0}, {0, 0, 1}};
  const double line[3][3] = {{1.0, 0, 0}, {0, 0.01, 0}, {0, 0, 1}};    // neighbours along x only
  EXPECT_TRUE(correction_usable(2, I, 0.2));
  EXPECT_TRUE(correction_usable(2, face, 0.2));
  EXPECT_FALSE(correction_usable(2, line, 0.2));
  EXPECT_TRUE(correction_usable(3, I, 0.2));
  EXPECT_FALSE(correction_usable(3, line, 0.2));
  const double rotated[3][3] = {{0.505, 0.495, 0}, {0.495, 0.505, 0}, {0, 0, 1}};    // a line at 45 degrees
  EXPECT_FALSE(correction_usable(2, rotated, 0.2));
  // still invertible: the check, not invert(), keeps it out
  double Minv[3][3];
  EXPECT_TRUE(invert(2, rotated, Minv));
}

// ---- loading devices (sphfrac_loading.h) ----------------------------------------------------

#include "sphfrac_loading.h"

TEST(Loading, RampAndTravel)
{
  SPHFRAC_NS::Motion m;
  m.ramp = 1.0;
  m.step0 = 10;
  EXPECT_EQ(m.factor(10, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(m.factor(15, 0.1), 0.5);
  EXPECT_EQ(m.factor(30, 0.1), 1.0);
  // travel after the ramp and 10 more steps at full speed 2: 2 * (sum_k factor(k)) * dt
  for (long long s = 11; s <= 30; s++) m.advance(s, 0.1, 2.0);
  EXPECT_NEAR(m.disp, 2.0 * 0.1 * (0.1 * 45 + 10), 1e-12);
  EXPECT_NEAR(m.elapsed, 2.0, 1e-12);
  SPHFRAC_NS::Motion step;    // no ramp: full speed at once
  EXPECT_EQ(step.factor(0, 0.1), 1.0);
  m.record_peak(3.0);
  m.record_peak(1.0);
  EXPECT_EQ(m.peak, 3.0);
}

TEST(Loading, CompressionOnlyContact)
{
  EXPECT_EQ(SPHFRAC_NS::contact_force(-1e-3, 1e9, 0.0, 0.0), 0.0);         // gap: no force
  EXPECT_DOUBLE_EQ(SPHFRAC_NS::contact_force(1e-3, 1e9, 0.0, 0.0), 1e6);   // k * overlap
  EXPECT_DOUBLE_EQ(SPHFRAC_NS::contact_force(1e-3, 1e9, 1e3, 100.0), 1.1e6);
  EXPECT_EQ(SPHFRAC_NS::contact_force(1e-3, 1e9, 1e3, -2000.0), 0.0);      // separating fast: never pulls
  EXPECT_DOUBLE_EQ(SPHFRAC_NS::contact_damping(1.0, 4.0, 1.0), 4.0);       // critical: 2 sqrt(k m)
  EXPECT_DOUBLE_EQ(SPHFRAC_NS::contact_omega_dt(4.0, 1.0, 0.5), 1.0);
}

// the blow-up check's measure of the velocity gradient: the largest |L_ab| of the block, a NaN
// anywhere reported (the chain of maxima it replaced lost a NaN that a finite entry followed)
TEST(BlowupCheck, MaxAbsEntryFindsTheLargestAndEveryNaN)
{
  double L[3][3] = {{1.0, -7.5, 2.0}, {0.5, 3.0, -1.0}, {4.0, 0.25, -6.0}};
  EXPECT_EQ(max_abs_entry(3, L), 7.5);
  EXPECT_EQ(max_abs_entry(2, L), 7.5);
  L[0][1] = 0.0;
  EXPECT_EQ(max_abs_entry(3, L), 6.0);
  EXPECT_EQ(max_abs_entry(2, L), 3.0);    // only the 2x2 block
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double M[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
      M[a][b] = -1e300;
      EXPECT_EQ(max_abs_entry(3, M), 1e300) << a << " " << b;
      M[a][b] = std::nan("");
      EXPECT_TRUE(std::isnan(max_abs_entry(3, M))) << a << " " << b;
      M[a][b] = -INFINITY;
      EXPECT_EQ(max_abs_entry(3, M), INFINITY) << a << " " << b;
    }
  double Z[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(max_abs_entry(3, Z), 0.0);
}
