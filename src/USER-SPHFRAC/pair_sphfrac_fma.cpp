/* ----------------------------------------------------------------------
   USER-SPHFRAC: the pair loops of pair sphfrac compiled for AVX2 with FMA
   (x86-64, GCC), the loops chosen by default where the processor has both.
   The compiler fuses a multiply and the add that uses it into one
   operation with one rounding (floating-point contraction: GCC's default
   for C++, also set for this file by the build; SPHFRAC_ISA=avx2 runs the
   unfused loops): results differ from the default and AVX2 loops in the
   last bits.  Every rank and thread runs these same instances, so ranks
   and threads change the results no more than with the other loops, and
   thermo output not at all (force_pass).  Other compilers and
   processors compile the same instances for the default target
   (the set reports itself not compiled, it is never chosen).
------------------------------------------------------------------------- */

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"    // see pair_sphfrac_loops.h
#endif

#define SPHFRAC_UNIT_ISA ISA_AVX2FMA
#define SPHFRAC_UNIT_TARGET _Pragma("GCC target(\"avx2,fma\")")
#define SPHFRAC_UNIT_LOOPS loops_fma
#define SPHFRAC_UNIT_NAME "fma"
#define SPHFRAC_UNIT_LOG "compiled for AVX2 with FMA"
#define SPHFRAC_UNIT_NEEDS "AVX2 + FMA"
#define SPHFRAC_UNIT_CPU \
  __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")
#include "sphfrac_isa_unit.h"
