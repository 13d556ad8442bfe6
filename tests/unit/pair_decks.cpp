#include "pair_decks.h"

#include "lmp_fixture.h"

#include "comm.h"
#include "force.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

using LAMMPS_NS::LAMMPS;

namespace sphfrac_test {

const double DECK_DX = 0.005;
const std::string KIC_EXTRA = " KIc " + std::to_string(1e5 * std::sqrt(M_PI * 3 * DECK_DX / 1.156200));

State snapshot(LAMMPS *lmp)
{
  return {gather(lmp, "x0"), gather(lmp, "x1"), gather(lmp, "v1"),   gather(lmp, "sxx"),
          gather(lmp, "syy"), gather(lmp, "mode"), gather(lmp, "tfail"), gather(lmp, "f1")};
}

std::string plate_2d(const std::string &style, const std::string &pair_extra, const std::string &coeff_extra)
{
  const std::string coeff = "2600 17e9 0.2 1e5 3e6 30" + coeff_extra;
  std::string deck = notched_plate_commands(DECK_DX, 5, "failgroup body " + pair_extra, coeff);
  if (style != "sphfrac") {
    const size_t p = deck.find("pair_style sphfrac ");
    deck.replace(p, strlen("pair_style sphfrac "), "pair_style " + style + " ");
  }
  return deck + "thermo_style custom step pxx pyy pxy\nthermo 100\n";
}

std::string block_3d(const std::string &style, bool newton_on)
{
  const double dx = DECK_DX;
  std::ostringstream c;
  c.precision(10);
  c << (newton_on ? "newton on\n" : "newton off\n")
    << "units si\ndimension 3\nboundary f f f\natom_style atomic\natom_modify map array\ncomm_modify vel yes\n"
    << "lattice sc " << dx << " origin 0.5 0.5 0.5\nregion box block 0 6 0 10 0 5\ncreate_box 1 box\n"
    << "create_atoms 1 box\nmass * " << 2600 * dx * dx * dx << "\n"
    << "region rtop block INF INF 7 INF INF INF\nregion rbot block INF INF INF 3 INF INF\n"
    << "group top region rtop\ngroup bot region rbot\ngroup grips union top bot\ngroup body subtract all grips\n"
    << "pair_style " << style << " h " << 1.2 * dx << " failgroup body\n"
    << "pair_coeff * * 2600 17e9 0.2 1e5 3e6 30\nneighbor " << 0.3 * dx << " bin\n"
    << "timestep " << 0.25 * 1.2 * dx / 3005.0 << "\nfix nve all nve\n"
    << "fix top top sphfrac/pull 0 0.01 0 ramp 1e-4\nfix bot bot sphfrac/pull 0 -0.01 0 ramp 1e-4\n"
    << "thermo_style custom step pxx pyy pzz\nthermo 100\n";
  return c.str();
}

State run_deck(const std::vector<std::string> &args, const std::string &deck, MPI_Comm comm,
               std::string *pair_style, int *nthreads, double *pyy)
{
  LAMMPS *lmp = open_lammps(args, comm);
  run_commands(lmp, deck);
  const State s = snapshot(lmp);
  if (pair_style) *pair_style = lmp->force->pair_style;
  if (nthreads) *nthreads = lmp->comm->nthreads;
  if (pyy) *pyy = evaluate(lmp, "pyy");
  close_lammps(lmp);
  return s;
}

State run_with_isa(const char *isa, const std::string &deck)
{
  setenv("SPHFRAC_ISA", isa, 1);
  const State s = run_deck({}, deck);
  unsetenv("SPHFRAC_ISA");
  return s;
}

void expect_same(const State &a, const State &b, bool failures, const char *what)
{
  if (failures) {
    EXPECT_EQ(a.mode, b.mode);
    EXPECT_EQ(a.tfail, b.tfail);
  }
  EXPECT_LT(max_abs_diff(a.x, b.x), 1e-12);
  EXPECT_LT(max_abs_diff(a.y, b.y), 1e-12);
  EXPECT_LT(max_abs_diff(a.vy, b.vy), 1e-9 * max_abs(a.vy));
  EXPECT_LT(max_abs_diff(a.sxx, b.sxx), 1e-8 * max_abs(a.sxx));
  EXPECT_LT(max_abs_diff(a.syy, b.syy), 1e-8 * max_abs(a.syy));
  EXPECT_LT(max_abs_diff(a.fy, b.fy), 1e-8 * max_abs(a.fy));
  printf("[ measured ] largest differences %s: y %.3g m, vy %.3g (of %.3g), syy %.3g (of %.3g) "
         "Pa, fy %.3g (of %.3g) N\n", what, max_abs_diff(a.y, b.y), max_abs_diff(a.vy, b.vy), max_abs(a.vy),
         max_abs_diff(a.syy, b.syy), max_abs(a.syy), max_abs_diff(a.fy, b.fy), max_abs(a.fy));
}

void expect_identical(const State &a, const State &b)
{
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.tfail, b.tfail);
  EXPECT_EQ(max_abs_diff(a.x, b.x), 0.0);
  EXPECT_EQ(max_abs_diff(a.y, b.y), 0.0);
  EXPECT_EQ(max_abs_diff(a.vy, b.vy), 0.0);
  EXPECT_EQ(max_abs_diff(a.sxx, b.sxx), 0.0);
  EXPECT_EQ(max_abs_diff(a.syy, b.syy), 0.0);
  EXPECT_EQ(max_abs_diff(a.fy, b.fy), 0.0);
}

bool cpu_has(const char *feature)
{
#if defined(__GNUC__) && !defined(__clang__) && !defined(__INTEL_LLVM_COMPILER) && defined(__x86_64__)
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2");
  const bool fma = avx2 && __builtin_cpu_supports("fma");
  if (strcmp(feature, "avx2") == 0) return avx2;
  if (strcmp(feature, "fma") == 0) return fma;
  return fma && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
#else
  (void) feature;
  return false;
#endif
}

}    // namespace sphfrac_test
