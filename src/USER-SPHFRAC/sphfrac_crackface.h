/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: crack faces, the one mechanism of the pairs across a cut
   (preset fissure segment or disc, crack plane of a failed particle)

   A cut pair (i, j) does not interact through the SPH stress sums.  Its
   faces act on each other through
   - a compression-only penalty contact in the frame of the cut plane
     (unit normal n, oriented from j's side to i's): closure from the
     relative displacement u = x_ij - X_ij of the pair since its reference
     X_ij (its relative position when it was first seen as a cut pair),
     u_n = u . n; a normal force k_n a (-u_n) when u_n < 0 and a tangential
     force from the elastic part of the tangential displacement, capped by
     Coulomb's law |f_t| <= mu f_n + c a (slip beyond the cap is kept as the
     pair's slip, its history); nothing when the pair is open (u_n >= 0);
   - a fluid pressure p in the cut pushing the faces apart along n, p a.
   a is the pair's share of the face area (per unit thickness in 2D):
   a_ij = 2 V_i V_j |dW/dr| |x_ij . n| / r.  Over the pairs across a plane
   in a continuum, sum_i sum_j V_i V_j (-grad_i W_ij) . n = A / 2 (the
   kernel's half-space fraction is 1/2 on the plane), so sum a_ij = A
   (square lattice, cubic spline: 0.991 A at h = 1.2 dx, 1.011 A at 1.3 dx).
   The same a weights the volume of the opening, V = sum a_ij max(u_n, 0),
   the work conjugate of p (the pressure's work is p dV).  The opening of
   the volume of a crack cut (a pair cut because a particle failed) is
   measured from the pair's relative position in the initial configuration,
   not from the one at cutting: the stretch the pair had reached as an
   intact bond before its particle failed is part of the crack's opening
   (a preset fissure's pairs take their reference in the initial
   configuration too).  The fluid's pressure force and volume of a crack
   cut use the area shares scaled per failed particle to sum to the crack
   plane's area in its cell (crack_face_scale).  The contact keeps the reference at cutting, so that
   a cut under compression starts from the force it carried, not from a
   penalty closure of its elastic strain.
   Every force here is f on i, -f on j (antisymmetric under i <-> j, since
   n, u and the slip change sign with the pair's orientation): momentum is
   conserved exactly; the penalty is elastic (conservative) and the
   Coulomb cap only removes energy (slip dissipates f_t . d(slip) >= 0).
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_CRACKFACE_H
#define LMP_SPHFRAC_CRACKFACE_H

#include <cmath>

namespace SPHFRAC_NS {

// the face law of one pair of types: stiffnesses per unit area (Pa/m), friction, cohesion (Pa)
struct FaceLaw {
  double kn = 0.0, kt = 0.0, mu = 0.0, coh = 0.0;
};

// what the contact of a pair found: open (no force), sticking, or sliding at the Coulomb cap
enum FaceState { FACE_OPEN = 0, FACE_STICK = 1, FACE_SLIDE = 2 };

// the face law from the stiffness factor K (pair_style faces K: the interface is K times as stiff
// as one particle spacing d0 of the bulk: k_n = K E / d0, k_t = K G / d0) and mu, c
inline FaceLaw face_law(double K, double E, double G, double d0, double mu, double coh)
{
  FaceLaw law;
  law.kn = K * E / d0;
  law.kt = K * G / d0;
  law.mu = mu;
  law.coh = coh;
  return law;
}

// the pair's share a_ij of the face area: 2 V_i V_j |dW/dr| |x_ij . n| / r
inline double face_area_weight(double Vi, double Vj, double dwdr, double r, double xn)
{
  return 2.0 * Vi * Vj * std::fabs(dwdr) * std::fabs(xn) / r;
}

// unit normal of a cut oriented along the reference x0 (n . x0 >= 0); false if n is zero
inline bool face_orient(int dim, const double *nraw, const double *x0, double *n)
{
  double nn = 0.0, nx = 0.0;
  for (int k = 0; k < dim; k++) {
    nn += nraw[k] * nraw[k];
    nx += nraw[k] * x0[k];
  }
  if (!(nn > 0.0)) return false;
  const double s = ((nx < 0.0) ? -1.0 : 1.0) / std::sqrt(nn);
  for (int k = 0; k < dim; k++) n[k] = s * nraw[k];
  for (int k = dim; k < 3; k++) n[k] = 0.0;
  return true;
}

// normal of a 2D fissure segment (x1 y1 x2 y2), not normalised
inline void segment_normal(const double *s, double *n)
{
  n[0] = -(s[3] - s[1]);
  n[1] = s[2] - s[0];
  n[2] = 0.0;
}

// normal opening u_n = u . n of the relative displacement u
inline double face_opening(int dim, const double *n, const double *u)
{
  double un = 0.0;
  for (int k = 0; k < dim; k++) un += u[k] * n[k];
  return un;
}

// the normal opening (d - X0) . n of a pair with the current separation d = x_i - x_j since the
// relative position X0 = x0_i - x0_j of its ends in another configuration (x0: their positions
// there); along a periodic dimension (periodic[k] != 0, period prd[k]) X0 is taken as the image
// nearest to d, since a ghost's x0 is its owner's, not shifted with the ghost
inline double face_opening_since(int dim, const double *n, const double *d, const double *x0i, const double *x0j,
                                 const double *prd, const int *periodic)
{
  double un = 0.0;
  for (int k = 0; k < dim; k++) {
    double X0 = x0i[k] - x0j[k];
    if (periodic[k] && prd[k] > 0.0) X0 += prd[k] * std::round((d[k] - X0) / prd[k]);
    un += (d[k] - X0) * n[k];
  }
  return un;
}

// the area of the crack plane (unit normal n) through the centre of a failed particle's cell, a
// square (2D: length per unit thickness) or cube of side dp: dp / max|n_k| in 2D (exact), and
// dp^2 / max|n_k| in 3D (exact where the section is a parallelogram, i.e. the plane meets only
// the four faces parallel to the largest normal component's axis)
inline double crack_cell_area(int dim, const double *n, double dp)
{
  double nmax = 0.0;
  for (int k = 0; k < dim; k++) nmax = std::fmax(nmax, std::fabs(n[k]));
  if (!(nmax > 0.0)) return 0.0;
  return ((dim == 3) ? dp * dp : dp) / nmax;
}

// the factor of the area shares of the face pairs of one failed particle's crack cut, so that they
// sum to the crack's area in its cell: A_cell / sum a_ij (0 where no pair is cut).  The cut pairs
// of a crack through a failed particle skip its row, so they have a longer reach than the pairs
// across a fissure between two rows and their kernel shares sum to a fraction of the area only
// (cubic spline, square lattice, h = 1.2 dx: 0.057 A, against 0.991 A across a fissure)
inline double crack_face_scale(double cell_area, double area_sum)
{
  return (area_sum > 0.0) ? cell_area / area_sum : 0.0;
}

// the contact force on i of a cut pair (area share a, normal n, relative displacement u since the
// reference, slip of the last step slip_in) and the slip after it (slip_out, tangential): open
// (u_n >= 0): no force, the slip follows the faces (slip_out = u_t, so that faces closing again
// start without a stored tangential force); closed: f = k_n a (-u_n) n + f_t, f_t = -k_t a
// (u_t - slip_in_t) capped at mu f_n + c a, the part beyond the cap added to the slip
inline int face_contact(int dim, const double *n, const double *u, const double *slip_in, double a,
                        const FaceLaw &law, double *f, double *slip_out)
{
  const double un = face_opening(dim, n, u);
  double ut[3] = {0.0, 0.0, 0.0}, st[3] = {0.0, 0.0, 0.0};
  double sn = 0.0;
  for (int k = 0; k < dim; k++) sn += slip_in[k] * n[k];
  for (int k = 0; k < dim; k++) {
    ut[k] = u[k] - un * n[k];
    st[k] = slip_in[k] - sn * n[k];
  }
  for (int k = 0; k < 3; k++) f[k] = 0.0;
  if (!(un < 0.0)) {
    for (int k = 0; k < 3; k++) slip_out[k] = (k < dim) ? ut[k] : 0.0;
    return FACE_OPEN;
  }
  const double fn = law.kn * a * (-un);
  const double kta = law.kt * a;
  double ft[3] = {0.0, 0.0, 0.0}, ft2 = 0.0;
  for (int k = 0; k < dim; k++) {
    ft[k] = -kta * (ut[k] - st[k]);
    ft2 += ft[k] * ft[k];
  }
  const double cap = law.mu * fn + law.coh * a;
  int state = FACE_STICK;
  for (int k = 0; k < 3; k++) slip_out[k] = (k < dim) ? st[k] : 0.0;
  if (ft2 > cap * cap) {
    const double scale = (ft2 > 0.0) ? cap / std::sqrt(ft2) : 0.0;
    for (int k = 0; k < dim; k++) {
      ft[k] *= scale;
      // the elastic part left is -f_t / (k_t a)
      slip_out[k] = (kta > 0.0) ? ut[k] + ft[k] / kta : ut[k];
    }
    state = FACE_SLIDE;
  }
  for (int k = 0; k < dim; k++) f[k] = fn * n[k] + ft[k];
  return state;
}

// the force on i of a fluid pressure p in the cut: p a n (pushes the faces apart)
inline void face_pressure(int dim, const double *n, double p, double a, double *f)
{
  for (int k = 0; k < dim; k++) f[k] += p * a * n[k];
}

// pressure ramped in over t_ramp (t_ramp <= 0: at once)
inline double ramped(double target, double t, double t_ramp)
{
  if (!(t_ramp > 0.0) || t >= t_ramp) return target;
  return (t > 0.0) ? target * (t / t_ramp) : 0.0;
}

}    // namespace SPHFRAC_NS

#endif
