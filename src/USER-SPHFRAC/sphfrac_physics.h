/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: pure material-point functions (unit tested):
   elastic constants, Hooke + Jaumann stress rate, principal stresses,
   Mohr-Coulomb failure with tension cut-off, artificial stress,
   small matrix inverses.

   Stress is stored as Voigt-like array s[6] = {xx, yy, zz, xy, xz, yz},
   tension positive.  Velocity gradient L[3][3], L[a][b] = d v_a / d x_b.
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_PHYSICS_H
#define LMP_SPHFRAC_PHYSICS_H

#include <cmath>

namespace SPHFRAC_NS {

// failure / state flags stored per atom (i_mode, an integer property: data and restart files keep
// these values); 0 = not yet initialised
enum Mode : int { MODE_UNSET = 0, MODE_INTACT = 1, MODE_FISSURE = 2, MODE_TENSILE = 3, MODE_SHEAR = 4 };

// the stress state: 2D plane stress or strain (the values of the pair_style keyword plane, stored
// in restart files as these integers), or 3D
enum Planar : int { PLANE_STRESS = 0, PLANE_STRAIN = 1, SOLID_3D = 2 };

struct Elastic {
  double lambda;    // first Lame constant used in the stress rate (lambda* in plane stress)
  double G;         // shear modulus
  double cp;        // longitudinal (P) wave speed for the chosen state
};

// elastic constants for E, nu, rho in plane stress, plane strain or 3D
inline Elastic elastic_constants(double E, double nu, double rho, int planar)
{
  Elastic e;
  e.G = E / (2.0 * (1.0 + nu));
  if (planar == PLANE_STRESS) {
    e.lambda = E * nu / (1.0 - nu * nu);
  } else {
    e.lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  }
  e.cp = std::sqrt((e.lambda + 2.0 * e.G) / rho);
  return e;
}

// stress rate from Hooke's law + Jaumann terms.
// dim = 2: only xx, yy, xy (and zz in plane strain) are used; dim = 3: all.
inline void stress_rate(const double L[3][3], const double s[6], const Elastic &e, int planar,
                        double ds[6])
{
  if (planar != SOLID_3D) {
    const double dxx = L[0][0], dyy = L[1][1];
    const double dxy = 0.5 * (L[0][1] + L[1][0]);
    const double w = 0.5 * (L[0][1] - L[1][0]);    // spin W_xy
    const double tr = dxx + dyy;
    ds[0] = e.lambda * tr + 2.0 * e.G * dxx + 2.0 * w * s[3];
    ds[1] = e.lambda * tr + 2.0 * e.G * dyy - 2.0 * w * s[3];
    ds[3] = 2.0 * e.G * dxy + w * (s[1] - s[0]);
    ds[2] = (planar == PLANE_STRAIN) ? e.lambda * tr : 0.0;
    ds[4] = ds[5] = 0.0;
    return;
  }
  double D[3][3], W[3][3], S[3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      D[a][b] = 0.5 * (L[a][b] + L[b][a]);
      W[a][b] = 0.5 * (L[a][b] - L[b][a]);
    }
  S[0][0] = s[0]; S[1][1] = s[1]; S[2][2] = s[2];
  S[0][1] = S[1][0] = s[3];
  S[0][2] = S[2][0] = s[4];
  S[1][2] = S[2][1] = s[5];
  const double tr = D[0][0] + D[1][1] + D[2][2];
  double R[3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double ws = 0.0;
      for (int k = 0; k < 3; k++) ws += W[a][k] * S[k][b] - S[a][k] * W[k][b];
      R[a][b] = 2.0 * e.G * D[a][b] + ws + ((a == b) ? e.lambda * tr : 0.0);
    }
  ds[0] = R[0][0]; ds[1] = R[1][1]; ds[2] = R[2][2];
  ds[3] = R[0][1]; ds[4] = R[0][2]; ds[5] = R[1][2];
}

// largest |L_ab| of the dim x dim block of L (the blow-up check's measure of the velocity gradient),
// NaN if any entry is NaN.  A tree of maxima (no chain through all entries) and a sum that carries
// a NaN wherever it is
inline double max_abs_entry(int dim, const double L[3][3])
{
  const auto mx = [](double a, double b) { return (a > b) ? a : b; };
  double e[9];
  for (int a = 0; a < dim; a++)
    for (int b = 0; b < dim; b++) e[dim * a + b] = std::fabs(L[a][b]);
  double m = mx(mx(e[0], e[1]), mx(e[2], e[3]));
  double sum = (e[0] + e[1]) + (e[2] + e[3]);
  if (dim == 3) {
    m = mx(m, mx(mx(mx(e[4], e[5]), mx(e[6], e[7])), e[8]));
    sum += ((e[4] + e[5]) + (e[6] + e[7])) + e[8];
  }
  return (sum == sum) ? m : sum;
}

// in-plane principal stresses s1 >= s2
inline void principal_2d_values(double sxx, double syy, double sxy, double &s1, double &s2)
{
  const double c = 0.5 * (sxx + syy);
  const double r = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
  s1 = c + r;
  s2 = c - r;
}

// in-plane principal stresses and angle of the first one from the x axis
inline void principal_2d(double sxx, double syy, double sxy, double &s1, double &s2, double &theta)
{
  principal_2d_values(sxx, syy, sxy, s1, s2);
  theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
}

// eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations.
// On return ev[k] are the eigenvalues and V[:,k] the eigenvectors (columns).
inline void jacobi_sym3(const double A_in[3][3], double ev[3], double V[3][3])
{
  double A[3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      A[a][b] = A_in[a][b];
      V[a][b] = (a == b) ? 1.0 : 0.0;
    }
  for (int sweep = 0; sweep < 50; sweep++) {
    const double off = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
    const double diag = A[0][0] * A[0][0] + A[1][1] * A[1][1] + A[2][2] * A[2][2];
    if (off <= 1e-30 * diag || off == 0.0) break;
    for (int p = 0; p < 2; p++)
      for (int q = p + 1; q < 3; q++) {
        if (A[p][q] == 0.0) continue;
        const double th = 0.5 * (A[q][q] - A[p][p]) / A[p][q];
        const double t = ((th >= 0.0) ? 1.0 : -1.0) / (std::fabs(th) + std::sqrt(th * th + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; k++) {    // A <- A J
          const double akp = A[k][p], akq = A[k][q];
          A[k][p] = c * akp - s * akq;
          A[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) {    // A <- J^T A
          const double apk = A[p][k], aqk = A[q][k];
          A[p][k] = c * apk - s * aqk;
          A[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; k++) {
          const double vkp = V[k][p], vkq = V[k][q];
          V[k][p] = c * vkp - s * vkq;
          V[k][q] = s * vkp + c * vkq;
        }
      }
  }
  ev[0] = A[0][0];
  ev[1] = A[1][1];
  ev[2] = A[2][2];
}

// the power of two 2^-e, e the binary exponent of x > 0 (finite) limited to +-1000 (2^1074 of a
// subnormal x would overflow): x times it lies in [1, 2) (in [2^-74, 1) for a subnormal x), exactly
inline double pow2_normaliser(double x)
{
  int e = std::ilogb(x);
  e = (e > 1000) ? 1000 : ((e < -1000) ? -1000 : e);
  return std::ldexp(1.0, -e);
}

// the range of magnitudes that the eigen-solvers below take as they are; inputs outside it are
// first scaled by a power of two (exact, so the same bits wherever both ways stay normal numbers)
constexpr double EIGEN_SAFE_LO = 0x1p-200, EIGEN_SAFE_HI = 0x1p200;

// unit eigenvector v of the symmetric matrix s for its eigenvalue l (the largest cross product of
// two rows of s - l 1); accurate when l is a simple eigenvalue, v = 0 when s = l 1 (or s is not
// finite).  The squared norms of the cross products are fourth powers of the rows' entries: rows
// far from 1 in size (the deviator of a tiny stress, or of a nearly isotropic one) are first
// scaled by a power of two, so that those neither underflow to 0 nor overflow
inline void sym3_eigenvector(const double s[6], double l, double v[3])
{
  double r0[3] = {s[0] - l, s[3], s[4]}, r1[3] = {s[3], s[1] - l, s[5]}, r2[3] = {s[4], s[5], s[2] - l};
  double *const rs[3] = {r0, r1, r2};
  double mx = 0.0;
  for (int a = 0; a < 3; a++)
    for (int k = 0; k < 3; k++) mx = std::fmax(mx, std::fabs(rs[a][k]));
  if (mx > 0.0 && std::isfinite(mx) && (mx < EIGEN_SAFE_LO || mx > EIGEN_SAFE_HI)) {
    const double sc = pow2_normaliser(mx);
    for (int a = 0; a < 3; a++)
      for (int k = 0; k < 3; k++) rs[a][k] *= sc;
  }
  const double *rows[3][2] = {{r0, r1}, {r0, r2}, {r1, r2}};
  double best = 0.0;
  v[0] = v[1] = v[2] = 0.0;
  for (auto &pr : rows) {
    const double *x = pr[0], *y = pr[1];
    const double c[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
    const double n = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    if (n > best) {
      best = n;
      for (int k = 0; k < 3; k++) v[k] = c[k];
    }
  }
  if (best > 0.0) {
    const double in = 1.0 / std::sqrt(best);
    for (int k = 0; k < 3; k++) v[k] *= in;
  }
}

// eigenvalues ev[0] >= ev[1] >= ev[2] of the symmetric 3x3 matrix s (layout xx yy zz xy xz yz)
// without iterations: the simple eigenvalue (the one farthest from the other two) from the
// trigonometric solution of the characteristic cubic, its eigenvector, and the other two from the
// 2x2 matrix of s in the plane normal to it (no cancellation for (near) double roots, where the
// cubic alone loses half the digits).  Accuracy a few ulps of |s|, like jacobi_sym3, at a fraction
// of its cost; diagonal matrices exactly.  A matrix far from 1 in size (its squares would
// underflow or overflow: the stress far ahead of a loading wave, 1e-82 Pa) is scaled by a power of
// two first, which gives the same bits as the scaled matrix inside the range would.
inline void sym3_eigenvalues(const double s[6], double ev[3])
{
  double mx = 0.0;
  for (int k = 0; k < 6; k++) mx = std::fmax(mx, std::fabs(s[k]));
  if (mx > 0.0 && std::isfinite(mx) && (mx < EIGEN_SAFE_LO || mx > EIGEN_SAFE_HI)) {
    const double sc = pow2_normaliser(mx);
    double ss[6];
    for (int k = 0; k < 6; k++) ss[k] = s[k] * sc;
    sym3_eigenvalues(ss, ev);
    for (int k = 0; k < 3; k++) ev[k] /= sc;
    return;
  }
  const double p1 = s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
  if (p1 == 0.0) {
    double a = s[0], b = s[1], c = s[2], t;
    if (a < b) t = a, a = b, b = t;
    if (b < c) t = b, b = c, c = t;
    if (a < b) t = a, a = b, b = t;
    ev[0] = a;
    ev[1] = b;
    ev[2] = c;
    return;
  }
  const double q = (s[0] + s[1] + s[2]) / 3.0;
  const double a = s[0] - q, b = s[1] - q, c = s[2] - q;
  const double p = std::sqrt((a * a + b * b + c * c + 2.0 * p1) / 6.0);
  const double ip = 1.0 / p;
  // B = (s - q 1) / p, r = det(B) / 2 in [-1, 1]; eigenvalues q + 2 p cos(phi + 2 pi k / 3)
  const double ba = a * ip, bb = b * ip, bc = c * ip, bxy = s[3] * ip, bxz = s[4] * ip, byz = s[5] * ip;
  double r = 0.5 * (ba * (bb * bc - byz * byz) - bxy * (bxy * bc - byz * bxz) + bxz * (bxy * byz - bb * bxz));
  r = (r > 1.0) ? 1.0 : ((r < -1.0) ? -1.0 : r);
  const double phi = std::acos(r) / 3.0;
  // r >= 0: the largest eigenvalue is the simple one, else the smallest
  const bool top = r >= 0.0;
  const double ls = top ? q + 2.0 * p * std::cos(phi) : q + 2.0 * p * std::cos(phi + 2.0 * 3.14159265358979323846 / 3.0);
  double v[3];
  sym3_eigenvector(s, ls, v);
  // orthonormal u1, u2 normal to v
  const int k = (std::fabs(v[0]) <= std::fabs(v[1]) && std::fabs(v[0]) <= std::fabs(v[2])) ? 0
                : (std::fabs(v[1]) <= std::fabs(v[2]) ? 1 : 2);
  double e[3] = {0.0, 0.0, 0.0};
  e[k] = 1.0;
  double u1[3] = {v[1] * e[2] - v[2] * e[1], v[2] * e[0] - v[0] * e[2], v[0] * e[1] - v[1] * e[0]};
  const double n1 = 1.0 / std::sqrt(u1[0] * u1[0] + u1[1] * u1[1] + u1[2] * u1[2]);
  for (double &x : u1) x *= n1;
  const double u2[3] = {v[1] * u1[2] - v[2] * u1[1], v[2] * u1[0] - v[0] * u1[2], v[0] * u1[1] - v[1] * u1[0]};
  auto Su = [&](const double *u, double *o) {
    o[0] = s[0] * u[0] + s[3] * u[1] + s[4] * u[2];
    o[1] = s[3] * u[0] + s[1] * u[1] + s[5] * u[2];
    o[2] = s[4] * u[0] + s[5] * u[1] + s[2] * u[2];
  };
  double w1[3], w2[3];
  Su(u1, w1);
  Su(u2, w2);
  const double c11 = u1[0] * w1[0] + u1[1] * w1[1] + u1[2] * w1[2];
  const double c22 = u2[0] * w2[0] + u2[1] * w2[1] + u2[2] * w2[2];
  const double c12 = u1[0] * w2[0] + u1[1] * w2[1] + u1[2] * w2[2];
  const double m = 0.5 * (c11 + c22);
  const double d = std::sqrt(0.25 * (c11 - c22) * (c11 - c22) + c12 * c12);
  if (top) {
    ev[0] = ls;
    ev[1] = m + d;
    ev[2] = m - d;
  } else {
    ev[0] = m + d;
    ev[1] = m - d;
    ev[2] = ls;
  }
  // keep the order under round-off
  if (ev[1] > ev[0]) ev[1] = ev[0];
  if (ev[1] < ev[2]) ev[1] = ev[2];
}

// largest and smallest principal stress of the full state.
// In 2D the out-of-plane stress s[2] (0 in plane stress) is a principal value too.
inline void principal_extremes(const double s[6], int planar, double &smax, double &smin)
{
  if (planar != SOLID_3D) {
    double s1, s2;
    principal_2d_values(s[0], s[1], s[3], s1, s2);
    smax = (s1 > s[2]) ? s1 : s[2];
    smin = (s2 < s[2]) ? s2 : s[2];
    return;
  }
  double ev[3];
  sym3_eigenvalues(s, ev);
  smax = ev[0];
  smin = ev[2];
}

// Failure check (paper Eqs. 5-6): tensile cut-off first, then Mohr-Coulomb shear.
// sigma_t > 0 tensile strength, c cohesion, phi friction angle (radians).
// Returns MODE_INTACT, MODE_TENSILE or MODE_SHEAR.
// cos and sin of an angle, remembered for the last angle of the calling thread (the friction
// angle of the failure check, one value per material: no trigonometry per particle and step)
inline void cos_sin_cached(double phi, double &c, double &s)
{
  static thread_local double last = 0.0, lc = 1.0, ls = 0.0;
  if (phi != last) {
    lc = std::cos(phi);
    ls = std::sin(phi);
    last = phi;
  }
  c = lc;
  s = ls;
}

// the same check with cos(phi) and sin(phi) given (computed once per material by the caller)
inline int failure_mode_cs(double smax, double smin, double sigma_t, double coh, double cphi, double sphi)
{
  if (smax >= sigma_t) return MODE_TENSILE;
  const double s = -0.5 * (smax + smin);    // mean of extremes, compression positive
  const double r = 0.5 * (smax - smin);     // radius of the largest Mohr circle
  if (r >= coh * cphi + s * sphi) return MODE_SHEAR;
  return MODE_INTACT;
}

inline int failure_mode(double smax, double smin, double sigma_t, double coh, double phi)
{
  double cphi, sphi;
  cos_sin_cached(phi, cphi, sphi);
  return failure_mode_cs(smax, smin, sigma_t, coh, cphi, sphi);
}

// uniaxial compressive strength implied by c and phi
inline double mc_ucs(double coh, double phi)
{
  return 2.0 * coh * std::cos(phi) / (1.0 - std::sin(phi));
}

// Bounds of the extreme eigenvalues of the symmetric 3x3 matrix s (layout xx yy zz xy xz yz) that
// hold for the values sym3_eigenvalues() computes, round-off included (Gershgorin discs widened by
// a margin): ev[0] <= hi and ev[2] >= lo.  Exact arithmetic: every eigenvalue lies in a disc
// s_aa +- sum_b!=a |s_ab|.  The computed values: the diagonal case is exact; otherwise ev[0] and
// ev[2] are either the simple eigenvalue (from the cubic, error a few ulps of |s|) or an
// eigenvalue of the 2x2 compression of s to the plane normal to its eigenvector, which lies
// between the extreme eigenvalues of s (Cauchy interlacing) up to a few ulps of |s|.  The margin,
// 1e-10 of sum |s_ab| over all nine entries (>= |s|), is 1000 times the largest error the unit
// tests allow (1e-13 |s|; measured 3.4e-15).  That error bound needs the squares and products
// sym3_eigenvalues forms (of the deviatoric part d = the off-diagonal entries and the differences
// of the diagonal ones: up to d^4) to stay normal numbers: no bounds (false) for a non-diagonal s
// with max |d| < 1e-70 (e.g. 1e6 1 + 1e-100 off-diagonal, where sym3_eigenvalues scales the rows
// of its eigenvector problem, outside the argument above), for sum |s_ab| >= 1e70, and for
// non-finite s.
inline bool sym3_eigen_bounds(const double s[6], double &hi, double &lo)
{
  const double a3 = std::fabs(s[3]), a4 = std::fabs(s[4]), a5 = std::fabs(s[5]);
  const double sum = std::fabs(s[0]) + std::fabs(s[1]) + std::fabs(s[2]) + 2.0 * (a3 + a4 + a5);
  if (!(sum < 1e70)) return false;
  if (a3 + a4 + a5 != 0.0) {
    const double d01 = std::fabs(s[0] - s[1]), d12 = std::fabs(s[1] - s[2]), d02 = std::fabs(s[0] - s[2]);
    if (!(a3 >= 1e-70 || a4 >= 1e-70 || a5 >= 1e-70 || d01 >= 1e-70 || d12 >= 1e-70 || d02 >= 1e-70)) return false;
  }
  const double m = 1e-10 * sum;
  const double r0 = a3 + a4, r1 = a3 + a5, r2 = a4 + a5;
  const double h0 = s[0] + r0, h1 = s[1] + r1, h2 = s[2] + r2;
  const double l0 = s[0] - r0, l1 = s[1] - r1, l2 = s[2] - r2;
  hi = ((h0 > h1) ? (h0 > h2 ? h0 : h2) : (h1 > h2 ? h1 : h2)) + m;
  lo = ((l0 < l1) ? (l0 < l2 ? l0 : l2) : (l1 < l2 ? l1 : l2)) - m;
  return true;
}

// Artificial stress (Monaghan 2000, Gray et al. 2001): R = -eps * sigma_pos / rho^2
// in the principal frame, rotated back.  Output r[6] in the same layout as s.
// 3D part with the eigenvalues ev[0] >= ev[1] >= ev[2] of s given (from sym3_eigenvalues):
// all principal values positive: f s; none: 0; one (l1 > 0 >= l2): f l1 v1 v1^T; two
// (l2 > 0 >= l3): f (s - l3 v3 v3^T), with f = -eps/rho^2.  The eigenvector used belongs to the
// eigenvalue separated from the others by at least its own size, so its error times that
// eigenvalue stays at round-off of |s|.
inline void artificial_stress_sym3(const double s[6], const double ev[3], double f, double r[6])
{
  if (ev[2] > 0.0) {
    for (int k = 0; k < 6; k++) r[k] = f * s[k];
  } else if (ev[0] <= 0.0) {
    for (int k = 0; k < 6; k++) r[k] = 0.0;
  } else {
    const bool one = ev[1] <= 0.0;
    const double l = one ? ev[0] : ev[2];
    double v[3];
    sym3_eigenvector(s, l, v);
    const double vv[6] = {v[0] * v[0], v[1] * v[1], v[2] * v[2], v[0] * v[1], v[0] * v[2], v[1] * v[2]};
    for (int k = 0; k < 6; k++) r[k] = one ? f * l * vv[k] : f * (s[k] - l * vv[k]);
  }
}

// 2D part (in-plane stress xx yy xy), f = -eps/rho^2: the positive part of the in-plane stress
// without trigonometry: with both principal values positive it is s itself, with one,
// s1 n1 n1^T = s1 (s - s2 1) / (s1 - s2)
inline void artificial_stress_2d(const double s[6], double f, double r[6])
{
  const double c = 0.5 * (s[0] + s[1]);
  const double rad = std::sqrt(0.25 * (s[0] - s[1]) * (s[0] - s[1]) + s[3] * s[3]);
  const double s1 = c + rad, s2 = c - rad;
  r[2] = r[4] = r[5] = 0.0;
  if (s2 > 0.0) {
    r[0] = f * s[0];
    r[1] = f * s[1];
    r[3] = f * s[3];
  } else if (s1 > 0.0) {
    const double k = f * s1 / (s1 - s2);
    r[0] = k * (s[0] - s2);
    r[1] = k * (s[1] - s2);
    r[3] = k * s[3];
  } else {
    r[0] = r[1] = r[3] = 0.0;
  }
}

// 3D part without an iterative eigen-decomposition.  A definite stress needs no eigenvalues:
// where the bounds of sym3_eigen_bounds prove that the computed eigenvalues are all positive
// (lo > 0) or none is (hi <= 0), the branch of artificial_stress_sym3 is known and gives the same
// bits without them
inline void artificial_stress_3d(const double s[6], double f, double r[6])
{
  double hi, lo;
  if (sym3_eigen_bounds(s, hi, lo)) {
    if (lo > 0.0) {
      for (int k = 0; k < 6; k++) r[k] = f * s[k];
      return;
    }
    if (hi <= 0.0) {    // also the zero stress
      for (int k = 0; k < 6; k++) r[k] = 0.0;
      return;
    }
  }
  double ev[3];
  sym3_eigenvalues(s, ev);
  artificial_stress_sym3(s, ev, f, r);
}

// the same with f = -eps / rho^2 given
inline void artificial_stress_f(const double s[6], double f, int planar, double r[6])
{
  if (planar != SOLID_3D) artificial_stress_2d(s, f, r);
  else artificial_stress_3d(s, f, r);
}

inline void artificial_stress(const double s[6], double rho, double eps, int planar, double r[6])
{
  artificial_stress_f(s, -eps / (rho * rho), planar, r);
}

// principal_extremes() and artificial_stress() of the same stress, in 3D from one
// eigen-decomposition instead of two: the same bits as the two calls (2D: the two calls)
inline void principal_extremes_artificial(const double s[6], double rho, double eps, int planar, double &smax,
                                          double &smin, double r[6])
{
  if (planar != SOLID_3D) {
    principal_extremes(s, planar, smax, smin);
    artificial_stress(s, rho, eps, planar, r);
    return;
  }
  double ev[3];
  sym3_eigenvalues(s, ev);
  smax = ev[0];
  smin = ev[2];
  artificial_stress_sym3(s, ev, -eps / (rho * rho), r);
}

// inverse of a 2x2 or 3x3 matrix stored in M[3][3]; returns false if singular
inline bool invert(int dim, const double M[3][3], double Minv[3][3])
{
  if (dim == 2) {
    const double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    const double scale = std::fabs(M[0][0]) + std::fabs(M[1][1]);
    if (!(std::fabs(det) > 1e-12 * scale * scale)) return false;
    const double id = 1.0 / det;
    Minv[0][0] = M[1][1] * id;
    Minv[1][1] = M[0][0] * id;
    Minv[0][1] = -M[0][1] * id;
    Minv[1][0] = -M[1][0] * id;
    Minv[0][2] = Minv[1][2] = Minv[2][0] = Minv[2][1] = 0.0;
    Minv[2][2] = 1.0;
    return true;
  }
  const double c00 = M[1][1] * M[2][2] - M[1][2] * M[2][1];
  const double c01 = M[1][2] * M[2][0] - M[1][0] * M[2][2];
  const double c02 = M[1][0] * M[2][1] - M[1][1] * M[2][0];
  const double det = M[0][0] * c00 + M[0][1] * c01 + M[0][2] * c02;
  const double scale = std::fabs(M[0][0]) + std::fabs(M[1][1]) + std::fabs(M[2][2]);
  if (!(std::fabs(det) > 1e-12 * scale * scale * scale)) return false;
  const double id = 1.0 / det;
  Minv[0][0] = c00 * id;
  Minv[1][0] = c01 * id;
  Minv[2][0] = c02 * id;
  Minv[0][1] = (M[0][2] * M[2][1] - M[0][1] * M[2][2]) * id;
  Minv[1][1] = (M[0][0] * M[2][2] - M[0][2] * M[2][0]) * id;
  Minv[2][1] = (M[0][1] * M[2][0] - M[0][0] * M[2][1]) * id;
  Minv[0][2] = (M[0][1] * M[1][2] - M[0][2] * M[1][1]) * id;
  Minv[1][2] = (M[0][2] * M[1][0] - M[0][0] * M[1][2]) * id;
  Minv[2][2] = (M[0][0] * M[1][1] - M[0][1] * M[1][0]) * id;
  return true;
}

// The kernel-gradient correction B = M^-1 is only safe where the neighbourhood spans all
// directions: M (~identity inside a body, eigenvalues ~0.5 at a free face, ~0.25 at a corner)
// becomes near-singular for a particle left with few bonded neighbours (between cracks and
// fissures), and its inverse would blow the velocity gradient up.  True if the smallest
// eigenvalue of the symmetric part of M is at least tol.
inline bool correction_usable(int dim, const double M[3][3], double tol)
{
  if (dim == 2) {
    const double a = M[0][0], d = M[1][1], b = 0.5 * (M[0][1] + M[1][0]);
    const double lmin = 0.5 * (a + d) - std::sqrt(0.25 * (a - d) * (a - d) + b * b);
    return lmin >= tol;
  }
  // symmetric part; Gershgorin's bound first (M is close to the identity inside a body), else the
  // smallest eigenvalue in closed form
  const double s[6] = {M[0][0], M[1][1], M[2][2], 0.5 * (M[0][1] + M[1][0]), 0.5 * (M[0][2] + M[2][0]),
                       0.5 * (M[1][2] + M[2][1])};
  const double g0 = s[0] - std::fabs(s[3]) - std::fabs(s[4]);
  const double g1 = s[1] - std::fabs(s[3]) - std::fabs(s[5]);
  const double g2 = s[2] - std::fabs(s[4]) - std::fabs(s[5]);
  if (g0 >= tol && g1 >= tol && g2 >= tol) return true;
  double ev[3];
  sym3_eigenvalues(s, ev);
  return ev[2] >= tol;
}

// Correction B = M^-1 of particle i where it is usable (see correction_usable), else the identity
// (the uncorrected gradient).  Returns true if B = M^-1.  2D: the 2x2 block, B[2][2] = 1.
inline bool correction_inverse(int dim, const double M[3][3], double tol, double B[3][3])
{
  if (correction_usable(dim, M, tol) && invert(dim, M, B)) return true;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) B[a][b] = (a == b) ? 1.0 : 0.0;
  return false;
}

// Per-particle tensor of the corrected momentum equation (correct full):
//   T_ac = scale * sum_b sigma_ab B_cb,  i.e. T = scale * sigma B^T,
// with sigma from s[6] (xx yy zz xy xz yz) and scale = 1/rho^2.  With the corrected kernel
// gradient g~ = B^T g (B = M^-1, M_ab = sum_j V_j (x_j - x_i)_a (grad_i W_ij)_b), the pair force
// m_i m_j (T_i + T_j) g_ij equals m_i m_j (sigma_i/rho_i^2 g~_i - sigma_j/rho_j^2 g~_j) with
// g~_j the corrected gradient of W_ji at j: antisymmetric in i, j.  T is stored row-major
// T[3 * a + c]; 2D: the in-plane 2x2 block (T[2], T[5], T[6], T[7] = 0, T[8] = scale s_zz).
inline void corrected_stress(int dim, const double s[6], double scale, const double B[3][3], double T[9])
{
  const double S[3][3] = {{s[0], s[3], s[4]}, {s[3], s[1], s[5]}, {s[4], s[5], s[2]}};
  if (dim == 2) {
    for (int a = 0; a < 2; a++)
      for (int c = 0; c < 2; c++) T[3 * a + c] = scale * (S[a][0] * B[c][0] + S[a][1] * B[c][1]);
    T[2] = T[5] = T[6] = T[7] = 0.0;
    T[8] = scale * s[2];
    return;
  }
  for (int a = 0; a < 3; a++)
    for (int c = 0; c < 3; c++)
      T[3 * a + c] = scale * (S[a][0] * B[c][0] + S[a][1] * B[c][1] + S[a][2] * B[c][2]);
}

// true if segments p1-p2 and q1-q2 (2D, xy) properly cross or touch
inline bool segments_cross(double p1x, double p1y, double p2x, double p2y, double q1x, double q1y,
                           double q2x, double q2y)
{
  const double d1x = p2x - p1x, d1y = p2y - p1y;
  const double d2x = q2x - q1x, d2y = q2y - q1y;
  const double o1 = d1x * (q1y - p1y) - d1y * (q1x - p1x);
  const double o2 = d1x * (q2y - p1y) - d1y * (q2x - p1x);
  const double o3 = d2x * (p1y - q1y) - d2y * (p1x - q1x);
  const double o4 = d2x * (p2y - q1y) - d2y * (p2x - q1x);
  return (o1 * o2 <= 0.0) && (o3 * o4 <= 0.0) && !(o1 == 0.0 && o2 == 0.0);
}

// squared distance from point (px,py) to segment a-b
inline double point_segment_dist2(double px, double py, double ax, double ay, double bx, double by)
{
  const double ex = bx - ax, ey = by - ay;
  const double l2 = ex * ex + ey * ey;
  double t = (l2 > 0.0) ? ((px - ax) * ex + (py - ay) * ey) / l2 : 0.0;
  t = (t < 0.0) ? 0.0 : ((t > 1.0) ? 1.0 : t);
  const double dx = px - (ax + t * ex), dy = py - (ay + t * ey);
  return dx * dx + dy * dy;
}

}    // namespace SPHFRAC_NS

#endif
