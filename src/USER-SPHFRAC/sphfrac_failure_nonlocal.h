/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: failure nonlocal, the toughness-regularised criterion:
   tensile failure when the largest principal stress of the stress averaged
   over the radius R (from K_Ic or G_f and sigma_t, nonlocal_radius) reaches
   sigma_t; shear failure stays the local Mohr-Coulomb check.  The averaging
   and the localisation run in the pair style (nonlocal_failure); here the
   decision for one particle.

     pair_coeff I J rho0 E nu sigma_t c phi KIc value | Gf value [prefailed]
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_FAILURE_NONLOCAL_H
#define LMP_SPHFRAC_FAILURE_NONLOCAL_H

#include "sphfrac_failure_mohr_coulomb.h"

namespace SPHFRAC_NS {

struct FailureNonlocal {
  static constexpr const char *name = "nonlocal";
  static constexpr bool nonlocal = true;
  // no shortcut: its s1 values are compared between particles
  static constexpr bool has_intact_bound = false;
  enum { SIGT, COH, PHI, KIC, GF };    // the Mohr-Coulomb three first (restart files)
  static constexpr FailureCoeff coeffs[] = {
      FailureMohrCoulomb::coeff_sigt, FailureMohrCoulomb::coeff_coh, FailureMohrCoulomb::coeff_phi,
      {"KIc", "KIc", true, 0.0, FAILURE_NO_LIMIT, false, false, "", 1.0, 1},
      {"Gf", "Gf", true, 0.0, FAILURE_NO_LIMIT, false, false, "", 1.0, 1}};

  static std::string validate(const FailureParams &p, int type)
  {
    if (p.coeff[KIC] > 0.0 || p.coeff[GF] > 0.0) return "";
    return "needs the fracture toughness of every type: add 'KIc value' (or 'Gf value') to pair_coeff of type " +
        std::to_string(type) + " (only a 'prefailed' type, which cannot fail, needs none)";
  }

  // K_Ic as given, or from G_f with the effective modulus of the geometry
  static double kic(const FailureParams &p, const FailureMaterial &mat)
  {
    return (p.coeff[KIC] > 0.0) ? p.coeff[KIC] : kic_from_gf(p.coeff[GF], mat.E, mat.nu, mat.planar);
  }

  static void derive(FailureParams &p, const FailureMaterial &mat)
  {
    p.sigt = p.coeff[SIGT];
    p.cphi = std::cos(p.coeff[PHI]);
    p.sphi = std::sin(p.coeff[PHI]);
    p.radius = nonlocal_radius(kic(p, mat), p.sigt, mat.dim);
  }

  // tension from the average; shear where the paper applies it (below the tension cut-off, local
  // s1 < sigma_t)
  static int check(const FailureInput &in, const FailureParams &p)
  {
    if (in.s1avg >= p.sigt) return MODE_TENSILE;
    if (in.s1 >= p.sigt) return MODE_INTACT;    // locally above the cut-off: decided non-locally only
    return failure_mode_cs(in.s1, in.s3, p.coeff[SIGT], p.coeff[COH], p.cphi, p.sphi);
  }

  static bool intact_bound(double, double, const FailureParams &) { return false; }

  static double friction_angle(const FailureParams &p, const double *, int) { return p.coeff[PHI]; }
};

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

}    // namespace SPHFRAC_NS

#endif
