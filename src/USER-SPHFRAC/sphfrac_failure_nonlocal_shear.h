/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: failure nonlocal/shear, the toughness mode with a length
   scale in shear as well: tension as failure nonlocal (largest principal
   stress of the stress averaged over the radius R reaches sigma_t), and
   shear by the Mohr-Coulomb check applied to the same averaged stress
   tensor, each with its own localisation (the pair style's non-local pass:
   a particle whose average is critical chooses the particle of its disc
   that fails).  Same coefficients and averaging radius as failure nonlocal.

     pair_coeff I J rho0 E nu sigma_t c phi KIc value | Gf value [prefailed]
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_FAILURE_NONLOCAL_SHEAR_H
#define LMP_SPHFRAC_FAILURE_NONLOCAL_SHEAR_H

#include "sphfrac_failure_nonlocal.h"

namespace SPHFRAC_NS {

// Mohr-Coulomb shear ratio of the principal extremes s1 >= s3 (tension positive): the radius of the
// largest Mohr circle less its friction part, over the cohesion part,
//   q = (r - s sin phi) / (c cos phi),  r = (s1 - s3)/2, s = -(s1 + s3)/2;
// q >= 1 is shear failure of failure_mode_cs.  The numerator is a convex function of the stress
// tensor (r is half the spread of the extreme eigenvalues, s is linear), so its value for an
// averaged stress is at most the largest value of the averaged ones: only within R of a particle
// with q >= 1 can an average reach q = 1.
inline double shear_ratio(double s1, double s3, double coh, double cphi, double sphi)
{
  const double r = 0.5 * (s1 - s3), s = -0.5 * (s1 + s3);
  return (r - s * sphi) / (coh * cphi);
}

struct FailureNonlocalShear : FailureNonlocal {
  static constexpr const char *name = "nonlocal/shear";

  // both checks on the averaged principal extremes (in.s1avg, in.s3avg): tension cut-off
  // sigma_t, then Mohr-Coulomb; the pair style takes the result as the trigger of its localisation
  // (MODE_TENSILE: the disc's particle with the largest s1 fails in tension if its own s1 >=
  // sigma_t; MODE_SHEAR: the one with the largest shear ratio fails in shear if its own ratio >= 1)
  static int check(const FailureInput &in, const FailureParams &p)
  {
    return failure_mode_cs(in.s1avg, in.s3avg, p.sigt, p.coeff[COH], p.cphi, p.sphi);
  }

  // the shear ratio of a particle's own principal stresses (localisation, the chosen one's check)
  static double ratio(double s1, double s3, const FailureParams &p)
  {
    return shear_ratio(s1, s3, p.coeff[COH], p.cphi, p.sphi);
  }
};

// a particle chosen by a shear trigger fails in shear once its own shear ratio reaches 1 (with
// heterogeneity: the ratio of the stress divided by the particle's strength factor)
inline bool nonlocal_shear_chosen_fails(double q)
{
  return q >= 1.0;
}

}    // namespace SPHFRAC_NS

#endif
