/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: failure hoek/brown, the Hoek-Brown criterion of intact rock
   and rock masses (Hoek & Brown 1980; exponent a = 1/2):

     sigma1' = sigma3' + sigma_ci sqrt(m sigma3' / sigma_ci + s)

   in compression-positive principal stresses sigma1' >= sigma3'; here, with
   tension positive, sigma1' = -s3 and sigma3' = -s1.  Coefficients m > 0,
   0 < s <= 1 (1 = intact rock), sigma_ci > 0 (uniaxial compressive strength
   of the intact rock).  Where m sigma3'/sigma_ci + s <= 0 (s1 >= s sigma_ci/m,
   the tension cut-off of the envelope) the particle fails in tension; on
   the envelope it fails in shear, on the plane of the envelope's
   instantaneous friction angle, which tends to the tension-crack plane as
   s1 approaches the cut-off.  Local: the particle's own stress only.

     pair_coeff I J rho0 E nu m s sigma_ci [prefailed]
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_FAILURE_HOEK_BROWN_H
#define LMP_SPHFRAC_FAILURE_HOEK_BROWN_H

#include "sphfrac_failure.h"

namespace SPHFRAC_NS {

struct FailureHoekBrown {
  static constexpr const char *name = "hoek/brown";
  static constexpr bool nonlocal = false;
  static constexpr bool has_intact_bound = true;
  enum { M, S, SIGCI };    // coefficient order (restart files)
  static constexpr FailureCoeff coeffs[] = {
      {"m", "m", false, 0.0, FAILURE_NO_LIMIT, false, false, "", 1.0, 0},
      {"s", "s", false, 0.0, 1.0, false, true, "", 1.0, 0},
      {"sigma_ci", "sigma_ci", false, 0.0, FAILURE_NO_LIMIT, false, false, "", 1.0, 0}};

  static std::string validate(const FailureParams &, int) { return ""; }

  static void derive(FailureParams &p, const FailureMaterial &)
  {
    p.sigt = p.coeff[S] * p.coeff[SIGCI] / p.coeff[M];    // biaxial tensile strength
    p.radius = 0.0;
  }

  // the term under the root, m sigma3'/sigma_ci + s, at sigma3' = -s1
  static double root_arg(double s1, const FailureParams &p) { return p.coeff[S] - p.coeff[M] * s1 / p.coeff[SIGCI]; }

  static int check(const FailureInput &in, const FailureParams &p)
  {
    const double q = root_arg(in.s1, p);
    if (!(q > 0.0)) return MODE_TENSILE;
    if (in.s1 - in.s3 >= p.coeff[SIGCI] * std::sqrt(q)) return MODE_SHEAR;
    return MODE_INTACT;
  }

  // check() at the corner (s1hi, s3lo) of the bounds, written so that NaN gives false: every
  // operation of check() is a correctly rounded and monotone one (q falls with s1, sqrt rises with
  // q, s1 - s3 rises with s1 and falls with s3), so intact at the corner means intact for every
  // s1 <= s1hi, s3 >= s3lo, as evaluated in floating point; no margin is needed
  static bool intact_bound(double s1hi, double s3lo, const FailureParams &p)
  {
    const double q = root_arg(s1hi, p);
    return q > 0.0 && s1hi - s3lo < p.coeff[SIGCI] * std::sqrt(q);
  }

  // instantaneous friction angle of the envelope at sigma3' = -s1: with
  // k = d sigma1'/d sigma3' = 1 + m / (2 sqrt(q)), sin(phi_i) = (k - 1)/(k + 1) = m / (m + 4 sqrt(q));
  // pi/2 (the tension-crack plane) at and beyond the cut-off
  static double friction_angle(const FailureParams &p, const double *s, int planar)
  {
    double s1, s3;
    principal_extremes(s, planar, s1, s3);
    const double q = root_arg(s1, p);
    if (!(q > 0.0)) return 0.5 * SPHFRAC_PI;
    return std::asin(p.coeff[M] / (p.coeff[M] + 4.0 * std::sqrt(q)));
  }
};

}    // namespace SPHFRAC_NS

#endif
