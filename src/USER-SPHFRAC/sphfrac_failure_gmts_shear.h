/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: failure nonlocal/gmts/shear, the mixed-mode toughness mode
   with a length scale in shear: tension by the directional criterion of
   failure nonlocal/gmts (sphfrac_failure_gmts.h: window average of the
   normal stress, gate, choice in the cone about the maximising direction),
   then shear by the Mohr-Coulomb check of failure nonlocal/shear
   (sphfrac_failure_nonlocal_shear.h) on the stress averaged over the disc of
   nonlocal/shear's radius (nonlocal_radius, not the window's), with its own
   localisation (the disc's eligible particle with the largest shear ratio
   fails in shear if its own ratio reaches 1).  Each piece is the other
   criterion's function; this header only composes them.  2D only (the
   window).

     pair_coeff I J rho0 E nu sigma_t c phi KIc value | Gf value [prefailed]
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_FAILURE_GMTS_SHEAR_H
#define LMP_SPHFRAC_FAILURE_GMTS_SHEAR_H

#include "sphfrac_failure_gmts.h"
#include "sphfrac_failure_nonlocal_shear.h"

namespace SPHFRAC_NS {

// the pair style sums both averages over the window's disc: the shear disc must lie inside it
static_assert(GMTS_RADIUS_FACTOR >= NONLOCAL_RADIUS_FACTOR_2D, "the shear disc must lie within the window radius");

struct FailureNonlocalGmtsShear : FailureNonlocalGmts {
  static constexpr const char *name = "nonlocal/gmts/shear";

  // the window radius R_w of nonlocal/gmts (radius) and the disc radius R of nonlocal/shear
  // (radius_shear): the same material length, each criterion's own calibration
  static void derive(FailureParams &p, const FailureMaterial &mat)
  {
    FailureParams q = p;
    FailureNonlocalShear::derive(q, mat);
    FailureNonlocalGmts::derive(p, mat);
    p.radius_shear = q.radius;
  }

  // The trigger of a particle: tension where the GMTS value gmts (gmts_gated_value of the window
  // maximum and the particle's own s1) reaches sigma_t; else the check of nonlocal/shear on the
  // principal extremes s1d >= s3d of the disc average, of which only its shear result is taken
  // here (its tension cut-off on the disc average is the tension criterion of nonlocal/shear, which
  // the directional one replaces).  MODE_TENSILE / MODE_SHEAR / MODE_INTACT.
  static int trigger(double gmts, double s1d, double s3d, const FailureParams &p)
  {
    if (gmts >= p.sigt) return MODE_TENSILE;
    FailureInput in;
    in.s1 = in.s1avg = s1d;
    in.s3 = in.s3avg = s3d;
    return (FailureNonlocalShear::check(in, p) == MODE_SHEAR) ? MODE_SHEAR : MODE_INTACT;
  }

  // a particle the pair style decides locally (no particle within reach is critical): as
  // nonlocal/shear
  static int check(const FailureInput &in, const FailureParams &p) { return FailureNonlocalShear::check(in, p); }
};

}    // namespace SPHFRAC_NS

#endif
