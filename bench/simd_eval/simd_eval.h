// Micro-benchmark of the rate sums of pair sphfrac (velocity gradient L, correction matrix M,
// density rate) with three SIMD layers: the package's own (sphfrac_pair_terms.h, rate_sums_of),
// Google Highway and xsimd.  Not part of the package build or its tests (see README.md).
#ifndef SIMD_EVAL_H
#define SIMD_EVAL_H

#include <vector>

// a half neighbour list over packed rate records (the package's RateRec layout), as the rate loop
// of pair sphfrac sees it: the pairs of atom i at start[i] .. start[i+1]-1, neighbour cj, (dW/dr)/r fr
struct Problem {
  int dim = 2;
  int n = 0;                  // atoms
  std::vector<double> P;      // rate records, RateRec<dim>::N per atom, 16 spare values
  std::vector<int> start;     // n + 1
  std::vector<int> cj;        // pairs (+ 16 spare)
  std::vector<double> fr;     // pairs (+ 16 spare)
  int pairs() const { return start.empty() ? 0 : start[n]; }
};

// one implementation: sums of all atoms of pb into a (AccRec<dim>::N per atom, zeroed by the caller)
using RateFn = void (*)(const Problem &pb, double *a);

struct Impl {
  const char *layer;     // "project", "highway", "xsimd"
  const char *target;    // compile target of its unit
  const char *detail;    // lanes, library target
  int dim;
  RateFn fn;
  const char *libtarget = "";    // the library's own name of its target
};

// the implementations a unit compiled for one target provides (none when a library is absent)
void units_baseline(std::vector<Impl> &out);
void units_avx2(std::vector<Impl> &out);
void units_avx512(std::vector<Impl> &out);

#endif
