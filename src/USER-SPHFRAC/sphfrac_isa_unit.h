/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: what the pair loops use from other headers, for the units
   that compile them for an instruction set (pair_sphfrac_avx2.cpp,
   pair_sphfrac_fma.cpp).  Included before their target switch, so that
   only the loops themselves (the instances for that ISA) are compiled for
   it: inline functions of these headers that the compiler keeps out of line
   are then the default build's code in every unit (one copy is linked).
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

// GCC on x86-64: the units switch the target to AVX2 (with or without FMA); elsewhere they compile
// the same instances for the default target, which choose_isa() never selects
#if defined(__GNUC__) && !defined(__clang__) && !defined(__INTEL_LLVM_COMPILER) && defined(__x86_64__)
#define SPHFRAC_AVX2_LOOPS 1
#endif

#endif
