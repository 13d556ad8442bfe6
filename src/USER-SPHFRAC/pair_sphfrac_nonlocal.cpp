/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac, the non-local failure (toughness mode)

   Run after the stress update by update_finish() for a non-local criterion:
   - bin_atoms(): own cell bins of the intact local + ghost atoms, packed in
     bin order (PackedAtom records)
   - nonlocal_failure<DIM>(): the candidates (intact local atoms within the
     averaging radius of a particle above the smallest tensile strength),
     their averaged stress, the localisation (a triggered particle chooses
     the particle of its disc that fails; chosen ghosts are marked on their
     owners by a reverse comm) and the failures of the step
------------------------------------------------------------------------- */

#include "pair_sphfrac.h"

#include "fix_sphfrac_fluid.h"

#include "sphfrac_compat.h"
#include "sphfrac_failure_models.h"
#include "sphfrac_nonlocal_bound.h"
#include "sphfrac_physics.h"

#include "atom.h"
#include "comm.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace SPHFRAC_NS;

/* ----------------------------------------------------------------------
   own cell bins of the intact local + ghost atoms, cell size >= cut
------------------------------------------------------------------------- */

void PairSPHFrac::bin_atoms(double cut)
{
  double **x = atom->x;
  const int *mode = atom->ivector[idx_mode];
  const int nall = atom->nlocal + atom->nghost;
  // bounding box of the local + ghost atoms: per work piece, then over the pieces (min and max
  // are exact, so any split gives the same box)
  const int npieces = work_pieces();
  std::vector<double> plo(3 * (size_t) npieces, 0.0), phi(3 * (size_t) npieces, 0.0);
  std::vector<int> pn(npieces, 0);
  for_pieces(nall, [&](int from, int to, int piece) {
    double l[3] = {0, 0, 0}, u[3] = {0, 0, 0};
    for (int i = from; i < to; i++)
      for (int d = 0; d < dim; d++) {
        if (i == from || x[i][d] < l[d]) l[d] = x[i][d];
        if (i == from || x[i][d] > u[d]) u[d] = x[i][d];
      }
    pn[piece] = to - from;
    for (int d = 0; d < 3; d++) {
      plo[3 * piece + d] = l[d];
      phi[3 * piece + d] = u[d];
    }
  });
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool seen = false;
  for (int piece = 0; piece < npieces; piece++) {
    if (pn[piece] <= 0) continue;
    for (int d = 0; d < dim; d++) {
      if (!seen || plo[3 * piece + d] < lo[d]) lo[d] = plo[3 * piece + d];
      if (!seen || phi[3 * piece + d] > hi[d]) hi[d] = phi[3 * piece + d];
    }
    seen = true;
  }
  binsize = cut;
  // at most about 2 bins per atom: coarser bins for a small cut in a sparse domain
  for (;;) {
    double nb = 1.0;
    for (int d = 0; d < dim; d++) nb *= floor((hi[d] - lo[d]) / binsize) + 1.0;
    if (nb <= 2.0 * nall + 8.0) break;
    binsize *= 1.5;
  }
  int ntot = 1;
  for (int d = 0; d < 3; d++) {
    binlo[d] = lo[d];
    nbin[d] = (d < dim) ? (int) floor((hi[d] - lo[d]) / binsize) + 1 : 1;
    ntot *= nbin[d];
  }
  // intact atoms only, packed bin by bin, in increasing index order within a bin (a fixed
  // summation order); position, mass, density and stress of each copied for streaming access.
  // The bin of each atom and its record are per atom (split over the work pieces); the slots
  // (counting sort) are assigned in index order on this thread.
  std::vector<int> slot(nall, -1);
  for_pieces(nall, [&](int from, int to, int) {
    for (int i = from; i < to; i++) {
      if (mode[i] != MODE_INTACT) continue;
      int b = 0;
      for (int d = dim - 1; d >= 0; d--) {
        int c = (int) ((x[i][d] - binlo[d]) / binsize);
        c = MAX(0, MIN(nbin[d] - 1, c));
        b = b * nbin[d] + c;
      }
      slot[i] = b;
    }
  });
  binstart.assign(ntot + 1, 0);
  for (int i = 0; i < nall; i++)
    if (slot[i] >= 0) binstart[slot[i] + 1]++;
  for (int b = 0; b < ntot; b++) binstart[b + 1] += binstart[b];
  packed.resize(binstart[ntot]);
  std::vector<int> fill(binstart.begin(), binstart.end() - 1);
  for (int i = 0; i < nall; i++)
    if (slot[i] >= 0) slot[i] = fill[slot[i]]++;
  const double *rho = atom->dvector[idx_rho];
  const int *type = atom->type;
  const int *amask = atom->mask;
  const double *fstr = strength_factors();
  const bool nlshear = failure_uses_nonlocal_shear(fmodel->kind);
  for_pieces(nall, [&](int from, int to, int) {
    for (int i = from; i < to; i++) {
      if (slot[i] < 0) continue;
      PackedAtom &p = packed[slot[i]];
      for (int d = 0; d < 3; d++) p.x[d] = x[i][d];
      p.m = atom->mass[type[i]];
      p.rho = rho[i];
      for (int q = 0; q < 6; q++) p.s[q] = atom->dvector[idx_s[q]][i];
      // the same function on the same stress for local and ghost atoms: identical on every rank
      double s3;
      principal_extremes(p.s, planar, p.s1, s3);
      p.q = nlshear ? FailureNonlocalShear::ratio(p.s1, s3, fpar[type[i]]) : 0.0;
      // heterogeneous strength: the localisation compares s1 (and q) relative to the particle's strength
      if (fstr) {
        p.s1 *= 1.0 / fstr[i];
        p.q *= 1.0 / fstr[i];
      }
      p.pf = fluid ? fluid->pore_pressure(i) : 0.0;
      p.tag = atom->tag[i];
      p.elig = (amask[i] & failbit) ? 1 : 0;
      p.idx = i;
    }
  });
}

/* ----------------------------------------------------------------------
   non-local tensile failure: the largest principal stress of the stress
   averaged over the radius R of the particle's type with the bell weight
   over the intact particles (failed and fissure particles are left out).  Since the largest principal
   value of an average is at most the largest of the averaged ones, only
   particles within R of a particle with s1 >= min sigma_t can fail in
   tension: the average is evaluated for those only.  Localisation: a
   particle whose average reaches sigma_t does not fail itself; it chooses
   the particle of its disc that may fail with the largest local s1 (tie:
   smaller tag), which fails if its own s1 >= sigma_t (nonlocal_prefers,
   nonlocal_chosen_fails in sphfrac_failure_nonlocal.h; a chosen ghost is marked on
   its owner by a reverse comm).  So a crack grows from its tip.
------------------------------------------------------------------------- */

template <int DIM> void PairSPHFrac::nonlocal_failure()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int *type = atom->type;
  const int *amask = atom->mask;
  int *mode = atom->ivector[idx_mode];
  const double time = elapsed_time();
  // the per-atom steps below are split over the work pieces (threads of the OpenMP style): each
  // writes only its own atom, or marks into its piece's own array, merged in piece order, so the
  // result is the same for any split (no sums are reordered)
  const int npieces = work_pieces();
  // heterogeneous strength: the factors, and the smallest strength of any particle (only within
  // R of a particle above it can an average reach a particle's strength)
  const double *fstr = strength_factors();
  const double sigt_hot = fstr ? sigt_min * hetero_fmin : sigt_min;
  // failure nonlocal/shear: the Mohr-Coulomb check on the average as well, by the same argument
  // (shear_ratio: only within R of a particle whose own ratio reaches the weakest strength of any
  // type that can fail can an average reach it)
  const bool nlshear = failure_uses_nonlocal_shear(fmodel->kind);
  const double qhot = fstr ? hetero_fmin : 1.0;
  auto shear_hot = [&](double s1, double s3) {
    if (!nlshear) return false;
    for (int t = 1; t <= atom->ntypes; t++)
      if (setflag[t][t] && !prefailed[t] && FailureNonlocalShear::ratio(s1, s3, fpar[t]) >= qhot) return true;
    return false;
  };

  std::vector<int> hot_piece(npieces, 0);
  for_pieces(nlocal, [&](int from, int to, int piece) {
    int hot = 0;
    for (int i = from; i < to && !hot; i++)
      if (mode[i] == MODE_INTACT && (s1loc[i] >= sigt_hot || shear_hot(s1loc[i], s3loc[i]))) hot = 1;
    hot_piece[piece] = hot;
  });
  int hot = 0;
  for (int h_ : hot_piece) hot |= h_;
  int anyhot = 0;
  MPI_Allreduce(&hot, &anyhot, 1, MPI_INT, MPI_MAX, world);

  std::vector<int> newmode(nlocal, MODE_INTACT);
  std::vector<double> savg;    // averaged stress of the candidates that fail in tension
  if (anyhot) {
    // ghosts need this step's stress
    forward_comm_pair(comm, this);
    double **x = atom->x;
    const double *sp[6];
    for (int k = 0; k < 6; k++) sp[k] = atom->dvector[idx_s[k]];
    // cells of R/2: a stencil of 5 x 5 (x 5) cells less the corners beyond R
    bin_atoms(0.5 * radius_max);
    const double R2max = radius_max * radius_max;
    int span[3] = {0, 0, 0};
    for (int d = 0; d < DIM; d++) span[d] = (int) ceil(radius_max / binsize);
    // squared distance from a cell offset (in cells) to the nearest point of that cell
    auto celld2 = [&](int ox, int oy, int oz) {
      const double gx = MAX(std::abs(ox) - 1, 0), gy = MAX(std::abs(oy) - 1, 0), gz = MAX(std::abs(oz) - 1, 0);
      return (gx * gx + gy * gy + gz * gz) * binsize * binsize;
    };
    auto cell = [&](int i, int c[3]) {
      for (int d = 0; d < 3; d++) {
        c[d] = (d < DIM) ? (int) ((x[i][d] - binlo[d]) / binsize) : 0;
        c[d] = MAX(0, MIN(nbin[d] - 1, c[d]));
      }
    };
    // candidates: intact local atoms of the failgroup within radius_max of a hot atom (local or
    // ghost); each piece of the hot atoms marks into its own array, merged by OR
    cand_thr.assign((size_t) npieces * nlocal, 0);
    for_pieces(nall, [&](int from, int to, int piece) {
      unsigned char *cand = cand_thr.data() + (size_t) piece * nlocal;
      for (int k = from; k < to; k++) {
        if (mode[k] != MODE_INTACT) continue;
        double s1, s3;
        if (k < nlocal) {
          s1 = s1loc[k];
          s3 = s3loc[k];
        } else {
          double sk[6];
          for (int q = 0; q < 6; q++) sk[q] = sp[q][k];
          principal_extremes(sk, planar, s1, s3);
        }
        if (s1 < sigt_hot && !shear_hot(s1, s3)) continue;
        int c[3];
        cell(k, c);
        for (int cz = MAX(0, c[2] - span[2]); cz <= MIN(nbin[2] - 1, c[2] + span[2]); cz++)
          for (int cy = MAX(0, c[1] - span[1]); cy <= MIN(nbin[1] - 1, c[1] + span[1]); cy++)
            for (int cx = MAX(0, c[0] - span[0]); cx <= MIN(nbin[0] - 1, c[0] + span[0]); cx++) {
              if (celld2(cx - c[0], cy - c[1], cz - c[2]) >= R2max) continue;
              const int b = (cz * nbin[1] + cy) * nbin[0] + cx;
              for (int q = binstart[b]; q < binstart[b + 1]; q++) {
                const int i = packed[q].idx;
                if (i >= nlocal || cand[i] || !(amask[i] & failbit)) continue;
                const double dx = x[i][0] - x[k][0], dy = x[i][1] - x[k][1];
                const double dz = (DIM == 3) ? x[i][2] - x[k][2] : 0.0;
                if (dx * dx + dy * dy + dz * dz < R2max) cand[i] = 1;
              }
            }
      }
    });
    candidate.assign(nlocal, 0);
    for_pieces(nlocal, [&](int from, int to, int) {
      for (int i = from; i < to; i++) {
        int c = 0;
        for (int piece = 0; piece < npieces; piece++) c |= cand_thr[(size_t) piece * nlocal + i];
        candidate[i] = c;
      }
    });
    // failure nonlocal/gmts: the directional window average of the normal stress instead of the
    // principal stress of the disc average (sphfrac_failure_gmts.h); nonlocal/gmts/shear: the same
    // window for tension and the shear check of nonlocal/shear on a disc average of its own radius
    // (sphfrac_failure_gmts_shear.h)
    const bool gmts = failure_uses_gmts_window(fmodel->kind);
    const bool gmts_shear = (fmodel->kind == FAILURE_KIND_FailureNonlocalGmtsShear);
    std::vector<std::vector<GmtsSample>> gmts_thr(gmts ? npieces : 0);
    savg.assign(6 * (size_t) nlocal, 0.0);
    chosen.assign(nall, 0.0);
    chosen_thr.resize(npieces);
    for (auto &c : chosen_thr) c.clear();
    if (nlshear) {
      chosen_shear.assign(nall, 0.0);
      chosen_shear_thr.resize(npieces);
      for (auto &c : chosen_shear_thr) c.clear();
    }
    // exact rejection (sphfrac_nonlocal_bound.h): failure nonlocal rejects a candidate whose disc
    // average is bounded below its strength by summaries of the bin cells, nonlocal/gmts one whose own
    // s1 is below its strength (the gate); the averages of the others are evaluated as always.  Only
    // these two criteria: any other non-local criterion evaluates every candidate.
    const bool plain = (fmodel->kind == FAILURE_KIND_FailureNonlocal);
    const int ntot = nbin[0] * nbin[1] * nbin[2];
    // records of the cells within reach of a candidate only (the rest are never read); the stress
    // scale of the bound's margin: the largest |s_ab| of these records
    std::vector<NonlocalCellRecord> cellrec(plain ? ntot : 0);
    double rec_scale = 0.0;
    if (plain) {
      std::vector<unsigned char> needed(ntot, 0);
      const int spn = (int) ceil(radius_max / binsize);
      for (int i = 0; i < nlocal; i++) {
        if (!candidate[i]) continue;
        int c[3];
        cell(i, c);
        for (int cz = (DIM == 3 ? MAX(0, c[2] - spn) : 0); cz <= (DIM == 3 ? MIN(nbin[2] - 1, c[2] + spn) : 0); cz++)
          for (int cy = MAX(0, c[1] - spn); cy <= MIN(nbin[1] - 1, c[1] + spn); cy++)
            for (int cx = MAX(0, c[0] - spn); cx <= MIN(nbin[0] - 1, c[0] + spn); cx++)
              needed[(cz * nbin[1] + cy) * nbin[0] + cx] = 1;
      }
      std::vector<double> scale_piece(npieces, 0.0);
      for_pieces(ntot, [&](int from, int to, int piece) {
        double sc = 0.0;
        for (int b = from; b < to; b++) {
          NonlocalCellRecord &r = cellrec[b];
          nonlocal_record_clear(r);
          if (!needed[b]) continue;
          for (int q = binstart[b]; q < binstart[b + 1]; q++) {
            const PackedAtom &p = packed[q];
            // the raw s1 (packed s1 is relative to the strength factor; the rounding is inside the
            // bound's margin)
            nonlocal_record_add(r, p.x, p.m / p.rho, fstr ? p.s1 * fstr[p.idx] : p.s1, p.pf, p.s);
          }
          if (r.n > 0 && !(r.sabs <= sc)) sc = r.sabs;
        }
        scale_piece[piece] = sc;
      });
      for (double sc : scale_piece)
        if (!(sc <= rec_scale)) rec_scale = sc;
    }
    std::vector<unsigned char> rejected(nlocal, 0);
    // the disc average of candidate i into savg (same summation order for any split; the pore
    // pressure of a wet face of the disc added to the normal stresses: the effective stress of a
    // pressurised crack), the disc's eligible particle with the largest local s1 (localisation) and,
    // for nonlocal/gmts, the window samples of the piece
    // (nonlocal/shear: also the disc's eligible particle with the largest shear ratio, into *bestq;
    // nonlocal/gmts/shear: that particle within the shear disc of radius R_s, and the average over
    // that disc into shavg)
    auto disc_average = [&](int i, int piece, const PackedAtom **bestq = nullptr,
                            double *shavg = nullptr) -> const PackedAtom * {
      if (gmts) gmts_thr[piece].clear();
      const FailureParams &fp = fpar[type[i]];
      const double R2 = fp.radius * fp.radius;
      double sum[6] = {0, 0, 0, 0, 0, 0}, wsum = 0.0;
      double pore = 0.0;    // the largest fluid pressure on a cut face in the disc
      // the shear disc of nonlocal/gmts/shear (2D: xx yy zz xy)
      const double Rs2 = gmts_shear ? fp.radius_shear * fp.radius_shear : 0.0;
      double ssum[4] = {0, 0, 0, 0}, swsum = 0.0, spore = 0.0;
      const PackedAtom *best = nullptr, *bq = nullptr;
      const double xi0 = x[i][0], xi1 = x[i][1], xi2 = x[i][2];
      int c[3];
      cell(i, c);
      const int sp_i = (int) ceil(fp.radius / binsize);
      for (int cz = (DIM == 3 ? MAX(0, c[2] - sp_i) : 0); cz <= (DIM == 3 ? MIN(nbin[2] - 1, c[2] + sp_i) : 0); cz++)
        for (int cy = MAX(0, c[1] - sp_i); cy <= MIN(nbin[1] - 1, c[1] + sp_i); cy++)
          for (int cx = MAX(0, c[0] - sp_i); cx <= MIN(nbin[0] - 1, c[0] + sp_i); cx++) {
            if (celld2(cx - c[0], cy - c[1], cz - c[2]) >= R2) continue;
            // intact atoms only: failed and fissure particles are no material (see the doc)
            const int b = (cz * nbin[1] + cy) * nbin[0] + cx;
            const PackedAtom *pj = packed.data() + binstart[b], *pend = packed.data() + binstart[b + 1];
            for (; pj < pend; pj++) {
              const double dx = xi0 - pj->x[0], dy = xi1 - pj->x[1];
              const double dz = (DIM == 3) ? xi2 - pj->x[2] : 0.0;
              const double r2 = dx * dx + dy * dy + dz * dz;
              if (r2 >= R2) continue;
              const double w = nonlocal_weight(r2, R2);
              const double wv = w * pj->m / pj->rho;
              wsum += wv;
              // 2D: xx yy zz xy only (xz yz stay 0)
              sum[0] += wv * pj->s[0];
              sum[1] += wv * pj->s[1];
              sum[2] += wv * pj->s[2];
              sum[3] += wv * pj->s[3];
              if (DIM == 3) {
                sum[4] += wv * pj->s[4];
                sum[5] += wv * pj->s[5];
              }
              if (pj->pf > pore) pore = pj->pf;
              if (pj->elig && (!best || nonlocal_prefers(pj->s1, pj->tag, best->s1, best->tag))) best = pj;
              if (gmts_shear) {
                if (r2 < Rs2) {
                  const double ws = nonlocal_weight(r2, Rs2) * pj->m / pj->rho;
                  swsum += ws;
                  for (int q = 0; q < 4; q++) ssum[q] += ws * pj->s[q];
                  if (pj->pf > spore) spore = pj->pf;
                  if (pj->elig && (!bq || nonlocal_prefers(pj->q, pj->tag, bq->q, bq->tag))) bq = pj;
                }
              } else if (nlshear && pj->elig && (!bq || nonlocal_prefers(pj->q, pj->tag, bq->q, bq->tag)))
                bq = pj;
              if (gmts && r2 > 0.0)
                gmts_thr[piece].push_back({-dx, -dy, wv, pj->s[0], pj->s[1], pj->s[3], (int) (pj - packed.data())});
            }
          }
      double *a = &savg[6 * (size_t) i];
      for (int q = 0; q < 6; q++) a[q] = sum[q] / wsum;
      if (pore > 0.0)
        for (int q = 0; q < 3; q++) a[q] += pore;
      if (shavg) {
        for (int q = 0; q < 6; q++) shavg[q] = (q < 4 && swsum > 0.0) ? ssum[q] / swsum : 0.0;
        for (int q = 0; q < 3; q++) shavg[q] += spore;
      }
      if (bestq) *bestq = bq;
      return best;
    };
    // whether candidate i is certainly not triggered (see above)
    // per cell, whether every point of its box is rejected at the smallest strength of any particle
    // (then so are all candidates of the cell); per piece, for the radius it was computed with
    std::vector<std::vector<double>> cell_rejected_r2(plain ? npieces : 0);
    std::vector<std::vector<unsigned char>> cell_rejected(plain ? npieces : 0);
    auto reject = [&](int i, int piece) -> bool {
      const FailureParams &fp = fpar[type[i]];
      // nonlocal/gmts/shear: the shear check needs every candidate's disc average (the gate is
      // applied to the window in the candidate loop)
      if (gmts_shear) return false;
      if (gmts) return gmts_gate_below(s1loc[i], fstr ? fp.sigt * fstr[i] : fp.sigt, fstr ? 1.0 / fstr[i] : 1.0, fstr != nullptr, fp.sigt);
      if (!plain) return false;
      int c[3];
      cell(i, c);
      const int sp_i = (int) ceil(fp.radius / binsize);
      const int cx0 = MAX(0, c[0] - sp_i), cx1 = MIN(nbin[0] - 1, c[0] + sp_i);
      // the stencil's rows of cells (consecutive records); cells beyond R add nothing
      auto rows = [&](auto f) {
        for (int cz = (DIM == 3 ? MAX(0, c[2] - sp_i) : 0); cz <= (DIM == 3 ? MIN(nbin[2] - 1, c[2] + sp_i) : 0); cz++)
          for (int cy = MAX(0, c[1] - sp_i); cy <= MIN(nbin[1] - 1, c[1] + sp_i); cy++)
            f(cellrec.data() + (cz * nbin[1] + cy) * nbin[0] + cx0, cx1 - cx0 + 1);
      };
      const double R2 = fp.radius * fp.radius;
      const int b = (c[2] * nbin[1] + c[1]) * nbin[0] + c[0];
      std::vector<unsigned char> &cr = cell_rejected[piece];
      std::vector<double> &cr2 = cell_rejected_r2[piece];
      if (cr.empty()) {
        cr.assign(ntot, 0);
        cr2.assign(ntot, 0.0);
      }
      if (cr[b] == 0 || cr2[b] != R2) {
        const NonlocalCellRecord &own = cellrec[b];
        // the cells that reach the level bounded particle by particle, for every point of the box
        auto exact_box = [&](const NonlocalCellRecord &r, double level, double &sum, double &mag) {
          const int rb = (int) (&r - cellrec.data());
          bool ok = true;
          for (int q = binstart[rb]; q < binstart[rb + 1]; q++) {
            const PackedAtom &pj = packed[q];
            ok &= nonlocal_particle_term(pj.x, pj.m / pj.rho, fstr ? pj.s1 * fstr[pj.idx] : pj.s1, own.lo, own.hi,
                                         1.0 / R2, level, DIM, sum, mag);
          }
          if (!ok) sum = NAN;    // no rejection
          return true;
        };
        cr[b] = nonlocal_average_below(rows, own.lo, own.hi, R2, sigt_hot, rec_scale, DIM, exact_box) ? 1 : 2;
        cr2[b] = R2;
      }
      if (cr[b] == 1) return true;
      const double thr = fstr ? fp.sigt * fstr[i] : fp.sigt;
      if (nonlocal_average_below(rows, x[i], x[i], R2, thr, rec_scale, DIM)) return true;
      // the cells that reach the level summed over their particles, with the weights of the average
      const double xi0 = x[i][0], xi1 = x[i][1], xi2 = x[i][2];
      auto exact = [&](const NonlocalCellRecord &r, double level, double &sum, double &mag) {
        const int rb = (int) (&r - cellrec.data());
        for (int q = binstart[rb]; q < binstart[rb + 1]; q++) {
          const PackedAtom &pj = packed[q];
          const double dx = xi0 - pj.x[0], dy = xi1 - pj.x[1];
          const double dz = (DIM == 3) ? xi2 - pj.x[2] : 0.0;
          const double r2 = dx * dx + dy * dy + dz * dz;
          if (r2 >= R2) continue;
          const double wv = nonlocal_weight(r2, R2) * pj.m / pj.rho;
          const double t = wv * ((fstr ? pj.s1 * fstr[pj.idx] : pj.s1) - level);
          sum += t;
          mag += std::fabs(t);
        }
        return true;
      };
      return nonlocal_average_below(rows, x[i], x[i], R2, thr, rec_scale, DIM, exact);
    };
    // the stress whose largest principal direction is the crack normal of candidate i (into savg):
    // its disc average, for nonlocal/gmts the normal tensor of the window maximum's direction
    auto crack_stress = [&](int i, int piece) {
      disc_average(i, piece);
      if (gmts) {
        double theta;
        gmts_window_max(gmts_thr[piece].data(), gmts_thr[piece].size(), theta);
        gmts_normal_tensor(theta, &savg[6 * (size_t) i]);
      }
    };
    // per candidate i: its average (own record) and the particle it chooses (kept in its piece's list)
    for_pieces(nlocal, [&](int from, int to, int piece) {
      std::vector<int> &chose = chosen_thr[piece];
      for (int i = from; i < to; i++) {
        if (!candidate[i]) continue;
        const FailureParams &fp = fpar[type[i]];
        FailureInput in;
        in.s1 = s1loc[i];
        in.s3 = s3loc[i];
        in.s3avg = s3loc[i];
        if (reject(i, piece)) {
          // not triggered: the local (shear) check only, as for an average below the strength
          rejected[i] = 1;
          in.s1avg = -HUGE_VAL;
          if (fstr) failure_input_scale(in, 1.0 / fstr[i]);
          newmode[i] = failure_check(fmodel->kind, in, fp);
          continue;
        }
        const PackedAtom *bestq = nullptr;    // nonlocal/shear: the largest shear ratio
        double shavg[6];                      // nonlocal/gmts/shear: the shear disc's average
        const PackedAtom *best = disc_average(i, piece, &bestq, gmts_shear ? shavg : nullptr);
        double *a = &savg[6 * (size_t) i];
        double s3;
        if (gmts_shear &&
            gmts_gate_below(s1loc[i], fstr ? fp.sigt * fstr[i] : fp.sigt, fstr ? 1.0 / fstr[i] : 1.0, fstr != nullptr, fp.sigt)) {
          // the gate of nonlocal/gmts: no window maximum triggers i in tension (its crack stress, if
          // a neighbour chooses it, comes after the choices as for a rejected candidate)
          rejected[i] = 1;
          in.s1avg = -HUGE_VAL;
          if (fstr) failure_input_scale(in, 1.0 / fstr[i]);
        } else if (gmts) {
          double theta;
          const double amax = gmts_window_max(gmts_thr[piece].data(), gmts_thr[piece].size(), theta);
          // the gate at the particle's own strength (sigma_t times its heterogeneity factor)
          in.s1avg = gmts_gated_value(amax, s1loc[i], fstr ? fp.sigt * fstr[i] : fp.sigt);
          gmts_normal_tensor(theta, a);    // the crack normal if i fails in tension
          if (fstr) failure_input_scale(in, 1.0 / fstr[i]);
          // the choice: i itself or an eligible neighbour in the cone about theta, the largest
          // stress normal to the crack plane relative to its strength (sphfrac_failure_gmts.h)
          if (in.s1avg >= fp.sigt) {
            int bidx = i;
            tagint btag = atom->tag[i];
            double bval = gmts_normal_stress(sp[0][i], sp[1][i], sp[3][i], theta);
            if (fstr) bval *= 1.0 / fstr[i];
            for (const GmtsSample &g : gmts_thr[piece]) {
              const PackedAtom &pa = packed[g.ref];
              if (!pa.elig || !gmts_in_choice_cone(g, theta)) continue;
              double v = gmts_normal_stress(g.sxx, g.syy, g.sxy, theta);
              if (fstr) v *= 1.0 / fstr[pa.idx];
              if (nonlocal_prefers(v, pa.tag, bval, btag)) {
                bidx = pa.idx;
                btag = pa.tag;
                bval = v;
              }
            }
            best = nullptr;
            chose.push_back(bidx);
          }
        } else {
          principal_extremes(a, planar, in.s1avg, s3);
          in.s3avg = s3;
          if (fstr) failure_input_scale(in, 1.0 / fstr[i]);
        }
        if (gmts_shear) {
          // the tension trigger chose above; the shear trigger: nonlocal/shear's check on the shear
          // disc's average (sphfrac_failure_gmts_shear.h), choosing its largest shear ratio
          double d1, d3;
          principal_extremes(shavg, planar, d1, d3);
          if (fstr) {
            d1 *= 1.0 / fstr[i];
            d3 *= 1.0 / fstr[i];
          }
          if (FailureNonlocalGmtsShear::trigger(in.s1avg, d1, d3, fp) == MODE_SHEAR && bestq)
            chosen_shear_thr[piece].push_back(bestq->idx);
          newmode[i] = MODE_INTACT;
          continue;
        }
        if (nlshear) {
          // both checks on the average are triggers: the disc's particle with the largest s1
          // (tension) or shear ratio (shear) is chosen; i itself fails only if chosen
          const int trig = failure_check(fmodel->kind, in, fp);
          if (trig == MODE_TENSILE && best) chose.push_back(best->idx);
          if (trig == MODE_SHEAR && bestq) chosen_shear_thr[piece].push_back(bestq->idx);
          newmode[i] = MODE_INTACT;
          continue;
        }
        if (failure_check(fmodel->kind, in, fp) == MODE_TENSILE) {
          // the tension criterion is met in the disc of i: i chooses the particle that fails
          if (best) chose.push_back(best->idx);
          in.s1avg = -HUGE_VAL;    // i itself: its local (shear) check only
        }
        newmode[i] = failure_check(fmodel->kind, in, fp);
      }
    });
    // a mark is a mark: the set of chosen atoms does not depend on the order
    for (const auto &c : chosen_thr)
      for (int idx : c) chosen[idx] = 1.0;
    if (nlshear)
      for (const auto &c : chosen_shear_thr)
        for (int idx : c) chosen_shear[idx] = 1.0;
    // a ghost chosen here is an atom of another rank (or a periodic image): mark its owner
    comm_chosen = nlshear ? 2 : 1;
    const int save = comm_reverse;
    comm_reverse = comm_chosen;
    reverse_comm_pair(comm, this);
    comm_reverse = save;
    comm_chosen = 0;
    // a rejected candidate that was chosen may fail in tension: its crack stress now, from the same
    // sums as for an evaluated candidate
    for_pieces(nlocal, [&](int from, int to, int piece) {
      for (int i = from; i < to; i++)
        if (rejected[i] && (chosen[i] > 0.0 || newmode[i] == MODE_TENSILE)) crack_stress(i, piece);
    });
  }
  // per atom: the chosen candidates fail in tension if their own stress is above the strength
  // (always so when all particles of the disc may fail: the largest principal value of an average
  // is at most the largest of the averaged ones); shear (and any criterion's local part) for the
  // non-candidates, whose average is below sigma_t; then the failures of the step
  for_pieces(nlocal, [&](int from, int to, int) {
    for (int i = from; i < to; i++) {
      const bool cand = anyhot && candidate[i];
      if (cand && chosen[i] > 0.0) {
        // the chosen particle's own s1 with the pore pressure of a wet face, relative to its strength
        const double s1eff = s1loc[i] + (fluid ? fluid->pore_pressure(i) : 0.0);
        if (nonlocal_chosen_fails(fstr ? s1eff * (1.0 / fstr[i]) : s1eff, fpar[type[i]])) newmode[i] = MODE_TENSILE;
      }
      if (cand && nlshear && chosen_shear[i] > 0.0 && newmode[i] == MODE_INTACT) {
        // the shear ratio of the chosen particle's own effective stress, relative to its strength
        const double pf = fluid ? fluid->pore_pressure(i) : 0.0;
        const double q = FailureNonlocalShear::ratio(s1loc[i] + pf, s3loc[i] + pf, fpar[type[i]]);
        if (nonlocal_shear_chosen_fails(fstr ? q * (1.0 / fstr[i]) : q)) newmode[i] = MODE_SHEAR;
      }
      if (!cand && mode[i] == MODE_INTACT && (amask[i] & failbit)) {
        FailureInput in;
        in.s1 = s1loc[i];
        in.s3 = s3loc[i];
        in.s1avg = s1loc[i];
        in.s3avg = s3loc[i];
        if (fstr) failure_input_scale(in, 1.0 / fstr[i]);
        newmode[i] = failure_check(fmodel->kind, in, fpar[type[i]]);
      }
      if (newmode[i] == MODE_INTACT) continue;
      double s[6];
      // crack normal of a tensile failure from the averaged stress, of a shear failure from its own
      if (newmode[i] == MODE_TENSILE && cand)
        for (int q = 0; q < 6; q++) s[q] = savg[6 * (size_t) i + q];
      else
        for (int q = 0; q < 6; q++) s[q] = atom->dvector[idx_s[q]][i];
      fail_atom(i, newmode[i], s, time);
    }
  });
}

// the instances that update_finish() (pair_sphfrac.cpp) calls
template void PairSPHFrac::nonlocal_failure<2>();
template void PairSPHFrac::nonlocal_failure<3>();
