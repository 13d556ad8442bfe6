// The copies of the pair terms against each other, built with or without OpenMP:
// - every set of pair loops (SPHFRAC_ISA = avx2, fma, avx512 where the processor has them) against
//   the generic one, and the near list against the whole neighbor list;
// - the virial against the forces: the forces of a step come from the force loops (the hand-laned
//   2D and 3D bodies, the general loop with correct full, the contact loop), the virial from a
//   second pass over the same pairs that evaluates the general body (force_pairs<..., TALLY = 1>)
//   and tallies r_ij f_ij.  Nothing else ties the two together, so a term added to or changed in
//   one copy only shows here.
#include "lmp_fixture.h"
#include "pair_decks.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "force.h"
#include "lammps.h"
#include "pair.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace sphfrac_test;
using LAMMPS_NS::LAMMPS;

namespace {

std::vector<std::string> isa_decks()
{
  std::vector<std::string> d = {plate_2d("sphfrac", "crackcut yes") + "run 300\n",
                                plate_2d("sphfrac", "failure nonlocal correct full", KIC_EXTRA) + "run 300\n",
                                plate_2d("sphfrac", "contact 0.1") + "run 300\n",
                                block_3d("sphfrac", true) + "run 200\n", block_3d("sphfrac", false) + "run 200\n"};
#ifdef SPHFRAC_HAVE_OMP
  d.push_back("package omp 2\n" + plate_2d("sphfrac/omp", "crackcut yes") + "run 300\n");
  d.push_back("package omp 2\n" + block_3d("sphfrac/omp", true) + "run 200\n");
#endif
  return d;
}

// the sets of loops this build and processor run
std::vector<std::string> loop_sets()
{
  std::vector<std::string> isas = {"generic"};
  for (const char *isa : {"avx2", "fma", "avx512"})
    if (cpu_has(isa)) isas.emplace_back(isa);
  return isas;
}

}    // namespace

// the pair loops compiled for AVX2 without FMA (SPHFRAC_ISA=avx2) against the default ones: the same
// bits; where AVX2 is not available both runs take the default loops
TEST(PairLoops, AvxAndGenericLoopsGiveTheSameBits)
{
  const char *isa = cpu_has("avx2") ? "avx2" : "generic";
  const std::vector<std::string> decks = isa_decks();
  for (const std::string &deck : decks) expect_identical(run_with_isa("generic", deck), run_with_isa(isa, deck));
  printf("[ measured ] %zu decks (2D local/crackcut, nonlocal + correct full, contact; 3D newton on/off%s): "
         "default and %s loops identical\n", decks.size(), decks.size() > 5 ? "; omp 2D and 3D" : "", isa);
}

// the AVX2 + FMA loops (SPHFRAC_ISA=fma) and the AVX-512 loops (SPHFRAC_ISA=avx512) fuse multiplies
// and adds: the same failures and the other fields within round-off of the default loops; auto takes
// the widest set the processor has
TEST(PairLoops, FusedLoopsAgreeWithGenericLoopsWithinRoundoff)
{
  if (!cpu_has("fma")) GTEST_SKIP() << "no AVX2 + FMA loops on this build or processor";
  const bool avx512 = cpu_has("avx512");
  const std::vector<std::string> decks = isa_decks();
  int nfailed = 0;
  for (const std::string &deck : decks) {
    const State a = run_with_isa("generic", deck), b = run_with_isa("fma", deck);
    nfailed += count_failed(a.mode);
    expect_same(a, b, true, "default vs FMA loops");
    const State c = run_with_isa("auto", deck);
    if (avx512) {
      const State d = run_with_isa("avx512", deck);
      expect_same(a, d, true, "default vs AVX-512 loops");
      expect_identical(d, c);
    } else {
      expect_identical(b, c);
    }
  }
  EXPECT_GT(nfailed, 20);
  printf("[ measured ] %zu decks, %d failed particles in all: AVX2 + FMA loops%s within round-off of the default "
         "loops, the same failures; auto takes %s\n",
         decks.size(), nfailed, avx512 ? " and AVX-512 loops" : "", avx512 ? "AVX-512" : "AVX2 + FMA");
}

// the rate loop reads a near list (the list entries within the support plus a 2 % margin, less the
// pairs cut by fissures and cracks), built again when an intact particle has moved half the margin
// or the crack cuts changed: the same bits as the whole list (SPHFRAC_NEARLIST=off, where the loop
// tests the cuts), with builds between neighbor list builds (a block pulled fast, no
// reneighboring), across a crack and in a 3D block with a disc fissure and crack cuts
TEST(PairLoops, NearListGivesTheSameBitsAsTheWholeList)
{
  const auto run = [](bool near, const std::string &deck, double *builds) {
    if (!near) setenv("SPHFRAC_NEARLIST", "off", 1);
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, deck);
    const State s = snapshot(lmp);
    int dim = 0;
    *builds = *static_cast<double *>(lmp->force->pair->extract("near_builds", dim));
    close_lammps(lmp);
    unsetenv("SPHFRAC_NEARLIST");
    return s;
  };
  // 300x the grip speed of block_3d: the grips move a tenth of a spacing in 300 steps
  const auto fast = [](std::string deck) {
    const std::vector<std::pair<std::string, std::string>> speeds = {
        {"sphfrac/pull 0 0.01 ", "sphfrac/pull 0 3 "}, {"sphfrac/pull 0 -0.01 ", "sphfrac/pull 0 -3 "}};
    for (const auto &sp : speeds) deck.replace(deck.find(sp.first), sp.first.size(), sp.second);
    return deck + "neigh_modify every 1000 delay 1000 check no\n";
  };
  // a penny-shaped disc fissure across the middle of the 3D block (normal along the load)
  const std::string disc = tmp_path("near_list_penny.discs");
  {
    std::ofstream out(disc);
    out << "# sphfrac fissures: 3D discs (dim=3)\n0.015 0.025 0.0125 0 1 0 0.009\n";
  }
  std::string fissured = block_3d("sphfrac", true);
  fissured.replace(fissured.find("failgroup body"), strlen("failgroup body"),
                   "failgroup body correct full crackcut yes fissures " + disc);
  const std::vector<std::string> decks = {fast(block_3d("sphfrac", true)) + "run 300\n",
                                          fast(block_3d("sphfrac", false)) + "run 300\n",
                                          plate_2d("sphfrac", "crackcut yes") + "run 300\n",
                                          fast(fissured) + "run 300\n"};
  double built_3d = 0.0, fissured_builds = 0.0;
  for (size_t d = 0; d < decks.size(); d++) {
    double bn = 0.0, bf = 0.0;
    const State a = run(true, decks[d], &bn), b = run(false, decks[d], &bf);
    expect_identical(a, b);
    EXPECT_EQ(bf, 1.0);    // (the whole list: built with the neighbor list only)
    if (d < 2) {
      EXPECT_GT(count_failed(a.mode), 0);
      EXPECT_GE(bn, 3.0);
      built_3d = bn;
    }
    if (d == 3) {
      EXPECT_GT(count_failed(a.mode), 0);
      fissured_builds = bn;
    }
  }
  std::remove(disc.c_str());
  printf("[ measured ] 3D block pulled fast (near list built %.0f times in 300 steps, one neighbor list), 2D "
         "plate with crack cuts, 3D block with a disc fissure and crack cuts (near list built %.0f times): near "
         "list and whole list identical\n", built_3d, fissured_builds);
}

// the forces of every step come from the force pass; on steps that tally the virial (thermo with
// pressure) a second pass tallies the same pairs and leaves the forces alone: so the results do
// not depend on how often thermo prints, with every set of loops.  (With the generic loops the lanes
// and the general body give the same bits, with FMA they do not: a design in which virial steps
// took their forces from the general body fails here with fma and avx512.)
TEST(PairLoops, ThermoEveryStepGivesTheSameBits)
{
  const auto every_step = [](std::string deck) {
    const size_t p = deck.find("thermo 100\n");
    deck.replace(p, strlen("thermo 100\n"), "thermo 1\n");
    return deck;
  };
  const std::vector<std::string> decks = {plate_2d("sphfrac", "crackcut yes") + "run 200\n",
                                          block_3d("sphfrac", true) + "run 200\n"};
  for (const std::string &isa : loop_sets())
    for (const std::string &deck : decks) {
      SCOPED_TRACE("loops " + isa + (deck.find("dimension 3") != std::string::npos ? ", 3D block" : ", 2D plate"));
      const State a = run_with_isa(isa.c_str(), deck), b = run_with_isa(isa.c_str(), every_step(deck));
      EXPECT_GT(max_abs(a.fy), 0.0);
      expect_identical(a, b);
    }
  printf("[ measured ] 2D plate with crack cuts and 3D block, thermo every step vs every 100, loops %s: "
         "identical\n", [] {
           std::string all;
           for (const std::string &i : loop_sets()) all += (all.empty() ? "" : ", ") + i;
           return all;
         }().c_str());
}

TEST(PairLoops, BadInstructionSetNameIsRejected)
{
  setenv("SPHFRAC_ISA", "sse9", 1);
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_2d("sphfrac", "") + "run 0\n");
  close_lammps(lmp);
  unsetenv("SPHFRAC_ISA");
  EXPECT_NE(msg.find("SPHFRAC_ISA = 'sse9' is not one of auto, generic, avx2, fma, avx512"), std::string::npos) << msg;
}

/* ----------------------------------------------------------------------
   The virial against the forces.

   LAMMPS' pair virial is W_ab = sum over pairs i<j of r_ij,a f_ij,b (r_ij = x_i - x_j, f_ij the force
   on i from j; the stress is -W/V, i.e. -1/2 sum over ordered pairs of r_ij f_ij per volume).  For
   forces that act pairwise and opposite (f_ji = -f_ij, which momentum conservation requires of every
   loop), the total force on atom i is F_i = sum_j f_ij, and

       sum_i x_i,a F_i,b = sum_{i<j} (x_i - x_j)_a f_ij,b = W_ab

   exactly, for any origin, provided every pair is counted once with both atoms local: one rank, a
   non-periodic box (no ghost atoms) and no fix that changes the forces after the pair style.  So
   the forces the force loops wrote into atom->f give the virial independently of the tally pass
   (pair sphfrac has no single(), and compute pair/local needs one).  The origin is put at the
   centroid to keep the sums' round-off small.  W from the tally is read three ways: the pair
   style's virial[], compute pressure NULL virial (x volume) and the sum of compute stress/atom
   (the per-atom tallies).

   The configuration: a perturbed lattice (atoms moved at random by up to 5 % of the spacing, 1 % with
   contact), random
   velocities (the viscous term of each pair differs), pre-failed particles (a notch and 4 % of the
   rest at random), stretched by the grips until the weak material has cracked, then one step
   without grips (so that atom->f holds the pair forces alone), with the virial tallied on it.
------------------------------------------------------------------------- */

namespace {

struct VirialCheck {
  double w_pair[6], w_xf[6], w_press[6], w_atom[6];
  double fsum[3], fabs_max;
  int natoms, nfailed, dim;
};

// the random parts, before pair_style: pre-failed particles, displacements of up to `disp` spacings,
// velocities
std::string randomise(int dim, double disp)
{
  std::ostringstream c;
  c << "set type 1 type/fraction 2 0.04 4711\n"
    << "displace_atoms all random " << disp << " " << disp << " " << (dim == 3 ? disp : 0.0)
    << " 8123 units lattice\n"
    << "variable rvx atom normal(0,0.004,991)\nvariable rvy atom normal(0,0.004,992)\n"
    << "variable rvz atom normal(0,0.004,993)\n"
    << "velocity all set v_rvx v_rvy " << (dim == 3 ? "v_rvz" : "NULL") << " units box\n";
  return c.str();
}

// the displacement: 5 % of the spacing; with contact 1 %, as the contact force pushes apart the
// failed particles closer than the spacing (at 5 % a blow-up that the energy check stops)
double displacement(const std::string &extra)
{
  return extra.find("contact") != std::string::npos ? 0.0 : 0.05;
}

// weak 2D plate 20 x 24, notch + random pre-failed particles, pulled at 0.02 m/s
std::string virial_plate(const std::string &style, const std::string &extra, bool newton)
{
  const double dx = DECK_DX;
  const std::string coeff = "2600 17e9 0.2 1e5 3e6 30";
  std::string deck = (newton ? "newton on\n" : "newton off\n") +
      plate_commands(20, 24, dx, "failgroup body " + extra, coeff,
                     "region notch block INF 5 12 13 INF INF\nset region notch type 2\n" + randomise(2, displacement(extra))) +
      "pair_coeff 2 2 " + coeff + " prefailed\n";
  if (style != "sphfrac") deck.replace(deck.find("pair_style sphfrac "), 19, "pair_style " + style + " ");
  return deck;
}

// weak 3D block 8 x 10 x 6, random pre-failed particles, pulled at 0.02 m/s
std::string virial_block(const std::string &style, const std::string &extra, bool newton)
{
  const double dx = DECK_DX;
  const std::string coeff = "2600 17e9 0.2 1e5 3e6 30";
  std::string deck = block_commands(8, 10, 6, dx, "failgroup body " + extra, coeff);
  deck.insert(deck.find("pair_style sphfrac "), randomise(3, displacement(extra)));
  deck = (newton ? "newton on\n" : "newton off\n") + deck + "pair_coeff 2 2 " + coeff + " prefailed\n";
  if (style != "sphfrac") deck.replace(deck.find("pair_style sphfrac "), 19, "pair_style " + style + " ");
  return deck;
}

VirialCheck virial_check(const std::string &setup, int steps)
{
  LAMMPS *lmp = open_lammps({}, MPI_COMM_SELF);
  const int dim = (setup.find("dimension 3") != std::string::npos) ? 3 : 2;
  std::ostringstream c;
  c << setup << "fix nve all nve\n"
    << "fix top top sphfrac/pull 0 0.02 0 ramp 1e-4\nfix bot bot sphfrac/pull 0 -0.02 0 ramp 1e-4\n"
    << "thermo 1000\nrun " << steps << "\nunfix top\nunfix bot\n"
    << "compute pv all pressure NULL virial\ncompute sa all stress/atom NULL virial\n"
    << "compute sas all reduce sum c_sa[1] c_sa[2] c_sa[3] c_sa[4] c_sa[5] c_sa[6]\n"
    << "thermo_style custom step c_pv[1] c_pv[2] c_pv[3] c_pv[4] c_pv[5] c_pv[6] c_sas[1] c_sas[2] c_sas[3] "
       "c_sas[4] c_sas[5] c_sas[6] vol\nthermo 1\nrun 1\n";
  run_commands(lmp, c.str());

  VirialCheck v{};
  v.dim = dim;
  auto *atom = lmp->atom;
  v.natoms = atom->nlocal;
  EXPECT_EQ(atom->nghost, 0);    // every pair once, both atoms local
  EXPECT_EQ((double) atom->nlocal, (double) atom->natoms);
  v.nfailed = count_failed(gather(lmp, "mode"));

  // the forces of the force loops: sum_i (x_i - c) F_i, in LAMMPS' order xx yy zz xy xz yz
  double **x = atom->x, **f = atom->f;
  double cen[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) cen[k] += x[i][k] / atom->nlocal;
  const int ab[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  for (int i = 0; i < atom->nlocal; i++) {
    for (int k = 0; k < 6; k++) v.w_xf[k] += (x[i][ab[k][0]] - cen[ab[k][0]]) * f[i][ab[k][1]];
    for (int k = 0; k < 3; k++) {
      v.fsum[k] += f[i][k];
      v.fabs_max = std::max(v.fabs_max, std::fabs(f[i][k]));
    }
  }
  // the tally pass: the pair style's virial, compute pressure (virial part, P = W / V) and the sum of
  // the per-atom stresses (stress/atom = -W_i)
  const double vol = evaluate(lmp, "vol");
  for (int k = 0; k < 6; k++) {
    v.w_pair[k] = lmp->force->pair->virial[k];
    v.w_press[k] = evaluate(lmp, "c_pv[" + std::to_string(k + 1) + "]") * vol;
    v.w_atom[k] = -evaluate(lmp, "c_sas[" + std::to_string(k + 1) + "]");
  }
  close_lammps(lmp);
  return v;
}

// the largest difference between two virial tensors relative to the largest component; in 2D the
// z components are 0 in both (checked exactly elsewhere)
double rel_diff(const double *a, const double *b, int dim)
{
  double scale = 0.0, diff = 0.0;
  for (int k = 0; k < 6; k++) {
    if (dim == 2 && (k == 2 || k == 4 || k == 5)) continue;
    scale = std::max(scale, std::fabs(a[k]));
    diff = std::max(diff, std::fabs(a[k] - b[k]));
  }
  return scale > 0.0 ? diff / scale : diff;
}

// relative tolerance: the two sums add the same pair terms in another order (the fused loops also
// round each pair term differently): measured 4e-16 .. 4e-15 (all decks, every set of loops).  A term
// changed in one copy moves W by far more: 0.1 % more viscous term in the 2D or 3D lanes, or 0.1 %
// more correct-full term or contact force in the force pass but not in the tally pass, gave 3e-5 ..
// 2e-3
const double VIRIAL_TOL = 1e-12;

struct VirialCase {
  const char *what;
  std::string deck;
  int steps;
};

void check_virial_cases(const std::vector<VirialCase> &cases)
{
  for (const std::string &isa : loop_sets()) {
    for (const VirialCase &vc : cases) {
      setenv("SPHFRAC_ISA", isa.c_str(), 1);
      const VirialCheck v = virial_check(vc.deck, vc.steps);
      unsetenv("SPHFRAC_ISA");
      const double dxf = rel_diff(v.w_pair, v.w_xf, v.dim);
      const double dp = rel_diff(v.w_pair, v.w_press, v.dim);
      const double da = rel_diff(v.w_pair, v.w_atom, v.dim);
      printf("[ measured ] %dD %-28s %-7s: %d atoms, %d failed; W_xx %.6g W_yy %.6g W_xy %.6g J; "
             "|W_pair - sum x.F| / max|W| = %.2g (pressure %.2g, stress/atom %.2g)\n",
             v.dim, vc.what, isa.c_str(), v.natoms, v.nfailed, v.w_pair[0], v.w_pair[1], v.w_pair[3], dxf, dp, da);
      // a configuration that tests something: failed particles, stretched (W_yy < 0: tension along
      // y), shear in the plane
      EXPECT_GT(v.nfailed, 10) << vc.what << " " << isa;
      EXPECT_LT(v.w_pair[1], 0.0) << vc.what << " " << isa;
      EXPECT_GT(std::fabs(v.w_pair[3]), 1e-6 * std::fabs(v.w_pair[1])) << vc.what << " " << isa;
      EXPECT_LT(dxf, VIRIAL_TOL) << vc.what << " " << isa;
      EXPECT_LT(dp, 1e-12) << vc.what << " " << isa;
      EXPECT_LT(da, 1e-12) << vc.what << " " << isa;
      // pairwise opposite forces: no net force (up to round-off of the largest force)
      for (int k = 0; k < 3; k++) EXPECT_LT(std::fabs(v.fsum[k]), 1e-12 * v.natoms * v.fabs_max) << vc.what;
      if (v.dim == 2)
        for (int k : {2, 4, 5}) {
          EXPECT_EQ(v.w_pair[k], 0.0);
          EXPECT_EQ(v.w_xf[k], 0.0);
        }
    }
  }
}

}    // namespace

// 2D, every set of loops: the loops on pairs of lanes (with artificial stress, crack cuts and
// newton on and off), the general loop (correct full), the contact loop (contact across failed
// particles), the threaded style where it is built
TEST(PairVirial, EqualsPositionsTimesForces2D)
{
  std::vector<VirialCase> cases = {
      {"lanes, crackcut, newton on", virial_plate("sphfrac", "crackcut yes", true), 300},
      {"lanes, newton off", virial_plate("sphfrac", "", false), 300},
      {"general loop (correct full)", virial_plate("sphfrac", "correct full", true), 300},
      {"contact loop", virial_plate("sphfrac", "contact 0.1", true), 300}};
#ifdef SPHFRAC_HAVE_OMP
  cases.push_back({"omp 2 threads, lanes", "package omp 2\n" + virial_plate("sphfrac/omp", "crackcut yes", true), 300});
#endif
  check_virial_cases(cases);
}

// 3D, every set of loops: the 3D lanes (newton on and off), the general loop, the contact loop,
// the threaded style where it is built
TEST(PairVirial, EqualsPositionsTimesForces3D)
{
  std::vector<VirialCase> cases = {
      {"lanes, newton on", virial_block("sphfrac", "", true), 200},
      {"lanes, newton off", virial_block("sphfrac", "", false), 200},
      {"general loop (correct full)", virial_block("sphfrac", "correct full", true), 200},
      {"contact loop", virial_block("sphfrac", "contact 0.1", true), 200}};
#ifdef SPHFRAC_HAVE_OMP
  cases.push_back({"omp 2 threads, lanes", "package omp 2\n" + virial_block("sphfrac/omp", "", true), 200});
#endif
  check_virial_cases(cases);
}
