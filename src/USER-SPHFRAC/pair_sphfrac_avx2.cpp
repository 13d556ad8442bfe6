/* ----------------------------------------------------------------------
   USER-SPHFRAC: the pair loops of pair sphfrac compiled for AVX2 (x86-64,
   GCC): VEX-encoded SSE/AVX instructions and 4-wide vector loops where the
   compiler finds them.  No FMA (target "avx2" does not enable it), so every
   operation is the same IEEE double operation as in the default build and
   the results are the same bits.  PairSPHFrac::choose_isa() runs these only
   where the processor has AVX2.  Other compilers and processors get the
   default loops here too (avx2_compiled() is false).
------------------------------------------------------------------------- */

#include "pair_sphfrac.h"

#if defined(__GNUC__) && !defined(__clang__) && !defined(__INTEL_LLVM_COMPILER) && defined(__x86_64__)
#define SPHFRAC_AVX2_LOOPS 1
#endif

// everything the loops use from other headers is declared before the target switch, so that
// only the loops themselves (the ISA_AVX2 instances below) are compiled for AVX2
#include "atom.h"
#include "error.h"
#include "force.h"
#include "neigh_list.h"
#include "update.h"
#include "sphfrac_failure.h"
#include "sphfrac_kernels.h"
#include "sphfrac_physics.h"
#include "sphfrac_records.h"
#include "sphfrac_simd.h"

#include <cmath>
#include <cstring>

#ifdef SPHFRAC_AVX2_LOOPS
#pragma GCC diagnostic ignored "-Wpsabi"    // see pair_sphfrac_loops.h
#pragma GCC push_options
#pragma GCC target("avx2")
#endif

#include "pair_sphfrac_loops.h"

using namespace LAMMPS_NS;

// the instruction set of the loops this file instantiates: AVX2 where compiled for it, else the
// default loops (then choose_isa() never selects these, as avx2_compiled() is false)
#ifdef SPHFRAC_AVX2_LOOPS
#define SPHFRAC_THIS_ISA ISA_AVX2
#else
#define SPHFRAC_THIS_ISA ISA_GENERIC
#endif

bool PairSPHFrac::avx2_compiled()
{
  return SPHFRAC_THIS_ISA == ISA_AVX2;
}

void PairSPHFrac::rate_range_avx2(int iifrom, int iito, double *a, bool accumulate)
{
  rate_range_isa<SPHFRAC_THIS_ISA>(iifrom, iito, a, accumulate);
}

int PairSPHFrac::force_range_avx2(int iifrom, int iito, double *f, void *thr)
{
  return force_range_isa<SPHFRAC_THIS_ISA>(iifrom, iito, f, thr);
}

void PairSPHFrac::rate_pack_range_avx2(int from, int to, int vh_to, double *zero, int zero_to)
{
  rate_pack_range_isa<SPHFRAC_THIS_ISA>(from, to, vh_to, zero, zero_to);
}

int PairSPHFrac::update_range_avx2(int from, int to, double &lmax_bad)
{
  return update_range_isa<SPHFRAC_THIS_ISA>(from, to, lmax_bad);
}

void PairSPHFrac::force_pack_range_avx2(int from, int to, double **v, double *esum, int esum_to)
{
  force_pack_range_isa<SPHFRAC_THIS_ISA>(from, to, v, esum, esum_to);
}

#ifdef SPHFRAC_AVX2_LOOPS
#pragma GCC pop_options
#endif
