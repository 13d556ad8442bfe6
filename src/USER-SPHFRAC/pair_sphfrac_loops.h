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
   The physics of each pair is not here but in sphfrac_pair_terms.h (the
   bonding rule, the rate-sum table, viscosity, artificial stress, the force
   pair term), which every loop below and every instruction set calls.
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
#include "sphfrac_pair_terms.h"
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

// pairs of list entries iifrom .. iito-1 (the near list's entries, update_near_list; CUTS: it may
// hold cut pairs, the whole list, and the loop tests them): the interacting pairs of each i compacted in list order
// (pair_count[ii] of them at pair_start[ii] ..: neighbour pair_j, list position pair_list_pos, W pair_w, (dW/dr)/r pair_dw_over_r) and,
// with ACC, the sums of L, M and drho into a (stride AccRec<DIM>::N, i's own sums in registers,
// j's scattered; with NEWTON also into ghost atoms)
template <int DIM, int NEWTON, int CUTS, int ACC, int ISA>
void PairSPHFrac::rate_pairs(int iifrom, int iito, double *a)
{
  using RR = RateRec<DIM>;
  using AR = AccRec<DIM>;
  const double *_noalias P = rate_records;
  const int *mode = atom->ivector[idx_mode];
  const int nlocal = atom->nlocal;
  const double norm = kernel_norm(kernel, DIM, h);
  const double hinv = 1.0 / h;
  const double cut2 = 4.0 * h * h;
  const int kern = kernel;
  const int *ilist = list->ilist;
  const int *noff = near_off.data(), *nj = near_j.data(), *npos = near_pos.data();
  const unsigned char *cut = paircut.data();
  double *_noalias cw = pair_w.data(), *_noalias cfr = pair_dw_over_r.data();
  int *_noalias cj = pair_j.data(), *_noalias cpos = pair_list_pos.data(), *_noalias nb = pair_count.data();
  int *_noalias cstart = pair_start.data();
  // list positions are read only with fissure/crack cuts (rechecked in the force loop) or contact
  const bool need_pos = !seg.empty() || crackcut > 0.0 || contact > 0.0;

  for (int ib = iifrom; ib < iito; ib += KBLOCK) {
    const int ie = (iito - ib < KBLOCK) ? iito : ib + KBLOCK;
    // stage 1, on a block of atoms: the squared distances of their list entries, the pairs inside
    // the support kept (compacted as they come, without branches: every entry written, the count
    // advanced only for those inside; the pairs of the block follow each other from pairoff[ib],
    // those of entry ii at cstart[ii] <= pairoff[ii]: no entry is written before it is read, as
    // the list is read, not these arrays); then the kernel on all pairs of the block in one loop
    // without branches that the compiler vectorises (square roots and divisions of several pairs
    // at once).  Not kept: outside the support (also every pair with a failed particle, FAR_AWAY,
    // and every pair of a failed i) or cut by a fissure/crack (left out of the near list, or with
    // CUTS tested here).  (A pair at the rim, r^2 < 4h^2 with W rounded to 0, is kept: it adds
    // exact zeros.)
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
        // (a failed j lies FAR_AWAY: r2 >= cut2)
        const double rc = pair_bonded(intact, true, CUTS && cut[off + jj]) ? r2 : cut2;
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
    // stage 2: the sums over the interacting pairs (rate_sums_of, sphfrac_pair_terms.h): i's in
    // registers, j's into its record, rate_lanes<DIM, ISA>() fields at a time
    constexpr int W = rate_lanes<DIM, ISA>();
    for (int ii = ib; ii < ie; ii++) {
      const int i = ilist[ii];
      if (mode[i] != MODE_INTACT) continue;    // (no pairs kept)
      const int *_noalias cji = cj + cstart[ii];
      auto to_j = [&](int j) SPHFRAC_LAMBDA_INLINE { return NEWTON || j < nlocal; };
      auto prefetch = [&](int k) SPHFRAC_LAMBDA_INLINE {
        if (DIM == 3) {
          prefetch_64(P + (size_t) RR::N * cji[k + PREFETCH_PAIRS]);
          prefetch_128(a + (size_t) AR::N * cji[k + PREFETCH_PAIRS]);
        }
      };
      rate_sums_of<DIM, W>(P, a, P + (size_t) RR::N * i, a + (size_t) AR::N * i, cji, cfr + cstart[ii], nb[ii],
                           to_j, prefetch);
    }
  }
}

template <int ISA> void PairSPHFrac::rate_range_isa(int iifrom, int iito, double *a, bool accumulate)
{
  // cut pairs to test: only where the near list holds them (SPHFRAC_NEARLIST=off)
  const bool cuts = (!seg.empty() || crackcut > 0.0) && !near_cuts;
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

// correct full: the sums of the correction matrix over list entries iifrom .. iito-1 into the
// accumulators a (CorrAcc), over the rate loop's compacted pairs less those with a particle that
// failed since (volume 0 in its correction record) or a cut that appeared (the force loop's
// test), up to four fields at a time (CorrectionSums, sphfrac_pair_terms.h)
template <int DIM, int ISA> void PairSPHFrac::correction_pairs(int iifrom, int iito, double *a)
{
  const double *_noalias C = corr_pk;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int *ilist = list->ilist;
  const bool recheck = recheck_cuts;
  const unsigned char *cut = paircut.data();
  const int *cj = pair_j.data(), *cpos = pair_list_pos.data();
  const double *cfr = pair_dw_over_r.data();
  // four lanes where the rate loop has four or more (not eight: a record's load takes the next
  // one's too and crosses cache lines half the time, and the 3D sums fill only six lanes;
  // measured slower), else one (the default build; the same bits either way)
  constexpr int W = (rate_lanes<DIM, ISA>() < 4) ? 1 : 4;
  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    if (C[(size_t) CorrRec::N * i + CorrRec::VOL] == 0.0) continue;    // not intact
    const int off = pairoff[ii], cs = pair_start[ii];
    const int *_noalias cji = cj + cs;
    auto to_j = [&](int j) SPHFRAC_LAMBDA_INLINE { return newton_pair || j < nlocal; };
    auto skip = [&](int k) SPHFRAC_LAMBDA_INLINE { return recheck && cut[off + cpos[cs + k]]; };
    // the records of the neighbour PREFETCH_PAIRS pairs ahead (the compacted arrays are padded)
    auto prefetch = [&](int k) SPHFRAC_LAMBDA_INLINE {
      prefetch_64(C + (size_t) CorrRec::N * cji[k + PREFETCH_PAIRS]);
      prefetch_64(a + (size_t) CorrAcc<DIM>::N * cji[k + PREFETCH_PAIRS]);
    };
    CorrectionSums<DIM, W>::of(C, a, i, cji, cfr + cs, pair_count[ii], to_j, skip, prefetch);
  }
}

template <int ISA> void PairSPHFrac::correction_range_isa(int iifrom, int iito, double *a)
{
  if (dim == 2) correction_pairs<2, ISA>(iifrom, iito, a);
  else correction_pairs<3, ISA>(iifrom, iito, a);
}

// pairs of list entries iifrom .. iito-1 into the force array f (3 per atom); returns 1 + the
// first atom with a non-finite force, else 0.  TALLY: the virial tallies of the same pairs
// (tally_pair) instead, f untouched: on the steps that need them (evflag) a pass after the force
// pass, so that the forces of every step come from the same instance (with FMA the compiler may
// fuse differently in another one, and the results would depend on the thermo output).  Both
// passes take each pair's force from pair_force (sphfrac_pair_terms.h).
template <int DIM, int NEWTON, int AS, int FULL, int TALLY, int ISA>
int PairSPHFrac::force_pairs(int iifrom, int iito, double *_noalias f, void *thr)
{
  using FR = ForceRec<DIM, FULL>;
  const double *_noalias P = force_records;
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
  const double *cw = pair_w.data(), *cfr = pair_dw_over_r.data();
  const int *cj = pair_j.data(), *cpos = pair_list_pos.data();
  const unsigned char *cut = paircut.data();
  int nonfinite = 0;

  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const bool intact_i = (mode[i] == MODE_INTACT);
    if (!intact_i && !use_contact) continue;
    const double *pi = P + (size_t) FR::N * i;
    const ForceSide<DIM, FULL> side_i(pi);
    const PairVec<DIM> xi = vec_load<DIM>(pi + FR::X), vi = vec_load<DIM>(pi + FR::V);
    const double rhoi = pi[FR::RHO];
    const double *w_spacing_i = w_spacing[itype], *inv_w_spacing_i = inv_w_spacing[itype];
    const double *alpha_c_mean_i = alpha_c_mean[itype];
    v2d fi_xy = splat2(0.0);
    double fi_z = 0.0;
    const int off = pairoff[ii];    // list-aligned arrays (cuts)
    const int cs = pair_start[ii];  // compacted pairs
    const int nbi = pair_count[ii];
    // the force of a bonded pair (kernel values w, fr of this step's rate loop; d = x_i - x_j,
    // pv = Pi_ij)
    auto bond_force = [&](const double *pj, int jtype, double w, double fr, const PairVec<DIM> &d,
                          double pv) SPHFRAC_LAMBDA_INLINE {
      double fw = 0.0;
      const bool has_fw = AS && artificial_stress_weight(w, w_spacing_i[jtype], inv_w_spacing_i[jtype], npow4, np, fw);
      return pair_force<DIM, FULL>(side_i, pj, fr * d, has_fw, fw, pv);
    };
    auto apply = [&](int j, const PairVec<DIM> &fp, const PairVec<DIM> &d) SPHFRAC_LAMBDA_INLINE {
      if (TALLY) {
        tally_pair(i, j, nlocal, NEWTON, fp.x(), fp.y(), (DIM == 3) ? fp.z : 0.0, d.x(), d.y(),
                   (DIM == 3) ? d.z : 0.0, thr);
        return;
      }
      fi_xy += fp.xy;
      if (DIM == 3) fi_z += fp.z;
      if (NEWTON || j < nlocal) {
        store2(f + 3 * j, load2(f + 3 * j) - fp.xy);
        if (DIM == 3) f[3 * j + 2] -= fp.z;
      }
    };

    if (!use_contact) {
      // the compacted interacting pairs of the rate loop; a pair bonded there is bonded here
      // unless j failed in between or a crack cut appeared.  In chunks: first the viscosity term
      // of each pair (its division off the force's dependency chain, so the processor overlaps
      // more pairs), then the forces
      for (int k0 = cs; k0 < cs + nbi; k0 += PVCHUNK) {
        const int k1 = (cs + nbi - k0 < PVCHUNK) ? cs + nbi : k0 + PVCHUNK;
        double pvb[PVCHUNK];
        for (int k = k0; k < k1; k++) {
          if (DIM == 3) prefetch_128(P + (size_t) FR::N * cj[k + PREFETCH_PAIRS]);
          const double *pj = P + (size_t) FR::N * cj[k];
          pvb[k - k0] = pair_viscosity<DIM>(xi - vec_load<DIM>(pj + FR::X), vi - vec_load<DIM>(pj + FR::V), hh,
                                            bet, alpha_c_mean_i[type[cj[k]]], eta2, rhoi + pj[FR::RHO]);
        }
        for (int k = k0; k < k1; k++) {
          const int j = cj[k];
          if (checkj && !pair_bonded(true, mode[j] == MODE_INTACT, recheck && cut[off + cpos[k]])) continue;
          const double *pj = P + (size_t) FR::N * j;
          const PairVec<DIM> d = xi - vec_load<DIM>(pj + FR::X);
          apply(j, bond_force(pj, type[j], cw[k], cfr[k], d, pvb[k - k0]), d);
        }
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
        const PairVec<DIM> d = xi - vec_load<DIM>(pj + FR::X);
        const int jtype = type[j];
        const bool bonded = listed && pair_bonded(intact_i, mode[j] == MODE_INTACT, recheck && cut[off + jj]);
        PairVec<DIM> fp;
        if (bonded) {
          const double pv = pair_viscosity<DIM>(d, vi - vec_load<DIM>(pj + FR::V), hh, bet, alpha_c_mean_i[jtype],
                                                eta2, rhoi + pj[FR::RHO]);
          fp = bond_force(pj, jtype, cw[kk], cfr[kk], d, pv);
        } else {
          double r2 = 0.0;
          for (int q = 0; q < DIM; q++) r2 += d[q] * d[q];
          if (r2 >= cut2) continue;
          if (face && face[off + jj] != FACE_NONE) {
            // the crack faces of a cut pair (pair_sphfrac_faces.h)
            const double dv[3] = {d[0], d[1], (DIM == 3) ? d[DIM - 1] : 0.0};
            double fv[3] = {0.0, 0.0, 0.0};
            face_pair_force<DIM>(i, j, ii, jj, dv, r2, side_i.m / rhoi, pj[FR::M] / pj[FR::RHO], itype, jtype, fv);
            fp = vec_load<DIM>(fv);
          } else {
            // compression-only contact
            if (!(contact > 0.0)) continue;
            const double d0 = 0.5 * (dp[itype] + dp[jtype]);
            if (r2 >= d0 * d0) continue;
            const double r = sqrt(r2);
            const double kc = contact * 0.5 * (youngs[itype] + youngs[jtype]) * ((DIM == 3) ? d0 : 1.0);
            const double fmag = kc * (d0 - r) / r;
            fp = fmag * d;
          }
        }
        apply(j, fp, d);
      }
    }
    if (TALLY) continue;
    const double fi[3] = {fi_xy[0], fi_xy[1], fi_z};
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
  double *P = rate_records;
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
        in.s3avg = in.s3;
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
  double *P = force_records;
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
        for (int c = 0; c < DIM; c++) p[FR::A + DIM * c + a] = T[3 * a + c];    // by columns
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
  template void LAMMPS_NS::PairSPHFrac::correction_range_isa<ISA>(int, int, double *);                 \
  template void LAMMPS_NS::PairSPHFrac::force_pack_range_isa<ISA>(int, int, double **, double *, int);

#endif
