// Reliability tests: no silent wrong results, no lost data, exact restarts.
// Each test reproduces one defect found by probing the released code.
#include "lmp_fixture.h"
#include "sphfrac_checks.h"

#include "input.h"
#include "lammps.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace sphfrac_test;
using LAMMPS_NS::LAMMPS;

namespace {

const std::string PULL = "fix nve all nve\n"
                         "fix top top sphfrac/pull 0 0.05 0 ramp 2e-5\n"
                         "fix bot bot sphfrac/pull 0 -0.05 0 ramp 2e-5\n";

std::vector<std::string> read_lines(const std::string &file)
{
  std::ifstream in(file);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

int rank()
{
  int me;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  return me;
}

// file system changes on rank 0 only, then all ranks go on (tests also run under mpirun)
void write_file(const std::string &file, const std::string &text)
{
  if (rank() == 0) {
    std::ofstream out(file);
    out << text;
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

void shell(const std::string &cmd)
{
  MPI_Barrier(MPI_COMM_WORLD);
  int rc = 0;
  if (rank() == 0) rc = system(cmd.c_str());
  MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (rc != 0) throw std::runtime_error("command failed: " + cmd);
}

std::string fresh_dir(const std::string &name)
{
  const std::string dir = tmp_path(name);
  shell("rm -rf " + dir + " && mkdir -p " + dir);
  return dir;
}

void remove_dir(const std::string &dir)
{
  shell("rm -rf " + dir);
}

}    // namespace

// ---- 1. restarts: simulated time, failure times and the CSV continue exactly ----------------

TEST(Resume, FailureTimesAndCsvContinueExactly)
{
  const std::string dir = fresh_dir("resume_exact");
  const std::vector<std::string> common = {"nx", "30", "dumpevery", "0", "every", "50", "thermoevery", "100000"};
  // unbroken run
  LAMMPS *lmp = run_example_deck(dir, common, false);
  const auto tfail_ref = gather(lmp, "tfail");
  const double time_ref = evaluate(lmp, "f_top[9]");
  close_lammps(lmp);
  const auto full = read_lines(dir + "/stress_strain.csv");
  // a run that writes restarts and goes on beyond the restart (stands for a run killed later)
  auto first = common;
  first.insert(first.end(), {"restartevery", "300", "maxstrain", "1.5e-5"});
  run_example_deck(dir, first);
  const auto part = read_lines(dir + "/stress_strain.csv");
  ASSERT_GT(part.size(), 3u);
  ASSERT_GT(std::stoi(part.back().substr(0, part.back().find(','))), 300) << "rows beyond the restart step";
  auto resume = common;
  resume.insert(resume.end(), {"resume", "restart.tension.300"});
  lmp = run_example_deck(dir, resume, false);
  const auto tfail = gather(lmp, "tfail");
  const double time = evaluate(lmp, "f_top[9]");
  close_lammps(lmp);
  const auto split = read_lines(dir + "/stress_strain.csv");
  remove_dir(dir);

  // failure times: the resumed run records the same times as the unbroken run
  int nfailed = 0, nwrong = 0;
  ASSERT_EQ(tfail.size(), tfail_ref.size());
  for (size_t i = 0; i < tfail.size(); i++) {
    nfailed += (tfail_ref[i] >= 0.0);
    if (tfail[i] != tfail_ref[i]) {
      if (nwrong == 0)
        printf("[ measured ] first wrong failure time: atom %zu %.6g s, unbroken run %.6g s\n", i + 1, tfail[i],
               tfail_ref[i]);
      nwrong++;
    }
  }
  EXPECT_GT(nfailed, 0) << "the run should reach failure";
  EXPECT_EQ(nwrong, 0) << "failure times differ from the unbroken run";
  EXPECT_EQ(time, time_ref);
  // the CSV of the resumed run equals the unbroken one row for row: no repeated rows, no comment line
  EXPECT_EQ(split.size(), full.size());
  int nbad = 0;
  for (size_t k = 0; k < std::min(split.size(), full.size()); k++)
    if (split[k] != full[k] && nbad++ == 0) EXPECT_EQ(split[k], full[k]) << "first differing line " << k + 1;
  printf("[ measured ] resumed deck: %d of %d failure times identical, %zu of %zu CSV lines identical\n", nfailed - nwrong,
         nfailed, full.size() - nbad, full.size());
}

TEST(Resume, MissingResumeFileIsAnErrorAndKeepsTheCsv)
{
  const std::string dir = fresh_dir("resume_missing");
  write_file(dir + "/stress_strain.csv", "step,time\n0,0\n100,1e-5\n");
  std::string msg;
  try {
    run_example_deck(dir, {"nx", "20", "resume", "restart.tension.typo"});
  } catch (std::runtime_error &e) {
    msg = e.what();
  }
  const auto csv = read_lines(dir + "/stress_strain.csv");
  remove_dir(dir);
  EXPECT_FALSE(msg.empty()) << "a resume file that does not exist must stop the deck";
  ASSERT_EQ(csv.size(), 3u) << "the CSV of the earlier run must not be touched";
  EXPECT_EQ(csv[2], "100,1e-5");
}

TEST(Resume, ClockContinuesAcrossTimestepChangeAndResetTimestep)
{
  // the failure time is the simulated time: it goes on across a changed timestep and reset_timestep
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate_commands(12, 16, 0.005, "failgroup body", "2600 17e9 0.2 2e6 3e7 30") + PULL +
                        "run 100\ntimestep 2e-7\nrun 50\nreset_timestep 0\nrun 200\n");
  const auto tfail = gather(lmp, "tfail");
  const double tlast = evaluate(lmp, "f_top[9]");
  close_lammps(lmp);
  const double dt0 = 0.25 * 1.2 * 0.005 / 2661.0;
  double tmin = 1e30, tmax = -1.0;
  for (double t : tfail)
    if (t >= 0.0) {
      tmin = std::min(tmin, t);
      tmax = std::max(tmax, t);
    }
  ASSERT_GT(tmax, 0.0) << "the plate should fail";
  EXPECT_NEAR(tlast, 100 * dt0 + 250 * 2e-7, 1e-12);
  EXPECT_LE(tmax, tlast * (1 + 1e-12));
  EXPECT_GT(tmin, 100 * dt0 + 50 * 2e-7) << "failures after reset_timestep must not restart the clock";
}

// fix sphfrac/print: rejected arguments
struct BadPrint {
  const char *name, *args, *expect;
};
class PrintRejected : public ::testing::TestWithParam<BadPrint> {};

TEST_P(PrintRejected, GivesClearError)
{
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_commands(6, 6, 0.01) + "fix p all sphfrac/print " + GetParam().args + "\n");
  close_lammps(lmp);
  EXPECT_NE(msg.find(GetParam().expect), std::string::npos) << "message was: " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Args, PrintRejected,
    ::testing::Values(BadPrint{"few", "10 out.csv", "expected 'fix ID group sphfrac/print"},
                      BadPrint{"interval", "0 out.csv \"$(step)\"", "N must be > 0"},
                      BadPrint{"resume", "10 out.csv \"$(step)\" resume maybe", "expected yes or no"},
                      BadPrint{"keyword", "10 out.csv \"$(step)\" screen yes", "allowed title, resume"},
                      BadPrint{"title", "10 out.csv \"$(step)\" title", "needs a text"},
                      BadPrint{"file", "10 /nonexistent/dir/out.csv \"$(step)\"", "cannot open /nonexistent/dir/out.csv"}),
    [](const ::testing::TestParamInfo<BadPrint> &info) { return std::string(info.param.name); });

TEST(Print, ResumeDropsRowsFromTheStartStepAndCutRows)
{
  const std::string file = tmp_path("print_resume.csv");
  // rows of an earlier run up to step 300 (the last one cut short), a stray comment line
  write_file(file, "step,t\n0,0\n100,1\n# comment\n200,2\n300,3");
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate_commands(6, 6, 0.01) + "reset_timestep 200\nfix nve all nve\n"
                    "fix p all sphfrac/print 100 " + file + " \"$(step),$(step/100)\" title \"step,t\" resume yes\n"
                    "run 200\n");
  close_lammps(lmp);
  const auto lines = read_lines(file);
  shell("rm -f " + file);
  const std::vector<std::string> expect = {"step,t", "0,0", "100,1", "200,2", "300,3", "400,4"};
  EXPECT_EQ(lines, expect);
}

// ---- 2, 6, 7. input the pair style cannot trust is refused ------------------------------

// a 6 x 6 plate as a data file with kappa (optionally without the Kappa section, or with bad values)
static std::string plate_data(const std::string &kappa_section)
{
  std::ostringstream d;
  d << "plate\n\n36 atoms\n1 atom types\n\n0 0.06 xlo xhi\n0 0.06 ylo yhi\n-0.005 0.005 zlo zhi\n\n"
    << "Masses\n\n1 0.26\n\nAtoms # atomic\n\n";
  for (int j = 0; j < 6; j++)
    for (int i = 0; i < 6; i++) d << j * 6 + i + 1 << " 1 " << 0.005 + 0.01 * i << " " << 0.005 + 0.01 * j << " 0\n";
  d << kappa_section;
  return d.str();
}

static std::string kappa_lines(int bad_id, int bad_value)
{
  std::ostringstream k;
  k << "\nKappa\n\n";
  for (int n = 1; n <= 36; n++) k << n << " " << (n == bad_id ? bad_value : 1) << "\n";
  return k.str();
}

static std::string read_plate(const std::string &file, bool with_kappa_keyword)
{
  return "units si\ndimension 2\nboundary f f p\natom_style atomic\natom_modify map array\ncomm_modify vel yes\n"
         "fix kappa all property/atom i_kappa ghost yes\nread_data " + file +
         (with_kappa_keyword ? " fix kappa NULL Kappa\n" : "\n") +
         "pair_style sphfrac h 0.012\npair_coeff * * 2600 17e9 0.2 1e6 3e6 30\nneighbor 0.003 bin\n"
         "timestep 1e-7\nfix nve all nve\nrun 0\n";
}

struct BadData {
  const char *name;
  const char *kappa;    // "none": no Kappa section, else "ID VALUE" of one bad line
  bool keyword;
  const char *expect;
};
class DataRejected : public ::testing::TestWithParam<BadData> {};

TEST_P(DataRejected, GivesClearError)
{
  const BadData &b = GetParam();
  const std::string file = tmp_path(std::string("bad_") + b.name + ".data");
  std::string section;
  if (std::string(b.kappa) != "none") {
    int id, val;
    sscanf(b.kappa, "%d %d", &id, &val);
    section = kappa_lines(id, val);
  }
  write_file(file, plate_data(section));
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, read_plate(file, b.keyword));
  close_lammps(lmp);
  shell("rm -f " + file);
  EXPECT_NE(msg.find(b.expect), std::string::npos) << "message was: " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Kappa, DataRejected,
    ::testing::Values(BadData{"no_kappa_section", "none", false, "no intact particle"},
                      BadData{"kappa_two", "7 2", true, "(atom 7: kappa = 2)"},
                      BadData{"kappa_negative", "12 -1", true, "(atom 12: kappa = -1)"}),
    [](const ::testing::TestParamInfo<BadData> &info) { return std::string(info.param.name); });

TEST(DataAccepted, KappaZeroAndOneAreFissureAndIntact)
{
  const std::string file = tmp_path("good.data");
  write_file(file, plate_data(kappa_lines(7, 0)));
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, read_plate(file, true));
  const auto mode = gather(lmp, "mode");
  close_lammps(lmp);
  shell("rm -f " + file);
  for (size_t i = 0; i < mode.size(); i++) EXPECT_EQ(mode[i], i == 6 ? 2.0 : 1.0) << "atom " << i + 1;
}

struct BadSetup {
  const char *name, *pair_extra, *coeff, *extra, *expect;
};
class SetupRejected : public ::testing::TestWithParam<BadSetup> {};

TEST_P(SetupRejected, GivesClearError)
{
  const BadSetup &b = GetParam();
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_commands(6, 6, 0.01, b.pair_extra, b.coeff) + b.extra);
  close_lammps(lmp);
  EXPECT_NE(msg.find(b.expect), std::string::npos) << "message was: " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Args, SetupRejected,
    ::testing::Values(
        BadSetup{"kappa_never_set", "", "2600 17e9 0.2 1e6 3e6 30",
                 "fix kappa all property/atom i_kappa ghost yes\nrun 0\n", "no intact particle"},
        BadSetup{"kappa_value", "", "2600 17e9 0.2 1e6 3e6 30",
                 "fix kappa all property/atom i_kappa ghost yes\nset group all i_kappa 1\nset atom 3 i_kappa 5\nrun 0\n",
                 "(atom 3: kappa = 5)"},
        BadSetup{"all_prefailed", "", "2600 17e9 0.2 1e6 3e6 30 prefailed", "run 0\n", "no intact particle"},
        BadSetup{"mass_vs_rho0", "", "260 17e9 0.2 1e6 3e6 30", "timestep 1e-8\nrun 0\n",
                 "either the mass is wrong (it should be about 0.026) or rho0 is (it should be about 2600"},
        BadSetup{"h_below_spacing", "h 0.004", "2600 17e9 0.2 1e6 3e6 30", "timestep 1e-8\nrun 0\n",
                 "h = 0.004 is too small: 36 of 36 intact particles have no neighbour"},
        BadSetup{"energycheck", "energycheck maybe", "2600 17e9 0.2 1e6 3e6 30", "", "energycheck value 'maybe'"}),
    [](const ::testing::TestParamInfo<BadSetup> &info) { return std::string(info.param.name); });

TEST(Fissures, NonFiniteCoordinatesAreRefused)
{
  const std::string file = tmp_path("nan.fissures");
  write_file(file, "0.01 0.01 0.05 0.05\n0 nan 0.03 0.03\n");
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_commands(6, 6, 0.01, "fissures " + file));
  close_lammps(lmp);
  shell("rm -f " + file);
  EXPECT_NE(msg.find("line 2: coordinates must be finite numbers"), std::string::npos) << msg;
}

TEST(Pull, TwoFixesOnOneGroupWarn)
{
  const std::string log = tmp_path("twopull.log");
  LAMMPS *lmp = open_lammps({"-log", log});
  run_commands(lmp, plate_commands(6, 8, 0.01) + "fix nve all nve\nfix a top sphfrac/pull 0 0.01 0\n"
                    "fix b top sphfrac/pull 0 0.02 0\nrun 0\n");
  close_lammps(lmp);
  std::string text;
  for (const auto &l : read_lines(log)) text += l + "\n";
  shell("rm -f " + log);
  EXPECT_NE(text.find("fix sphfrac/pull a and b act on the same group 'top'"), std::string::npos) << text;
}

// ---- 5. a numerical blow-up stops with its own message --------------------------------------

TEST(Blowup, SixTimesTheStableTimestepStopsAsInstability)
{
  // dtcheck warn lets the run start at 6x the stable time step; the energy check stops it
  const double dt_stable = 0.3 * 1.2 * 0.005 / 2661.0;
  std::ostringstream dt;
  dt << "timestep " << 6.0 * dt_stable << "\n";
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_commands(12, 16, 0.005, "dtcheck warn failgroup body") + PULL +
                                            dt.str() + "run 400\n");
  const double step = evaluate(lmp, "step");
  close_lammps(lmp);
  EXPECT_NE(msg.find("numerical instability at step"), std::string::npos) << msg;
  EXPECT_NE(msg.find("this is a blow-up, not material failure"), std::string::npos) << msg;
  printf("[ measured ] 6x stable dt: stopped at step %.0f: %s\n", step, msg.substr(0, msg.find(" (work")).c_str());
}

TEST(Blowup, StableRunsPassTheEnergyCheck)
{
  // the same plate at the stable time step runs to failure without tripping the check
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate_commands(12, 16, 0.005, "failgroup body", "2600 17e9 0.2 2e4 3e6 30") + PULL + "run 600\n");
  const auto mode = gather(lmp, "mode");
  close_lammps(lmp);
  int nfailed = 0;
  for (double m : mode) nfailed += (m >= 3);
  EXPECT_GT(nfailed, 0);
}

TEST(Checks, PureFunctions)
{
  using namespace SPHFRAC_NS;
  // uniaxial s^2/(2E), pure shear tau^2/(2G), hydrostatic 3 p^2 (1 - 2 nu) / (2E) = p^2/(2K)
  const double su[6] = {1e6, 0, 0, 0, 0, 0}, ss[6] = {0, 0, 0, 1e6, 0, 0}, sh[6] = {-1e6, -1e6, -1e6, 0, 0, 0};
  EXPECT_DOUBLE_EQ(strain_energy_density(su, 1e10, 0.2), 1e12 / 2e10);
  EXPECT_DOUBLE_EQ(strain_energy_density(ss, 1e10, 0.2), 1e12 / (2 * 1e10 / 2.4));
  EXPECT_DOUBLE_EQ(strain_energy_density(sh, 1e10, 0.2), 3e12 * 0.6 / 2e10);
  // a particle's energy terms: the same bits as the scalar expressions, on stresses, densities,
  // masses and moduli over many decades
  unsigned long long st = 88172645463325252ULL;
  auto rnd = [&]() {    // xorshift64, uniform in [0, 1)
    st ^= st << 13;
    st ^= st >> 7;
    st ^= st << 17;
    return (double) (st >> 11) * (1.0 / 9007199254740992.0);
  };
  for (int k = 0; k < 20000; k++) {
    double s[6], v[3];
    for (int q = 0; q < 6; q++) s[q] = (rnd() - 0.5) * std::pow(10.0, 2.0 + 8.0 * rnd());
    for (int q = 0; q < 3; q++) v[q] = (rnd() - 0.5) * std::pow(10.0, -4.0 + 5.0 * rnd());
    const double m = std::pow(10.0, -8.0 + 6.0 * rnd()), rho = 1000.0 + 3000.0 * rnd();
    const double E = std::pow(10.0, 8.0 + 4.0 * rnd()), nu = 0.45 * rnd();
    ASSERT_EQ(particle_elastic_energy(m, rho, s, E, nu), m / rho * strain_energy_density(s, E, nu)) << k;
    ASSERT_EQ(particle_kinetic_energy(m, v), 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])) << k;
  }
  EXPECT_FALSE(energy_blowup(1.99, 1.0));
  EXPECT_TRUE(energy_blowup(2.01, 1.0));
  EXPECT_TRUE(energy_blowup(std::nan(""), 1.0));
  EXPECT_DOUBLE_EQ(mass_ratio(0.26, 2600, 0.01, 2), 1.0);
  EXPECT_NEAR(mass_ratio(2.6e-3, 2600, 0.01, 3), 1.0, 1e-12);
  EXPECT_TRUE(mass_consistent(0.87));
  EXPECT_FALSE(mass_consistent(0.1));
  EXPECT_FALSE(mass_consistent(10.0));
  EXPECT_TRUE(kappa_valid(0));
  EXPECT_TRUE(kappa_valid(1));
  EXPECT_FALSE(kappa_valid(2));
  EXPECT_FALSE(kappa_valid(-1));
}

// ---- issue 24: loading fixes, resumed runs, set-up checks ---------------------------------

// a 12 x 16 plate (spacing 5 mm) between a bottom platen and `top` (platen commands at the top
// face, group all), for `steps` steps; returns the named values afterwards
static std::vector<double> platen_run(const std::string &top, const std::string &steps,
                                      const std::vector<std::string> &values)
{
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate_commands(12, 16, 0.005, "", "2600 17e9 0.2 1e9 3e9 30") +
                        "fix nve all nve\n"
                        "variable ytop equal $(bound(all,ymax)+0.0025)\n"
                        "variable ybot equal $(bound(all,ymin)-0.0025)\n" +
                        top + "fix b all sphfrac/platen 17e9 plane 0 ${ybot} 0 0 1 0 offset 0.0025\n" + steps);
  std::vector<double> out;
  for (const auto &v : values) out.push_back(evaluate(lmp, v));
  close_lammps(lmp);
  return out;
}

TEST(Platen, TwoOnOneFaceKeepTheEnergyBalance)
{
  // two platens of stiffness K/2 on the same face push as one of K; the work of each must be taken
  // with the complete force on its atoms (both platens' forces), not the partial force array at its
  // post_force (the first platen then saw the second one's force as missing and its work fell
  // below zero: "numerical instability at step 521")
  const std::string move = " plane 0 ${ytop} 0 0 -1 0 move 0 -0.05 0 ramp 2e-5 offset 0.0025\n";
  const auto one = platen_run("fix t1 all sphfrac/platen 17e9" + move, "run 1500\n", {"f_t1[10]", "f_t1[4]", "f_b[4]"});
  std::vector<double> two;
  std::string msg;
  try {
    // in two runs: the run boundary must not count a step twice
    two = platen_run("fix t1 all sphfrac/platen 8.5e9" + move + "fix t2 all sphfrac/platen 8.5e9" + move,
                     "run 700\nrun 800\n", {"f_t1[10]", "f_t2[10]", "f_t1[4]", "f_t2[4]", "f_b[4]"});
  } catch (std::runtime_error &e) {
    msg = e.what();
  }
  ASSERT_EQ(msg, "") << "two platens on one face must pass the energy check";
  printf("[ measured ] top load %.6g N (one platen) vs %.6g + %.6g N (two), bottom %.6g N; work %.8g J vs "
         "%.8g + %.8g J\n", one[1], two[2], two[3], two[4], one[0], two[0], two[1]);
  EXPECT_GT(one[1], 1e5) << "the platens must carry load";
  EXPECT_NEAR(two[2] + two[3], one[1], 1e-9 * one[1]);
  EXPECT_NEAR(two[0], two[1], 1e-12 * one[0]);
  EXPECT_NEAR(two[0] + two[1], one[0], 1e-7 * one[0]);
}

TEST(Platen, PushingAGripAddsTheWorkOfTheGripAlone)
{
  // a grip (sphfrac/pull, top rows) compresses the plate against a held bottom grip; a platen
  // pushes the top grip as well. The grip imposes the motion, so the plate evolves as without
  // the platen, and the work put in (platen + grips) must equal the grips' work without it: the
  // platen's force, which the grip absorbs, moves the held atoms at the grip's speed, no faster
  const std::string grips = "fix t top sphfrac/pull NULL -0.05 NULL ramp 2e-5\nfix g bot sphfrac/pull NULL 0 NULL\n";
  auto run = [&](bool platen) {
    LAMMPS *lmp = open_lammps();
    run_commands(lmp, plate_commands(12, 16, 0.005, "", "2600 17e9 0.2 1e9 3e9 30") + "fix nve all nve\n" +
                          (platen ? "fix p all sphfrac/platen 17e9 plane 0 $(bound(all,ymax)+0.0025) 0 0 -1 0 "
                                    "move 0 -0.1 0 ramp 2e-5 offset 0.0025\n"
                                  : "") +
                          grips + "run 2000\n");
    std::vector<double> out = {evaluate(lmp, "f_t[10]") + evaluate(lmp, "f_g[10]"), evaluate(lmp, "f_t[4]"),
                               platen ? evaluate(lmp, "f_p[10]") : 0.0, platen ? evaluate(lmp, "f_p[4]") : 0.0};
    close_lammps(lmp);
    return out;
  };
  const auto alone = run(false), both = run(true);
  printf("[ measured ] grip reaction %.8g N alone, %.8g N with the platen (platen load %.6g N); work %.8g J "
         "alone, %.8g (grips) + %.8g (platen) = %.8g J\n", alone[1], both[1], both[3], alone[0], both[0], both[2],
         both[0] + both[2]);
  ASSERT_GT(both[3], 10 * std::fabs(alone[1])) << "the platen must push the grip hard";
  EXPECT_NEAR(both[1] - both[3], alone[1], 1e-12 * both[3]) << "the grip absorbs the platen's force; the plate is unchanged";
  EXPECT_NEAR(both[0] + both[2], alone[0], 1e-4 * alone[0]);
}

// a platen that starts inside the specimen is refused at its first setup with where the face and
// the specimen surface are (it used to end in "reduce the timestep or increase artificial
// viscosity"); one that starts touching runs, and a restored one (a loaded contact) is not checked
// (Platen.SplitRunMatchesUnsplitRun in test_styles restarts with the contact loaded)
struct PlatenStart {
  const char *name, *fix;
  std::vector<const char *> expect;
};
class PlatenStartInside : public ::testing::TestWithParam<PlatenStart> {};

TEST_P(PlatenStartInside, IsRefusedWithTheOverlap)
{
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_commands(12, 16, 0.005) + "fix nve all nve\n" + GetParam().fix + "run 10\n");
  close_lammps(lmp);
  for (const char *e : GetParam().expect) EXPECT_NE(msg.find(e), std::string::npos) << "'" << e << "' not in: " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Overlap, PlatenStartInside,
    ::testing::Values(
        // top atoms at y = 0.0775, offset 0.0025: the face belongs at 0.08; at 0.07 the top two rows
        // are inside, the top one by 0.01
        PlatenStart{"plane", "fix top all sphfrac/platen 1.7e10 plane 0 0.07 0 0 -1 0 move 0 -0.1 0 offset 0.0025\n",
                    {"fix sphfrac/platen top: the platen face starts inside the specimen: 24 atom(s) of group 'all'",
                     "by 0.01 (allowed at the start: 2.5e-06)", "passes through (0, 0.07, 0) with the normal (0, -1, 0)",
                     "is 0.01 behind it, through (0, 0.08, 0)"}},
        // a roller of radius 0.01 with its axis 0.0075 above the top middle atom (0.0325, 0.0775)
        PlatenStart{"roller", "fix roll all sphfrac/platen 1.7e10 cylinder 0.0325 0.085 0 0.01 offset 0.0025\n",
                    {"fix sphfrac/platen roll: the roller starts inside the specimen:",
                     "the deepest (atom 187 at (0.0325, 0.0775, 0)) by 0.005",
                     "the specimen surface (nearest atom - offset) is 0.005 from it: use a radius <= 0.005"}}),
    [](const ::testing::TestParamInfo<PlatenStart> &info) { return std::string(info.param.name); });

TEST(Platen, StartingInTouchRuns)
{
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_commands(12, 16, 0.005) + "fix nve all nve\n"
                                   "fix top all sphfrac/platen 1.7e10 plane 0 0.08 0 0 -1 0 move 0 -0.1 0 offset 0.0025\n"
                                   "fix roll all sphfrac/platen 1.7e10 cylinder 0.0325 0.09 0 0.01 offset 0.0025\n"
                                   "run 10\n");
  close_lammps(lmp);
  EXPECT_EQ(msg, "");
}

TEST(Platen, ResumedLoadedContactIsNotRefused)
{
  // at the restart the top row is pressed into the contact distance by the load (F/K per atom,
  // here a soft K): the restored platen continues, its start is not checked again
  const std::string file = tmp_path("platen_loaded.restart");
  const std::string fixes = "fix nve all nve\n"
                            "fix top all sphfrac/platen 1.7e9 plane 0 0.08 0 0 -1 0 move 0 -0.1 0 ramp 2e-5 offset 0.0025\n"
                            "fix bot all sphfrac/platen 1.7e9 plane 0 0 0 0 1 0 offset 0.0025\n";
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate_commands(12, 16, 0.005, "failure no") + fixes + "run 600\nwrite_restart " + file + "\n");
  const double load = evaluate(lmp, "f_top[4]");
  close_lammps(lmp);
  lmp = open_lammps();
  const std::string msg = error_of(lmp, "read_restart " + file + "\nneighbor 0.0015 bin\n" + fixes + "run 10\n");
  close_lammps(lmp);
  std::remove(file.c_str());
  const double overlap = load / 12 / 1.7e9;    // the top row of 12 atoms
  printf("[ measured ] load at the restart %.4g N: about %.3g m into the contact distance per atom\n", load, overlap);
  EXPECT_GT(overlap, 2 * 1e-3 * 0.0025) << "the contact must be loaded beyond the start tolerance";
  EXPECT_EQ(msg, "");
}

// SPHFRAC_NEARLIST accepts on and off (like SPHFRAC_ISA, any other value is refused, not taken as on)
TEST(Environment, NearListValueIsChecked)
{
  const char *old = getenv("SPHFRAC_NEARLIST");
  const std::string saved = old ? old : "";
  std::string msg_bad, msg_on, msg_off;
  for (auto *val : {"bogus", "on", "off"}) {
    setenv("SPHFRAC_NEARLIST", val, 1);
    LAMMPS *lmp = open_lammps();
    const std::string msg = error_of(lmp, plate_commands(6, 6, 0.01) + "fix nve all nve\nrun 0\n");
    close_lammps(lmp);
    (std::string(val) == "bogus" ? msg_bad : (std::string(val) == "on" ? msg_on : msg_off)) = msg;
  }
  if (old) setenv("SPHFRAC_NEARLIST", saved.c_str(), 1);
  else unsetenv("SPHFRAC_NEARLIST");
  EXPECT_NE(msg_bad.find("environment variable SPHFRAC_NEARLIST = 'bogus' is not one of on, off"), std::string::npos)
      << msg_bad;
  EXPECT_EQ(msg_on, "");
  EXPECT_EQ(msg_off, "");
}

// failure nonlocal asks the toughness of the types that can fail only: a prefailed type (the notch)
// needs none (it was refused with "needs the fracture toughness of every type ... type 2")
TEST(Toughness, PrefailedTypeNeedsNoToughness)
{
  LAMMPS *lmp = open_lammps();
  const std::string deck =
      plate_commands(20, 24, 0.005, "failure nonlocal failgroup body", "2600 17e9 0.2 1e6 3e6 30 KIc 2e5",
                     "region notch block INF 6 12 13 INF INF\nset region notch type 2\n") +
      "pair_coeff 2 2 2600 17e9 0.2 1e6 3e6 30 prefailed\nfix nve all nve\n"
      "fix top top sphfrac/pull 0 0.01 0 ramp 1e-4\nfix bot bot sphfrac/pull 0 -0.01 0 ramp 1e-4\nrun 20\n";
  const std::string msg = error_of(lmp, deck);
  const int natoms = (int) (msg.empty() ? evaluate(lmp, "count(all)") : 0.0);
  const auto mode = msg.empty() ? gather(lmp, "mode") : std::vector<double>();
  close_lammps(lmp);
  ASSERT_EQ(msg, "");
  int n2 = 0;
  for (double m : mode) n2 += (m == 2.0);
  EXPECT_EQ(natoms, 480);
  EXPECT_EQ(n2, 6) << "the notch particles start as fissure particles";
  // a type that can fail still needs it
  lmp = open_lammps();
  const std::string msg2 =
      error_of(lmp, plate_commands(6, 6, 0.01, "failure nonlocal", "2600 17e9 0.2 1e6 3e6 30 KIc 2e5") +
                        "pair_coeff 2 2 2600 17e9 0.2 1e6 3e6 30\nrun 0\n");
  close_lammps(lmp);
  EXPECT_NE(msg2.find("needs the fracture toughness of every type: add 'KIc value' (or 'Gf value') to pair_coeff of "
                      "type 2 (only a 'prefailed' type, which cannot fail, needs none)"),
            std::string::npos)
      << msg2;
}

// a restart after heavy fragmentation resumes: the spacing check of the set-up (h against the
// spacing of the intact particles) is for a new specimen, not for a damaged one (it refused it with
// "h = 0.012 is too small: 9 of 9 intact particles have no neighbour within the support radius")
TEST(Resume, FragmentedStateResumes)
{
  const std::string file = tmp_path("fragmented.restart");
  LAMMPS *lmp = open_lammps();
  // an 8 x 8 plate run a few steps, then every particle but one in three along x and y failed
  // (mode 3): the 9 left intact are 3 spacings apart, beyond the support 2h = 2.4 spacings
  run_commands(lmp, plate_commands(8, 8, 0.01) + "fix nve all nve\nrun 5\n"
                    "variable keep atom \"(floor(x/0.01)%3==0)*(floor(y/0.01)%3==0)\"\n"
                    "variable m atom \"1+2*(1-v_keep)\"\nset group all i_mode v_m\nwrite_restart " + file + "\n");
  close_lammps(lmp);
  lmp = open_lammps();
  const std::string msg = error_of(lmp, "read_restart " + file + "\nneighbor 0.003 bin\nfix nve all nve\n"
                                        "compute st all sphfrac/status\nthermo_style custom step c_st[1] c_st[3]\nrun 10\n");
  const double intact = msg.empty() ? evaluate(lmp, "c_st[1]") : -1.0;
  const double failed = msg.empty() ? evaluate(lmp, "c_st[3]") : -1.0;
  close_lammps(lmp);
  std::remove(file.c_str());
  EXPECT_EQ(msg, "") << "a fragmented state must resume";
  EXPECT_EQ(intact, 9.0);
  EXPECT_EQ(failed, 55.0);
  // the same particles as a new specimen (no state yet) are still checked: h below the spacing
  lmp = open_lammps();
  const std::string msg2 = error_of(lmp, plate_commands(8, 8, 0.01, "", "2600 17e9 0.2 1e6 3e6 30") +
                                             "pair_style sphfrac h 0.004\nfix nve all nve\ntimestep 1e-8\nrun 0\n");
  close_lammps(lmp);
  EXPECT_NE(msg2.find("h = 0.004 is too small: 64 of 64 intact particles have no neighbour"), std::string::npos) << msg2;
}

// a resumed deck that changes a material or failure setting is refused by name, with the restart's
// value and the new one (it ran silently with the restart's values); the same settings resume
TEST(Resume, ChangedSettingsAreRefusedByName)
{
  const std::string dir = fresh_dir("resume_changed");
  const std::vector<std::string> common = {"nx", "20", "dumpevery", "0", "every", "50", "thermoevery", "100000"};
  auto first = common;
  first.insert(first.end(), {"restartevery", "100", "maxstrain", "2e-5"});
  run_example_deck(dir, first);
  auto changed = common;
  changed.insert(changed.end(), {"resume", "restart.tension.100", "KIc", "0.9e6", "crackcut", "yes", "sigt", "2e6"});
  std::string msg;
  try {
    run_example_deck(dir, changed);
  } catch (std::runtime_error &e) {
    msg = e.what();
  }
  auto same = common;
  same.insert(same.end(), {"resume", "restart.tension.100", "maxstrain", "3e-5"});
  std::string msg_same;
  try {
    run_example_deck(dir, same);
  } catch (std::runtime_error &e) {
    msg_same = e.what();
  }
  remove_dir(dir);
  for (const char *e : {"the settings after read_restart differ from those the restart file was written with",
                        "crackcut: no in the restart, 0.85 now", "failure criterion: mohr/coulomb in the restart, nonlocal now",
                        "sigma_t of type 1: 1000000 in the restart, 2000000 now", "KIc of type 1: none in the restart, 900000 now"})
    EXPECT_NE(msg.find(e), std::string::npos) << "'" << e << "' not in: " << msg;
  EXPECT_EQ(msg_same, "") << "the same settings must resume";
}

// every setting the restart keeps is compared: one changed at a time after read_restart is named;
// cfl and dtcheck (numerical controls of the time step check) may change and are logged
struct ResumeChange {
  const char *name, *pair, *coeff, *expect;    // pair, coeff: the lines after read_restart ("" = unchanged)
};
class ResumeChanged : public ::testing::TestWithParam<ResumeChange> {};

TEST_P(ResumeChanged, IsNamed)
{
  const ResumeChange &c = GetParam();
  const std::string name = c.name;
  const bool nonlocal = name.rfind("nl_", 0) == 0;
  const std::string fiss = tmp_path("changed.fissures"), fiss2 = tmp_path("changed2.fissures");
  write_file(fiss, "0.02 0.035 0.05 0.035\n");
  write_file(fiss2, "0.02 0.035 0.05 0.045\n");
  const std::string base_pair = std::string("pair_style sphfrac h 0.012 failgroup body") +
                                (nonlocal ? " failure nonlocal" : "") + " fissures " + fiss;
  const std::string base_coeff = std::string("pair_coeff * * 2600 17e9 0.2 1e6 3e6 30") + (nonlocal ? " KIc 2e5" : "");
  const std::string file = tmp_path("changed_" + name + ".restart");
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate_commands(8, 8, 0.01) + base_pair + "\n" + base_coeff + "\nfix nve all nve\nrun 5\n"
                    "write_restart " + file + "\n");
  close_lammps(lmp);
  std::string pair = std::string(c.pair).empty() ? base_pair : std::string(c.pair);
  if (name == "fissures_moved") pair = base_pair.substr(0, base_pair.find(" fissures ")) + " fissures " + fiss2;
  else if (!std::string(c.pair).empty() && name != "fissures_none") pair += " fissures " + fiss;
  const std::string coeff = std::string(c.coeff).empty() ? base_coeff : std::string(c.coeff);
  const std::string log = tmp_path("changed_" + name + ".log");
  lmp = open_lammps({"-log", log});
  const std::string msg =
      error_of(lmp, "read_restart " + file + "\nneighbor 0.003 bin\nfix nve all nve\n" + pair + "\n" + coeff + "\nrun 0\n");
  close_lammps(lmp);
  std::string text;
  for (const auto &l : read_lines(log)) text += l + "\n";
  shell("rm -f " + file + " " + fiss + " " + fiss2 + " " + log);
  const std::string expect = c.expect;
  if (expect.empty() || expect.rfind("applied: ", 0) == 0) {
    EXPECT_EQ(msg, "");
    if (!expect.empty()) EXPECT_NE(text.find(expect), std::string::npos) << "'" << expect << "' not in the log:\n" << text;
  } else {
    EXPECT_NE(msg.find("the settings after read_restart differ"), std::string::npos) << msg;
    EXPECT_NE(msg.find(expect), std::string::npos) << "'" << expect << "' not in: " << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Settings, ResumeChanged,
    ::testing::Values(
        ResumeChange{"same", "", "", ""},
        ResumeChange{"nl_same", "", "", ""},
        ResumeChange{"h", "pair_style sphfrac h 0.013 failgroup body", "", "h: 0.012 in the restart, 0.013 now"},
        ResumeChange{"kernel", "pair_style sphfrac h 0.012 failgroup body kernel wendland", "",
                     "kernel: cubic in the restart, wendland now"},
        ResumeChange{"plane", "pair_style sphfrac h 0.012 failgroup body plane strain", "",
                     "plane: stress in the restart, strain now"},
        ResumeChange{"visc", "pair_style sphfrac h 0.012 failgroup body visc 1 0.5", "",
                     "visc beta: 0 in the restart, 0.5 now"},
        ResumeChange{"astress", "pair_style sphfrac h 0.012 failgroup body astress 0.2 4", "",
                     "astress epsilon: 0.3 in the restart, 0.2 now"},
        ResumeChange{"correct", "pair_style sphfrac h 0.012 failgroup body correct full", "",
                     "correct: yes in the restart, full now"},
        ResumeChange{"failure", "pair_style sphfrac h 0.012 failgroup body failure no", "",
                     "failure: yes in the restart, no now"},
        ResumeChange{"crackcut", "pair_style sphfrac h 0.012 failgroup body crackcut 0.5", "",
                     "crackcut: no in the restart, 0.5 now"},
        ResumeChange{"failgroup", "pair_style sphfrac h 0.012 failgroup all", "", "failgroup: body in the restart, all now"},
        ResumeChange{"contact", "pair_style sphfrac h 0.012 failgroup body contact 0.5", "",
                     "contact: no in the restart, 0.5 now"},
        ResumeChange{"fissures_none", "pair_style sphfrac h 0.012 failgroup body", "",
                     "fissures: 1 segments in the restart, none now"},
        ResumeChange{"fissures_moved", "", "", "fissures: 1 segments in the restart, 1 segments now (different values)"},
        ResumeChange{"rho0", "", "pair_coeff * * 2500 17e9 0.2 1e6 3e6 30", "rho0 of type 1: 2600 in the restart, 2500 now"},
        ResumeChange{"E", "", "pair_coeff * * 2600 18e9 0.2 1e6 3e6 30", "E of type 1: 1.7e+10 in the restart, 1.8e+10 now"},
        ResumeChange{"nu", "", "pair_coeff * * 2600 17e9 0.25 1e6 3e6 30", "nu of type 1: 0.2 in the restart, 0.25 now"},
        ResumeChange{"sigt", "", "pair_coeff * * 2600 17e9 0.2 2e6 3e6 30",
                     "sigma_t of type 1: 1000000 in the restart, 2000000 now"},
        ResumeChange{"coh", "", "pair_coeff * * 2600 17e9 0.2 1e6 4e6 30", "c of type 1: 3000000 in the restart, 4000000 now"},
        ResumeChange{"phi", "", "pair_coeff * * 2600 17e9 0.2 1e6 3e6 35", "phi of type 1: 30 in the restart, 35 now"},
        ResumeChange{"prefailed", "", "pair_coeff 2 2 2600 17e9 0.2 1e6 3e6 30 prefailed",
                     "prefailed of type 2: no in the restart, yes now"},
        ResumeChange{"nl_kic", "", "pair_coeff * * 2600 17e9 0.2 1e6 3e6 30 KIc 3e5",
                     "KIc of type 1: 200000 in the restart, 300000 now"},
        ResumeChange{"nl_gf", "", "pair_coeff * * 2600 17e9 0.2 1e6 3e6 30 Gf 5", "Gf of type 1: none in the restart, 5 now"},
        ResumeChange{"nl_to_local", "pair_style sphfrac h 0.012 failgroup body", "pair_coeff * * 2600 17e9 0.2 1e6 3e6 30",
                     "failure criterion: nonlocal in the restart, mohr/coulomb now"},
        ResumeChange{"cfl", "pair_style sphfrac h 0.012 failgroup body cfl 0.25", "",
                     "applied: cfl: 0.3 in the restart, 0.25 now"},
        ResumeChange{"dtcheck", "pair_style sphfrac h 0.012 failgroup body dtcheck warn", "",
                     "applied: dtcheck: error in the restart, warn now"}),
    [](const ::testing::TestParamInfo<ResumeChange> &info) { return std::string(info.param.name); });
