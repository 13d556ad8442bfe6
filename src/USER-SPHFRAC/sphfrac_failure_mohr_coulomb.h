/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: failure mohr/coulomb, the paper's criterion (Eqs. 5-6):
   tension cut-off sigma_t, then Mohr-Coulomb with cohesion c and friction
   angle phi, both on the particle's own stress.

     pair_coeff I J rho0 E nu sigma_t c phi [prefailed]
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_FAILURE_MOHR_COULOMB_H
#define LMP_SPHFRAC_FAILURE_MOHR_COULOMB_H

#include "sphfrac_failure.h"

namespace SPHFRAC_NS {

struct FailureMohrCoulomb {
  static constexpr const char *name = "mohr/coulomb";
  static constexpr bool nonlocal = false;
  static constexpr bool has_intact_bound = true;
  enum { SIGT, COH, PHI };    // coefficient order (restart files)
  static constexpr FailureCoeff coeff_sigt = {"sigma_t", "sigma_t", false, 0.0, FAILURE_NO_LIMIT, false, false,
                                              "", 1.0, 0};
  static constexpr FailureCoeff coeff_coh = {"c", "cohesion c", false, 0.0, FAILURE_NO_LIMIT, false, false,
                                             "", 1.0, 0};
  static constexpr FailureCoeff coeff_phi = {"phi", "phi", false, 0.0, 90.0, true, false,
                                             "degrees", SPHFRAC_PI / 180.0, 0};
  static constexpr FailureCoeff coeffs[] = {coeff_sigt, coeff_coh, coeff_phi};

  static std::string validate(const FailureParams &, int) { return ""; }

  static void derive(FailureParams &p, const FailureMaterial &)
  {
    p.sigt = p.coeff[SIGT];
    p.cphi = std::cos(p.coeff[PHI]);
    p.sphi = std::sin(p.coeff[PHI]);
    p.radius = 0.0;
  }

  static int check(const FailureInput &in, const FailureParams &p)
  {
    return failure_mode_cs(in.s1, in.s3, p.coeff[SIGT], p.coeff[COH], p.cphi, p.sphi);
  }

  // Shortcut of check() without the principal stresses: true only if check() returns MODE_INTACT
  // for every s1 <= s1hi and s3 >= s3lo (both in [s3lo, s1hi]), as evaluated in floating point.
  // The tension test s1 >= sigma_t is exact, so s1hi < sigma_t settles it; the shear function
  // g = (s1 - s3)/2 + (s1 + s3)/2 sin(phi) - c cos(phi) (shear where g >= 0) rises with s1 and falls
  // with s3 (|sin(phi)| <= 1), so g(s1hi, s3lo) bounds it, and a margin of
  // 1e-12 (|s1hi| + |s3lo| + c) covers the round-off of both evaluations (a few ulps).
  static bool intact_bound(double s1hi, double s3lo, const FailureParams &p)
  {
    if (!(s1hi < p.coeff[SIGT])) return false;
    const double coh = p.coeff[COH];
    const double g = 0.5 * (s1hi - s3lo) + 0.5 * (s1hi + s3lo) * p.sphi - coh * p.cphi;
    return g < -1e-12 * (std::fabs(s1hi) + std::fabs(s3lo) + std::fabs(coh));
  }

  // the shear plane of Mohr-Coulomb: phi itself
  static double friction_angle(const FailureParams &p, const double *, int) { return p.coeff[PHI]; }
};

}    // namespace SPHFRAC_NS

#endif
