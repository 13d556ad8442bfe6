/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: the per-pair terms of pair sphfrac, each written once and
   called by every pair loop (rate loop, force loop, virial tally, the
   correction pass, the contact branch) and by every instruction set's
   instance of them (pair_sphfrac_loops.h, compiled once per ISA):

     pair_bonded           the bonding rule (both intact, no cut)
     PairVec               a vector of DIM components in lanes: x and y on a
                           pair of lanes, z apart
     SymLanes              a symmetric tensor in lanes (xx yy | zz | xy | xz yz)
     RateTerms             the velocity-gradient, correction-matrix and
                           density-rate sums, as a table of products, and
                           rate_sums_of, their loop on 1, 2, 4 or 8 lanes
     CorrectionSums        correct full's correction-matrix sums: the M
                           fields of the table, on 1 or 4 lanes
     viscous_term / pair_viscosity   Monaghan's artificial viscosity Pi_ij
     artificial_stress_weight        f(w) = (W / W(dp))^n
     pair_force            the momentum pair term F_ij

   Every function is a chain of operations on lanes that is, per lane, the
   scalar operation of the formula: the default build and the AVX2 build give
   the same bits; the FMA builds fuse multiplies and adds where the compiler
   chooses (the last bits differ).  A new per-pair force term goes into
   pair_force (and its per-atom data into ForceRec / force_pack); a new rate
   sum into AccRec and RateTerms.
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_PAIR_TERMS_H
#define LMP_SPHFRAC_PAIR_TERMS_H

#include "sphfrac_records.h"
#include "sphfrac_simd.h"

#include <cmath>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"    // values of always-inlined code only (see sphfrac_simd.h)
#endif

namespace SPHFRAC_NS {

// The bonding rule: a pair interacts through the kernel (stress, viscosity, artificial stress,
// rate sums) when both particles are intact and no fissure or crack cut crosses it; otherwise at
// most by contact.  (The rate loop also needs the pair inside the support; a failed particle's
// rate record lies FAR_AWAY, so that test covers intact_j there.)
SPHFRAC_SIMD_INLINE bool pair_bonded(bool intact_i, bool intact_j, bool cut)
{
  return intact_i && intact_j && !cut;
}

// DIM components: x, y on a pair of lanes, z apart (2D: z unused, 0)
template <int DIM> struct PairVec {
  v2d xy;
  double z;
  SPHFRAC_SIMD_INLINE double x() const { return xy[0]; }
  SPHFRAC_SIMD_INLINE double y() const { return xy[1]; }
  SPHFRAC_SIMD_INLINE double operator[](int k) const { return k < 2 ? xy[k] : z; }
};
template <int DIM> SPHFRAC_SIMD_INLINE PairVec<DIM> vec_load(const double *p)
{
  return PairVec<DIM>{load2(p), (DIM == 3) ? p[2] : 0.0};
}
template <int DIM> SPHFRAC_SIMD_INLINE PairVec<DIM> operator-(const PairVec<DIM> &a, const PairVec<DIM> &b)
{
  return PairVec<DIM>{a.xy - b.xy, (DIM == 3) ? a.z - b.z : 0.0};
}
// s a (the scalar on the left: the order of the scalar products it replaces)
template <int DIM> SPHFRAC_SIMD_INLINE PairVec<DIM> operator*(double s, const PairVec<DIM> &a)
{
  return PairVec<DIM>{splat2(s) * a.xy, (DIM == 3) ? s * a.z : 0.0};
}
// a . b summed as (x + y) + z
template <int DIM> SPHFRAC_SIMD_INLINE double dot(const PairVec<DIM> &a, const PairVec<DIM> &b)
{
  const v2d p = a.xy * b.xy;
  return (DIM == 3) ? (p[0] + p[1]) + a.z * b.z : p[0] + p[1];
}

// symmetric tensor in the record layout (2D xx yy xy, 3D xx yy zz xy xz yz) as lanes: d = (xx, yy),
// zz, xy, o = (xz, yz)
template <int DIM> struct SymLanes {
  v2d d;
  double zz, xy;
  v2d o;
};
template <int DIM> SPHFRAC_SIMD_INLINE SymLanes<DIM> sym_zero()
{
  return SymLanes<DIM>{splat2(0.0), 0.0, 0.0, splat2(0.0)};
}
template <int DIM> SPHFRAC_SIMD_INLINE SymLanes<DIM> sym_load(const double *p)
{
  if (DIM == 2) return SymLanes<DIM>{load2(p), 0.0, p[2], splat2(0.0)};
  return SymLanes<DIM>{load2(p), p[2], p[3], load2(p + 4)};
}
template <int DIM> SPHFRAC_SIMD_INLINE void sym_store(double *p, const SymLanes<DIM> &a)
{
  store2(p, a.d);
  if (DIM == 2) {
    p[2] = a.xy;
  } else {
    p[2] = a.zz;
    p[3] = a.xy;
    store2(p + 4, a.o);
  }
}
// a -= sym(b g^T): the components b_r g_c of the layout (xx yy | zz | xy | xz yz)
template <int DIM>
SPHFRAC_SIMD_INLINE void sym_sub_outer(SymLanes<DIM> &a, const PairVec<DIM> &b, const PairVec<DIM> &g)
{
  a.d -= b.xy * g.xy;
  a.xy -= b.x() * g.y();
  if (DIM == 3) {
    a.zz -= b.z * g.z;
    a.o -= b.xy * splat2(g.z);
  }
}
template <int DIM> SPHFRAC_SIMD_INLINE SymLanes<DIM> operator+(const SymLanes<DIM> &a, const SymLanes<DIM> &b)
{
  if (DIM == 2) return SymLanes<DIM>{a.d + b.d, 0.0, a.xy + b.xy, splat2(0.0)};
  return SymLanes<DIM>{a.d + b.d, a.zz + b.zz, a.xy + b.xy, a.o + b.o};
}
// a += s b
template <int DIM> SPHFRAC_SIMD_INLINE void sym_add_scaled(SymLanes<DIM> &a, double s, const SymLanes<DIM> &b)
{
  a.d += splat2(s) * b.d;
  a.xy += s * b.xy;
  if (DIM == 3) {
    a.zz += s * b.zz;
    a.o += splat2(s) * b.o;
  }
}
// a -= p 1
template <int DIM> SPHFRAC_SIMD_INLINE void sym_sub_diagonal(SymLanes<DIM> &a, double p)
{
  a.d -= splat2(p);
  if (DIM == 3) a.zz -= p;
}
// m (a . g): rows (xx g_x + xy g_y) + xz g_z, (yy g_y + xy g_x) + yz g_z, (xz g_x + yz g_y) + zz g_z
template <int DIM>
SPHFRAC_SIMD_INLINE PairVec<DIM> sym_times_scaled(double m, const SymLanes<DIM> &a, const PairVec<DIM> &g)
{
  const v2d t = a.d * g.xy + splat2(a.xy) * swap2(g.xy);
  if (DIM == 2) return PairVec<DIM>{splat2(m) * t, 0.0};
  const v2d tz = a.o * g.xy;
  return PairVec<DIM>{splat2(m) * (t + a.o * splat2(g.z)), m * ((tz[0] + tz[1]) + a.zz * g.z)};
}

/* ----------------------------------------------------------------------
   the rate sums: per pair, for i (with V_j, m_j) and for j (with V_i, m_i)
     L += V (v_j - v_i) g^T,  M -= V (x_i - x_j) g^T (symmetric part),
     drho += m (v_i - v_j) . g,     g = grad_i W_ij = (dW/dr / r) (x_i - x_j),
   written once, as a table: every field k of the accumulator record (AccRec) is a product
     sum_k -= (V sd[left(k)]) rhs[right(k)]
   of the difference of the two rate records, sd = (x_i - x_j, v_i - v_j, ..), and
   rhs = (g, -(v_i - v_j) . g); left(k) = MASS: the mass m, unscaled.  (The negated operands give
   the same bits as the formulas: negation is exact.)  A new sum is a new field of AccRec and its
   two entries here.
------------------------------------------------------------------------- */

template <int DIM> struct RateTerms {
  using RR = RateRec<DIM>;
  using AR = AccRec<DIM>;
  static constexpr int MASS = -1;     // left operand: the mass of the other particle
  static constexpr int VDOTG = DIM;   // right operand: -(v_i - v_j) . g
  static constexpr int left(int k)
  {
    return k < AR::M ? RR::V + (k - AR::L) / DIM : (k < AR::RHO ? RR::X + SymIdx<DIM>::row(k - AR::M) : MASS);
  }
  static constexpr int right(int k)
  {
    return k < AR::M ? (k - AR::L) % DIM : (k < AR::RHO ? SymIdx<DIM>::col(k - AR::M) : VDOTG);
  }
};

// correct full's pass over the bonded pairs: the M fields of the table for one side, into m (the
// M block of an accumulator record); d = x_i - x_j, g
template <int DIM>
SPHFRAC_SIMD_INLINE void correction_pair_add(double *m, double vol, const double *d, const double *g)
{
  using RT = RateTerms<DIM>;
  using AR = AccRec<DIM>;
  for (int k = AR::M; k < AR::RHO; k++) m[k - AR::M] -= (vol * d[RT::left(k) - RT::RR::X]) * g[RT::right(k)];
}

// correct full's sums of the correction matrix, M_i -= V_j (x_i - x_j) g^T and M_j -= V_i (x_i -
// x_j) g^T (symmetric part), are the M fields of the rate table with the volumes and positions
// of this step: a correction record (CorrRec: x, y, z, V = m/rho, 0 where not intact) gives the
// left operands V d_row, g = (dW/dr / r) d the right ones, g_col; the sums lie in CorrAcc (M,
// then padding).  On W lanes: chunk C of the CorrAcc record as one value, its lane t the field
// C W + t (past the M fields: 0 times 0).
template <int DIM, int W, int C> struct CorrChunk {
  using RT = RateTerms<DIM>;
  using AR = AccRec<DIM>;
  static constexpr bool pad(int t) { return C * W + t >= AR::NS; }
  // lanes of (d, 0) and (g, 0): lane W is the first of the zero vector
  static constexpr int row(int t) { return pad(t) ? W : RT::left(AR::M + C * W + t) - RateRec<DIM>::X; }
  static constexpr int col(int t) { return pad(t) ? W : RT::right(AR::M + C * W + t); }
};
template <int W> struct CorrLanes;
#if defined(__GNUC__) || defined(__clang__)
// a correction record (x, y, z, V) as one quadruple
template <> struct CorrLanes<4> {
  using V = v4d;
  static SPHFRAC_SIMD_INLINE V load_rec(const double *p) { return load4(p); }
  static SPHFRAC_SIMD_INLINE V load(const double *p) { return load4(p); }
  static SPHFRAC_SIMD_INLINE void store(double *p, V v) { store4(p, v); }
  static SPHFRAC_SIMD_INLINE V zero() { return splat4(0.0); }
  static SPHFRAC_SIMD_INLINE V vol(V r) { return shuf4<CorrRec::VOL, CorrRec::VOL, CorrRec::VOL, CorrRec::VOL>(r, r); }
  template <class CH> static SPHFRAC_SIMD_INLINE V rows(V d, V z)
  {
    return shuf4<CH::row(0), CH::row(1), CH::row(2), CH::row(3)>(d, z);
  }
  template <class CH> static SPHFRAC_SIMD_INLINE V cols(V g, V z)
  {
    return shuf4<CH::col(0), CH::col(1), CH::col(2), CH::col(3)>(g, z);
  }
};
#endif

// chunks C .. NC-1 of one pair: i's sums (registers) and, where to_j, j's record mj
template <int DIM, int W, int C, int NC> struct CorrChunks {
  using LN = CorrLanes<W>;
  using V = typename LN::V;
  static SPHFRAC_SIMD_INLINE void add(V *sum_i, bool to_j, double *mj, V d, V g, V z, V vol_j, V vol_i)
  {
    using CH = CorrChunk<DIM, W, C>;
    const V rows = LN::template rows<CH>(d, z), cols = LN::template cols<CH>(g, z);
    sum_i[C] = sum_i[C] - (vol_j * rows) * cols;
    if (to_j) LN::store(mj + C * W, LN::load(mj + C * W) - (vol_i * rows) * cols);
    CorrChunks<DIM, W, C + 1, NC>::add(sum_i, to_j, mj, d, g, z, vol_j, vol_i);
  }
  static SPHFRAC_SIMD_INLINE void load(V *sum, const double *m)
  {
    sum[C] = LN::load(m + C * W);
    CorrChunks<DIM, W, C + 1, NC>::load(sum, m);
  }
  static SPHFRAC_SIMD_INLINE void store(double *m, const V *sum)
  {
    LN::store(m + C * W, sum[C]);
    CorrChunks<DIM, W, C + 1, NC>::store(m, sum);
  }
};
template <int DIM, int W, int NC> struct CorrChunks<DIM, W, NC, NC> {
  template <class V> static SPHFRAC_SIMD_INLINE void add(V *, bool, double *, V, V, V, V, V) {}
  template <class V> static SPHFRAC_SIMD_INLINE void load(V *, const double *) {}
  template <class V> static SPHFRAC_SIMD_INLINE void store(double *, const V *) {}
};

// The correction sums of particle i over its n interacting pairs (the rate loop's compacted
// neighbours cj, (dW/dr)/r fr) from the records C into the accumulators a, W fields at a time;
// i's sums in registers from its accumulator's value on (i never is one of its own j), j's
// into its record where to_j(j); pairs with a non-intact j or where skip(k) are left out
template <int DIM, int W> struct CorrectionSums {
  template <class ToJ, class Skip, class Prefetch>
  static SPHFRAC_SIMD_INLINE void of(const double *C, double *a, int i, const int *cj, const double *fr, int n,
                                     ToJ to_j, Skip skip, Prefetch prefetch)
  {
    using LN = CorrLanes<W>;
    using V = typename LN::V;
    using CA = CorrAcc<DIM>;
    static_assert(CA::N % W == 0, "the correction accumulator is a whole number of lane groups");
    constexpr int NC = CA::N / W;
    using CC = CorrChunks<DIM, W, 0, NC>;
    const V rec_i = LN::load_rec(C + (size_t) CorrRec::N * i), z = LN::zero();
    const V vol_i = LN::vol(rec_i);
    double *mi = a + (size_t) CA::N * i + CA::M;
    V sum[NC];
    CC::load(sum, mi);
    for (int k = 0; k < n; k++) {
      prefetch(k);
      const int j = cj[k];
      const double *cjr = C + (size_t) CorrRec::N * j;
      if (cjr[CorrRec::VOL] == 0.0 || skip(k)) continue;
      const V rec_j = LN::load_rec(cjr);
      const V d = rec_i - rec_j;
      const V g = fr[k] * d;
      CC::add(sum, to_j(j), a + (size_t) CA::N * j + CA::M, d, g, z, LN::vol(rec_j), vol_i);
    }
    CC::store(mi, sum);
  }
};
// one lane: each product as correction_pair_add
template <int DIM> struct CorrectionSums<DIM, 1> {
  template <class ToJ, class Skip, class Prefetch>
  static SPHFRAC_SIMD_INLINE void of(const double *C, double *a, int i, const int *cj, const double *fr, int n,
                                     ToJ to_j, Skip skip, Prefetch prefetch)
  {
    using CA = CorrAcc<DIM>;
    constexpr int NS = AccRec<DIM>::NS;
    const double *ci = C + (size_t) CorrRec::N * i;
    const double vol_i = ci[CorrRec::VOL];
    double *mi_acc = a + (size_t) CA::N * i + CA::M;
    double mi[NS];
    for (int k = 0; k < NS; k++) mi[k] = mi_acc[k];
    for (int k = 0; k < n; k++) {
      prefetch(k);
      const int j = cj[k];
      const double *cjr = C + (size_t) CorrRec::N * j;
      const double vol_j = cjr[CorrRec::VOL];
      if (vol_j == 0.0 || skip(k)) continue;
      double d[DIM], g[DIM];
      for (int c = 0; c < DIM; c++) {
        d[c] = ci[CorrRec::X + c] - cjr[CorrRec::X + c];
        g[c] = fr[k] * d[c];
      }
      correction_pair_add<DIM>(mi, vol_j, d, g);
      if (to_j(j)) correction_pair_add<DIM>(a + (size_t) CA::N * j + CA::M, vol_i, d, g);
    }
    for (int k = 0; k < NS; k++) mi_acc[k] = mi[k];
  }
};

// The table's products on W lanes at a time: the W fields C W .. C W + W - 1 (chunk C) of the
// record as one value.  RateLanes<DIM, W> holds what a width needs: Rec, a rate record (the
// operand source), Rhs, the right operands, and the lane selections (shuffles) by the table.
template <int DIM, int W> struct RateLanes;
template <int DIM, int W, int C> struct RateChunk {
  using RT = RateTerms<DIM>;
  static constexpr int k(int t) { return C * W + t; }
  // left operand's lane of sd (the mass lane: any, replaced below)
  static constexpr int src(int t) { return RT::left(k(t)) == RT::MASS ? 0 : RT::left(k(t)); }
  static constexpr bool has_mass(int t) { return RT::left(k(t)) == RT::MASS; }
  // lane t of (l, the part of the record that holds the mass): the mass lane's mass, else l's
  static constexpr int blend(int t) { return has_mass(t) ? W + (W == 4 ? 3 : RT::RR::M % W) : t; }
  // right operand's lane of (g, the lanes of which the first is -(v_i - v_j) . g)
  static constexpr int rhs(int t) { return RT::right(k(t)) == RT::VDOTG ? W : RT::right(k(t)); }
};

// one lane (any DIM, any instruction set)
template <int DIM> struct RateLanes<DIM, 1> {
  using RR = RateRec<DIM>;
  using V = double;
  struct Rec {
    double e[RR::N];
  };
  struct Rhs {
    double e[DIM + 1];
  };
  static SPHFRAC_SIMD_INLINE Rec load_rec(const double *p)
  {
    Rec r;
    for (int k = 0; k < RR::N; k++) r.e[k] = p[k];
    return r;
  }
  static SPHFRAC_SIMD_INLINE Rec sub(const Rec &a, const Rec &b)
  {
    Rec r;
    for (int k = 0; k < RR::N; k++) r.e[k] = a.e[k] - b.e[k];
    return r;
  }
  static SPHFRAC_SIMD_INLINE V vol(const Rec &r) { return r.e[RR::VOL]; }
  static SPHFRAC_SIMD_INLINE Rhs rhs(double fr, const Rec &sd)
  {
    Rhs q;
    for (int c = 0; c < DIM; c++) q.e[c] = fr * sd.e[RR::X + c];
    // (x, y) products as a pair of lanes, the order of the other widths' sums: no contraction
    // with FMA
    const v2d vxy = make2(sd.e[RR::V], sd.e[RR::V + 1]) * make2(q.e[0], q.e[1]);
    double vg = vxy[0] + vxy[1];
    if (DIM == 3) vg = vg + sd.e[RR::V + DIM - 1] * q.e[DIM - 1];
    q.e[DIM] = -vg;
    return q;
  }
  template <int C> static SPHFRAC_SIMD_INLINE V left(const Rec &sd, V volume, const Rec &other)
  {
    using CH = RateChunk<DIM, 1, C>;
    return CH::has_mass(0) ? other.e[RR::M] : volume * sd.e[CH::src(0)];
  }
  template <int C> static SPHFRAC_SIMD_INLINE V right(const Rhs &q) { return q.e[RateTerms<DIM>::right(C)]; }
  static SPHFRAC_SIMD_INLINE V load(const double *p) { return *p; }
  static SPHFRAC_SIMD_INLINE void store(double *p, V v) { *p = v; }
  static SPHFRAC_SIMD_INLINE V zero() { return 0.0; }
};

// two lanes: the default loops (one SSE2 register on x86-64, NEON on ARM64).  A rate record as
// pairs, its value r lane r % 2 of pair r / 2; the right operands (g, -(v_i - v_j) . g) likewise;
// the two fields of a chunk take their operands from one pair or from two (one shuffle)
template <int DIM> struct RateLanes<DIM, 2> {
  using RR = RateRec<DIM>;
  using V = v2d;
  static_assert(RR::N % 2 == 0 && RR::M == RR::N - 1, "a rate record is whole pairs, the mass last");
  static constexpr int NP = RR::N / 2;
  struct Rec {
    v2d e[NP];
  };
  struct Rhs {
    v2d e[(DIM + 2) / 2];
  };
  // (lane S0, lane S1) of the values of e
  template <int S0, int S1> static SPHFRAC_SIMD_INLINE v2d pick(const v2d *e)
  {
    return shuf2<S0 % 2, 2 + S1 % 2>(e[S0 / 2], e[S1 / 2]);
  }
  static SPHFRAC_SIMD_INLINE Rec load_rec(const double *p)
  {
    Rec r;
    for (int k = 0; k < NP; k++) r.e[k] = load2(p + 2 * k);
    return r;
  }
  static SPHFRAC_SIMD_INLINE Rec sub(const Rec &a, const Rec &b)
  {
    Rec r;
    for (int k = 0; k < NP; k++) r.e[k] = a.e[k] - b.e[k];
    return r;
  }
  static SPHFRAC_SIMD_INLINE V vol(const Rec &r) { return pick<RR::VOL, RR::VOL>(r.e); }
  static SPHFRAC_SIMD_INLINE Rhs rhs(double fr, const Rec &sd)
  {
    // the operations of the one-lane rhs, lane by lane
    static_assert(RR::X == 0, "x_i - x_j: the first values of the record");
    Rhs q;
    const v2d gxy = splat2(fr) * sd.e[0];
    const v2d vxy = pick<RR::V, RR::V + 1>(sd.e) * gxy;
    double vg = vxy[0] + vxy[1];
    if (DIM == 3) {
      const double gz = fr * sd.e[1][0];
      vg = vg + sd.e[(RR::V + DIM - 1) / 2][(RR::V + DIM - 1) % 2] * gz;
      q.e[0] = gxy;
      q.e[(DIM + 2) / 2 - 1] = make2(gz, -vg);
    } else {
      q.e[0] = gxy;
      q.e[(DIM + 2) / 2 - 1] = splat2(-vg);
    }
    return q;
  }
  template <int C> static SPHFRAC_SIMD_INLINE V left(const Rec &sd, V volume, const Rec &other)
  {
    using CH = RateChunk<DIM, 2, C>;
    const V l = volume * pick<CH::src(0), CH::src(1)>(sd.e);
    if (!CH::has_mass(0) && !CH::has_mass(1)) return l;
    // the mass: lane 1 of the record's last pair
    return shuf2<CH::has_mass(0) ? 3 : 0, CH::has_mass(1) ? 3 : 1>(l, other.e[NP - 1]);
  }
  template <int C> static SPHFRAC_SIMD_INLINE V right(const Rhs &q)
  {
    return pick<RateTerms<DIM>::right(2 * C), RateTerms<DIM>::right(2 * C + 1)>(q.e);
  }
  static SPHFRAC_SIMD_INLINE V load(const double *p) { return load2(p); }
  static SPHFRAC_SIMD_INLINE void store(double *p, V v) { store2(p, v); }
  static SPHFRAC_SIMD_INLINE V zero() { return splat2(0.0); }
};

#if defined(__GNUC__) || defined(__clang__)
// four lanes: a rate record as two quadruples, its first four values and its last four (2D: the
// two overlap); lane r of the record is lane src4(r) of the pair (lo, hi)
template <int DIM> struct RateLanes<DIM, 4> {
  using RR = RateRec<DIM>;
  using V = v4d;
  struct Rec {
    v4d lo, hi;
  };
  struct Rhs {
    v4d g, x;
  };
  static_assert(RR::N >= 4 && RR::N <= 8, "a rate record is two quadruples");
  static constexpr int src4(int r) { return r < 4 ? r : 4 + r - (RR::N - 4); }
  static SPHFRAC_SIMD_INLINE Rec load_rec(const double *p) { return Rec{load4(p), load4(p + RR::N - 4)}; }
  static SPHFRAC_SIMD_INLINE Rec sub(const Rec &a, const Rec &b) { return Rec{a.lo - b.lo, a.hi - b.hi}; }
  static SPHFRAC_SIMD_INLINE V vol(const Rec &r)
  {
    constexpr int K = src4(RR::VOL);
    return shuf4<K, K, K, K>(r.lo, r.hi);
  }
  static SPHFRAC_SIMD_INLINE Rhs rhs(double fr, const Rec &sd)
  {
    Rhs q;
    q.g = splat4(fr) * sd.lo;    // lanes 0 .. DIM-1: g
    constexpr int A = src4(RR::V), B = src4(RR::V + 1), C = src4(RR::V + DIM - 1);
    const v4d vg = shuf4<A, B, C, A>(sd.lo, sd.hi) * q.g;
    // (a broadcast: a lane inserted into a vector goes through memory)
    const double x = (DIM == 3) ? -((vg[0] + vg[1]) + vg[2]) : -(vg[0] + vg[1]);
    q.x = v4d{x, x, x, x};
    return q;
  }
  template <int C> static SPHFRAC_SIMD_INLINE V left(const Rec &sd, V volume, const Rec &other)
  {
    using CH = RateChunk<DIM, 4, C>;
    V l = volume * shuf4<src4(CH::src(0)), src4(CH::src(1)), src4(CH::src(2)), src4(CH::src(3))>(sd.lo, sd.hi);
    // the mass lies in the second quadruple (lane 3)
    static_assert(RR::M == RR::N - 1, "the mass is the last value of a rate record");
    if (CH::has_mass(0) || CH::has_mass(1) || CH::has_mass(2) || CH::has_mass(3))
      l = shuf4<CH::blend(0), CH::blend(1), CH::blend(2), CH::blend(3)>(l, other.hi);
    return l;
  }
  template <int C> static SPHFRAC_SIMD_INLINE V right(const Rhs &q)
  {
    using CH = RateChunk<DIM, 4, C>;
    return shuf4<CH::rhs(0), CH::rhs(1), CH::rhs(2), CH::rhs(3)>(q.g, q.x);
  }
  static SPHFRAC_SIMD_INLINE V load(const double *p) { return load4(p); }
  static SPHFRAC_SIMD_INLINE void store(double *p, V v) { store4(p, v); }
  static SPHFRAC_SIMD_INLINE V zero() { return splat4(0.0); }
};

// eight lanes: a 3D record as one octuple (broadcasts as lane shuffles, see sphfrac_simd.h)
template <> struct RateLanes<3, 8> {
  using RR = RateRec<3>;
  using V = v8d;
  using Rec = v8d;
  struct Rhs {
    v8d g, x;
  };
  static_assert(RR::N == 8, "a 3D rate record is one octuple");
  static SPHFRAC_SIMD_INLINE Rec load_rec(const double *p) { return load8(p); }
  static SPHFRAC_SIMD_INLINE Rec sub(const Rec &a, const Rec &b) { return a - b; }
  static SPHFRAC_SIMD_INLINE V vol(const Rec &r)
  {
    constexpr int K = RR::VOL;
    return shuf8<K, K, K, K, K, K, K, K>(r, r);
  }
  static SPHFRAC_SIMD_INLINE Rhs rhs(double fr, const Rec &sd)
  {
    Rhs q;
    q.g = fr * sd;    // lanes 0-2: g
    constexpr int A = RR::V;
    const v8d vg = shuf8<A, A + 1, A + 2, A, A + 1, A + 2, A, A + 1>(sd, sd) * q.g;
    const double x = -((vg[0] + vg[1]) + vg[2]);
    q.x = v8d{x, x, x, x, x, x, x, x};
    return q;
  }
  template <int C> static SPHFRAC_SIMD_INLINE V left(const Rec &sd, V volume, const Rec &other)
  {
    using CH = RateChunk<3, 8, C>;
    V l = volume * shuf8<CH::src(0), CH::src(1), CH::src(2), CH::src(3), CH::src(4), CH::src(5), CH::src(6),
                         CH::src(7)>(sd, sd);
    if (CH::has_mass(0) || CH::has_mass(1) || CH::has_mass(2) || CH::has_mass(3) || CH::has_mass(4) ||
        CH::has_mass(5) || CH::has_mass(6) || CH::has_mass(7))
      l = shuf8<CH::blend(0), CH::blend(1), CH::blend(2), CH::blend(3), CH::blend(4), CH::blend(5), CH::blend(6),
                CH::blend(7)>(l, other);
    return l;
  }
  template <int C> static SPHFRAC_SIMD_INLINE V right(const Rhs &q)
  {
    using CH = RateChunk<3, 8, C>;
    return shuf8<CH::rhs(0), CH::rhs(1), CH::rhs(2), CH::rhs(3), CH::rhs(4), CH::rhs(5), CH::rhs(6), CH::rhs(7)>(
        q.g, q.x);
  }
  static SPHFRAC_SIMD_INLINE V load(const double *p) { return load8(p); }
  static SPHFRAC_SIMD_INLINE void store(double *p, V v) { store8(p, v); }
  static SPHFRAC_SIMD_INLINE V zero() { return V{}; }
};
#endif

// the table's chunks C .. NC-1 of one pair: i's sums (registers) and, where to_j, j's record aj;
// zero and flush: i's sums set to 0, added to i's record
template <int DIM, int W, int C, int NC> struct RateChunks {
  using LN = RateLanes<DIM, W>;
  using V = typename LN::V;
  using Rec = typename LN::Rec;
  static SPHFRAC_SIMD_INLINE void add(V *sum_i, bool to_j, double *aj, const Rec &sd, const typename LN::Rhs &q,
                                      V vol_j, const Rec &rec_j, V vol_i, const Rec &rec_i)
  {
    const V r = LN::template right<C>(q);
    sum_i[C] = sum_i[C] - LN::template left<C>(sd, vol_j, rec_j) * r;
    if (to_j) LN::store(aj + C * W, LN::load(aj + C * W) - LN::template left<C>(sd, vol_i, rec_i) * r);
    RateChunks<DIM, W, C + 1, NC>::add(sum_i, to_j, aj, sd, q, vol_j, rec_j, vol_i, rec_i);
  }
  static SPHFRAC_SIMD_INLINE void zero(V *sum)
  {
    sum[C] = LN::zero();
    RateChunks<DIM, W, C + 1, NC>::zero(sum);
  }
  static SPHFRAC_SIMD_INLINE void flush(double *ai, const V *sum)
  {
    LN::store(ai + C * W, LN::load(ai + C * W) + sum[C]);
    RateChunks<DIM, W, C + 1, NC>::flush(ai, sum);
  }
};
template <int DIM, int W, int NC> struct RateChunks<DIM, W, NC, NC> {
  using LN = RateLanes<DIM, W>;
  using V = typename LN::V;
  using Rec = typename LN::Rec;
  static SPHFRAC_SIMD_INLINE void add(V *, bool, double *, const Rec &, const typename LN::Rhs &, V, const Rec &, V,
                                      const Rec &)
  {
  }
  static SPHFRAC_SIMD_INLINE void zero(V *) {}
  static SPHFRAC_SIMD_INLINE void flush(double *, const V *) {}
};

// The rate sums of particle i (rate record pi, accumulator record ai) over its n interacting
// pairs (neighbours cj, (dW/dr)/r fr), W fields at a time; j's sums into its record where to_j(j)
template <int DIM, int W, class ToJ, class Prefetch>
SPHFRAC_SIMD_INLINE void rate_sums_of(const double *P, double *a, const double *pi, double *ai, const int *cj,
                                      const double *fr, int n, ToJ to_j, Prefetch prefetch)
{
  using LN = RateLanes<DIM, W>;
  using V = typename LN::V;
  using AR = AccRec<DIM>;
  using RR = RateRec<DIM>;
  static_assert(AR::N % W == 0, "the accumulator record is a whole number of lane groups (pad AccRec)");
  constexpr int NC = AR::N / W;
  const typename LN::Rec rec_i = LN::load_rec(pi);
  const V vol_i = LN::vol(rec_i);
  V sum[NC];
  RateChunks<DIM, W, 0, NC>::zero(sum);
  for (int k = 0; k < n; k++) {
    prefetch(k);
    const int j = cj[k];
    const typename LN::Rec rec_j = LN::load_rec(P + (size_t) RR::N * j);
    const typename LN::Rec sd = LN::sub(rec_i, rec_j);
    const typename LN::Rhs q = LN::rhs(fr[k], sd);
    RateChunks<DIM, W, 0, NC>::add(sum, to_j(j), a + (size_t) AR::N * j, sd, q, LN::vol(rec_j), rec_j, vol_i,
                                   rec_i);
  }
  RateChunks<DIM, W, 0, NC>::flush(ai, sum);
}

/* ----------------------------------------------------------------------
   the momentum pair term
------------------------------------------------------------------------- */

// Monaghan viscosity for approaching pairs only (v_ij . x_ij = vx < 0), without a branch (its sign
// is no branch the processor can predict): t = h min(vx, 0) is 0 for the others, and so is Pi.
// With D = r^2 + eta^2, mu = t / D and Pi = (-alpha c mu + beta mu^2) / rho_avg, in one division
// (ac = alpha c, rhosum = rho_i + rho_j):
SPHFRAC_SIMD_INLINE double viscous_term(double vx, double r2, double hh, double bet, double ac, double eta2,
                                        double rhosum)
{
  const double t = hh * ((vx < 0.0) ? vx : 0.0), D = r2 + eta2;
  return 2.0 * t * (bet * t - ac * D) / (D * D * rhosum);
}
// viscous_term of a pair: d = x_i - x_j, vij = v_i - v_j
template <int DIM>
SPHFRAC_SIMD_INLINE double pair_viscosity(const PairVec<DIM> &d, const PairVec<DIM> &vij, double hh, double bet,
                                          double ac, double eta2, double rhosum)
{
  return viscous_term(dot(vij, d), dot(d, d), hh, bet, ac, eta2, rhosum);
}

// f(w) = (w / w_dp)^n for a pair closer than the initial spacing (w > w_dp: the clumping signal;
// a stretched lattice keeps its exact elastic response); false where no artificial stress acts
SPHFRAC_SIMD_INLINE bool artificial_stress_weight(double w, double w_dp, double inv_w_dp, bool npow4, double np,
                                                  double &fw)
{
  if (!(w > w_dp)) return false;
  const double wr = w * inv_w_dp;
  fw = npow4 ? (wr * wr) * (wr * wr) : pow(wr, np);
  return true;
}

// correct full: column c of the general T = (s/rho^2) B^T of a force record, (T_0c, T_1c[, T_2c])
// (the record holds T by columns from FR::A on)
template <int DIM, int FULL> SPHFRAC_SIMD_INLINE PairVec<DIM> full_column(const double *p, int c)
{
  return vec_load<DIM>(p + ForceRec<DIM, FULL>::A + DIM * c);
}

// What the force term needs of particle i, taken once per i (its force record pi)
template <int DIM, int FULL> struct ForceSide {
  using FR = ForceRec<DIM, FULL>;
  SymLanes<DIM> A, R;    // A: s/rho^2 (FULL: not used, see T), R: artificial stress
  PairVec<DIM> T[DIM];   // FULL: the columns of T (else not used)
  double m;
  explicit SPHFRAC_SIMD_INLINE ForceSide(const double *pi) :
      A(FULL ? sym_zero<DIM>() : sym_load<DIM>(pi + FR::A)), R(sym_load<DIM>(pi + FR::R)), m(pi[FR::M])
  {
    for (int c = 0; c < DIM; c++) T[c] = FULL ? full_column<DIM, FULL>(pi, c) : PairVec<DIM>{splat2(0.0), 0.0};
  }
};

// F_ij = m_i m_j (A_i + A_j + f(w) (R_i + R_j) - Pi_ij 1) . g   (correct full: A_i + A_j replaced
// by (T_i + T_j) . g with T = (s/rho^2) B^T, general, summed by columns on the lanes of PairVec:
// row a of the product is ((0 + t_a0 g_0) + t_a1 g_1) + t_a2 g_2, added to the rest times m_i m_j);
// the force on i, -F_ij on j.  pj: j's force record, has_fw: whether the artificial stress acts
// (weight fw), pv = Pi_ij.
template <int DIM, int FULL>
SPHFRAC_SIMD_INLINE PairVec<DIM> pair_force(const ForceSide<DIM, FULL> &I, const double *pj,
                                            const PairVec<DIM> &g, bool has_fw, double fw, double pv)
{
  using FR = ForceRec<DIM, FULL>;
  SymLanes<DIM> A = FULL ? sym_zero<DIM>() : I.A + sym_load<DIM>(pj + FR::A);
  if (has_fw) sym_add_scaled(A, fw, I.R + sym_load<DIM>(pj + FR::R));
  sym_sub_diagonal(A, pv);
  const double mm = I.m * pj[FR::M];
  PairVec<DIM> f = sym_times_scaled(mm, A, g);
  if (FULL) {
    v2d sxy = splat2(0.0);
    double sz = 0.0;
    for (int c = 0; c < DIM; c++) {
      const PairVec<DIM> tj = full_column<DIM, FULL>(pj, c);
      const double gc = g[c];
      sxy = sxy + (I.T[c].xy + tj.xy) * splat2(gc);
      if (DIM == 3) sz = sz + (I.T[c].z + tj.z) * gc;
    }
    f.xy = f.xy + splat2(mm) * sxy;
    if (DIM == 3) f.z = f.z + mm * sz;
  }
  return f;
}

}    // namespace SPHFRAC_NS

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#endif
