/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: failure nonlocal/gmts, the toughness mode with a mixed-mode
   (I/II) criterion after the generalized maximum-tangential-stress criterion
   (GMTS with the T-stress; Erdogan & Sih 1963, Smith, Ayatollahi & Pavier
   2001): a particle is triggered when, for some direction e(theta), the
   stress normal to e averaged over the half disc ahead of the particle in
   that direction (radial bell weight over R_w, angular window cos^m about e)
   reaches sigma_t; the crack then runs along the maximising direction (crack
   normal perpendicular to e).  Same coefficients, localisation and shear check
   as failure nonlocal (sphfrac_failure_nonlocal.h); 2D only.

     pair_coeff I J rho0 E nu sigma_t c phi KIc value | Gf value [prefailed]
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_FAILURE_GMTS_H
#define LMP_SPHFRAC_FAILURE_GMTS_H

#include "sphfrac_failure_nonlocal.h"

#include <cmath>
#include <cstddef>

namespace SPHFRAC_NS {

// exponent m of the angular window cos^m(phi - theta) and the number of directions sampled over
// the full circle (both senses of a line are different windows)
static constexpr int GMTS_WINDOW_POWER = 6;
static constexpr int GMTS_DIRECTIONS = 72;

// R_w / l such that the window average of the mode-I singular field ahead of a tip reaches
// sigma_t at K_I = K_Ic: R_w = (C_r g_I(0))^2 / 2 l, with C_r = int r^(1/2) w dr / int r w dr for
// the bell weight w = (1 - r^2)^2 and g_I(0) the window average of the mode-I syy angular function
// (gmts_radius_factor() recomputes it; the unit test and tools/sphfraclib/mixedmode.py compare)
static constexpr double GMTS_RADIUS_FACTOR = 1.579187;

// g_I(0): int_{-pi/2}^{pi/2} cos^m(phi) f_yy(phi) dphi / int cos^m(phi) dphi, f_yy the mode-I
// angular function of syy (Williams), midpoint rule with n points
inline double gmts_mode_i_window_factor(int n = 20000)
{
  double num = 0.0, den = 0.0;
  for (int k = 0; k < n; k++) {
    const double phi = -0.5 * SPHFRAC_PI + SPHFRAC_PI * (k + 0.5) / n;
    const double w = std::pow(std::cos(phi), GMTS_WINDOW_POWER);
    const double h = 0.5 * phi;
    num += w * std::cos(h) * (1.0 + std::sin(h) * std::sin(3.0 * h));
    den += w;
  }
  return num / den;
}

inline double gmts_radius_factor()
{
  const double cr = (2.0 / 3.0 - 4.0 / 7.0 + 2.0 / 11.0) * 6.0;
  const double g = cr * gmts_mode_i_window_factor();
  return 0.5 * g * g;
}

inline double gmts_radius(double kic, double sigt)
{
  return GMTS_RADIUS_FACTOR * material_length(kic, sigt);
}

// one neighbour of the particle: position relative to it (x_j - x_i), radial weight times volume,
// stress xx yy xy
struct GmtsSample {
  double dx, dy, wv, sxx, syy, sxy;
  int ref;    // the caller's reference to the neighbour (the localisation's choice)
};

// Localisation of failure nonlocal/gmts: a triggered particle (window maximum at theta reaches
// sigma_t) chooses where the crack grows: itself or a neighbour within 45 degrees of theta (the
// crack's path), the one with the largest local stress normal to the crack plane, sigma_nn(theta).
// At a crack tip that is the tip particle, so the crack advances from the tip along the GMTS
// direction.  Cone half angle of the choice:
static constexpr double GMTS_CHOICE_COS = 0.70710678118654752;

inline bool gmts_in_choice_cone(const GmtsSample &s, double theta)
{
  const double proj = s.dx * std::cos(theta) + s.dy * std::sin(theta);
  return proj > 0.0 && proj * proj >= GMTS_CHOICE_COS * GMTS_CHOICE_COS * (s.dx * s.dx + s.dy * s.dy);
}

// stress normal to the plane that contains the direction theta (normal (-sin, cos))
inline double gmts_normal_stress(double sxx, double syy, double sxy, double theta)
{
  const double c = std::cos(theta), sn = std::sin(theta);
  return sxx * sn * sn + syy * c * c - 2.0 * sxy * sn * c;
}

// Largest window average of the normal stress sigma_nn(theta) over the GMTS_DIRECTIONS directions
// (a sampled value: at most the largest local principal stress of the samples) and the direction
// theta of the maximum (parabolic refinement between the neighbouring directions); -HUGE_VAL if no
// sample lies ahead in any direction.  Samples at the particle itself (r = 0) must not be passed.
inline double gmts_window_max(const GmtsSample *s, size_t n, double &theta)
{
  const double dth = 2.0 * SPHFRAC_PI / GMTS_DIRECTIONS;
  double val[GMTS_DIRECTIONS];
  int kbest = -1;
  for (int k = 0; k < GMTS_DIRECTIONS; k++) {
    const double c = std::cos(k * dth), sn = std::sin(k * dth);
    double num = 0.0, den = 0.0;
    for (size_t j = 0; j < n; j++) {
      const double proj = s[j].dx * c + s[j].dy * sn;
      if (proj <= 0.0) continue;
      const double cphi = proj / std::sqrt(s[j].dx * s[j].dx + s[j].dy * s[j].dy);
      const double c2 = cphi * cphi, w = s[j].wv * c2 * c2 * c2;
      num += w * (s[j].sxx * sn * sn + s[j].syy * c * c - 2.0 * s[j].sxy * sn * c);
      den += w;
    }
    val[k] = (den > 0.0) ? num / den : -HUGE_VAL;
    if (den > 0.0 && (kbest < 0 || val[k] > val[kbest])) kbest = k;
  }
  if (kbest < 0) {
    theta = 0.0;
    return -HUGE_VAL;
  }
  const double vm = val[(kbest + GMTS_DIRECTIONS - 1) % GMTS_DIRECTIONS];
  const double vp = val[(kbest + 1) % GMTS_DIRECTIONS], v0 = val[kbest];
  double off = 0.0;
  const double curv = vm - 2.0 * v0 + vp;
  if (std::isfinite(vm) && std::isfinite(vp) && curv < 0.0) off = std::fmax(-0.5, std::fmin(0.5, 0.5 * (vm - vp) / curv));
  theta = (kbest + off) * dth;
  return v0;
}

// The criterion value of a particle whose own largest principal stress is s1 and whose window
// maximum is amax: amax where the particle itself has reached sigma_t, else at most s1 (below
// sigma_t).  A crack grows from a particle only when both the particle and the material ahead of it
// are critical: a particle ahead of a tip whose window looks back at the tip sees the tip's stress
// in its average, not in its own, and does not fire; a uniform stress gives its largest principal
// value, as the local criterion.
inline double gmts_gated_value(double amax, double s1, double sigt)
{
  return (s1 >= sigt) ? amax : std::fmin(amax, s1);
}

// a stress tensor (xx yy zz xy xz yz) whose largest principal direction is the crack normal of a
// crack along theta: n n^T with n = (-sin theta, cos theta)
inline void gmts_normal_tensor(double theta, double s[6])
{
  const double nx = -std::sin(theta), ny = std::cos(theta);
  s[0] = nx * nx;
  s[1] = ny * ny;
  s[2] = 0.0;
  s[3] = nx * ny;
  s[4] = s[5] = 0.0;
}

struct FailureNonlocalGmts : FailureNonlocal {
  static constexpr const char *name = "nonlocal/gmts";

  static void derive(FailureParams &p, const FailureMaterial &mat)
  {
    FailureNonlocal::derive(p, mat);
    p.radius = gmts_radius(kic(p, mat), p.sigt);
  }
};

}    // namespace SPHFRAC_NS

#endif
