/* ----------------------------------------------------------------------
   USER-SPHFRAC: the pair loops of pair sphfrac compiled for AVX-512 (F, VL,
   DQ, BW) with FMA (x86-64, GCC), the loops chosen by default where the
   processor has them.  The source is the same as that of the AVX2 + FMA
   loops; the target gives the compiler 32 vector registers instead of 16
   (fewer spills in the 3D loops) and 8-wide vectors where it vectorises
   (the kernel stage's square roots and divisions).  Multiplies and adds
   are fused as in pair_sphfrac_fma.cpp; where the compiler forms the
   vector operations differently the last bits differ from those loops
   (the 2D decks of the checks give the same bits, the 3D ones differ in
   the 15th digit).  Every rank and thread runs these same instances.
   Other compilers and processors compile the same instances for the
   default target (the set reports itself not compiled, it is never chosen).
------------------------------------------------------------------------- */

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"    // see pair_sphfrac_loops.h
#endif

#define SPHFRAC_UNIT_ISA ISA_AVX512
#define SPHFRAC_UNIT_TARGET _Pragma("GCC target(\"avx2,fma,avx512f,avx512vl,avx512dq,avx512bw\")")
#define SPHFRAC_UNIT_LOOPS loops_avx512
#define SPHFRAC_UNIT_NAME "avx512"
#define SPHFRAC_UNIT_LOG "compiled for AVX-512 with FMA"
#define SPHFRAC_UNIT_NEEDS "AVX-512 (F, VL, DQ, BW and FMA)"
#define SPHFRAC_UNIT_CPU \
  __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("avx512f") && \
  __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw")
#include "sphfrac_isa_unit.h"
