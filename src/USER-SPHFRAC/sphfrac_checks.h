/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: pure functions behind the input and stability checks of
   pair sphfrac (unit-tested in tests/unit/test_physics.cpp)
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_CHECKS_H
#define LMP_SPHFRAC_CHECKS_H

#include "sphfrac_simd.h"

#include <cmath>

namespace SPHFRAC_NS {

// kinetic plus elastic energy allowed per unit of energy put in (work of the grips plus the
// energy at the run start): energy conservation allows 1 and artificial viscosity and failure
// only remove energy; the example deck stays below 1.4 (the work integral lags by a step at the
// start), a blow-up at 6x the stable time step passes 2 within 10 steps
static constexpr double ENERGY_BLOWUP_FACTOR = 2.0;

// mass m vs rho0 dx^d: accepted ratio range (square lattices give 1, hexagonal 0.87,
// fcc 0.71); outside this the mass or rho0 is wrong
static constexpr double MASS_RATIO_MIN = 0.5;
static constexpr double MASS_RATIO_MAX = 2.0;

// numerator and denominator of strain_energy_density (below)
inline void strain_energy_parts(const double s[6], double E, double nu, double &num, double &den)
{
  const double ss = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
  const double tr = s[0] + s[1] + s[2];
  num = (1.0 + nu) * ss - nu * tr * tr;
  den = 2.0 * E;
}

// elastic strain energy density of stress s (xx yy zz xy xz yz) in an isotropic linear elastic
// material: ((1 + nu) s:s - nu (tr s)^2) / (2E); plane stress has szz = 0, plane strain its szz
inline double strain_energy_density(const double s[6], double E, double nu)
{
  double num, den;
  strain_energy_parts(s, E, nu, num, den);
  return num / den;
}

// one particle's terms of the blow-up check's energy balance (energy_sums and the serial force
// pass both take these): kinetic energy m |v|^2 / 2
inline double particle_kinetic_energy(double m, const double v[3])
{
  return 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

// elastic energy m / rho * strain_energy_density(s), its two divisions on one pair of lanes (the
// same two IEEE divisions, so the same bits as the scalar expression)
inline double particle_elastic_energy(double m, double rho, const double s[6], double E, double nu)
{
  double num, den;
  strain_energy_parts(s, E, nu, num, den);
  const v2d q = make2(m, num) / make2(rho, den);
  return q[0] * q[1];
}

// true if the mechanical energy e (kinetic + elastic) is more than ENERGY_BLOWUP_FACTOR times the
// energy available (both in J); a non-finite e is a blow-up too
inline bool energy_blowup(double e, double available)
{
  if (!std::isfinite(e)) return true;
  return e > ENERGY_BLOWUP_FACTOR * available;
}

// particle mass against rho0 * spacing^dim
inline double mass_ratio(double mass, double rho0, double spacing, int dim)
{
  return mass / (rho0 * std::pow(spacing, dim));
}

inline bool mass_consistent(double ratio)
{
  return ratio >= MASS_RATIO_MIN && ratio <= MASS_RATIO_MAX;
}

// the failure flag kappa is 1 (intact) or 0 (failed / fissure); nothing else
inline bool kappa_valid(int kappa)
{
  return kappa == 0 || kappa == 1;
}

}    // namespace SPHFRAC_NS

#endif
