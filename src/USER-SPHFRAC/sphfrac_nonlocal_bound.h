/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: exact rejection of the candidates of the non-local tensile
   failure from summaries of the bin cells (pair_sphfrac_nonlocal.cpp).

   A candidate i of failure nonlocal is triggered when the largest principal
   value of its averaged stress (plus the largest pore pressure of its disc)
   reaches its strength.  Only that decision matters for a candidate that is
   not triggered (its average is used for nothing else unless it is chosen
   and fails, and then it is computed afterwards with the same sums).

   The bound.  The largest principal value is convex in the stress tensor,
   so with the weights W_j > 0 the code uses (w(r_j) m_j / rho_j, rounded):
       s1(sum_j W_j S_j / sum_j W_j) <= sum_j W_j s1_j / sum_j W_j,
   and that mean is below a level T exactly when sum_j W_j (s1_j - T) < 0.
   Per cell c (its particles' bounding box, largest s1, volume sum V_c):
   the particles of c in the disc contribute at most
       w_near V_c (s1max_c - T)   if s1max_c >= T
       w_far  V_c (s1max_c - T)   if s1max_c <  T
   with w_near / w_far the bell weight at the box's nearest / farthest point
   (w decreases with r; w_far = 0 for a box that reaches beyond R).  So if
   the sum of these cell terms is negative, no particle set of those cells
   gives an average at or above T: the candidate is rejected.

   Round-off.  The code's weights, distances and principal values are
   rounded; the bound widens every rounded quantity by far more than its
   error: q = 1 - r^2/R^2 of the box by 1e-9 (the rounding of q is a few
   1e-16), the volume sums by 1e-10 relative, the level by 1e-7 of the
   stress scale (largest |s_ab| of the disc + |threshold| + pore pressure;
   the errors of the sums and of the principal values are below 1e-12 of
   it), and the sum of the cell terms must stay negative by 1e-10 of the
   sum of their magnitudes.  A rejected candidate is one the exact average
   rejects; one that is not rejected is evaluated exactly, so the failures
   are the same bits.  NaN anywhere: not rejected.
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_NONLOCAL_BOUND_H
#define LMP_SPHFRAC_NONLOCAL_BOUND_H

#include <cmath>

namespace SPHFRAC_NS {

// summary of the intact particles of one bin cell
struct NonlocalCellRecord {
  double lo[3], hi[3];    // bounding box of the positions
  double s1max;           // largest principal stress (raw, not relative to a strength factor)
  double vol;             // sum of m / rho
  double pfmax;           // largest pore pressure of a wet face (0 without)
  double sabs;            // largest |s_ab| of a stress entry
  int n;                  // particles (0: empty, the rest is not set)
};

inline void nonlocal_record_clear(NonlocalCellRecord &r)
{
  r.n = 0;
}

inline void nonlocal_record_add(NonlocalCellRecord &r, const double x[3], double vol, double s1, double pf,
                                const double s[6])
{
  // NaN sticks (x != x): a record with a NaN stress never rejects
  double sabs = 0.0;
  for (int q = 0; q < 6; q++) {
    const double a = std::fabs(s[q]);
    if (a > sabs || a != a) sabs = a;
  }
  if (r.n == 0) {
    for (int d = 0; d < 3; d++) r.lo[d] = r.hi[d] = x[d];
    r.s1max = s1;
    r.vol = vol;
    r.pfmax = (pf > 0.0 || pf != pf) ? pf : 0.0;
    r.sabs = sabs;
  } else {
    for (int d = 0; d < 3; d++) {
      if (x[d] < r.lo[d]) r.lo[d] = x[d];
      if (x[d] > r.hi[d]) r.hi[d] = x[d];
    }
    if (s1 > r.s1max || s1 != s1) r.s1max = s1;
    r.vol += vol;
    if (pf > r.pfmax || pf != pf) r.pfmax = pf;
    if (sabs > r.sabs || sabs != sabs) r.sabs = sabs;
  }
  r.n++;
}

// squared distances from xi to the nearest and the farthest point of the record's box
inline void nonlocal_record_dist2(const NonlocalCellRecord &r, const double xi[3], int dim, double &near2,
                                  double &far2)
{
  near2 = far2 = 0.0;
  for (int d = 0; d < dim; d++) {
    const double a = r.lo[d] - xi[d], b = xi[d] - r.hi[d];
    const double g = (a > 0.0) ? a : ((b > 0.0) ? b : 0.0);
    const double f = std::fmax(std::fabs(a), std::fabs(b));
    near2 += g * g;
    far2 += f * f;
  }
}

// True if the largest principal value of the disc average about xi (radius^2 R2, bell weight,
// the particles of the records rec[cells[0..n-1]], which must include every cell that holds a
// particle within R of xi) plus the largest pore pressure of the disc is certainly below
// threshold (see the head of this file); false if it may reach it.
inline bool nonlocal_average_below(const NonlocalCellRecord *rec, const int *cells, int n, const double xi[3],
                                   double R2, double threshold, int dim)
{
  static constexpr double Q_MARGIN = 1e-9, VOL_MARGIN = 1e-10, LEVEL_MARGIN = 1e-7, SUM_MARGIN = 1e-10;
  // pore pressure and stress scale of the cells that can hold a particle of the disc
  double pore = 0.0, scale = std::fabs(threshold);
  for (int k = 0; k < n; k++) {
    const NonlocalCellRecord &r = rec[cells[k]];
    if (r.n == 0) continue;
    double near2, far2;
    nonlocal_record_dist2(r, xi, dim, near2, far2);
    if (1.0 - near2 / R2 + Q_MARGIN <= 0.0) continue;
    if (!(r.pfmax <= pore)) pore = r.pfmax;
    if (!(r.sabs <= scale)) scale = r.sabs;
  }
  const double level = threshold - pore - LEVEL_MARGIN * (scale + pore);
  double sum = 0.0, mag = 0.0;
  for (int k = 0; k < n; k++) {
    const NonlocalCellRecord &r = rec[cells[k]];
    if (r.n == 0) continue;
    double near2, far2;
    nonlocal_record_dist2(r, xi, dim, near2, far2);
    if (!(near2 <= far2)) return false;    // NaN position
    const double excess = r.s1max - level;
    double term;
    if (excess >= 0.0) {
      const double q = std::fmin(1.0, 1.0 - near2 / R2 + Q_MARGIN);
      if (q <= 0.0) continue;    // no particle of the cell in the disc
      term = q * q * (r.vol * (1.0 + VOL_MARGIN)) * excess;
    } else if (excess < 0.0) {
      const double q = 1.0 - far2 / R2 - Q_MARGIN;
      if (q <= 0.0) continue;    // some of the cell may lie outside the disc: at most 0
      term = q * q * (r.vol * (1.0 - VOL_MARGIN)) * excess;
    } else
      return false;    // NaN
    sum += term;
    mag += std::fabs(term);
  }
  return sum + SUM_MARGIN * mag < 0.0;
}

// failure nonlocal/gmts: the criterion value is gmts_gated_value(amax, s1, sigt_f) (times inv_f
// with heterogeneous strength: sigt_f = sigma_t f, inv_f = 1 / f; else sigt_f = sigma_t, inv_f = 1)
// compared with sigma_t.  Where the particle's own s1 is below sigt_f the value is min(amax, s1) <=
// s1, and the rounded product is monotone: if s1 inv_f < sigma_t (as the code rounds it) no window
// maximum amax triggers the particle.  Exact, no margin.
inline bool gmts_gate_below(double s1, double sigt_f, double inv_f, bool scaled, double sigt)
{
  return s1 < sigt_f && (scaled ? s1 * inv_f : s1) < sigt;
}

}    // namespace SPHFRAC_NS

#endif
