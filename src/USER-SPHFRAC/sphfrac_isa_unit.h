/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: the body of a unit that compiles the pair loops for one
   instruction set (pair_sphfrac_avx2.cpp, pair_sphfrac_fma.cpp,
   pair_sphfrac_avx512.cpp), which defines before including it
     SPHFRAC_UNIT_ISA       the PairSPHFrac::ISA_* value,
     SPHFRAC_UNIT_TARGET    the target switch, as _Pragma("GCC target(...)"),
     SPHFRAC_UNIT_LOOPS     the PairSPHFrac member that returns the unit's
                            LoopSet (listed in PairSPHFrac::loop_sets()),
     SPHFRAC_UNIT_NAME      its SPHFRAC_ISA value (a string),
     SPHFRAC_UNIT_LOG       what the log says when it is chosen,
     SPHFRAC_UNIT_NEEDS     what the processor needs (error messages),
     SPHFRAC_UNIT_CPU       the run-time test of the processor (an
                            expression of __builtin_cpu_supports calls).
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
#include "sphfrac_failure_models.h"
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

SPHFRAC_LOOPS_INSTANTIATE(LAMMPS_NS::PairSPHFrac::SPHFRAC_UNIT_ISA)

#ifdef SPHFRAC_AVX2_LOOPS
#pragma GCC pop_options
#endif

// what follows is compiled for the default target: it runs before any set is chosen
namespace {
bool sphfrac_unit_cpu_has()
{
#ifdef SPHFRAC_AVX2_LOOPS
  __builtin_cpu_init();
  return SPHFRAC_UNIT_CPU;
#else
  return false;
#endif
}
}    // namespace

const LAMMPS_NS::PairSPHFrac::LoopSet &LAMMPS_NS::PairSPHFrac::SPHFRAC_UNIT_LOOPS()
{
#ifdef SPHFRAC_AVX2_LOOPS
  const bool compiled = true;
#else
  const bool compiled = false;
#endif
  static const LoopSet set = make_loop_set<SPHFRAC_UNIT_ISA>(SPHFRAC_UNIT_NAME, SPHFRAC_UNIT_LOG, SPHFRAC_UNIT_NEEDS,
                                                             compiled, sphfrac_unit_cpu_has);
  return set;
}

#endif
