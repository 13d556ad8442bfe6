/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: the body of a unit that compiles the pair loops for one
   instruction set (pair_sphfrac_avx2.cpp, pair_sphfrac_fma.cpp,
   pair_sphfrac_avx512.cpp), which defines before including it
     SPHFRAC_UNIT_ISA       the PairSPHFrac::ISA_* value,
     SPHFRAC_UNIT_TARGET    the target switch, as _Pragma("GCC target(...)"),
     SPHFRAC_UNIT_COMPILED  the name of the PairSPHFrac member that says
                            whether these loops are compiled in.
   What the loops use from other headers is included before the target
   switch, so that only the loops themselves (the instances for that ISA)
   are compiled for it: inline functions of these headers that the compiler
   keeps out of line are then the default build's code in every unit (one
   copy is linked).  Include once per unit.
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_ISA_UNIT_H
#define LMP_SPHFRAC_ISA_UNIT_H

#include "pair_sphfrac.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "neigh_list.h"
#include "update.h"
#include "sphfrac_checks.h"
#include "sphfrac_failure.h"
#include "sphfrac_kernels.h"
#include "sphfrac_physics.h"
#include "sphfrac_records.h"
#include "sphfrac_simd.h"

#include <cmath>
#include <cstring>

// GCC on x86-64: the units switch the target (AVX2, AVX2 + FMA, AVX-512); elsewhere they compile
// the same instances for the default target, which choose_isa() never selects
#if defined(__GNUC__) && !defined(__clang__) && !defined(__INTEL_LLVM_COMPILER) && defined(__x86_64__)
#define SPHFRAC_AVX2_LOOPS 1
#endif

#ifdef SPHFRAC_AVX2_LOOPS
#pragma GCC push_options
SPHFRAC_UNIT_TARGET
#endif

#include "pair_sphfrac_loops.h"

SPHFRAC_LOOPS_INSTANTIATE(, LAMMPS_NS::PairSPHFrac::SPHFRAC_UNIT_ISA)

#ifdef SPHFRAC_AVX2_LOOPS
#pragma GCC pop_options
#endif

bool LAMMPS_NS::PairSPHFrac::SPHFRAC_UNIT_COMPILED()
{
#ifdef SPHFRAC_AVX2_LOOPS
  return true;
#else
  return false;
#endif
}

#endif
