// Fluid-driven fracture: the volume balance and the cluster sweep (pure functions), the in-situ
// stress (fix sphfrac/insitu) and the injection (fix sphfrac/fluid inject) through decks.
#include "lmp_fixture.h"
#include "sphfrac_fluid_balance.h"

#include "input.h"
#include "lammps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

using namespace sphfrac_test;
using namespace SPHFRAC_NS;
using LAMMPS_NS::LAMMPS;

namespace sphfrac_test {
std::string tmp_path(const std::string &name);
double max_abs_diff(const std::vector<double> &a, const std::vector<double> &b);
double max_abs(const std::vector<double> &a);
}    // namespace sphfrac_test

// ---- volume balance ----------------------------------------------------------------------------

TEST(FluidBalance, PressureFromTheMassOfFluid)
{
  // (1 + p/Kf)(Vs + Vc) = Vs + Vinj
  const double Kf = 2e9, Vs = 3e-6, Vc = 1e-6, Vinj = 1.001e-6;
  const double p = fluid_pressure(Vinj, Vc, Vs, Kf);
  EXPECT_NEAR((1.0 + p / Kf) * (Vs + Vc), Vs + Vinj, 1e-18);
  // no storage: p = Kf (Vinj / Vc - 1)
  EXPECT_NEAR(fluid_pressure(1.002e-6, 1e-6, 0.0, Kf), Kf * 0.002, 1e-6 * Kf * 0.002);
  // an opening beyond the fluid: no suction; nothing to fill: no pressure
  EXPECT_EQ(fluid_pressure(0.9e-6, 1e-6, 0.0, Kf), 0.0);
  EXPECT_EQ(fluid_pressure(1e-9, 0.0, 0.0, Kf), 0.0);
}

// a row of particles 0..5; fissure 0 cuts pair (0,1); the cracked particles 2, 3 and 4 own crack
// cuts of the pairs (2,6), (3,7), (4,8); fissure 1 cuts pair (5,9). Adjacent pairs: (1,2) (2,3)
// (3,4) (4,5). The fluid in fissure 0 reaches one more cut per sweep and fissure 1 last
TEST(FluidBalance, ClusterGrowsOneCutPerSweepAndMergesAFissure)
{
  const std::vector<int> pi = {0, 2, 3, 4, 5}, pj = {1, 6, 7, 8, 9}, who = {0, -(2 + 2), -(3 + 2), -(4 + 2), 1};
  const std::vector<int> ai = {1, 2, 3, 4}, aj = {2, 3, 4, 5};
  const std::vector<char> cracked = {0, 0, 1, 1, 1, 0, 0, 0, 0, 0};
  std::vector<char> fis = {1, 0};
  std::vector<double> wet(10, 0.0);
  auto sweep = [&]() {
    std::vector<double> touched(10, 0.0), nearv(10, 0.0);
    cluster_touch(pi.size(), pi.data(), pj.data(), who.data(), fis.data(), wet.data(), 10, touched.data());
    cluster_near(10, touched.data(), ai.size(), ai.data(), aj.data(), nearv.data());
    cluster_wet(pi.size(), pi.data(), pj.data(), who.data(), nearv.data(), cracked.data(), 10, wet.data(), fis.data());
  };
  sweep();
  EXPECT_EQ(wet[2], 1.0);    // next to particle 1, a face of fissure 0
  EXPECT_EQ(wet[3], 0.0);
  sweep();
  EXPECT_EQ(wet[3], 1.0);
  EXPECT_EQ(wet[4], 0.0);
  EXPECT_EQ(fis[1], 0);
  sweep();
  EXPECT_EQ(wet[4], 1.0);
  EXPECT_EQ(fis[1], 0);
  sweep();
  EXPECT_EQ(fis[1], 1) << "particle 4 is wet and adjacent to particle 5, a face of fissure 1";
  // wetness stays; an uncracked particle never becomes wet
  sweep();
  EXPECT_EQ(wet[0] + wet[1] + wet[5], 0.0);
}

// ---- decks -------------------------------------------------------------------------------------

// a 40 x 40 plate (dx = 5 mm) in plane strain; with a fissure: a central crack of half-length
// 10 spacings (fissure 1), crack faces on
static std::string plate(const std::string &pair_extra, bool crack)
{
  std::string s = "units si\ndimension 2\nboundary f f p\natom_style atomic\natom_modify map array\n"
                  "comm_modify vel yes\nnewton on\nlattice sq 0.005 origin 0.5 0.5 0\n"
                  "region box block -20 20 -20 20 -0.5 0.5\ncreate_box 1 box\ncreate_atoms 1 box\n"
                  "mass 1 0.065\n";
  std::string extra = pair_extra;
  if (crack) {
    const std::string file = tmp_path("hydro_crack.fissures");
    FILE *fp = fopen(file.c_str(), "w");
    fprintf(fp, "-0.05 0 0.05 0\n");
    fclose(fp);
    extra += " fissures " + file + " faces 10";
  }
  s += "pair_style sphfrac h 0.006 plane strain " + extra + "\n";
  s += "pair_coeff 1 1 2600 17e9 0.2 1e6 3e6 30" + std::string(extra.find("nonlocal") != std::string::npos ?
                                                                   " KIc 0.3e6" : "") + " friction 0.6\n";
  s += "neighbor 0.0015 bin\ntimestep 5.4e-7\n";
  return s;
}

static const std::string PROBES = "fix x0 all store/state 0 x y\n"
                                  "variable d2 atom (x-f_x0[1])^2+(y-f_x0[2])^2\n"
                                  "compute dmax all reduce max v_d2\ncompute ke all ke\n"
                                  "compute sp all property/atom d_sxx d_syy\n"
                                  "compute st all reduce ave c_sp[1] c_sp[2]\n"
                                  "thermo_style custom step c_ke c_dmax c_st[1] c_st[2]\n";

TEST(InSitu, BalancedPlateStaysAtRest)
{
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate("failure no", false) + "fix insitu all sphfrac/insitu sxx -2e6 syy -1e6\n"
                        "fix nve all nve\n" + PROBES + "run 2000\n");
  // elastic energy ~ sigma^2 / (2E) x area ~ 2 J: at rest means round-off
  EXPECT_LT(evaluate(lmp, "c_ke"), 1e-20);
  EXPECT_LT(std::sqrt(evaluate(lmp, "c_dmax")), 1e-15);
  EXPECT_NEAR(evaluate(lmp, "c_st[1]"), -2e6, 1e-6);
  EXPECT_NEAR(evaluate(lmp, "c_st[2]"), -1e6, 1e-6);
  close_lammps(lmp);
}

TEST(InSitu, WithoutTheBalanceThePlateMoves)
{
  // the same stress without the surface forces: the free faces expand
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate("failure no", false) + "fix insitu all sphfrac/insitu sxx -2e6 syy -1e6 surface none\n"
                        "fix nve all nve\n" + PROBES + "run 200\n");
  EXPECT_GT(evaluate(lmp, "c_ke"), 1e-3);
  close_lammps(lmp);
}

TEST(InSitu, ClosedCrackUnderCompressionSettles)
{
  // the crack faces carry the compression by contact: a settling of the order sigma / k_n, kinetic
  // energy a tiny fraction of the elastic energy (~2 J)
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate("failure no", true) + "fix insitu all sphfrac/insitu sxx -2e6 syy -1e6\n"
                        "fix nve all nve\n" + PROBES + "run 1000\n");
  EXPECT_LT(evaluate(lmp, "c_ke"), 1e-3);
  EXPECT_LT(std::sqrt(evaluate(lmp, "c_dmax")), 2e-6);
  close_lammps(lmp);
}

TEST(InSitu, BadInputIsRejected)
{
  const std::string base = plate("failure no", false);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"fix a all sphfrac/insitu", "expected at least one stress component"},
      {"fix a all sphfrac/insitu sxx", "expected a value"},
      {"fix a all sphfrac/insitu sxx -1e6 sxz 1e5", "a 2D stress has no xz or yz shear"},
      {"fix a all sphfrac/insitu sxx -1e6 surface nogroup", "no such group"},
      {"fix a all sphfrac/insitu sxx -1e6 depth 0", "depth 0: must be > 0"},
      {"fix a all sphfrac/insitu sxx -1e6 bogus 1", "allowed sxx syy szz"}};
  for (const auto &b : bad) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, base);
    const std::string err = error_of(lmp, b.first + "\n");
    EXPECT_NE(err.find(b.second), std::string::npos) << b.first << ": " << err;
    close_lammps(lmp);
  }
}

// injection into the crack at 4e-3 m^2/s, fluid modulus 2.2 GPa, storage 2e-3 m^2 (the storage's
// compliance about the crack's: the explicit coupling is then smooth), damped; the crack grows
// (toughness mode, K_Ic = 0.3 MPa m^1/2) within the run
static std::string injection(int steps)
{
  return plate("failure nonlocal crackcut yes", true) +
         "fix fluid all sphfrac/fluid inject 1 4e-3 modulus 2.2e9 storage 2e-3\nfix nve all nve\n"
         "fix damp all viscous 5614\ncompute st all sphfrac/status\n"
         "thermo_style custom step f_fluid[1] f_fluid[2] f_fluid[3] f_fluid[4]\nrun " +
         std::to_string(steps) + "\n";
}

TEST(Inject, PressureFollowsTheVolumeBalanceAndTheCrackGrows)
{
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, injection(900));
  const double V = evaluate(lmp, "f_fluid[2]"), pmax_seen = evaluate(lmp, "f_fluid[1]");
  EXPECT_GT(pmax_seen, 0.0);
  EXPECT_GT(evaluate(lmp, "f_fluid[4]"), 0.0) << "the crack should have grown and the fluid filled it";
  // one more step: its pressure comes from the opening V at the end of the last step
  run_commands(lmp, "run 1\n");
  const double Vinj = evaluate(lmp, "f_fluid[3]"), p = evaluate(lmp, "f_fluid[1]");
  EXPECT_NEAR(p, 2.2e9 * (Vinj - V) / (2e-3 + V), 1e-9 * p);
  close_lammps(lmp);
}

// a crack of failed particles (a row, their crack cuts) carries the fluid's pressure on the area of
// its cells: the notch of half-length 10 spacings extended by 4 failed particles on each side (on the
// row just above the notch, strength out of reach so that nothing else fails) takes the same injected
// volume at about the pressure of a preset notch of half-length 14 spacings.  The pairs across a
// failed row skip the row: their kernel shares sum to 6 % of the crack's area (cubic spline, h =
// 1.2 dx), and without the scaling of crack_face_scale the row crack is stiffer (measured: pressure
// +19.6 %, volume -6.0 %, against -6.6 % and +2.0 % with it)
static double pressure_after_injection(const std::string &fissure, bool failed_row, double &V)
{
  const std::string file = tmp_path(failed_row ? "hydro_row_notch.fissures" : "hydro_row_long.fissures");
  FILE *fp = fopen(file.c_str(), "w");
  fprintf(fp, "%s\n", fissure.c_str());
  fclose(fp);
  LAMMPS *lmp = open_lammps();
  std::string deck = "units si\ndimension 2\nboundary f f p\natom_style atomic\natom_modify map array\n"
                     "comm_modify vel yes\nnewton on\nlattice sq 0.005 origin 0.5 0.5 0\n"
                     "region box block -20 20 -20 20 -0.5 0.5\ncreate_box 1 box\ncreate_atoms 1 box\n"
                     "mass 1 0.065\n"
                     "pair_style sphfrac h 0.006 plane strain failure nonlocal crackcut yes fissures " + file +
                     " faces 10\npair_coeff 1 1 2600 17e9 0.2 1e9 3e9 30 KIc 0.3e9 friction 0.6\n"
                     "neighbor 0.0015 bin\ntimestep 5.4e-7\nrun 0\n";
  if (failed_row)
    deck += "region ext block -0.0701 0.0701 0.002 0.003 -1 1 units box\n"
            "region mid block -0.0501 0.0501 0.002 0.003 -1 1 units box\n"
            "group ext region ext\ngroup mid region mid\ngroup row subtract ext mid\n"
            "set group row i_mode 3\nset group row d_cny 1.0\n";
  deck += "fix fluid all sphfrac/fluid inject 1 4e-4 modulus 2.2e9 storage 2e-3\nfix nve all nve\n"
          "fix damp all sphfrac/viscous 5614\nrun 2500\n";
  run_commands(lmp, deck);
  V = evaluate(lmp, "f_fluid[2]");
  const double p = evaluate(lmp, "f_fluid[1]");
  if (failed_row) EXPECT_EQ(evaluate(lmp, "f_fluid[4]"), 8.0) << "the 8 failed particles should be wet";
  close_lammps(lmp);
  return p;
}

TEST(Inject, FailedRowCarriesThePressureOfItsLength)
{
  double Vrow, Vlong;
  const double prow = pressure_after_injection("-0.05 0 0.05 0", true, Vrow);
  const double plong = pressure_after_injection("-0.07 0 0.07 0", false, Vlong);
  printf("[ measured ] notch + failed rows against the preset notch of that length: p %.4g vs %.4g MPa (%+.1f %%), "
         "V %.4g vs %.4g m^2\n", prow * 1e-6, plong * 1e-6, 100.0 * (prow / plong - 1.0), Vrow, Vlong);
  EXPECT_NEAR(prow / plong, 1.0, 0.12);
  EXPECT_NEAR(Vrow / Vlong, 1.0, 0.04);
}

TEST(Inject, MomentumIsConserved)
{
  // the pressure pushes the two faces of each pair apart by equal and opposite forces: a free
  // plate does not start to move (no damping here)
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate("failure nonlocal crackcut yes", true) +
                        "fix fluid all sphfrac/fluid inject 1 4e-3 modulus 2.2e9 storage 2e-3\nfix nve all nve\n"
                        "variable px atom mass*vx\nvariable py atom mass*vy\nvariable pp atom mass*abs(vy)\n"
                        "compute P all reduce sum v_px v_py v_pp\nthermo_style custom step c_P[1] c_P[2] c_P[3]\n"
                        "run 900\n");
  const double scale = evaluate(lmp, "c_P[3]");
  ASSERT_GT(scale, 1e-6);
  EXPECT_LT(std::fabs(evaluate(lmp, "c_P[1]")), 1e-10 * scale);
  EXPECT_LT(std::fabs(evaluate(lmp, "c_P[2]")), 1e-10 * scale);
  close_lammps(lmp);
}

TEST(Inject, BadInputIsRejected)
{
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"fix f all sphfrac/fluid inject 0 1e-3", "counts the lines of the fissure file from 1"},
      {"fix f all sphfrac/fluid inject 1 -1", "the rate must be finite and >= 0"},
      {"fix f all sphfrac/fluid inject 1 1e-3 modulus 0", "bulk modulus must be finite and > 0"},
      {"fix f all sphfrac/fluid inject 1 1e-3 storage -1", "storage volume must be finite and >= 0"},
      {"fix f all sphfrac/fluid inject 1 1e-3 pressure 1 1e6", "cannot also be prescribed"}};
  for (const auto &b : bad) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, plate("failure nonlocal crackcut yes", true));
    const std::string err = error_of(lmp, b.first + "\n");
    EXPECT_NE(err.find(b.second), std::string::npos) << b.first << ": " << err;
    close_lammps(lmp);
  }
  // failure without crack cuts: the fluid would have no crack to fill
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate("failure nonlocal", true) + "fix f all sphfrac/fluid inject 1 1e-3\nfix nve all nve\n");
  EXPECT_NE(error_of(lmp, "run 1\n").find("needs pair_style sphfrac crackcut"), std::string::npos);
  close_lammps(lmp);
}

// a split run (write_restart / read_restart) against the unbroken one, damped by fix sphfrac/viscous:
// the pressure, the opening, the positions and the velocities are the same up to the order of the
// sums (a restart renumbers the local atoms)
static void expect_split_run_continues(const std::string &deck, const std::string &resume, int total, int split,
                                       const std::string &name)
{
  std::vector<double> p(3), V(3), y0, y2, v0, v2;
  run_split_at_restart(deck, total, split, resume, tmp_path(name), [&](LAMMPS *lmp, int part) {
    p[part] = evaluate(lmp, "f_fluid[1]");
    V[part] = evaluate(lmp, "f_fluid[2]");
    if (part == 0) y0 = gather(lmp, "x1"), v0 = gather(lmp, "v1");
    if (part == 2) y2 = gather(lmp, "x1"), v2 = gather(lmp, "v1");
  });
  ASSERT_GT(V[0], 0.0);
  EXPECT_NEAR(p[0], p[2], 1e-12 * p[0]) << name;
  EXPECT_NEAR(V[0], V[2], 1e-12 * V[0]) << name;
  EXPECT_LT(max_abs_diff(y0, y2), 1e-15) << name;
  EXPECT_LT(max_abs_diff(v0, v2), 1e-12 * max_abs(v0)) << name;
  printf("[ measured ] %s: split run vs unbroken: p %.3g, V %.3g (relative)\n", name.c_str(),
         std::fabs(p[2] - p[0]) / p[0], std::fabs(V[2] - V[0]) / V[0]);
}

TEST(Inject, SplitRunAtARestartMatchesUnsplitRun)
{
  const std::string fixes = "fix fluid all sphfrac/fluid inject 1 4e-3 modulus 2.2e9 storage 2e-3\nfix nve all nve\n"
                            "fix damp all sphfrac/viscous 5614\n";
  expect_split_run_continues(plate("failure nonlocal crackcut yes", true) + fixes,
                             "comm_modify vel yes\nneighbor 0.0015 bin\n" + fixes, 900, 450, "inject.restart");
}

TEST(Pressure, SplitRunInTheRampMatchesUnsplitRun)
{
  // a prescribed pressure ramped in over 300 steps, split in the ramp
  const std::string fixes = "fix fluid all sphfrac/fluid pressure 1 1e6 ramp 1.62e-4\nfix nve all nve\n"
                            "fix damp all sphfrac/viscous 5614\n";
  expect_split_run_continues(plate("failure no", true) + fixes, "comm_modify vel yes\nneighbor 0.0015 bin\n" + fixes,
                             400, 150, "pressure.restart");
}

TEST(Viscous, SameAsFixViscousFromRestAndRejectsBadInput)
{
  // an unbroken run from rest: the same bits as LAMMPS' fix viscous
  std::vector<double> y[2];
  for (int k = 0; k < 2; k++) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, plate("failure no", true) + "fix fluid all sphfrac/fluid pressure 1 1e6 ramp 1e-4\n"
                          "fix nve all nve\nfix damp all " + std::string(k ? "sphfrac/viscous" : "viscous") +
                          " 5614\nrun 200\n");
    y[k] = gather(lmp, "x1");
    close_lammps(lmp);
  }
  EXPECT_EQ(max_abs_diff(y[0], y[1]), 0.0);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"fix d all sphfrac/viscous 0\n", "must be finite and > 0"},
      {"fix d all sphfrac/viscous -1\n", "must be finite and > 0"},
      {"fix d all sphfrac/viscous 1 2\n", "expected 'fix ID group sphfrac/viscous gamma'"}};
  for (const auto &b : bad) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, plate("failure no", false));
    const std::string err = error_of(lmp, b.first);
    EXPECT_NE(err.find(b.second), std::string::npos) << b.first << ": " << err;
    close_lammps(lmp);
  }
  // without pair sphfrac there are no half-step velocities to start from
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, "units si\ndimension 2\nboundary f f p\nlattice sq 0.005 origin 0.5 0.5 0\n"
                    "region box block 0 4 0 4 -0.5 0.5\ncreate_box 1 box\ncreate_atoms 1 box\nmass 1 1\n"
                    "pair_style zero 0.01\npair_coeff * *\nfix nve all nve\nfix d all sphfrac/viscous 1\n");
  EXPECT_NE(error_of(lmp, "run 1\n").find("needs pair_style sphfrac"), std::string::npos);
  close_lammps(lmp);
}

// ---- the penny-shaped crack (3D) ---------------------------------------------------------------

// a cube of 12^3 particles (dx = 5 mm, side 0.06 m) with a disc fissure of radius R = 4 spacings on
// z = 0 (between two particle layers), crack faces on
static const double PENNY_R = 0.02, PENNY_EP = 17e9 / (1.0 - 0.2 * 0.2);
static std::string penny_cube(const std::string &pair_extra, const std::string &coeff_extra = "")
{
  const std::string file = tmp_path("hydro_penny.fissures");
  FILE *fp = fopen(file.c_str(), "w");
  fprintf(fp, "0 0 0 0 0 1 %.17g\n", PENNY_R);
  fclose(fp);
  return "units si\ndimension 3\nboundary f f f\natom_style atomic\natom_modify map array\n"
         "comm_modify vel yes\nnewton on\nlattice sc 0.005 origin 0.5 0.5 0.5\n"
         "region box block -6 6 -6 6 -6 6\ncreate_box 1 box\ncreate_atoms 1 box\nmass 1 3.25e-4\n"
         "pair_style sphfrac h 0.006 " + pair_extra + " fissures " + file + " faces 10\n"
         "pair_coeff 1 1 2600 17e9 0.2 1e6 3e6 30" + coeff_extra + "\n"
         "neighbor 0.0015 bin\ntimestep 5.5e-7\n"
         "region upper block INF INF INF INF 0 INF\ngroup upper region upper\n";
}

TEST(Penny, PressureOnTheDiscTotalsPressureTimesItsAreaAndBalances)
{
  // at the first force pass there is no elastic stress: the z force on the particles above the disc
  // is the pressure force on the upper face, p sum(a_ij); the whole body's force is zero
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, penny_cube("failure no") + "fix fluid all sphfrac/fluid pressure 1 1e6\nfix nve all nve\n"
                                               "compute fup upper reduce sum fz\ncompute fall all reduce sum fx fy fz\n"
                                               "thermo_style custom step c_fup c_fall[1] c_fall[2] c_fall[3]\nrun 0\n");
  const double area = evaluate(lmp, "c_fup") / 1e6, disc = M_PI * PENNY_R * PENNY_R;
  printf("[ measured ] penny R/dx = 4: face area sum(a_ij) / (pi R^2) = %.4f\n", area / disc);
  EXPECT_GT(area, 0.9 * disc);
  EXPECT_LT(area, 1.1 * disc);
  for (int k = 1; k <= 3; k++)
    EXPECT_LT(std::fabs(evaluate(lmp, "c_fall[" + std::to_string(k) + "]")), 1e-10 * 1e6 * disc);
  close_lammps(lmp);
}

TEST(Penny, VolumeLiesBetweenSneddonsDiscAndOneASpacingLarger)
{
  // p = 1 MPa ramped in over 100 steps, damped (2 pi c_p / L per unit mass) for 13 P-wave transits:
  // the volume lies between Sneddon's 16 p R^3/(3 E') of the disc and of a disc one spacing larger
  // (the pair-cut rim opens as a disc about a quarter spacing larger, x 1.22 at R/dx = 4, and the
  // free cube of side 3R about x 1.49: 1.81 of Sneddon's; examples/hydrofrac/results.md)
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, penny_cube("failure no") +
                        "fix fluid all sphfrac/fluid pressure 1 1e6 ramp 5.5e-5\nfix nve all nve\n"
                        "fix damp all sphfrac/viscous 91.7\ncompute ke all ke\n"
                        "thermo_style custom step f_fluid[1] f_fluid[2] c_ke\nrun 550\n");
  const double V = evaluate(lmp, "f_fluid[2]");
  auto sneddon = [](double R) { return 16.0 * 1e6 * R * R * R / (3.0 * PENNY_EP); };
  printf("[ measured ] penny R/dx = 4, cube 3R: V / V_Sneddon(R) = %.4f, V / V_Sneddon(R + dx/2) = %.4f\n",
         V / sneddon(PENNY_R), V / sneddon(PENNY_R + 0.0025));
  EXPECT_EQ(evaluate(lmp, "f_fluid[1]"), 1e6);
  EXPECT_GT(V, sneddon(PENNY_R));
  EXPECT_LT(V, sneddon(PENNY_R + 0.005));
  // at rest: kinetic energy a tiny fraction of the elastic energy p V / 2
  EXPECT_LT(evaluate(lmp, "c_ke"), 1e-3 * 0.5 * 1e6 * V);
  close_lammps(lmp);
}

// injection into the disc (toughness mode, K_Ic = sigma_t sqrt(pi l) with l = 1 spacing: breakdown at
// (K_Ic/2) sqrt(pi/R) = 0.785 MPa), storage compliance 16 R^3/(3 E'), the breakdown volume reached
// in about 160 steps, damped
static std::string penny_injection(int steps)
{
  return penny_cube("failure nonlocal crackcut yes", " KIc 1.2533e5") +
         "fix fluid all sphfrac/fluid inject 1 4.25e-5 modulus 2.2e9 storage 5.30e-6\nfix nve all nve\n"
         "fix damp all sphfrac/viscous 91.7\nfix x0 all store/state 0 z\n"
         "compute pa all property/atom i_mode\nvariable off atom (c_pa>=3)*abs(f_x0)\n"
         "compute off all reduce max v_off\nvariable nf atom c_pa>=3\ncompute nf all reduce sum v_nf\n"
         "thermo_style custom step f_fluid[1] f_fluid[2] f_fluid[3] f_fluid[4] c_off c_nf\nrun " +
         std::to_string(steps) + "\n";
}

TEST(Penny, InjectionFollowsTheVolumeBalanceAndTheDiscGrowsInItsPlane)
{
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, penny_injection(300));
  const double V = evaluate(lmp, "f_fluid[2]");
  printf("[ measured ] penny injection R/dx = 4: p %.4g MPa, V %.4g m^3, %g failed, %g wet\n",
         evaluate(lmp, "f_fluid[1]") * 1e-6, V, evaluate(lmp, "c_nf"), evaluate(lmp, "f_fluid[4]"));
  EXPECT_GT(evaluate(lmp, "c_nf"), 0.0) << "the disc should have grown";
  EXPECT_GT(evaluate(lmp, "f_fluid[4]"), 0.0) << "the fluid should fill the new crack";
  // the crack grows in the plane of the disc: every failed particle in the two layers next to it
  EXPECT_LT(evaluate(lmp, "c_off"), 0.005);
  // one more step, without the setup's neighbor build (a rebuild re-evaluates which pairs cross the
  // disc with the current positions, and the pairs whose crossing point lies on the rim may switch);
  // its pressure comes from the opening V at the end of the last step
  run_commands(lmp, "run 1 pre no\n");
  const double Vinj = evaluate(lmp, "f_fluid[3]"), p = evaluate(lmp, "f_fluid[1]");
  EXPECT_NEAR(p, 2.2e9 * (Vinj - V) / (5.30e-6 + V), 1e-9 * p);
  close_lammps(lmp);
}

// the example decks of the penny-shaped crack, reduced (R/dx = 4 in a cube of side 3R), run in a
// scratch directory (they write their fissure and csv files there)
static LAMMPS *run_penny_deck(const std::string &deck, const std::vector<std::string> &vars)
{
  const std::string dir = tmp_path("penny_deck");
  mkdir(dir.c_str(), 0755);
  char cwd[4096];
  if (!getcwd(cwd, sizeof(cwd)) || chdir(dir.c_str()) != 0) return nullptr;
  std::vector<std::string> args;
  for (size_t k = 0; k + 1 < vars.size(); k += 2) args.insert(args.end(), {"-var", vars[k], vars[k + 1]});
  LAMMPS *lmp = open_lammps(args);
  std::string error;
  try {
    lmp->input->file((test_dir() + "/../examples/hydrofrac/" + deck).c_str());
  } catch (std::exception &e) {
    error = e.what();
  }
  EXPECT_EQ(chdir(cwd), 0);
  EXPECT_EQ(error, "") << deck;
  return lmp;
}

TEST(PennyDecks, PressureDeckOpensTheDisc)
{
  LAMMPS *lmp = run_penny_deck("in.penny", {"nR", "4", "Lfac", "3", "transits", "8"});
  ASSERT_NE(lmp, nullptr);
  const double ratio = evaluate(lmp, "v_Vm/v_Vs");
  printf("[ measured ] in.penny R/dx = 4, cube 3R: V / V_Sneddon = %.4f\n", ratio);
  // between Sneddon's disc and a disc one spacing larger (test Penny.VolumeLiesBetweenSneddonsDiscAndOneASpacingLarger)
  EXPECT_GT(ratio, 1.0);
  EXPECT_LT(ratio, 1.25 * 1.25 * 1.25);
  close_lammps(lmp);
}

TEST(PennyDecks, InjectionDeckBreaksDownAndStops)
{
  // l = R0/4 (one spacing), breakdown volume in 4 transits, stop at 1.5 V_c
  LAMMPS *lmp = run_penny_deck("in.penny_inject",
                               {"nR", "4", "Lfac", "3", "R0overl", "4", "transits", "4", "vendfac", "1.5"});
  ASSERT_NE(lmp, nullptr);
  EXPECT_GT(evaluate(lmp, "c_nf"), 0.0) << "the disc should have grown";
  EXPECT_GT(evaluate(lmp, "v_stop"), 0.5) << "the run should end at its stop volume or at the cube's faces";
  close_lammps(lmp);
}

// an injection deck on 1 rank and on all ranks: same wet count, volume and pressure
static void expect_injection_one_and_all_ranks_agree(const std::string &deck)
{
  double p[2] = {0, 0}, V[2] = {0, 0}, nw[2] = {0, 0};
  const int me = run_on_one_and_all_ranks(deck, [&](LAMMPS *lmp, bool one) {
    p[one] = evaluate(lmp, "f_fluid[1]");
    V[one] = evaluate(lmp, "f_fluid[2]");
    nw[one] = evaluate(lmp, "f_fluid[4]");
  });
  if (me == 0) {
    ASSERT_GT(nw[1], 0.0);
    EXPECT_EQ(nw[0], nw[1]);
    EXPECT_NEAR(V[0], V[1], 1e-9 * V[1]);
    EXPECT_NEAR(p[0], p[1], 1e-7 * p[1] + 1e-3);
  }
}

TEST(Mpi, PennyInjectionOneAndTwoRanksAgree)
{
  expect_injection_one_and_all_ranks_agree(penny_injection(300));
}

TEST(Mpi, InjectionOneAndTwoRanksAgree)
{
  expect_injection_one_and_all_ranks_agree(injection(900));
}
