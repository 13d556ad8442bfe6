/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: the interface of the failure criteria of pair_style sphfrac
   (sub-models in the manner of GRANULAR's), and the helpers they share.

   A criterion lives in a header of its own, sphfrac_failure_<name>.h: one
   struct with its name, the table of its coefficients (FailureCoeff: the
   pair_coeff token, the allowed range, positional or keyword), its own rules
   beyond the ranges (validate), the values it derives once per type at init
   (derive), and its kernel functions: check() (intact, tensile or shear from
   the principal stresses), intact_bound() (optional shortcut of check) and
   friction_angle() (the plane of a shear crack).  The registry
   sphfrac_failure_models.h lists the criteria (one line each) and selects the
   kernel by an enum switch.  The pair style reads and writes the coefficients
   through the table (pair_coeff, restart files) and never names a criterion's
   coefficient itself.  Checklist: doc/developer_failure.rst.

   Also here: the non-local stress average of the toughness mode (weight,
   averaging radius from K_Ic and sigma_t, its calibration against the
   mode-I singular field) and the crack-plane geometry of failed particles
   (crack normal at failure, pair-crosses-crack test).
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_FAILURE_H
#define LMP_SPHFRAC_FAILURE_H

#include "sphfrac_kernels.h"
#include "sphfrac_physics.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

namespace SPHFRAC_NS {

// most coefficients a criterion may have (stored per type, written to restart files)
static constexpr int FAILURE_MAXCOEFF = 6;
static constexpr double FAILURE_NO_LIMIT = std::numeric_limits<double>::infinity();

// one coefficient of a criterion as pair_coeff reads it:
//   pair_coeff I J rho0 E nu <positional coefficients in table order> [<keyword> value ...] [prefailed]
// A keyword coefficient is optional; not given, it is 0 (its allowed range excludes 0).
struct FailureCoeff {
  const char *token;    // in the usage line, or the keyword ("KIc")
  const char *label;    // in error messages ("cohesion c")
  bool keyword;         // false: positional; true: 'token value'
  double lo, hi;        // allowed range of the value as given: lo < v < hi, with
  bool lo_closed, hi_closed;    // lo <= v, v <= hi; hi = FAILURE_NO_LIMIT: no upper bound
  const char *unit;     // unit of the value as given, in messages ("degrees") or ""
  double scale;         // stored value = given value * scale (degrees -> radians), 1 otherwise
  int alt;              // keyword coefficients with the same alt > 0 are alternatives: one of them, once
};

// per-type coefficients of the criterion they were given for, and what it derives from them
struct FailureParams {
  const struct FailureModel *model = nullptr;    // the criterion whose table coeff follows
  double coeff[FAILURE_MAXCOEFF] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};    // table order; angles in radians
  // derived once per type at init by the criterion's derive():
  double sigt = 0.0;      // tensile strength: the largest principal stress at which it fails in
                          // tension (the non-local models compare the averaged s1 with it)
  double cphi = 1.0;      // cos and sin of the friction angle, where the criterion has one
  double sphi = 0.0;
  double radius = 0.0;    // averaging radius R of the non-local criteria, 0 for the local ones
  // radius of the disc average of a non-local shear check that differs from radius (failure
  // nonlocal/gmts/shear: radius is the tension window's R_w), 0 otherwise
  double radius_shear = 0.0;
};

// what derive() may use besides the coefficients: the type's elastic constants and the geometry
struct FailureMaterial {
  double E, nu;
  int planar;    // Planar
  int dim;
};

// what a criterion sees at one particle after its stress update
struct FailureInput {
  double s1, s3;    // largest and smallest principal stress of the particle's own stress
  // non-local models: largest principal stress of the stress averaged over the radius R where it
  // can reach sigma_t; elsewhere (no particle within R has s1 >= sigma_t, so the average cannot
  // reach it either) the particle's own s1, which is then below sigma_t.  Local models: = s1.
  double s1avg;
  // smallest principal stress of that average: read only by failure nonlocal/shear (its Mohr-Coulomb
  // check on the averaged stress), which the pair style gives it for every particle it checks
  double s3avg;
};

// Heterogeneous strength (pair_style keyword hetero, sphfrac_hetero.h): particle i's strengths
// are those of its type times f_i.  Every criterion is positively homogeneous of degree one in
// the stresses and its strength coefficients together (sigma_t, c, sigma_ci; phi, m and s are
// dimensionless, K_Ic enters only the averaging radius), so its check with the scaled strengths
// is the type's check of the stresses divided by f_i: the one place where f enters the failure
// decision (inv_f = 1/f_i; the homogeneous material never calls it).
inline void failure_input_scale(FailureInput &in, double inv_f)
{
  in.s1 *= inv_f;
  in.s3 *= inv_f;
  in.s1avg *= inv_f;
  in.s3avg *= inv_f;
}

// a criterion as the pair style sees it (built by the registry from the criterion's struct)
struct FailureModel {
  const char *name;          // value of the pair_style keyword 'failure'
  int kind;                  // FailureKind (sphfrac_failure_models.h): selects the kernel functions
  bool nonlocal;             // the tensile check uses the stress averaged over FailureParams::radius
  bool has_intact_bound;     // intact_bound() may skip the principal stresses (3D stress update)
  int ncoeff;                // coefficients per type (kept in restart files in table order)
  const FailureCoeff *coeffs;
  // rules beyond the ranges, checked at init for each type that can fail: "" if the
  // coefficients are complete, else the message (it names what to add or change)
  std::string (*validate)(const FailureParams &p, int type);
  // the derived members of p from p.coeff and the material
  void (*derive)(FailureParams &p, const FailureMaterial &mat);
};

// index of the coefficient with this token in the criterion's table, -1 if it has none
inline int failure_coeff_index(const FailureModel &m, const char *token)
{
  for (int k = 0; k < m.ncoeff; k++)
    if (strcmp(m.coeffs[k].token, token) == 0) return k;
  return -1;
}

// "" if v (as given, before scaling) lies in the coefficient's range, else "<label> = v<unit> must ..."
inline std::string failure_coeff_range_error(const FailureCoeff &c, double v, const std::string &vtext)
{
  const bool above = c.lo_closed ? v >= c.lo : v > c.lo;
  const bool below = (c.hi == FAILURE_NO_LIMIT) || (c.hi_closed ? v <= c.hi : v < c.hi);
  if (above && below) return "";
  std::string msg = std::string(c.label) + " = " + vtext + (c.unit[0] ? " " : "") + c.unit;
  auto num = [](double x) {
    std::string t = std::to_string(x);
    t.erase(t.find_last_not_of('0') + 1);
    if (!t.empty() && t.back() == '.') t.pop_back();
    return t;
  };
  if (c.hi == FAILURE_NO_LIMIT) return msg + (c.lo_closed ? " must be >= " : " must be > ") + num(c.lo);
  return msg + " must lie in " + (c.lo_closed ? "[" : "(") + num(c.lo) + ", " + num(c.hi) + (c.hi_closed ? "]" : ")");
}

/* ---------------- toughness: material length, G_f, averaging radius ---------------- */

// effective modulus E' of G = K^2/E': E in plane stress, E/(1-nu^2) in plane strain and in 3D
// (the interior of a 3D crack front is in plane strain)
inline double effective_modulus(double E, double nu, int planar)
{
  return (planar == PLANE_STRESS) ? E : E / (1.0 - nu * nu);
}

inline double kic_from_gf(double gf, double E, double nu, int planar)
{
  return std::sqrt(gf * effective_modulus(E, nu, planar));
}

// Irwin / TCD material length l = (K_Ic / sigma_t)^2 / pi
inline double material_length(double kic, double sigt)
{
  const double q = kic / sigt;
  return q * q / SPHFRAC_PI;
}

// bell-shaped non-local weight (Pijaudier-Cabot & Bazant 1987; Bazant & Jirasek 2002):
// w = (1 - r^2/R^2)^2 for r < R, 0 beyond; the average is normalised by the sum of weights
inline double nonlocal_weight(double r2, double R2)
{
  if (r2 >= R2) return 0.0;
  const double q = 1.0 - r2 / R2;
  return q * q;
}

// Calibration against the mode-I singular field s = K/sqrt(2 pi r) f(theta) (2D: the field of
// the plane; 3D: a straight front along z, plane strain): the largest principal stress of the
// weighted average over a disc (2D) or ball (3D) of radius R centred a distance x0 ahead of the
// tip, in units of K/sqrt(2 pi R).  The non-local criterion first fires where this is largest,
// at x0* ~ 0.37 R (2D) / 0.34 R (3D); with F = max over x0, it fires at K = K_Ic when
// R = (F^2/2) l, l = (K_Ic/sigma_t)^2/pi.  Computed by Gauss-Legendre quadrature in tip-centred
// coordinates with r = u^2 (smooth integrand); n = points per direction.
inline void gauss_legendre(int n, double *xs, double *ws)
{
  for (int i = 0; i < n; i++) {
    double x = std::cos(SPHFRAC_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; it++) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; k++) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-15) break;
    }
    xs[i] = x;
    ws[i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
}

inline double tip_average_factor(int dim, double x0, int n = 48)
{
  double ut[128], uw[128], tt[256], tw[256];
  if (n > 128) n = 128;
  gauss_legendre(n, ut, uw);
  gauss_legendre(2 * n, tt, tw);
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  const int nz = (dim == 3) ? n : 1;
  for (int iz = 0; iz < nz; iz++) {
    const double z = (dim == 3) ? ut[iz] : 0.0, wz = (dim == 3) ? uw[iz] : 1.0;
    for (int it = 0; it < 2 * n; it++) {
      const double th = SPHFRAC_PI * tt[it], wt = SPHFRAC_PI * tw[it];
      const double c = std::cos(th);
      const double disc = x0 * x0 * c * c - x0 * x0 - z * z + 1.0;
      if (disc <= 0.0) continue;
      const double lo = std::fmax(0.0, x0 * c - std::sqrt(disc)), hi = x0 * c + std::sqrt(disc);
      if (hi <= lo) continue;
      const double ul = std::sqrt(lo), uh = std::sqrt(hi);
      double g = 0.0;
      for (int iu = 0; iu < n; iu++) {
        const double u = ul + 0.5 * (uh - ul) * (ut[iu] + 1.0), wu = 0.5 * (uh - ul) * uw[iu];
        const double r = u * u;
        const double d2 = r * r - 2.0 * r * x0 * c + x0 * x0 + z * z;
        const double w = nonlocal_weight(d2, 1.0);
        g += w * 2.0 * u * u * wu;    // r^(-1/2) * r dr with dr = 2u du
      }
      g *= wt * wz;
      const double h = 0.5 * th, ch = std::cos(h), sh = std::sin(h), s3 = std::sin(3.0 * h);
      sxx += g * ch * (1.0 - sh * s3);
      syy += g * ch * (1.0 + sh * s3);
      sxy += g * ch * sh * std::cos(3.0 * h);
    }
  }
  // weight integral over the unit disc (pi/3) or ball (32 pi/105)
  const double wint = (dim == 3) ? 32.0 * SPHFRAC_PI / 105.0 : SPHFRAC_PI / 3.0;
  sxx /= wint;
  syy /= wint;
  sxy /= wint;
  const double s1 = 0.5 * (sxx + syy) + std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
  return s1;    // already in units of K/sqrt(2 pi R): the 1/sqrt(2 pi) of the field and R cancel
}

// F = max over x0 of tip_average_factor (golden-section search), and the radius factor F^2/2
inline double tip_average_max(int dim, int n = 48, double *x0max = nullptr)
{
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = 0.0, b = 0.9;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = tip_average_factor(dim, c, n), fd = tip_average_factor(dim, d, n);
  while (b - a > 1e-5) {
    if (fc > fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = tip_average_factor(dim, c, n);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = tip_average_factor(dim, d, n);
    }
  }
  if (x0max) *x0max = 0.5 * (a + b);
  return tip_average_factor(dim, 0.5 * (a + b), n);
}

// R / l for the bell weight, from tip_average_max (value printed by the unit test, which
// recomputes it): 2D F = 1.520658 at x0 = 0.371 R, 3D F = 1.570528 at x0 = 0.341 R
static constexpr double NONLOCAL_RADIUS_FACTOR_2D = 1.156200;
static constexpr double NONLOCAL_RADIUS_FACTOR_3D = 1.233279;

inline double nonlocal_radius(double kic, double sigt, int dim)
{
  return ((dim == 3) ? NONLOCAL_RADIUS_FACTOR_3D : NONLOCAL_RADIUS_FACTOR_2D) * material_length(kic, sigt);
}

/* ---------------- crack planes of failed particles ---------------- */

// unit crack normal of a particle failing with stress s: tensile failure -> the direction of the
// largest principal stress; shear failure -> the normal of the shear plane of friction angle phi
// (the criterion's friction_angle(): Mohr-Coulomb's phi, or the instantaneous angle of a curved
// envelope), in the plane of the largest and smallest principal directions, at 45 deg + phi/2 from
// the smallest (most compressive) one (of the two conjugate planes, the one rotated towards +e1).
// 2D: the normal lies in the plane (when the out-of-plane stress is an extreme principal value, the
// in-plane principal direction of the other extreme).  n[2] = 0 in 2D.
inline void crack_normal(const double s[6], int planar, int mode, double phi, double n[3])
{
  double e1[3], e3[3];
  if (planar != SOLID_3D) {
    double s1, s2, th;
    principal_2d(s[0], s[1], s[3], s1, s2, th);
    const double c = std::cos(th), sn = std::sin(th);
    const double a1[3] = {c, sn, 0.0}, a2[3] = {-sn, c, 0.0};
    const double *pick = nullptr;
    if (mode == MODE_TENSILE || s[2] < s2) pick = a1;    // tension, or shear between s1 and s_zz
    else if (s[2] > s1) pick = a2;                       // shear between s_zz and s2
    if (pick) {
      for (int k = 0; k < 3; k++) n[k] = pick[k];
      return;
    }
    for (int k = 0; k < 3; k++) {
      e1[k] = a1[k];
      e3[k] = a2[k];
    }
  } else {
    double A[3][3] = {{s[0], s[3], s[4]}, {s[3], s[1], s[5]}, {s[4], s[5], s[2]}};
    double ev[3], V[3][3];
    jacobi_sym3(A, ev, V);
    int kmax = 0, kmin = 0;
    for (int k = 1; k < 3; k++) {
      if (ev[k] > ev[kmax]) kmax = k;
      if (ev[k] < ev[kmin]) kmin = k;
    }
    if (kmin == kmax) kmin = (kmax + 1) % 3;
    for (int k = 0; k < 3; k++) {
      e1[k] = V[k][kmax];
      e3[k] = V[k][kmin];
    }
    if (mode == MODE_TENSILE) {
      for (int k = 0; k < 3; k++) n[k] = e1[k];
      return;
    }
  }
  const double a = 0.25 * SPHFRAC_PI + 0.5 * phi;    // angle of the normal from e3
  for (int k = 0; k < 3; k++) n[k] = std::cos(a) * e3[k] + std::sin(a) * e1[k];
}

// true if the segment xi-xj crosses the crack plane of particle k (through xk, unit normal nk)
// at a point within distance a of xk: the pair passes through the crack of k.  A pair with an end
// on the plane does not cross it.
inline bool pair_crosses_crack(const double xi[3], const double xj[3], const double xk[3],
                               const double nk[3], double a)
{
  const double di = nk[0] * (xi[0] - xk[0]) + nk[1] * (xi[1] - xk[1]) + nk[2] * (xi[2] - xk[2]);
  const double dj = nk[0] * (xj[0] - xk[0]) + nk[1] * (xj[1] - xk[1]) + nk[2] * (xj[2] - xk[2]);
  if (!(di * dj < 0.0)) return false;
  const double t = di / (di - dj);
  double d2 = 0.0;
  for (int k = 0; k < 3; k++) {
    const double p = xi[k] + t * (xj[k] - xi[k]) - xk[k];
    d2 += p * p;
  }
  return d2 <= a * a;
}

}    // namespace SPHFRAC_NS

#endif
