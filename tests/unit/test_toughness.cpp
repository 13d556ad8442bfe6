// Deck-driven tests of the toughness mode (failure nonlocal) and of crack cuts (crackcut) of
// pair sphfrac through the LAMMPS library interface: identity across newton on/off, 1 vs 2 MPI
// ranks (under mpirun -np 2) and restarts; restart format checks; intact plate, compression and a
// plate whose middle row has failed.
#include "lmp_fixture.h"

#include "comm.h"
#include "force.h"
#include "pair.h"
#include "lammps.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

using namespace sphfrac_test;
using LAMMPS_NS::LAMMPS;

namespace {

const double DX = 0.005;
// weak rock so that a short test fails: sigma_t 100 kPa, K_Ic such that R = 3 spacings
const double SIGT_WEAK = 1e5;
double kic_for_radius(double R, double sigt)
{
  return sigt * std::sqrt(M_PI * R / 1.156200);
}

const std::string PULL_SLOW = "fix top top sphfrac/pull 0 0.01 0 ramp 1e-4\n"
                              "fix bot bot sphfrac/pull 0 -0.01 0 ramp 1e-4\n";

struct State {
  std::vector<double> y, vy, syy, mode, tfail, cny;
};

State snapshot(LAMMPS *lmp)
{
  return {gather(lmp, "x1"), gather(lmp, "v1"), gather(lmp, "syy"), gather(lmp, "mode"), gather(lmp, "tfail"),
          gather(lmp, "cny")};
}

// a 20 x 24 plate with a notch of 6 pre-failed particles from the left edge in the middle row
// (type 2), weak material, fast pull: it cracks from the notch within a few hundred steps
std::string notched_plate(const std::string &pair_extra, bool newton_on = true)
{
  const double kic = kic_for_radius(3 * DX, SIGT_WEAK);
  const std::string coeff = "2600 17e9 0.2 " + std::to_string(SIGT_WEAK) + " 3e6 30 KIc " + std::to_string(kic);
  return notched_plate_commands(DX, 6, "failgroup body failure nonlocal " + pair_extra, coeff, newton_on);
}

}    // namespace

// ---- identity: newton, MPI, restart ------------------------------------------------------

TEST(Toughness, NewtonOnAndOffAgree)
{
  State st[2];
  for (int n = 0; n < 2; n++) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, notched_plate("crackcut yes", n == 1) + "run 400\n");
    st[n] = snapshot(lmp);
    close_lammps(lmp);
  }
  const int nf = count_failed(st[0].mode);
  double t0 = 1e30, t1 = 0;
  for (double t : st[0].tfail)
    if (t >= 0) t0 = std::min(t0, t), t1 = std::max(t1, t);
  printf("[ measured ] notched plate, nonlocal + crackcut: %d failed after 400 steps, at steps %.0f to %.0f\n", nf,
         t0 / (0.25 * 1.2 * DX / 2661.0), t1 / (0.25 * 1.2 * DX / 2661.0));
  ASSERT_GT(nf, 3);
  // the crack runs from the notch (row 12) along its row
  int in_row = 0, pre = 0;
  for (size_t i = 0; i < st[0].mode.size(); i++) {
    pre += (st[0].mode[i] == 2);
    if (st[0].mode[i] >= 3 && std::fabs(st[0].y[i] - 12.5 * DX) < 1.6 * DX) in_row++;
  }
  printf("[ measured ] %d notch particles, %d of the failures within 1 row of the notch row\n", pre, in_row);
  EXPECT_EQ(pre, 6);
  EXPECT_EQ(st[0].mode, st[1].mode);
  EXPECT_EQ(st[0].tfail, st[1].tfail);
  EXPECT_LT(max_abs_diff(st[0].y, st[1].y), 1e-12);
  EXPECT_LT(max_abs_diff(st[0].syy, st[1].syy), 1e-8 * max_abs(st[0].syy));
  EXPECT_LT(max_abs_diff(st[0].cny, st[1].cny), 1e-9);
}

TEST(Toughness, RestartSplitRunMatchesUnsplitRun)
{
  const std::string file = tmp_path("tough.restart");
  State ref, got;
  int nf_split = 0;
  const std::string resume = "comm_modify vel yes\nneighbor 0.0015 bin\nfix nve all nve\n" + PULL_SLOW;
  run_split_at_restart(notched_plate("crackcut yes"), 400, 125, resume, file, [&](LAMMPS *lmp, int part) {
    if (part == 0) ref = snapshot(lmp);
    if (part == 1) nf_split = count_failed(snapshot(lmp).mode);
    if (part == 2) got = snapshot(lmp);
  });
  printf("[ measured ] failed at the split %d, at the end %d\n", nf_split, count_failed(ref.mode));
  ASSERT_GT(count_failed(ref.mode), nf_split) << "failures must happen after the restart";
  EXPECT_EQ(ref.mode, got.mode);
  EXPECT_EQ(ref.cny, got.cny);
  EXPECT_LT(max_abs_diff(ref.y, got.y), 1e-15);
  EXPECT_LT(max_abs_diff(ref.syy, got.syy), 1e-12 * max_abs(ref.syy));
  EXPECT_LT(max_abs_diff(ref.vy, got.vy), 1e-12 * max_abs(ref.vy));
}

TEST(Mpi, ToughnessOneAndTwoRanksAgree)
{
  State serial, par;
  const int me = run_on_one_and_all_ranks(notched_plate("crackcut yes") + "run 400\n",
                                          [&](LAMMPS *lmp, bool one) { (one ? serial : par) = snapshot(lmp); });
  if (me == 0) {
    ASSERT_GT(count_failed(serial.mode), 3);
    EXPECT_EQ(serial.mode, par.mode);
    EXPECT_EQ(serial.tfail, par.tfail);
    EXPECT_LT(max_abs_diff(serial.y, par.y), 1e-12);
    EXPECT_LT(max_abs_diff(serial.syy, par.syy), 1e-8 * max_abs(serial.syy));
    EXPECT_LT(max_abs_diff(serial.cny, par.cny), 1e-9);
  }
}

TEST(Toughness, ThreeDimensionalBlockNewtonOnAndOffAgree)
{
  // 10 x 12 x 4 block, notch of pre-failed particles from one face, sphere radius R = 2.5 spacings
  const double dx = 0.005, sigt = 1e5;
  const double kic = sigt * std::sqrt(M_PI * 2.5 * dx / 1.233279);
  State st[2];
  for (int n = 0; n < 2; n++) {
    std::ostringstream c;
    c.precision(10);
    c << (n ? "newton on\n" : "newton off\n")
      << "units si\ndimension 3\nboundary f f f\natom_style atomic\natom_modify map array\ncomm_modify vel yes\n"
      << "lattice sc " << dx << " origin 0.5 0.5 0.5\nregion box block 0 10 0 12 0 4\ncreate_box 2 box\n"
      << "create_atoms 1 box\nmass * " << 2600 * dx * dx * dx << "\n"
      << "region notch block INF 3 6 7 INF INF\nset region notch type 2\n"
      << "region rtop block INF INF 9 INF INF INF\nregion rbot block INF INF INF 3 INF INF\n"
      << "group top region rtop\ngroup bot region rbot\ngroup grips union top bot\ngroup body subtract all grips\n"
      << "pair_style sphfrac h " << 1.2 * dx << " failgroup body failure nonlocal crackcut yes\n"
      << "pair_coeff * * 2600 17e9 0.2 " << sigt << " 3e6 30 KIc " << kic << "\n"
      << "pair_coeff 2 2 2600 17e9 0.2 " << sigt << " 3e6 30 KIc " << kic << " prefailed\n"
      << "neighbor " << 0.3 * dx << " bin\ntimestep " << 0.25 * 1.2 * dx / 2900.0 << "\n"
      << "fix nve all nve\n"
      << "fix top top sphfrac/pull 0 0.01 0 ramp 1e-4\nfix bot bot sphfrac/pull 0 -0.01 0 ramp 1e-4\n"
      << "run 300\n";
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, c.str());
    st[n] = snapshot(lmp);
    close_lammps(lmp);
  }
  const int nf = count_failed(st[0].mode);
  printf("[ measured ] 3D notched block, nonlocal + crackcut: %d failed after 300 steps\n", nf);
  ASSERT_GT(nf, 3);
  EXPECT_EQ(st[0].mode, st[1].mode);
  EXPECT_LT(max_abs_diff(st[0].y, st[1].y), 1e-12);
  EXPECT_LT(max_abs_diff(st[0].syy, st[1].syy), 1e-8 * max_abs(st[0].syy));
}

TEST(Toughness, FractureEnergyGivesTheSameRadiusAsKIc)
{
  // G_f = K_Ic^2 / E' with E' = E in plane stress, E/(1-nu^2) in plane strain
  const double E = 17e9, nu = 0.2, kic = 0.3e6;
  for (int strain = 0; strain < 2; strain++) {
    const double Ep = strain ? E / (1 - nu * nu) : E;
    double R[2];
    for (int k = 0; k < 2; k++) {
      std::ostringstream coeff;
      coeff.precision(17);
      coeff << "2600 17e9 0.2 1e6 3e6 30 " << (k ? "Gf " : "KIc ") << (k ? kic * kic / Ep : kic);
      LAMMPS *lmp = open_lammps();
      run_commands(lmp, plate_commands(20, 20, 0.01, std::string("failure nonlocal") + (strain ? " plane strain" : ""),
                                       coeff.str()) +
                            "run 0\n");
      int dim = -1;
      R[k] = *(double *) lmp->force->pair->extract("failure_radius", dim);
      close_lammps(lmp);
    }
    printf("[ measured ] plane %s: R from KIc %.9g m, from Gf %.9g m\n", strain ? "strain" : "stress", R[0], R[1]);
    EXPECT_NEAR(R[0], 1.156200 * 0.09 / M_PI, 1e-9);
    EXPECT_NEAR(R[1] / R[0], 1.0, 1e-12);
  }
}

// ---- restart format ------------------------------------------------------------------------

namespace {

std::vector<char> read_bytes(const std::string &file)
{
  std::ifstream in(file, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string &file, const std::vector<char> &b)
{
  std::ofstream out(file, std::ios::binary);
  out.write(b.data(), b.size());
}

// offset of the pair style's format marker "SPHF" (int 0x46485053) in a restart file
size_t marker_offset(const std::vector<char> &b)
{
  const int magic = 0x46485053;
  for (size_t k = 0; k + 4 <= b.size(); k++)
    if (memcmp(&b[k], &magic, 4) == 0) return k;
  return std::string::npos;
}

std::string read_restart_error(const std::string &file)
{
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, "read_restart " + file + "\n");
  close_lammps(lmp);
  return msg;
}

}    // namespace

TEST(RestartFormat, OldAndForeignLayoutsAreRefused)
{
  const std::string file = tmp_path("format.restart"), bad = tmp_path("format_bad.restart");
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, notched_plate("") + "run 10\nwrite_restart " + file + "\n");
  close_lammps(lmp);
  const std::vector<char> b = read_bytes(file);
  const size_t off = marker_offset(b);
  ASSERT_NE(off, std::string::npos) << "no format marker in the restart file";
  // the file itself reads
  EXPECT_EQ(read_restart_error(file), "");

  // first-release layout: the settings begin with the smoothing length, no marker and version
  std::vector<char> old(b.begin(), b.begin() + off);
  const size_t after_counts = off + 4 * sizeof(int);
  old.insert(old.end(), b.begin() + after_counts, b.end());
  write_bytes(bad, old);
  std::string msg = read_restart_error(bad);
  EXPECT_NE(msg.find("no USER-SPHFRAC format marker: it was written by the first release"), std::string::npos)
      << msg;

  // another format version
  std::vector<char> v = b;
  const int ver = 99;
  memcpy(&v[off + sizeof(int)], &ver, sizeof(int));
  write_bytes(bad, v);
  msg = read_restart_error(bad);
  EXPECT_NE(msg.find("format version 99, this build reads versions 2 and 3 only"), std::string::npos) << msg;

  // wrong count of real settings
  v = b;
  const int nd = 7;
  memcpy(&v[off + 2 * sizeof(int)], &nd, sizeof(int));
  write_bytes(bad, v);
  msg = read_restart_error(bad);
  EXPECT_NE(msg.find("has 7 real and 5 integer settings"), std::string::npos) << msg;

  // the failure model's coefficient count (stored after its name "nonlocal")
  v = b;
  const char *name = "nonlocal";
  auto it = std::search(v.begin() + off, v.end(), name, name + strlen(name) + 1);
  ASSERT_NE(it, v.end());
  const size_t pos = (it - v.begin()) + strlen(name) + 1;
  const int nc = 4;
  memcpy(&v[pos], &nc, sizeof(int));
  write_bytes(bad, v);
  msg = read_restart_error(bad);
  EXPECT_NE(msg.find("stores 4 per-type coefficients for failure nonlocal, this build uses 5"), std::string::npos)
      << msg;

  // an unknown model name of the same length
  v = b;
  memcpy(&*(v.begin() + (it - v.begin())), "nonlocaX", 8);
  write_bytes(bad, v);
  msg = read_restart_error(bad);
  EXPECT_NE(msg.find("uses failure criterion 'nonlocaX', which this build does not know"), std::string::npos) << msg;

  std::remove(file.c_str());
  std::remove(bad.c_str());
}

// ---- intact plate, compression, one failed row ------------------------------------------------

namespace {

// peak nominal stress and secant modulus at 1/3 of the peak of an intact n x n plate of spacing dx
// pulled at 0.005 m/s per end (as the example deck), failure in the body away from the grips
struct Pull {
  double peak, E, nt, ns, tpair, tnonlocal;
};

Pull pull_intact(int n, double dx, const std::string &pair_extra, const std::string &coeff)
{
  LAMMPS *lmp = open_lammps();
  std::ostringstream c;
  c.precision(10);
  c << plate_commands(n, n, dx, "failgroup core " + pair_extra, coeff,
                      "region rcore block INF INF 6 " + std::to_string(n - 6) + " INF INF\ngroup core region rcore\n")
    << "fix nve all nve\n"
    << "fix top top sphfrac/pull NULL 0.005 0 ramp 2e-4\nfix bot bot sphfrac/pull NULL -0.005 0 ramp 2e-4\n"
    << "compute st all sphfrac/status\n"
    << "variable s equal 0.5*(f_top[5]+f_bot[5])\n"
    << "variable e equal (f_top[6]+f_bot[6])/" << (n - 3) * dx << "\n"
    << "thermo_style custom step v_s v_e c_st[3] c_st[4]\n";
  run_commands(lmp, c.str());
  Pull r{0, 0, 0, 0, 0, 0};
  for (int k = 0; k < 400; k++) {
    run_commands(lmp, "run 25\n");
    const double sv = evaluate(lmp, "v_s"), ev = evaluate(lmp, "v_e");
    if (r.E == 0.0 && sv > 0.33e6) r.E = sv / ev;
    r.peak = std::max(r.peak, sv);
    if (sv < 0.5 * r.peak && evaluate(lmp, "c_st[3]") > 0) break;
  }
  r.nt = evaluate(lmp, "c_st[3]");
  r.ns = evaluate(lmp, "c_st[4]");
  r.tpair = evaluate(lmp, "c_st[7]");
  r.tnonlocal = evaluate(lmp, "c_st[8]");
  close_lammps(lmp);
  return r;
}

}    // namespace

TEST(ToughnessValidation, IntactPlateStiffnessAndPeakUnchanged)
{
  const Pull paper = pull_intact(30, 0.01, "", "2600 17e9 0.2 1e6 3e6 30");
  const Pull tough = pull_intact(30, 0.01, "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 KIc 0.3e6");
  printf("[ measured ] intact 30 x 30 plate: paper E %.5g Pa peak %.5g Pa (%d tensile); nonlocal E %.5g Pa "
         "peak %.5g Pa (%+.2f %% of sigma_t, %+.2f %% of paper; %d tensile)\n",
         paper.E, paper.peak, (int) paper.nt, tough.E, tough.peak, 100 * (tough.peak / 1e6 - 1),
         100 * (tough.peak / paper.peak - 1), (int) tough.nt);
  printf("[ measured ] time in the pair: paper %.3g s (non-local %.3g s), nonlocal %.3g s (non-local checks %.3g s "
         "= %.1f %%)\n", paper.tpair, paper.tnonlocal, tough.tpair, tough.tnonlocal,
         100 * tough.tnonlocal / tough.tpair);
  EXPECT_EQ(paper.tnonlocal, 0.0);
  EXPECT_GT(tough.tnonlocal, 0.0);
  EXPECT_LT(tough.tnonlocal, tough.tpair);
  EXPECT_EQ(tough.E, paper.E);    // identical until the first particle reaches sigma_t
  EXPECT_NEAR(tough.peak / 1e6, 1.0, 0.05);
  EXPECT_GT(tough.nt, 10);
}

TEST(ToughnessValidation, CompressionPeakIsUCS)
{
  // realistic tensile strength and toughness: shear failure stays local Mohr-Coulomb
  const double c = 3e6, phi = 30.0 * M_PI / 180.0;
  const double ucs = 2 * c * std::cos(phi) / (1 - std::sin(phi));
  double peaks[2];
  int nts[2], nss[2];
  for (int m = 0; m < 2; m++) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, plate_commands(40, 40, 0.01, std::string("failgroup core ") + (m ? "failure nonlocal" : ""),
                                     std::string("2600 17e9 0.2 1e6 3e6 30") + (m ? " KIc 0.3e6" : ""),
                                     "region rcore block INF INF 6 34 INF INF\ngroup core region rcore\n") +
                          compression_commands());
    peaks[m] = run_to_peak(lmp, "-v_s", "c_st[4]+c_st[3]", 120, 50);
    nts[m] = (int) evaluate(lmp, "c_st[3]");
    nss[m] = (int) evaluate(lmp, "c_st[4]");
    close_lammps(lmp);
  }
  printf("[ measured ] compression, UCS %.4g Pa: paper peak %.4g Pa (%+.2f %%, %d shear, %d tensile); nonlocal "
         "peak %.4g Pa (%+.2f %%, %d shear, %d tensile)\n",
         ucs, peaks[0], 100 * (peaks[0] / ucs - 1), nss[0], nts[0], peaks[1], 100 * (peaks[1] / ucs - 1), nss[1],
         nts[1]);
  EXPECT_NEAR(peaks[1] / ucs, 1.0, 0.15);
  EXPECT_GE(peaks[1], 0.98 * peaks[0]) << "the toughness mode must not weaken compression";
  EXPECT_GT(nss[1], 10);
}

namespace {

// a 20 x 30 plate whose middle row (type 2, sigma_t 10 kPa) fails in tension at once; the rest is
// strong and may not fail.  Pulled to a strain of ~2e-5, then held; the mean grip stress over the
// last 600 steps, relative to an intact plate
double held_stress(const std::string &pair_extra, bool weak_row, const std::string &kic = "",
                   const std::string &kic_row = "")
{
  const double dx = 0.005;
  std::ostringstream c;
  c.precision(10);
  c << plate_commands(20, 30, dx, "failgroup row " + pair_extra, "2600 17e9 0.2 1e6 3e6 30" + kic,
                      "region rrow block INF INF 15 16 INF INF\ngroup row region rrow\n" +
                          std::string(weak_row ? "set group row type 2\n" : ""))
    << "pair_coeff 2 2 2600 17e9 0.2 1e4 3e6 30" << kic_row << "\n"
    << "fix nve all nve\n"
    << "fix top top sphfrac/pull NULL 0.005 0 ramp 1e-4\nfix bot bot sphfrac/pull NULL -0.005 0 ramp 1e-4\n"
    << "compute st all sphfrac/status\n"
    << "variable s equal 0.5*(f_top[5]+f_bot[5])\n"
    << "thermo_style custom step v_s c_st[3]\n"
    << "run 700\n"
    << "unfix top\nunfix bot\nfix top top sphfrac/pull NULL 0 0\nfix bot bot sphfrac/pull NULL 0 0\n"
    << "run 200\n"
    << "fix avg all ave/time 1 600 1500 v_s\n"
    << "run 600\n";
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, c.str());
  const double s = evaluate(lmp, "f_avg");
  const double nt = evaluate(lmp, "c_st[3]");
  close_lammps(lmp);
  if (weak_row) EXPECT_EQ(nt, 20) << "the whole middle row must have failed";
  return s;
}

}    // namespace

TEST(CrackCut, FailedRowCarriesNoLoad)
{
  // h = 1.2 dx (the default deck) and 1.5 dx (wider support: pairs two spacings apart interact
  // strongly across a one-particle crack); the h keyword given last wins
  for (const char *hk : {"", "h 0.0075 "}) {
    const std::string hs = hk;
    const double intact = held_stress(hs, false);
    const double kappa_only = held_stress(hs, true);
    const double cut = held_stress(hs + "crackcut yes", true);
    const double cut_nl = held_stress(hs + "crackcut yes failure nonlocal", true, " KIc 0.3e6", " KIc 3e3");
    printf("[ measured ] held plate (h = %s dx), mean stress: intact %.5g Pa; one failed row: kappa only %.5g Pa "
           "(%.2f %%), crackcut %.4g Pa (%.3f %%), crackcut + nonlocal %.4g Pa (%.3f %%)\n",
           hs.empty() ? "1.2" : "1.5", intact, kappa_only, 100 * kappa_only / intact, cut, 100 * cut / intact, cut_nl,
           100 * cut_nl / intact);
    ASSERT_GT(intact, 1e5);
    EXPECT_LT(std::fabs(cut) / intact, 0.01);
    EXPECT_LT(std::fabs(cut_nl) / intact, 0.01);
    if (!hs.empty()) EXPECT_GT(kappa_only / intact, 0.03) << "at h = 1.5 dx the kappa switch alone leaves load";
  }
}

// ---- localisation: the crack grows from its tip, one row wide ------------------------------

// A 40 x 30 plate with an edge notch of 10 pre-failed particles in row 14, averaging radius
// R = 8 spacings (the largest averaged stress lies ~0.37 R = 3 spacings ahead of the tip), pulled
// slowly.  The first tensile failure must be a particle touching the notch tip (not the one 3
// spacings ahead where the average peaks), and the crack must stay one connected row: every failure
// within one spacing of the notch row and next to the notch or an earlier failure (no detached
// cloud of failures ahead of the tip).  Without the localisation the first failures of a centre
// crack came 4-6 spacings ahead of its tip, in several rows at once (doc/toughness.rst).
TEST(ToughnessLocalisation, CrackGrowsFromTheNotchTipAlongOneRow)
{
  const double kic = kic_for_radius(8 * DX, SIGT_WEAK);
  const std::string coeff = "2600 17e9 0.2 " + std::to_string(SIGT_WEAK) + " 3e6 30 KIc " + std::to_string(kic);
  std::ostringstream c;
  c << plate_commands(40, 30, DX, "failgroup body failure nonlocal", coeff,
                      "region notch block INF 10 14 15 INF INF\nset region notch type 2\n")
    << "pair_coeff 2 2 " << coeff << " prefailed\n"
    << "fix nve all nve\n"
    << "fix top top sphfrac/pull 0 0.0005 0 ramp 1e-4\n"
    << "fix bot bot sphfrac/pull 0 -0.0005 0 ramp 1e-4\n";
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, c.str());
  int nf = 0, steps = 0;
  while (nf < 10 && steps < 6000) {
    run_commands(lmp, "run 50 post no\n");
    steps += 50;
    nf = count_failed(gather(lmp, "mode"));
  }
  const std::vector<double> x = gather(lmp, "x0"), y = gather(lmp, "x1"), mode = gather(lmp, "mode"),
                            tfail = gather(lmp, "tfail");
  close_lammps(lmp);
  std::vector<size_t> failed;
  for (size_t i = 0; i < mode.size(); i++)
    if (mode[i] >= 3) failed.push_back(i);
  std::sort(failed.begin(), failed.end(), [&](size_t a, size_t b) { return tfail[a] < tfail[b]; });
  printf("[ measured ] notched plate, R = 8 dx: %d failures after %d steps\n", nf, steps);
  ASSERT_GE(nf, 6);
  const double tipx = 9.5 * DX, rowy = 14.5 * DX;
  std::vector<size_t> crack;    // notch + failures so far
  for (size_t i = 0; i < mode.size(); i++)
    if (mode[i] == 2) crack.push_back(i);
  // the first 10 (later the plate also cracks at the corners of its rigid grips)
  for (size_t k = 0; k < failed.size() && k < 10; k++) {
    const size_t i = failed[k];
    EXPECT_EQ(mode[i], 3) << "tensile";
    double dmin = 1e30;
    for (size_t j : crack) dmin = std::min(dmin, std::hypot(x[i] - x[j], y[i] - y[j]));
    printf("[ measured ] failure %zu at %.2f dx from the notch tip along x, %.2f dx off the notch row, "
             "%.2f dx from the crack\n", k + 1, (x[i] - tipx) / DX, (y[i] - rowy) / DX, dmin / DX);
    if (k == 0) EXPECT_LT(std::hypot(x[i] - tipx, y[i] - rowy), 1.5 * DX) << "first failure touches the tip";
    EXPECT_LT(std::fabs(y[i] - rowy), 1.1 * DX) << "failure " << k + 1 << " off the crack row";
    EXPECT_LT(dmin, 1.5 * DX) << "failure " << k + 1 << " detached from the crack";
    crack.push_back(i);
  }
}
