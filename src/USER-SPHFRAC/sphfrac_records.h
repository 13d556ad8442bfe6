/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: per-atom layouts of the packed state the pair loops of pair
   sphfrac stream through (one contiguous record per local + ghost atom,
   built once per step) and of the per-atom pair sums.  Internal to
   pair_sphfrac*.cpp.
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_RECORDS_H
#define LMP_SPHFRAC_RECORDS_H

#include <cstddef>

namespace SPHFRAC_NS {

// rate loop: position, velocity, volume m/rho, mass; a failed particle gets a far-away position,
// so that its pairs fail the cutoff test without a look at its mode
template <int DIM> struct RateRec {
  static constexpr int X = 0, V = DIM, VOL = 2 * DIM, M = 2 * DIM + 1, N = 2 * DIM + 2;
};
// accumulators per atom: L (DIM x DIM, row-major), M (symmetric: 2D xx yy xy, 3D xx yy zz xy xz
// yz), drho
template <int DIM> struct AccRec {
  static constexpr int NS = DIM * (DIM + 1) / 2;
  static constexpr int L = 0, M = DIM * DIM, RHO = DIM * DIM + NS, N = DIM * DIM + NS + 1;
};
// row and column of the symmetric components (layout of AccRec::M)
template <int DIM> struct SymIdx {
  static constexpr int row(int k) { return (DIM == 2) ? (k < 2 ? k : 0) : (k < 3 ? k : (k < 5 ? 0 : 1)); }
  static constexpr int col(int k) { return (DIM == 2) ? (k < 2 ? k : 1) : (k < 3 ? k : (k == 3 ? 1 : 2)); }
};
// the symmetric M of an accumulator record as a full matrix (the rest of M3 untouched)
template <int DIM> inline void sym_to_full(const double *m, double M3[3][3])
{
  for (int k = 0; k < AccRec<DIM>::NS; k++) {
    const int a = SymIdx<DIM>::row(k), b = SymIdx<DIM>::col(k);
    M3[a][b] = M3[b][a] = m[k];
  }
}
// correct full, the sums of the correction matrix: position and volume m/rho after the update
// (0: not intact, no pairs summed)
struct CorrRec {
  static constexpr int X = 0, VOL = 3, N = 4;
};
// correct full, the pair sums of the correction matrix per atom: M (the layout of AccRec::M),
// padded to 64 bytes in 3D (one cache line of the accumulator array, which it reuses: the rate
// loop's sums are spent by then)
template <int DIM> struct CorrAcc {
  static constexpr int M = 0, N = (DIM == 3) ? 8 : 4;
};
// force loop: position, velocity, rho, mass, the per-atom tensor A (s/rho^2, symmetric: 2D xx yy
// xy, 3D xx yy zz xy xz yz; correct full: (s/rho^2) B^T, general DIM x DIM by columns) and the
// artificial stress (symmetric)
template <int DIM, int FULL = 0> struct ForceRec {
  static constexpr int NT = (DIM == 2) ? 3 : 6;
  static constexpr int NA = FULL ? DIM * DIM : NT;
  // 3D: records padded to a multiple of 64 bytes, so that x to A (the force loop's fields) lie in
  // the first two cache lines of each (the arrays are 64-byte aligned; correct full: T's last
  // value in the third)
  static constexpr int X = 0, V = DIM, RHO = 2 * DIM, M = 2 * DIM + 1, A = 2 * DIM + 2, R = A + NA,
                       N = (DIM == 3) ? (R + NT + 7) / 8 * 8 : R + NT;
};
// the first element at or after p on a 64-byte boundary (the packed records start there: a 64-byte
// rate record is one cache line, a 128-byte accumulator record two; the array has 8 spare
// elements)
inline double *align64(double *p)
{
  const unsigned long long u = (unsigned long long) (size_t) p;
  return p + ((64 - (u & 63)) & 63) / sizeof(double);
}
// smallest eigenvalue of the correction matrix for which the correction is applied
constexpr double CORRECTION_MIN_EIGEN = 0.2;
// far-away position of failed particles in the rate record (squares stay finite in 3D)
constexpr double FAR_AWAY = 1e100;

}    // namespace SPHFRAC_NS

#endif
