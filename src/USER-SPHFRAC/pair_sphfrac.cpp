/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac

   Updated-Lagrangian solid SPH for elastic-brittle rock:
     continuity      drho_i/dt = sum_j m_j v_ij . grad_i I_ij
     velocity grad.  L_i = sum_j V_j (v_j - v_i) (x) grad_i I_ij  [optionally * B_i]
     stress          Hooke + Jaumann rate
     momentum        dv_i/dt = sum_j m_j (s_i/rho_i^2 + s_j/rho_j^2 + T_ij) . grad_i I_ij
   with I_ij = kappa_i kappa_j W_ij, kappa = 1 intact, 0 failed, and
   Mohr-Coulomb failure with a tension cut-off switching kappa to 0.

   Time integration: fix nve integrates x and v; this pair style updates
   density and stress with the half-step velocities at every force call
   (leap-frog), then evaluates the forces with the new state.
------------------------------------------------------------------------- */

#include "pair_sphfrac.h"

#include "fix_sphfrac_platen.h"
#include "fix_sphfrac_pull.h"
#include "sphfrac_compat.h"
#include "sphfrac_failure_models.h"
#include "sphfrac_geometry.h"
#include "sphfrac_kernels.h"
#include "sphfrac_physics.h"
#include "sphfrac_records.h"
#include "sphfrac_simd.h"
#include "pair_sphfrac_loops.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace SPHFRAC_NS;

// default half extent of a failed particle's crack plane, in particle spacings: covers the gaps of
// 45-degree staircase cracks of a square lattice (0.707) and of {111} planes of a cubic one (0.816)
static constexpr double CRACKCUT_DEFAULT_EXTENT = 0.85;
// restart format of the pair style settings (version 1 = first release, without marker)
static constexpr int RESTART_MAGIC = 0x46485053;    // "SPHF"
static constexpr int RESTART_VERSION = 2;

/* ---------------------------------------------------------------------- */

PairSPHFrac::PairSPHFrac(LAMMPS *lmp) :
    Pair(lmp), h(0.0), kernel(KERNEL_CUBIC), planar(PLANE_STRESS), plane_strain(0), alpha(1.0),
    beta(0.0), eps_as(0.3), npow(4.0), correct(1), failure_on(1), fmodel(nullptr), crackcut(0.0), contact(0.0), cfl(0.3),
    dtcheck(2), energycheck(1), clock_t0(0.0), clock_step0(0), clock_last(-1), clock_dt(0.0), failgroup("all"), failbit(1), segstride(4), rho0(nullptr), youngs(nullptr), poisson(nullptr),
    fpar(nullptr), prefailed(nullptr), lam(nullptr), shear(nullptr),
    cp(nullptr), dp(nullptr), wdp(nullptr), iwdp(nullptr), acbar(nullptr), dt_stable(0.0), cpmax(0.0), dim(2),
    nmax(0), acc(nullptr), Bg(nullptr), vsetup(nullptr), comm_vh(0), comm_corr(0), rstore(nullptr),
    rstore_ok(nullptr), rstore_on(0), cache_valid(0), list_epoch(0), near_epoch(-1), near_all(1), near_enabled(1), near_builds(0), idx_rho(-1),
    idx_mode(-1), idx_tfail(-1), idx_kappa(-1), radius_max(0.0), sigt_min(0.0), binsize(0.0),
    ncracked_built(-1), recheck_cuts(0), time_compute(0.0), time_nonlocal(0.0), time_crackcut(0.0),
    clock_restored(0), restart_check(0), spacing_checked(0), energy_ref(0.0), work_ref(0.0), esum_ready(0)
{
  fmodel = find_failure_model("mohr/coulomb");
  single_enable = 0;
  restartinfo = 1;
  writedata = 0;    // material lives in pair_coeff lines of the input deck
  one_coeff = 0;
  manybody_flag = 0;
  no_virial_fdotr_compute = 1;
  comm_forward = 11;
  comm_reverse = AccRec<3>::N;    // 3D accumulators: L 9, M 6, drho 1
  comm_chosen = 0;
  loops = nullptr;    // chosen at init (choose_isa)
  bonds_stale = 1;
  rpk = fpk = nullptr;    // (rate_prepare, force_prepare)
  for (int k = 0; k < 6; k++) idx_s[k] = -1;
  for (int k = 0; k < 3; k++) idx_cn[k] = idx_vh[k] = -1;
}

/* ---------------------------------------------------------------------- */

PairSPHFrac::~PairSPHFrac()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(rho0);
    memory->destroy(youngs);
    memory->destroy(poisson);
    delete[] fpar;
    memory->destroy(prefailed);
    memory->destroy(lam);
    memory->destroy(shear);
    memory->destroy(cp);
    memory->destroy(dp);
    memory->destroy(wdp);
    memory->destroy(iwdp);
    memory->destroy(acbar);
  }
  memory->destroy(acc);
  memory->destroy(Bg);
  memory->destroy(vsetup);
  memory->destroy(rstore);
  memory->destroy(rstore_ok);
}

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
  memory->create(lam, n + 1, "pair:lam");
  memory->create(shear, n + 1, "pair:shear");
  memory->create(cp, n + 1, "pair:cp");
  memory->create(dp, n + 1, "pair:dp");
  memory->create(wdp, n + 1, n + 1, "pair:wdp");
  memory->create(iwdp, n + 1, n + 1, "pair:iwdp");
  memory->create(acbar, n + 1, n + 1, "pair:acbar");
  for (int i = 0; i <= n; i++) prefailed[i] = 0;
}

/* ----------------------------------------------------------------------
   pair_style sphfrac h VALUE [keyword value ...]
------------------------------------------------------------------------- */

void PairSPHFrac::settings(int narg, char **arg)
{
  if (narg < 2) error->all(FLERR, "Illegal pair_style sphfrac command: expected 'h <smoothing length>' and optional keywords");

  h = 0.0;
  kernel = KERNEL_CUBIC;
  plane_strain = 0;
  alpha = 1.0;
  beta = 0.0;
  eps_as = 0.3;
  npow = 4.0;
  correct = 1;
  failure_on = 1;
  fmodel = find_failure_model("mohr/coulomb");
  crackcut = 0.0;
  contact = 0.0;
  cfl = 0.3;
  dtcheck = 2;
  energycheck = 1;
  failgroup = "all";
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
      if (strcmp(arg[iarg + 1], "cubic") == 0) kernel = KERNEL_CUBIC;
      else if (strcmp(arg[iarg + 1], "wendland") == 0) kernel = KERNEL_WENDLAND;
      else error->all(FLERR, "Illegal pair_style sphfrac kernel '{}': expected cubic or wendland", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "plane") == 0) {
      need(1, kw);
      if (strcmp(arg[iarg + 1], "stress") == 0) plane_strain = 0;
      else if (strcmp(arg[iarg + 1], "strain") == 0) plane_strain = 1;
      else error->all(FLERR, "Illegal pair_style sphfrac plane '{}': expected stress or strain", arg[iarg + 1]);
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
      if (strcmp(arg[iarg + 1], "full") == 0) correct = 2;
      else if (strcmp(arg[iarg + 1], "yes") == 0) correct = 1;
      else if (strcmp(arg[iarg + 1], "no") == 0) correct = 0;
      else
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
    } else if (strcmp(kw, "cfl") == 0) {
      need(1, kw);
      cfl = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(cfl > 0.0) || cfl > 1.0)
        error->all(FLERR, "Illegal pair_style sphfrac cfl {}: allowed 0 < cfl <= 1", cfl);
      iarg += 2;
    } else if (strcmp(kw, "dtcheck") == 0) {
      need(1, kw);
      if (strcmp(arg[iarg + 1], "error") == 0) dtcheck = 2;
      else if (strcmp(arg[iarg + 1], "warn") == 0) dtcheck = 1;
      else if (strcmp(arg[iarg + 1], "no") == 0) dtcheck = 0;
      else error->all(FLERR, "Illegal pair_style sphfrac dtcheck '{}': expected error, warn or no", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "energycheck") == 0) {
      need(1, kw);
      energycheck = yesno(kw, arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(kw, "fissures") == 0) {
      need(1, kw);
      read_fissure_file(arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Illegal pair_style sphfrac keyword '{}': allowed h, kernel, plane, visc, astress, "
                 "correct, failure, crackcut, failgroup, contact, cfl, dtcheck, energycheck, fissures", kw);
    }
  }
  if (!have_h) error->all(FLERR, "Illegal pair_style sphfrac command: the smoothing length 'h <value>' is required");
  if (plane_strain && domain->dimension == 3)
    error->all(FLERR, "Illegal pair_style sphfrac plane strain: plane stress/strain apply to dimension 2 only");
  create_state_fix();
}

/* ----------------------------------------------------------------------
   fissure file: '#' comments, then either lines 'x1 y1 x2 y2' (2D segments;
   in 3D extruded along z) or lines 'xc yc zc nx ny nz R' (3D discs: centre,
   normal, radius), not mixed
------------------------------------------------------------------------- */

void PairSPHFrac::read_fissure_file(const std::string &file)
{
  seg.clear();
  segstride = 4;
  int nseg = 0;
  int err = 0;
  std::string errmsg;
  if (comm->me == 0) {
    FILE *fp = fopen(file.c_str(), "r");
    if (!fp) {
      err = 1;
      errmsg = fmt::format("cannot open fissure file '{}': {}", file, utils::getsyserror());
    } else {
      char line[1024];
      int lineno = 0, kind = 0;
      while (fgets(line, sizeof(line), fp)) {
        lineno++;
        char *hash = strchr(line, '#');
        if (hash) *hash = '\0';
        double v[7];
        char extra[2];
        const int nread = sscanf(line, "%lg %lg %lg %lg %lg %lg %lg %1s", &v[0], &v[1], &v[2], &v[3], &v[4],
                                 &v[5], &v[6], extra);
        if (nread <= 0) continue;
        if (nread != 4 && nread != 7) {
          err = 1;
          errmsg = fmt::format("fissure file '{}' line {}: expected 4 numbers 'x1 y1 x2 y2' (segment) or 7 "
                               "numbers 'xc yc zc nx ny nz R' (3D disc)", file, lineno);
          break;
        }
        if (kind && nread != kind) {
          err = 1;
          errmsg = fmt::format("fissure file '{}' line {}: {} numbers after lines with {}; segments and discs "
                               "cannot be mixed", file, lineno, nread, kind);
          break;
        }
        kind = nread;
        bool finite = true;
        for (int k = 0; k < kind; k++) finite = finite && std::isfinite(v[k]);
        if (!finite) {
          err = 1;
          errmsg = fmt::format("fissure file '{}' line {}: coordinates must be finite numbers", file, lineno);
          break;
        }
        if (kind == 7 && domain->dimension != 3) {
          err = 1;
          errmsg = fmt::format("fissure file '{}' line {}: disc fissures (7 numbers) need dimension 3", file,
                               lineno);
          break;
        }
        if (kind == 7 && !SPHFRAC_NS::normalise_disc(v)) {
          err = 1;
          errmsg = fmt::format("fissure file '{}' line {}: disc needs a non-zero normal and a radius > 0", file,
                               lineno);
          break;
        }
        for (int k = 0; k < kind; k++) seg.push_back(v[k]);
      }
      fclose(fp);
      if (kind) segstride = kind;
    }
    nseg = seg.size() / segstride;
  }
  MPI_Bcast(&err, 1, MPI_INT, 0, world);
  if (err) {
    int n = errmsg.size() + 1;
    MPI_Bcast(&n, 1, MPI_INT, 0, world);
    std::vector<char> buf(n);
    if (comm->me == 0) memcpy(buf.data(), errmsg.c_str(), n);
    MPI_Bcast(buf.data(), n, MPI_CHAR, 0, world);
    error->all(FLERR, "Illegal pair_style sphfrac fissures: {}", buf.data());
  }
  MPI_Bcast(&nseg, 1, MPI_INT, 0, world);
  MPI_Bcast(&segstride, 1, MPI_INT, 0, world);
  seg.resize(segstride * nseg);
  if (nseg) MPI_Bcast(seg.data(), segstride * nseg, MPI_DOUBLE, 0, world);
  if (comm->me == 0)
    utils::logmesg(lmp, "pair sphfrac: read {} fissure {} from {}\n", nseg,
                   segstride == 7 ? "discs" : "segments", file);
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
  for (int iarg = 5 + npos; iarg < narg; iarg++) {
    if (strcmp(arg[iarg], "prefailed") == 0) pre_one = 1;
    else kw.push_back(arg[iarg]);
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

// the loops of the build's default target (the other sets are compiled in their own units,
// sphfrac_isa_unit.h)
const PairSPHFrac::LoopSet &PairSPHFrac::loops_generic()
{
  static const LoopSet set = make_loop_set<ISA_GENERIC>(
      "generic", "of the default instruction set", "default", true, []() { return true; });
  return set;
}

// every set of pair loops, least preferred first: adding an instruction set is one unit
// (pair_sphfrac_<name>.cpp over sphfrac_isa_unit.h), its line here and its ISA_* value
const std::vector<const PairSPHFrac::LoopSet *> &PairSPHFrac::loop_sets()
{
  static const std::vector<const LoopSet *> sets = {&loops_generic(), &loops_avx2(), &loops_fma(),
                                                    &loops_avx512()};
  return sets;
}

// the pair loops' instruction set: SPHFRAC_ISA = auto (default: the most preferred set that is
// compiled in and that the processor runs) or the name of a set
void PairSPHFrac::choose_isa()
{
  const char *env = getenv("SPHFRAC_ISA");
  const std::string want = (env && *env) ? env : "auto";
  const std::vector<const LoopSet *> &sets = loop_sets();
  const LoopSet *chosen = nullptr;
  std::string names = "auto";
  for (const LoopSet *s : sets) {
    names += std::string(", ") + s->name;
    if (want == s->name) chosen = s;
  }
  if (want != "auto" && !chosen)
    error->all(FLERR, "pair sphfrac: environment variable SPHFRAC_ISA = '{}' is not one of {}", want, names);
  if (chosen) {
    if (!chosen->compiled || !chosen->cpu_has())
      error->all(FLERR, "pair sphfrac: SPHFRAC_ISA = {}, but the {} pair loops are {}", want, chosen->needs,
                 chosen->compiled ? "not supported by this processor" : "not compiled in (x86-64 with GCC only)");
  } else {
    for (const LoopSet *s : sets)
      if (s->compiled && s->cpu_has()) chosen = s;
  }
  if (chosen != loops && comm->me == 0) utils::logmesg(lmp, "pair sphfrac: pair loops {}\n", chosen->log);
  loops = chosen;
}

void PairSPHFrac::init_style()
{
  dim = domain->dimension;
  if (restart_check) check_resumed_settings();
  choose_isa();
  // diagnostic: SPHFRAC_NEARLIST=off makes the rate loop read the whole neighbor list (the same
  // results, for checks); on (or unset) is the default
  const char *near_env = getenv("SPHFRAC_NEARLIST");
  const std::string near_want = (near_env && *near_env) ? near_env : "on";
  if (near_want != "on" && near_want != "off")
    error->all(FLERR, "pair sphfrac: environment variable SPHFRAC_NEARLIST = '{}' is not one of on, off", near_want);
  const int want_near = (near_want == "on");
  if (want_near != near_enabled) near_epoch = -1;
  near_enabled = want_near;
  planar = (dim == 3) ? SOLID_3D : (plane_strain ? PLANE_STRAIN : PLANE_STRESS);
  sync_clock(update->ntimestep);
  if (plane_strain && dim == 3)
    error->all(FLERR, "pair sphfrac: plane strain applies to dimension 2 only");
  if (!comm->ghost_velocity)
    error->all(FLERR, "pair sphfrac requires ghost velocities: use 'comm_modify vel yes'");
  if (atom->rmass_flag)
    error->all(FLERR, "pair sphfrac uses per-type masses: per-atom masses (rmass) are not supported");
  if (atom->tag_enable == 0) error->all(FLERR, "pair sphfrac requires atom IDs");

  const int ig = group->find(failgroup);
  if (ig < 0) error->all(FLERR, "pair sphfrac: failgroup '{}' no longer exists", failgroup);
  failbit = group->bitmask[ig];

  // internal per-atom state; restored automatically from a restart file
  create_state_fix();
  find_state_fields();
  check_atoms();
  // the package's loading devices, whose work enters the blow-up check
  pulls.clear();
  platens.clear();
  for (int k = 0; k < modify->nfix; k++) {
    if (strcmp(modify->fix[k]->style, "sphfrac/pull") == 0)
      pulls.push_back(dynamic_cast<FixSPHFracPull *>(modify->fix[k]));
    if (strcmp(modify->fix[k]->style, "sphfrac/platen") == 0)
      platens.push_back(dynamic_cast<FixSPHFracPlaten *>(modify->fix[k]));
  }

  // failure criterion: per type, the coefficients of the selected criterion (converted where
  // pair_coeff gave them for another one) and what it derives from them; its own rules (e.g. the
  // toughness of the non-local model) and the averaging radius for the types that can fail: a
  // prefailed type needs none of them
  sigt_min = 0.0;
  radius_max = 0.0;
  for (int t = 1; t <= atom->ntypes; t++) {
    if (!setflag[t][t] || !failure_on) continue;
    FailureParams &fp = fpar[t];
    if (fp.model != fmodel) {
      const std::string bad = failure_convert_coeffs(fp, *fmodel, fp);
      if (!bad.empty()) error->all(FLERR, "pair sphfrac: pair_coeff of type {} {}", t, bad);
    }
    const FailureMaterial mat{youngs[t], poisson[t], planar, dim};
    fmodel->derive(fp, mat);
    if (prefailed[t]) continue;
    const std::string bad = fmodel->validate(fp, t);
    if (!bad.empty()) error->all(FLERR, "pair sphfrac: failure {} {}", fmodel->name, bad);
    sigt_min = (sigt_min == 0.0) ? fp.sigt : MIN(sigt_min, fp.sigt);
    if (!fmodel->nonlocal) continue;
    const double kic = FailureNonlocal::kic(fp, mat);
    const double boxmax = MAX(domain->xprd, MAX(domain->yprd, (dim == 3) ? domain->zprd : 0.0));
    if (fp.radius > boxmax)
      error->all(FLERR, "pair sphfrac: failure {} type {}: averaging radius R = {:.6g} (K_Ic = {:.6g}, sigma_t = "
                 "{:.6g}) exceeds the box size {:.6g}; K_Ic/sigma_t is too large for this specimen",
                 fmodel->name, t, fp.radius, kic, fp.sigt, boxmax);
    radius_max = MAX(radius_max, fp.radius);
    if (comm->me == 0) {
      const double gf = fp.coeff[FailureNonlocal::GF];
      const double dpt = atom->mass_setflag[t] ? pow(atom->mass[t] / rho0[t], 1.0 / dim) : 0.0;
      utils::logmesg(lmp, "pair sphfrac: failure {} type {}: K_Ic = {:.6g}{}, material length l = "
                     "(K_Ic/sigma_t)^2/pi = {:.6g}, averaging radius R = {:.6g} = {:.4g} spacings\n", fmodel->name,
                     t, kic, gf > 0.0 ? fmt::format(" (from G_f = {:.6g})", gf) : std::string(),
                     material_length(kic, fp.sigt), fp.radius, dpt > 0.0 ? fp.radius / dpt : 0.0);
      if (fp.radius < 2.0 * h)
        error->warning(FLERR, "pair sphfrac: averaging radius {:.4g} of type {} is below the kernel support "
                       "2h = {:.4g}: the particle spacing does not resolve the material length and the "
                       "strength of cracked bodies depends on it; refine", fp.radius, t, 2.0 * h);
    }
  }
  ensure_ghost_cutoff();
  ncracked_built = -1;
  comm_forward = (crackcut > 0.0) ? 14 : 11;    // the forward comm of Bg (correct full) has 9

  request_half_list(neighbor, this, instance_me);

  // stable time step from the fastest material
  cpmax = 0.0;
  for (int t = 1; t <= atom->ntypes; t++) {
    if (!setflag[t][t]) continue;
    Elastic el = elastic_constants(youngs[t], poisson[t], rho0[t], planar);
    cpmax = MAX(cpmax, el.cp);
  }
  dt_stable = cfl * h / cpmax;
  if (comm->me == 0)
    utils::logmesg(lmp, "pair sphfrac: h = {:.6g}, support 2h = {:.6g}, max P-wave speed = {:.6g}, "
                   "stable dt (cfl {}) = {:.6g}, dt = {:.6g}\n", h, 2.0 * h, cpmax, cfl, dt_stable, update->dt);
  if (update->dt > dt_stable && dtcheck) {
    const std::string msg = fmt::format("pair sphfrac: timestep {:.6g} exceeds the stable estimate {:.6g} "
                                        "= cfl*h/c_p (cfl {}); reduce the timestep", update->dt, dt_stable, cfl);
    if (dtcheck == 2) error->all(FLERR, msg + " or use 'dtcheck warn'");
    else if (comm->me == 0) error->warning(FLERR, msg);
  }
}

/* ----------------------------------------------------------------------
   the non-local average reaches R beyond a particle, the crack cuts 2h + a
   (a = half extent of a crack plane): ghosts must reach that far (plus the
   skin, as atoms move between re-neighboring), as GPU pair styles do
------------------------------------------------------------------------- */

void PairSPHFrac::ensure_ghost_cutoff()
{
  double need = 0.0;
  if (failure_on && fmodel->nonlocal) need = radius_max;
  if (crackcut > 0.0) {
    double dpmax = 0.0;
    for (int t = 1; t <= atom->ntypes; t++)
      if (setflag[t][t] && atom->mass_setflag[t]) dpmax = MAX(dpmax, pow(atom->mass[t] / rho0[t], 1.0 / dim));
    need = MAX(need, 2.0 * h + crackcut * dpmax);
  }
  if (need <= 2.0 * h) return;
  need += neighbor->skin;
  if (comm->cutghostuser < need) {
    if (comm->me == 0)
      utils::logmesg(lmp, "pair sphfrac: ghost cutoff raised from {:.6g} to {:.6g} (non-local radius / crack "
                     "planes; comm_modify cutoff)\n", MAX(comm->cutghostuser, 2.0 * h + neighbor->skin), need);
    comm->cutghostuser = need;
  }
}

/* ----------------------------------------------------------------------
   internal per-atom state (fix property/atom): created by pair_style, so
   dump custom can use its fields before the first run; after read_restart
   it is created at the first run and then restored from the restart file
------------------------------------------------------------------------- */

void PairSPHFrac::create_state_fix()
{
  Fix *state = SPHFRAC_NS::find_fix(modify, STATE_FIX_ID);
  if (!state)
    state = modify->add_fix(fmt::format("{} all property/atom d_rho d_sxx d_syy d_szz d_sxy d_sxz d_syz "
                                        "i_mode d_tfail d_vhx d_vhy d_vhz d_cnx d_cny d_cnz ghost yes", STATE_FIX_ID));
  // write_data keeps kappa through the user's i_kappa property; the internal state
  // would make the data file unreadable without this fix defined first
  state->wd_section = 0;
}

/* ---------------------------------------------------------------------- */

void PairSPHFrac::find_state_fields()
{
  static const char *snames[6] = {"sxx", "syy", "szz", "sxy", "sxz", "syz"};
  int flag, cols;
  idx_rho = atom->find_custom("rho", flag, cols);
  if (idx_rho < 0 || flag != 1) error->all(FLERR, "pair sphfrac: per-atom field d_rho is missing");
  for (int k = 0; k < 6; k++) {
    idx_s[k] = atom->find_custom(snames[k], flag, cols);
    if (idx_s[k] < 0 || flag != 1) error->all(FLERR, "pair sphfrac: per-atom field d_{} is missing", snames[k]);
  }
  idx_mode = atom->find_custom("mode", flag, cols);
  if (idx_mode < 0 || flag != 0) error->all(FLERR, "pair sphfrac: per-atom field i_mode is missing");
  idx_tfail = atom->find_custom("tfail", flag, cols);
  if (idx_tfail < 0 || flag != 1) error->all(FLERR, "pair sphfrac: per-atom field d_tfail is missing");
  static const char *vnames[3] = {"vhx", "vhy", "vhz"};
  for (int k = 0; k < 3; k++) {
    idx_vh[k] = atom->find_custom(vnames[k], flag, cols);
    if (idx_vh[k] < 0 || flag != 1) error->all(FLERR, "pair sphfrac: per-atom field d_{} is missing", vnames[k]);
  }
  static const char *cnames[3] = {"cnx", "cny", "cnz"};
  for (int k = 0; k < 3; k++) {
    idx_cn[k] = atom->find_custom(cnames[k], flag, cols);
    if (idx_cn[k] < 0 || flag != 1) error->all(FLERR, "pair sphfrac: per-atom field d_{} is missing", cnames[k]);
  }
  idx_kappa = atom->find_custom("kappa", flag, cols);
  if (idx_kappa >= 0 && flag != 0)
    error->all(FLERR, "pair sphfrac: per-atom property 'kappa' must be an integer (i_kappa)");
}

/* ----------------------------------------------------------------------
   atoms without a state yet (new run, new atoms): intact or pre-failed
------------------------------------------------------------------------- */

void PairSPHFrac::init_new_atoms()
{
  int *mode = atom->ivector[idx_mode];
  double *rho = atom->dvector[idx_rho];
  int *kappa = (idx_kappa >= 0) ? atom->ivector[idx_kappa] : nullptr;
  const int *type = atom->type;
  // per atom (its own state only)
  for_pieces(atom->nlocal, [&](int from, int to, int) {
    for (int i = from; i < to; i++) {
      if (mode[i] != MODE_UNSET) continue;
      const int t = type[i];
      rho[i] = rho0[t];
      for (int k = 0; k < 6; k++) atom->dvector[idx_s[k]][i] = 0.0;
      atom->dvector[idx_tfail][i] = -1.0;
      for (int k = 0; k < 3; k++) atom->dvector[idx_cn[k]][i] = 0.0;
      for (int k = 0; k < 3; k++) atom->dvector[idx_vh[k]][i] = atom->v[i][k];
      const int pre = prefailed[t] || (kappa && kappa[i] == 0);
      mode[i] = pre ? MODE_FISSURE : MODE_INTACT;
      if (kappa) kappa[i] = pre ? 0 : 1;
    }
  });
}

/* ---------------------------------------------------------------------- */

void PairSPHFrac::grow_work()
{
  if (atom->nmax <= nmax) {
    if (correct == 2 && !Bg && nmax > 0) {
      memory->create(Bg, nmax, 9, "pair:Bg");
      for (int i = 0; i < nmax; i++)
        for (int k = 0; k < 9; k++) Bg[i][k] = (k % 4 == 0) ? 1.0 : 0.0;
    }
    if (rstore_wanted() && !rstore && nmax > 0) {
      memory->create(rstore, (bigint) nmax * 6, "pair:rstore");
      memory->create(rstore_ok, nmax, "pair:rstore_ok");
    }
    return;
  }
  nmax = atom->nmax;
  memory->destroy(acc);
  // L, M and drho of every atom, contiguous (stride acc_stride(), at most 16)
  memory->create(acc, (bigint) nmax * AccRec<3>::N, "pair:acc");
  memory->destroy(Bg);
  Bg = nullptr;
  memory->destroy(rstore);
  memory->destroy(rstore_ok);
  rstore = nullptr;
  rstore_ok = nullptr;
  grow_work();    // creates Bg (identity, correct full) and rstore (3D artificial stress) at the new size
}

/* ----------------------------------------------------------------------
   flag neighbor pairs whose connecting segment crosses a fissure;
   done when the neighbor list is rebuilt (positions move little in between)
------------------------------------------------------------------------- */

void PairSPHFrac::build_pair_cuts()
{
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double **x = atom->x;
  const int nall = atom->nlocal + atom->nghost;
  const int nseg = seg.size() / segstride;
  const bool discs = (segstride == SPHFRAC_NS::DISC_STRIDE);

  // per atom: is it within reach (cutoff + skin) of any fissure?
  const double reach = 2.0 * h + neighbor->skin;
  const double reach2 = reach * reach;
  std::vector<unsigned char> near(nall, 0);
  for (int i = 0; i < nall; i++)
    for (int k = 0; k < nseg; k++) {
      const double *s = &seg[segstride * k];
      if ((discs ? SPHFRAC_NS::point_disc_dist2(x[i], s)
                 : point_segment_dist2(x[i][0], x[i][1], s[0], s[1], s[2], s[3])) < reach2) {
        near[i] = 1;
        break;
      }
    }

  paircut.assign(pairoff[inum], 0);
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!near[i]) continue;
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!near[j]) continue;
      for (int k = 0; k < nseg; k++) {
        const double *s = &seg[segstride * k];
        if (discs ? SPHFRAC_NS::segment_crosses_disc(x[i], x[j], s)
                  : segments_cross(x[i][0], x[i][1], x[j][0], x[j][1], s[0], s[1], s[2], s[3])) {
          paircut[pairoff[ii] + jj] = 1;
          break;
        }
      }
    }
  }
}

/* ----------------------------------------------------------------------
   crack cuts (crackcut): a failed particle k with a crack normal stops the
   pairs whose segment crosses its crack plane within crackcut spacings of
   it (cracking particles / visibility).  Kept as bit 2 of paircut, rebuilt
   when the neighbor list is rebuilt or a particle (local or ghost) cracked.
------------------------------------------------------------------------- */

int PairSPHFrac::count_cracked()
{
  const int nall = atom->nlocal + atom->nghost;
  const int *mode = atom->ivector[idx_mode];
  std::vector<int> part(work_pieces(), 0);
  for_pieces(nall, [&](int from, int to, int piece) {
    int n = 0;
    for (int i = from; i < to; i++) n += (mode[i] == MODE_TENSILE || mode[i] == MODE_SHEAR);
    part[piece] = n;
  });
  int n = 0;
  for (int c : part) n += c;
  return n;
}

void PairSPHFrac::build_crack_cuts()
{
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double **x = atom->x;
  const int *type = atom->type;
  const int *mode = atom->ivector[idx_mode];
  const int nall = atom->nlocal + atom->nghost;
  const double *cn[3] = {atom->dvector[idx_cn[0]], atom->dvector[idx_cn[1]], atom->dvector[idx_cn[2]]};

  if ((int) paircut.size() != pairoff[inum]) paircut.assign(pairoff[inum], 0);
  for (auto &c : paircut) c &= ~2;
  ncracked_built = count_cracked();
  if (ncracked_built == 0) return;

  // cracked particles with a normal, binned
  std::vector<int> cracked;
  double amax = 0.0;
  for (int k = 0; k < nall; k++) {
    if (!(mode[k] == MODE_TENSILE || mode[k] == MODE_SHEAR)) continue;
    if (cn[0][k] == 0.0 && cn[1][k] == 0.0 && cn[2][k] == 0.0) continue;
    cracked.push_back(k);
    amax = MAX(amax, crackcut * dp[type[k]]);
  }
  if (cracked.empty()) return;
  const double reach = 2.0 * h + neighbor->skin + amax;
  const double reach2 = reach * reach;
  double lo[3] = {x[cracked[0]][0], x[cracked[0]][1], x[cracked[0]][2]}, hi[3] = {lo[0], lo[1], lo[2]};
  for (int k : cracked)
    for (int d = 0; d < 3; d++) {
      lo[d] = MIN(lo[d], x[k][d]);
      hi[d] = MAX(hi[d], x[k][d]);
    }
  int nb[3];
  long ntot = 1;
  for (int d = 0; d < 3; d++) {
    nb[d] = (d < dim) ? (int) floor((hi[d] - lo[d]) / reach) + 1 : 1;
    ntot *= nb[d];
  }
  std::vector<int> head(ntot, -1), next(cracked.size(), -1);
  auto cellof = [&](const double *p, int c[3]) {
    for (int d = 0; d < 3; d++) c[d] = (d < dim) ? (int) floor((p[d] - lo[d]) / reach) : 0;
  };
  for (int q = (int) cracked.size() - 1; q >= 0; q--) {
    int c[3];
    cellof(x[cracked[q]], c);
    const long b = ((long) c[2] * nb[1] + c[1]) * nb[0] + c[0];
    next[q] = head[b];
    head[b] = q;
  }
  // per atom i of the list: the cracked particles within reach
  std::vector<int> near;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (mode[i] != MODE_INTACT) continue;
    near.clear();
    int c[3];
    cellof(x[i], c);
    for (int cz = MAX(0, c[2] - 1); cz <= MIN(nb[2] - 1, c[2] + 1); cz++)
      for (int cy = MAX(0, c[1] - 1); cy <= MIN(nb[1] - 1, c[1] + 1); cy++)
        for (int cx = MAX(0, c[0] - 1); cx <= MIN(nb[0] - 1, c[0] + 1); cx++)
          for (int q = head[((long) cz * nb[1] + cy) * nb[0] + cx]; q >= 0; q = next[q]) {
            const int k = cracked[q];
            const double dx = x[i][0] - x[k][0], dy = x[i][1] - x[k][1], dz = x[i][2] - x[k][2];
            if (dx * dx + dy * dy + dz * dz < reach2) near.push_back(k);
          }
    if (near.empty()) continue;
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (mode[j] != MODE_INTACT) continue;
      for (int k : near) {
        const double nk[3] = {cn[0][k], cn[1][k], cn[2][k]};
        if (pair_crosses_crack(x[i], x[j], x[k], nk, crackcut * dp[type[k]])) {
          paircut[pairoff[ii] + jj] |= 2;
          break;
        }
      }
    }
  }
}

/* ----------------------------------------------------------------------
   the near list of the rate loop (see pair_sphfrac.h)
------------------------------------------------------------------------- */

// margin beyond the support, as a fraction of 2h: a narrow shell, so that the list entries of the
// neighbor skin (0.3 spacings and more) mostly stay out, and builds are rare (an intact particle
// moving 1 % of 2h since the last one)
static constexpr double NEAR_MARGIN = 0.02;

bool PairSPHFrac::near_moved() const
{
  const double half = 0.5 * NEAR_MARGIN * 2.0 * h, lim2 = half * half;
  double **x = atom->x;
  const int *mode = atom->ivector[idx_mode];
  const int nall = atom->nlocal + atom->nghost;
  if ((int) near_x0.size() < 3 * nall) return true;
  bool moved = false;
  // (failed particles enter no pair of the rate loop: their motion does not matter)
  for (int i = 0; i < nall; i++) {
    const double dx = x[i][0] - near_x0[3 * i], dy = x[i][1] - near_x0[3 * i + 1], dz = x[i][2] - near_x0[3 * i + 2];
    moved |= (mode[i] == MODE_INTACT) & (dx * dx + dy * dy + dz * dz > lim2);
  }
  return moved;
}

void PairSPHFrac::update_near_list()
{
  if (near_epoch == list_epoch && (near_all || !near_moved())) return;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double **x = atom->x;
  const int nall = atom->nlocal + atom->nghost;
  const double rn = 2.0 * h * (1.0 + NEAR_MARGIN), rn2 = near_enabled ? rn * rn : INFINITY;
  near_off.assign(inum + 1, 0);
  near_j.resize(pairoff[inum]);
  near_pos.resize(pairoff[inum]);
  int n = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      near_j[n] = j;
      near_pos[n] = jj;
      n += (dx * dx + dy * dy + dz * dz < rn2);
    }
    near_off[ii + 1] = n;
  }
  near_all = (n == pairoff[inum]);
  if (!near_all) {
    near_x0.resize(3 * (size_t) nall);
    for (int i = 0; i < nall; i++)
      for (int k = 0; k < 3; k++) near_x0[3 * i + k] = x[i][k];
  }
  near_epoch = list_epoch;
  near_builds++;
}

/* ---------------------------------------------------------------------- */

void PairSPHFrac::compute(int eflag, int vflag)
{
  const double t_start = MPI_Wtime();
  ev_init(eflag, vflag);
  grow_work();
  find_state_fields();
  // the set-up checks of the specimen (spacing against h, mass against rho0) are for new particles:
  // a state restored from a restart file (every particle has one) was checked when its first run
  // began, and a damaged one (fragments) would not pass them
  if (update->setupflag && !spacing_checked) {
    const int *mode = atom->ivector[idx_mode];
    int nnew = 0, nnew_all = 0;
    for (int i = 0; i < atom->nlocal; i++) nnew += (mode[i] == MODE_UNSET);
    MPI_Allreduce(&nnew, &nnew_all, 1, MPI_INT, MPI_SUM, world);
    if (nnew_all == 0) spacing_checked = 1;
  }
  init_new_atoms();

  // per-pair arrays aligned with the neighbor list: offsets, fissure cuts, cached kernel values
  if (neighbor->ago == 0 || (int) pairoff.size() != list->inum + 1) {
    const int inum = list->inum;
    pairoff.assign(inum + 1, 0);
    for (int ii = 0; ii < inum; ii++) pairoff[ii + 1] = pairoff[ii] + list->numneigh[list->ilist[ii]];
    pw.resize(pairoff[inum]);
    pfr.resize(pairoff[inum]);
    pjx.resize(pairoff[inum] + PREFETCH_PAIRS);    // (the 3D loops prefetch this far ahead)
    ppos.resize(pairoff[inum]);
    pnb.assign(inum, 0);
    pstart.assign(inum, 0);
    list_epoch++;
    if (!seg.empty()) build_pair_cuts();
    if (crackcut > 0.0) {
      const double t0 = MPI_Wtime();
      build_crack_cuts();
      time_crackcut += MPI_Wtime() - t0;
    }
  }
  update_near_list();
  cache_valid = 0;
  recheck_cuts = 0;

  // at setup the state is as stored (no update), and the viscous forces use the half-step
  // velocities of the last step (d_vh*), so a restarted run continues exactly
  const int setup = update->setupflag;
  rstore_on = 0;
  if (!setup) {
    sync_clock(update->ntimestep - 1);
    run_rate();    // also keeps this step's half-step velocities (d_vh*)
    run_update();
    // the update stored the artificial stress of the local atoms that are intact after it; their
    // stress and density stay as they are until the force pass (failures of the non-local step
    // change the mode, which the force pass checks first)
    rstore_on = (rstore_wanted() && rstore) ? 1 : 0;
  }

  comm_vh = setup;
  forward_comm_pair(comm, this);
  comm_vh = 0;
  if (setup && !spacing_checked) check_spacing();

  // particles cracked in this step (here or on another rank) cut pairs from now on
  if (crackcut > 0.0) {
    const double t0 = MPI_Wtime();
    if (count_cracked() != ncracked_built) {
      build_crack_cuts();
      recheck_cuts = 1;
    }
    time_crackcut += MPI_Wtime() - t0;
  }

  // correct full: B = M^-1 of the state the forces use (positions, densities, failures and cuts of
  // this step); at setup the same from the stored state, so a restarted run continues exactly
  if (correct == 2) {
    if (dim == 2) correction_pass<2>();
    else correction_pass<3>();
  }

  double **vel = atom->v;
  if (setup) {
    const int nall = atom->nlocal + atom->nghost;
    memory->destroy(vsetup);
    memory->create(vsetup, nall > 0 ? nall : 1, 3, "pair:vsetup");
    for (int i = 0; i < nall; i++)
      for (int k = 0; k < 3; k++) vsetup[i][k] = atom->dvector[idx_vh[k]][i];
    vel = vsetup;
  }
  run_force(vel);
  if (setup) {
    memory->destroy(vsetup);
    vsetup = nullptr;
  }
  if (energycheck) check_energy();
  time_compute += MPI_Wtime() - t_start;
}

/* ----------------------------------------------------------------------
   per-atom layouts of the packed state the pair loops stream through
   (one contiguous record per local + ghost atom, built once per step)
------------------------------------------------------------------------- */


int PairSPHFrac::acc_stride() const
{
  return (dim == 2) ? AccRec<2>::N : AccRec<3>::N;
}

/* ----------------------------------------------------------------------
   loop 1: velocity gradient, correction matrix and density rate.
   run_rate() is the serial driver; the OpenMP style splits the same
   pieces over threads (pair_sphfrac_omp.cpp).
------------------------------------------------------------------------- */

void PairSPHFrac::run_rate()
{
  const int nall = atom->nlocal + atom->nghost;
  const int ntotal = force->newton_pair ? nall : atom->nlocal;
  rate_prepare();
  // with the half-step velocities of this step (d_vh*, used at the setup of a restarted run) and
  // the zeroed accumulators in one pass
  rate_pack_range(0, nall, atom->nlocal, acc, ntotal);
  rate_range(0, list->inum, acc, true);
  if (force->newton_pair) reverse_comm_pair(comm, this);
  cache_valid = 1;
}

void PairSPHFrac::accumulate_pairs(const std::function<void(int, int, double *)> &pairs)
{
  const int ntotal = force->newton_pair ? atom->nlocal + atom->nghost : atom->nlocal;
  rate_zero_range(acc, 0, ntotal);
  pairs(0, list->inum, acc);
}

void PairSPHFrac::rate_prepare()
{
  const int nall = atom->nlocal + atom->nghost;
  rpack.resize((size_t) (dim == 2 ? RateRec<2>::N : RateRec<3>::N) * (nall > 0 ? nall : 1) + 8);
  rpk = align64(rpack.data());
}

void PairSPHFrac::rate_zero_range(double *a, int from, int to)
{
  const size_t st = acc_stride();
  if (to > from) memset(a + st * from, 0, sizeof(double) * st * (to - from));
}

void PairSPHFrac::rate_pack_range(int from, int to, int vh_to, double *zero, int zero_to)
{
  (this->*loops->rate_pack_range)(from, to, vh_to, zero, zero_to);
}


void PairSPHFrac::rate_range(int iifrom, int iito, double *a, bool accumulate)
{
  (this->*loops->rate_range)(iifrom, iito, a, accumulate);
}

/* ----------------------------------------------------------------------
   stress and density update (leap-frog) and failure check, local atoms
------------------------------------------------------------------------- */

void PairSPHFrac::run_update()
{
  const int nlocal = atom->nlocal;
  update_begin();
  double lmax = 0.0;
  const int bad = update_range(0, nlocal, lmax);
  if (bad) blowup_error(bad - 1, lmax);
  update_finish();
}

void PairSPHFrac::update_begin()
{
  const int nlocal = atom->nlocal;
  if (failure_on && fmodel->nonlocal) {
    s1loc.assign(nlocal, 0.0);
    s3loc.assign(nlocal, 0.0);
  }
}

void PairSPHFrac::update_finish()
{
  if (failure_on && fmodel->nonlocal) {
    const double t0 = MPI_Wtime();
    if (dim == 2) nonlocal_failure<2>();
    else nonlocal_failure<3>();
    time_nonlocal += MPI_Wtime() - t0;
  }
}

int PairSPHFrac::update_range(int from, int to, double &lmax_bad)
{
  return (this->*loops->update_range)(from, to, lmax_bad);
}

// a strain increment of 1 % in one step is no physics but a blow-up: stop with a clear message
void PairSPHFrac::blowup_error(int i, double lmax)
{
  error->one(FLERR, "pair sphfrac: velocity gradient {:.4g} 1/s at atom {} (step {}, position {} {} {}) "
             "gives a strain increment of {:.3g} per step: the run is unstable; reduce the timestep or "
             "increase artificial viscosity", lmax, atom->tag[i], update->ntimestep, atom->x[i][0],
             atom->x[i][1], atom->x[i][2], lmax * update->dt);
}


/* ----------------------------------------------------------------------
   local atom i fails now in mode newmode with stress s: kappa 0, stress 0,
   time and crack normal recorded
------------------------------------------------------------------------- */

void PairSPHFrac::fail_atom(int i, int newmode, const double s[6], double time)
{
  atom->ivector[idx_mode][i] = newmode;
  atom->dvector[idx_tfail][i] = time;
  if (idx_kappa >= 0) atom->ivector[idx_kappa][i] = 0;
  double n[3];
  const FailureParams &fp = fpar[atom->type[i]];
  crack_normal(s, planar, newmode, failure_friction_angle(fmodel->kind, fp, s, planar), n);
  for (int k = 0; k < 3; k++) atom->dvector[idx_cn[k]][i] = n[k];
  for (int k = 0; k < 6; k++) atom->dvector[idx_s[k]][i] = 0.0;
}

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

  std::vector<int> hot_piece(npieces, 0);
  for_pieces(nlocal, [&](int from, int to, int piece) {
    int hot = 0;
    for (int i = from; i < to && !hot; i++)
      if (mode[i] == MODE_INTACT && s1loc[i] >= sigt_min) hot = 1;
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
        double s1;
        if (k < nlocal) s1 = s1loc[k];
        else {
          double sk[6], s3;
          for (int q = 0; q < 6; q++) sk[q] = sp[q][k];
          principal_extremes(sk, planar, s1, s3);
        }
        if (s1 < sigt_min) continue;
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
    savg.assign(6 * (size_t) nlocal, 0.0);
    chosen.assign(nall, 0.0);
    chosen_thr.resize(npieces);
    for (auto &c : chosen_thr) c.clear();
    // per candidate i: its average (own record, same summation order for any split) and the
    // particle it chooses (kept in its piece's list)
    for_pieces(nlocal, [&](int from, int to, int piece) {
      std::vector<int> &chose = chosen_thr[piece];
      for (int i = from; i < to; i++) {
        if (!candidate[i]) continue;
        const FailureParams &fp = fpar[type[i]];
        const double R2 = fp.radius * fp.radius;
        double sum[6] = {0, 0, 0, 0, 0, 0}, wsum = 0.0;
        // localisation: the intact particle of the disc that may fail with the largest local s1
        const PackedAtom *best = nullptr;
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
                if (pj->elig && (!best || nonlocal_prefers(pj->s1, pj->tag, best->s1, best->tag))) best = pj;
              }
            }
        double *a = &savg[6 * (size_t) i];
        for (int q = 0; q < 6; q++) a[q] = sum[q] / wsum;
        double s3;
        FailureInput in;
        in.s1 = s1loc[i];
        in.s3 = s3loc[i];
        principal_extremes(a, planar, in.s1avg, s3);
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
    // a ghost chosen here is an atom of another rank (or a periodic image): mark its owner
    comm_chosen = 1;
    const int save = comm_reverse;
    comm_reverse = 1;
    reverse_comm_pair(comm, this);
    comm_reverse = save;
    comm_chosen = 0;
  }
  // per atom: the chosen candidates fail in tension if their own stress is above the strength
  // (always so when all particles of the disc may fail: the largest principal value of an average
  // is at most the largest of the averaged ones); shear (and any criterion's local part) for the
  // non-candidates, whose average is below sigma_t; then the failures of the step
  for_pieces(nlocal, [&](int from, int to, int) {
    for (int i = from; i < to; i++) {
      const bool cand = anyhot && candidate[i];
      if (cand && chosen[i] > 0.0 && nonlocal_chosen_fails(s1loc[i], fpar[type[i]])) newmode[i] = MODE_TENSILE;
      if (!cand && mode[i] == MODE_INTACT && (amask[i] & failbit)) {
        FailureInput in;
        in.s1 = s1loc[i];
        in.s3 = s3loc[i];
        in.s1avg = s1loc[i];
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

/* ----------------------------------------------------------------------
   correct full: the correction matrix M of the current state over the pairs the force loop
   will treat as bonded (same test), B = M^-1 of the local atoms (the identity where M is
   ill-conditioned, as for the velocity gradient, and for non-intact atoms), ghosts' B by a
   forward comm.  M is summed in the M block of the rate accumulators.
------------------------------------------------------------------------- */

template <int DIM> void PairSPHFrac::correction_pass()
{
  using AR = AccRec<DIM>;
  const int *mode = atom->ivector[idx_mode];
  const int nlocal = atom->nlocal;
  ensure_kernel_cache();
  accumulate_pairs([this](int iifrom, int iito, double *a) { correction_pairs<DIM>(iifrom, iito, a); });
  comm_corr = 1;
  if (force->newton_pair) reverse_comm_pair(comm, this);

  // per atom
  for_pieces(nlocal, [&](int from, int to, int) {
    for (int i = from; i < to; i++) {
      double M[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, B[3][3];
      const double *Mi = acc + (size_t) AR::N * i + AR::M;
      if (mode[i] == MODE_INTACT) sym_to_full<DIM>(Mi, M);
      correction_inverse(DIM, M, CORRECTION_MIN_EIGEN, B);
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) Bg[i][3 * a + b] = B[a][b];
    }
  });
  forward_comm_pair(comm, this);
  comm_corr = 0;
}

// the sums of M over list entries iifrom .. iito-1 into the M block of the accumulators a
template <int DIM> void PairSPHFrac::correction_pairs(int iifrom, int iito, double *a)
{
  using AR = AccRec<DIM>;
  double **x = atom->x;
  const int *type = atom->type;
  const double *mass = atom->mass;
  const int *mode = atom->ivector[idx_mode];
  const double *rho = atom->dvector[idx_rho];
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int *ilist = list->ilist;
  const bool recheck = recheck_cuts;
  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    if (mode[i] != MODE_INTACT) continue;
    const double xi[3] = {x[i][0], x[i][1], x[i][2]};
    const double Vi = mass[type[i]] / rho[i];
    double *Mi = a + (size_t) AR::N * i + AR::M;
    const int off = pairoff[ii], cs = pstart[ii];
    for (int k = cs; k < cs + pnb[ii]; k++) {
      const int j = pjx[k];
      if (mode[j] != MODE_INTACT) continue;
      if (recheck && paircut[off + ppos[k]]) continue;
      const double fr = pfr[k];
      double xij[DIM], g[DIM];
      for (int k = 0; k < DIM; k++) {
        xij[k] = xi[k] - x[j][k];
        g[k] = fr * xij[k];
      }
      const double Vj = mass[type[j]] / rho[j];
      for (int k = 0; k < AR::NS; k++) Mi[k] -= Vj * xij[SymIdx<DIM>::row(k)] * g[SymIdx<DIM>::col(k)];
      if (newton_pair || j < nlocal) {
        double *Mj = a + (size_t) AR::N * j + AR::M;
        for (int k = 0; k < AR::NS; k++) Mj[k] -= Vi * xij[SymIdx<DIM>::row(k)] * g[SymIdx<DIM>::col(k)];
      }
    }
  }
}

/* ----------------------------------------------------------------------
   loop 2: momentum equation with artificial viscosity and artificial stress.
   Per atom first (force_pack): the tensor A_i = s_i / rho_i^2 and the
   artificial stress R_i; per pair then
     F_ij = m_i m_j (A_i + A_j + f(w) (R_i + R_j) - Pi_ij 1) . grad_i W_ij
   run_force() is the serial driver; the OpenMP style splits the same pieces.
------------------------------------------------------------------------- */

void PairSPHFrac::run_force(double **v)
{
  const int nall = atom->nlocal + atom->nghost;
  force_prepare();
  // the blow-up check's energy sums on the way (the same atoms, values and order as energy_sums;
  // at setup the records take other velocities)
  esum_ready = 0;
  if (energycheck && v == atom->v) {
    esum_pack[0] = esum_pack[1] = esum_pack[2] = 0.0;
    force_pack_range(0, nall, v, esum_pack, atom->nlocal);
    esum_ready = 1;
  } else {
    force_pack_range(0, nall, v);
  }
  const int bad = force_range(0, list->inum, atom->f[0], nullptr);
  if (bad) nonfinite_error(bad - 1);
}

void PairSPHFrac::force_prepare()
{
  const int nall = atom->nlocal + atom->nghost;
  fpack.resize((size_t) (dim == 2 ? ForceRec<2, 1>::N : ForceRec<3, 1>::N) * (nall > 0 ? nall : 1) + 8);
  fpk = align64(fpack.data());
  ensure_kernel_cache();
  // a particle (local or ghost) that failed since the rate loop (this step's update, the
  // non-local step, another rank's update through the forward comm) still has its pairs in the
  // compacted lists (its rate record is not FAR_AWAY): then the force loop checks the modes
  const int *mode = atom->ivector[idx_mode];
  const double *P = rpk;
  const size_t nrec = (dim == 2) ? RateRec<2>::N : RateRec<3>::N;
  bonds_stale = 0;
  for (int i = 0; i < nall; i++)
    if (mode[i] != MODE_INTACT && P[nrec * i + RateRec<2>::X] != FAR_AWAY) {
      bonds_stale = 1;
      break;
    }
}

// at setup (no rate loop before) the kernel cache is filled here, with the same bonding rule
void PairSPHFrac::ensure_kernel_cache()
{
  if (cache_valid) return;
  rate_prepare();
  rate_pack_range(0, atom->nlocal + atom->nghost);
  rate_range(0, list->inum, nullptr, false);
  cache_valid = 1;
}

void PairSPHFrac::nonfinite_error(int i)
{
  double **x = atom->x;
  error->one(FLERR, "pair sphfrac: non-finite force on atom {} at step {} (position {} {} {}): the run "
             "became unstable; reduce the timestep or increase artificial viscosity",
             atom->tag[i], update->ntimestep, x[i][0], x[i][1], x[i][2]);
}

void PairSPHFrac::force_pack_range(int from, int to, double **v, double *esum, int esum_to)
{
  (this->*loops->force_pack_range)(from, to, v, esum, esum_to);
}


int PairSPHFrac::force_range(int iifrom, int iito, double *f, void *thr)
{
  return (this->*loops->force_range)(iifrom, iito, f, thr);
}

void PairSPHFrac::tally_pair(int i, int j, int nlocal, int newton, double fx, double fy, double fz,
                             double dx, double dy, double dz, void * /*thr*/)
{
  ev_tally_xyz(i, j, nlocal, newton, 0.0, 0.0, fx, fy, fz, dx, dy, dz);
}

/* ---------------------------------------------------------------------- */

int PairSPHFrac::pack_forward_comm(int n, int *list_, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  const int *mode = atom->ivector[idx_mode];
  const double *rho = atom->dvector[idx_rho];
  int m = 0;
  if (comm_corr) {
    for (int ii = 0; ii < n; ii++)
      for (int k = 0; k < 9; k++) buf[m++] = Bg[list_[ii]][k];
    return m;
  }
  for (int ii = 0; ii < n; ii++) {
    const int j = list_[ii];
    buf[m++] = mode[j];
    buf[m++] = rho[j];
    for (int k = 0; k < 6; k++) buf[m++] = atom->dvector[idx_s[k]][j];
    if (comm_vh)
      for (int k = 0; k < 3; k++) buf[m++] = atom->dvector[idx_vh[k]][j];
    if (crackcut > 0.0)
      for (int k = 0; k < 3; k++) buf[m++] = atom->dvector[idx_cn[k]][j];
  }
  return m;
}

void PairSPHFrac::unpack_forward_comm(int n, int first, double *buf)
{
  int *mode = atom->ivector[idx_mode];
  double *rho = atom->dvector[idx_rho];
  int m = 0;
  const int last = first + n;
  if (comm_corr) {
    for (int i = first; i < last; i++)
      for (int k = 0; k < 9; k++) Bg[i][k] = buf[m++];
    return;
  }
  for (int i = first; i < last; i++) {
    mode[i] = (int) buf[m++];
    rho[i] = buf[m++];
    for (int k = 0; k < 6; k++) atom->dvector[idx_s[k]][i] = buf[m++];
    if (comm_vh)
      for (int k = 0; k < 3; k++) atom->dvector[idx_vh[k]][i] = buf[m++];
    if (crackcut > 0.0)
      for (int k = 0; k < 3; k++) atom->dvector[idx_cn[k]][i] = buf[m++];
  }
}

// the accumulators of an atom (L, M, drho: 8 numbers in 2D, 16 in 3D) travel as one block
int PairSPHFrac::pack_reverse_comm(int n, int first, double *buf)
{
  const int st = acc_stride();
  int m = 0;
  const int last = first + n;
  if (comm_chosen) {
    for (int i = first; i < last; i++) buf[m++] = chosen[i];
    return m;
  }
  if (comm_corr) {
    // correct full: the correction matrix M only (the symmetric block after L)
    const int nm = dim * (dim + 1) / 2;
    for (int i = first; i < last; i++) {
      const double *a = acc + (size_t) st * i + dim * dim;
      for (int k = 0; k < nm; k++) buf[m++] = a[k];
    }
    return m;
  }
  for (int i = first; i < last; i++) {
    const double *a = acc + (size_t) st * i;
    for (int k = 0; k < st; k++) buf[m++] = a[k];
  }
  return m;
}

void PairSPHFrac::unpack_reverse_comm(int n, int *list_, double *buf)
{
  const int st = acc_stride();
  int m = 0;
  if (comm_chosen) {
    for (int ii = 0; ii < n; ii++) chosen[list_[ii]] += buf[m++];
    return;
  }
  if (comm_corr) {
    const int nm = dim * (dim + 1) / 2;
    for (int ii = 0; ii < n; ii++) {
      double *a = acc + (size_t) st * list_[ii] + dim * dim;
      for (int k = 0; k < nm; k++) a[k] += buf[m++];
    }
    return;
  }
  for (int ii = 0; ii < n; ii++) {
    double *a = acc + (size_t) st * list_[ii];
    for (int k = 0; k < st; k++) a[k] += buf[m++];
  }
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
      MPI_Bcast(vals, 3 + ncoeff, MPI_DOUBLE, 0, world);
      MPI_Bcast(&prefailed[i], 1, MPI_INT, 0, world);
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

double PairSPHFrac::elapsed_time() const
{
  return clock_t0 + (double) (update->ntimestep - clock_step0) * update->dt;
}

/* ----------------------------------------------------------------------
   keep the clock continuous: the steps up to done_step ran with clock_dt;
   a changed timestep (timestep command, fix dt/reset) or a jump of the step
   counter (reset_timestep) starts a new base there
------------------------------------------------------------------------- */

void PairSPHFrac::sync_clock(bigint done_step)
{
  if (clock_last >= 0 && update->ntimestep != clock_last && done_step == update->ntimestep) {
    // the step counter jumped between runs (reset_timestep): time continues
    clock_t0 += (double) (clock_last - clock_step0) * clock_dt;
    clock_step0 = update->ntimestep;
  } else if (update->dt != clock_dt) {
    clock_t0 += (double) (done_step - clock_step0) * clock_dt;
    clock_step0 = done_step;
  }
  clock_dt = update->dt;
  clock_last = update->ntimestep;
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
constexpr int RESTART_NREAL = 10, RESTART_NINT = 5;
const char *const RESTART_REAL_NAMES[RESTART_NREAL] = {"h", "visc alpha", "visc beta", "astress epsilon",
                                                        "astress n", "contact", "cfl", nullptr, nullptr,
                                                        "crackcut"};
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
  const double d[RESTART_NREAL] = {h, alpha, beta, eps_as, npow, contact, cfl, clock_t0, (double) clock_step0,
                                   crackcut};
  const int iv[RESTART_NINT] = {kernel, plane_strain, correct, failure_on, dtcheck};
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
    add(name, exact(dvals[k]), (name == "contact" || name == "crackcut") ? num_or_no(dvals[k]) : num(dvals[k]));
  }
  const char *kernels[] = {"cubic", "wendland"}, *planes[] = {"stress", "strain"}, *corr[] = {"no", "yes", "full"};
  const char *dtc[] = {"no", "warn", "error"}, *yn[] = {"no", "yes"};
  const char *const *words[RESTART_NINT] = {kernels, planes, corr, yn, dtc};
  const int nwords[RESTART_NINT] = {2, 2, 3, 2, 3};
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
  if (head[1] != RESTART_VERSION)
    error->all(FLERR, "pair sphfrac: the restart file has format version {}, this build reads version {} only",
               head[1], RESTART_VERSION);
  const int nd = RESTART_NREAL, ni = RESTART_NINT;
  if (me == 0) utils::sfread(FLERR, head + 2, sizeof(int), 2, fp, nullptr, error);
  MPI_Bcast(head + 2, 2, MPI_INT, 0, world);
  if (head[2] != nd || head[3] != ni)
    error->all(FLERR, "pair sphfrac: the restart file has {} real and {} integer settings, format {} has {} and {}: "
               "the file is damaged", head[2], head[3], RESTART_VERSION, nd, ni);
  double dvals[nd];
  int ivals[ni];
  if (me == 0) {
    utils::sfread(FLERR, dvals, sizeof(double), nd, fp, nullptr, error);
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
  kernel = ivals[0];
  plane_strain = ivals[1];
  correct = ivals[2];
  failure_on = ivals[3];
  dtcheck = ivals[4];
}

/* ---------------------------------------------------------------------- */

void *PairSPHFrac::extract(const char *str, int &dim_out)
{
  dim_out = 0;
  if (strcmp(str, "dt_stable") == 0) return (void *) &dt_stable;
  if (strcmp(str, "h") == 0) return (void *) &h;
  // largest averaging radius of the non-local criterion (0 for local criteria), set at init
  if (strcmp(str, "failure_radius") == 0) return (void *) &radius_max;
  if (strcmp(str, "time_compute") == 0) return (void *) &time_compute;
  if (strcmp(str, "time_nonlocal") == 0) return (void *) &time_nonlocal;
  if (strcmp(str, "time_crackcut") == 0) return (void *) &time_crackcut;
  if (strcmp(str, "near_builds") == 0) return (void *) &near_builds;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double PairSPHFrac::memory_usage()
{
  double bytes = (double) nmax * (AccRec<3>::N + (Bg ? 9 : 0) + (rstore ? 6 : 0)) * sizeof(double);
  if (rstore_ok) bytes += (double) nmax;
  bytes += (double) (rpack.capacity() + fpack.capacity() + pw.capacity() + pfr.capacity()) * sizeof(double);
  bytes += (double) (pnb.capacity() + pstart.capacity() + pjx.capacity() + ppos.capacity()) * sizeof(int);
  bytes += (double) paircut.size() + (double) pairoff.size() * sizeof(int);
  bytes += (double) (near_off.capacity() + near_j.capacity() + near_pos.capacity()) * sizeof(int);
  bytes += (double) near_x0.capacity() * sizeof(double);
  return bytes;
}
