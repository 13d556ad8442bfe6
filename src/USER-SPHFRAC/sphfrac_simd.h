/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: a pair (a quadruple, an octuple) of doubles as one value (x and y
   of a vector, components of a tensor) for the pair loops.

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

// always inlined: the AVX2 pair loops (pair_sphfrac_avx2.cpp) use these default-target helpers,
// and a 32-byte vector passed to an out-of-line copy would take another calling convention there
// (GCC's -Wpsabi note, silenced here: no such call remains)
#define SPHFRAC_SIMD_INLINE inline __attribute__((always_inline))
// the same for a lambda of a pair loop (its body is part of the loop's arithmetic: with FMA the
// compiler fuses across it only where it is inlined)
#define SPHFRAC_LAMBDA_INLINE __attribute__((always_inline))
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

typedef double v2d __attribute__((vector_size(16)));
// unaligned, may alias double arrays
typedef double v2d_u __attribute__((vector_size(16), aligned(8), may_alias));

SPHFRAC_SIMD_INLINE v2d load2(const double *p)
{
  return *(const v2d_u *) p;
}
SPHFRAC_SIMD_INLINE void store2(double *p, v2d a)
{
  *(v2d_u *) p = a;
}
SPHFRAC_SIMD_INLINE v2d splat2(double a)
{
  return v2d{a, a};
}
SPHFRAC_SIMD_INLINE v2d make2(double a, double b)
{
  return v2d{a, b};
}

// (c[I0], c[I1]) of the four lanes c = (a0 a1 b0 b1)
typedef long long v2i_sphfrac __attribute__((vector_size(16)));
template <int I0, int I1> SPHFRAC_SIMD_INLINE v2d shuf2(v2d a, v2d b)
{
#if defined(__clang__)
  return __builtin_shufflevector(a, b, I0, I1);
#else
  return __builtin_shuffle(a, b, v2i_sphfrac{I0, I1});
#endif
}

typedef double v4d __attribute__((vector_size(32)));
typedef double v4d_u __attribute__((vector_size(32), aligned(8), may_alias));

SPHFRAC_SIMD_INLINE v4d load4(const double *p)
{
  return *(const v4d_u *) p;
}
SPHFRAC_SIMD_INLINE void store4(double *p, v4d a)
{
  *(v4d_u *) p = a;
}
SPHFRAC_SIMD_INLINE v4d make4(double a, double b, double c, double d)
{
  return v4d{a, b, c, d};
}
SPHFRAC_SIMD_INLINE v4d splat4(double a)
{
  return v4d{a, a, a, a};
}
// (c[I0], c[I1], c[I2], c[I3]) of the eight lanes c = (a0 a1 a2 a3 b0 b1 b2 b3)
typedef long long v4i_sphfrac __attribute__((vector_size(32)));
template <int I0, int I1, int I2, int I3> SPHFRAC_SIMD_INLINE v4d shuf4(v4d a, v4d b)
{
#if defined(__clang__)
  return __builtin_shufflevector(a, b, I0, I1, I2, I3);
#else
  return __builtin_shuffle(a, b, v4i_sphfrac{I0, I1, I2, I3});
#endif
}

// eight lanes (the AVX-512 loops; elsewhere the compiler splits them).  No broadcast helper: built
// here, for the default target, GCC expands it lane by lane in the AVX-512 loops (they broadcast
// with lane shuffles and scalar operands instead)
typedef double v8d __attribute__((vector_size(64)));
typedef double v8d_u __attribute__((vector_size(64), aligned(8), may_alias));
typedef long long v8i_sphfrac __attribute__((vector_size(64)));

SPHFRAC_SIMD_INLINE v8d load8(const double *p)
{
  return *(const v8d_u *) p;
}
SPHFRAC_SIMD_INLINE void store8(double *p, v8d a)
{
  *(v8d_u *) p = a;
}
// (c[I0], ..., c[I7]) of the sixteen lanes c = (a0 .. a7 b0 .. b7)
template <int I0, int I1, int I2, int I3, int I4, int I5, int I6, int I7>
SPHFRAC_SIMD_INLINE v8d shuf8(v8d a, v8d b)
{
#if defined(__clang__)
  return __builtin_shufflevector(a, b, I0, I1, I2, I3, I4, I5, I6, I7);
#else
  return __builtin_shuffle(a, b, v8i_sphfrac{I0, I1, I2, I3, I4, I5, I6, I7});
#endif
}

#pragma GCC diagnostic pop

#else

#define SPHFRAC_SIMD_INLINE inline
#define SPHFRAC_LAMBDA_INLINE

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
inline v2d operator/(v2d a, v2d b)
{
  return make2(a.e[0] / b.e[0], a.e[1] / b.e[1]);
}
inline v2d operator-(v2d a)
{
  return make2(-a.e[0], -a.e[1]);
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

template <int I0, int I1> inline v2d shuf2(v2d a, v2d b)
{
  const double c[4] = {a.e[0], a.e[1], b.e[0], b.e[1]};
  return make2(c[I0], c[I1]);
}

struct v4d {
  double e[4];
  double operator[](int k) const { return e[k]; }
  double &operator[](int k) { return e[k]; }
};
inline v4d make4(double a, double b, double c, double d)
{
  v4d r;
  r.e[0] = a;
  r.e[1] = b;
  r.e[2] = c;
  r.e[3] = d;
  return r;
}
inline v4d load4(const double *p)
{
  return make4(p[0], p[1], p[2], p[3]);
}
inline void store4(double *p, v4d a)
{
  for (int k = 0; k < 4; k++) p[k] = a.e[k];
}
inline v4d operator+(v4d a, v4d b)
{
  return make4(a.e[0] + b.e[0], a.e[1] + b.e[1], a.e[2] + b.e[2], a.e[3] + b.e[3]);
}
inline v4d operator*(v4d a, v4d b)
{
  return make4(a.e[0] * b.e[0], a.e[1] * b.e[1], a.e[2] * b.e[2], a.e[3] * b.e[3]);
}
inline v4d &operator+=(v4d &a, v4d b)
{
  a = a + b;
  return a;
}
inline v4d operator-(v4d a, v4d b)
{
  return make4(a.e[0] - b.e[0], a.e[1] - b.e[1], a.e[2] - b.e[2], a.e[3] - b.e[3]);
}
inline v4d operator-(v4d a)
{
  return make4(-a.e[0], -a.e[1], -a.e[2], -a.e[3]);
}
inline v4d splat4(double a)
{
  return make4(a, a, a, a);
}
template <int I0, int I1, int I2, int I3> inline v4d shuf4(v4d a, v4d b)
{
  const double c[8] = {a.e[0], a.e[1], a.e[2], a.e[3], b.e[0], b.e[1], b.e[2], b.e[3]};
  return make4(c[I0], c[I1], c[I2], c[I3]);
}

struct v8d {
  double e[8];
  double operator[](int k) const { return e[k]; }
  double &operator[](int k) { return e[k]; }
};
inline v8d load8(const double *p)
{
  v8d r;
  for (int k = 0; k < 8; k++) r.e[k] = p[k];
  return r;
}
inline void store8(double *p, v8d a)
{
  for (int k = 0; k < 8; k++) p[k] = a.e[k];
}
inline v8d operator+(v8d a, v8d b)
{
  for (int k = 0; k < 8; k++) a.e[k] += b.e[k];
  return a;
}
inline v8d operator-(v8d a, v8d b)
{
  for (int k = 0; k < 8; k++) a.e[k] -= b.e[k];
  return a;
}
inline v8d operator*(v8d a, v8d b)
{
  for (int k = 0; k < 8; k++) a.e[k] *= b.e[k];
  return a;
}
inline v8d &operator-=(v8d &a, v8d b)
{
  a = a - b;
  return a;
}
inline v8d operator*(double a, v8d b)
{
  for (int k = 0; k < 8; k++) b.e[k] *= a;
  return b;
}
template <int I0, int I1, int I2, int I3, int I4, int I5, int I6, int I7> inline v8d shuf8(v8d a, v8d b)
{
  double c[16];
  for (int k = 0; k < 8; k++) {
    c[k] = a.e[k];
    c[8 + k] = b.e[k];
  }
  v8d r;
  const int idx[8] = {I0, I1, I2, I3, I4, I5, I6, I7};
  for (int k = 0; k < 8; k++) r.e[k] = c[idx[k]];
  return r;
}

#endif

#if defined(__GNUC__) || defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
// (a[I0], a[I1], a[I2], a[I3])
template <int I0, int I1, int I2, int I3> SPHFRAC_SIMD_INLINE v4d perm4(v4d a)
{
  return shuf4<I0, I1, I2, I3>(a, a);
}
#if defined(__GNUC__) || defined(__clang__)
#pragma GCC diagnostic pop
#endif

// (a1, a0): the lanes swapped
SPHFRAC_SIMD_INLINE v2d swap2(v2d a)
{
  return make2(a[1], a[0]);
}

}    // namespace SPHFRAC_NS

#endif
