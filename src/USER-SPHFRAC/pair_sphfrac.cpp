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

   This file: the class core (construction, init, the per-atom state,
   compute() and the drivers of its passes, communication, the clock).
   The rest of PairSPHFrac, by responsibility:
     pair_sphfrac_settings.cpp  pair_style / pair_coeff, init_one, restart
     pair_sphfrac_cuts.cpp      fissure file, fissure and crack cuts
     pair_sphfrac_nearlist.cpp  the near list of the rate loop
     pair_sphfrac_nonlocal.cpp  the non-local failure (binning, candidates,
                                localisation)
     pair_sphfrac_checks.cpp    input and stability checks
     pair_sphfrac_loops.h       the pair loops (one set per instruction set)
------------------------------------------------------------------------- */

#include "pair_sphfrac.h"

#include "fix_sphfrac_insitu.h"
#include "fix_sphfrac_platen.h"
#include "fix_sphfrac_pull.h"
#include "sphfrac_compat.h"
#include "sphfrac_failure_models.h"
#include "sphfrac_hetero.h"
#include "sphfrac_kernels.h"
#include "sphfrac_physics.h"
#include "sphfrac_pair_terms.h"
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

/* ---------------------------------------------------------------------- */

PairSPHFrac::PairSPHFrac(LAMMPS *lmp) :
    Pair(lmp), h(0.0), kernel(KERNEL_CUBIC), planar(PLANE_STRESS), plane(PLANE_STRESS), alpha(1.0),
    beta(0.0), eps_as(0.3), npow(4.0), correct(Correction::VELOCITY), failure_on(1), fmodel(nullptr), crackcut(0.0), contact(0.0), faces(0.0), cfl(0.3),
    dtcheck(DtCheck::ERROR), energycheck(1), clock_t0(0.0), clock_step0(0), clock_last(-1), clock_dt(0.0), failgroup("all"), failbit(1), hetero_m(0.0), hetero_corr(0.0), hetero_seed(0.0), hfield(nullptr),
    idx_fstr(-1), hetero_fmin(1.0), comm_fstr(0), segstride(4), rho0(nullptr), youngs(nullptr), poisson(nullptr),
    fpar(nullptr), prefailed(nullptr), friction(nullptr), cohesion(nullptr), lam(nullptr), shear(nullptr),
    cp(nullptr), dp(nullptr), w_spacing(nullptr), inv_w_spacing(nullptr), alpha_c_mean(nullptr), dt_stable(0.0), cpmax(0.0), dim(2),
    nmax(0), acc(nullptr), Bg(nullptr), vsetup(nullptr), comm_vh(0), comm_corr(0), rstore(nullptr),
    rstore_ok(nullptr), rstore_on(0), face_history(nullptr), fluid(nullptr), cache_valid(0), list_epoch(0), near_epoch(-1), near_all(1), near_enabled(1), near_cuts(0), near_builds(0), idx_rho(-1),
    idx_mode(-1), idx_tfail(-1), idx_kappa(-1), radius_max(0.0), sigt_min(0.0), binsize(0.0),
    ncracked_built(-1), recheck_cuts(0), time_compute(0.0), time_nonlocal(0.0), time_crackcut(0.0),
    clock_restored(0), restart_check(0), restart_format(0), spacing_checked(0), energy_ref(0.0), work_ref(0.0), esum_ready(0)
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
  rate_records = force_records = corr_pk = nullptr;    // (rate_prepare, force_prepare, correction_pass)
  for (int k = 0; k < 6; k++) idx_s[k] = -1;
  for (int k = 0; k < 3; k++) idx_cn[k] = idx_vh[k] = idx_x0[k] = -1;
  idx_x0set = -1;
  comm_crackscale = 0;
}

/* ---------------------------------------------------------------------- */

PairSPHFrac::~PairSPHFrac()
{
  delete hfield;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(rho0);
    memory->destroy(youngs);
    memory->destroy(poisson);
    delete[] fpar;
    memory->destroy(prefailed);
    memory->destroy(friction);
    memory->destroy(cohesion);
    memory->destroy(lam);
    memory->destroy(shear);
    memory->destroy(cp);
    memory->destroy(dp);
    memory->destroy(w_spacing);
    memory->destroy(inv_w_spacing);
    memory->destroy(alpha_c_mean);
  }
  memory->destroy(acc);
  memory->destroy(Bg);
  memory->destroy(vsetup);
  memory->destroy(rstore);
  memory->destroy(rstore_ok);
  // the per-pair history of the crack faces belongs to this pair style
  if (face_history && modify) modify->delete_fix(face_history->id);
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
  planar = (dim == 3) ? SOLID_3D : plane;
  sync_clock(update->ntimestep);
  if (plane == PLANE_STRAIN && dim == 3)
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
  create_hetero_fix();
  check_atoms();
  // the package's loading devices, whose work enters the blow-up check
  pulls.clear();
  platens.clear();
  insitu.clear();
  for (int k = 0; k < modify->nfix; k++) {
    if (strcmp(modify->fix[k]->style, "sphfrac/pull") == 0)
      pulls.push_back(dynamic_cast<FixSPHFracPull *>(modify->fix[k]));
    if (strcmp(modify->fix[k]->style, "sphfrac/platen") == 0)
      platens.push_back(dynamic_cast<FixSPHFracPlaten *>(modify->fix[k]));
    if (strcmp(modify->fix[k]->style, "sphfrac/insitu") == 0)
      insitu.push_back(dynamic_cast<FixSPHFracInsitu *>(modify->fix[k]));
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
    if (failure_uses_gmts_window(fmodel->kind) && dim != 2)
      error->all(FLERR, "pair sphfrac: failure {} is implemented in 2D only; use failure nonlocal in 3D", fmodel->name);
    const double kic = FailureNonlocal::kic(fp, mat);
    const double boxmax = MAX(domain->xprd, MAX(domain->yprd, (dim == 3) ? domain->zprd : 0.0));
    if (fp.radius > boxmax)
      error->all(FLERR, "pair sphfrac: failure {} type {}: averaging radius R = {:.6g} (K_Ic = {:.6g}, sigma_t = "
                 "{:.6g}) exceeds the box size {:.6g}; K_Ic/sigma_t is too large for this specimen",
                 fmodel->name, t, fp.radius, kic, fp.sigt, boxmax);
    radius_max = MAX(radius_max, MAX(fp.radius, fp.radius_shear));
    if (comm->me == 0) {
      const double gf = fp.coeff[FailureNonlocal::GF];
      const double dpt = atom->mass_setflag[t] ? pow(atom->mass[t] / rho0[t], 1.0 / dim) : 0.0;
      utils::logmesg(lmp, "pair sphfrac: failure {} type {}: K_Ic = {:.6g}{}, material length l = "
                     "(K_Ic/sigma_t)^2/pi = {:.6g}, averaging radius R = {:.6g} = {:.4g} spacings\n", fmodel->name,
                     t, kic, gf > 0.0 ? fmt::format(" (from G_f = {:.6g})", gf) : std::string(),
                     material_length(kic, fp.sigt), fp.radius, dpt > 0.0 ? fp.radius / dpt : 0.0);
      if (fp.radius_shear > 0.0)
        utils::logmesg(lmp, "pair sphfrac: failure {} type {}: radius of the shear check's disc average R_s = {:.6g} "
                       "= {:.4g} spacings\n", fmodel->name, t, fp.radius_shear, dpt > 0.0 ? fp.radius_shear / dpt : 0.0);
      if (fp.radius < 2.0 * h)
        error->warning(FLERR, "pair sphfrac: averaging radius {:.4g} of type {} is below the kernel support "
                       "2h = {:.4g}: the particle spacing does not resolve the material length and the "
                       "strength of cracked bodies depends on it; refine", fp.radius, t, 2.0 * h);
    }
  }
  faces_init();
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
  if (update->dt > dt_stable && dtcheck != DtCheck::NONE) {
    const std::string msg = fmt::format("pair sphfrac: timestep {:.6g} exceeds the stable estimate {:.6g} "
                                        "= cfl*h/c_p (cfl {}); reduce the timestep", update->dt, dt_stable, cfl);
    if (dtcheck == DtCheck::ERROR) error->all(FLERR, msg + " or use 'dtcheck warn'");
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

/* ----------------------------------------------------------------------
   heterogeneous strength: the per-atom factor (fix property/atom of its
   own, so the homogeneous material's state and restart files stay as they
   are), restored from a restart file like the state
------------------------------------------------------------------------- */

void PairSPHFrac::create_hetero_fix()
{
  idx_fstr = -1;
  if (!(hetero_m > 0.0)) return;
  Fix *fix = SPHFRAC_NS::find_fix(modify, HETERO_FIX_ID);
  if (!fix) fix = modify->add_fix(fmt::format("{} all property/atom d_fstrength ghost yes", HETERO_FIX_ID));
  fix->wd_section = 0;
  int flag, cols;
  idx_fstr = atom->find_custom("fstrength", flag, cols);
  if (idx_fstr < 0 || flag != 1) error->all(FLERR, "pair sphfrac: per-atom field d_fstrength is missing");
  delete hfield;
  hfield = new HeteroField((long long) hetero_seed, hetero_corr, domain->dimension);
}

const double *PairSPHFrac::strength_factors() const
{
  return (hetero_m > 0.0 && idx_fstr >= 0) ? atom->dvector[idx_fstr] : nullptr;
}

// the factors of the ghosts (drawn by their owners), the smallest factor of all atoms, and the
// realised statistics in the log
void PairSPHFrac::hetero_setup()
{
  comm_fstr = 1;
  forward_comm_pair(comm, this);
  comm_fstr = 0;
  const double *f = atom->dvector[idx_fstr];
  const int *mode = atom->ivector[idx_mode];
  double loc[3] = {0.0, 0.0, 0.0}, all[3];
  double fmin = HUGE_VAL, fmin_all = HUGE_VAL;
  for (int i = 0; i < atom->nlocal; i++) {
    fmin = MIN(fmin, f[i]);
    if (mode[i] != MODE_INTACT) continue;
    loc[0] += 1.0;
    loc[1] += f[i];
    loc[2] += f[i] * f[i];
  }
  MPI_Allreduce(&fmin, &fmin_all, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(loc, all, 3, MPI_DOUBLE, MPI_SUM, world);
  hetero_fmin = (fmin_all < HUGE_VAL) ? fmin_all : 1.0;
  if (comm->me == 0 && all[0] > 0.0) {
    const double mean = all[1] / all[0], var = MAX(all[2] / all[0] - mean * mean, 0.0);
    utils::logmesg(lmp, "pair sphfrac: hetero weibull m = {:.6g}, correlation length {:.6g}, seed {}: strength "
                   "factor of the {:.0f} intact particles mean {:.6g} std {:.6g} min {:.6g} (Weibull law: mean "
                   "{:.6g} std {:.6g})\n", hetero_m, hetero_corr, (long long) hetero_seed, all[0], mean,
                   sqrt(var), hetero_fmin, weibull_mean(hetero_m), weibull_std(hetero_m));
  }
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
  // the strength factor of a particle that has none yet (a factor is > 0; the property starts at
  // 0): the field at its position (a new particle's: the data file's)
  double *fstr = (hetero_m > 0.0) ? atom->dvector[idx_fstr] : nullptr;
  // per atom (its own state only)
  for_pieces(atom->nlocal, [&](int from, int to, int) {
    for (int i = from; i < to; i++) {
      if (fstr && !(fstr[i] > 0.0)) fstr[i] = weibull_from_gaussian(hfield->gaussian(atom->x[i]), hetero_m);
      if (mode[i] != MODE_UNSET) continue;
      const int t = type[i];
      rho[i] = rho0[t];
      // the initial stress: zero, or the in-situ stress of a fix sphfrac/insitu (the last one whose
      // group holds the atom)
      double s0[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
      for (const auto *fi : insitu) fi->initial_stress(i, s0);
      for (int k = 0; k < 6; k++) atom->dvector[idx_s[k]][i] = s0[k];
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
    if (correct == Correction::FULL && !Bg && nmax > 0) {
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
  if (hetero_m > 0.0 && update->setupflag) hetero_setup();

  // per-pair arrays aligned with the neighbor list: offsets, fissure cuts, cached kernel values
  if (neighbor->ago == 0 || (int) pairoff.size() != list->inum + 1) {
    const int inum = list->inum;
    pairoff.assign(inum + 1, 0);
    for (int ii = 0; ii < inum; ii++) pairoff[ii + 1] = pairoff[ii] + list->numneigh[list->ilist[ii]];
    pair_w.resize(pairoff[inum]);
    pair_dw_over_r.resize(pairoff[inum]);
    pair_j.resize(pairoff[inum] + PREFETCH_PAIRS);    // (the 3D loops prefetch this far ahead)
    pair_list_pos.resize(pairoff[inum]);
    pair_count.assign(inum, 0);
    pair_start.assign(inum, 0);
    list_epoch++;
    if (!seg.empty()) build_pair_cuts();
    if (crackcut > 0.0) {
      const double t0 = MPI_Wtime();
      build_crack_cuts();
      time_crackcut += MPI_Wtime() - t0;
    }
    build_face_list();
  }
  update_near_list();
  cache_valid = 0;
  recheck_cuts = 0;
  fluid_cluster(update->setupflag);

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
      build_face_list();
      recheck_cuts = 1;
    }
    time_crackcut += MPI_Wtime() - t0;
  }

  // correct full: B = M^-1 of the state the forces use (positions, densities, failures and cuts of
  // this step); at setup the same from the stored state, so a restarted run continues exactly
  if (correct == Correction::FULL) {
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
  if (faces_on()) faces_prepare(setup);
  run_force(vel);
  faces_measure();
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
  // the correction pass of correct full sums only M, at its own stride in the same array
  if (comm_corr) return (dim == 2) ? CorrAcc<2>::N : CorrAcc<3>::N;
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
  rate_record_store.resize((size_t) (dim == 2 ? RateRec<2>::N : RateRec<3>::N) * (nall > 0 ? nall : 1) + 8);
  rate_records = align64(rate_record_store.data());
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
   correct full: the correction matrix M of the current state over the pairs the force loop
   will treat as bonded (same test), B = M^-1 of the local atoms (the identity where M is
   ill-conditioned, as for the velocity gradient, and for non-intact atoms), ghosts' B by a
   forward comm.  M is summed in the accumulator array at the layout of CorrAcc.
------------------------------------------------------------------------- */

template <int DIM> void PairSPHFrac::correction_pass()
{
  using CA = CorrAcc<DIM>;
  const int *mode = atom->ivector[idx_mode];
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  ensure_kernel_cache();
  // the records of the pair sums: position and volume m/rho of this step (after the update)
  corr_rec.resize((size_t) CorrRec::N * (nall > 0 ? nall : 1) + 8);
  corr_pk = align64(corr_rec.data());
  for_pieces(nall, [&](int from, int to, int) { correction_pack(from, to); });
  // (the accumulators at the stride of CorrAcc while comm_corr is set)
  comm_corr = 1;
  accumulate_pairs([this](int iifrom, int iito, double *a) { (this->*loops->correction_range)(iifrom, iito, a); });
  if (force->newton_pair) reverse_comm_pair(comm, this);

  // per atom
  for_pieces(nlocal, [&](int from, int to, int) {
    for (int i = from; i < to; i++) {
      double M[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, B[3][3];
      const double *Mi = acc + (size_t) CA::N * i + CA::M;
      if (mode[i] == MODE_INTACT) sym_to_full<DIM>(Mi, M);
      correction_inverse(DIM, M, CORRECTION_MIN_EIGEN, B);
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) Bg[i][3 * a + b] = B[a][b];
    }
  });
  forward_comm_pair(comm, this);
  comm_corr = 0;
}

// the correction records of atoms from .. to-1: x, y, z and the volume m/rho of an intact atom,
// volume 0 for the others (the pair sums leave their pairs out, as the force loop does)
void PairSPHFrac::correction_pack(int from, int to)
{
  double **x = atom->x;
  const int *type = atom->type;
  const double *mass = atom->mass;
  const int *mode = atom->ivector[idx_mode];
  const double *rho = atom->dvector[idx_rho];
  double *_noalias C = corr_pk;
  for (int i = from; i < to; i++) {
    double *c = C + (size_t) CorrRec::N * i;
    for (int d = 0; d < 3; d++) c[CorrRec::X + d] = x[i][d];
    c[CorrRec::VOL] = (mode[i] == MODE_INTACT) ? mass[type[i]] / rho[i] : 0.0;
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

void PairSPHFrac::force_prepare(bool find_stale)
{
  const int nall = atom->nlocal + atom->nghost;
  force_record_store.resize((size_t) (dim == 2 ? ForceRec<2, 1>::N : ForceRec<3, 1>::N) * (nall > 0 ? nall : 1) + 8);
  force_records = align64(force_record_store.data());
  ensure_kernel_cache();
  bonds_stale = find_stale ? stale_bonds_in(0, nall) : 0;
}

// 1 if a particle of from .. to-1 (local or ghost) failed since the rate loop (this step's update,
// the non-local step, another rank's update through the forward comm) and still has its pairs in
// the compacted lists (its rate record is not FAR_AWAY): then the force loop checks the modes
int PairSPHFrac::stale_bonds_in(int from, int to) const
{
  const int *mode = atom->ivector[idx_mode];
  const double *P = rate_records;
  const size_t nrec = (dim == 2) ? RateRec<2>::N : RateRec<3>::N;
  for (int i = from; i < to; i++)
    if (mode[i] != MODE_INTACT && P[nrec * i + RateRec<2>::X] != FAR_AWAY) return 1;
  return 0;
}

// at setup (no rate loop before) the kernel cache is filled here, with the same bonding rule
void PairSPHFrac::ensure_kernel_cache()
{
  if (cache_valid) return;
  update_near_list();    // (the crack cuts may have changed since this step's build)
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
  if (comm_fstr) {
    const double *f = atom->dvector[idx_fstr];
    for (int ii = 0; ii < n; ii++) buf[m++] = f[list_[ii]];
    return m;
  }
  if (comm_crackscale) {
    for (int ii = 0; ii < n; ii++) buf[m++] = crack_scale[list_[ii]];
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
  if (comm_fstr) {
    double *f = atom->dvector[idx_fstr];
    for (int i = first; i < last; i++) f[i] = buf[m++];
    return;
  }
  if (comm_crackscale) {
    for (int i = first; i < last; i++) crack_scale[i] = buf[m++];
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
  if (comm_crackscale) {
    for (int i = first; i < last; i++) buf[m++] = crack_scale[i];
    return m;
  }
  if (comm_chosen) {
    for (int i = first; i < last; i++) {
      buf[m++] = chosen[i];
      if (comm_chosen == 2) buf[m++] = chosen_shear[i];
    }
    return m;
  }
  if (comm_corr) {
    // correct full: the correction matrix M only (CorrAcc)
    const int nm = dim * (dim + 1) / 2;
    for (int i = first; i < last; i++) {
      const double *a = acc + (size_t) st * i;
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
  if (comm_crackscale) {
    for (int ii = 0; ii < n; ii++) crack_scale[list_[ii]] += buf[m++];
    return;
  }
  if (comm_chosen) {
    for (int ii = 0; ii < n; ii++) {
      chosen[list_[ii]] += buf[m++];
      if (comm_chosen == 2) chosen_shear[list_[ii]] += buf[m++];
    }
    return;
  }
  if (comm_corr) {
    const int nm = dim * (dim + 1) / 2;
    for (int ii = 0; ii < n; ii++) {
      double *a = acc + (size_t) st * list_[ii];
      for (int k = 0; k < nm; k++) a[k] += buf[m++];
    }
    return;
  }
  for (int ii = 0; ii < n; ii++) {
    double *a = acc + (size_t) st * list_[ii];
    for (int k = 0; k < st; k++) a[k] += buf[m++];
  }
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
  bytes += (double) (rate_record_store.capacity() + force_record_store.capacity() + corr_rec.capacity() +
                     pair_w.capacity() + pair_dw_over_r.capacity()) * sizeof(double);
  bytes += (double) (pair_count.capacity() + pair_start.capacity() + pair_j.capacity() + pair_list_pos.capacity()) * sizeof(int);
  bytes += (double) paircut.size() + (double) pairoff.size() * sizeof(int);
  bytes += (double) (near_off.capacity() + near_j.capacity() + near_pos.capacity()) * sizeof(int);
  bytes += (double) near_x0.capacity() * sizeof(double);
  return bytes;
}
