/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: failure criteria of pair_style sphfrac as selectable
   sub-models (pure, unit-tested functions).

   A criterion is one function  int check(const FailureInput &, const FailureParams &)
   returning MODE_INTACT, MODE_TENSILE or MODE_SHEAR, plus an entry in the
   registry failure_models() (name, number of per-type coefficients stored in
   restart files, whether it needs the non-local stress average, optionally a
   bound test that proves a particle intact without its principal stresses).  The pair
   style looks a model up by name; nothing else needs to change for a new one.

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

namespace SPHFRAC_NS {

// per-type failure parameters; which of them a model reads is given by its coefficient count
// (restart files store the first ncoeff values of as_array() order)
struct FailureParams {
  double sigt = 0.0;      // tensile strength (> 0)
  double coh = 0.0;       // cohesion (> 0)
  double phi = 0.0;       // friction angle (radians)
  double kic = 0.0;       // mode-I fracture toughness K_Ic (pressure * sqrt(length)); 0 = not given
  double gf = 0.0;        // fracture energy G_f (energy / area) given instead of K_Ic; 0 = not given
  double radius = 0.0;    // derived at init: averaging radius R of the non-local models
};

static constexpr int FAILURE_MAXCOEFF = 5;
// names of the coefficients in failure_params_pack() order (messages; phi is packed in radians)
static constexpr const char *FAILURE_COEFF_NAMES[FAILURE_MAXCOEFF] = {"sigma_t", "c", "phi", "KIc", "Gf"};

inline void failure_params_pack(const FailureParams &p, double v[FAILURE_MAXCOEFF])
{
  v[0] = p.sigt;
  v[1] = p.coh;
  v[2] = p.phi;
  v[3] = p.kic;
  v[4] = p.gf;
}

inline void failure_params_unpack(const double *v, int n, FailureParams &p)
{
  p = FailureParams();
  if (n > 0) p.sigt = v[0];
  if (n > 1) p.coh = v[1];
  if (n > 2) p.phi = v[2];
  if (n > 3) p.kic = v[3];
  if (n > 4) p.gf = v[4];
}

// what a criterion sees at one particle after its stress update
struct FailureInput {
  double s1, s3;    // largest and smallest principal stress of the particle's own stress
  // non-local models: largest principal stress of the stress averaged over the radius R where it
  // can reach sigma_t; elsewhere (no particle within R has s1 >= sigma_t, so the average cannot
  // reach it either) the particle's own s1, which is then below sigma_t.  Local models: = s1.
  double s1avg;
};

// the paper's criterion (Eqs. 5-6): tension cut-off, then Mohr-Coulomb, both on the local stress
inline int failure_check_mohr_coulomb(const FailureInput &in, const FailureParams &p)
{
  return failure_mode(in.s1, in.s3, p.sigt, p.coh, p.phi);
}

// toughness-regularised criterion: tensile failure when the largest principal stress of the
// non-local average reaches sigma_t; shear failure stays the local Mohr-Coulomb check, applied
// where the paper applies it (below the tension cut-off, local s1 < sigma_t)
inline int failure_check_nonlocal(const FailureInput &in, const FailureParams &p)
{
  if (in.s1avg >= p.sigt) return MODE_TENSILE;
  if (in.s1 >= p.sigt) return MODE_INTACT;    // locally above the cut-off: decided non-locally only
  return failure_mode(in.s1, in.s3, p.sigt, p.coh, p.phi);
}

// Localisation of the non-local tensile failure.  The averaged stress says WHEN the tension
// criterion is met in the disc of a particle ("triggered"); WHERE the material breaks is the
// most stressed particle of that disc: the intact particle that may fail with the largest local
// principal stress s1 (at a crack the tip particle), which then fails if its own s1 has reached
// sigma_t.  Without it every particle whose (smooth) average crosses sigma_t in the same step fails
// at once: a diffuse cloud of width ~0.7 R ahead of the tip that blunts the crack (see the doc).
// Order of the choice: larger s1 first, equal s1 by the smaller atom tag (independent of the
// decomposition and of the order of the atoms).
inline bool nonlocal_prefers(double s1a, long long taga, double s1b, long long tagb)
{
  return s1a > s1b || (s1a == s1b && taga < tagb);
}

// a chosen particle fails in tension once its own largest principal stress reaches sigma_t
inline bool nonlocal_chosen_fails(double s1, const FailureParams &p)
{
  return s1 >= p.sigt;
}

// Shortcut of the Mohr-Coulomb check without the principal stresses: true only if
// failure_check_mohr_coulomb() returns MODE_INTACT for every s1 <= s1hi and s3 >= s3lo (both in
// [s3lo, s1hi]), as evaluated in floating point.  The tension test s1 >= sigma_t is exact, so s1hi < sigma_t
// settles it; the shear function g = (s1 - s3)/2 + (s1 + s3)/2 sin(phi) - c cos(phi) (shear where
// g >= 0) rises with s1 and falls with s3 (|sin(phi)| <= 1), so g(s1hi, s3lo) bounds it, and a
// margin of 1e-12 (|s1hi| + |s3lo| + c) covers the round-off of both evaluations (a few ulps).
inline bool failure_intact_bound_mohr_coulomb_cs(double s1hi, double s3lo, const FailureParams &p, double cphi,
                                                 double sphi)
{
  if (!(s1hi < p.sigt)) return false;
  const double g = 0.5 * (s1hi - s3lo) + 0.5 * (s1hi + s3lo) * sphi - p.coh * cphi;
  return g < -1e-12 * (std::fabs(s1hi) + std::fabs(s3lo) + std::fabs(p.coh));
}

inline bool failure_intact_bound_mohr_coulomb(double s1hi, double s3lo, const FailureParams &p)
{
  double cphi, sphi;
  cos_sin_cached(p.phi, cphi, sphi);
  return failure_intact_bound_mohr_coulomb_cs(s1hi, s3lo, p, cphi, sphi);
}

using FailureCheck = int (*)(const FailureInput &, const FailureParams &);
// optional: true if check() is known to return MODE_INTACT for all principal stresses
// s1 <= s1hi, s3 >= s3lo (a criterion monotone in s1 and s3; nullptr = no such shortcut), so the
// pair style may skip the principal stresses where bounds of them prove the particle intact
using FailureIntactBound = bool (*)(double s1hi, double s3lo, const FailureParams &);

struct FailureModel {
  const char *name;
  int ncoeff;          // per-type coefficients (FailureParams in as_array order) kept in restarts
  bool nonlocal;       // the tensile check uses the stress averaged over FailureParams::radius
  FailureCheck check;
  FailureIntactBound intact_bound;
};

inline const FailureModel *failure_models(int &n)
{
  // the non-local model has no shortcut: its s1 values are compared between particles
  static const FailureModel models[] = {
      {"mohr/coulomb", 3, false, failure_check_mohr_coulomb, failure_intact_bound_mohr_coulomb},
      {"nonlocal", 5, true, failure_check_nonlocal, nullptr},
  };
  n = sizeof(models) / sizeof(models[0]);
  return models;
}

// nullptr if unknown
inline const FailureModel *find_failure_model(const char *name)
{
  int n;
  const FailureModel *m = failure_models(n);
  for (int k = 0; k < n; k++)
    if (strcmp(m[k].name, name) == 0) return &m[k];
  return nullptr;
}

// "a, b" list of the model names, for error messages
inline void failure_model_names(char *buf, int len)
{
  int n;
  const FailureModel *m = failure_models(n);
  buf[0] = '\0';
  for (int k = 0; k < n; k++) {
    if (k) strncat(buf, ", ", len - strlen(buf) - 1);
    strncat(buf, m[k].name, len - strlen(buf) - 1);
  }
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
// largest principal stress; shear failure -> the normal of the Mohr-Coulomb plane, in the plane of
// the largest and smallest principal directions, at 45 deg + phi/2 from the smallest (most
// compressive) one (of the two conjugate planes, the one rotated from it towards +e1).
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
