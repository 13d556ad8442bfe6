/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac, settings, coefficients and restart

   - settings():  the pair_style keywords
   - coeff():     per type rho0 E nu, the failure criterion's coefficients,
                  prefailed (allocate(): the per-type arrays); init_one():
                  what is derived from them per pair of types
   - restart:     write/read_restart_settings() (format marker, version,
                  settings, failgroup, criterion, fissures), write/read_restart()
                  (per-type coefficients), and at the first init after
                  read_restart the settings in force compared with the
                  restart's (restart_settings(), check_resumed_settings())
------------------------------------------------------------------------- */

#include "pair_sphfrac.h"

#include "sphfrac_failure_models.h"
#include "sphfrac_geometry.h"
#include "sphfrac_kernels.h"
#include "sphfrac_physics.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace SPHFRAC_NS;

// default half extent of a failed particle's crack plane, in particle spacings: covers the gaps of
// 45-degree staircase cracks of a square lattice (0.707) and of {111} planes of a cubic one (0.816)
static constexpr double CRACKCUT_DEFAULT_EXTENT = 0.85;
// the words of the pair_style keywords with integer values, indexed by the value stored (settings()
// reads them, restart_settings() shows them, read_restart_settings() checks the stored range)
static const char *const KERNEL_WORDS[] = {"cubic", "wendland"};       // KernelType
static const char *const PLANE_WORDS[] = {"stress", "strain"};         // Planar, 2D
static const char *const CORRECT_WORDS[] = {"no", "yes", "full"};      // PairSPHFrac::Correction
static const char *const DTCHECK_WORDS[] = {"no", "warn", "error"};    // PairSPHFrac::DtCheck
static const char *const YESNO_WORDS[] = {"no", "yes"};
template <int N> static constexpr int word_count(const char *const (&)[N])
{
  return N;
}
// one word per value of each enum
static_assert(word_count(KERNEL_WORDS) == KERNEL_WENDLAND + 1, "a word for each KernelType");
static_assert(word_count(PLANE_WORDS) == PLANE_STRAIN + 1, "a word for each 2D Planar");
static_assert(word_count(CORRECT_WORDS) == static_cast<int>(PairSPHFrac::Correction::FULL) + 1,
              "a word for each Correction");
static_assert(word_count(DTCHECK_WORDS) == static_cast<int>(PairSPHFrac::DtCheck::ERROR) + 1,
              "a word for each DtCheck");
// index of val in words, -1 if it is none of them
template <int N> static int word_index(const char *const (&words)[N], const char *val)
{
  for (int k = 0; k < N; k++)
    if (strcmp(words[k], val) == 0) return k;
  return -1;
}
// the value of the word val in out; false (out unchanged) if val is none of the words
template <typename E, int N> static bool word_value(const char *const (&words)[N], const char *val, E &out)
{
  const int k = word_index(words, val);
  if (k >= 0) out = static_cast<E>(k);
  return k >= 0;
}
// a stored value v in out; false (out unchanged) if it has no word
template <typename E, int N> static bool stored_value(const char *const (&)[N], int v, E &out)
{
  if (v >= 0 && v < N) out = static_cast<E>(v);
  return v >= 0 && v < N;
}
// restart format of the pair style settings (version 1 = first release, without marker)
static constexpr int RESTART_MAGIC = 0x46485053;    // "SPHF"
static constexpr int RESTART_VERSION = 3;
// format 2 (read too): without the crack faces (faces, per-type friction and cohesion: off, 0)
static constexpr int RESTART_VERSION_NOFACES = 2;

/* ---------------------------------------------------------------------- */

void PairSPHFrac::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(rho0, n + 1, "pair:rho0");
  memory->create(youngs, n + 1, "pair:youngs");
  memory->create(poisson, n + 1, "pair:poisson");
  fpar = new FailureParams[n + 1];
  memory->create(prefailed, n + 1, "pair:prefailed");
  memory->create(friction, n + 1, "pair:friction");
  memory->create(cohesion, n + 1, "pair:cohesion");
  memory->create(lam, n + 1, "pair:lam");
  memory->create(shear, n + 1, "pair:shear");
  memory->create(cp, n + 1, "pair:cp");
  memory->create(dp, n + 1, "pair:dp");
  memory->create(wdp, n + 1, n + 1, "pair:wdp");
  memory->create(iwdp, n + 1, n + 1, "pair:iwdp");
  memory->create(acbar, n + 1, n + 1, "pair:acbar");
  for (int i = 0; i <= n; i++) {
    prefailed[i] = 0;
    friction[i] = cohesion[i] = 0.0;
  }
}

/* ----------------------------------------------------------------------
   pair_style sphfrac h VALUE [keyword value ...]
------------------------------------------------------------------------- */

void PairSPHFrac::settings(int narg, char **arg)
{
  if (narg < 2) error->all(FLERR, "Illegal pair_style sphfrac command: expected 'h <smoothing length>' and optional keywords");

  h = 0.0;
  kernel = KERNEL_CUBIC;
  plane = PLANE_STRESS;
  alpha = 1.0;
  beta = 0.0;
  eps_as = 0.3;
  npow = 4.0;
  correct = Correction::VELOCITY;
  failure_on = 1;
  fmodel = find_failure_model("mohr/coulomb");
  crackcut = 0.0;
  contact = 0.0;
  faces = 0.0;
  cfl = 0.3;
  dtcheck = DtCheck::ERROR;
  energycheck = 1;
  failgroup = "all";
  hetero_m = hetero_corr = hetero_seed = 0.0;
  seg.clear();
  // the clock starts at LAMMPS' time of now; a pair style from a restart file keeps its own
  // (LAMMPS 29Sep2021 starts its time at 0 again after read_restart)
  if (!clock_restored) {
    clock_t0 = update->atime + (update->ntimestep - update->atimestep) * update->dt;
    clock_step0 = clock_last = update->ntimestep;
    clock_dt = update->dt;
  }
  segstride = 4;

  int iarg = 0;
  auto need = [&](int n, const char *kw) {
    if (iarg + n >= narg)
      error->all(FLERR, "Illegal pair_style sphfrac command: keyword '{}' needs {} value(s)", kw, n);
  };
  auto yesno = [&](const char *kw, const char *val) -> int {
    if (strcmp(val, "yes") == 0) return 1;
    if (strcmp(val, "no") == 0) return 0;
    error->all(FLERR, "Illegal pair_style sphfrac {} value '{}': expected yes or no", kw, val);
    return 0;
  };
  int have_h = 0;
  while (iarg < narg) {
    const char *kw = arg[iarg];
    if (strcmp(kw, "h") == 0) {
      need(1, kw);
      h = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(h > 0.0)) error->all(FLERR, "Illegal pair_style sphfrac h {}: the smoothing length must be > 0", h);
      have_h = 1;
      iarg += 2;
    } else if (strcmp(kw, "kernel") == 0) {
      need(1, kw);
      if (!word_value(KERNEL_WORDS, arg[iarg + 1], kernel))
        error->all(FLERR, "Illegal pair_style sphfrac kernel '{}': expected cubic or wendland", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "plane") == 0) {
      need(1, kw);
      if (!word_value(PLANE_WORDS, arg[iarg + 1], plane))
        error->all(FLERR, "Illegal pair_style sphfrac plane '{}': expected stress or strain", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "visc") == 0) {
      need(2, kw);
      alpha = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      beta = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (alpha < 0.0 || beta < 0.0)
        error->all(FLERR, "Illegal pair_style sphfrac visc {} {}: alpha and beta must be >= 0", alpha, beta);
      iarg += 3;
    } else if (strcmp(kw, "astress") == 0) {
      need(2, kw);
      eps_as = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      npow = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (eps_as < 0.0 || eps_as > 1.0)
        error->all(FLERR, "Illegal pair_style sphfrac astress epsilon {}: allowed 0 <= epsilon <= 1", eps_as);
      if (npow <= 0.0)
        error->all(FLERR, "Illegal pair_style sphfrac astress exponent {}: must be > 0", npow);
      iarg += 3;
    } else if (strcmp(kw, "correct") == 0) {
      // no | yes (velocity gradient) | full (velocity gradient and momentum equation)
      need(1, kw);
      if (!word_value(CORRECT_WORDS, arg[iarg + 1], correct))
        error->all(FLERR, "Illegal pair_style sphfrac correct value '{}': expected yes, no or full",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "failure") == 0) {
      // no | yes (= the default criterion mohr/coulomb) | a criterion of the registry
      need(1, kw);
      const char *val = arg[iarg + 1];
      if (strcmp(val, "no") == 0) failure_on = 0;
      else if (strcmp(val, "yes") == 0) {
        failure_on = 1;
        fmodel = find_failure_model("mohr/coulomb");
      } else {
        fmodel = find_failure_model(val);
        if (!fmodel)
          error->all(FLERR, "Illegal pair_style sphfrac failure '{}': expected yes, no or a criterion ({})",
                     val, failure_model_names());
        failure_on = 1;
      }
      iarg += 2;
    } else if (strcmp(kw, "crackcut") == 0) {
      // no | yes (half extent 0.85 spacings) | half extent of the crack plane in particle spacings
      need(1, kw);
      const char *val = arg[iarg + 1];
      if (strcmp(val, "no") == 0) crackcut = 0.0;
      else if (strcmp(val, "yes") == 0) crackcut = CRACKCUT_DEFAULT_EXTENT;
      else {
        crackcut = utils::is_double(val) ? utils::numeric(FLERR, val, false, lmp) : -1.0;
        if (!(crackcut > 0.0 && crackcut <= 3.0))
          error->all(FLERR, "Illegal pair_style sphfrac crackcut {}: expected no, yes or a half extent in "
                     "particle spacings, 0 < value <= 3", val);
      }
      iarg += 2;
    } else if (strcmp(kw, "failgroup") == 0) {
      need(1, kw);
      failgroup = arg[iarg + 1];
      if (group->find(failgroup) < 0)
        error->all(FLERR, "Illegal pair_style sphfrac failgroup: group '{}' does not exist", failgroup);
      iarg += 2;
    } else if (strcmp(kw, "contact") == 0) {
      need(1, kw);
      if (strcmp(arg[iarg + 1], "no") == 0) contact = 0.0;
      else {
        contact = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!(contact > 0.0))
          error->all(FLERR, "Illegal pair_style sphfrac contact {}: expected no or a stiffness factor > 0", contact);
      }
      iarg += 2;
    } else if (strcmp(kw, "faces") == 0) {
      // crack faces of the cut pairs: contact in the cut plane with Coulomb friction
      need(1, kw);
      if (strcmp(arg[iarg + 1], "no") == 0) faces = 0.0;
      else {
        faces = utils::is_double(arg[iarg + 1]) ? utils::numeric(FLERR, arg[iarg + 1], false, lmp) : -1.0;
        if (!(faces > 0.0))
          error->all(FLERR, "Illegal pair_style sphfrac faces {}: expected no or a stiffness factor > 0",
                     arg[iarg + 1]);
      }
      iarg += 2;
    } else if (strcmp(kw, "cfl") == 0) {
      need(1, kw);
      cfl = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(cfl > 0.0) || cfl > 1.0)
        error->all(FLERR, "Illegal pair_style sphfrac cfl {}: allowed 0 < cfl <= 1", cfl);
      iarg += 2;
    } else if (strcmp(kw, "dtcheck") == 0) {
      need(1, kw);
      if (!word_value(DTCHECK_WORDS, arg[iarg + 1], dtcheck))
        error->all(FLERR, "Illegal pair_style sphfrac dtcheck '{}': expected error, warn or no", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "energycheck") == 0) {
      need(1, kw);
      energycheck = yesno(kw, arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "hetero") == 0) {
      // hetero no | hetero weibull M corr L seed S
      need(1, kw);
      if (strcmp(arg[iarg + 1], "no") == 0) {
        hetero_m = hetero_corr = hetero_seed = 0.0;
        iarg += 2;
        continue;
      }
      if (strcmp(arg[iarg + 1], "weibull") != 0)
        error->all(FLERR, "Illegal pair_style sphfrac hetero '{}': expected no or 'weibull M corr L seed S'",
                   arg[iarg + 1]);
      need(6, kw);
      if (strcmp(arg[iarg + 3], "corr") != 0 || strcmp(arg[iarg + 5], "seed") != 0)
        error->all(FLERR, "Illegal pair_style sphfrac hetero weibull: expected 'hetero weibull M corr L seed S', "
                   "got '{} {} {} {} {}'", arg[iarg + 2], arg[iarg + 3], arg[iarg + 4], arg[iarg + 5], arg[iarg + 6]);
      hetero_m = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (!(hetero_m > 0.0 && hetero_m <= 1000.0))
        error->all(FLERR, "Illegal pair_style sphfrac hetero weibull m {}: the homogeneity index must lie in "
                   "(0, 1000]", hetero_m);
      hetero_corr = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
      if (!(hetero_corr > 0.0))
        error->all(FLERR, "Illegal pair_style sphfrac hetero corr {}: the correlation length must be > 0 "
                   "(length units)", hetero_corr);
      const int seed = utils::inumeric(FLERR, arg[iarg + 6], false, lmp);
      if (seed < 1) error->all(FLERR, "Illegal pair_style sphfrac hetero seed {}: expected an integer >= 1", seed);
      hetero_seed = seed;
      iarg += 7;
    } else if (strcmp(kw, "fissures") == 0) {
      need(1, kw);
      read_fissure_file(arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Illegal pair_style sphfrac keyword '{}': allowed h, kernel, plane, visc, astress, "
                 "correct, failure, crackcut, failgroup, contact, faces, hetero, cfl, dtcheck, energycheck, fissures", kw);
    }
  }
  if (!have_h) error->all(FLERR, "Illegal pair_style sphfrac command: the smoothing length 'h <value>' is required");
  if (plane == PLANE_STRAIN && domain->dimension == 3)
    error->all(FLERR, "Illegal pair_style sphfrac plane strain: plane stress/strain apply to dimension 2 only");
  create_state_fix();
  create_hetero_fix();
}

/* ----------------------------------------------------------------------
   pair_coeff I I rho0 E nu <criterion's coefficients> [prefailed]
   (the coefficients of the criterion selected by pair_style's 'failure', by
   its table: sphfrac_failure_models.h; mohr/coulomb: sigma_t c phi)
------------------------------------------------------------------------- */

void PairSPHFrac::coeff(int narg, char **arg)
{
  const int npos = failure_positional_count(*fmodel);
  if (narg < 5 + npos)
    error->all(FLERR, "Incorrect args for pair coefficients: pair_coeff I J rho0 E nu {} [prefailed] (failure {}) "
               "expects at least {} arguments, got {}", failure_usage(*fmodel), fmodel->name, 5 + npos, narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  const double rho_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double e_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double nu_one = utils::numeric(FLERR, arg[4], false, lmp);
  // the criterion's positional values, then its keywords with the pair style's own word prefailed
  std::vector<const char *> pos(arg + 5, arg + 5 + npos), kw;
  int pre_one = 0;
  double mu_one = 0.0, coh_one = 0.0;
  for (int iarg = 5 + npos; iarg < narg; iarg++) {
    if (strcmp(arg[iarg], "prefailed") == 0) pre_one = 1;
    else if (strcmp(arg[iarg], "friction") == 0 || strcmp(arg[iarg], "cohesion") == 0) {
      // crack faces (pair_style faces): Coulomb friction coefficient, cohesion (Pa)
      const bool isfric = (arg[iarg][0] == 'f');
      if (iarg + 1 >= narg)
        error->all(FLERR, "Incorrect args for pair coefficients: {} needs a value", arg[iarg]);
      const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(v >= 0.0) || !std::isfinite(v))
        error->all(FLERR, "Incorrect args for pair coefficients: {} {} must be a finite number >= 0", arg[iarg],
                   arg[iarg + 1]);
      (isfric ? mu_one : coh_one) = v;
      iarg++;
    } else kw.push_back(arg[iarg]);
  }
  FailureParams fp;
  const std::string bad = failure_read_coeffs(
      *fmodel, pos, kw, "prefailed", [&](const char *v) { return utils::numeric(FLERR, v, false, lmp); },
      [](double v) { return fmt::format("{}", v); }, fp);
  if (!bad.empty()) error->all(FLERR, "Incorrect args for pair coefficients: {}", bad);
  if (!(rho_one > 0.0)) error->all(FLERR, "Incorrect args for pair coefficients: rho0 = {} must be > 0", rho_one);
  if (!(e_one > 0.0)) error->all(FLERR, "Incorrect args for pair coefficients: E = {} must be > 0", e_one);
  if (!(nu_one > -1.0 && nu_one < 0.5))
    error->all(FLERR, "Incorrect args for pair coefficients: nu = {} must lie in (-1, 0.5)", nu_one);

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      if (i == j) {
        rho0[i] = rho_one;
        youngs[i] = e_one;
        poisson[i] = nu_one;
        fpar[i] = fp;
        prefailed[i] = pre_one;
        friction[i] = mu_one;
        cohesion[i] = coh_one;
        setflag[i][i] = 1;
        count++;
      } else if (ilo == jlo && ihi == jhi) {
        // '* *' style ranges: cross pairs are derived from the per-type materials
        continue;
      } else {
        error->all(FLERR, "Incorrect args for pair coefficients: pair_coeff {} {} sets a per-type material; "
                   "use I I (or * *), cross pairs are derived", arg[0], arg[1]);
      }
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients: no type I I in range {} {}", arg[0], arg[1]);
}

/* ---------------------------------------------------------------------- */

double PairSPHFrac::init_one(int i, int j)
{
  if (setflag[i][i] == 0 || setflag[j][j] == 0)
    error->all(FLERR, "All pair coeffs are not set: pair sphfrac needs pair_coeff for every type I I");
  for (int t : {i, j}) {
    Elastic el = elastic_constants(youngs[t], poisson[t], rho0[t], planar);
    lam[t] = el.lambda;
    shear[t] = el.G;
    cp[t] = el.cp;
    if (!atom->mass_setflag[t]) error->all(FLERR, "pair sphfrac: mass of atom type {} is not set", t);
    dp[t] = pow(atom->mass[t] / rho0[t], 1.0 / dim);
  }
  const double dpij = 0.5 * (dp[i] + dp[j]);
  wdp[i][j] = wdp[j][i] = kernel_value(kernel, dim, dpij, h);
  iwdp[i][j] = iwdp[j][i] = 1.0 / wdp[i][j];
  acbar[i][j] = acbar[j][i] = alpha * (0.5 * (cp[i] + cp[j]));
  return 2.0 * h;
}

/* ---------------------------------------------------------------------- */

void PairSPHFrac::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  // per type: set flag, rho0 E nu, the failure model's coefficients (in its table order), prefailed
  const int ncoeff = fmodel->ncoeff;
  for (int i = 1; i <= atom->ntypes; i++) {
    fwrite(&setflag[i][i], sizeof(int), 1, fp);
    if (setflag[i][i]) {
      double vals[3 + FAILURE_MAXCOEFF];
      type_values(i, vals);
      fwrite(vals, sizeof(double), 3 + ncoeff, fp);
      fwrite(&prefailed[i], sizeof(int), 1, fp);
      const double face_vals[2] = {friction[i], cohesion[i]};
      fwrite(face_vals, sizeof(double), 2, fp);
    }
  }
}

void PairSPHFrac::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  const int ncoeff = fmodel->ncoeff;
  for (int i = 1; i <= atom->ntypes; i++) {
    if (me == 0) utils::sfread(FLERR, &setflag[i][i], sizeof(int), 1, fp, nullptr, error);
    MPI_Bcast(&setflag[i][i], 1, MPI_INT, 0, world);
    if (setflag[i][i]) {
      double vals[3 + FAILURE_MAXCOEFF];
      if (me == 0) {
        utils::sfread(FLERR, vals, sizeof(double), 3 + ncoeff, fp, nullptr, error);
        utils::sfread(FLERR, &prefailed[i], sizeof(int), 1, fp, nullptr, error);
      }
      double face_vals[2] = {0.0, 0.0};
      if (me == 0 && restart_format != RESTART_VERSION_NOFACES)
        utils::sfread(FLERR, face_vals, sizeof(double), 2, fp, nullptr, error);
      MPI_Bcast(vals, 3 + ncoeff, MPI_DOUBLE, 0, world);
      MPI_Bcast(&prefailed[i], 1, MPI_INT, 0, world);
      MPI_Bcast(face_vals, 2, MPI_DOUBLE, 0, world);
      friction[i] = face_vals[0];
      cohesion[i] = face_vals[1];
      rho0[i] = vals[0];
      youngs[i] = vals[1];
      poisson[i] = vals[2];
      fpar[i] = FailureParams();
      fpar[i].model = fmodel;
      for (int k = 0; k < ncoeff; k++) fpar[i].coeff[k] = vals[3 + k];
    }
  }
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i + 1; j <= atom->ntypes; j++) setflag[i][j] = setflag[i][i] && setflag[j][j];
  // the settings the resumed run is compared with at its first init
  restart_ref = restart_settings();
  restart_check = 1;
}

/* ----------------------------------------------------------------------
   restart settings, format 2: marker "SPHF", version, then counted blocks
   (doubles, ints, failgroup name, failure model name and its per-type
   coefficient count, fissure segments).  Files of the first release have no
   marker and are refused, as are other versions or counts.
------------------------------------------------------------------------- */

namespace {
// the real and integer settings of restart format 2 in file order (restart_values()), by name;
// nullptr: the clock base, which is state, not a setting
// (format 2, read too: the first RESTART_NREAL_NOFACES reals, without hetero and faces, which are
// then off)
constexpr int RESTART_NREAL = 14, RESTART_NINT = 5;
constexpr int RESTART_NREAL_NOFACES = 10;
const char *const RESTART_REAL_NAMES[RESTART_NREAL] = {"h", "visc alpha", "visc beta", "astress epsilon",
                                                        "astress n", "contact", "cfl", nullptr, nullptr,
                                                        "crackcut", "hetero m", "hetero corr", "hetero seed",
                                                        "faces"};
const char *const RESTART_INT_NAMES[RESTART_NINT] = {"kernel", "plane", "correct", "failure", "dtcheck"};
// settings a resumed run may change: numerical controls of the time step check
bool changeable_on_resume(const std::string &name)
{
  return name == "cfl" || name == "dtcheck";
}

void write_string(FILE *fp, const std::string &str)
{
  const int n = str.size() + 1;
  fwrite(&n, sizeof(int), 1, fp);
  fwrite(str.c_str(), sizeof(char), n, fp);
}
}    // namespace

void PairSPHFrac::restart_values(double *dvals, int *ivals) const
{
  const double d[RESTART_NREAL] = {h,        alpha,    beta,        eps_as,      npow,
                                   contact,  cfl,      clock_t0,    (double) clock_step0,
                                   crackcut, hetero_m, hetero_corr, hetero_seed, faces};
  const int iv[RESTART_NINT] = {kernel, plane, static_cast<int>(correct), failure_on, static_cast<int>(dtcheck)};
  for (int k = 0; k < RESTART_NREAL; k++) dvals[k] = d[k];
  for (int k = 0; k < RESTART_NINT; k++) ivals[k] = iv[k];
}

// per type (write_restart, restart_settings): rho0 E nu, then the coefficients of the selected
// criterion in its table order (converted by name where pair_coeff gave them for another one)
void PairSPHFrac::type_values(int i, double *vals) const
{
  vals[0] = rho0[i];
  vals[1] = youngs[i];
  vals[2] = poisson[i];
  FailureParams p = fpar[i];
  if (p.model != fmodel) {
    const std::string bad = failure_convert_coeffs(fpar[i], *fmodel, p);
    if (!bad.empty()) error->one(FLERR, "pair sphfrac: pair_coeff of type {} {}", i, bad);
  }
  for (int k = 0; k < fmodel->ncoeff; k++) vals[3 + k] = p.coeff[k];
}

/* ----------------------------------------------------------------------
   the settings a restart file keeps (write_restart: the same values), by
   name, with the exact value (key) and the value as the input gives it
------------------------------------------------------------------------- */

std::vector<PairSPHFrac::NamedSetting> PairSPHFrac::restart_settings() const
{
  std::vector<NamedSetting> out;
  auto add = [&](const std::string &name, const std::string &key, const std::string &shown) {
    out.push_back({name, key, shown});
  };
  auto exact = [](double v) { return fmt::format("{:.17g}", v); };
  auto num = [](double v) { return fmt::format("{:.10g}", v); };
  auto num_or_no = [&](double v) { return v == 0.0 ? std::string("no") : num(v); };
  double dvals[RESTART_NREAL];
  int ivals[RESTART_NINT];
  restart_values(dvals, ivals);
  for (int k = 0; k < RESTART_NREAL; k++) {
    if (!RESTART_REAL_NAMES[k]) continue;
    const std::string name = RESTART_REAL_NAMES[k];
    const bool or_no = name == "contact" || name == "crackcut" || name == "faces" || name.compare(0, 6, "hetero") == 0;
    add(name, exact(dvals[k]), or_no ? num_or_no(dvals[k]) : num(dvals[k]));
  }
  // in restart_values() order: kernel, plane, correct, failure_on, dtcheck
  const char *const *words[RESTART_NINT] = {KERNEL_WORDS, PLANE_WORDS, CORRECT_WORDS, YESNO_WORDS, DTCHECK_WORDS};
  const int nwords[RESTART_NINT] = {word_count(KERNEL_WORDS), word_count(PLANE_WORDS), word_count(CORRECT_WORDS),
                                    word_count(YESNO_WORDS), word_count(DTCHECK_WORDS)};
  for (int k = 0; k < RESTART_NINT; k++) {
    const int v = ivals[k];
    add(RESTART_INT_NAMES[k], std::to_string(v), (v >= 0 && v < nwords[k]) ? words[k][v] : std::to_string(v));
  }
  add("failgroup", failgroup, failgroup);
  add("failure criterion", fmodel->name, fmodel->name);
  // fissures: every coordinate
  const int nseg = seg.size() / segstride;
  std::string key = std::to_string(segstride) + ":";
  for (double v : seg) key += exact(v) + " ";
  add("fissures", key,
      nseg ? fmt::format("{} {}", nseg, segstride == SPHFRAC_NS::DISC_STRIDE ? "discs" : "segments")
           : std::string("none"));
  // per type: coefficients set or not, rho0 E nu, the model's coefficients, prefailed
  const int ncoeff = fmodel->ncoeff;
  for (int i = 1; i <= atom->ntypes; i++) {
    const std::string of = fmt::format(" of type {}", i);
    const int set = allocated ? setflag[i][i] : 0;
    add("pair_coeff" + of, std::to_string(set), set ? "set" : "not set");
    if (!set) continue;
    double vals[3 + FAILURE_MAXCOEFF];
    type_values(i, vals);
    const char *names[3] = {"rho0", "E", "nu"};
    for (int k = 0; k < 3; k++) add(names[k] + of, exact(vals[k]), num(vals[k]));
    for (int k = 0; k < ncoeff; k++) {
      // as pair_coeff gives it: the criterion's token and unscaled value (phi in degrees), a
      // keyword coefficient not given as none
      const FailureCoeff &c = fmodel->coeffs[k];
      const double v = vals[3 + k];
      const std::string shown = (c.keyword && v == 0.0) ? std::string("none") : num(v / c.scale);
      add(c.token + of, exact(v), shown);
    }
    add("prefailed" + of, std::to_string(prefailed[i]), prefailed[i] ? "yes" : "no");
    add("friction" + of, exact(friction[i]), num(friction[i]));
    add("cohesion" + of, exact(cohesion[i]), num(cohesion[i]));
  }
  return out;
}

/* ----------------------------------------------------------------------
   first init after read_restart: the settings in force (the restart's, or
   those of a pair_style / pair_coeff given after read_restart) against the
   restart's. The state of a resumed run was produced with the restart's
   settings; continuing it under others would label the result with
   settings that did not produce it, so a changed setting is an error.
   Numerical controls that leave the state alone (cfl, dtcheck) may change.
------------------------------------------------------------------------- */

void PairSPHFrac::check_resumed_settings()
{
  restart_check = 0;
  const std::vector<NamedSetting> now = restart_settings();
  auto find = [](const std::vector<NamedSetting> &list, const std::string &name) -> const NamedSetting * {
    for (const auto &e : list)
      if (e.name == name) return &e;
    return nullptr;
  };
  std::vector<std::string> changed, applied;
  auto compare = [&](const NamedSetting *ref, const NamedSetting *cur, const std::string &name) {
    const std::string was = ref ? ref->shown : std::string("none"), is = cur ? cur->shown : std::string("none");
    if (ref && cur && ref->key == cur->key) return;
    // a value not kept for the restart's criterion (KIc of mohr/coulomb) and not given now
    if ((!ref || !cur) && was == is) return;
    std::string what = fmt::format("{}: {} in the restart, {} now", name, was, is);
    if (was == is) what += " (different values)";
    if (changeable_on_resume(name)) applied.push_back(what);
    else changed.push_back(what);
  };
  for (const auto &ref : restart_ref) compare(&ref, find(now, ref.name), ref.name);
  for (const auto &cur : now)
    if (!find(restart_ref, cur.name)) compare(nullptr, &cur, cur.name);
  if (!changed.empty()) {
    std::string list;
    for (const auto &c : changed) list += (list.empty() ? "" : "; ") + c;
    error->all(FLERR, "pair sphfrac: the settings after read_restart differ from those the restart file was "
               "written with: {}. The resumed state was produced with the restart's settings, and a run that "
               "continued it under others would report results for settings that did not produce them: give "
               "the settings of the run that wrote the restart (the same -var values), or start a new run from "
               "the data file (only cfl, dtcheck and energycheck may change on resume)", list);
  }
  if (comm->me == 0)
    for (const auto &a : applied) utils::logmesg(lmp, "pair sphfrac: resumed with a changed setting, applied: {}\n", a);
}

void PairSPHFrac::write_restart_settings(FILE *fp)
{
  const int head[2] = {RESTART_MAGIC, RESTART_VERSION};
  fwrite(head, sizeof(int), 2, fp);
  // the simulated time is kept here (LAMMPS' own 'time' does not survive a restart in every
  // version): the clock base, so that the resumed run computes the same times bit for bit
  sync_clock(update->ntimestep);
  const int nd = RESTART_NREAL, ni = RESTART_NINT;
  double dvals[nd];
  int ivals[ni];
  restart_values(dvals, ivals);
  const int counts[2] = {nd, ni};
  fwrite(counts, sizeof(int), 2, fp);
  fwrite(dvals, sizeof(double), nd, fp);
  fwrite(ivals, sizeof(int), ni, fp);
  write_string(fp, failgroup);
  write_string(fp, fmodel->name);
  fwrite(&fmodel->ncoeff, sizeof(int), 1, fp);
  // number of segments, or minus the number of discs
  int nseg = seg.size() / segstride;
  int tag = (segstride == SPHFRAC_NS::DISC_STRIDE) ? -nseg : nseg;
  fwrite(&tag, sizeof(int), 1, fp);
  if (nseg) fwrite(seg.data(), sizeof(double), segstride * nseg, fp);
}

void PairSPHFrac::read_restart_settings(FILE *fp)
{
  const int me = comm->me;
  int head[4] = {0, 0, 0, 0};
  if (me == 0) utils::sfread(FLERR, head, sizeof(int), 2, fp, nullptr, error);
  MPI_Bcast(head, 2, MPI_INT, 0, world);
  if (head[0] != RESTART_MAGIC)
    error->all(FLERR, "pair sphfrac: the restart file has no USER-SPHFRAC format marker: it was written by the "
               "first release (format 1, without version) or is damaged; this build reads format {} only. "
               "Start again from the data file", RESTART_VERSION);
  if (head[1] != RESTART_VERSION && head[1] != RESTART_VERSION_NOFACES)
    error->all(FLERR, "pair sphfrac: the restart file has format version {}, this build reads versions {} and {} "
               "only", head[1], RESTART_VERSION_NOFACES, RESTART_VERSION);
  restart_format = head[1];
  const int nd = (restart_format == RESTART_VERSION_NOFACES) ? RESTART_NREAL_NOFACES : RESTART_NREAL;
  const int ni = RESTART_NINT;
  if (me == 0) utils::sfread(FLERR, head + 2, sizeof(int), 2, fp, nullptr, error);
  MPI_Bcast(head + 2, 2, MPI_INT, 0, world);
  if (head[2] != nd || head[3] != ni)
    error->all(FLERR, "pair sphfrac: the restart file has {} real and {} integer settings, format {} has {} and {}: "
               "the file is damaged", head[2], head[3], restart_format, nd, ni);
  double dvals[RESTART_NREAL];
  int ivals[ni];
  for (int k = 0; k < RESTART_NREAL; k++) dvals[k] = 0.0;
  if (me == 0) {
    utils::sfread(FLERR, dvals, sizeof(double), head[2], fp, nullptr, error);
    utils::sfread(FLERR, ivals, sizeof(int), ni, fp, nullptr, error);
  }
  MPI_Bcast(dvals, nd, MPI_DOUBLE, 0, world);
  MPI_Bcast(ivals, ni, MPI_INT, 0, world);
  auto read_string = [&]() {
    int n = 0;
    if (me == 0) utils::sfread(FLERR, &n, sizeof(int), 1, fp, nullptr, error);
    MPI_Bcast(&n, 1, MPI_INT, 0, world);
    if (n < 1 || n > 4096) error->all(FLERR, "pair sphfrac: the restart file is damaged (string length {})", n);
    std::vector<char> buf(n);
    if (me == 0) utils::sfread(FLERR, buf.data(), sizeof(char), n, fp, nullptr, error);
    MPI_Bcast(buf.data(), n, MPI_CHAR, 0, world);
    buf[n - 1] = '\0';
    return std::string(buf.data());
  };
  failgroup = read_string();
  const std::string model = read_string();
  int ncoeff = 0, nseg = 0;
  if (me == 0) utils::sfread(FLERR, &ncoeff, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&ncoeff, 1, MPI_INT, 0, world);
  fmodel = find_failure_model(model.c_str());
  if (!fmodel)
    error->all(FLERR, "pair sphfrac: the restart file uses failure criterion '{}', which this build does not know",
               model);
  if (ncoeff != fmodel->ncoeff)
    error->all(FLERR, "pair sphfrac: the restart file stores {} per-type coefficients for failure {}, this build "
               "uses {}: incompatible file", ncoeff, model, fmodel->ncoeff);
  if (me == 0) utils::sfread(FLERR, &nseg, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&nseg, 1, MPI_INT, 0, world);
  segstride = (nseg < 0) ? SPHFRAC_NS::DISC_STRIDE : 4;
  if (nseg < 0) nseg = -nseg;
  seg.resize(segstride * nseg);
  if (me == 0 && nseg) utils::sfread(FLERR, seg.data(), sizeof(double), segstride * nseg, fp, nullptr, error);
  if (nseg) MPI_Bcast(seg.data(), segstride * nseg, MPI_DOUBLE, 0, world);
  h = dvals[0];
  alpha = dvals[1];
  beta = dvals[2];
  eps_as = dvals[3];
  npow = dvals[4];
  contact = dvals[5];
  cfl = dvals[6];
  // the restart header (read before this) has set the step and the timestep
  clock_t0 = dvals[7];
  clock_step0 = (bigint) dvals[8];
  clock_dt = update->dt;
  clock_last = update->ntimestep;
  clock_restored = 1;
  crackcut = dvals[9];
  hetero_m = dvals[10];
  hetero_corr = dvals[11];
  hetero_seed = dvals[12];
  faces = dvals[13];
  const bool known = stored_value(KERNEL_WORDS, ivals[0], kernel) && stored_value(PLANE_WORDS, ivals[1], plane) &&
      stored_value(CORRECT_WORDS, ivals[2], correct) && stored_value(YESNO_WORDS, ivals[3], failure_on) &&
      stored_value(DTCHECK_WORDS, ivals[4], dtcheck);
  if (!known)
    error->all(FLERR, "pair sphfrac: the restart file is damaged: its integer settings kernel {}, plane {}, "
               "correct {}, failure {}, dtcheck {} are not all in range", ivals[0], ivals[1], ivals[2], ivals[3],
               ivals[4]);
}
