/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: a pair of doubles as one value (x and y of a vector, two
   components of a tensor) for the 2D pair loops.

   With GCC, Clang and the Intel LLVM compilers this is a generic vector
   type (vector_size 16: one SSE2 register on x86-64, NEON on ARM64, two
   scalars elsewhere); other compilers get a plain struct.  Every operation
   acts on each lane as the scalar operation would, so results are the same
   bits as the scalar code with the same expression order.
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_SIMD_H
#define LMP_SPHFRAC_SIMD_H

namespace SPHFRAC_NS {

#if defined(__GNUC__) || defined(__clang__)

typedef double v2d __attribute__((vector_size(16)));
// unaligned, may alias double arrays
typedef double v2d_u __attribute__((vector_size(16), aligned(8), may_alias));

inline v2d load2(const double *p)
{
  return *(const v2d_u *) p;
}
inline void store2(double *p, v2d a)
{
  *(v2d_u *) p = a;
}
inline v2d splat2(double a)
{
  return v2d{a, a};
}
inline v2d make2(double a, double b)
{
  return v2d{a, b};
}

#else

struct v2d {
  double e[2];
  double operator[](int k) const { return e[k]; }
  double &operator[](int k) { return e[k]; }
};
inline v2d make2(double a, double b)
{
  v2d r;
  r.e[0] = a;
  r.e[1] = b;
  return r;
}
inline v2d splat2(double a)
{
  return make2(a, a);
}
inline v2d load2(const double *p)
{
  return make2(p[0], p[1]);
}
inline void store2(double *p, v2d a)
{
  p[0] = a.e[0];
  p[1] = a.e[1];
}
inline v2d operator+(v2d a, v2d b)
{
  return make2(a.e[0] + b.e[0], a.e[1] + b.e[1]);
}
inline v2d operator-(v2d a, v2d b)
{
  return make2(a.e[0] - b.e[0], a.e[1] - b.e[1]);
}
inline v2d operator*(v2d a, v2d b)
{
  return make2(a.e[0] * b.e[0], a.e[1] * b.e[1]);
}
inline v2d operator*(v2d a, double b)
{
  return make2(a.e[0] * b, a.e[1] * b);
}
inline v2d &operator+=(v2d &a, v2d b)
{
  a = a + b;
  return a;
}
inline v2d &operator-=(v2d &a, v2d b)
{
  a = a - b;
  return a;
}

#endif

// (a1, a0): the lanes swapped
inline v2d swap2(v2d a)
{
  return make2(a[1], a[0]);
}

}    // namespace SPHFRAC_NS

#endif
