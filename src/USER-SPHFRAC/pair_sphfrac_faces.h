/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: pair sphfrac, the force of a face pair (a pair across a
   fissure or crack cut, see sphfrac_crackface.h) for the force loops of
   pair_sphfrac_loops.h.  The rest of the mechanism (face list, history,
   volumes) is in pair_sphfrac_faces.cpp.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_SPHFRAC_FACES_H
#define LMP_PAIR_SPHFRAC_FACES_H

#include "pair_sphfrac.h"

#include "atom.h"
#include "fix_neigh_history.h"
#include "fix_sphfrac_fluid.h"
#include "sphfrac_crackface.h"
#include "sphfrac_kernels.h"

#include <cmath>

namespace LAMMPS_NS {

// the force fp on i of the face pair (i, j) at list entry ii, position jj (d = x_i - x_j, r2 = |d|^2
// inside the support, volumes Vi, Vj): contact in the cut frame with Coulomb friction where the faces
// are closed, the fluid pressure of the fissure where fix sphfrac/fluid sets one.  Reads the pair's
// reference and last slip from its history and writes this step's slip (the same value on every
// call of a step: the tally pass repeats the force pass's numbers)
template <int DIM>
void PairSPHFrac::face_pair_force(int i, int j, int ii, int jj, const double *d, double r2, double Vi, double Vj,
                                  int itype, int jtype, double *fp)
{
  using namespace SPHFRAC_NS;
  for (int k = 0; k < DIM; k++) fp[k] = 0.0;
  (void) j;
  double *hv = face_history->firstvalue[i] + FACE_HISTORY * jj;
  const int who = facewho[pairoff[ii] + jj];
  double nraw[3];
  face_cut_normal(who, nraw);
  double n[3];
  if (!face_orient(DIM, nraw, hv, n)) return;
  const double r = sqrt(r2);
  double w, dwdr;
  kernel_eval(kernel, r / h, kernel_norm(kernel, DIM, h), 1.0 / h, w, dwdr);
  const double a = face_area_weight(Vi, Vj, dwdr, r, face_opening(DIM, n, d));
  double f[3] = {0.0, 0.0, 0.0};
  if (faces > 0.0) {
    double u[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < DIM; k++) u[k] = d[k] - hv[k];
    face_contact(DIM, n, u, hv + 3, a, facelaw[itype * (atom->ntypes + 1) + jtype], f, hv + 6);
  }
  if (fluid) {
    // a fissure's pressure, or the cluster's on the crack cut of a wet failed particle
    const double p = (who >= 0) ? fluid->pressure_of(who)
                                : (fluid->injecting() && fluid->particle_wet(-(who + 2))) ? fluid->cluster_pressure()
                                                                                          : 0.0;
    // on a crack cut over the area shares scaled to the crack's area (crack_face_scales)
    if (p != 0.0) face_pressure(DIM, n, p, (who >= 0 || crack_scale.empty()) ? a : a * crack_scale[-(who + 2)], f);
  }
  for (int k = 0; k < DIM; k++) fp[k] = f[k];
}

}    // namespace LAMMPS_NS

#endif
