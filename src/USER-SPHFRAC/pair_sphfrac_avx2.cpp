/* ----------------------------------------------------------------------
   USER-SPHFRAC: the pair loops of pair sphfrac compiled for AVX2 without
   FMA (x86-64, GCC): VEX-encoded SSE/AVX instructions and 4-wide vector
   loops where the compiler finds them.  Target "avx2" does not enable FMA,
   so every operation is the same IEEE double operation as in the default
   build and the results are the same bits (SPHFRAC_ISA=avx2).
   PairSPHFrac::choose_isa() runs these only where the processor has AVX2.
   Other compilers and processors compile the same instances for the
   default target (the set reports itself not compiled, it is never chosen).
------------------------------------------------------------------------- */

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"    // see pair_sphfrac_loops.h
#endif

#define SPHFRAC_UNIT_ISA ISA_AVX2
#define SPHFRAC_UNIT_TARGET _Pragma("GCC target(\"avx2\")")
#define SPHFRAC_UNIT_LOOPS loops_avx2
#define SPHFRAC_UNIT_NAME "avx2"
#define SPHFRAC_UNIT_LOG "compiled for AVX2 without FMA (the default loops' bits)"
#define SPHFRAC_UNIT_NEEDS "AVX2"
#define SPHFRAC_UNIT_CPU \
  __builtin_cpu_supports("avx2")
#include "sphfrac_isa_unit.h"
