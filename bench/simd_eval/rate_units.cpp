// The rate sums on lanes, compiled once per target (SIMD_EVAL_UNIT = baseline, avx2, avx512; the
// flags come from CMakeLists.txt): the package's rate_sums_of (its own lane layer), and one loop
// written for any lane library (rate_sums_lanes), instantiated with Highway and with xsimd.
// Every layer evaluates the same table of products (RateTerms, sphfrac_pair_terms.h): field k of
// the accumulator record gets  sum_k -= (V sd[left(k)]) rhs[right(k)]  per pair.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#pragma GCC diagnostic ignored "-Wignored-attributes"
#endif
#include "simd_eval.h"

#include "sphfrac_pair_terms.h"

#include <cstdint>
#include <utility>

#ifdef SIMD_EVAL_HWY
#include "hwy/highway.h"
#endif
#ifdef SIMD_EVAL_XSIMD
#include "xsimd/xsimd.hpp"
#endif

#define SIMD_EVAL_CAT2(a, b) a##b
#define SIMD_EVAL_CAT(a, b) SIMD_EVAL_CAT2(a, b)
#define SIMD_EVAL_NS SIMD_EVAL_CAT(unit_, SIMD_EVAL_UNIT)
#define SIMD_EVAL_STR2(a) #a
#define SIMD_EVAL_STR(a) SIMD_EVAL_STR2(a)

using namespace SPHFRAC_NS;

namespace SIMD_EVAL_NS {

// the package's layer: rate_sums_of with W lanes, every atom, j's sums always scattered (a half
// list, newton on)
template <int DIM, int W> void rate_project(const Problem &pb, double *a)
{
  using RR = RateRec<DIM>;
  using AR = AccRec<DIM>;
  const double *P = pb.P.data();
  for (int i = 0; i < pb.n; i++) {
    const int s = pb.start[i];
    rate_sums_of<DIM, W>(
        P, a, P + (size_t) RR::N * i, a + (size_t) AR::N * i, pb.cj.data() + s, pb.fr.data() + s,
        pb.start[i + 1] - s, [](int) SPHFRAC_LAMBDA_INLINE { return true; }, [](int) SPHFRAC_LAMBDA_INLINE {});
  }
}

/* ----------------------------------------------------------------------
   one loop for any lane library.  Ops (W lanes of double, V) supplies: load, store, set (all
   lanes one value), swz<I...>(v) (lane t = v[I_t]), blend<M...>(a, b) (lane t = M_t ? b : a) and
   neg and the operators + - *.  A record of N values is tiled in NV = ceil(N / W) vectors,
   value r at lane r % W of tile r / W (the tiles read up to W - 1 values past the record: the
   arrays have spare values); the right operands (g, -(v_i - v_j) . g) likewise.
------------------------------------------------------------------------- */

// the lanes of a selection: Sel::src(t) = the value of the tiles for lane t (< 0: any)
template <class Ops, class Sel, int TILE, int... T>
inline typename Ops::V tile_lanes(const typename Ops::V &v, std::integer_sequence<int, T...>)
{
  return Ops::template swz<((Sel::src(T) < 0 ? 0 : Sel::src(T)) % Ops::W)...>(v);
}
template <class Ops, class Sel, int TILE, int... T>
inline typename Ops::V tile_blend(const typename Ops::V &a, const typename Ops::V &b,
                                  std::integer_sequence<int, T...>)
{
  return Ops::template blend<(Sel::src(T) >= 0 && Sel::src(T) / Ops::W == TILE)...>(a, b);
}
template <class Sel, int W, int TILE> constexpr bool tile_used()
{
  for (int t = 0; t < W; t++)
    if (Sel::src(t) >= 0 && Sel::src(t) / W == TILE) return true;
  return false;
}
template <class Ops, class Sel, int TILE, int NV>
inline typename Ops::V pick_from(const typename Ops::V *tiles, const typename Ops::V &acc)
{
  if constexpr (TILE == NV) {
    return acc;
  } else {
    using Seq = std::make_integer_sequence<int, Ops::W>;
    if constexpr (tile_used<Sel, Ops::W, TILE>())
      return pick_from<Ops, Sel, TILE + 1, NV>(
          tiles, tile_blend<Ops, Sel, TILE>(acc, tile_lanes<Ops, Sel, TILE>(tiles[TILE], Seq()), Seq()));
    else
      return pick_from<Ops, Sel, TILE + 1, NV>(tiles, acc);
  }
}
// lane t = value Sel::src(t) of the tiles
template <class Ops, class Sel, int NV> inline typename Ops::V pick(const typename Ops::V *tiles)
{
  using Seq = std::make_integer_sequence<int, Ops::W>;
  constexpr int first = (Sel::src(0) < 0 ? 0 : Sel::src(0)) / Ops::W;
  return pick_from<Ops, Sel, 0, NV>(tiles, tile_lanes<Ops, Sel, first>(tiles[first], Seq()));
}

// the selections of the table
template <int S> struct Bcast {
  static constexpr int src(int) { return S; }
};
template <int DIM, int W, int M> struct VelTile {    // lanes of tile M of g: v_i - v_j
  static constexpr int src(int t) { return M * W + t < DIM ? RateRec<DIM>::V + M * W + t : -1; }
};
template <int DIM, int W, int C> struct LeftSel {
  static constexpr int src(int t)
  {
    return RateTerms<DIM>::left(C * W + t) == RateTerms<DIM>::MASS ? -1 : RateTerms<DIM>::left(C * W + t);
  }
};
template <int DIM, int W, int C> struct MassLanes {
  static constexpr int src(int t) { return RateTerms<DIM>::left(C * W + t) == RateTerms<DIM>::MASS ? 0 : -1; }
};
template <int DIM, int W, int C> struct RightSel {
  static constexpr int src(int t) { return RateTerms<DIM>::right(C * W + t); }
};
template <int DIM, int W, int FROM> struct LanesFrom {    // lanes FROM .. W-1 of a tile
  static constexpr int src(int t) { return t >= FROM ? 0 : -1; }
};
template <int DIM, int W, int C> constexpr bool chunk_has_mass()
{
  for (int t = 0; t < W; t++)
    if (RateTerms<DIM>::left(C * W + t) == RateTerms<DIM>::MASS) return true;
  return false;
}

template <class F, int... C> inline void for_chunks(F &&f, std::integer_sequence<int, C...>)
{
  (f(std::integral_constant<int, C>()), ...);
}

template <int DIM, class Ops> void rate_sums_lanes(const Problem &pb, double *a)
{
  using RR = RateRec<DIM>;
  using AR = AccRec<DIM>;
  using V = typename Ops::V;
  constexpr int W = Ops::W;
  constexpr int NV = (RR::N + W - 1) / W;    // tiles of a rate record
  constexpr int NQ = DIM / W + 1;            // tiles of the right operands
  constexpr int NC = AR::N / W;              // chunks of the accumulator record
  static_assert(AR::N % W == 0, "whole chunks");
  using Chunks = std::make_integer_sequence<int, NC>;
  const double *P = pb.P.data();
  for (int i = 0; i < pb.n; i++) {
    V ri[NV];
    for (int m = 0; m < NV; m++) ri[m] = Ops::load(P + (size_t) RR::N * i + m * W);
    const V vol_i = pick<Ops, Bcast<RR::VOL>, NV>(ri);
    const V mass_i = pick<Ops, Bcast<RR::M>, NV>(ri);
    V sum[NC];
    for (int c = 0; c < NC; c++) sum[c] = Ops::set(0.0);
    for (int k = pb.start[i]; k < pb.start[i + 1]; k++) {
      const int j = pb.cj[k];
      double *aj = a + (size_t) AR::N * j;
      V rj[NV], sd[NV];
      for (int m = 0; m < NV; m++) {
        rj[m] = Ops::load(P + (size_t) RR::N * j + m * W);
        sd[m] = ri[m] - rj[m];
      }
      // right operands: g = fr (x_i - x_j) in lanes 0 .. DIM-1, then -(v_i - v_j) . g
      const V frv = Ops::set(pb.fr[k]);
      V q[NQ];
      for (int m = 0; m < NQ; m++) q[m] = frv * sd[m];
      V p[NQ];
      for_chunks(
          [&](auto mm) {
            constexpr int M = decltype(mm)::value;
            p[M] = pick<Ops, VelTile<DIM, W, M>, NV>(sd) * q[M];
          },
          std::make_integer_sequence<int, NQ>());
      // (x + y) + z, in every lane
      V vg = pick<Ops, Bcast<0>, NQ>(p) + pick<Ops, Bcast<1>, NQ>(p);
      if constexpr (DIM == 3) vg = vg + pick<Ops, Bcast<2>, NQ>(p);
      const V x = Ops::neg(vg);
      q[NQ - 1] = tile_blend<Ops, LanesFrom<DIM, W, DIM % W>, 0>(q[NQ - 1], x, std::make_integer_sequence<int, W>());
      const V vol_j = pick<Ops, Bcast<RR::VOL>, NV>(rj);
      const V mass_j = pick<Ops, Bcast<RR::M>, NV>(rj);
      for_chunks(
          [&](auto cc) {
            constexpr int C = decltype(cc)::value;
            const V r = pick<Ops, RightSel<DIM, W, C>, NQ>(q);
            const V l = pick<Ops, LeftSel<DIM, W, C>, NV>(sd);
            V li = vol_j * l, lj = vol_i * l;
            if constexpr (chunk_has_mass<DIM, W, C>()) {
              using Seq = std::make_integer_sequence<int, W>;
              li = tile_blend<Ops, MassLanes<DIM, W, C>, 0>(li, mass_j, Seq());
              lj = tile_blend<Ops, MassLanes<DIM, W, C>, 0>(lj, mass_i, Seq());
            }
            sum[C] = sum[C] - li * r;
            Ops::store(aj + C * W, Ops::load(aj + C * W) - lj * r);
          },
          Chunks());
    }
    double *ai = a + (size_t) AR::N * i;
    for (int c = 0; c < NC; c++) Ops::store(ai + c * W, Ops::load(ai + c * W) + sum[c]);
  }
}

#ifdef SIMD_EVAL_HWY
namespace hn = hwy::HWY_NAMESPACE;
template <int NL> struct HwyOps {
  using D = hn::FixedTag<double, NL>;
  using V = hn::Vec<D>;
  static constexpr int W = NL;
  static HWY_INLINE V load(const double *p) { return hn::LoadU(D(), p); }
  static HWY_INLINE void store(double *p, V v) { hn::StoreU(v, D(), p); }
  static HWY_INLINE V set(double x) { return hn::Set(D(), x); }
  static HWY_INLINE V neg(V v) { return hn::Neg(v); }
  template <int... I> static HWY_INLINE V swz(V v)
  {
    alignas(64) static constexpr int64_t idx[NL] = {I...};
    return hn::TableLookupLanes(v, hn::SetTableIndices(D(), idx));
  }
  template <bool... M> static HWY_INLINE V blend(V a, V b)
  {
    const hn::RebindToSigned<D> di;
    alignas(64) static constexpr int64_t m[NL] = {(M ? -1LL : 0LL)...};
    return hn::IfThenElse(hn::MaskFromVec(hn::BitCast(D(), hn::Load(di, m))), b, a);
  }
};
#endif

#ifdef SIMD_EVAL_XSIMD
template <class A> struct XsOps {
  using V = xsimd::batch<double, A>;
  static constexpr int W = (int) V::size;
  static inline V load(const double *p) { return V::load_unaligned(p); }
  static inline void store(double *p, V v) { v.store_unaligned(p); }
  static inline V set(double x) { return V(x); }
  static inline V neg(V v) { return -v; }
  template <int... I> static inline V swz(V v)
  {
    return xsimd::swizzle(v, xsimd::batch_constant<xsimd::batch<uint64_t, A>, (uint64_t) I...>());
  }
  template <bool... M> static inline V blend(V a, V b)
  {
    return xsimd::select(xsimd::batch_bool_constant<V, M...>(), b, a);
  }
};
#endif

}    // namespace SIMD_EVAL_NS

// the implementations of this unit, with the lanes the package uses for this target
#define SIMD_EVAL_TARGET SIMD_EVAL_STR(SIMD_EVAL_UNIT)
#define SIMD_EVAL_UNITS SIMD_EVAL_CAT(units_, SIMD_EVAL_UNIT)
void SIMD_EVAL_UNITS(std::vector<Impl> &out)
{
  using namespace SIMD_EVAL_NS;
  const char *tg = SIMD_EVAL_TARGET;
#if SIMD_EVAL_WIDE == 0
  // default target (x86-64: SSE2; ARM64: NEON): one lane (as the package until now) and pairs
  out.push_back({"project", tg, "1 lane", 2, rate_project<2, 1>});
  out.push_back({"project", tg, "2 lanes", 2, rate_project<2, 2>});
  out.push_back({"project", tg, "1 lane", 3, rate_project<3, 1>});
  out.push_back({"project", tg, "2 lanes", 3, rate_project<3, 2>});
#ifdef SIMD_EVAL_HWY
  // (Highway 1.0.3 has no SSE2 target: the x86-64 baseline compiles HWY_SCALAR, one lane)
  constexpr int HW = HWY_LANES(double) < 2 ? (int) HWY_LANES(double) : 2;
  const char *hl = HW == 1 ? "1 lane, static" : "2 lanes, static";
  out.push_back({"highway", tg, hl, 2, rate_sums_lanes<2, HwyOps<HW>>, hwy::TargetName(HWY_TARGET)});
  out.push_back({"highway", tg, hl, 3, rate_sums_lanes<3, HwyOps<HW>>, hwy::TargetName(HWY_TARGET)});
#endif
#ifdef SIMD_EVAL_XSIMD
#if defined(__x86_64__)
  using XA2 = xsimd::sse2;
#else
  using XA2 = xsimd::default_arch;
#endif
  out.push_back({"xsimd", tg, "2 lanes", 2, rate_sums_lanes<2, XsOps<XA2>>});
  out.push_back({"xsimd", tg, "2 lanes", 3, rate_sums_lanes<3, XsOps<XA2>>});
#endif
#else
  // AVX2 (SIMD_EVAL_WIDE 4) and AVX-512 (8): four lanes, 3D on eight with AVX-512
  constexpr int W3 = SIMD_EVAL_WIDE;
  out.push_back({"project", tg, "4 lanes", 2, rate_project<2, 4>});
  out.push_back({"project", tg, W3 == 8 ? "8 lanes" : "4 lanes", 3, rate_project<3, W3>});
#ifdef SIMD_EVAL_HWY
  out.push_back({"highway", tg, "4 lanes, static", 2, rate_sums_lanes<2, HwyOps<4>>, hwy::TargetName(HWY_TARGET)});
  out.push_back({"highway", tg, W3 == 8 ? "8 lanes, static" : "4 lanes, static",
                 3, rate_sums_lanes<3, HwyOps<W3>>, hwy::TargetName(HWY_TARGET)});
#endif
#ifdef SIMD_EVAL_XSIMD
  using XA4 = xsimd::fma3<xsimd::avx2>;
#if SIMD_EVAL_WIDE == 8
  using XA3 = xsimd::avx512f;
#else
  using XA3 = XA4;
#endif
  out.push_back({"xsimd", tg, "4 lanes", 2, rate_sums_lanes<2, XsOps<XA4>>});
  out.push_back({"xsimd", tg, W3 == 8 ? "8 lanes" : "4 lanes", 3, rate_sums_lanes<3, XsOps<XA3>>});
#endif
#endif
}
