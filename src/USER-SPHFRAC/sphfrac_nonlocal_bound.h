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

   Refinements.  A box instead of a point (near and far over all pairs of
   points of the two boxes) gives one bound for every candidate of a cell.  A
   cell whose term is positive may be replaced by the terms of its particles:
   each a cell of one particle (for a box), or W_j (s1_j - T) with the very
   weights of the average (for a point), which is the mean itself.

   Round-off.  The code's weights, distances and principal values are
   rounded; the bound widens every rounded quantity by far more than its
   error: q = 1 - r^2/R^2 of the box by 1e-9 (the rounding of q is a few
   1e-16), the volume sums by 1e-10 relative, the level by 1e-7 of the
   stress scale (largest |s_ab| of the particles + |threshold| + pore pressure;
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

// squared distances from the box [plo, phi] (a point: plo = phi) to the nearest and the farthest
// point of the record's box: over all pairs of points of the two boxes, the smallest and the largest
inline void nonlocal_record_dist2(const NonlocalCellRecord &r, const double plo[3], const double phi[3], int dim,
                                  double &near2, double &far2)
{
  near2 = far2 = 0.0;
  for (int d = 0; d < dim; d++) {
    const double a = r.lo[d] - phi[d], b = plo[d] - r.hi[d];
    const double g = (a > b) ? a : b;
    const double fa = r.hi[d] - plo[d], fb = phi[d] - r.lo[d];
    const double f = (fa > fb) ? fa : fb;
    if (g > 0.0) near2 += g * g;
    far2 += f * f;
  }
}

// The sum of the cell terms (see the head of this file) at the level over n consecutive records,
// and the largest pore pressure of those that reach into the disc; ok false for a NaN.
struct NonlocalCellSum {
  double sum = 0.0, mag = 0.0, pore = 0.0;
  bool ok = true;
};

// A cell whose term is positive (its largest s1 reaches the level) may instead be summed over its
// particles: exact(r, level, sum, mag) adds the terms of its particles (nonlocal_particle_term,
// or W_j (s1_j - level) with the weights W_j of the average, computed as there, for a point) to
// sum and mag (a NaN sum: no rejection) and returns true; false (NonlocalNoExact) adds nothing and
// keeps the cell term.
struct NonlocalNoExact {
  bool operator()(const NonlocalCellRecord &, double, double &, double &) const { return false; }
};

template <class Exact = NonlocalNoExact>
inline void nonlocal_cell_sum_add(NonlocalCellSum &acc, const NonlocalCellRecord *rec, int n, const double plo[3],
                                  const double phi[3], double invR2, double level, int dim,
                                  const Exact &exact = Exact())
{
  static constexpr double Q_MARGIN = 1e-9, VOL_MARGIN = 1e-10;
  for (int k = 0; k < n; k++) {
    const NonlocalCellRecord &r = rec[k];
    if (r.n == 0) continue;
    double near2, far2;
    nonlocal_record_dist2(r, plo, phi, dim, near2, far2);
    const double qnear = 1.0 - near2 * invR2 + Q_MARGIN;
    if (!(qnear > 0.0)) {
      if (qnear != qnear) acc.ok = false;    // NaN position
      continue;                              // no particle of the cell in the disc
    }
    if (!(r.pfmax <= acc.pore)) acc.pore = r.pfmax;
    const double excess = r.s1max - level;
    double term;
    if (excess >= 0.0) {
      if (exact(r, level, acc.sum, acc.mag)) continue;
      const double q = std::fmin(1.0, qnear);
      term = q * q * (r.vol * (1.0 + VOL_MARGIN)) * excess;
    } else if (excess < 0.0) {
      const double q = 1.0 - far2 * invR2 - Q_MARGIN;
      if (!(q > 0.0)) {
        if (q != q) acc.ok = false;
        continue;    // some of the cell may lie outside the disc: at most 0
      }
      term = q * q * (r.vol * (1.0 - VOL_MARGIN)) * excess;
    } else {
      acc.ok = false;    // NaN
      continue;
    }
    acc.sum += term;
    acc.mag += std::fabs(term);
  }
}

// The bound's term of one particle (position x, volume m / rho, largest principal stress s1) for
// every point of the box [plo, phi]: as a cell of one particle (the same margins); added to sum
// and its magnitude to mag; false for a NaN.
inline bool nonlocal_particle_term(const double x[3], double vol, double s1, const double plo[3],
                                   const double phi[3], double invR2, double level, int dim, double &sum,
                                   double &mag)
{
  NonlocalCellRecord r;
  nonlocal_record_clear(r);
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  nonlocal_record_add(r, x, vol, s1, 0.0, zero);
  NonlocalCellSum acc;
  nonlocal_cell_sum_add(acc, &r, 1, plo, phi, invR2, level, dim);
  sum += acc.sum;
  mag += acc.mag;
  return acc.ok;
}

// True if the largest principal value of the disc average about xi (radius^2 R2, bell weight)
// plus the largest pore pressure of the disc is certainly below threshold (see the head of this
// file), for every xi of the box [plo, phi] (a candidate: plo = phi = its position); false if it
// may reach it.  for_runs(f) calls f(first, n) for runs of n consecutive records that together
// include every cell holding a particle within R of the box.  scale: at least the largest |s_ab|
// of the records' particles (the stress scale of the round-off margin).  One pass over the cells
// without pore pressure, a second one at the level lowered by the pore pressure found.  For a box,
// near and far are over all pairs of points, so the bound holds for each point of it.
template <class ForRuns, class Exact = NonlocalNoExact>
inline bool nonlocal_average_below(ForRuns for_runs, const double plo[3], const double phi[3], double R2,
                                   double threshold, double scale, int dim, const Exact &exact = Exact())
{
  static constexpr double LEVEL_MARGIN = 1e-7, SUM_MARGIN = 1e-10;
  if (!(scale >= 0.0)) return false;
  const double invR2 = 1.0 / R2, margin = LEVEL_MARGIN * (scale + std::fabs(threshold));
  NonlocalCellSum acc;
  double level = threshold - margin;
  for_runs([&](const NonlocalCellRecord *first, int n) {
    nonlocal_cell_sum_add(acc, first, n, plo, phi, invR2, level, dim, exact);
  });
  if (acc.ok && acc.pore > 0.0) {
    level = threshold - acc.pore - margin - LEVEL_MARGIN * acc.pore;
    acc = NonlocalCellSum();
    for_runs([&](const NonlocalCellRecord *first, int n) {
      nonlocal_cell_sum_add(acc, first, n, plo, phi, invR2, level, dim, exact);
    });
  }
  return acc.ok && acc.pore == acc.pore && acc.sum + SUM_MARGIN * acc.mag < 0.0;
}

// the same over the records rec[cells[0..n-1]]
inline bool nonlocal_average_below(const NonlocalCellRecord *rec, const int *cells, int n, const double xi[3],
                                   double R2, double threshold, double scale, int dim)
{
  return nonlocal_average_below(
      [&](auto f) {
        for (int k = 0; k < n; k++) f(rec + cells[k], 1);
      },
      xi, xi, R2, threshold, scale, dim);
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
