/* ----------------------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac, crack faces (sphfrac_crackface.h)

   - faces_init():      at init: the fluid fix, the per-pair history (fix
                        NEIGH_HISTORY, which carries it across neighbor
                        list builds, rank changes and restart files), the
                        face law of each pair of types
   - build_face_list(): the face pairs of the neighbor list (after the cuts)
   - faces_prepare():   before the force pass: a new face pair takes its
                        relative position as its reference; on a step (not
                        at setup) the slip of the last step becomes the one
                        the forces start from, so a force pass at setup
                        (restarted run) repeats the last step's bits
   - faces_measure():   after the force pass: the volume of each fissure's
                        opening for fix sphfrac/fluid (the wet crack cuts'
                        opening from the initial positions of
                        initial_positions_init())
   The force of a face pair: face_pair_force() (pair_sphfrac_faces.h),
   called by the force loops for the pairs that are not bonded.
------------------------------------------------------------------------- */

#include "pair_sphfrac.h"
#include "pair_sphfrac_faces.h"

#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "fix_sphfrac_fluid.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "sphfrac_compat.h"
#include "sphfrac_physics.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace SPHFRAC_NS;

static constexpr const char *FACE_HISTORY_ID = "SPHFRAC_FACE_HISTORY";

void PairSPHFrac::faces_init()
{
  fluid = nullptr;
  int nfluid = 0;
  for (int k = 0; k < modify->nfix; k++)
    if (strcmp(modify->fix[k]->style, "sphfrac/fluid") == 0) {
      fluid = dynamic_cast<FixSPHFracFluid *>(modify->fix[k]);
      nfluid++;
    }
  if (nfluid > 1) error->all(FLERR, "pair sphfrac: at most one fix sphfrac/fluid is allowed, found {}", nfluid);
  if (fluid) {
    if (seg.empty())
      error->all(FLERR, "fix sphfrac/fluid needs the fissures of pair_style sphfrac's 'fissures' keyword");
    fluid->attach(seg.size() / segstride);
    if (fluid->injecting() && failure_on && !(crackcut > 0.0))
      error->all(FLERR, "fix sphfrac/fluid inject needs pair_style sphfrac crackcut (the fluid fills the crack "
                 "cuts of the failed particles), or failure no");
  }
  initial_positions_init();
  if (!faces_on()) return;
  face_history = dynamic_cast<FixNeighHistory *>(SPHFRAC_NS::find_fix(modify, FACE_HISTORY_ID));
  if (!face_history)
    face_history = dynamic_cast<FixNeighHistory *>(
        modify->add_fix(fmt::format("{} all NEIGH_HISTORY {}", FACE_HISTORY_ID, FACE_HISTORY)));
  if (!face_history) error->all(FLERR, "pair sphfrac: fix {} is not a fix NEIGH_HISTORY", FACE_HISTORY_ID);
  face_history->pair = this;
  // history for every pair of the list (the list is built to the support + skin, not to a contact)
  beyond_contact = 1;
  const int nt = atom->ntypes;
  facelaw.assign((nt + 1) * (nt + 1), FaceLaw());
  for (int a = 1; a <= nt; a++)
    for (int b = 1; b <= nt; b++) {
      if (!setflag[a][a] || !setflag[b][b]) continue;
      const double E = 0.5 * (youngs[a] + youngs[b]);
      const double G = 0.5 * (youngs[a] / (2.0 * (1.0 + poisson[a])) + youngs[b] / (2.0 * (1.0 + poisson[b])));
      const double d0 = pow(0.5 * (atom->mass[a] / rho0[a] + atom->mass[b] / rho0[b]), 1.0 / dim);
      facelaw[a * (nt + 1) + b] =
          face_law(faces, E, G, d0, 0.5 * (friction[a] + friction[b]), 0.5 * (cohesion[a] + cohesion[b]));
    }
}

void PairSPHFrac::initial_positions_init()
{
  for (int k = 0; k < 3; k++) idx_x0[k] = -1;
  idx_x0set = -1;
  if (!fluid || !fluid->injecting() || !failure_on || !(crackcut > 0.0)) return;
  Fix *fix = SPHFRAC_NS::find_fix(modify, INITIAL_FIX_ID);
  if (!fix)
    fix = modify->add_fix(fmt::format("{} all property/atom d_sphfrac_x0 d_sphfrac_y0 d_sphfrac_z0 i_sphfrac_x0set "
                                      "ghost yes", INITIAL_FIX_ID));
  fix->wd_section = 0;
  static const char *names[3] = {"sphfrac_x0", "sphfrac_y0", "sphfrac_z0"};
  int flag, cols;
  for (int k = 0; k < 3; k++) {
    idx_x0[k] = atom->find_custom(names[k], flag, cols);
    if (idx_x0[k] < 0 || flag != 1) error->all(FLERR, "pair sphfrac: per-atom field d_{} is missing", names[k]);
  }
  idx_x0set = atom->find_custom("sphfrac_x0set", flag, cols);
  if (idx_x0set < 0 || flag != 0) error->all(FLERR, "pair sphfrac: per-atom field i_sphfrac_x0set is missing");
  // an atom without them (new, or created since the last run) takes its present position
  double **x = atom->x;
  int *set = atom->ivector[idx_x0set];
  for (int i = 0; i < atom->nlocal; i++)
    if (!set[i]) {
      for (int k = 0; k < 3; k++) atom->dvector[idx_x0[k]][i] = x[i][k];
      set[i] = 1;
    }
}

void PairSPHFrac::build_face_list()
{
  face_ii.clear();
  face_jj.clear();
  if (!faces_on() || (int) facewho.size() != pairoff[list->inum]) return;
  const int inum = list->inum;
  for (int ii = 0; ii < inum; ii++)
    for (int q = pairoff[ii]; q < pairoff[ii + 1]; q++)
      if (facewho[q] != FACE_NONE) {
        face_ii.push_back(ii);
        face_jj.push_back(q - pairoff[ii]);
      }
}

void PairSPHFrac::faces_prepare(int setup)
{
  if (fluid) fluid->begin_step(elapsed_time(), setup != 0);
  if (!face_history) return;
  double **x = atom->x;
  const int *ilist = list->ilist;
  int **firstneigh = list->firstneigh;
  for (size_t m = 0; m < face_ii.size(); m++) {
    const int i = ilist[face_ii[m]], jj = face_jj[m];
    const int j = firstneigh[i][jj] & NEIGHMASK;
    int *flag = face_history->firstflag[i] + jj;
    double *hv = face_history->firstvalue[i] + FACE_HISTORY * jj;
    if (!*flag) {
      for (int k = 0; k < 3; k++) {
        hv[k] = x[i][k] - x[j][k];
        hv[3 + k] = hv[6 + k] = 0.0;
      }
      *flag = 1;
    } else if (!setup) {
      for (int k = 0; k < 3; k++) hv[3 + k] = hv[6 + k];
    }
  }
  crack_face_scales();
}

// the area share of the face pair (i, j) (d = x_i - x_j, r2 = |d|^2) across the cut of normal nraw,
// oriented along the pair's reference hv; false where the cut has no normal
bool PairSPHFrac::face_pair_area(int i, int j, const double *d, double r2, const double *hv, const double *nraw,
                                 double *n, double &a) const
{
  if (!face_orient(dim, nraw, hv, n)) return false;
  const double r = sqrt(r2);
  double w, dwdr;
  kernel_eval(kernel, r / h, kernel_norm(kernel, dim, h), 1.0 / h, w, dwdr);
  const double *mass = atom->mass;
  const int *type = atom->type;
  const double *rho = atom->dvector[idx_rho];
  a = face_area_weight(mass[type[i]] / rho[i], mass[type[j]] / rho[j], dwdr, r, face_opening(dim, n, d));
  return true;
}

void PairSPHFrac::crack_face_scales()
{
  crack_scale.clear();
  // 2D only: in 3D the scaled shares of a ring of failed particles around a disc notch fail the
  // particles beside the crack plane (penny injection at R/dx = 4: 27 of 75 failed particles more
  // than one spacing off the plane, none unscaled), so 3D crack cuts keep their kernel shares
  if (!fluid || !fluid->injecting() || !(crackcut > 0.0) || !face_history || dim != 2) return;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  crack_scale.assign(nall, 0.0);
  double **x = atom->x;
  const int *ilist = list->ilist;
  int **firstneigh = list->firstneigh;
  const bool newton = force->newton_pair;
  for (size_t m = 0; m < face_ii.size(); m++) {
    const int ii = face_ii[m], jj = face_jj[m];
    const int who = facewho[pairoff[ii] + jj];
    if (who >= 0) continue;
    const int i = ilist[ii], j = firstneigh[i][jj] & NEIGHMASK;
    double d[3] = {0.0, 0.0, 0.0}, r2 = 0.0;
    for (int k = 0; k < dim; k++) {
      d[k] = x[i][k] - x[j][k];
      r2 += d[k] * d[k];
    }
    if (r2 >= 4.0 * h * h) continue;
    const double *hv = face_history->firstvalue[i] + FACE_HISTORY * jj;
    double nraw[3], n[3], a;
    face_cut_normal(who, nraw);
    if (!face_pair_area(i, j, d, r2, hv, nraw, n, a)) continue;
    // a pair with a ghost is on both ranks' lists without newton
    crack_scale[-(who + 2)] += (newton || j < nlocal) ? a : 0.5 * a;
  }
  comm_crackscale = 1;
  const int save = comm_reverse;
  comm_reverse = 1;
  reverse_comm_pair(comm, this);
  comm_reverse = save;
  const int *type = atom->type;
  const double *cn[3] = {atom->dvector[idx_cn[0]], atom->dvector[idx_cn[1]], atom->dvector[idx_cn[2]]};
  for (int k = 0; k < nlocal; k++) {
    if (!(crack_scale[k] > 0.0)) continue;
    double nk[3] = {cn[0][k], cn[1][k], cn[2][k]}, nn = 0.0;
    for (int q = 0; q < dim; q++) nn += nk[q] * nk[q];
    for (int q = 0; q < dim; q++) nk[q] /= sqrt(nn);
    crack_scale[k] = crack_face_scale(crack_cell_area(dim, nk, dp[type[k]]), crack_scale[k]);
  }
  forward_comm_pair(comm, this);
  comm_crackscale = 0;
}

void PairSPHFrac::face_cut_normal(int who, double *nraw) const
{
  nraw[0] = nraw[1] = nraw[2] = 0.0;
  if (who >= 0) {
    const double *s = &seg[segstride * who];
    if (segstride == 4) SPHFRAC_NS::segment_normal(s, nraw);
    else
      for (int k = 0; k < 3; k++) nraw[k] = s[3 + k];
  } else {
    for (int k = 0; k < 3; k++) nraw[k] = atom->dvector[idx_cn[k]][-(who + 2)];
  }
}

void PairSPHFrac::faces_measure()
{
  if (!fluid) return;
  const int nseg = seg.size() / segstride;
  // per fissure, then the wet crack cuts of an injection's cluster
  std::vector<double> vol(nseg + 1, 0.0), all(nseg + 1, 0.0);
  double **x = atom->x;
  const int *type = atom->type;
  const double *mass = atom->mass;
  const double *rho = atom->dvector[idx_rho];
  const int *ilist = list->ilist;
  int **firstneigh = list->firstneigh;
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair;
  const double norm = kernel_norm(kernel, dim, h), hinv = 1.0 / h;
  const double *x0[3] = {nullptr, nullptr, nullptr};
  if (idx_x0[0] >= 0)
    for (int k = 0; k < 3; k++) x0[k] = atom->dvector[idx_x0[k]];
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  for (size_t m = 0; m < face_ii.size(); m++) {
    const int ii = face_ii[m], jj = face_jj[m];
    const int who = facewho[pairoff[ii] + jj];
    const int i = ilist[ii], j = firstneigh[i][jj] & NEIGHMASK;
    // the crack cuts of failed particles count for the cluster of an injection once wet
    const bool wetcrack = who < 0 && fluid->injecting() && fluid->particle_wet(-(who + 2));
    if (who < 0 && !wetcrack) continue;
    double d[3] = {0.0, 0.0, 0.0}, r2 = 0.0;
    for (int k = 0; k < dim; k++) {
      d[k] = x[i][k] - x[j][k];
      r2 += d[k] * d[k];
    }
    if (r2 >= 4.0 * h * h) continue;
    const double *hv = face_history ? face_history->firstvalue[i] + FACE_HISTORY * jj : nullptr;
    if (!hv) continue;
    double nraw[3], n[3];
    face_cut_normal(who, nraw);
    if (!face_orient(dim, nraw, hv, n)) continue;
    const double r = sqrt(r2);
    double w, dwdr;
    kernel_eval(kernel, r * hinv, norm, hinv, w, dwdr);
    double a = face_area_weight(mass[type[i]] / rho[i], mass[type[j]] / rho[j], dwdr, r,
                                face_opening(dim, n, d));
    double un;
    if (wetcrack && !crack_scale.empty()) a *= crack_scale[-(who + 2)];
    if (wetcrack && x0[0]) {
      // a crack cut opens from the pair's relative position in the initial configuration
      const double x0i[3] = {x0[0][i], x0[1][i], x0[2][i]}, x0j[3] = {x0[0][j], x0[1][j], x0[2][j]};
      un = face_opening_since(dim, n, d, x0i, x0j, domain->prd, periodic);
    } else {
      double u[3] = {0.0, 0.0, 0.0};
      for (int k = 0; k < dim; k++) u[k] = d[k] - hv[k];
      un = face_opening(dim, n, u);
    }
    // a pair with a ghost is on both ranks' lists without newton
    const double share = (newton || j < nlocal) ? 1.0 : 0.5;
    if (un > 0.0) {
      if (who >= 0) vol[who] += share * a * un;
      else vol[nseg] += share * a * un;
    }
  }
  if (nseg) MPI_Allreduce(vol.data(), all.data(), nseg + 1, MPI_DOUBLE, MPI_SUM, world);
  // the cluster: its wet fissures and the wet crack cuts
  double vcluster = all[nseg];
  all.resize(nseg);
  if (fluid->injecting()) {
    for (int k = 0; k < nseg; k++)
      if (fluid->fissure_is_wet(k)) vcluster += all[k];
    fluid->set_cluster_volume(vcluster, update->setupflag);
  }
  fluid->set_volumes(all, update->setupflag);
}
