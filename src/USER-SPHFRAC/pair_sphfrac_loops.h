/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: the pair loops of pair sphfrac (velocity gradient /
   correction / density rate sums, and forces), as member templates.
   Included by pair_sphfrac.cpp (ISA_GENERIC: the default instruction set
   of the build), by pair_sphfrac_avx2.cpp (ISA_AVX2: the same source
   compiled for AVX2 without FMA), by pair_sphfrac_fma.cpp (ISA_AVX2FMA:
   compiled for AVX2 with FMA) and by pair_sphfrac_avx512.cpp (ISA_AVX512:
   compiled for AVX-512 with FMA), chosen at run time from what the
   processor has; the template argument keeps the sets of functions apart.
   The default and AVX2 loops execute the same IEEE operations, so their
   results are the same bits; the FMA and AVX-512 loops fuse multiplies and
   adds (one rounding instead of two), so theirs differ in the last bits.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_SPHFRAC_LOOPS_H
#define LMP_PAIR_SPHFRAC_LOOPS_H

#include "pair_sphfrac.h"
#include "pair_sphfrac_faces.h"

#include "atom.h"
#include "force.h"
#include "neigh_list.h"
#include "update.h"
#include "sphfrac_checks.h"
#include "sphfrac_failure_models.h"
#include "sphfrac_kernels.h"
#include "sphfrac_physics.h"
#include "sphfrac_records.h"
#include "sphfrac_simd.h"

#include <cmath>

// the quadruples of sphfrac_simd.h are local values of always-inlined code only: GCC's note that
// passing them would take another calling convention with AVX does not apply
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace LAMMPS_NS {

using namespace SPHFRAC_NS;

// internal linkage: each translation unit (default, AVX2) keeps its own copy
namespace {
// atoms per block of the rate loop's kernel stage (one vectorised kernel loop over all their pairs)
constexpr int KBLOCK = 16;
// pairs per chunk of the force loops' viscosity pre-pass
constexpr int PVCHUNK = 32;
// 3D: the records of the neighbour this many pairs ahead are prefetched (the compacted pair
// arrays have as many entries of padding); the 2D loops do not prefetch (it made them slower)
constexpr int PREFETCH_PAIRS = 16;

// hints to bring the 64 (128) bytes at p into the cache (no fault, no effect on results); the
// records are 64-byte aligned (align64): a 3D rate record is one line, an accumulator record and
// the part of a 3D force record the force loop reads (x to A) two
SPHFRAC_SIMD_INLINE void prefetch_64(const double *p)
{
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p);
#else
  (void) p;
#endif
}
SPHFRAC_SIMD_INLINE void prefetch_128(const double *p)
{
  prefetch_64(p);
  prefetch_64(p + 8);
}

// Monaghan viscosity for approaching pairs only (v_ij . x_ij = vx < 0), without a branch (its sign
// is no branch the processor can predict): t = h min(vx, 0) is 0 for the others, and so is Pi.
// With D = r^2 + eta^2, mu = t / D and Pi = (-alpha c mu + beta mu^2) / rho_avg, in one division
// (ac = alpha c, rhosum = rho_i + rho_j):
inline double viscous_term(double vx, double r2, double hh, double bet, double ac, double eta2, double rhosum)
{
  const double t = hh * ((vx < 0.0) ? vx : 0.0), D = r2 + eta2;
  return 2.0 * t * (bet * t - ac * D) / (D * D * rhosum);
}

// viscous_term of the compacted pairs k0 .. k1-1 of atom i (position xi, velocity vi, density
// rhoi) into pv[0 ..]: the distance and v_ij . x_ij with x and y on a pair of lanes, z apart (the
// sums of the general loop: (x + y) + z)
template <int DIM, class FR>
inline void viscous_prepass(const double *P, const int *cj, int k0, int k1, const double *xi, const double *vi,
                            double rhoi, const int *type, const double *acbari, double hh, double bet,
                            double eta2, double *_noalias pv)
{
  const v2d xi01 = load2(xi), vi01 = load2(vi);
  for (int k = k0; k < k1; k++) {
    if (DIM == 3) prefetch_128(P + (size_t) FR::N * cj[k + PREFETCH_PAIRS]);
    const double *pj = P + (size_t) FR::N * cj[k];
    const v2d d01 = xi01 - load2(pj + FR::X);
    const v2d dd = d01 * d01;
    const v2d dv = (vi01 - load2(pj + FR::V)) * d01;
    double r2 = dd[0] + dd[1], vx = dv[0] + dv[1];
    if (DIM == 3) {
      const double d2 = xi[2] - pj[FR::X + 2];
      r2 = r2 + d2 * d2;
      vx = vx + (vi[2] - pj[FR::V + 2]) * d2;
    }
    pv[k - k0] = viscous_term(vx, r2, hh, bet, acbari[type[cj[k]]], eta2, rhoi + pj[FR::RHO]);
  }
}

// in place: wr[c] holds a squared distance inside the support on entry (the rate loop keeps only
// those), W on exit, fr[c] (dW/dr)/r.  Not inlined: one copy per instruction set serves every
// instance of the rate loop (with FMA the compiler could fuse differently in each)
template <int KERN>
#if defined(__GNUC__) || defined(__clang__)
__attribute__((noinline))
#endif
void kernel_inplace(double *_noalias wr, double *_noalias fr, int n, double norm, double hinv)
{
  for (int c = 0; c < n; c++) {
    const double r = sqrt(wr[c]);
    const double q0 = r * hinv;
    const double q = (q0 < 2.0) ? q0 : 2.0;    // r * (1/h) may round above 2 at the rim
    double w, dw;
    kernel_eval_inside(KERN, q, norm, hinv, w, dw);
    wr[c] = w;
    fr[c] = dw / r;
  }
}
}    // namespace

// pairs of list entries iifrom .. iito-1: the interacting pairs of each i compacted in list order
// (pnb[ii] of them at pstart[ii] ..: neighbour pjx, list position ppos, W pw, (dW/dr)/r pfr) and,
// with ACC, the sums of L, M and drho into a (stride AccRec<DIM>::N, i's own sums in registers,
// j's scattered; with NEWTON also into ghost atoms)
template <int DIM, int NEWTON, int CUTS, int ACC, int ISA>
void PairSPHFrac::rate_pairs(int iifrom, int iito, double *a)
{
  using RR = RateRec<DIM>;
  using AR = AccRec<DIM>;
  const double *_noalias P = rpk;
  const int *mode = atom->ivector[idx_mode];
  const int nlocal = atom->nlocal;
  const double norm = kernel_norm(kernel, DIM, h);
  const double hinv = 1.0 / h;
  const double cut2 = 4.0 * h * h;
  const int kern = kernel;
  const int *ilist = list->ilist;
  const int *noff = near_off.data(), *nj = near_j.data(), *npos = near_pos.data();
  const unsigned char *cut = paircut.data();
  double *_noalias cw = pw.data(), *_noalias cfr = pfr.data();
  int *_noalias cj = pjx.data(), *_noalias cpos = ppos.data(), *_noalias nb = pnb.data();
  int *_noalias cstart = pstart.data();
  // list positions are read only with fissure/crack cuts (rechecked in the force loop) or contact
  const bool need_pos = CUTS || contact > 0.0;

  for (int ib = iifrom; ib < iito; ib += KBLOCK) {
    const int ie = (iito - ib < KBLOCK) ? iito : ib + KBLOCK;
    // stage 1, on a block of atoms: the squared distances of their list entries, the pairs inside
    // the support kept (compacted as they come, without branches: every entry written, the count
    // advanced only for those inside; the pairs of the block follow each other from pairoff[ib],
    // those of entry ii at cstart[ii] <= pairoff[ii]: no entry is written before it is read, as
    // the list is read, not these arrays); then the kernel on all pairs of the block in one loop
    // without branches that the compiler vectorises (square roots and divisions of several pairs
    // at once).  Not kept: outside the support (also every pair with a failed particle, FAR_AWAY,
    // and every pair of a failed i) or cut by a fissure/crack.  (A pair at the rim, r^2 < 4h^2
    // with W rounded to 0, is kept: it adds exact zeros.)
    int cur = pairoff[ib];
    for (int ii = ib; ii < ie; ii++) {
      const int i = ilist[ii];
      const int off = pairoff[ii];
      const double *pi = P + (size_t) RR::N * i;
      const bool intact = (mode[i] == MODE_INTACT);
      double xi[DIM];
      for (int d = 0; d < DIM; d++) xi[d] = pi[RR::X + d];
      int n = 0;
      // the near list's entries of i (update_near_list: every entry that can be inside the support)
      for (int q = noff[ii]; q < noff[ii + 1]; q++) {
        const int j = nj[q], jj = npos[q];
        cj[cur + n] = j;
        if (need_pos) cpos[cur + n] = jj;
        const double *pj = P + (size_t) RR::N * j;
        double r2 = 0.0;
        for (int k = 0; k < DIM; k++) {
          const double dk = xi[k] - pj[RR::X + k];
          r2 += dk * dk;
        }
        const double rc = ((CUTS && cut[off + jj]) || !intact) ? cut2 : r2;
        cw[cur + n] = rc;
        n += (rc < cut2);
      }
      cstart[ii] = cur;
      nb[ii] = n;
      cur += n;
    }
    {
      const int p0 = pairoff[ib], np = cur - p0;
      if (kern == KERNEL_CUBIC) kernel_inplace<KERNEL_CUBIC>(cw + p0, cfr + p0, np, norm, hinv);
      else kernel_inplace<KERNEL_WENDLAND>(cw + p0, cfr + p0, np, norm, hinv);
    }
    if (!ACC) continue;
    for (int ii = ib; ii < ie; ii++) {
      const int i = ilist[ii];
      if (mode[i] != MODE_INTACT) continue;    // (no pairs kept)
      const int n = nb[ii];
      const double *pi = P + (size_t) RR::N * i;
      // stage 2: the sums over the interacting pairs
      const double Vi = pi[RR::VOL], mi = pi[RR::M];
      const int *_noalias cji = cj + cstart[ii];
      const double *_noalias cfri = cfr + cstart[ii];
      double *_noalias ai = a + (size_t) AR::N * i;
      if (DIM == 2) {
        // 2D on pairs of lanes (x, y): per lane the same operations as the scalar sums.  The AVX2
        // loops add them as quadruples, L (xx xy yx yy) and (M xx, M yy, M xy, drho), the
        // accumulator record's layout (L 0-3, M 4-6, drho 7; a subtraction is the addition of the
        // product with one factor negated); the default loops keep pairs (the rows of L, the diagonal of M): GCC
        // splits quadruples through memory there, which costs more than it saves
        const bool quad = (ISA != ISA_GENERIC);
        const v2d xi2 = load2(pi + RR::X), vi2 = load2(pi + RR::V);
        v4d L4 = make4(0.0, 0.0, 0.0, 0.0), M4 = make4(0.0, 0.0, 0.0, 0.0);
        v2d L0 = splat2(0.0), L1 = splat2(0.0), Md = splat2(0.0);
        double Mxy = 0.0, dri = 0.0;
        for (int k = 0; k < n; k++) {
          const int j = cji[k];
          const double *pj = P + (size_t) RR::N * j;
          const v2d fr = splat2(cfri[k]);
          const v2d d = xi2 - load2(pj + RR::X);    // x_i - x_j
          const v2d g = fr * d;                     // grad_i W_ij
          const v2d vji = load2(pj + RR::V) - vi2;  // v_j - v_i
          const v2d vg = vji * g;
          const double vdotg = -(vg[0] + vg[1]);    // v_ij . g
          const double Vj = pj[RR::VOL], mj = pj[RR::M];
          const v2d aV = splat2(Vj) * vji, dV = splat2(Vj) * d;
          double *_noalias aj = a + (size_t) AR::N * j;
          const bool to_j = NEWTON || j < nlocal;
          const v2d bV = splat2(Vi) * vji, eV = splat2(Vi) * d;
          if (quad) {
            // M's lanes as products with the volume times -(x_i - x_j): the negated product, bit
            // for bit
            const v2d nd = -d, ndV = splat2(Vj) * nd, neV = splat2(Vi) * nd;
            const v4d gg = make4(g[0], g[1], g[0], g[1]), gm = make4(g[0], g[1], g[1], vdotg);
            L4 += make4(aV[0], aV[0], aV[1], aV[1]) * gg;
            M4 += make4(ndV[0], ndV[1], ndV[0], mj) * gm;
            if (to_j) {
              store4(aj + AR::L, load4(aj + AR::L) + make4(bV[0], bV[0], bV[1], bV[1]) * gg);
              store4(aj + AR::M, load4(aj + AR::M) + make4(neV[0], neV[1], neV[0], mi) * gm);
            }
          } else {
            L0 += splat2(aV[0]) * g;
            L1 += splat2(aV[1]) * g;
            Md -= dV * g;
            Mxy -= dV[0] * g[1];
            dri += mj * vdotg;
            if (to_j) {
              store2(aj + AR::L, load2(aj + AR::L) + splat2(bV[0]) * g);
              store2(aj + AR::L + 2, load2(aj + AR::L + 2) + splat2(bV[1]) * g);
              store2(aj + AR::M, load2(aj + AR::M) - eV * g);
              aj[AR::M + 2] -= eV[0] * g[1];
              aj[AR::RHO] += mi * vdotg;
            }
          }
        }
        if (quad) {
          store4(ai + AR::L, load4(ai + AR::L) + L4);
          store4(ai + AR::M, load4(ai + AR::M) + M4);
        } else {
          store2(ai + AR::L, load2(ai + AR::L) + L0);
          store2(ai + AR::L + 2, load2(ai + AR::L + 2) + L1);
          store2(ai + AR::M, load2(ai + AR::M) + Md);
          ai[AR::M + 2] += Mxy;
          ai[AR::RHO] += dri;
        }
        continue;
      }
      if (ISA == ISA_AVX512) {
        // 3D, AVX-512: the four quadruples below as two octuples, (Q0 Q1) and (Q2 Q3), per lane the
        // same operations.  One load of j's record (x, v, V, m) and one subtraction give
        // sd = (x_i - x_j, v_i - v_j, ..), so every left operand is the negated one of the
        // quadruples (components of v_j - v_i and of -(x_i - x_j); negation is exact) and the
        // products are subtracted: a - (-p) r is a + p r with the same rounding.  The drho lane keeps
        // the mass as its left operand and takes -(v_ij . g) as its right one
        // (broadcasts as lane shuffles and scalar operands, see sphfrac_simd.h)
        static_assert(DIM != 3 || (RR::X == 0 && RR::V == 3 && RR::VOL == 6 && RR::M == 7 && RR::N == 8 &&
                                   AR::N == 16),
                      "the octuples follow the 3D rate and accumulator record layouts");
        const v8d pi8 = load8(pi), Vi8 = shuf8<6, 6, 6, 6, 6, 6, 6, 6>(pi8, pi8);
        v8d QA = {}, QB = {};
        for (int k = 0; k < n; k++) {
          prefetch_64(P + (size_t) RR::N * cji[k + PREFETCH_PAIRS]);
          prefetch_128(a + (size_t) AR::N * cji[k + PREFETCH_PAIRS]);
          const int j = cji[k];
          const v8d pj8 = load8(P + (size_t) RR::N * j);
          const v8d sd = pi8 - pj8;                               // (x_i - x_j, v_i - v_j, V, m)
          const v8d g = cfri[k] * sd;                             // lanes 0-2: grad_i W_ij
          const v8d vg = shuf8<3, 4, 5, 3, 4, 5, 3, 4>(sd, sd) * g;
          const double vdotg = (vg[0] + vg[1]) + vg[2];           // v_ij . g
          v8d nv = g;
          nv[0] = -vdotg;
          const v8d rA = shuf8<0, 1, 2, 0, 1, 2, 0, 1>(g, g);
          const v8d rB = shuf8<2, 0, 1, 2, 1, 2, 2, 8>(g, nv);
          const v8d lA = shuf8<3, 3, 3, 4, 4, 4, 5, 5>(sd, sd);
          const v8d lB = shuf8<5, 0, 1, 2, 0, 0, 1, 1>(sd, sd);
          const v8d Vj8 = shuf8<6, 6, 6, 6, 6, 6, 6, 6>(pj8, pj8);
          QA -= (Vj8 * lA) * rA;
          QB -= shuf8<0, 1, 2, 3, 4, 5, 6, 15>(Vj8 * lB, pj8) * rB;
          if (NEWTON || j < nlocal) {
            double *_noalias aj = a + (size_t) AR::N * j;
            store8(aj, load8(aj) - (Vi8 * lA) * rA);
            store8(aj + 8, load8(aj + 8) - shuf8<0, 1, 2, 3, 4, 5, 6, 15>(Vi8 * lB, pi8) * rB);
          }
        }
        store8(ai, load8(ai) + QA);
        store8(ai + 8, load8(ai + 8) + QB);
        continue;
      }
      if (ISA != ISA_GENERIC) {
        // 3D, AVX2: the 16 sums of the accumulator record as four quadruples in its layout,
        //   (L00 L01 L02 L10) (L11 L12 L20 L21) (L22 Mxx Myy Mzz) (Mxy Mxz Myz drho),
        // each the product of a left operand (components of v_j - v_i or of -(x_i - x_j) times
        // the volume; drho: the mass) and a right one (components of g; drho: v_ij . g).  Per
        // lane the operations of the sums below (a subtraction is the addition of the product
        // with one factor negated: the same bits); the lanes of the records past x and v (the
        // fourth lane of a load) enter no sum.  The right operands are shared by i and j.
        const v4d xi4 = load4(pi + RR::X), vi4 = load4(pi + RR::V);
        const v4d Vi4 = splat4(Vi), mi4 = splat4(mi);
        v4d Q0 = splat4(0.0), Q1 = splat4(0.0), Q2 = splat4(0.0), Q3 = splat4(0.0);
        for (int k = 0; k < n; k++) {
          prefetch_64(P + (size_t) RR::N * cji[k + PREFETCH_PAIRS]);
          prefetch_128(a + (size_t) AR::N * cji[k + PREFETCH_PAIRS]);
          const int j = cji[k];
          const double *pj = P + (size_t) RR::N * j;
          const v4d d = xi4 - load4(pj + RR::X);    // x_i - x_j (lane 3: not used)
          const v4d g = splat4(cfri[k]) * d;         // grad_i W_ij
          const v4d vj4 = load4(pj + RR::V);         // (v_j, V_j)
          const v4d v = vj4 - vi4;                   // v_j - v_i
          const v4d vg = v * g;
          const double vdotg = -((vg[0] + vg[1]) + vg[2]);    // v_ij . g
          const v4d nd = -d;
          const v4d Vj4 = perm4<3, 3, 3, 3>(vj4);
          const v4d mj4 = splat4(pj[RR::M]);
          const v4d r0 = perm4<0, 1, 2, 0>(g), r1 = perm4<1, 2, 0, 1>(g), r2 = perm4<2, 0, 1, 2>(g);
          const v4d r3 = shuf4<1, 2, 2, 7>(g, splat4(vdotg));
          const v4d l0 = perm4<0, 0, 0, 1>(v), l1 = perm4<1, 1, 2, 2>(v);
          const v4d l2 = shuf4<2, 4, 5, 6>(v, nd), l3 = perm4<0, 0, 1, 1>(nd);
          Q0 += (Vj4 * l0) * r0;
          Q1 += (Vj4 * l1) * r1;
          Q2 += (Vj4 * l2) * r2;
          Q3 += shuf4<0, 1, 2, 7>(Vj4 * l3, mj4) * r3;
          if (NEWTON || j < nlocal) {
            double *_noalias aj = a + (size_t) AR::N * j;
            store4(aj + 0, load4(aj + 0) + (Vi4 * l0) * r0);
            store4(aj + 4, load4(aj + 4) + (Vi4 * l1) * r1);
            store4(aj + 8, load4(aj + 8) + (Vi4 * l2) * r2);
            store4(aj + 12, load4(aj + 12) + shuf4<0, 1, 2, 7>(Vi4 * l3, mi4) * r3);
          }
        }
        store4(ai + 0, load4(ai + 0) + Q0);
        store4(ai + 4, load4(ai + 4) + Q1);
        store4(ai + 8, load4(ai + 8) + Q2);
        store4(ai + 12, load4(ai + 12) + Q3);
        continue;
      }
      // 3D: x and y on pairs of lanes, z apart; L row-major (p, q), M xx yy zz xy xz yz.  Per
      // lane the same operations as the scalar sums
      //   L_i += V_j (v_j - v_i) g^T,  M_i -= V_j (x_i - x_j) g^T (symmetric part kept),
      //   drho_i += m_j (v_i - v_j) . g,  and the same with V_i, m_i for j.
      const v2d xi01 = load2(pi + RR::X), vi01 = load2(pi + RR::V);
      const double xi2 = pi[RR::X + 2], vi2 = pi[RR::V + 2];
      v2d L0 = splat2(0.0), L1 = splat2(0.0), L2 = splat2(0.0), Lz = splat2(0.0);    // Lz = (L02, L12)
      v2d Md = splat2(0.0), Mz = splat2(0.0);    // (xx, yy), (xz, yz)
      double L22 = 0.0, Mzz = 0.0, Mxy = 0.0, dri = 0.0;
      for (int k = 0; k < n; k++) {
        prefetch_64(P + (size_t) RR::N * cji[k + PREFETCH_PAIRS]);
        prefetch_128(a + (size_t) AR::N * cji[k + PREFETCH_PAIRS]);
        const int j = cji[k];
        const double *pj = P + (size_t) RR::N * j;
        const double fr = cfri[k];
        const v2d d01 = xi01 - load2(pj + RR::X);
        const double d2 = xi2 - pj[RR::X + 2];
        const v2d g01 = splat2(fr) * d01;
        const double g2 = fr * d2;
        const v2d v01 = load2(pj + RR::V) - vi01;
        const double v2 = pj[RR::V + 2] - vi2;
        const v2d vg = v01 * g01;
        const double vdotg = -((vg[0] + vg[1]) + v2 * g2);
        const double Vj = pj[RR::VOL], mj = pj[RR::M];
        const v2d a01 = splat2(Vj) * v01, b01 = splat2(Vj) * d01;
        const double a2 = Vj * v2, b2 = Vj * d2;
        L0 += splat2(a01[0]) * g01;
        L1 += splat2(a01[1]) * g01;
        L2 += splat2(a2) * g01;
        Lz += a01 * splat2(g2);
        L22 += a2 * g2;
        Md -= b01 * g01;
        Mzz -= b2 * g2;
        Mxy -= b01[0] * g01[1];
        Mz -= b01 * splat2(g2);
        dri += mj * vdotg;
        if (NEWTON || j < nlocal) {
          double *_noalias aj = a + (size_t) AR::N * j;
          const v2d c01 = splat2(Vi) * v01, e01 = splat2(Vi) * d01;
          const double c2 = Vi * v2, e2 = Vi * d2;
          const v2d cz = c01 * splat2(g2), ez = e01 * splat2(g2);
          store2(aj + AR::L + 0, load2(aj + AR::L + 0) + splat2(c01[0]) * g01);
          store2(aj + AR::L + 3, load2(aj + AR::L + 3) + splat2(c01[1]) * g01);
          store2(aj + AR::L + 6, load2(aj + AR::L + 6) + splat2(c2) * g01);
          aj[AR::L + 2] += cz[0];
          aj[AR::L + 5] += cz[1];
          aj[AR::L + 8] += c2 * g2;
          store2(aj + AR::M + 0, load2(aj + AR::M + 0) - e01 * g01);
          aj[AR::M + 2] -= e2 * g2;
          aj[AR::M + 3] -= e01[0] * g01[1];
          store2(aj + AR::M + 4, load2(aj + AR::M + 4) - ez);
          aj[AR::RHO] += mi * vdotg;
        }
      }
      store2(ai + AR::L + 0, load2(ai + AR::L + 0) + L0);
      store2(ai + AR::L + 3, load2(ai + AR::L + 3) + L1);
      store2(ai + AR::L + 6, load2(ai + AR::L + 6) + L2);
      ai[AR::L + 2] += Lz[0];
      ai[AR::L + 5] += Lz[1];
      ai[AR::L + 8] += L22;
      store2(ai + AR::M + 0, load2(ai + AR::M + 0) + Md);
      ai[AR::M + 2] += Mzz;
      ai[AR::M + 3] += Mxy;
      store2(ai + AR::M + 4, load2(ai + AR::M + 4) + Mz);
      ai[AR::RHO] += dri;
    }
  }
}

template <int ISA> void PairSPHFrac::rate_range_isa(int iifrom, int iito, double *a, bool accumulate)
{
  const bool cuts = !seg.empty() || crackcut > 0.0;
  const bool newton = force->newton_pair;
#define SPHFRAC_RATE(D, N, C)                                                 \
  (accumulate ? rate_pairs<D, N, C, 1, ISA>(iifrom, iito, a) : rate_pairs<D, N, C, 0, ISA>(iifrom, iito, a))
  if (dim == 2) {
    if (newton) cuts ? SPHFRAC_RATE(2, 1, 1) : SPHFRAC_RATE(2, 1, 0);
    else cuts ? SPHFRAC_RATE(2, 0, 1) : SPHFRAC_RATE(2, 0, 0);
  } else {
    if (newton) cuts ? SPHFRAC_RATE(3, 1, 1) : SPHFRAC_RATE(3, 1, 0);
    else cuts ? SPHFRAC_RATE(3, 0, 1) : SPHFRAC_RATE(3, 0, 0);
  }
#undef SPHFRAC_RATE
}

// pairs of list entries iifrom .. iito-1 into the force array f (3 per atom); returns 1 + the
// first atom with a non-finite force, else 0.  TALLY: the virial tallies of the same pairs
// (tally_pair) instead, f untouched: on the steps that need them (evflag) a pass after the force
// pass, so that the forces of every step come from the same instance (with FMA the compiler may
// fuse differently in another one, and the results would depend on the thermo output)
template <int DIM, int NEWTON, int AS, int FULL, int TALLY, int ISA>
int PairSPHFrac::force_pairs(int iifrom, int iito, double *_noalias f, void *thr)
{
  using FR = ForceRec<DIM, FULL>;
  const double *_noalias P = fpk;
  const int *type = atom->type;
  const int *mode = atom->ivector[idx_mode];
  const int nlocal = atom->nlocal;
  const double cut2 = 4.0 * h * h;
  const double eta2 = 0.01 * h * h;
  // members as locals for the pair loops
  const double hh = h, bet = beta, np = npow;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  const bool recheck = recheck_cuts;
  // the modes of the compacted pairs' atoms need a look only if one failed since the rate loop
  const bool checkj = recheck || bonds_stale;
  // pairs beyond the bonded ones: contact of failed particles, crack faces of cut pairs
  const bool use_contact = contact > 0.0 || faces_on();
  const int *face = facewho.empty() ? nullptr : facewho.data();
  const bool npow4 = (npow == 4.0);
  const double *cw = pw.data(), *cfr = pfr.data();
  const int *cj = pjx.data(), *cpos = ppos.data();
  const unsigned char *cut = paircut.data();
  // index of the tensor components: 2D xx yy xy, 3D xx yy zz xy xz yz
  constexpr int XX = 0, YY = 1, ZZ = 2, XY = (DIM == 2) ? 2 : 3, XZ = 4, YZ = 5;
  int nonfinite = 0;

  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const bool intact_i = (mode[i] == MODE_INTACT);
    if (!intact_i && !use_contact) continue;
    const double *pi = P + (size_t) FR::N * i;
    double xi[DIM], vi[DIM];
    for (int d = 0; d < DIM; d++) {
      xi[d] = pi[FR::X + d];
      vi[d] = pi[FR::V + d];
    }
    const double rhoi = pi[FR::RHO], mi = pi[FR::M];
    const double *wdpi = wdp[itype], *iwdpi = iwdp[itype], *acbari = acbar[itype];
    double fi[DIM] = {};
    const int off = pairoff[ii];    // list-aligned arrays (cuts)
    const int cs = pstart[ii];      // compacted pairs
    const int nbi = pnb[ii];
    // a compacted pair k (neighbour j) that is no longer bonded: j failed since the rate loop, or
    // a crack cut appeared
    auto unbonded = [&](int k, int j) {
      return checkj && (mode[j] != MODE_INTACT || (recheck && cut[off + cpos[k]]));
    };
    // end of the chunk of the viscosity pre-pass that starts at k0
    auto chunk_end = [&](int k0) { return (cs + nbi - k0 < PVCHUNK) ? cs + nbi : k0 + PVCHUNK; };

    // the force of a bonded pair (kernel values w, fr of this step's rate loop)
    auto bond_force = [&](const double *pj, int jtype, double w, double fr, const double *d, double r2,
                          double *fp) {
      double g[DIM];
      for (int k = 0; k < DIM; k++) g[k] = fr * d[k];
      double A[FR::NT];
      for (int k = 0; k < FR::NT; k++) A[k] = FULL ? 0.0 : pi[FR::A + k] + pj[FR::A + k];
      if (AS && w > wdpi[jtype]) {
        // only pairs closer than the initial spacing: the clumping signal; a stretched
        // lattice keeps its exact elastic response
        const double wr = w * iwdpi[jtype];
        const double fw = npow4 ? (wr * wr) * (wr * wr) : pow(wr, np);
        for (int k = 0; k < FR::NT; k++) A[k] += fw * (pi[FR::R + k] + pj[FR::R + k]);
      }
      double vx = 0.0;
      for (int k = 0; k < DIM; k++) vx += (vi[k] - pj[FR::V + k]) * d[k];
      {
        const double pv = viscous_term(vx, r2, hh, bet, acbari[jtype], eta2, rhoi + pj[FR::RHO]);
        A[XX] -= pv;
        A[YY] -= pv;
        if (DIM == 3) A[ZZ] -= pv;
      }
      const double mm = mi * pj[FR::M];
      // F = m_i m_j A . g
      if (DIM == 2) {
        fp[0] = mm * (A[XX] * g[0] + A[XY] * g[1]);
        fp[1] = mm * (A[XY] * g[0] + A[YY] * g[1]);
      } else {
        fp[0] = mm * (A[XX] * g[0] + A[XY] * g[1] + A[XZ] * g[DIM - 1]);
        fp[1] = mm * (A[XY] * g[0] + A[YY] * g[1] + A[YZ] * g[DIM - 1]);
        fp[DIM - 1] = mm * (A[XZ] * g[0] + A[YZ] * g[1] + A[ZZ] * g[DIM - 1]);
      }
      if (FULL) {
        // correct full: + m_i m_j (T_i + T_j) . g, T general (row-major)
        for (int a = 0; a < DIM; a++) {
          double sum = 0.0;
          for (int c = 0; c < DIM; c++) sum += (pi[FR::A + DIM * a + c] + pj[FR::A + DIM * a + c]) * g[c];
          fp[a] += mm * sum;
        }
      }
    };
    auto apply = [&](int j, const double *fp, const double *d) {
      if (TALLY) {
        tally_pair(i, j, nlocal, NEWTON, fp[0], fp[1], (DIM == 3) ? fp[DIM - 1] : 0.0, d[0], d[1],
                   (DIM == 3) ? d[DIM - 1] : 0.0, thr);
        return;
      }
      for (int k = 0; k < DIM; k++) fi[k] += fp[k];
      if (NEWTON || j < nlocal)
        for (int k = 0; k < DIM; k++) f[3 * j + k] -= fp[k];
    };

    // the loops on pairs of lanes (the forces of every step where neither correct full nor contact
    // is on; the general loop below gives the same bits in the default and AVX2 loops)
    if (!TALLY && DIM == 2 && !FULL && !use_contact) {
      // as the general loop below, on pairs of lanes (x, y; the xx and yy components of the
      // tensors): per lane the same operations
      const v2d xi2 = load2(pi + FR::X);
      const v2d Adi = load2(pi + FR::A), Rdi = load2(pi + FR::R);
      const double Axyi = pi[FR::A + 2], Rxyi = pi[FR::R + 2];
      v2d fi2 = splat2(0.0);
      for (int k0 = cs; k0 < cs + nbi; k0 += PVCHUNK) {
        const int k1 = chunk_end(k0);
        // pre-pass: the viscosity term of each pair (its division off the force's dependency
        // chain, so the processor overlaps more pairs)
        double pvb[PVCHUNK];
        viscous_prepass<DIM, FR>(P, cj, k0, k1, xi, vi, rhoi, type, acbari, hh, bet, eta2, pvb);
        for (int k = k0; k < k1; k++) {
          const int j = cj[k];
          if (unbonded(k, j)) continue;
          const double *pj = P + (size_t) FR::N * j;
          const double w = cw[k];
          const v2d d = xi2 - load2(pj + FR::X);
          const v2d g = splat2(cfr[k]) * d;
          v2d Ad = Adi + load2(pj + FR::A);
          double Axy = Axyi + pj[FR::A + 2];
          if (AS) {
            const int jtype = type[j];
            if (w > wdpi[jtype]) {
              const double wr = w * iwdpi[jtype];
              const double fw = npow4 ? (wr * wr) * (wr * wr) : pow(wr, np);
              Ad += splat2(fw) * (Rdi + load2(pj + FR::R));
              Axy += fw * (Rxyi + pj[FR::R + 2]);
            }
          }
          Ad -= splat2(pvb[k - k0]);
          const v2d fp = splat2(mi * pj[FR::M]) * (Ad * g + splat2(Axy) * swap2(g));
          fi2 += fp;
          if (NEWTON || j < nlocal) store2(f + 3 * j, load2(f + 3 * j) - fp);
        }
      }
      fi[0] = fi2[0];
      fi[DIM - 1] = fi2[1];
    } else if (!TALLY && DIM == 3 && !FULL && !use_contact) {
      // 3D: x and y (and the tensor pairs xx yy, xz yz) on pairs of lanes, z apart; per lane the
      // same operations as the general loop below
      const v2d xi01 = load2(pi + FR::X);
      const double xi2 = pi[FR::X + 2];
      const v2d Adi = load2(pi + FR::A), Azi = load2(pi + FR::A + 4);
      const v2d Rdi = load2(pi + FR::R), Rzi = load2(pi + FR::R + 4);
      const double Azzi = pi[FR::A + 2], Axyi = pi[FR::A + 3], Rzzi = pi[FR::R + 2], Rxyi = pi[FR::R + 3];
      v2d fi01 = splat2(0.0);
      double fi2 = 0.0;
      for (int k0 = cs; k0 < cs + nbi; k0 += PVCHUNK) {
        const int k1 = chunk_end(k0);
        // pre-pass: the viscosity term of each pair, as in 2D
        double pvb[PVCHUNK];
        viscous_prepass<DIM, FR>(P, cj, k0, k1, xi, vi, rhoi, type, acbari, hh, bet, eta2, pvb);
        for (int k = k0; k < k1; k++) {
          const int j = cj[k];
          if (unbonded(k, j)) continue;
          const double *pj = P + (size_t) FR::N * j;
          const double w = cw[k], fr = cfr[k];
          const v2d d01 = xi01 - load2(pj + FR::X);
          const double d2 = xi2 - pj[FR::X + 2];
          const v2d g01 = splat2(fr) * d01;
          const double g2 = fr * d2;
          v2d Ad = Adi + load2(pj + FR::A), Az = Azi + load2(pj + FR::A + 4);    // (xx, yy), (xz, yz)
          double Azz = Azzi + pj[FR::A + 2], Axy = Axyi + pj[FR::A + 3];
          if (AS) {
            const int jtype = type[j];
            if (w > wdpi[jtype]) {
              const double wr = w * iwdpi[jtype];
              const double fw = npow4 ? (wr * wr) * (wr * wr) : pow(wr, np);
              Ad += splat2(fw) * (Rdi + load2(pj + FR::R));
              Azz += fw * (Rzzi + pj[FR::R + 2]);
              Axy += fw * (Rxyi + pj[FR::R + 3]);
              Az += splat2(fw) * (Rzi + load2(pj + FR::R + 4));
            }
          }
          const double pv = pvb[k - k0];
          Ad -= splat2(pv);
          Azz -= pv;
          const double mm = mi * pj[FR::M];
          const v2d fp01 = splat2(mm) * ((Ad * g01 + splat2(Axy) * swap2(g01)) + Az * splat2(g2));
          const v2d tz = Az * g01;
          const double fp2 = mm * ((tz[0] + tz[1]) + Azz * g2);
          fi01 += fp01;
          fi2 += fp2;
          if (NEWTON || j < nlocal) {
            store2(f + 3 * j, load2(f + 3 * j) - fp01);
            f[3 * j + 2] -= fp2;
          }
        }
      }
      fi[0] = fi01[0];
      fi[1] = fi01[1];
      fi[DIM - 1] = fi2;
    } else if (!use_contact) {
      // the compacted interacting pairs of the rate loop; a pair bonded there is bonded here
      // unless j failed in between or a crack cut appeared
      for (int k = cs; k < cs + nbi; k++) {
        const int j = cj[k];
        if (unbonded(k, j)) continue;
        const double *pj = P + (size_t) FR::N * j;
        double d[DIM], r2 = 0.0, fp[DIM];
        for (int q = 0; q < DIM; q++) {
          d[q] = xi[q] - pj[FR::X + q];
          r2 += d[q] * d[q];
        }
        bond_force(pj, type[j], cw[k], cfr[k], d, r2, fp);
        apply(j, fp, d);
      }
    } else {
      // every list entry: the bonded ones as above (found in the compacted pairs, which are in
      // list order), the crack faces of the cut pairs (with faces or fix sphfrac/fluid) and
      // compression-only contact across failed particles and the other cuts for the rest
      const int *jlist = firstneigh[i];
      const int jnum = numneigh[i];
      int k = cs;
      for (int jj = 0; jj < jnum; jj++) {
        const bool listed = (k < cs + nbi) && cpos[k] == jj;
        const int kk = k;
        if (listed) k++;
        const int j = jlist[jj] & NEIGHMASK;
        const double *pj = P + (size_t) FR::N * j;
        double d[DIM], r2 = 0.0, fp[DIM];
        for (int q = 0; q < DIM; q++) {
          d[q] = xi[q] - pj[FR::X + q];
          r2 += d[q] * d[q];
        }
        const int jtype = type[j];
        const bool bonded = listed && intact_i && mode[j] == MODE_INTACT && !(recheck && cut[off + jj]);
        if (bonded) {
          bond_force(pj, jtype, cw[kk], cfr[kk], d, r2, fp);
        } else if (face && face[off + jj] != FACE_NONE) {
          if (r2 >= cut2) continue;
          face_pair_force<DIM>(i, j, ii, jj, d, r2, mi / rhoi, pj[FR::M] / pj[FR::RHO], itype, jtype, fp);
        } else {
          if (r2 >= cut2 || !(contact > 0.0)) continue;
          const double d0 = 0.5 * (dp[itype] + dp[jtype]);
          if (r2 >= d0 * d0) continue;
          const double r = sqrt(r2);
          const double kc = contact * 0.5 * (youngs[itype] + youngs[jtype]) * ((DIM == 3) ? d0 : 1.0);
          const double fmag = kc * (d0 - r) / r;
          for (int q = 0; q < DIM; q++) fp[q] = fmag * d[q];
        }
        apply(j, fp, d);
      }
    }
    if (TALLY) continue;
    for (int k = 0; k < DIM; k++) f[3 * i + k] += fi[k];
    bool finite = true;
    for (int k = 0; k < DIM; k++) finite = finite && std::isfinite(fi[k]);
    if (!finite && !nonfinite) nonfinite = i + 1;
  }
  return nonfinite;
}


// the forces of the pairs, then on thermo and pressure steps (evflag) the tallies of the same pairs
template <int DIM, int NEWTON, int AS, int FULL, int ISA>
int PairSPHFrac::force_pass(int iifrom, int iito, double *f, void *thr)
{
  const int bad = force_pairs<DIM, NEWTON, AS, FULL, 0, ISA>(iifrom, iito, f, thr);
  if (evflag) force_pairs<DIM, NEWTON, AS, FULL, 1, ISA>(iifrom, iito, f, thr);
  return bad;
}

template <int ISA> int PairSPHFrac::force_range_isa(int iifrom, int iito, double *f, void *thr)
{
  const bool newton = force->newton_pair;
  const bool as = eps_as > 0.0;
  const bool full = (correct == Correction::FULL);
#define SPHFRAC_FORCE(D, N, S)                                                                    \
  (full ? force_pass<D, N, S, 1, ISA>(iifrom, iito, f, thr) : force_pass<D, N, S, 0, ISA>(iifrom, iito, f, thr))
  if (dim == 2) {
    if (newton) return as ? SPHFRAC_FORCE(2, 1, 1) : SPHFRAC_FORCE(2, 1, 0);
    return as ? SPHFRAC_FORCE(2, 0, 1) : SPHFRAC_FORCE(2, 0, 0);
  }
  if (newton) return as ? SPHFRAC_FORCE(3, 1, 1) : SPHFRAC_FORCE(3, 1, 0);
  return as ? SPHFRAC_FORCE(3, 0, 1) : SPHFRAC_FORCE(3, 0, 0);
#undef SPHFRAC_FORCE
}


/* ----------------------------------------------------------------------
   the per-atom passes around the pair loops: the rate loop's packed records,
   the stress update with the failure check, the force loop's packed records
------------------------------------------------------------------------- */

template <int ISA> void PairSPHFrac::rate_pack_range_isa(int from, int to, int vh_to, double *zero, int zero_to)
{
  if (dim == 2) rate_pack<2, ISA>(from, to, vh_to, zero, zero_to);
  else rate_pack<3, ISA>(from, to, vh_to, zero, zero_to);
}

template <int ISA> int PairSPHFrac::update_range_isa(int from, int to, double &lmax_bad)
{
  if (dim == 2) return update_state<2, ISA>(from, to, lmax_bad);
  return update_state<3, ISA>(from, to, lmax_bad);
}

template <int ISA>
void PairSPHFrac::force_pack_range_isa(int from, int to, double **v, double *esum, int esum_to)
{
  const bool full = (correct == Correction::FULL);
  if (dim == 2)
    full ? force_pack<2, 1, ISA>(from, to, v, esum, esum_to) : force_pack<2, 0, ISA>(from, to, v, esum, esum_to);
  else
    full ? force_pack<3, 1, ISA>(from, to, v, esum, esum_to) : force_pack<3, 0, ISA>(from, to, v, esum, esum_to);
}

template <int DIM, int ISA> void PairSPHFrac::rate_pack(int from, int to, int vh_to, double *zero, int zero_to)
{
  using RR = RateRec<DIM>;
  using AR = AccRec<DIM>;
  double *vh[3] = {atom->dvector[idx_vh[0]], atom->dvector[idx_vh[1]], atom->dvector[idx_vh[2]]};
  if (!zero) zero_to = 0;
  double **x = atom->x;
  double **v = atom->v;
  const int *type = atom->type;
  const double *mass = atom->mass;
  const int *mode = atom->ivector[idx_mode];
  const double *rho = atom->dvector[idx_rho];
  double *P = rpk;
  for (int i = from; i < to; i++) {
    double *p = P + (size_t) RR::N * i;
    const bool intact = (mode[i] == MODE_INTACT);
    for (int a = 0; a < DIM; a++) {
      p[RR::X + a] = intact ? x[i][a] : FAR_AWAY;
      p[RR::V + a] = v[i][a];
    }
    const double m = mass[type[i]];
    p[RR::VOL] = m / rho[i];
    p[RR::M] = m;
    if (i < vh_to)
      for (int k = 0; k < 3; k++) vh[k][i] = v[i][k];
    if (i < zero_to) {
      double *ai = zero + (size_t) AR::N * i;
      for (int k = 0; k < AR::N; k++) ai[k] = 0.0;
    }
  }
}

// local atoms from .. to-1; returns 1 + the first atom with a blow-up (its |L| in lmax_bad), else 0.
// Touches only atom i's own state: safe to run on disjoint ranges in parallel.
template <int DIM, int ISA> int PairSPHFrac::update_state(int from, int to, double &lmax_bad)
{
  using AR = AccRec<DIM>;
  const int *type = atom->type;
  // failgroup all (group bit 1, which every atom has): no look at the masks
  const int *amask = (failbit == 1) ? nullptr : atom->mask;
  int *mode = atom->ivector[idx_mode];
  double *rho = atom->dvector[idx_rho];
  double *sp[6];
  for (int k = 0; k < 6; k++) sp[k] = atom->dvector[idx_s[k]];
  const double dt = update->dt;
  const double time = elapsed_time();
  const bool nonlocal = failure_on && fmodel->nonlocal;
  // 3D: the artificial stress of the force pass from the eigenvalues of the failure check, where
  // the check needs them
  const bool store = (DIM == 3) && rstore_wanted() && rstore;
  // the criterion's kernels, inlined: a switch on its kind (the same for every particle)
  const int fkind = fmodel->kind;
  // heterogeneous strength: per-particle factors (the shortcut's bounds are the type's)
  const double *fstr = strength_factors();
  const bool intact_bound = DIM == 3 && failure_on && fmodel->has_intact_bound && !fstr;

  for (int i = from; i < to; i++) {
    if (store) rstore_ok[i] = 0;
    if (mode[i] != MODE_INTACT) continue;
    const int t = type[i];
    const double *ai = acc + (size_t) AR::N * i;
    double L[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int a = 0; a < DIM; a++)
      for (int b = 0; b < DIM; b++) L[a][b] = ai[AR::L + DIM * a + b];
    if (correct != Correction::NONE) {
      double M[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, Minv[3][3];
      sym_to_full<DIM>(ai + AR::M, M);
      if (correction_usable(DIM, M, CORRECTION_MIN_EIGEN) && invert(DIM, M, Minv)) {
        double Lc[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
        for (int a = 0; a < DIM; a++)
          for (int b = 0; b < DIM; b++) {
            double sum = 0.0;
            for (int k = 0; k < DIM; k++) sum += L[a][k] * Minv[k][b];
            Lc[a][b] = sum;
          }
        for (int a = 0; a < DIM; a++)
          for (int b = 0; b < DIM; b++) L[a][b] = Lc[a][b];
      }
    }
    const double lmax = max_abs_entry(DIM, L);
    if (!(lmax * dt < 0.01)) {
      lmax_bad = lmax;
      return i + 1;
    }
    double s[6], ds[6];
    // 2D: xz and yz stay 0 (no rate, unused by the update): neither read nor written
    constexpr int NS = (DIM == 2) ? 4 : 6;
    s[4] = s[5] = 0.0;
    for (int k = 0; k < NS; k++) s[k] = sp[k][i];
    Elastic el;
    el.lambda = lam[t];
    el.G = shear[t];
    el.cp = cp[t];
    stress_rate(L, s, el, planar, ds);
    for (int k = 0; k < NS; k++) s[k] += dt * ds[k];
    rho[i] += dt * ai[AR::RHO];

    int newmode = MODE_INTACT;
    // where the failure check needs the eigenvalues, the artificial stress comes with them
    // (written to rstore, valid once rstore_ok[i] is set below)
    bool haveR = false;
    double *ri = store ? rstore + 6 * (size_t) i : nullptr;
    if (nonlocal) {
      // decided after all stresses of the step are known (nonlocal_failure)
      if (store) {
        principal_extremes_artificial(s, rho[i], eps_as, planar, s1loc[i], s3loc[i], ri);
        haveR = true;
      } else {
        principal_extremes(s, planar, s1loc[i], s3loc[i]);
      }
    } else if (failure_on && (!amask || (amask[i] & failbit))) {
      // where bounds of the principal stresses prove the particle intact, the check is skipped
      // (the same decision, see the criterion's intact_bound)
      double s1hi, s3lo;
      const FailureParams &fp = fpar[t];
      const bool bounded =
          intact_bound && sym3_eigen_bounds(s, s1hi, s3lo) && failure_intact_bound(fkind, s1hi, s3lo, fp);
      if (!bounded) {
        FailureInput in;
        if (store) {
          principal_extremes_artificial(s, rho[i], eps_as, planar, in.s1, in.s3, ri);
          haveR = true;
        } else {
          principal_extremes(s, planar, in.s1, in.s3);
        }
        in.s1avg = in.s1;
        if (fstr) failure_input_scale(in, 1.0 / fstr[i]);
        newmode = failure_check(fkind, in, fp);
      }
    }
    if (newmode != MODE_INTACT) {
      fail_atom(i, newmode, s, time);
    } else {
      for (int k = 0; k < NS; k++) sp[k][i] = s[k];
      // elsewhere the force pass computes it (cheaper than storing it for a definite stress, and
      // still one eigen-decomposition at most)
      if (haveR) rstore_ok[i] = 1;
    }
  }
  return 0;
}

template <int DIM, int FULL, int ISA>
void PairSPHFrac::force_pack(int from, int to, double **v, double *esum, int esum_to)
{
  if (!esum) esum_to = 0;
  double kin = 0.0, el = 0.0, mtot = 0.0;    // energy_sums of atoms below esum_to
  using FR = ForceRec<DIM, FULL>;
  double **x = atom->x;
  const int *type = atom->type;
  const double *mass = atom->mass;
  const int *mode = atom->ivector[idx_mode];
  const double *rho = atom->dvector[idx_rho];
  const double *sp[6];
  for (int k = 0; k < 6; k++) sp[k] = atom->dvector[idx_s[k]];
  // tensor components kept: 2D xx yy xy, 3D all six (layout xx yy zz xy xz yz)
  static constexpr int comp2[3] = {0, 1, 3};
  // 3D: the artificial stress of the local atoms stored by this step's update (same function of
  // the same stress and density); ghosts, setup steps and the rest compute it here
  const bool stored = (DIM == 3) && rstore_on;
  const int nlocal = atom->nlocal;
  double *P = fpk;
  for (int i = from; i < to; i++) {
    double *p = P + (size_t) FR::N * i;
    for (int a = 0; a < DIM; a++) {
      p[FR::X + a] = x[i][a];
      p[FR::V + a] = v[i][a];
    }
    p[FR::RHO] = rho[i];
    p[FR::M] = mass[type[i]];
    double A[6] = {0, 0, 0, 0, 0, 0}, R[6] = {0, 0, 0, 0, 0, 0}, T[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    const bool intact = (mode[i] == MODE_INTACT);
    // 2D: xz and yz enter only the energy sums (the records take xx yy zz xy)
    constexpr int NS = (DIM == 2) ? 4 : 6;
    double s[6];
    s[4] = s[5] = 0.0;
    for (int k = 0; k < NS; k++) s[k] = sp[k][i];
    if (i < esum_to) {
      // as energy_sums()
      const int t = type[i];
      const double m = mass[t];
      kin += particle_kinetic_energy(m, v[i]);
      mtot += m;
      if (intact) {
        for (int k = NS; k < 6; k++) s[k] = sp[k][i];
        el += particle_elastic_energy(m, rho[i], s, youngs[t], poisson[t]);
      }
    }
    if (intact) {
      // 1 / rho^2 and the artificial stress's factor -eps / rho^2 as one pair of lanes
      const double rr = rho[i] * rho[i];
      const v2d q = make2(1.0, -eps_as) / splat2(rr);
      const double ir2 = q[0];
      if (FULL) {
        double B[3][3];
        for (int a = 0; a < 3; a++)
          for (int b = 0; b < 3; b++) B[a][b] = Bg[i][3 * a + b];
        corrected_stress(DIM, s, ir2, B, T);
      } else {
        for (int k = 0; k < 6; k++) A[k] = s[k] * ir2;
      }
      if (eps_as > 0.0) {
        if (stored && i < nlocal && rstore_ok[i]) {
          const double *ri = rstore + 6 * (size_t) i;
          for (int k = 0; k < 6; k++) R[k] = ri[k];
        } else {
          artificial_stress_f(s, q[1], planar, R);
        }
      }
    }
    for (int k = 0; k < FR::NT; k++) p[FR::R + k] = R[(DIM == 2) ? comp2[k] : k];
    if (FULL) {
      for (int a = 0; a < DIM; a++)
        for (int c = 0; c < DIM; c++) p[FR::A + DIM * a + c] = T[3 * a + c];
    } else {
      for (int k = 0; k < FR::NT; k++) p[FR::A + k] = A[(DIM == 2) ? comp2[k] : k];
    }
  }
  if (esum) {
    esum[0] += kin;
    esum[1] += el;
    esum[2] += mtot;
  }
}

}    // namespace LAMMPS_NS

// explicit instantiation definitions of the range functions for one ISA (in the unit compiled
// for that instruction set, inside its target switch: sphfrac_isa_unit.h)
#define SPHFRAC_LOOPS_INSTANTIATE(ISA)                                                                 \
  template void LAMMPS_NS::PairSPHFrac::rate_range_isa<ISA>(int, int, double *, bool);                 \
  template int LAMMPS_NS::PairSPHFrac::force_range_isa<ISA>(int, int, double *, void *);               \
  template void LAMMPS_NS::PairSPHFrac::rate_pack_range_isa<ISA>(int, int, int, double *, int);        \
  template int LAMMPS_NS::PairSPHFrac::update_range_isa<ISA>(int, int, double &);                      \
  template void LAMMPS_NS::PairSPHFrac::force_pack_range_isa<ISA>(int, int, double **, double *, int);

#endif
