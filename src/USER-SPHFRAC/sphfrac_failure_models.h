/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: the registry of the failure criteria of pair_style sphfrac,
   the kernel switch, and the reading of a criterion's coefficients from
   pair_coeff arguments (by its table, sphfrac_failure.h).

   A new criterion: its header (sphfrac_failure_<name>.h, a struct like
   FailureMohrCoulomb), its #include and its name in SPHFRAC_FAILURE_MODELS
   below; see doc/developer_failure.rst.
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_FAILURE_MODELS_H
#define LMP_SPHFRAC_FAILURE_MODELS_H

#include "sphfrac_failure.h"
#include "sphfrac_failure_gmts.h"
#include "sphfrac_failure_gmts_shear.h"
#include "sphfrac_failure_hoek_brown.h"
#include "sphfrac_failure_mohr_coulomb.h"
#include "sphfrac_failure_nonlocal.h"
#include "sphfrac_failure_nonlocal_shear.h"

#include <vector>

// every criterion, in the order of the 'failure' keyword's list (the first is the default)
#define SPHFRAC_FAILURE_MODELS(X) X(FailureMohrCoulomb) X(FailureNonlocal) X(FailureHoekBrown) X(FailureNonlocalGmts) \
  X(FailureNonlocalShear) X(FailureNonlocalGmtsShear)

namespace SPHFRAC_NS {

enum FailureKind {
#define SPHFRAC_FAILURE_KIND(M) FAILURE_KIND_##M,
  SPHFRAC_FAILURE_MODELS(SPHFRAC_FAILURE_KIND)
#undef SPHFRAC_FAILURE_KIND
      FAILURE_NKINDS
};

// the pieces of the non-local pass a criterion uses: the directional tension window of
// nonlocal/gmts, the non-local Mohr-Coulomb check of nonlocal/shear
inline bool failure_uses_gmts_window(int kind)
{
  return kind == FAILURE_KIND_FailureNonlocalGmts || kind == FAILURE_KIND_FailureNonlocalGmtsShear;
}

inline bool failure_uses_nonlocal_shear(int kind)
{
  return kind == FAILURE_KIND_FailureNonlocalShear || kind == FAILURE_KIND_FailureNonlocalGmtsShear;
}

// the kernel functions of criterion kind, inlined where they are called (the stress update's
// switch on an enum that is the same for every particle of a run)
inline int failure_check(int kind, const FailureInput &in, const FailureParams &p)
{
  switch (kind) {
#define SPHFRAC_FAILURE_CASE(M) \
  case FAILURE_KIND_##M:        \
    return M::check(in, p);
    SPHFRAC_FAILURE_MODELS(SPHFRAC_FAILURE_CASE)
#undef SPHFRAC_FAILURE_CASE
  }
  return MODE_INTACT;
}

// true if failure_check() is known to return MODE_INTACT for all principal stresses s1 <= s1hi,
// s3 >= s3lo (criteria with has_intact_bound; false otherwise: no shortcut)
inline bool failure_intact_bound(int kind, double s1hi, double s3lo, const FailureParams &p)
{
  switch (kind) {
#define SPHFRAC_FAILURE_CASE(M) \
  case FAILURE_KIND_##M:        \
    return M::has_intact_bound && M::intact_bound(s1hi, s3lo, p);
    SPHFRAC_FAILURE_MODELS(SPHFRAC_FAILURE_CASE)
#undef SPHFRAC_FAILURE_CASE
  }
  return false;
}

// friction angle of the shear plane of a particle failing in shear with stress s (crack_normal)
inline double failure_friction_angle(int kind, const FailureParams &p, const double s[6], int planar)
{
  switch (kind) {
#define SPHFRAC_FAILURE_CASE(M) \
  case FAILURE_KIND_##M:        \
    return M::friction_angle(p, s, planar);
    SPHFRAC_FAILURE_MODELS(SPHFRAC_FAILURE_CASE)
#undef SPHFRAC_FAILURE_CASE
  }
  return 0.0;
}

inline const FailureModel *failure_models(int &n)
{
  static const FailureModel models[] = {
#define SPHFRAC_FAILURE_ENTRY(M)                                                                                 \
  {M::name, FAILURE_KIND_##M, M::nonlocal, M::has_intact_bound, (int) (sizeof(M::coeffs) / sizeof(M::coeffs[0])), \
   M::coeffs, M::validate, M::derive},
      SPHFRAC_FAILURE_MODELS(SPHFRAC_FAILURE_ENTRY)
#undef SPHFRAC_FAILURE_ENTRY
  };
  n = sizeof(models) / sizeof(models[0]);
  return models;
}

#define SPHFRAC_FAILURE_FITS(M) \
  static_assert(sizeof(M::coeffs) / sizeof(M::coeffs[0]) <= FAILURE_MAXCOEFF, "too many coefficients");
SPHFRAC_FAILURE_MODELS(SPHFRAC_FAILURE_FITS)
#undef SPHFRAC_FAILURE_FITS

// nullptr if unknown
inline const FailureModel *find_failure_model(const char *name)
{
  int n;
  const FailureModel *m = failure_models(n);
  for (int k = 0; k < n; k++)
    if (strcmp(m[k].name, name) == 0) return &m[k];
  return nullptr;
}

// "a, b" list of the model names, for error messages
inline std::string failure_model_names()
{
  int n;
  const FailureModel *m = failure_models(n);
  std::string s;
  for (int k = 0; k < n; k++) s += (k ? ", " : "") + std::string(m[k].name);
  return s;
}

inline int failure_positional_count(const FailureModel &m)
{
  int n = 0;
  for (int k = 0; k < m.ncoeff; k++) n += !m.coeffs[k].keyword;
  return n;
}

// the criterion's part of the pair_coeff usage line: "sigma_t c phi [KIc value | Gf value]"
inline std::string failure_usage(const FailureModel &m)
{
  std::string pos, kw;
  for (int k = 0; k < m.ncoeff; k++) {
    const FailureCoeff &c = m.coeffs[k];
    if (!c.keyword) pos += (pos.empty() ? "" : " ") + std::string(c.token);
    else {
      const bool same = k > 0 && c.alt > 0 && m.coeffs[k - 1].keyword && m.coeffs[k - 1].alt == c.alt;
      kw += same ? " | " : (kw.empty() ? "[" : "] [");
      kw += std::string(c.token) + " value";
    }
  }
  return kw.empty() ? pos : pos + " " + kw + "]";
}

// the criteria other than m with a keyword coefficient 'token', "a, b" (empty: none)
inline std::string failure_models_with_keyword(const FailureModel &m, const char *token)
{
  int n;
  const FailureModel *all = failure_models(n);
  std::string s;
  for (int k = 0; k < n; k++) {
    if (&all[k] == &m) continue;
    const int q = failure_coeff_index(all[k], token);
    if (q >= 0 && all[k].coeffs[q].keyword) s += (s.empty() ? "" : ", ") + std::string(all[k].name);
  }
  return s;
}

// Reads the criterion's coefficients from the pair_coeff values after rho0 E nu: first the
// positional ones (pos: at least failure_positional_count(m) values), then 'keyword value' pairs
// (kw; the pair style has taken its own words, e.g. prefailed, listed in 'others' for the
// message).  num(text) converts a number (the pair style passes utils::numeric, which stops the
// run on a non-number) and fmtnum(value) formats one for a message.  Sets p (model = &m, the
// values scaled, keywords not given 0); returns "" or the error message.
template <class Num, class Fmt>
std::string failure_read_coeffs(const FailureModel &m, const std::vector<const char *> &pos,
                                const std::vector<const char *> &kw, const char *others, Num num, Fmt fmtnum,
                                FailureParams &p)
{
  p = FailureParams();
  p.model = &m;
  bool given[FAILURE_MAXCOEFF] = {false, false, false, false, false, false};
  double value[FAILURE_MAXCOEFF] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  size_t ipos = 0;
  for (int k = 0; k < m.ncoeff; k++)
    if (!m.coeffs[k].keyword && ipos < pos.size()) {
      value[k] = num(pos[ipos++]);
      given[k] = true;
    }
  for (size_t a = 0; a < kw.size(); a++) {
    const int k = failure_coeff_index(m, kw[a]);
    if (k < 0 || !m.coeffs[k].keyword) {
      const std::string users = failure_models_with_keyword(m, kw[a]);
      if (!users.empty())
        return std::string("pair_coeff gives ") + kw[a] + ", which failure " + m.name + " does not use; select 'failure " +
            users.substr(0, users.find(',')) + "' or remove it";
      std::string allowed;
      for (int q = 0; q < m.ncoeff; q++)
        if (m.coeffs[q].keyword) allowed += std::string(m.coeffs[q].token) + " value, ";
      return std::string("unknown argument '") + kw[a] + "', allowed: " + allowed + others;
    }
    const FailureCoeff &c = m.coeffs[k];
    if (a + 1 >= kw.size()) return std::string(c.token) + " needs a value";
    const double v = num(kw[++a]);
    const std::string range = failure_coeff_range_error(c, v, fmtnum(v));
    if (!range.empty()) return range;
    // an alternative of this one (or itself) given before
    for (int q = 0; q < m.ncoeff; q++) {
      if (!given[q] || !(q == k || (c.alt > 0 && m.coeffs[q].alt == c.alt))) continue;
      if (c.alt <= 0) return std::string("give ") + c.token + " once";
      std::string alts;
      for (int r = 0; r < m.ncoeff; r++)
        if (m.coeffs[r].alt == c.alt) alts += (alts.empty() ? "" : " or ") + std::string(m.coeffs[r].token);
      return "give either " + alts + ", once";
    }
    value[k] = v;
    given[k] = true;
  }
  for (int k = 0; k < m.ncoeff; k++) {
    if (!given[k] || m.coeffs[k].keyword) continue;
    const std::string range = failure_coeff_range_error(m.coeffs[k], value[k], fmtnum(value[k]));
    if (!range.empty()) return range;
  }
  for (int k = 0; k < m.ncoeff; k++) p.coeff[k] = given[k] ? value[k] * m.coeffs[k].scale : 0.0;
  return "";
}

// The coefficients p of another criterion (given before pair_style selected this one, or read
// from a restart file written with it) as those of criterion m, matched by token: the positional
// ones of m must all be there, keyword ones absent are 0, and a keyword value given that m does
// not use is an error.  Returns "" or the error message (with out unchanged).
inline std::string failure_convert_coeffs(const FailureParams &p, const FailureModel &m, FailureParams &out)
{
  const FailureModel &from = *p.model;
  FailureParams q;
  q.model = &m;
  for (int k = 0; k < m.ncoeff; k++) {
    const int j = failure_coeff_index(from, m.coeffs[k].token);
    if (j >= 0) q.coeff[k] = p.coeff[j];
    else if (!m.coeffs[k].keyword)
      return std::string("was given the coefficients of failure ") + from.name + " (" + failure_usage(from) +
          "), failure " + m.name + " needs " + failure_usage(m) + ": give its pair_coeff again after pair_style";
  }
  for (int j = 0; j < from.ncoeff; j++)
    if (from.coeffs[j].keyword && p.coeff[j] != 0.0 && failure_coeff_index(m, from.coeffs[j].token) < 0)
      return std::string("gives ") + from.coeffs[j].token + ", which failure " + m.name + " does not use; select 'failure " +
          from.name + "' or remove it";
  out = q;
  return "";
}

}    // namespace SPHFRAC_NS

#endif
