// Unit tests of the failure sub-models of pair sphfrac (sphfrac_failure.h): registry, parameter
// struct, non-local weight and its calibration against the mode-I singular field, G_f conversion,
// crack normals, the pair-crosses-crack test, the intact bound of the Mohr-Coulomb check.
#include "sphfrac_failure_models.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace SPHFRAC_NS;

namespace {
// the coefficients of criterion name as pair_coeff gives them (positional values, then keywords),
// derived for a 2D plane-stress material E = 17 GPa, nu = 0.2
FailureParams params_of(const char *name, const std::vector<double> &pos, const std::vector<std::string> &kw = {})
{
  const FailureModel *m = find_failure_model(name);
  EXPECT_NE(m, nullptr) << name;
  std::vector<std::string> texts;
  for (double v : pos) texts.push_back(std::to_string(v));
  std::vector<const char *> ppos, pkw;
  for (const std::string &t : texts) ppos.push_back(t.c_str());
  for (const std::string &t : kw) pkw.push_back(t.c_str());
  FailureParams p;
  const std::string bad = failure_read_coeffs(
      *m, ppos, pkw, "prefailed", [](const char *t) { return std::strtod(t, nullptr); },
      [](double v) { return std::to_string(v); }, p);
  EXPECT_EQ(bad, "");
  m->derive(p, FailureMaterial{17e9, 0.2, PLANE_STRESS, 2});
  return p;
}

FailureParams mc_params(double sigt, double coh, double phi_deg)
{
  return params_of("mohr/coulomb", {sigt, coh, phi_deg});
}

// the message of failure_read_coeffs for the values as given ("" = accepted)
std::string read_error(const char *name, const std::vector<const char *> &pos, const std::vector<const char *> &kw = {})
{
  FailureParams p;
  return failure_read_coeffs(
      *find_failure_model(name), pos, kw, "prefailed", [](const char *t) { return std::strtod(t, nullptr); },
      [](double v) {
        char b[32];
        snprintf(b, sizeof(b), "%g", v);
        return std::string(b);
      },
      p);
}

// Mohr-Coulomb coefficients with phi in radians (as stored), derived
FailureParams mc_raw(double sigt, double coh, double phi)
{
  FailureParams p;
  p.model = find_failure_model("mohr/coulomb");
  p.coeff[FailureMohrCoulomb::SIGT] = sigt;
  p.coeff[FailureMohrCoulomb::COH] = coh;
  p.coeff[FailureMohrCoulomb::PHI] = phi;
  p.model->derive(p, FailureMaterial{17e9, 0.2, PLANE_STRESS, 2});
  return p;
}

int mc_kind()
{
  return find_failure_model("mohr/coulomb")->kind;
}
}    // namespace

TEST(FailureRegistry, KnowsItsModels)
{
  const FailureModel *mc = find_failure_model("mohr/coulomb");
  const FailureModel *nl = find_failure_model("nonlocal");
  const FailureModel *hb = find_failure_model("hoek/brown");
  ASSERT_NE(mc, nullptr);
  ASSERT_NE(nl, nullptr);
  ASSERT_NE(hb, nullptr);
  EXPECT_EQ(find_failure_model("griffith"), nullptr);
  EXPECT_EQ(find_failure_model(""), nullptr);
  EXPECT_FALSE(mc->nonlocal);
  EXPECT_TRUE(nl->nonlocal);
  EXPECT_FALSE(hb->nonlocal);
  // restart files of the first two keep their layout: sigma_t c phi [KIc Gf]
  EXPECT_EQ(mc->ncoeff, 3);
  EXPECT_EQ(nl->ncoeff, 5);
  EXPECT_EQ(hb->ncoeff, 3);
  EXPECT_EQ(failure_usage(*mc), "sigma_t c phi");
  EXPECT_EQ(failure_usage(*nl), "sigma_t c phi [KIc value | Gf value]");
  EXPECT_EQ(failure_usage(*hb), "m s sigma_ci");
  EXPECT_EQ(failure_positional_count(*nl), 3);
  int n;
  const FailureModel *all = failure_models(n);
  for (int k = 0; k < n; k++) {
    EXPECT_LE(all[k].ncoeff, FAILURE_MAXCOEFF) << all[k].name;
    EXPECT_EQ(all[k].kind, k) << all[k].name;
  }
  // the list of the messages: every name, in registry order (the default first)
  std::string names;
  for (int k = 0; k < n; k++) names += (k ? ", " : "") + std::string(all[k].name);
  EXPECT_EQ(failure_model_names(), names);
  EXPECT_EQ(names.rfind("mohr/coulomb, nonlocal, hoek/brown", 0), 0u) << names;
}

TEST(FailureRegistry, CoefficientsReadByTheTable)
{
  // positional values scaled (phi in degrees -> radians), keyword ones 0 unless given
  const FailureParams nl = params_of("nonlocal", {1e6, 3e6, 30.0}, {"Gf", "5"});
  EXPECT_EQ(nl.model, find_failure_model("nonlocal"));
  EXPECT_EQ(nl.coeff[FailureNonlocal::SIGT], 1e6);
  EXPECT_EQ(nl.coeff[FailureNonlocal::COH], 3e6);
  EXPECT_EQ(nl.coeff[FailureNonlocal::PHI], 30.0 * (SPHFRAC_PI / 180.0));
  EXPECT_EQ(nl.coeff[FailureNonlocal::KIC], 0.0);
  EXPECT_EQ(nl.coeff[FailureNonlocal::GF], 5.0);
  // derived: K_Ic from G_f (plane stress: sqrt(G_f E)), the radius from it
  EXPECT_NEAR(nl.radius, nonlocal_radius(std::sqrt(5.0 * 17e9), 1e6, 2), 1e-15);
  EXPECT_EQ(nl.sigt, 1e6);
  // ranges, each message naming the coefficient and what is allowed
  EXPECT_EQ(read_error("mohr/coulomb", {"1e6", "3e6", "30"}), "");
  EXPECT_EQ(read_error("mohr/coulomb", {"0", "3e6", "30"}), "sigma_t = 0 must be > 0");
  EXPECT_EQ(read_error("mohr/coulomb", {"1e6", "-3", "30"}), "cohesion c = -3 must be > 0");
  EXPECT_EQ(read_error("mohr/coulomb", {"1e6", "3e6", "90"}), "phi = 90 degrees must lie in [0, 90)");
  EXPECT_EQ(read_error("mohr/coulomb", {"1e6", "3e6", "0"}), "");
  EXPECT_EQ(read_error("nonlocal", {"1e6", "3e6", "30"}, {"KIc", "-1"}), "KIc = -1 must be > 0");
  EXPECT_EQ(read_error("nonlocal", {"1e6", "3e6", "30"}, {"KIc"}), "KIc needs a value");
  EXPECT_EQ(read_error("nonlocal", {"1e6", "3e6", "30"}, {"KIc", "3e5", "Gf", "5"}), "give either KIc or Gf, once");
  EXPECT_EQ(read_error("nonlocal", {"1e6", "3e6", "30"}, {"Gf", "5", "Gf", "6"}), "give either KIc or Gf, once");
  // a keyword of another criterion, and one of none
  EXPECT_EQ(read_error("mohr/coulomb", {"1e6", "3e6", "30"}, {"KIc", "3e5"}),
            "pair_coeff gives KIc, which failure mohr/coulomb does not use; select 'failure nonlocal' or remove it");
  EXPECT_EQ(read_error("nonlocal", {"1e6", "3e6", "30"}, {"broken"}),
            "unknown argument 'broken', allowed: KIc value, Gf value, prefailed");
  EXPECT_EQ(read_error("mohr/coulomb", {"1e6", "3e6", "30"}, {"broken"}), "unknown argument 'broken', allowed: prefailed");
  // the non-local criterion needs a toughness (checked at init, for the types that can fail)
  const FailureModel &nlm = *find_failure_model("nonlocal");
  EXPECT_EQ(nlm.validate(nl, 1), "");
  EXPECT_NE(nlm.validate(params_of("nonlocal", {1e6, 3e6, 30.0}), 2).find("add 'KIc value' (or 'Gf value') to pair_coeff of type 2"),
            std::string::npos);
}

TEST(FailureRegistry, CoefficientsOfAnotherCriterionConvertByName)
{
  // pair_style re-issued with another criterion after pair_coeff, or a restart of one
  FailureParams out;
  const FailureModel &mc = *find_failure_model("mohr/coulomb"), &nl = *find_failure_model("nonlocal"),
                     &hb = *find_failure_model("hoek/brown");
  const FailureParams m = mc_params(1e6, 3e6, 30.0);
  EXPECT_EQ(failure_convert_coeffs(m, nl, out), "");
  EXPECT_EQ(out.model, &nl);
  EXPECT_EQ(out.coeff[FailureNonlocal::PHI], m.coeff[FailureMohrCoulomb::PHI]);
  EXPECT_EQ(out.coeff[FailureNonlocal::KIC], 0.0);
  const FailureParams k = params_of("nonlocal", {1e6, 3e6, 30.0}, {"KIc", "3e5"});
  EXPECT_EQ(failure_convert_coeffs(k, mc, out),
            "gives KIc, which failure mohr/coulomb does not use; select 'failure nonlocal' or remove it");
  EXPECT_EQ(failure_convert_coeffs(params_of("nonlocal", {1e6, 3e6, 30.0}), mc, out), "");
  EXPECT_EQ(out.model, &mc);
  const std::string bad = failure_convert_coeffs(m, hb, out);
  EXPECT_NE(bad.find("failure hoek/brown needs m s sigma_ci"), std::string::npos) << bad;
}

TEST(FailureRegistry, MohrCoulombHandComputed)
{
  // sigma_t = 1 MPa, c = 3 MPa, phi = 30 deg: shear where (s1 - s3)/2 >= c cos(phi) - (s1 + s3)/2 sin(phi);
  // uniaxial compression strength 2 c cos(phi) / (1 - sin(phi)) = 6 sqrt(3) MPa = 10.392 MPa
  const FailureParams p = mc_params(1e6, 3e6, 30.0);
  const int k = mc_kind();
  EXPECT_EQ(failure_check(k, {1e6, 0.0, 1e6}, p), MODE_TENSILE);        // at the cut-off
  EXPECT_EQ(failure_check(k, {0.999e6, 0.0, 0.999e6}, p), MODE_INTACT);
  EXPECT_EQ(failure_check(k, {2e6, -20e6, 2e6}, p), MODE_TENSILE);      // the cut-off first
  EXPECT_EQ(failure_check(k, {0.0, -10.3e6, 0.0}, p), MODE_INTACT);
  EXPECT_EQ(failure_check(k, {0.0, -10.4e6, 0.0}, p), MODE_SHEAR);
  // confined by 5 MPa: strength UCS + 5 MPa (1 + sin(phi))/(1 - sin(phi)) = 10.392 + 15 = 25.392 MPa
  EXPECT_EQ(failure_check(k, {-5e6, -25.3e6, -5e6}, p), MODE_INTACT);
  EXPECT_EQ(failure_check(k, {-5e6, -25.5e6, -5e6}, p), MODE_SHEAR);
  // phi = 0: Tresca with c
  const FailureParams t = mc_params(1e6, 3e6, 0.0);
  EXPECT_EQ(failure_check(k, {-10e6, -15.9e6, -10e6}, t), MODE_INTACT);
  EXPECT_EQ(failure_check(k, {-10e6, -16.1e6, -10e6}, t), MODE_SHEAR);
  EXPECT_EQ(failure_friction_angle(k, p, nullptr, PLANE_STRESS), p.coeff[FailureMohrCoulomb::PHI]);
}

// the registered criteria on principal stresses whose outcome is worked out by hand from method.md
// section 2 (paper Eqs. 5-6): tensile if s1 >= sigma_t; otherwise, with compression positive,
// s = -(s1 + s3)/2, r = (s1 - s3)/2, shear if r >= c cos(phi) + s sin(phi).  sigma_t = 1 MPa,
// c = 3 MPa, phi = 30 deg: c cos(phi) = 2.598 MPa, sin(phi) = 1/2, UCS = 10.392 MPa (MPa below)
TEST(FailureRegistry, MohrCoulombMatchesHandComputedCases)
{
  const FailureParams p = mc_params(1e6, 3e6, 30.0);
  const FailureParams pn = params_of("nonlocal", {1e6, 3e6, 30.0}, {"KIc", "3e5"});
  const int mc = mc_kind(), nl = find_failure_model("nonlocal")->kind;
  struct Case {
    double s1, s3;
    int mode;
    const char *why;
  };
  const Case cases[] = {
      {1.0e6, 0.0, MODE_TENSILE, "s1 = sigma_t: the cut-off includes its boundary"},
      {1.5e6, -2e7, MODE_TENSILE, "tension is checked first (r = 10.75 is beyond the envelope too)"},
      {0.97e6, 0.5e6, MODE_INTACT, "biaxial tension below sigma_t: s = -0.735, r = 0.235 < 2.598 - 0.3675"},
      {0.97e6, -7.2e6, MODE_INTACT, "s = 3.115, r = 4.085 < 2.598 + 1.5575 = 4.156"},
      {0.97e6, -7.6e6, MODE_SHEAR, "s = 3.315, r = 4.285 >= 2.598 + 1.6575 = 4.256: shear with s1 > 0"},
      {0.0, -10.1e6, MODE_INTACT, "uniaxial compression below the UCS: s = r = 5.05 < 5.123"},
      {0.0, -10.7e6, MODE_SHEAR, "uniaxial compression above the UCS: s = r = 5.35 >= 5.273"},
      {-4e6, -20e6, MODE_INTACT, "confined: s = 12, r = 8 < 2.598 + 6 = 8.598"},
      {-2e6, -20e6, MODE_SHEAR, "less confined: s = 11, r = 9 >= 2.598 + 5.5 = 8.098"},
      {-5e6, -5.5e7, MODE_SHEAR, "confined, large deviator: s = 30, r = 25 >= 2.598 + 15"},
      {-5e7, -5e7, MODE_INTACT, "hydrostatic compression: r = 0"},
  };
  for (const Case &c : cases) {
    EXPECT_EQ(failure_check(mc, FailureInput{c.s1, c.s3, c.s1}, p), c.mode) << c.why;
    // the non-local criterion where the average equals the local stress: the same outcome
    EXPECT_EQ(failure_check(nl, FailureInput{c.s1, c.s3, c.s1}, pn), c.mode) << "nonlocal: " << c.why;
  }
  // the non-local criterion decides tension on the average alone
  EXPECT_EQ(failure_check(nl, FailureInput{0.5e6, 0.0, 1.0e6}, pn), MODE_TENSILE);
  EXPECT_EQ(failure_check(nl, FailureInput{1.5e6, 0.0, 0.99e6}, pn), MODE_INTACT);
  EXPECT_EQ(failure_check(nl, FailureInput{0.0, -10.7e6, 0.2e6}, pn), MODE_SHEAR);    // shear stays local
  // phi = 0 (Tresca, cos and sin exact): r = c is on the envelope and fails
  const FailureParams t = mc_params(5e6, 3e6, 0.0);
  EXPECT_EQ(failure_check(mc, FailureInput{3e6, -3e6, 3e6}, t), MODE_SHEAR);
  EXPECT_EQ(failure_check(mc, FailureInput{2.9e6, -2.9e6, 2.9e6}, t), MODE_INTACT);
  EXPECT_EQ(failure_check(mc, FailureInput{5e6, 4.9e6, 5e6}, t), MODE_TENSILE);
}

namespace {
// reproducible uniform numbers in [-1, 1) (64-bit LCG)
struct Rnd11 {
  unsigned long long state;
  double operator()()
  {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return ((state >> 11) * (1.0 / 9007199254740992.0)) * 2.0 - 1.0;
  }
};
}    // namespace

TEST(FailureRegistry, MohrCoulombIntactBoundNeverHidesAFailure)
{
  // where the bound test says intact, the check on any principal stresses within the bounds says
  // so too; first on (s1, s3) pairs in and at the corners of the bounds, then on 3D stresses with
  // the bounds of sym3_eigen_bounds and the computed eigenvalues, many of them within round-off of
  // the tension cut-off or the shear envelope
  const FailureModel *mc = find_failure_model("mohr/coulomb");
  const FailureModel *nl = find_failure_model("nonlocal");
  ASSERT_TRUE(mc->has_intact_bound);
  EXPECT_FALSE(nl->has_intact_bound);    // its s1 values are compared between particles
  const int k_mc = mc->kind;
  auto bound = [&](double hi, double lo, const FailureParams &q) { return failure_intact_bound(k_mc, hi, lo, q); };
  auto check = [&](const FailureInput &in, const FailureParams &q) { return failure_check(k_mc, in, q); };
  Rnd11 rnd{31337};
  int proved = 0, checked = 0;
  for (int k = 0; k < 200000; k++) {
    const double sigt = 1e6 * (1.0 + 0.9 * rnd()), coh = 3e6 * (1.0 + 0.9 * rnd());
    const FailureParams p =
        mc_raw(sigt, coh, (k % 7 == 0) ? 0.0 : 0.75 * SPHFRAC_PI * 0.5 * (rnd() + 1.0) * (89.9 / 135.0));
    const double span = (k % 3 == 0) ? 1e5 : 3e7;
    const double s1hi = span * rnd(), s3lo = s1hi - span * 0.5 * (rnd() + 1.0);
    if (!bound(s1hi, s3lo, p)) continue;
    proved++;
    for (int m = 0; m < 4; m++) {
      const double s1 = (m == 0) ? s1hi : s3lo + (s1hi - s3lo) * 0.5 * (rnd() + 1.0);
      const double s3 = (m == 0) ? s3lo : s3lo + (s1 - s3lo) * 0.5 * (rnd() + 1.0);
      FailureInput in{s1, s3, s1};
      EXPECT_EQ(check(in, p), MODE_INTACT) << s1 << " " << s3;
      checked++;
    }
  }
  EXPECT_GT(proved, 20000);
  // 3D stresses: random, and scaled so that s1 is within a relative 1e-15 .. 1e-6 of sigma_t or of
  // the shear envelope
  const FailureParams p = mc_params(1e6, 3e6, 30.0);
  const double sigt = 1e6, coh = 3e6, phi = p.coeff[FailureMohrCoulomb::PHI];
  int skipped = 0, near = 0;
  for (int k = 0; k < 100000; k++) {
    double s[6];
    for (int q = 0; q < 6; q++) s[q] = 2e6 * rnd();
    if (k % 4 == 1 || k % 4 == 3) for (int q = 3; q < 6; q++) s[q] *= (k % 4 == 1) ? 1e-6 : 1e-12;
    if (k % 4 >= 2) {
      // scale s to the failure surface along the ray (where the check first fails), then just inside
      double ev[3];
      sym3_eigenvalues(s, ev);
      double a = 0.0, b = 1.0;
      auto fails = [&](double f) { return failure_mode(f * ev[0], f * ev[2], sigt, coh, phi) != MODE_INTACT; };
      while (!fails(b) && b < 1e6) b *= 2.0;
      for (int it = 0; it < 200 && fails(b); it++) {
        const double mid = 0.5 * (a + b);
        if (fails(mid)) b = mid; else a = mid;
        if (b - a <= 1e-16 * b) break;
      }
      const double rel = std::pow(10.0, -15.0 + 9.0 * 0.5 * (rnd() + 1.0));
      for (int q = 0; q < 6; q++) s[q] *= a * (1.0 - ((k % 2) ? rel : 0.0));
    }
    double ev[3], hi, lo;
    sym3_eigenvalues(s, ev);
    FailureInput in{ev[0], ev[2], ev[0]};
    const int mode = check(in, p);
    if (sym3_eigen_bounds(s, hi, lo) && bound(hi, lo, p)) {
      skipped++;
      near += (k % 4 >= 2);
      EXPECT_EQ(mode, MODE_INTACT) << k;
    }
  }
  printf("[ measured ] Mohr-Coulomb bound: %d of 200000 bounds proved intact (%d checks); 3D: %d of 100000 "
         "stresses skipped (%d of them scaled to within 1e-6 of the failure surface)\n", proved, checked,
         skipped, near);
  EXPECT_GT(near, 1000);
  EXPECT_GT(skipped, 10000);
  // at and above the cut-off the bound never claims intact
  EXPECT_FALSE(bound(sigt, 0.0, p));
  EXPECT_FALSE(bound(NAN, 0.0, p));
  EXPECT_FALSE(bound(0.0, NAN, p));
  EXPECT_TRUE(bound(0.5 * sigt, 0.0, p));
  EXPECT_FALSE(bound(0.0, -1.001 * mc_ucs(coh, phi), p));
  EXPECT_TRUE(bound(0.0, -0.999 * mc_ucs(coh, phi), p));
}

TEST(FailureRegistry, MohrCoulombWithGivenCosSinIsTheSameCheck)
{
  // the pair style's stress update calls the Mohr-Coulomb check and its bound with cos(phi) and
  // sin(phi) computed once per type: the same decision as the registry's functions, on inputs
  // near the tension cut-off, the shear envelope and far from both, for several angles in turn
  // (the cache of cos_sin_cached changes with each)
  const int k_mc = mc_kind();
  Rnd11 rnd{4242};
  int tensile = 0, shear = 0, intact = 0, bounded = 0;
  for (int k = 0; k < 100000; k++) {
    const double sigt = 1e6 * (1.0 + 0.9 * rnd()), coh = 3e6 * (1.0 + 0.9 * rnd());
    const double phi = (k % 5 == 0) ? 0.0 : (30.0 + 25.0 * rnd()) * SPHFRAC_PI / 180.0;
    const FailureParams p = mc_raw(sigt, coh, phi);
    const double cphi = std::cos(phi), sphi = std::sin(phi);
    const double span = (k % 3 == 0) ? 2.0 * sigt : 4.0 * coh;
    const double s1 = span * rnd(), s3 = s1 - span * (rnd() + 1.0);
    FailureInput in{s1, s3, s1};
    const int mode = failure_mode_cs(s1, s3, sigt, coh, cphi, sphi);
    ASSERT_EQ(mode, failure_check(k_mc, in, p)) << k;
    ASSERT_EQ(mode, failure_mode(s1, s3, sigt, coh, phi)) << k;
    tensile += (mode == MODE_TENSILE);
    shear += (mode == MODE_SHEAR);
    intact += (mode == MODE_INTACT);
    // the bound's own formula, with the cos and sin computed here
    const double g = 0.5 * (s1 - s3) + 0.5 * (s1 + s3) * sphi - coh * cphi;
    const bool b = s1 < sigt && g < -1e-12 * (std::fabs(s1) + std::fabs(s3) + coh);
    ASSERT_EQ(b, failure_intact_bound(k_mc, s1, s3, p)) << k;
    bounded += b;
  }
  EXPECT_GT(tensile, 1000);
  EXPECT_GT(shear, 1000);
  EXPECT_GT(intact, 1000);
  EXPECT_GT(bounded, 1000);
}

TEST(FailureRegistry, NonlocalTensionFromTheAverageShearLocal)
{
  const FailureParams p = params_of("nonlocal", {1e6, 3e6, 30.0}, {"KIc", "3e5"});
  const int k_nl = find_failure_model("nonlocal")->kind;
  auto nlcheck = [&](const FailureInput &in) { return failure_check(k_nl, in, p); };
  // locally above the strength, average below: intact (no local tensile nor shear failure)
  EXPECT_EQ(nlcheck({3e6, 0.0, 0.9e6}), MODE_INTACT);
  EXPECT_EQ(nlcheck({5e6, -1e6, 0.99e6}), MODE_INTACT);
  // the average reaches the strength: tensile, also where the particle itself is below it
  EXPECT_EQ(nlcheck({1.2e6, 0.0, 1e6}), MODE_TENSILE);
  EXPECT_EQ(nlcheck({0.8e6, 0.0, 1.05e6}), MODE_TENSILE);
  // compression: the local Mohr-Coulomb check, as in the paper (UCS 10.39 MPa)
  const double ucs = mc_ucs(3e6, p.coeff[FailureNonlocal::PHI]);
  EXPECT_EQ(nlcheck({0.0, -1.01 * ucs, 0.0}), MODE_SHEAR);
  EXPECT_EQ(nlcheck({0.0, -0.99 * ucs, 0.0}), MODE_INTACT);
}

TEST(FailureRegistry, NonlocalLocalisationChoosesTheMostStressedParticle)
{
  // larger local s1 first; equal s1: the smaller tag (independent of the order of the atoms)
  EXPECT_TRUE(nonlocal_prefers(2e6, 7, 1.5e6, 3));
  EXPECT_FALSE(nonlocal_prefers(1.5e6, 3, 2e6, 7));
  EXPECT_TRUE(nonlocal_prefers(2e6, 3, 2e6, 7));
  EXPECT_FALSE(nonlocal_prefers(2e6, 7, 2e6, 3));
  EXPECT_FALSE(nonlocal_prefers(2e6, 5, 2e6, 5));    // strict: an atom is not preferred over itself
  // tags beyond 32 bits (bigbig builds)
  EXPECT_TRUE(nonlocal_prefers(1e6, 5000000000LL, 1e6, 5000000001LL));
  // the choice over a set is the same whatever the order of the set
  const double s1[6] = {0.3e6, 1.7e6, 1.7e6, -2e6, 1.2e6, 1.69e6};
  const long long tag[6] = {11, 42, 17, 3, 8, 1};
  int order[6] = {0, 1, 2, 3, 4, 5};
  for (int perm = 0; perm < 720; perm++) {
    int best = -1;
    for (int k : order)
      if (best < 0 || nonlocal_prefers(s1[k], tag[k], s1[best], tag[best])) best = k;
    ASSERT_EQ(best, 2) << "permutation " << perm;
    std::next_permutation(order, order + 6);
  }
  // the chosen particle fails once its own s1 reaches sigma_t
  const FailureParams p = params_of("nonlocal", {1e6, 3e6, 30.0}, {"KIc", "3e5"});
  EXPECT_TRUE(nonlocal_chosen_fails(1e6, p));
  EXPECT_TRUE(nonlocal_chosen_fails(3e6, p));
  EXPECT_FALSE(nonlocal_chosen_fails(0.999e6, p));
}

// ---- failure hoek/brown: sigma1' = sigma3' + sigma_ci sqrt(m sigma3'/sigma_ci + s), compression
// positive (sigma1' = -s3, sigma3' = -s1); m = 10, s = 1, sigma_ci = 100 MPa throughout

TEST(HoekBrown, HandComputedStrengths)
{
  const FailureParams p = params_of("hoek/brown", {10.0, 1.0, 100e6});
  const int k = find_failure_model("hoek/brown")->kind;
  auto mode = [&](double s1, double s3) { return failure_check(k, FailureInput{s1, s3, s1}, p); };
  // uniaxial compression: sigma_ci sqrt(s) = 100 MPa
  EXPECT_EQ(mode(0.0, -99e6), MODE_INTACT);
  EXPECT_EQ(mode(0.0, -101e6), MODE_SHEAR);
  // confined by 10 MPa: 10 + 100 sqrt(10 * 10/100 + 1) = 10 + 100 sqrt(2) = 151.42 MPa
  EXPECT_EQ(mode(-10e6, -151.3e6), MODE_INTACT);
  EXPECT_EQ(mode(-10e6, -151.5e6), MODE_SHEAR);
  // uniaxial tension: T^2 + m sigma_ci T - s sigma_ci^2 = 0, T = sigma_ci (sqrt(m^2 + 4 s) - m)/2
  // = 50 (sqrt(104) - 10) MPa = 9.90195 MPa, on the envelope (shear branch)
  EXPECT_EQ(mode(9.90e6, 0.0), MODE_INTACT);
  EXPECT_EQ(mode(9.91e6, 0.0), MODE_SHEAR);
  // equal biaxial tension: the cut-off s sigma_ci / m = 10 MPa, where the root vanishes
  EXPECT_EQ(mode(9.99e6, 9.99e6), MODE_INTACT);
  EXPECT_EQ(mode(10e6, 10e6), MODE_TENSILE);
  EXPECT_EQ(mode(12e6, -50e6), MODE_TENSILE);
  EXPECT_EQ(p.sigt, 10e6);
  // s < 1 (a rock mass): s = 0.04 -> uniaxial compressive strength 100 sqrt(0.04) = 20 MPa
  const FailureParams q = params_of("hoek/brown", {10.0, 0.04, 100e6});
  EXPECT_EQ(failure_check(k, FailureInput{0.0, -19.9e6, 0.0}, q), MODE_INTACT);
  EXPECT_EQ(failure_check(k, FailureInput{0.0, -20.1e6, 0.0}, q), MODE_SHEAR);
}

TEST(HoekBrown, ShearPlaneAtTheInstantaneousFrictionAngle)
{
  // sin(phi_i) = m / (m + 4 sqrt(q)), q = s - m s1 / sigma_ci
  const FailureParams p = params_of("hoek/brown", {10.0, 1.0, 100e6});
  const int k = find_failure_model("hoek/brown")->kind;
  const double ucs[6] = {0.0, -100e6, 0.0, 0.0, 0.0, 0.0};    // s1 = 0: q = 1, sin = 10/14
  EXPECT_NEAR(failure_friction_angle(k, p, ucs, PLANE_STRESS), std::asin(10.0 / 14.0), 1e-14);
  const double conf[6] = {-10e6, -151.5e6, -10e6, 0.0, 0.0, 0.0};    // q = 2
  EXPECT_NEAR(failure_friction_angle(k, p, conf, PLANE_STRAIN), std::asin(10.0 / (10.0 + 4.0 * std::sqrt(2.0))),
              1e-14);
  EXPECT_NEAR(failure_friction_angle(k, p, conf, SOLID_3D), std::asin(10.0 / (10.0 + 4.0 * std::sqrt(2.0))), 1e-14);
  const double ten[6] = {10e6, 10e6, 0.0, 0.0, 0.0, 0.0};    // at the cut-off: the tension-crack plane
  EXPECT_EQ(failure_friction_angle(k, p, ten, PLANE_STRAIN), 0.5 * SPHFRAC_PI);
  // the angle falls with confinement (the envelope flattens)
  double prev = 0.5 * SPHFRAC_PI;
  for (double s1 = 9e6; s1 > -200e6; s1 -= 10e6) {
    const double s[6] = {s1, s1 - 50e6, s1, 0.0, 0.0, 0.0};
    const double a = failure_friction_angle(k, p, s, PLANE_STRAIN);
    EXPECT_LT(a, prev) << s1;
    prev = a;
  }
}

TEST(HoekBrown, IntactBoundNeverHidesAFailure)
{
  const FailureModel *hb = find_failure_model("hoek/brown");
  ASSERT_TRUE(hb->has_intact_bound);
  Rnd11 rnd{2718};
  int proved = 0;
  for (int k = 0; k < 100000; k++) {
    const FailureParams p =
        params_of("hoek/brown", {5.0 + 20.0 * 0.5 * (rnd() + 1.0), 0.01 + 0.99 * 0.5 * (rnd() + 1.0), 100e6});
    const double span = (k % 3 == 0) ? 1e7 : 2e8;
    const double s1hi = span * rnd(), s3lo = s1hi - span * 0.5 * (rnd() + 1.0);
    const bool b = failure_intact_bound(hb->kind, s1hi, s3lo, p);
    // for finite values: check() at the corner
    EXPECT_EQ(b, failure_check(hb->kind, FailureInput{s1hi, s3lo, s1hi}, p) == MODE_INTACT);
    if (!b) continue;
    proved++;
    for (int m = 0; m < 4; m++) {
      const double s1 = s3lo + (s1hi - s3lo) * 0.5 * (rnd() + 1.0);
      const double s3 = s3lo + (s1 - s3lo) * 0.5 * (rnd() + 1.0);
      ASSERT_EQ(failure_check(hb->kind, FailureInput{s1, s3, s1}, p), MODE_INTACT) << s1 << " " << s3;
    }
  }
  EXPECT_GT(proved, 10000);
  const FailureParams p = params_of("hoek/brown", {10.0, 1.0, 100e6});
  EXPECT_FALSE(failure_intact_bound(hb->kind, NAN, 0.0, p));
  EXPECT_FALSE(failure_intact_bound(hb->kind, 0.0, NAN, p));
}

TEST(HoekBrown, CoefficientRanges)
{
  EXPECT_EQ(read_error("hoek/brown", {"10", "1", "100e6"}), "");
  EXPECT_EQ(read_error("hoek/brown", {"0", "1", "100e6"}), "m = 0 must be > 0");
  EXPECT_EQ(read_error("hoek/brown", {"10", "0", "100e6"}), "s = 0 must lie in (0, 1]");
  EXPECT_EQ(read_error("hoek/brown", {"10", "1.5", "100e6"}), "s = 1.5 must lie in (0, 1]");
  EXPECT_EQ(read_error("hoek/brown", {"10", "1", "-5"}), "sigma_ci = -5 must be > 0");
  EXPECT_EQ(read_error("hoek/brown", {"10", "1", "100e6"}, {"KIc", "3e5"}),
            "pair_coeff gives KIc, which failure hoek/brown does not use; select 'failure nonlocal' or remove it");
}

TEST(Toughness, MaterialLengthAndFractureEnergy)
{
  EXPECT_NEAR(material_length(0.3e6, 1e6), 0.09 / SPHFRAC_PI, 1e-15);
  const double E = 17e9, nu = 0.2, kic = 0.3e6;
  const double gf_stress = kic * kic / E, gf_strain = kic * kic * (1 - nu * nu) / E;
  EXPECT_NEAR(kic_from_gf(gf_stress, E, nu, PLANE_STRESS), kic, 1e-6);
  EXPECT_NEAR(kic_from_gf(gf_strain, E, nu, PLANE_STRAIN), kic, 1e-6);
  EXPECT_NEAR(kic_from_gf(gf_strain, E, nu, SOLID_3D), kic, 1e-6);
  EXPECT_NEAR(nonlocal_radius(kic, 1e6, 2), NONLOCAL_RADIUS_FACTOR_2D * 0.09 / SPHFRAC_PI, 1e-15);
  EXPECT_NEAR(nonlocal_radius(kic, 1e6, 3), NONLOCAL_RADIUS_FACTOR_3D * 0.09 / SPHFRAC_PI, 1e-15);
}

TEST(Toughness, BellWeight)
{
  const double R2 = 0.04;
  EXPECT_EQ(nonlocal_weight(0.0, R2), 1.0);
  EXPECT_EQ(nonlocal_weight(R2, R2), 0.0);
  EXPECT_EQ(nonlocal_weight(2 * R2, R2), 0.0);
  EXPECT_NEAR(nonlocal_weight(0.25 * R2, R2), 0.5625, 1e-15);
  double prev = 2.0;
  for (int k = 0; k <= 100; k++) {
    const double w = nonlocal_weight(R2 * k / 100.0, R2);
    EXPECT_LE(w, prev);
    prev = w;
  }
  // integral over the unit disc = pi/3, over the unit ball = 32 pi/105 (used as normalisation)
  const int n = 100000;
  double a2 = 0.0, a3 = 0.0;
  for (int k = 0; k < n; k++) {
    const double r = (k + 0.5) / n;
    a2 += nonlocal_weight(r * r, 1.0) * 2 * SPHFRAC_PI * r / n;
    a3 += nonlocal_weight(r * r, 1.0) * 4 * SPHFRAC_PI * r * r / n;
  }
  EXPECT_NEAR(a2, SPHFRAC_PI / 3, 1e-9);
  EXPECT_NEAR(a3, 32 * SPHFRAC_PI / 105, 1e-9);
}

TEST(Toughness, GaussLegendreIsExactForPolynomials)
{
  double x[20], w[20];
  gauss_legendre(10, x, w);
  double s0 = 0, s18 = 0;
  for (int i = 0; i < 10; i++) {
    s0 += w[i];
    s18 += w[i] * std::pow(x[i], 18);
  }
  EXPECT_NEAR(s0, 2.0, 1e-14);
  EXPECT_NEAR(s18, 2.0 / 19.0, 1e-14);
}

// the average at the tip in closed form: 2D (24/5)(64/231)(6/(2 pi)); 3D with
// S = int_0^pi sqrt(sin a) da = sqrt(pi) Gamma(3/4)/Gamma(5/4)
TEST(Toughness, TipAverageMatchesClosedForm)
{
  EXPECT_NEAR(tip_average_factor(2, 0.0), 9216.0 / (2310.0 * SPHFRAC_PI), 1e-9);
  const double S = std::sqrt(SPHFRAC_PI) * std::tgamma(0.75) / std::tgamma(1.25);
  const double f3 = 4.8 * (64.0 / 585.0) * S * 105.0 / (32.0 * SPHFRAC_PI);
  EXPECT_NEAR(tip_average_factor(3, 0.0), f3, 1e-7);
}

TEST(Toughness, CalibrationConstantsAreTheMaximumOfTheTipAverage)
{
  double x2, x3;
  const double F2 = tip_average_max(2, 48, &x2);
  const double F3 = tip_average_max(3, 32, &x3);
  printf("[ measured ] 2D: F = %.6f at x0 = %.4f R, R/l = %.6f; 3D: F = %.6f at x0 = %.4f R, R/l = %.6f\n", F2,
         x2, 0.5 * F2 * F2, F3, x3, 0.5 * F3 * F3);
  EXPECT_NEAR(0.5 * F2 * F2, NONLOCAL_RADIUS_FACTOR_2D, 2e-6);
  EXPECT_NEAR(0.5 * F3 * F3, NONLOCAL_RADIUS_FACTOR_3D, 2e-5);
  EXPECT_GT(x2, 0.3);
  EXPECT_LT(x2, 0.45);
  // ahead of the tip the average is larger than at the tip, far ahead smaller
  EXPECT_GT(F2, tip_average_factor(2, 0.0));
  EXPECT_LT(tip_average_factor(2, 0.9), F2);
}

// independent check of the calibration by brute force: midpoint grid over the disc of the singular
// field itself; at K = K_Ic and R = nonlocal_radius the largest averaged principal stress is sigma_t
TEST(Toughness, SingularFieldAverageReachesStrengthAtKIc)
{
  const double kic = 0.3e6, sigt = 1e6;
  const double R = nonlocal_radius(kic, sigt, 2);
  double best = 0.0;
  for (double x0 : {0.33, 0.37, 0.41}) {
    const int n = 1200;
    double sxx = 0, syy = 0, sxy = 0, ws = 0;
    for (int a = 0; a < n; a++)
      for (int b = 0; b < n; b++) {
        const double px = (-1.0 + (a + 0.5) * 2.0 / n) * R, py = (-1.0 + (b + 0.5) * 2.0 / n) * R;
        const double w = nonlocal_weight(px * px + py * py, R * R);
        if (w == 0.0) continue;
        const double x = x0 * R + px, y = py;
        const double r = std::hypot(x, y), th = std::atan2(y, x);
        const double c = kic / std::sqrt(2 * SPHFRAC_PI * r);
        const double h = 0.5 * th;
        sxx += w * c * std::cos(h) * (1 - std::sin(h) * std::sin(3 * h));
        syy += w * c * std::cos(h) * (1 + std::sin(h) * std::sin(3 * h));
        sxy += w * c * std::cos(h) * std::sin(h) * std::cos(3 * h);
        ws += w;
      }
    sxx /= ws;
    syy /= ws;
    sxy /= ws;
    best = std::fmax(best, 0.5 * (sxx + syy) + std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy));
  }
  EXPECT_NEAR(best / sigt, 1.0, 0.005);
}

TEST(CrackPlane, TensileNormalIsSigmaOneDirection)
{
  double n[3];
  const double syy[6] = {0.1e6, 1.2e6, 0.0, 0.0, 0.0, 0.0};
  crack_normal(syy, PLANE_STRESS, MODE_TENSILE, 0.5, n);
  EXPECT_NEAR(std::fabs(n[1]), 1.0, 1e-12);
  EXPECT_NEAR(n[0], 0.0, 1e-12);
  // 45 degrees
  const double s45[6] = {0.5e6, 0.5e6, 0.0, 0.7e6, 0.0, 0.0};
  crack_normal(s45, PLANE_STRAIN, MODE_TENSILE, 0.5, n);
  EXPECT_NEAR(std::fabs(n[0]), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(n[0] * n[1], 0.5, 1e-12);
  // 3D: tension along z
  const double szz[6] = {0.1e6, -0.2e6, 1.5e6, 0.0, 0.0, 0.0};
  crack_normal(szz, SOLID_3D, MODE_TENSILE, 0.5, n);
  EXPECT_NEAR(std::fabs(n[2]), 1.0, 1e-12);
}

TEST(CrackPlane, ShearNormalIsTheMohrCoulombPlane)
{
  const double phi = 30.0 * SPHFRAC_PI / 180.0;
  double n[3];
  // uniaxial compression along y, plane strain with a lateral stress so that both extremes are
  // in-plane: normal at 45 + phi/2 = 60 degrees from the y axis
  const double s[6] = {-1e6, -12e6, -3e6, 0.0, 0.0, 0.0};
  crack_normal(s, PLANE_STRAIN, MODE_SHEAR, phi, n);
  EXPECT_NEAR(std::fabs(n[1]), std::cos(60.0 * SPHFRAC_PI / 180.0), 1e-12);
  EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-12);
  EXPECT_EQ(n[2], 0.0);
  // 3D, compression along x, tension-free: normal in the x-(largest) plane, 60 degrees from x
  const double s3[6] = {-12e6, 0.0, -1e6, 0.0, 0.0, 0.0};
  crack_normal(s3, SOLID_3D, MODE_SHEAR, phi, n);
  EXPECT_NEAR(std::fabs(n[0]), 0.5, 1e-12);
  EXPECT_NEAR(std::fabs(n[1]), std::sqrt(0.75), 1e-12);
  // plane stress uniaxial compression: the largest principal value 0 is shared by s_xx and s_zz;
  // the in-plane normal is still the Mohr-Coulomb one
  const double sps[6] = {0.0, -12e6, 0.0, 0.0, 0.0, 0.0};
  crack_normal(sps, PLANE_STRESS, MODE_SHEAR, phi, n);
  EXPECT_NEAR(std::fabs(n[1]), 0.5, 1e-12);
}

TEST(CrackPlane, PairCrossesCrackWithinItsExtent)
{
  const double xk[3] = {0.0, 0.0, 0.0}, nk[3] = {0.0, 1.0, 0.0};
  const double a = 0.85;
  const double above[3] = {0.2, 1.0, 0.0}, below[3] = {-0.3, -1.0, 0.0};
  EXPECT_TRUE(pair_crosses_crack(above, below, xk, nk, a));
  EXPECT_TRUE(pair_crosses_crack(below, above, xk, nk, a));    // symmetric in i, j
  // crossing 1.0 from the particle: beyond the extent
  const double far_above[3] = {1.0, 1.0, 0.0}, far_below[3] = {1.0, -1.0, 0.0};
  EXPECT_FALSE(pair_crosses_crack(far_above, far_below, xk, nk, a));
  // both on one side, or one end on the plane: no crossing
  const double also_above[3] = {-0.5, 0.5, 0.0}, on_plane[3] = {0.5, 0.0, 0.0};
  EXPECT_FALSE(pair_crosses_crack(above, also_above, xk, nk, a));
  EXPECT_FALSE(pair_crosses_crack(above, on_plane, xk, nk, a));
  // 3D disc: crossing point 0.8 off in z is inside, 0.9 outside
  const double p1[3] = {0.0, 1.0, 0.8}, p2[3] = {0.0, -1.0, 0.8}, q1[3] = {0.0, 1.0, 0.9}, q2[3] = {0.0, -1.0, 0.9};
  EXPECT_TRUE(pair_crosses_crack(p1, p2, xk, nk, a));
  EXPECT_FALSE(pair_crosses_crack(q1, q2, xk, nk, a));
}
