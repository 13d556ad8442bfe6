// simd_eval: the rate sums of pair sphfrac on a jittered lattice with each SIMD layer; checks that
// they agree with the package's one-lane sums and prints ns per pair (thread CPU time, best and median of the repeats).
//   simd_eval [--n2d N] [--n3d N] [--repeats R] [--sweeps S]
#include "simd_eval.h"

#include "sphfrac_records.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <time.h>

using namespace SPHFRAC_NS;

namespace {
// (dW/dr)/r of the cubic spline with support 2h (the package's default kernel), q = r/h
double cubic_dw_over_r(double r, double h, int dim)
{
  const double q = r / h;
  const double norm = (dim == 2) ? 10.0 / (7.0 * M_PI * h * h) : 1.0 / (M_PI * h * h * h);
  double dwdq = 0.0;
  if (q < 1.0) dwdq = -3.0 * q + 2.25 * q * q;
  else if (q < 2.0) dwdq = -0.75 * (2.0 - q) * (2.0 - q);
  return norm * dwdq / (h * r);
}

// side^dim particles at spacing dx (jittered by 1 %), random velocities; the pairs j > i inside
// the support 2h (h = 1.2 dx: 20 neighbours in 2D, 2h = 2.1 dx in 3D: 32), in lattice order
Problem make_problem(int dim, int side)
{
  Problem pb;
  pb.dim = dim;
  const int RN = (dim == 2) ? RateRec<2>::N : RateRec<3>::N;
  const int X = 0, V = dim, VOL = 2 * dim, M = 2 * dim + 1;
  const double dx = 3e-3, h = (dim == 2) ? 1.2 * dx : 1.05 * dx, rho = 2600.0;
  const int nz = (dim == 3) ? side : 1;
  pb.n = side * side * nz;
  pb.P.assign((size_t) RN * pb.n + 16, 0.0);
  std::mt19937 gen(12345u + dim);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double vol0 = (dim == 2) ? dx * dx : dx * dx * dx;
  for (int a = 0; a < pb.n; a++) {
    const int ix = a % side, iy = (a / side) % side, iz = a / (side * side);
    double *p = pb.P.data() + (size_t) RN * a;
    const int c[3] = {ix, iy, iz};
    for (int d = 0; d < dim; d++) {
      p[X + d] = dx * (c[d] + 0.01 * u(gen));
      p[V + d] = 0.1 * u(gen);
    }
    const double r = rho * (1.0 + 1e-3 * u(gen));
    p[M] = rho * vol0;
    p[VOL] = p[M] / r;
  }
  const int reach = 3;
  pb.start.assign(pb.n + 1, 0);
  for (int a = 0; a < pb.n; a++) {
    pb.start[a] = (int) pb.cj.size();
    const int ix = a % side, iy = (a / side) % side, iz = a / (side * side);
    const double *pa = pb.P.data() + (size_t) RN * a;
    for (int dz = (dim == 3 ? -reach : 0); dz <= (dim == 3 ? reach : 0); dz++)
      for (int dy = -reach; dy <= reach; dy++)
        for (int dxi = -reach; dxi <= reach; dxi++) {
          const int jx = ix + dxi, jy = iy + dy, jz = iz + dz;
          if (jx < 0 || jy < 0 || jz < 0 || jx >= side || jy >= side || jz >= nz) continue;
          const int b = jx + side * (jy + side * jz);
          if (b <= a) continue;
          const double *pbv = pb.P.data() + (size_t) RN * b;
          double r2 = 0.0;
          for (int d = 0; d < dim; d++) r2 += (pa[d] - pbv[d]) * (pa[d] - pbv[d]);
          if (r2 >= 4.0 * h * h) continue;
          pb.cj.push_back(b);
          pb.fr.push_back(cubic_dw_over_r(std::sqrt(r2), h, dim));
        }
  }
  pb.start[pb.n] = (int) pb.cj.size();
  for (int k = 0; k < 16; k++) {
    pb.cj.push_back(0);
    pb.fr.push_back(0.0);
  }
  return pb;
}

// CPU time of this thread
double cpu_ns()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * ts.tv_sec + ts.tv_nsec;
}

bool runs_here(const char *target)
{
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  if (!std::strcmp(target, "avx2")) return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (!std::strcmp(target, "avx512"))
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
#endif
  return !std::strcmp(target, "baseline");
}
}    // namespace

int main(int argc, char **argv)
{
  int n2d = 200, n3d = 30, repeats = 7, sweeps = 10;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string o = argv[k];
    const int v = std::atoi(argv[k + 1]);
    if (o == "--n2d") n2d = v;
    else if (o == "--n3d") n3d = v;
    else if (o == "--repeats") repeats = v;
    else if (o == "--sweeps") sweeps = v;
    else {
      std::fprintf(stderr, "simd_eval: unknown option %s (allowed: --n2d --n3d --repeats --sweeps)\n", argv[k]);
      return 2;
    }
  }
  std::vector<Impl> impls;
  units_baseline(impls);
  units_avx2(impls);
  units_avx512(impls);
  int failures = 0;
  for (int dim = 2; dim <= 3; dim++) {
    const Problem pb = make_problem(dim, dim == 2 ? n2d : n3d);
    const int AN = (dim == 2) ? AccRec<2>::N : AccRec<3>::N;
    const size_t na = (size_t) AN * pb.n + 16;
    std::printf("%dD: %d particles, %d pairs (half list, %.1f neighbours each)\n", dim, pb.n, pb.pairs(),
                2.0 * pb.pairs() / pb.n);
    std::printf("  %-8s %-9s %-28s %9s %9s  %s\n", "layer", "target", "lanes", "ns/pair", "median", "max rel. diff");
    // the check, then the timing: every implementation once per round, round after round (a drift
    // in the load of a shared machine hits all alike); thread CPU time, best and median of the rounds
    std::vector<const Impl *> here;
    std::vector<std::vector<double>> t;
    std::vector<double> rel;
    std::vector<double> ref, a(na, 0.0);
    for (const Impl &im : impls) {
      if (im.dim != dim) continue;
      if (!runs_here(im.target)) {
        std::printf("  %-8s %-9s %-28s  (this processor lacks the target)\n", im.layer, im.target, im.detail);
        continue;
      }
      std::fill(a.begin(), a.end(), 0.0);
      im.fn(pb, a.data());
      if (ref.empty()) ref = a;    // the first: the package's one-lane sums
      double scale = 0.0, diff = 0.0;
      for (size_t k = 0; k < na; k++) {
        scale = std::max(scale, std::fabs(ref[k]));
        diff = std::max(diff, std::fabs(a[k] - ref[k]));
      }
      here.push_back(&im);
      rel.push_back(diff / scale);
      t.emplace_back();
    }
    for (int r = 0; r < repeats; r++)
      for (size_t m = 0; m < here.size(); m++) {
        std::fill(a.begin(), a.end(), 0.0);
        const double t0 = cpu_ns();
        for (int s = 0; s < sweeps; s++) here[m]->fn(pb, a.data());
        t[m].push_back((cpu_ns() - t0) / ((double) sweeps * pb.pairs()));
      }
    for (size_t m = 0; m < here.size(); m++) {
      const Impl &im = *here[m];
      std::sort(t[m].begin(), t[m].end());
      const bool ok = rel[m] < 1e-11;
      if (!ok) failures++;
      const std::string lanes = std::string(im.detail) + (*im.libtarget ? " " : "") + im.libtarget;
      std::printf("  %-8s %-9s %-28s %9.3f %9.3f  %.1e%s\n", im.layer, im.target, lanes.c_str(), t[m].front(),
                  t[m][t[m].size() / 2], rel[m], ok ? (rel[m] == 0.0 ? " (same bits)" : "") : "  DISAGREES");
    }
  }
  if (failures) std::printf("simd_eval: %d implementation(s) disagree with the package's sums\n", failures);
  return failures ? 1 : 0;
}
