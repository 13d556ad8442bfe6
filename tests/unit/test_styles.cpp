// Deck-driven tests of the USER-SPHFRAC styles through the LAMMPS library interface:
// registration, every rejected argument, newton on/off, restart and data round trips,
// and (under mpirun -np 2) 1 vs 2 ranks.
#include "lmp_fixture.h"

#include "comm.h"
#include "input.h"
#include "lammps.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <map>
#include <unistd.h>
#include <fstream>
#include <string>

using namespace sphfrac_test;
using LAMMPS_NS::LAMMPS;

namespace {

const std::string PULL = "fix nve all nve\n"
                         "fix top top sphfrac/pull 0 0.05 0 ramp 2e-5\n"
                         "fix bot bot sphfrac/pull 0 -0.05 0 ramp 2e-5\n";

struct State {
  std::vector<double> x, y, vy, syy, rho, mode;
};

State snapshot(LAMMPS *lmp)
{
  return {gather(lmp, "x0"), gather(lmp, "x1"), gather(lmp, "v1"), gather(lmp, "syy"), gather(lmp, "rho"),
          gather(lmp, "mode")};
}

// a run continued from a restart file (got) against the unbroken run (ref): the reference has
// failures, the same particles failed, positions to 1e-15 m and stress to 1e-12 of its largest;
// returns the number of failed particles of the reference
int expect_restart_continues(const State &ref, const State &got)
{
  int nfailed = 0;
  for (double m : ref.mode) nfailed += (m >= 3);
  EXPECT_GT(nfailed, 0) << "the reference run should contain failures";
  EXPECT_EQ(ref.mode, got.mode);
  EXPECT_LT(max_abs_diff(ref.y, got.y), 1e-15);
  EXPECT_LT(max_abs_diff(ref.syy, got.syy), 1e-12 * max_abs(ref.syy));
  return nfailed;
}

}    // namespace

TEST(Smoke, StylesAreRegistered)
{
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate_commands(6, 6, 0.01) + PULL + "compute st all sphfrac/status\nthermo_style custom step c_st[1] c_st[6] f_top[7]\nrun 0\n");
  EXPECT_DOUBLE_EQ(evaluate(lmp, "c_st[1]"), 36.0);
  EXPECT_GT(evaluate(lmp, "c_st[6]"), 0.0);
  EXPECT_DOUBLE_EQ(evaluate(lmp, "f_top[7]"), 0.06);    // auto area = box width x unit thickness
  close_lammps(lmp);
}

// ---- every rejected argument gives a clear error ---------------------------------------

struct BadInput {
  const char *name;
  const char *pair_extra;    // appended to 'pair_style sphfrac h H'
  const char *coeff;         // pair_coeff values
  const char *extra;         // commands after the plate set-up
  const char *expect;        // substring of the error message
};

class Rejected : public ::testing::TestWithParam<BadInput> {};

TEST_P(Rejected, GivesClearError)
{
  const BadInput &b = GetParam();
  LAMMPS *lmp = open_lammps();
  std::string deck = plate_commands(6, 6, 0.01, b.pair_extra, b.coeff) + b.extra;
  const std::string msg = error_of(lmp, deck);
  EXPECT_NE(msg.find(b.expect), std::string::npos) << "message was: " << msg;
  close_lammps(lmp);
}

static const std::string G = "2600 17e9 0.2 1e6 3e6 30";

INSTANTIATE_TEST_SUITE_P(
    Args, Rejected,
    ::testing::Values(
        BadInput{"h_zero", "h 0", "2600 17e9 0.2 1e6 3e6 30", "", "smoothing length must be > 0"},
        BadInput{"h_missing_value", "kernel", "2600 17e9 0.2 1e6 3e6 30", "", "keyword 'kernel' needs 1"},
        BadInput{"kernel", "kernel gauss", "2600 17e9 0.2 1e6 3e6 30", "", "expected cubic or wendland"},
        BadInput{"plane", "plane shell", "2600 17e9 0.2 1e6 3e6 30", "", "expected stress or strain"},
        BadInput{"visc_negative", "visc -1 0", "2600 17e9 0.2 1e6 3e6 30", "", "alpha and beta must be >= 0"},
        BadInput{"astress_eps", "astress 2 4", "2600 17e9 0.2 1e6 3e6 30", "", "allowed 0 <= epsilon <= 1"},
        BadInput{"astress_n", "astress 0.3 0", "2600 17e9 0.2 1e6 3e6 30", "", "exponent 0: must be > 0"},
        BadInput{"correct", "correct maybe", "2600 17e9 0.2 1e6 3e6 30", "", "expected yes, no or full"},
        BadInput{"failure", "failure 1", "2600 17e9 0.2 1e6 3e6 30", "", "expected yes, no or a criterion (mohr/coulomb, nonlocal, "},
        BadInput{"crackcut_word", "crackcut maybe", G.c_str(), "", "crackcut maybe: expected no, yes or a half extent"},
        BadInput{"crackcut_zero", "crackcut 0", G.c_str(), "", "0 < value <= 3"},
        BadInput{"crackcut_large", "crackcut 5", G.c_str(), "", "0 < value <= 3"},
        BadInput{"crackcut_missing", "crackcut", G.c_str(), "", "keyword 'crackcut' needs 1"},
        BadInput{"kic_negative", "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 KIc -1", "", "KIc = -1 must be > 0"},
        BadInput{"kic_missing_value", "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 KIc", "", "KIc needs a value"},
        BadInput{"kic_word", "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 KIc tough", "", "Expected floating point"},
        BadInput{"gf_zero", "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 Gf 0", "", "Gf = 0 must be > 0"},
        BadInput{"kic_and_gf", "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 KIc 3e5 Gf 5", "", "either KIc or Gf, once"},
        BadInput{"kic_twice", "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 KIc 3e5 KIc 4e5", "", "either KIc or Gf, once"},
        BadInput{"nonlocal_without_kic", "failure nonlocal", G.c_str(), "run 0\n", "failure nonlocal needs the fracture toughness of every type: add 'KIc value'"},
        BadInput{"nlshear_without_kic", "failure nonlocal/shear", G.c_str(), "run 0\n", "failure nonlocal/shear needs the fracture toughness of every type: add 'KIc value'"},
        BadInput{"nlshear_kic_negative", "failure nonlocal/shear", "2600 17e9 0.2 1e6 3e6 30 KIc -1", "", "KIc = -1 must be > 0"},
        BadInput{"nlshear_unknown_argument", "failure nonlocal/shear", "2600 17e9 0.2 1e6 3e6 30 KIc 3e5 broken", "", "unknown argument 'broken', allowed: KIc value, Gf value, prefailed"},
        BadInput{"nlshear_radius_beyond_box", "failure nonlocal/shear", "2600 17e9 0.2 1e6 3e6 30 KIc 1e6", "run 0\n", "exceeds the box size 0.06"},
        BadInput{"gmts_shear_without_kic", "failure nonlocal/gmts/shear", G.c_str(), "run 0\n", "failure nonlocal/gmts/shear needs the fracture toughness of every type: add 'KIc value'"},
        BadInput{"gmts_shear_kic_negative", "failure nonlocal/gmts/shear", "2600 17e9 0.2 1e6 3e6 30 KIc -1", "", "KIc = -1 must be > 0"},
        BadInput{"gmts_shear_kic_and_gf", "failure nonlocal/gmts/shear", "2600 17e9 0.2 1e6 3e6 30 KIc 3e5 Gf 5", "", "either KIc or Gf, once"},
        BadInput{"gmts_shear_unknown_argument", "failure nonlocal/gmts/shear", "2600 17e9 0.2 1e6 3e6 30 KIc 3e5 broken", "", "unknown argument 'broken', allowed: KIc value, Gf value, prefailed"},
        BadInput{"gmts_shear_radius_beyond_box", "failure nonlocal/gmts/shear", "2600 17e9 0.2 1e6 3e6 30 KIc 1e6", "run 0\n", "exceeds the box size 0.06"},
        BadInput{"gmts_shear_misspelt", "failure nonlocal/gmts/sheer", G.c_str(), "", "nonlocal/gmts/shear"},
        BadInput{"radius_beyond_box", "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 KIc 1e6", "run 0\n", "exceeds the box size 0.06; K_Ic/sigma_t is too large"},
        BadInput{"kic_with_mohr_coulomb", "", "2600 17e9 0.2 1e6 3e6 30 KIc 3e5", "run 0\n", "gives KIc, which failure mohr/coulomb does not use"},
        BadInput{"failgroup", "failgroup nogroup", "2600 17e9 0.2 1e6 3e6 30", "", "group 'nogroup' does not exist"},
        BadInput{"contact", "contact -1", "2600 17e9 0.2 1e6 3e6 30", "", "stiffness factor > 0"},
        BadInput{"cfl", "cfl 2", "2600 17e9 0.2 1e6 3e6 30", "", "allowed 0 < cfl <= 1"},
        BadInput{"dtcheck", "dtcheck sometimes", "2600 17e9 0.2 1e6 3e6 30", "", "expected error, warn or no"},
        BadInput{"fissure_file", "fissures /nonexistent/f.txt", "2600 17e9 0.2 1e6 3e6 30", "", "cannot open fissure file '/nonexistent/f.txt'"},
        BadInput{"unknown_keyword", "color red", "2600 17e9 0.2 1e6 3e6 30", "", "keyword 'color'"},
        BadInput{"coeff_count", "", "2600 17e9 0.2 1e6 3e6", "", "expects at least 8 arguments, got 7"},
        BadInput{"rho", "", "0 17e9 0.2 1e6 3e6 30", "", "rho0 = 0 must be > 0"},
        BadInput{"youngs", "", "2600 -17e9 0.2 1e6 3e6 30", "", "must be > 0"},
        BadInput{"nu_high", "", "2600 17e9 0.5 1e6 3e6 30", "", "nu = 0.5 must lie in (-1, 0.5)"},
        BadInput{"nu_low", "", "2600 17e9 -1 1e6 3e6 30", "", "must lie in (-1, 0.5)"},
        BadInput{"sigma_t", "", "2600 17e9 0.2 0 3e6 30", "", "sigma_t = 0 must be > 0"},
        BadInput{"cohesion", "", "2600 17e9 0.2 1e6 -3 30", "", "cohesion c = -3 must be > 0"},
        BadInput{"phi_negative", "", "2600 17e9 0.2 1e6 3e6 -1", "", "must lie in [0, 90)"},
        BadInput{"phi_90", "", "2600 17e9 0.2 1e6 3e6 90", "", "must lie in [0, 90)"},
        BadInput{"coeff_9th", "", "2600 17e9 0.2 1e6 3e6 30 broken", "", "unknown argument 'broken', allowed: prefailed"},
        BadInput{"coeff_9th_nonlocal", "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 KIc 3e5 broken", "", "unknown argument 'broken', allowed: KIc value, Gf value, prefailed"},
        BadInput{"coeff_of_other_criterion", "", G.c_str(), "pair_style sphfrac h 0.012 failure hoek/brown\nrun 0\n", "pair_coeff of type 1 was given the coefficients of failure mohr/coulomb (sigma_t c phi), failure hoek/brown needs m s sigma_ci"},
        BadInput{"kic_dropped_by_pair_style", "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 KIc 3e5", "pair_style sphfrac h 0.012\nrun 0\n", "pair_coeff of type 1 gives KIc, which failure mohr/coulomb does not use; select 'failure nonlocal'"},
        BadInput{"hb_count", "failure hoek/brown", "2600 17e9 0.2 10 1", "", "pair_coeff I J rho0 E nu m s sigma_ci [prefailed] (failure hoek/brown) expects at least 8 arguments, got 7"},
        BadInput{"hb_m", "failure hoek/brown", "2600 17e9 0.2 0 1 100e6", "", "m = 0 must be > 0"},
        BadInput{"hb_s_zero", "failure hoek/brown", "2600 17e9 0.2 10 0 100e6", "", "s = 0 must lie in (0, 1]"},
        BadInput{"hb_s_above_one", "failure hoek/brown", "2600 17e9 0.2 10 1.5 100e6", "", "s = 1.5 must lie in (0, 1]"},
        BadInput{"hb_sigma_ci", "failure hoek/brown", "2600 17e9 0.2 10 1 -5", "", "sigma_ci = -5 must be > 0"},
        BadInput{"hb_value", "failure hoek/brown", "2600 17e9 0.2 10 soft 100e6", "", "Expected floating point"},
        BadInput{"hb_kic", "failure hoek/brown", "2600 17e9 0.2 10 1 100e6 KIc 3e5", "", "gives KIc, which failure hoek/brown does not use; select 'failure nonlocal' or remove it"},
        BadInput{"coeff_value", "", "2600 abc 0.2 1e6 3e6 30", "", "Expected floating point"},
        BadInput{"coeff_cross", "", "2600 17e9 0.2 1e6 3e6 30", "pair_coeff 1 2 2600 17e9 0.2 1e6 3e6 30\n", "use I I"},
        BadInput{"ghost_velocity", "", "2600 17e9 0.2 1e6 3e6 30", "comm_modify vel no\nrun 0\n", "comm_modify vel yes"},
        BadInput{"timestep", "", "2600 17e9 0.2 1e6 3e6 30", "timestep 1e-5\nrun 0\n", "exceeds the stable estimate"},
        BadInput{"fix_few_args", "", "2600 17e9 0.2 1e6 3e6 30", "fix p top sphfrac/pull 0 1\n", "expected 'fix ID group"},
        BadInput{"fix_all_null", "", "2600 17e9 0.2 1e6 3e6 30", "fix p top sphfrac/pull NULL NULL NULL\n", "must be a number"},
        BadInput{"fix_vz_2d", "", "2600 17e9 0.2 1e6 3e6 30", "fix p top sphfrac/pull 0 1 1\n", "vz must be 0 or NULL"},
        BadInput{"fix_ramp", "", "2600 17e9 0.2 1e6 3e6 30", "fix p top sphfrac/pull 0 1 0 ramp -1\n", "ramp time must be >= 0"},
        BadInput{"fix_area", "", "2600 17e9 0.2 1e6 3e6 30", "fix p top sphfrac/pull 0 1 0 area 0\n", "must be > 0 or 'auto'"},
        BadInput{"fix_keyword", "", "2600 17e9 0.2 1e6 3e6 30", "fix p top sphfrac/pull 0 1 0 speed 3\n", "allowed ramp, area"},
        BadInput{"fix_oblique_auto", "", "2600 17e9 0.2 1e6 3e6 30", "fix p top sphfrac/pull 1 1 0\n", "give 'area A'"},
        BadInput{"fix_empty_group", "", "2600 17e9 0.2 1e6 3e6 30", "group none empty\nfix p none sphfrac/pull 0 1 0\n", "has no atoms"},
        BadInput{"fix_value", "", "2600 17e9 0.2 1e6 3e6 30", "fix p top sphfrac/pull 0 fast 0\n", "Expected floating point"},
        BadInput{"platen_few_args", "", G.c_str(), "fix p all sphfrac/platen 1e9\n", "expected 'fix ID group sphfrac/platen K plane"},
        BadInput{"platen_stiffness", "", G.c_str(), "fix p all sphfrac/platen 0 plane 0 0 0 0 1 0\n", "stiffness K = 0: must be > 0"},
        BadInput{"platen_stiffness_value", "", G.c_str(), "fix p all sphfrac/platen hard plane 0 0 0 0 1 0\n", "Expected floating point"},
        BadInput{"platen_shape", "", G.c_str(), "fix p all sphfrac/platen 1e9 sphere 0 0 0 1\n", "allowed plane, cylinder"},
        BadInput{"platen_plane_args", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1\n", "needs px py pz nx ny nz"},
        BadInput{"platen_normal_zero", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 0 0\n", "must not be zero"},
        BadInput{"platen_normal_z_2d", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1 1\n", "nz must be 0 for dimension 2"},
        BadInput{"platen_cyl_args", "", G.c_str(), "fix p all sphfrac/platen 1e9 cylinder 0 0 0\n", "needs cx cy cz R"},
        BadInput{"platen_cyl_radius", "", G.c_str(), "fix p all sphfrac/platen 1e9 cylinder 0 0 0 -1\n", "radius R = -1: must be > 0"},
        BadInput{"platen_move_args", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1 0 move 0 1\n", "move: needs vx vy vz"},
        BadInput{"platen_move_z_2d", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1 0 move 0 1 1\n", "vz must be 0 for dimension 2"},
        BadInput{"platen_ramp", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1 0 ramp -1\n", "ramp time must be >= 0"},
        BadInput{"platen_ramp_missing", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1 0 ramp\n", "ramp: needs a time value"},
        BadInput{"platen_offset", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1 0 offset -0.1\n", "offset -0.1: must be >= 0"},
        BadInput{"platen_offset_missing", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1 0 offset\n", "offset: needs a distance"},
        BadInput{"platen_damp", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1 0 damp 2\n", "allowed 0 <= zeta <= 1"},
        BadInput{"platen_damp_missing", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1 0 damp\n", "damp: needs a value"},
        BadInput{"platen_keyword", "", G.c_str(), "fix p all sphfrac/platen 1e9 plane 0 0 0 0 1 0 friction 0.3\n", "allowed move, ramp, offset, damp"},
        BadInput{"platen_empty_group", "", G.c_str(), "group none empty\nfix p none sphfrac/platen 1e9 plane 0 0 0 0 1 0\n", "has no atoms"},
        BadInput{"platen_unstable", "", G.c_str(), "fix nve all nve\nfix p all sphfrac/platen 1e14 plane 0 0 0 0 1 0\nrun 0\n", "unstable contact"},
        BadInput{"compute_args", "", "2600 17e9 0.2 1e6 3e6 30", "compute s all sphfrac/status 3\n", "takes no arguments"},
        BadInput{"compute_pair", "", "2600 17e9 0.2 1e6 3e6 30", "pair_style zero 0.1\npair_coeff * *\ncompute s all sphfrac/status\nrun 0\n", "requires pair_style sphfrac"}),
    [](const ::testing::TestParamInfo<BadInput> &info) { return std::string(info.param.name); });

TEST(Rejected3D, PlaneStrainIn3D)
{
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, "units si\ndimension 3\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n"
                                        "pair_style sphfrac h 0.1 plane strain\n");
  EXPECT_NE(msg.find("dimension 2 only"), std::string::npos) << msg;
  close_lammps(lmp);
}

TEST(Rejected3D, AtomStyleWithPerAtomMass)
{
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, "units si\ndimension 2\natom_style sphere\ncomm_modify vel yes\n"
                                        "region b block 0 1 0 1 -0.5 0.5\ncreate_box 1 b\ncreate_atoms 1 single 0.5 0.5 0\n"
                                        "pair_style sphfrac h 0.1\npair_coeff * * 2600 17e9 0.2 1e6 3e6 30\nrun 0\n");
  EXPECT_NE(msg.find("per-atom masses (rmass) are not supported"), std::string::npos) << msg;
  close_lammps(lmp);
}

// ---- newton on/off -----------------------------------------------------------------------

TEST(Newton, OnAndOffAgree)
{
  State st[2];
  for (int n = 0; n < 2; n++) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, std::string(n ? "newton on\n" : "newton off\n") + plate_commands(12, 16, 0.005) + PULL +
                          "run 300\n");
    st[n] = snapshot(lmp);
    close_lammps(lmp);
  }
  ASSERT_GT(max_abs(st[0].syy), 1e3);
  EXPECT_LT(max_abs_diff(st[0].y, st[1].y), 1e-12);
  EXPECT_LT(max_abs_diff(st[0].syy, st[1].syy), 1e-9 * max_abs(st[0].syy));
  EXPECT_LT(max_abs_diff(st[0].vy, st[1].vy), 1e-9 * max_abs(st[0].vy));
}

// ---- restart round trip --------------------------------------------------------------------

static std::string failing_plate()
{
  // weak plate that fails during the run, so failure records are part of the restart
  return plate_commands(12, 16, 0.005, "failgroup body", "2600 17e9 0.2 2e4 3e6 30") + PULL;
}

TEST(Restart, SplitRunMatchesUnsplitRun)
{
  const std::string file = tmp_path("split.restart");
  // one continuous run of 400 steps against 200 + write_restart / read_restart + 200
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, failing_plate() + "run 400\n");
  const State ref = snapshot(lmp);
  const double disp_ref = evaluate(lmp, "f_top[6]");
  close_lammps(lmp);

  lmp = open_lammps();
  run_commands(lmp, failing_plate() + "run 200\nwrite_restart " + file + "\n");
  close_lammps(lmp);

  lmp = open_lammps();
  run_commands(lmp, "read_restart " + file + "\n" + "comm_modify vel yes\nneighbor 0.0015 bin\n" + PULL + "run 200\n");
  const State got = snapshot(lmp);
  const double disp = evaluate(lmp, "f_top[6]");
  close_lammps(lmp);
  std::remove(file.c_str());

  expect_restart_continues(ref, got);
  EXPECT_LT(max_abs_diff(ref.rho, got.rho), 1e-12);
  EXPECT_LT(max_abs_diff(ref.vy, got.vy), 1e-12 * max_abs(ref.vy));
  EXPECT_NEAR(disp, disp_ref, 1e-15);
}

// the integer settings (kernel, plane, correct, failure, dtcheck) are stored as the values of the
// first release of format 2, so that files written before the settings became enums read; a value
// out of range is a damaged file, refused by name
TEST(Restart, IntegerSettingsKeepTheirStoredValues)
{
  const std::string file = tmp_path("int_settings.restart"), bad = tmp_path("int_settings_bad.restart");
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate_commands(8, 8, 0.01, "kernel wendland plane strain correct full dtcheck warn") +
                        "fix nve all nve\nrun 2\nwrite_restart " + file + "\n");
  close_lammps(lmp);
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  // the pair style's block: marker "SPHF", version, counts of doubles and ints, the doubles, 5 ints
  const size_t at = bytes.find("SPHF");
  ASSERT_NE(at, std::string::npos) << "no pair sphfrac settings in the restart file";
  int head[4], ivals[5];
  std::memcpy(head, bytes.data() + at, sizeof(head));
  ASSERT_GE(head[2], 10) << "fewer real settings than the format has ever had";
  const size_t iat = at + sizeof(head) + (size_t) head[2] * sizeof(double);
  ASSERT_LE(iat + sizeof(ivals), bytes.size());
  std::memcpy(ivals, bytes.data() + iat, sizeof(ivals));
  EXPECT_GE(head[1], 2);
  EXPECT_EQ(head[3], 5);
  const std::vector<int> got(ivals, ivals + 5), want = {1, 1, 2, 1, 1};    // wendland strain full yes warn
  EXPECT_EQ(got, want);
  // the same file with kernel 7
  const int seven = 7;
  std::memcpy(&bytes[iat], &seven, sizeof(int));
  std::ofstream(bad, std::ios::binary) << bytes;
  lmp = open_lammps();
  const std::string msg = error_of(lmp, "read_restart " + bad + "\n");
  close_lammps(lmp);
  std::remove(file.c_str());
  std::remove(bad.c_str());
  EXPECT_NE(msg.find("the restart file is damaged: its integer settings kernel 7, plane 1, correct 2, failure 1, "
                     "dtcheck 1 are not all in range"), std::string::npos) << msg;
}

// ---- failure hoek/brown: a criterion with coefficients of its own (m s sigma_ci) -------------

static std::string hoek_brown_plate()
{
  // weak intact rock (m = 10, s = 1, sigma_ci = 2 MPa: uniaxial tensile strength
  // sigma_ci (sqrt(m^2 + 4 s) - m)/2 = 19.8 kPa, as the weak plate of the Restart tests) that fails
  // during the pull
  return plate_commands(12, 16, 0.005, "failgroup body failure hoek/brown", "2600 17e9 0.2 10 1 2e6") + PULL;
}

TEST(HoekBrown, PlateFailsAndRestartResumesExactly)
{
  const std::string file = tmp_path("hoek_brown.restart");
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, hoek_brown_plate() + "run 400\n");
  const State ref = snapshot(lmp);
  close_lammps(lmp);

  lmp = open_lammps();
  run_commands(lmp, hoek_brown_plate() + "run 200\nwrite_restart " + file + "\n");
  close_lammps(lmp);
  // the restart file holds the criterion and its coefficients: no pair_style or pair_coeff here
  lmp = open_lammps();
  run_commands(lmp, "read_restart " + file + "\n" + "comm_modify vel yes\nneighbor 0.0015 bin\n" + PULL + "run 200\n");
  const State got = snapshot(lmp);
  close_lammps(lmp);
  std::remove(file.c_str());

  int nfailed = 0, intact = 0;
  for (double m : ref.mode) {
    nfailed += (m >= 3);
    intact += (m == 1);
  }
  EXPECT_GT(nfailed, 0) << "the reference run should contain failures";
  EXPECT_GT(intact, 0);
  EXPECT_EQ(ref.mode, got.mode);
  // as Restart.SplitRunMatchesUnsplitRun: the resumed run sums in another neighbour order
  EXPECT_LT(max_abs_diff(ref.y, got.y), 1e-15);
  EXPECT_LT(max_abs_diff(ref.syy, got.syy), 1e-12 * max_abs(ref.syy));
}

// failure nonlocal/gmts on the weak plate (sigma_t 20 kPa, K_Ic such that R_w = 3 spacings):
// it fails during the pull, a split run through a restart file (which records the criterion)
// resumes it exactly, and a resume with another criterion is refused by the settings check
TEST(NonlocalGmts, PlateFailsAndRestartResumesExactly)
{
  const std::string plate =
      plate_commands(12, 16, 0.005, "failgroup body failure nonlocal/gmts", "2600 17e9 0.2 2e4 3e6 30 KIc 3456") + PULL;
  const std::string file = tmp_path("gmts.restart");
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate + "run 400\n");
  const State ref = snapshot(lmp);
  close_lammps(lmp);
  lmp = open_lammps();
  run_commands(lmp, plate + "run 200\nwrite_restart " + file + "\n");
  close_lammps(lmp);
  lmp = open_lammps();
  run_commands(lmp, "read_restart " + file + "\n" + "comm_modify vel yes\nneighbor 0.0015 bin\n" + PULL + "run 200\n");
  const State got = snapshot(lmp);
  close_lammps(lmp);
  lmp = open_lammps();
  const std::string msg = error_of(lmp, "read_restart " + file + "\npair_style sphfrac h 0.006 failgroup body failure nonlocal\n"
                                        "comm_modify vel yes\nneighbor 0.0015 bin\n" + PULL + "run 10\n");
  close_lammps(lmp);
  std::remove(file.c_str());
  expect_restart_continues(ref, got);
  EXPECT_NE(msg.find("nonlocal/gmts"), std::string::npos) << msg;
}

// failure nonlocal/shear on a compressed plate whose shear strength is low (c 0.3 MPa, tension
// off by sigma_t 1 GPa, K_Ic such that R = 3 spacings): it fails in shear only, and later than the
// local Mohr-Coulomb check of the same deck, which fails first at the stress concentration at the
// corners of the grips (a concentration over less than R is averaged out: the length scale); a
// split run through a restart file resumes it exactly
TEST(NonlocalShear, CompressedPlateFailsLaterAndRestartResumesExactly)
{
  const std::string kic = "KIc " + std::to_string(1e9 * std::sqrt(3 * 0.005 * M_PI / 1.1562));
  auto plate = [&](const std::string &failure, const std::string &coeff) {
    return plate_commands(12, 16, 0.005, "failgroup body " + failure, "2600 17e9 0.2 1e9 0.3e6 30 " + coeff) +
        compression_commands(0.1, 2e-4);
  };
  const std::string nls = plate("failure nonlocal/shear", kic);
  // the first step with failures, and how many fail in it
  auto first_failures = [](const std::string &deck, int &step) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, deck);
    int n = 0;
    for (step = 0; step < 1500 && n == 0;) {
      run_commands(lmp, "run 2\n");
      step += 2;
      n = (int) std::lround(evaluate(lmp, "c_st[3]") + evaluate(lmp, "c_st[4]"));
    }
    const double tensile = evaluate(lmp, "c_st[3]");
    close_lammps(lmp);
    EXPECT_EQ(tensile, 0.0);
    return n;
  };
  int step_nl = 0, step_loc = 0;
  const int n_nl = first_failures(nls, step_nl);
  const int n_loc = first_failures(plate("", ""), step_loc);
  printf("[ measured ] first failures: nonlocal/shear %d by step %d, mohr/coulomb %d by step %d\n", n_nl, step_nl,
         n_loc, step_loc);
  EXPECT_GT(n_nl, 0);
  EXPECT_GT(n_loc, 0);
  EXPECT_GT(step_nl, step_loc);

  const int total = step_nl + 100, split = step_nl - 20;
  State ref, got;
  run_split_at_restart(nls, total, split, "comm_modify vel yes\nneighbor 0.0015 bin\n" + compression_commands(0.1, 2e-4),
                       tmp_path("nlshear.restart"), [&](LAMMPS *lmp, int stage) {
                         if (stage == 0) ref = snapshot(lmp);
                         if (stage == 2) got = snapshot(lmp);
                       });
  int nshear = 0;
  for (double m : ref.mode) nshear += (m == 4);
  EXPECT_GT(nshear, n_nl) << "the reference run should go on failing after the split";
  EXPECT_EQ(ref.mode, got.mode);
  EXPECT_LT(max_abs_diff(ref.y, got.y), 1e-15);
  EXPECT_LT(max_abs_diff(ref.syy, got.syy), 1e-12 * max_abs(ref.syy));
}

// failure nonlocal/gmts/shear is its two pieces: with the shear strength out of reach (c 1 TPa)
// it fails as nonlocal/gmts on the pulled weak plate, bit for bit; with the tension out of reach
// (sigma_t 1 GPa) on the compressed plate of low cohesion it fails in shear as nonlocal/shear (the
// same disc radius, weight and localisation: same first step and count); a split run through a
// restart file resumes it exactly
TEST(NonlocalGmtsShear, IsGmtsInTensionAndNonlocalShearInShear)
{
  auto pulled = [](const std::string &failure) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, plate_commands(12, 16, 0.005, "failgroup body failure " + failure, "2600 17e9 0.2 2e4 1e12 30 KIc 3456") +
                     PULL + "run 400\n");
    const State st = snapshot(lmp);
    close_lammps(lmp);
    return st;
  };
  const State g = pulled("nonlocal/gmts"), gs = pulled("nonlocal/gmts/shear");
  EXPECT_GT(count_failed(g.mode), 0);
  EXPECT_EQ(g.mode, gs.mode);
  EXPECT_EQ(g.y, gs.y);
  EXPECT_EQ(g.syy, gs.syy);

  const std::string kic = "KIc " + std::to_string(1e9 * std::sqrt(3 * 0.005 * M_PI / 1.1562));
  auto plate = [&](const std::string &failure) {
    return plate_commands(12, 16, 0.005, "failgroup body failure " + failure, "2600 17e9 0.2 1e9 0.3e6 30 " + kic) +
        compression_commands(0.1, 2e-4);
  };
  auto first_failures = [](const std::string &deck, int &step, int &tensile) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, deck);
    int n = 0;
    for (step = 0; step < 1500 && n == 0;) {
      run_commands(lmp, "run 2\n");
      step += 2;
      n = (int) std::lround(evaluate(lmp, "c_st[3]") + evaluate(lmp, "c_st[4]"));
    }
    tensile = (int) std::lround(evaluate(lmp, "c_st[3]"));
    close_lammps(lmp);
    return n;
  };
  int step_s = 0, step_gs = 0, t_s = 0, t_gs = 0;
  const int n_s = first_failures(plate("nonlocal/shear"), step_s, t_s);
  const int n_gs = first_failures(plate("nonlocal/gmts/shear"), step_gs, t_gs);
  printf("[ measured ] first shear failures: nonlocal/shear %d by step %d, nonlocal/gmts/shear %d by step %d\n", n_s,
         step_s, n_gs, step_gs);
  EXPECT_GT(n_gs, 0);
  EXPECT_EQ(t_gs, 0);
  EXPECT_EQ(step_gs, step_s);
  EXPECT_EQ(n_gs, n_s);

  const int total = step_gs + 100, split = step_gs - 20;
  State ref, got;
  run_split_at_restart(plate("nonlocal/gmts/shear"), total, split,
                       "comm_modify vel yes\nneighbor 0.0015 bin\n" + compression_commands(0.1, 2e-4),
                       tmp_path("gmtsshear.restart"), [&](LAMMPS *lmp, int stage) {
                         if (stage == 0) ref = snapshot(lmp);
                         if (stage == 2) got = snapshot(lmp);
                       });
  expect_restart_continues(ref, got);
}

// a 2D-only failure model in a 3D box: refused, saying so
static void expect_2d_only_failure_rejected_in_3d(const std::string &model)
{
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, "units si\ndimension 3\nboundary f f f\natom_style atomic\natom_modify map array\ncomm_modify vel yes\n"
                                        "region b block 0 0.1 0 0.1 0 0.1\ncreate_box 1 b\n"
                                        "create_atoms 1 single 0.05 0.05 0.05\nmass 1 1.0\n"
                                        "pair_style sphfrac h 0.01 failure " + model + "\n"
                                        "pair_coeff * * 2600 17e9 0.2 1e6 3e6 30 KIc 1e4\nrun 0\n");
  EXPECT_NE(msg.find("2D only"), std::string::npos) << msg;
  close_lammps(lmp);
}

TEST(Rejected3D, GmtsShearIn3D)
{
  expect_2d_only_failure_rejected_in_3d("nonlocal/gmts/shear");
}

TEST(Rejected3D, GmtsIn3D)
{
  expect_2d_only_failure_rejected_in_3d("nonlocal/gmts");
}

TEST(HoekBrown, StrongerRockFailsLater)
{
  // the same pull, sigma_ci ten times larger: fewer failures (the criterion's coefficients are
  // used; sigma_ci = 200 MPa: tensile strength 2 MPa)
  auto failed = [](const char *coeff) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, plate_commands(12, 16, 0.005, "failgroup body failure hoek/brown", coeff) + PULL + "run 400\n");
    const int n = count_failed(gather(lmp, "mode"));
    close_lammps(lmp);
    return n;
  };
  const int weak = failed("2600 17e9 0.2 10 1 2e6"), strong = failed("2600 17e9 0.2 10 1 200e6");
  printf("[ measured ] hoek/brown plate after 400 steps: %d failed (sigma_ci 2 MPa), %d (200 MPa)\n", weak, strong);
  EXPECT_GT(weak, strong);
}

TEST(Prefailed, TypeNeedsNoToughness)
{
  // failure nonlocal: only the types that can fail need KIc (a prefailed type never fails)
  auto deck = [](const char *word) {
    return plate_commands(20, 24, 0.005, "failure nonlocal failgroup body", "2600 17e9 0.2 1e6 3e6 30 KIc 0.1e6",
                          "region notch block INF 6 12 13 INF INF\nset region notch type 2\n") +
        "pair_coeff 2 2 2600 17e9 0.2 1e6 3e6 30 " + word + "\n" + PULL + "run 10\n";
  };
  LAMMPS *lmp = open_lammps();
  EXPECT_EQ(error_of(lmp, deck("prefailed")), "");
  const std::vector<double> mode = gather(lmp, "mode");
  const int fissure = (int) std::count(mode.begin(), mode.end(), 2.0);
  close_lammps(lmp);
  EXPECT_EQ(fissure, 6);    // the notch
  // the same type without prefailed can fail, and needs a toughness
  lmp = open_lammps();
  EXPECT_NE(error_of(lmp, deck("")).find("add 'KIc value' (or 'Gf value') to pair_coeff of type 2"), std::string::npos);
  close_lammps(lmp);
}

TEST(Restart, WriteDataKeepsKappa)
{
  const std::string file = tmp_path("kappa.data");
  LAMMPS *lmp = open_lammps();
  // kappa 1 = intact (a kappa never set is refused: no intact particle)
  run_commands(lmp, "fix kappa all property/atom i_kappa ghost yes\n" +
                        plate_commands(12, 16, 0.005, "failgroup body", "2600 17e9 0.2 2e4 3e6 30",
                                       "set group all i_kappa 1\n") + PULL + "run 400\n" +
                        "write_data " + file + "\n");
  const auto mode = gather(lmp, "mode");
  close_lammps(lmp);
  int nfailed = 0;
  for (double m : mode) nfailed += (m != 1);
  ASSERT_GT(nfailed, 0);
  ASSERT_LT(nfailed, (int) mode.size()) << "some particles must stay intact";

  lmp = open_lammps();
  run_commands(lmp, "units si\ndimension 2\nboundary f f p\natom_style atomic\natom_modify map array\n"
                    "comm_modify vel yes\nfix kappa all property/atom i_kappa ghost yes\n"
                    "read_data " + file + " fix kappa NULL kappa\n" +
                    "pair_style sphfrac h 0.006\npair_coeff * * 2600 17e9 0.2 1e6 3e6 30\nrun 0\n");
  const auto kappa = gather(lmp, "kappa");
  const auto mode2 = gather(lmp, "mode");
  close_lammps(lmp);
  std::remove(file.c_str());
  for (size_t i = 0; i < mode.size(); i++) {
    EXPECT_EQ(kappa[i], mode[i] == 1 ? 1.0 : 0.0) << "atom " << i + 1;
    EXPECT_EQ(mode2[i], mode[i] == 1 ? 1.0 : 2.0) << "atom " << i + 1;
  }
}


// the example deck, resumed from a restart file, continues the stress-strain curve exactly
static std::vector<std::string> read_lines(const std::string &file)
{
  std::ifstream in(file);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

TEST(Restart, ExampleDeckResumesExactly)
{
  const std::string dir = tmp_path("resume");
  ASSERT_EQ(system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  const std::vector<std::string> common = {"nx", "30", "dumpevery", "0", "every", "50", "thermoevery", "100000"};
  run_example_deck(dir, common);
  const auto full = read_lines(dir + "/stress_strain.csv");
  auto first = common;
  first.insert(first.end(), {"restartevery", "400", "maxstrain", "1.5e-5"});
  run_example_deck(dir, first);
  auto resume = common;
  resume.insert(resume.end(), {"resume", "restart.tension.400"});
  run_example_deck(dir, resume);
  const auto split = read_lines(dir + "/stress_strain.csv");
  ASSERT_EQ(system(("rm -rf " + dir).c_str()), 0);
  ASSERT_GT(full.size(), 10u);
  // resumed rows are appended from the restart step on: the last row of each step must match
  std::map<std::string, std::string> last;
  for (size_t k = 1; k < split.size(); k++) last[split[k].substr(0, split[k].find(','))] = split[k];
  int compared = 0, failed_rows = 0;
  for (size_t k = 1; k < full.size(); k++) {
    const std::string step = full[k].substr(0, full[k].find(','));
    ASSERT_TRUE(last.count(step)) << "step " << step << " missing in the resumed run";
    EXPECT_EQ(last[step], full[k]);
    compared++;
    failed_rows += (full[k].find(",0,0,0,") == std::string::npos);
  }
  EXPECT_GT(failed_rows, 0) << "the run should reach failure";
  printf("[ measured ] resumed example deck: %d CSV rows identical to the unsplit run (%d after failure began)\n",
         compared, failed_rows);
}


// ---- compression-only contact of failed particles ----------------------------------------

TEST(Contact, FailedParticleCannotPassThrough)
{
  // an intact and a pre-failed particle fly at each other: without contact they pass through,
  // with contact they bounce off at about the initial spacing
  double closest[2];
  for (int on = 0; on < 2; on++) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, std::string("units si\ndimension 2\nboundary f f p\natom_style atomic\natom_modify map array\n"
                                  "comm_modify vel yes\nregion box block 0 0.1 0 0.1 -0.005 0.005\ncreate_box 2 box\n"
                                  "create_atoms 1 single 0.03 0.05 0\ncreate_atoms 2 single 0.05 0.05 0\n"
                                  "mass * 0.26\n") +
                          "pair_style sphfrac h 0.012 contact " + (on ? "0.5" : "no") + "\n"
                          "pair_coeff 1 1 2600 17e9 0.2 1e6 3e6 30\npair_coeff 2 2 2600 17e9 0.2 1e6 3e6 30 prefailed\n"
                          "neighbor 0.003 bin\ntimestep 1e-7\nfix nve all nve\n"
                          "velocity all set 0 0 0\n"
                          "group a id 1\ngroup b id 2\nvelocity a set 20 0 0\nvelocity b set -20 0 0\n");
    closest[on] = 1.0;
    for (int k = 0; k < 100; k++) {
      run_commands(lmp, "run 100\n");
      const auto x = gather(lmp, "x0");
      closest[on] = std::min(closest[on], std::fabs(x[1] - x[0]));
    }
    const auto mode = gather(lmp, "mode");
    EXPECT_EQ(mode[0], 1.0);
    EXPECT_EQ(mode[1], 2.0);
    close_lammps(lmp);
  }
  printf("[ measured ] closest approach of an intact and a failed particle (spacing 0.01 m): %.4g m without "
         "contact, %.4g m with\n", closest[0], closest[1]);
  EXPECT_LT(closest[0], 0.001);
  EXPECT_GT(closest[1], 0.008);
}


// ---- fissure segments cut pairs ------------------------------------------------------------

TEST(Fissures, SegmentAcrossThePlateCarriesNoLoad)
{
  // a fissure across the whole width at mid-height: the halves no longer interact, the grips feel
  // no load; a fissure along the load direction barely changes it
  const std::string across = tmp_path("across.fissures"), along = tmp_path("along.fissures");
  {
    std::ofstream f(across);
    f << "# x1 y1 x2 y2\n-0.01 0.04 0.07 0.04\n";
    std::ofstream g(along);
    g << "0.03 0.01 0.03 0.07   # along y, inside the plate\n";
  }
  double stress[3];
  const std::string files[3] = {"", across, along};
  for (int k = 0; k < 3; k++) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, plate_commands(12, 16, 0.005, "failure no" + (files[k].empty() ? "" : " fissures " + files[k])) +
                          PULL + "variable s equal 0.5*(f_top[5]+f_bot[5])\nthermo_style custom step v_s\nrun 300\n");
    stress[k] = evaluate(lmp, "v_s");
    close_lammps(lmp);
  }
  std::remove(across.c_str());
  std::remove(along.c_str());
  printf("[ measured ] grip stress after 300 steps: intact %.4g Pa, cut across %.4g Pa, cut along %.4g Pa\n",
         stress[0], stress[1], stress[2]);
  EXPECT_GT(stress[0], 1e4);
  EXPECT_LT(std::fabs(stress[1]), 0.05 * stress[0]);    // what is left is the ringing of the free halves
  EXPECT_GT(stress[2], 0.7 * stress[0]);
}

TEST(Fissures, BadFissureFileLine)
{
  const std::string file = tmp_path("bad.fissures");
  {
    std::ofstream f(file);
    f << "0 0 1\n";
  }
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_commands(6, 6, 0.01, "fissures " + file));
  close_lammps(lmp);
  std::remove(file.c_str());
  EXPECT_NE(msg.find("line 1: expected 4 numbers"), std::string::npos) << msg;
}

// ---- fix sphfrac/platen -----------------------------------------------------------------------

// a 12 x 16 plate (dx 5 mm) between a fixed bottom platen and a top platen moving at vtop (m/s);
// faces half a spacing beyond the outer rows, touching them at the start
static std::string platen_deck(double vtop, const std::string &extra = "")
{
  return plate_commands(12, 16, 0.005, "failure no") + "fix nve all nve\n"
         "fix top all sphfrac/platen 1.7e10 plane 0 0.08 0 0 -1 0 move 0 " + std::to_string(vtop) +
         " 0 ramp 2e-5 offset 0.0025 " + extra + "\n"
         "fix bot all sphfrac/platen 1.7e10 plane 0 0 0 0 1 0 offset 0.0025 " + extra + "\n"
         "thermo_style custom step f_top[4] f_bot[4] f_top[5] f_top[6] f_top[7] f_top[8]\n";
}

TEST(Platen, PushesByContactAndLetsGo)
{
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, platen_deck(-0.1) + "run 400\n");
  const double load = evaluate(lmp, "f_top[4]"), bot = evaluate(lmp, "f_bot[4]");
  const double fy = evaluate(lmp, "f_top[2]");
  const double travel = evaluate(lmp, "f_top[5]"), ncontact = evaluate(lmp, "f_top[7]");
  const double width = evaluate(lmp, "f_top[8]");
  const auto f = gather(lmp, "f1");
  close_lammps(lmp);
  printf("[ measured ] platen after 400 steps: load %.4g N/m (bottom %.4g), travel %.4g m, %g atoms in contact, "
         "contact width %.4g m\n", load, bot, travel, ncontact, width);
  EXPECT_GT(load, 1e3);
  EXPECT_NEAR(fy, -load, 1e-9 * load);    // the top platen pushes down
  EXPECT_EQ(ncontact, 12.0);              // the whole top row
  EXPECT_NEAR(width, 11 * 0.005, 1e-3 * 0.055);    // the top row, spread a little by Poisson's ratio
  // ramp 2e-5 s then 0.1 m/s: travel = v (t - ramp/2) to within one step of the discrete ramp
  const double dt = 0.25 * 1.2 * 0.005 / 2661.0, t = 400 * dt;
  EXPECT_NEAR(travel, 0.1 * (t - 1e-5), 0.1 * dt);
  EXPECT_GT(bot, 0.0);
  double fmax = 0;
  for (double v : f) fmax = std::max(fmax, std::fabs(v));
  EXPECT_GT(fmax, 0.0);
}

TEST(Platen, SeparatesWhenPulledBack)
{
  // compress, then move the top platen up faster than the plate can follow: the load drops to 0
  // and never becomes a pull
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, platen_deck(-0.1) + "run 300\n");
  const double loaded = evaluate(lmp, "f_top[4]");
  const double ytop = 0.08 - evaluate(lmp, "f_top[5]");
  run_commands(lmp, "unfix top\nfix top all sphfrac/platen 1.7e10 plane 0 " + std::to_string(ytop) +
                        " 0 0 -1 0 move 0 5 0 offset 0.0025\n"
                        "thermo_style custom step f_top[4] f_bot[4]\n");
  double minload = 1e300, last = 0;
  for (int k = 0; k < 20; k++) {
    run_commands(lmp, "run 20\n");
    last = evaluate(lmp, "f_top[4]");
    minload = std::min(minload, last);
  }
  close_lammps(lmp);
  printf("[ measured ] platen pulled back: load %.4g N/m -> %.4g N/m (smallest %.4g)\n", loaded, last, minload);
  EXPECT_GT(loaded, 1e3);
  EXPECT_EQ(last, 0.0);
  EXPECT_GE(minload, 0.0);
}

TEST(Platen, RollerPushesAlongItsNormal)
{
  // a roller of radius 10 mm above the middle of the plate, moving down
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate_commands(12, 16, 0.005, "failure no") + "fix nve all nve\n"
                    "fix bot all sphfrac/platen 1.7e10 plane 0 0 0 0 1 0 offset 0.0025\n"
                    "fix roll all sphfrac/platen 1.7e10 cylinder 0.0325 $(0.0775+0.0125) 0 0.01 move 0 -0.1 0 ramp 2e-5 offset 0.0025\n"
                    "thermo_style custom step f_roll[1] f_roll[2] f_roll[4] f_roll[7]\nrun 300\n");
  const double fx = evaluate(lmp, "f_roll[1]"), fy = evaluate(lmp, "f_roll[2]"), load = evaluate(lmp, "f_roll[4]");
  const double n = evaluate(lmp, "f_roll[7]");
  close_lammps(lmp);
  printf("[ measured ] roller: force (%.4g, %.4g) N/m, load %.4g, %g atoms in contact\n", fx, fy, load, n);
  EXPECT_GT(load, 100.0);
  EXPECT_NEAR(load, std::hypot(fx, fy), 1e-9 * load);
  EXPECT_LT(fy, 0.0);
  EXPECT_LT(std::fabs(fx), 0.05 * load);    // above the middle column: pushes straight down
  EXPECT_GE(n, 1.0);
}

TEST(Platen, ThreeDimensionalBlock)
{
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, "units si\ndimension 3\nboundary f f f\natom_style atomic\natom_modify map array\ncomm_modify vel yes\n"
                    "lattice sc 0.01 origin 0.5 0.5 0.5\nregion box block 0 6 0 8 0 6\ncreate_box 1 box\ncreate_atoms 1 box\n"
                    "mass 1 0.0026\npair_style sphfrac h 0.012 failure no\npair_coeff * * 2600 17e9 0.2 1e6 3e6 30\n"
                    "neighbor 0.003 bin\ntimestep 1e-6\nfix nve all nve\n"
                    "fix top all sphfrac/platen 1.7e8 plane 0 0.08 0 0 -1 0 move 0 -0.1 0 ramp 2e-5 offset 0.005\n"
                    "fix bot all sphfrac/platen 1.7e8 plane 0 0 0 0 1 0 offset 0.005\n"
                    "thermo_style custom step f_top[4] f_bot[4] f_top[7]\nrun 200\n");
  const double load = evaluate(lmp, "f_top[4]"), n = evaluate(lmp, "f_top[7]");
  close_lammps(lmp);
  printf("[ measured ] 3D block: top platen load %.4g N, %g atoms in contact\n", load, n);
  EXPECT_GT(load, 100.0);
  EXPECT_EQ(n, 36.0);
}

TEST(Platen, SplitRunMatchesUnsplitRun)
{
  const std::string file = tmp_path("platen.restart");
  const std::string fixes = "fix nve all nve\n"
                            "fix top all sphfrac/platen 1.7e10 plane 0 0.08 0 0 -1 0 move 0 -0.1 0 ramp 2e-5 offset 0.0025\n"
                            "fix bot all sphfrac/platen 1.7e10 plane 0 0 0 0 1 0 offset 0.0025\n";
  // weak in shear, so that the plate fails under the platens during the run
  const std::string deck = plate_commands(12, 16, 0.005, "failgroup body", "2600 17e9 0.2 2e5 2e5 30") + fixes;
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, deck + "run 400\n");
  const State ref = snapshot(lmp);
  const double travel_ref = evaluate(lmp, "f_top[5]"), peak_ref = evaluate(lmp, "f_top[6]");
  close_lammps(lmp);
  lmp = open_lammps();
  run_commands(lmp, deck + "run 200\nwrite_restart " + file + "\n");
  close_lammps(lmp);
  lmp = open_lammps();
  run_commands(lmp, "read_restart " + file + "\ncomm_modify vel yes\nneighbor 0.0015 bin\n" + fixes + "run 200\n");
  const State got = snapshot(lmp);
  const double travel = evaluate(lmp, "f_top[5]"), peak = evaluate(lmp, "f_top[6]");
  close_lammps(lmp);
  std::remove(file.c_str());
  const int nfailed = expect_restart_continues(ref, got);
  printf("[ measured ] platen restart: %d failures in the reference run\n", nfailed);
  EXPECT_NEAR(travel, travel_ref, 1e-15);
  EXPECT_NEAR(peak, peak_ref, 1e-9 * peak_ref);
}

// ---- 1 vs 2 MPI ranks (run under mpirun -np 2) ---------------------------------------------

TEST(Mpi, PlatensOneAndTwoRanksAgree)
{
  State serial, par;
  double load_serial = 0, load = 0;
  const int me = run_on_one_and_all_ranks(platen_deck(-0.1) + "run 300\n", [&](LAMMPS *lmp, bool one) {
    (one ? serial : par) = snapshot(lmp);
    (one ? load_serial : load) = evaluate(lmp, "f_top[4]");
  });
  if (me == 0) {
    ASSERT_GT(load_serial, 1e3);
    EXPECT_NEAR(load, load_serial, 1e-9 * load_serial);
    EXPECT_LT(max_abs_diff(serial.y, par.y), 1e-12);
    EXPECT_LT(max_abs_diff(serial.syy, par.syy), 1e-8 * max_abs(serial.syy));
  }
}

// ---- 1 vs 2 MPI ranks (run under mpirun -np 2) ---------------------------------------------

TEST(Mpi, OneAndTwoRanksAgreeBeforeFailure)
{
  State serial, par;
  const int me = run_on_one_and_all_ranks(plate_commands(12, 16, 0.005) + PULL + "run 300\n",
                                          [&](LAMMPS *lmp, bool one) { (one ? serial : par) = snapshot(lmp); });
  if (me == 0) {
    ASSERT_GT(max_abs(serial.syy), 1e3);
    EXPECT_LT(max_abs_diff(serial.y, par.y), 1e-12);
    EXPECT_LT(max_abs_diff(serial.syy, par.syy), 1e-8 * max_abs(serial.syy));
  }
}
