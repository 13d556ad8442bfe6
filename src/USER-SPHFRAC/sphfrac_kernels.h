/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: solid SPH with kappa-kernel failure for LAMMPS.
   Smoothing kernels (pure functions, unit tested).

   Convention: h is the SMOOTHING LENGTH; both kernels have compact
   support radius 2h (q = r/h <= 2).  The pair_style takes h, not the
   support radius (unlike the SPH and MACHDYN packages).
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_KERNELS_H
#define LMP_SPHFRAC_KERNELS_H

#include <cmath>

namespace SPHFRAC_NS {

// the values of the pair_style keyword kernel (stored in restart files as these integers)
enum KernelType : int { KERNEL_CUBIC = 0, KERNEL_WENDLAND = 1 };

static constexpr double SPHFRAC_PI = 3.14159265358979323846;

// normalisation constant sigma_d / h^d
inline double kernel_norm(int kernel, int dim, double h)
{
  const double hd = (dim == 2) ? h * h : h * h * h;
  if (kernel == KERNEL_CUBIC) {
    if (dim == 2) return 10.0 / (7.0 * SPHFRAC_PI * hd);
    return 1.0 / (SPHFRAC_PI * hd);
  }
  // Wendland C2 (2D) / Wendland C2 (3D), written in q = r/h with support 2h
  if (dim == 2) return 7.0 / (4.0 * SPHFRAC_PI * hd);
  return 21.0 / (16.0 * SPHFRAC_PI * hd);
}

// W(r) and dW/dr for q = r/h, given the precomputed norm; zero for q >= 2
inline void kernel_eval(int kernel, double q, double norm, double hinv, double &w, double &dwdr)
{
  if (q >= 2.0) {
    w = 0.0;
    dwdr = 0.0;
    return;
  }
  if (kernel == KERNEL_CUBIC) {
    if (q < 1.0) {
      w = norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
      dwdr = norm * hinv * (-3.0 * q + 2.25 * q * q);
    } else {
      const double t = 2.0 - q;
      w = norm * 0.25 * t * t * t;
      dwdr = -norm * hinv * 0.75 * t * t;
    }
  } else {
    const double t = 1.0 - 0.5 * q;
    const double t3 = t * t * t;
    w = norm * t3 * t * (1.0 + 2.0 * q);
    // d/dq [(1-q/2)^4 (1+2q)] = -5 q (1-q/2)^3
    dwdr = -norm * hinv * 5.0 * q * t3;
  }
}

// the same W and dW/dr for 0 <= q <= 2 (inside the support), with the piece of the cubic spline
// chosen by selects instead of branches (identical values), for the pair loops
inline void kernel_eval_inside(int kernel, double q, double norm, double hinv, double &w, double &dwdr)
{
  if (kernel == KERNEL_CUBIC) {
    const double t = 2.0 - q;
    const double w_in = norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const double d_in = norm * hinv * (-3.0 * q + 2.25 * q * q);
    const double w_out = norm * 0.25 * t * t * t;
    const double d_out = -norm * hinv * 0.75 * t * t;
    const bool inner = q < 1.0;
    w = inner ? w_in : w_out;
    dwdr = inner ? d_in : d_out;
  } else {
    const double t = 1.0 - 0.5 * q;
    const double t3 = t * t * t;
    w = norm * t3 * t * (1.0 + 2.0 * q);
    dwdr = -norm * hinv * 5.0 * q * t3;
  }
}

inline double kernel_value(int kernel, int dim, double r, double h)
{
  double w, dw;
  kernel_eval(kernel, r / h, kernel_norm(kernel, dim, h), 1.0 / h, w, dw);
  return w;
}

inline double kernel_deriv(int kernel, int dim, double r, double h)
{
  double w, dw;
  kernel_eval(kernel, r / h, kernel_norm(kernel, dim, h), 1.0 / h, w, dw);
  return dw;
}

}    // namespace SPHFRAC_NS

#endif
