// Unit tests of the per-pair terms of sphfrac_pair_terms.h against the formulas written out
// directly, and the lane widths of the rate sums against each other.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"    // 4- and 8-lane values of the default target (see sphfrac_simd.h)
#endif
#include "sphfrac_pair_terms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace SPHFRAC_NS;

namespace {
// n random rate records (x, v, V, m) of particles near the origin, 8 spare values at the end
template <int DIM> std::vector<double> random_rate_records(int n, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  using RR = RateRec<DIM>;
  std::vector<double> P((size_t) RR::N * n + 8, 0.0);
  for (int i = 0; i < n; i++) {
    double *p = P.data() + (size_t) RR::N * i;
    for (int d = 0; d < DIM; d++) {
      p[RR::X + d] = 0.01 * u(gen);
      p[RR::V + d] = u(gen);
    }
    p[RR::VOL] = 1e-6 * (1.5 + u(gen));
    p[RR::M] = 2.6e-3 * (1.5 + u(gen));
  }
  return P;
}

// particle 0 against 1 .. n-1: the sums of particle 0 and each j's, with W lanes at a time
template <int DIM, int W> std::vector<double> rate_sums(const std::vector<double> &P, int n, const double *fr)
{
  using AR = AccRec<DIM>;
  using RR = RateRec<DIM>;
  std::vector<double> a((size_t) AR::N * n, 0.0);
  std::vector<int> cj(n + 8, 0);
  for (int k = 0; k < n - 1; k++) cj[k] = k + 1;
  rate_sums_of<DIM, W>(
      P.data(), a.data(), P.data(), a.data(), cj.data(), fr, n - 1, [](int) { return true; }, [](int) {});
  (void) RR::N;
  return a;
}

// the formulas: L_i += V_j (v_j - v_i) g^T, M_i -= V_j (x_i - x_j) g^T, drho_i += m_j (v_i - v_j) . g
// (and j with V_i, m_i)
template <int DIM> std::vector<double> rate_sums_direct(const std::vector<double> &P, int n, const double *fr)
{
  using AR = AccRec<DIM>;
  using RR = RateRec<DIM>;
  std::vector<double> a((size_t) AR::N * n, 0.0);
  const double *pi = P.data();
  for (int j = 1; j < n; j++) {
    const double *pj = P.data() + (size_t) RR::N * j;
    double d[3] = {0, 0, 0}, vji[3] = {0, 0, 0}, g[3] = {0, 0, 0}, vdotg = 0.0;
    for (int c = 0; c < DIM; c++) {
      d[c] = pi[RR::X + c] - pj[RR::X + c];
      vji[c] = pj[RR::V + c] - pi[RR::V + c];
      g[c] = fr[j - 1] * d[c];
      vdotg -= vji[c] * g[c];
    }
    double *ai = a.data(), *aj = a.data() + (size_t) AR::N * j;
    for (int p = 0; p < DIM; p++)
      for (int q = 0; q < DIM; q++) {
        ai[AR::L + DIM * p + q] += pj[RR::VOL] * vji[p] * g[q];
        aj[AR::L + DIM * p + q] += pi[RR::VOL] * vji[p] * g[q];
      }
    for (int k = 0; k < AR::NS; k++) {
      const int r = SymIdx<DIM>::row(k), c = SymIdx<DIM>::col(k);
      ai[AR::M + k] -= pj[RR::VOL] * d[r] * g[c];
      aj[AR::M + k] -= pi[RR::VOL] * d[r] * g[c];
    }
    ai[AR::RHO] += pj[RR::M] * vdotg;
    aj[AR::RHO] += pi[RR::M] * vdotg;
  }
  return a;
}

template <int DIM, int W> void check_rate_sums_agree()
{
  const int n = 41;
  const std::vector<double> P = random_rate_records<DIM>(n, 7 + DIM);
  std::vector<double> fr(n + 8);
  for (int k = 0; k < n; k++) fr[k] = -1e4 * (1.0 + 0.01 * k);
  const std::vector<double> ref = rate_sums_direct<DIM>(P, n, fr.data());
  const std::vector<double> one = rate_sums<DIM, 1>(P, n, fr.data());
  const std::vector<double> got = rate_sums<DIM, W>(P, n, fr.data());
  double scale = 0.0;
  for (double v : ref) scale = std::fmax(scale, std::fabs(v));
  ASSERT_GT(scale, 0.0);
  for (size_t k = 0; k < ref.size(); k++) {
    // the formulas within round-off; the lane widths the same bits (per lane the same operations)
    EXPECT_NEAR(one[k], ref[k], 1e-13 * scale) << "field " << k % AccRec<DIM>::N << " of atom " << k / AccRec<DIM>::N;
    EXPECT_EQ(got[k], one[k]) << W << " lanes, field " << k % AccRec<DIM>::N << " of atom " << k / AccRec<DIM>::N;
  }
}

// correct full's sums of the correction matrix: n particles, each i < n - 4 against the next
// nnb (one of them not intact, V = 0; one pair skipped as cut; the last three particles take no
// sums of their own pairs, as ghosts without newton), W lanes at a time
template <int DIM, int W> std::vector<double> correction_sums(const std::vector<double> &C, int n, const double *fr,
                                                              int nnb)
{
  using CA = CorrAcc<DIM>;
  std::vector<double> a((size_t) CA::N * n, 0.0);
  for (int i = 0; i < n - 4; i++) {
    if (C[(size_t) CorrRec::N * i + CorrRec::VOL] == 0.0) continue;    // not intact: no sums (the caller's test)
    std::vector<int> cj(nnb + 8, 0);
    int m = 0;
    for (int j = i + 1; j < n && m < nnb; j++) cj[m++] = j;
    CorrectionSums<DIM, W>::of(
        C.data(), a.data(), i, cj.data(), fr + i, m, [n](int j) { return j < n - 3; },
        [](int k) { return k == 2; }, [](int) {});
  }
  return a;
}
// the formula, M_i -= V_j (x_i - x_j) g^T and M_j -= V_i (x_i - x_j) g^T (symmetric part), over
// the same pairs
template <int DIM> std::vector<double> correction_sums_direct(const std::vector<double> &C, int n, const double *fr,
                                                              int nnb)
{
  using CA = CorrAcc<DIM>;
  std::vector<double> a((size_t) CA::N * n, 0.0);
  for (int i = 0; i < n - 4; i++) {
    const double *ci = C.data() + (size_t) CorrRec::N * i;
    if (ci[CorrRec::VOL] == 0.0) continue;
    for (int j = i + 1, k = 0; j < n && k < nnb; j++, k++) {
      const double *cjr = C.data() + (size_t) CorrRec::N * j;
      if (cjr[CorrRec::VOL] == 0.0 || k == 2) continue;
      double d[3] = {0, 0, 0}, g[3] = {0, 0, 0};
      for (int c = 0; c < DIM; c++) {
        d[c] = ci[CorrRec::X + c] - cjr[CorrRec::X + c];
        g[c] = fr[i + k] * d[c];
      }
      for (int q = 0; q < AccRec<DIM>::NS; q++) {
        const int r = SymIdx<DIM>::row(q), c = SymIdx<DIM>::col(q);
        a[(size_t) CA::N * i + CA::M + q] -= cjr[CorrRec::VOL] * d[r] * g[c];
        if (j < n - 3) a[(size_t) CA::N * j + CA::M + q] -= ci[CorrRec::VOL] * d[r] * g[c];
      }
    }
  }
  return a;
}

template <int DIM, int W> void check_correction_sums_agree()
{
  const int n = 40, nnb = 12;
  std::mt19937 gen(11 + DIM);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> C((size_t) CorrRec::N * n + 8, 0.0);
  for (int i = 0; i < n; i++) {
    double *c = C.data() + (size_t) CorrRec::N * i;
    for (int d = 0; d < 3; d++) c[CorrRec::X + d] = (d < DIM) ? 0.01 * u(gen) : 0.0;
    c[CorrRec::VOL] = (i == 5) ? 0.0 : 1e-6 * (1.5 + u(gen));    // particle 5 not intact
  }
  std::vector<double> fr(n + nnb + 8);
  for (size_t k = 0; k < fr.size(); k++) fr[k] = -1e4 * (1.0 + 0.01 * k);
  const std::vector<double> ref = correction_sums_direct<DIM>(C, n, fr.data(), nnb);
  const std::vector<double> one = correction_sums<DIM, 1>(C, n, fr.data(), nnb);
  const std::vector<double> got = correction_sums<DIM, W>(C, n, fr.data(), nnb);
  double scale = 0.0;
  for (double v : ref) scale = std::fmax(scale, std::fabs(v));
  ASSERT_GT(scale, 0.0);
  for (size_t k = 0; k < ref.size(); k++) {
    const int field = k % CorrAcc<DIM>::N, atom = k / CorrAcc<DIM>::N;
    EXPECT_NEAR(one[k], ref[k], 1e-13 * scale) << "field " << field << " of atom " << atom;
    // the padding stays 0; the lane widths give the same bits (per lane the same operations)
    if (field >= AccRec<DIM>::NS) EXPECT_EQ(got[k], 0.0) << W << " lanes, padding of atom " << atom;
    EXPECT_EQ(got[k], one[k]) << W << " lanes, field " << field << " of atom " << atom;
  }
}
// two force records of layout FR with random entries and masses mi, mj
template <class FR>
void random_force_records(std::mt19937 &gen, double *pi, double *pj, double mi, double mj)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < FR::N; k++) {
    pi[k] = u(gen);
    pj[k] = u(gen);
  }
  pi[FR::M] = mi;
  pj[FR::M] = mj;
}
}    // namespace

TEST(PairTerms, CorrectionSumsFollowTheFormula)
{
  check_correction_sums_agree<2, 1>();
  check_correction_sums_agree<3, 1>();
#if defined(__GNUC__) || defined(__clang__)
  check_correction_sums_agree<2, 4>();
  check_correction_sums_agree<3, 4>();
#endif
}

// correct full: F_ij = m_i m_j ((T_i + T_j) . g + (f(w) (R_i + R_j) - Pi 1) . g) with the general
// T of each record (by columns), written out, against pair_force
TEST(PairTerms, FullCorrectionForceTermFollowsTheFormula)
{
  std::mt19937 gen(5);
  using FR = ForceRec<3, 1>;
  double pi[FR::N], pj[FR::N];
  random_force_records<FR>(gen, pi, pj, 2.0, 3.0);
  const ForceSide<3, 1> side(pi);
  const PairVec<3> g = vec_load<3>(pi + FR::X) - vec_load<3>(pj + FR::X);
  const double fw = 0.7, pv = 0.3;
  const PairVec<3> f = pair_force<3, 1>(side, pj, g, true, fw, pv);
  const int idx[3][3] = {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}};
  for (int a = 0; a < 3; a++) {
    double sum = 0.0;
    for (int c = 0; c < 3; c++) {
      const int k = idx[a][c];
      // T[a][c] lies at A + 3 c + a (by columns)
      const double t = pi[FR::A + 3 * c + a] + pj[FR::A + 3 * c + a] + fw * (pi[FR::R + k] + pj[FR::R + k]) -
          (a == c ? pv : 0.0);
      sum += t * g[c];
    }
    EXPECT_NEAR(f[a], 6.0 * sum, 1e-14 * 6.0 * 20.0) << "component " << a;
  }
  // 2D: T 2 x 2 by columns
  using F2 = ForceRec<2, 1>;
  double qi[F2::N], qj[F2::N];
  random_force_records<F2>(gen, qi, qj, 1.5, 0.5);
  const ForceSide<2, 1> side2(qi);
  const PairVec<2> g2 = vec_load<2>(qi + F2::X) - vec_load<2>(qj + F2::X);
  const PairVec<2> f2 = pair_force<2, 1>(side2, qj, g2, false, 0.0, pv);
  for (int a = 0; a < 2; a++) {
    double sum = 0.0;
    for (int c = 0; c < 2; c++)
      sum += (qi[F2::A + 2 * c + a] + qj[F2::A + 2 * c + a] - (a == c ? pv : 0.0)) * g2[c];
    EXPECT_NEAR(f2[a], 0.75 * sum, 1e-14 * 10.0) << "2D component " << a;
  }
}

TEST(PairTerms, RateSumsFollowTheFormulas2D)
{
  check_rate_sums_agree<2, 1>();
  check_rate_sums_agree<2, 2>();
#if defined(__GNUC__) || defined(__clang__)
  check_rate_sums_agree<2, 4>();
#endif
}

TEST(PairTerms, RateSumsFollowTheFormulas3D)
{
  check_rate_sums_agree<3, 1>();
  check_rate_sums_agree<3, 2>();
#if defined(__GNUC__) || defined(__clang__)
  check_rate_sums_agree<3, 4>();
  check_rate_sums_agree<3, 8>();
#endif
}

// F_ij = m_i m_j (A_i + A_j + f(w) (R_i + R_j) - Pi 1) . g, written out, against pair_force
TEST(PairTerms, ForceTermFollowsTheFormula)
{
  std::mt19937 gen(3);
  using FR = ForceRec<3, 0>;
  double pi[FR::N], pj[FR::N];
  random_force_records<FR>(gen, pi, pj, 2.0, 3.0);
  const ForceSide<3, 0> side(pi);
  const PairVec<3> g = vec_load<3>(pi + FR::X) - vec_load<3>(pj + FR::X);
  const double fw = 0.7, pv = 0.3;
  const PairVec<3> f = pair_force<3, 0>(side, pj, g, true, fw, pv);
  // the symmetric tensor (layout xx yy zz xy xz yz) as a matrix
  const int idx[3][3] = {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}};
  for (int a = 0; a < 3; a++) {
    double sum = 0.0;
    for (int c = 0; c < 3; c++) {
      const int k = idx[a][c];
      const double t = pi[FR::A + k] + pj[FR::A + k] + fw * (pi[FR::R + k] + pj[FR::R + k]) - (a == c ? pv : 0.0);
      sum += t * g[c];
    }
    EXPECT_NEAR(f[a], 6.0 * sum, 1e-14 * 6.0 * 10.0) << "component " << a;
  }
  // without the artificial stress the weight is not used
  const PairVec<3> f0 = pair_force<3, 0>(side, pj, g, false, 1e300, pv);
  EXPECT_TRUE(std::isfinite(f0[0]) && std::isfinite(f0[1]) && std::isfinite(f0[2]));
}

TEST(PairTerms, BondingRuleAndArtificialStressWeight)
{
  EXPECT_TRUE(pair_bonded(true, true, false));
  EXPECT_FALSE(pair_bonded(false, true, false));
  EXPECT_FALSE(pair_bonded(true, false, false));
  EXPECT_FALSE(pair_bonded(true, true, true));
  double fw = -1.0;
  EXPECT_FALSE(artificial_stress_weight(0.5, 0.5, 2.0, true, 4.0, fw));    // at the spacing: none
  EXPECT_TRUE(artificial_stress_weight(0.6, 0.5, 2.0, true, 4.0, fw));
  EXPECT_DOUBLE_EQ(fw, std::pow(1.2, 4.0));
  EXPECT_TRUE(artificial_stress_weight(0.6, 0.5, 2.0, false, 3.0, fw));
  EXPECT_DOUBLE_EQ(fw, std::pow(1.2, 3.0));
}
