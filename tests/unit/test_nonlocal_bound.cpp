// Unit tests of the exact rejection of non-local candidates (sphfrac_nonlocal_bound.h): on random
// particle sets binned like the pair style's cells, the bound never rejects a candidate whose disc
// average (computed as pair_sphfrac_nonlocal.cpp computes it) reaches the threshold, also at the
// threshold itself and for a uniform stress (where only the round-off margin keeps it exact); it
// rejects most candidates well below the threshold; the same for the bound over the box of a cell
// and the bounds with the tensile cells summed over their particles (for a point and for a box);
// and the nonlocal/gmts gate.
#include "sphfrac_failure_models.h"
#include "sphfrac_nonlocal_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace SPHFRAC_NS;

namespace {

struct Particle {
  double x[3], m, rho, s[6], s1, pf;
};

// particles in the box [0, L]^dim binned into cells of size h, their records
struct Binned {
  int dim, nb[3];
  double h;
  std::vector<Particle> p;
  std::vector<std::vector<int>> members;
  std::vector<NonlocalCellRecord> rec;

  int cell_of(const double x[3], int d) const
  {
    int c = (int) (x[d] / h);
    return c < 0 ? 0 : (c >= nb[d] ? nb[d] - 1 : c);
  }

  void build(double L)
  {
    for (int d = 0; d < 3; d++) nb[d] = (d < dim) ? (int) std::floor(L / h) + 1 : 1;
    members.assign((size_t) nb[0] * nb[1] * nb[2], {});
    for (int j = 0; j < (int) p.size(); j++) {
      int b = 0;
      for (int d = dim - 1; d >= 0; d--) b = b * nb[d] + cell_of(p[j].x, d);
      members[b].push_back(j);
    }
    rec.assign(members.size(), NonlocalCellRecord());
    for (size_t b = 0; b < members.size(); b++) {
      nonlocal_record_clear(rec[b]);
      for (int j : members[b]) nonlocal_record_add(rec[b], p[j].x, p[j].m / p[j].rho, p[j].s1, p[j].pf, p[j].s);
    }
  }

  // the cells of the stencil about xi (all cells within R, as the pair style's stencil)
  std::vector<int> stencil(const double xi[3], double R) const
  {
    std::vector<int> out;
    int c[3], sp = (int) std::ceil(R / h);
    for (int d = 0; d < 3; d++) c[d] = (d < dim) ? cell_of(xi, d) : 0;
    for (int cz = (dim == 3 ? std::max(0, c[2] - sp) : 0); cz <= (dim == 3 ? std::min(nb[2] - 1, c[2] + sp) : 0); cz++)
      for (int cy = std::max(0, c[1] - sp); cy <= std::min(nb[1] - 1, c[1] + sp); cy++)
        for (int cx = std::max(0, c[0] - sp); cx <= std::min(nb[0] - 1, c[0] + sp); cx++)
          out.push_back((cz * nb[1] + cy) * nb[0] + cx);
    return out;
  }

  // the disc average's largest principal value plus the largest pore pressure, with the arithmetic
  // of pair_sphfrac_nonlocal.cpp (cells in stencil order, particles in index order)
  double average_s1(const double xi[3], double R) const
  {
    const double R2 = R * R;
    double sum[6] = {0, 0, 0, 0, 0, 0}, wsum = 0.0, pore = 0.0;
    for (int b : stencil(xi, R))
      for (int j : members[b]) {
        const Particle &q = p[j];
        const double dx = xi[0] - q.x[0], dy = xi[1] - q.x[1], dz = (dim == 3) ? xi[2] - q.x[2] : 0.0;
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (r2 >= R2) continue;
        const double wv = nonlocal_weight(r2, R2) * q.m / q.rho;
        wsum += wv;
        for (int k = 0; k < 6; k++) sum[k] += wv * q.s[k];
        if (q.pf > pore) pore = q.pf;
      }
    double a[6];
    for (int k = 0; k < 6; k++) a[k] = sum[k] / wsum;
    if (pore > 0.0)
      for (int k = 0; k < 3; k++) a[k] += pore;
    double s1, s3;
    principal_extremes(a, dim == 3 ? SOLID_3D : PLANE_STRAIN, s1, s3);
    return s1;
  }

  double scale() const
  {
    double sc = 0.0;
    for (const NonlocalCellRecord &r : rec)
      if (r.n > 0 && !(r.sabs <= sc)) sc = r.sabs;
    return sc;
  }

  // the bound with the cells that reach the level summed over their particles (as the pair style's
  // second stage); box: the bound for every point of the cell box of xi instead
  bool below_refined(const double xi[3], double R, double threshold) const
  {
    const std::vector<int> cells = stencil(xi, R);
    const double R2 = R * R;
    auto runs = [&](auto f) {
      for (int b : cells) f(rec.data() + b, 1);
    };
    auto exact = [&](const NonlocalCellRecord &r, double level, double &sum, double &mag) {
      for (int j : members[&r - rec.data()]) {
        const Particle &q = p[j];
        const double dx = xi[0] - q.x[0], dy = xi[1] - q.x[1], dz = (dim == 3) ? xi[2] - q.x[2] : 0.0;
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (r2 >= R2) continue;
        const double t = nonlocal_weight(r2, R2) * q.m / q.rho * (q.s1 - level);
        sum += t;
        mag += std::fabs(t);
      }
      return true;
    };
    return nonlocal_average_below(runs, xi, xi, R2, threshold, scale(), dim, exact);
  }

  bool below_box(const double xi[3], double R, double threshold, bool refined = false) const
  {
    int b = 0;
    for (int d = dim - 1; d >= 0; d--) b = b * nb[d] + cell_of(xi, d);
    const std::vector<int> cells = stencil(xi, R);
    auto runs = [&](auto f) {
      for (int c : cells) f(rec.data() + c, 1);
    };
    const NonlocalCellRecord &own = rec[b];
    if (!refined) return nonlocal_average_below(runs, own.lo, own.hi, R * R, threshold, scale(), dim);
    auto exact = [&](const NonlocalCellRecord &r, double level, double &sum, double &mag) {
      bool ok = true;
      for (int j : members[&r - rec.data()])
        ok &= nonlocal_particle_term(p[j].x, p[j].m / p[j].rho, p[j].s1, own.lo, own.hi, 1.0 / (R * R), level, dim,
                                     sum, mag);
      if (!ok) sum = NAN;
      return true;
    };
    return nonlocal_average_below(runs, own.lo, own.hi, R * R, threshold, scale(), dim, exact);
  }

  bool below(const double xi[3], double R, double threshold) const
  {
    const std::vector<int> cells = stencil(xi, R);
    return nonlocal_average_below(rec.data(), cells.data(), (int) cells.size(), xi, R * R, threshold, scale(), dim);
  }
};

// a lattice (jittered or not) of spacing dx in [0, L]^dim; stress base + amp * random, a hot spot of
// extra tension, pore pressure on some particles if wet
Binned make_set(std::mt19937_64 &rng, int dim, double L, double dx, double R, double jitter, const double base[6],
                double amp, bool hotspot, bool wet)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  Binned b;
  b.dim = dim;
  b.h = 0.5 * R;
  const int n = (int) std::floor(L / dx);
  const double hx = u01(rng) * L, hy = u01(rng) * L, hz = u01(rng) * L;
  for (int k = 0; k < (dim == 3 ? n : 1); k++)
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        Particle q;
        q.x[0] = (i + 0.5 + jitter * u(rng)) * dx;
        q.x[1] = (j + 0.5 + jitter * u(rng)) * dx;
        q.x[2] = (dim == 3) ? (k + 0.5 + jitter * u(rng)) * dx : 0.0;
        q.m = 2700.0 * std::pow(dx, dim) * (1.0 + 0.1 * u(rng));
        q.rho = 2700.0 * (1.0 + 0.01 * u(rng));
        for (int c = 0; c < 6; c++) q.s[c] = base[c] + amp * u(rng);
        if (dim == 2) q.s[4] = q.s[5] = 0.0;
        if (hotspot) {
          const double d2 = (q.x[0] - hx) * (q.x[0] - hx) + (q.x[1] - hy) * (q.x[1] - hy) +
              (dim == 3 ? (q.x[2] - hz) * (q.x[2] - hz) : 0.0);
          // a tip-like concentration: tension along y growing like r^-1/2 towards the spot
          q.s[1] += 3e5 * std::sqrt(R / (std::sqrt(d2) + 0.05 * R));
        }
        q.pf = (wet && u01(rng) < 0.05) ? 2e5 * u01(rng) : 0.0;
        double s3;
        principal_extremes(q.s, dim == 3 ? SOLID_3D : PLANE_STRAIN, q.s1, s3);
        b.p.push_back(q);
      }
  b.build(L);
  return b;
}

// over random sets and candidates: never a rejection at or above the exact average; the share
// of candidates rejected at a threshold 'gap' above the average
void check_random(int dim, int nsets, int ncand, bool wet, double gap, double &rejected_share,
                  double &refined_gain)
{
  std::mt19937_64 rng(12345 + dim + (wet ? 7 : 0));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double dx = 0.01, R = (dim == 3 ? 4.2 : 7.3) * dx, L = (dim == 3 ? 16 : 30) * dx;
  long tried = 0, rejected = 0, near_rejected = 0, refined_rejected = 0, box_rejected = 0, box_refined_rejected = 0;
  for (int set = 0; set < nsets; set++) {
    const double base[6] = {8e5 * (u01(rng) - 0.3), 8e5 * (u01(rng) - 0.3), 3e5 * (u01(rng) - 0.5),
                            3e5 * (u01(rng) - 0.5), 2e5 * (u01(rng) - 0.5), 2e5 * (u01(rng) - 0.5)};
    const double amp = (set % 3 == 0) ? 0.0 : 2e5 * u01(rng);    // every third set: uniform stress
    const Binned b = make_set(rng, dim, L, dx, R, (set % 2) ? 0.45 : 0.0, base, amp, set % 3 != 0, wet);
    for (int c = 0; c < ncand; c++) {
      const Particle &q = b.p[(size_t) (u01(rng) * b.p.size()) % b.p.size()];
      const double s1avg = b.average_s1(q.x, R);
      ASSERT_TRUE(std::isfinite(s1avg));
      // at the average (triggered) and one ulp on either side of it
      EXPECT_FALSE(b.below(q.x, R, s1avg)) << "dim " << dim << " set " << set << " s1avg " << s1avg;
      EXPECT_FALSE(b.below(q.x, R, std::nextafter(s1avg, -HUGE_VAL)));
      EXPECT_FALSE(b.below(q.x, R, s1avg - 1e-6 * std::fabs(s1avg)));
      EXPECT_FALSE(b.below_refined(q.x, R, s1avg));
      EXPECT_FALSE(b.below_refined(q.x, R, std::nextafter(s1avg, -HUGE_VAL)));
      // the box of the candidate's cell: a bound for all its points, so at most as many rejections
      EXPECT_FALSE(b.below_box(q.x, R, s1avg));
      EXPECT_FALSE(b.below_box(q.x, R, s1avg, true));
      // any threshold the bound rejects is above the average; the refined and the box bound
      // are tighter and looser
      for (double t : {s1avg + 1.0, s1avg * 1.05 + 1e3, s1avg + gap}) {
        if (b.below(q.x, R, t)) {
          EXPECT_LT(s1avg, t);
          EXPECT_TRUE(b.below_refined(q.x, R, t));
        }
        if (b.below_box(q.x, R, t)) {
          EXPECT_TRUE(b.below(q.x, R, t));
          EXPECT_TRUE(b.below_box(q.x, R, t, true));
        }
        if (b.below_box(q.x, R, t, true)) EXPECT_LT(s1avg, t);
        if (b.below_refined(q.x, R, t)) EXPECT_LT(s1avg, t);
      }
      tried++;
      if (b.below(q.x, R, s1avg + gap)) rejected++;
      // closer to the threshold, where the two differ
      if (b.below(q.x, R, s1avg + 0.1 * gap)) near_rejected++;
      if (b.below_box(q.x, R, s1avg + 0.3 * gap)) box_rejected++;
      if (b.below_box(q.x, R, s1avg + 0.3 * gap, true)) box_refined_rejected++;
      if (b.below_refined(q.x, R, s1avg + 0.1 * gap)) refined_rejected++;
    }
  }
  rejected_share = (double) rejected / tried;
  // the refined bound's gain at a tenth of the gap: its share over the plain bound's
  refined_gain = (double) refined_rejected / (near_rejected > 0 ? near_rejected : 1);
  // the box bound rejects some, its refined form more
  EXPECT_GT(box_refined_rejected, box_rejected);
  EXPECT_GT(box_refined_rejected, 0);
}

}    // namespace

TEST(NonlocalBound, NeverRejectsAnAverageAtTheThreshold2D)
{
  double share, refined;
  check_random(2, 30, 40, false, 5e5, share, refined);
  // and it does reject: most candidates half a MPa below the threshold
  EXPECT_GT(share, 0.5);
  EXPECT_GT(refined, 1.2);
}

TEST(NonlocalBound, NeverRejectsAnAverageAtTheThreshold3D)
{
  double share, refined;
  check_random(3, 12, 30, false, 5e5, share, refined);
  EXPECT_GT(share, 0.3);
  EXPECT_GT(refined, 1.2);
}

TEST(NonlocalBound, PorePressureIsBounded)
{
  double share, refined;
  check_random(2, 15, 40, true, 6e5, share, refined);
  EXPECT_GT(share, 0.3);
  EXPECT_GE(refined, 1.0);
}

TEST(NonlocalBound, UniformStressIsDecidedByTheMargin)
{
  // one stress everywhere: the average is that stress up to round-off, every cell term is zero
  // up to round-off; the bound must not reject at the computed average (either rounding side)
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int dim = 2; dim <= 3; dim++)
    for (int k = 0; k < 40; k++) {
      const double base[6] = {1e6 * u(rng), 1e6 * u(rng), 1e6 * u(rng), 1e6 * u(rng), 1e6 * u(rng), 1e6 * u(rng)};
      const double R = (dim == 3 ? 3.1 : 5.3) * 0.01;
      const Binned b = make_set(rng, dim, (dim == 3 ? 10 : 20) * 0.01, 0.01, R, 0.3, base, 0.0, false, false);
      for (int c = 0; c < 10; c++) {
        const Particle &q = b.p[(size_t) ((0.5 + 0.5 * u(rng)) * b.p.size()) % b.p.size()];
        const double s1avg = b.average_s1(q.x, R);
        EXPECT_FALSE(b.below(q.x, R, s1avg));
        EXPECT_FALSE(b.below(q.x, R, q.s1));
        EXPECT_FALSE(b.below(q.x, R, std::nextafter(std::fmax(s1avg, q.s1), HUGE_VAL)));
        EXPECT_FALSE(b.below_refined(q.x, R, s1avg));
        EXPECT_FALSE(b.below_refined(q.x, R, q.s1));
        // far above: rejected
        EXPECT_TRUE(b.below(q.x, R, s1avg + 1e3));
      }
    }
}

TEST(NonlocalBound, OneHotParticleFarOffIsRejectedNearOneIsNot)
{
  // a plate at 0.2 MPa with one particle at 3 MPa: a candidate at ~R from it is rejected at
  // sigma_t = 1 MPa, the hot particle itself is not (its own weight is 1)
  const double base[6] = {0, 2e5, 0, 0, 0, 0};
  std::mt19937_64 rng(5);
  Binned b = make_set(rng, 2, 0.3, 0.01, 0.073, 0.0, base, 0.0, false, false);
  const int hot = 15 * 30 + 15;
  b.p[hot].s[1] = 3e6;
  b.p[hot].s1 = 3e6;
  b.build(0.3);
  const double R = 0.073;
  EXPECT_TRUE(b.below(b.p[hot + 6].x, R, 1e6));
  EXPECT_LT(b.average_s1(b.p[hot + 6].x, R), 1e6);
  EXPECT_GE(b.average_s1(b.p[hot].x, R), 0.0);
  if (b.average_s1(b.p[hot].x, R) >= 1e6) EXPECT_FALSE(b.below(b.p[hot].x, R, 1e6));
}

TEST(NonlocalBound, TightBoxesUseTheNearWeightForTensionAndTheFarWeightForCompression)
{
  // isotropic stresses (the largest principal value of the average is the mean of the particles'
  // own) and cells whose volume sits at one corner of their box: a tensile cell A holding the
  // candidate (its volume at the box's nearest point, weight 1), a compressed cell B (its volume at
  // the box's farthest point), a compressed cell D reaching beyond R (at most 0).  The bound is
  // then tight: not rejected at the exact average, rejected 1e-5 of the stress scale above it.
  for (int dim = 2; dim <= 3; dim++) {
    Binned b;
    b.dim = dim;
    b.h = 0.5;
    const double R = 1.0, v = 1e-2, tiny = 1e-12;
    auto add = [&](double x, double y, double vol, double sig) {
      Particle q;
      q.x[0] = x;
      q.x[1] = y;
      q.x[2] = (dim == 3) ? 1.01 : 0.0;
      q.rho = 2700.0;
      q.m = vol * q.rho;
      for (int k = 0; k < 3; k++) q.s[k] = sig;
      q.s[3] = q.s[4] = q.s[5] = 0.0;
      q.s1 = sig;
      q.pf = 0.0;
      b.p.push_back(q);
    };
    add(1.01, 1.01, v, 2e6);           // A: the candidate
    add(1.49, 1.49, tiny * v, 2e6);    // A: spans the box
    add(1.51, 1.01, tiny * v, -1e6);   // B: near corner
    add(1.70, 1.05, 3.0 * v, -1e6);    // B: the volume, far corner
    add(1.01, 1.51, 2.0 * v, -1e6);    // D: inside R
    add(1.01, 2.40, v, -1e6);          // D: beyond R
    b.build(3.0);
    const double *xc = b.p[0].x;
    const double s1avg = b.average_s1(xc, R);
    EXPECT_GT(s1avg, 0.0);
    EXPECT_FALSE(b.below(xc, R, s1avg)) << "dim " << dim;
    EXPECT_FALSE(b.below(xc, R, s1avg - 1e-6 * std::fabs(s1avg)));
    EXPECT_TRUE(b.below(xc, R, s1avg + 1e-5 * 2e6)) << "dim " << dim;
    EXPECT_FALSE(b.below_refined(xc, R, s1avg));
    EXPECT_TRUE(b.below_refined(xc, R, s1avg + 1e-5 * 2e6));
  }
}

TEST(NonlocalBound, NaNIsNotRejected)
{
  const double base[6] = {1e5, 1e5, 0, 0, 0, 0};
  std::mt19937_64 rng(6);
  Binned b = make_set(rng, 2, 0.2, 0.01, 0.05, 0.0, base, 0.0, false, false);
  b.p[10 * 20 + 10].s[0] = NAN;
  b.p[10 * 20 + 10].s1 = NAN;
  b.build(0.2);
  EXPECT_FALSE(b.below(b.p[10 * 20 + 11].x, 0.05, 1e6));
  // far from it: still rejected
  EXPECT_TRUE(b.below(b.p[2 * 20 + 2].x, 0.05, 1e6));
}

TEST(NonlocalBound, GmtsGateMatchesTheGatedValue)
{
  // gmts_gate_below(s1) must imply: no window maximum amax gives gmts_gated_value(...) * inv_f at
  // or above sigma_t (the code's arithmetic, failure_input_scale)
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  long below = 0, n = 0;
  for (int k = 0; k < 20000; k++) {
    const double sigt = 1e6 * (0.5 + u01(rng));
    const bool scaled = (k % 2) == 1;
    const double f = scaled ? 0.5 + u01(rng) : 1.0;
    const double sigt_f = scaled ? sigt * f : sigt, inv_f = scaled ? 1.0 / f : 1.0;
    // s1 near the strength, with exact neighbours of the boundary
    double s1 = sigt_f * (0.9 + 0.2 * u01(rng));
    if (k % 5 == 0) s1 = sigt_f;
    if (k % 5 == 1) s1 = std::nextafter(sigt_f, -HUGE_VAL);
    if (k % 5 == 2) s1 = std::nextafter(sigt_f, HUGE_VAL);
    if (!gmts_gate_below(s1, sigt_f, inv_f, scaled, sigt)) continue;
    below++;
    for (double amax : {-HUGE_VAL, 0.0, s1, 2.0 * sigt_f, HUGE_VAL, (double) NAN}) {
      double v = gmts_gated_value(amax, s1, sigt_f);
      if (scaled) v *= inv_f;
      EXPECT_LT(v, sigt) << "s1 " << s1 << " f " << f;
      n++;
    }
  }
  EXPECT_GT(below, 5000);
  EXPECT_FALSE(gmts_gate_below(NAN, 1e6, 1.0, false, 1e6));
  EXPECT_FALSE(gmts_gate_below(1e6, 1e6, 1.0, false, 1e6));
  EXPECT_TRUE(gmts_gate_below(std::nextafter(1e6, 0.0), 1e6, 1.0, false, 1e6));
}
