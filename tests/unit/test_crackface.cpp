// Crack faces (sphfrac_crackface.h): the pure functions (contact in the cut frame, Coulomb cap,
// antisymmetry, dissipation, the face-area weights and pressure force against p times the area)
// and decks: closed cuts carry compression, friction carries shear, open faces change nothing,
// a pressurised fissure in a free plate keeps the total force zero, newton on/off, restart round
// trip, rejected input and (under mpirun -np 2) 1 vs 2 ranks.
#include "lmp_fixture.h"
#include "pair_decks.h"

#include "sphfrac_crackface.h"
#include "sphfrac_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

using namespace sphfrac_test;
using namespace SPHFRAC_NS;
using LAMMPS_NS::LAMMPS;

// ---- pure functions ----------------------------------------------------------------------

TEST(FaceContact, OpenPairCarriesNothingAndSlipFollows)
{
  const FaceLaw law = face_law(1.0, 17e9, 7e9, 0.005, 0.5, 1e5);
  const double n[3] = {0, 1, 0}, u[3] = {2e-6, 1e-7, 0}, s0[3] = {5e-7, 0, 0};
  double f[3], s1[3];
  EXPECT_EQ(face_contact(2, n, u, s0, 0.004, law, f, s1), FACE_OPEN);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(f[1], 0.0);
  EXPECT_EQ(s1[0], 2e-6);    // the tangential displacement: reclosing starts without shear
  EXPECT_EQ(s1[1], 0.0);
}

TEST(FaceContact, ClosedPairNormalForceIsPenaltyTimesArea)
{
  const FaceLaw law = face_law(2.0, 17e9, 7e9, 0.005, 0.0, 0.0);
  const double n[3] = {0.6, 0.8, 0}, a = 0.004;
  const double u[3] = {-1e-7 * 0.6, -1e-7 * 0.8, 0}, s0[3] = {0, 0, 0};
  double f[3], s1[3];
  EXPECT_EQ(face_contact(2, n, u, s0, a, law, f, s1), FACE_STICK);
  const double fn = 2.0 * 17e9 / 0.005 * a * 1e-7;
  EXPECT_NEAR(f[0], fn * 0.6, 1e-12 * fn);
  EXPECT_NEAR(f[1], fn * 0.8, 1e-12 * fn);
}

TEST(FaceContact, CoulombCapAndStick)
{
  const double mu = 0.5, coh = 2e5, a = 0.003;
  const FaceLaw law = face_law(1.0, 17e9, 7e9, 0.005, mu, coh);
  const double n[3] = {0, 1, 0};
  const double s0[3] = {0, 0, 0};
  double f[3], s1[3];
  // small tangential displacement: sticks, elastic
  const double us[3] = {1e-9, -1e-7, 0};
  EXPECT_EQ(face_contact(2, n, us, s0, a, law, f, s1), FACE_STICK);
  EXPECT_NEAR(f[0], -law.kt * a * 1e-9, 1e-9 * law.kt * a * 1e-9);
  // large: slides at the cap mu f_n + c a, against the motion
  const double ul[3] = {1e-5, -1e-7, 0};
  EXPECT_EQ(face_contact(2, n, ul, s0, a, law, f, s1), FACE_SLIDE);
  const double fn = law.kn * a * 1e-7, cap = mu * fn + coh * a;
  EXPECT_NEAR(f[1], fn, 1e-12 * fn);
  EXPECT_NEAR(f[0], -cap, 1e-12 * cap);
  // with the slip kept the same position sticks at the cap; backing off unloads elastically
  double f2[3], s2[3];
  EXPECT_EQ(face_contact(2, n, ul, s1, a, law, f2, s2), FACE_STICK);
  EXPECT_NEAR(f2[0], -cap, 1e-9 * cap);
  const double ub[3] = {1e-5 - 1e-8, -1e-7, 0};
  face_contact(2, n, ub, s1, a, law, f2, s2);
  EXPECT_NEAR(f2[0], -cap + law.kt * a * 1e-8, 1e-6 * cap);
  // tension: nothing, also no cohesion
  const double ut[3] = {1e-5, 1e-9, 0};
  EXPECT_EQ(face_contact(2, n, ut, s0, a, law, f, s1), FACE_OPEN);
  EXPECT_EQ(f[0], 0.0);
}

TEST(FaceContact, AntisymmetricUnderSwap)
{
  // the pair seen from j: n, u and the slip change sign, so does the force (momentum conserved)
  const FaceLaw law = face_law(1.0, 17e9, 7e9, 0.004, 0.7, 1e4);
  const double n[3] = {0.36, 0.48, 0.8}, u[3] = {3e-6, -2e-6, -4e-6}, s[3] = {1e-6, 2e-7, -3e-7};
  const double nm[3] = {-n[0], -n[1], -n[2]}, um[3] = {-u[0], -u[1], -u[2]}, sm[3] = {-s[0], -s[1], -s[2]};
  double f[3], fm[3], s1[3], s1m[3];
  const int st = face_contact(3, n, u, s, 1e-5, law, f, s1);
  EXPECT_EQ(face_contact(3, nm, um, sm, 1e-5, law, fm, s1m), st);
  for (int k = 0; k < 3; k++) {
    EXPECT_EQ(fm[k], -f[k]);
    EXPECT_EQ(s1m[k], -s1[k]);
  }
}

TEST(FaceContact, FrictionOnlyDissipates)
{
  // closed pair, tangential displacement driven through a cycle: the work done on the faces over the
  // cycle is >= 0 and grows with mu; mu = 0 gives no tangential force at all
  double work[2];
  const double mus[2] = {0.0, 0.6};
  for (int m = 0; m < 2; m++) {
    const FaceLaw law = face_law(1.0, 17e9, 7e9, 0.005, mus[m], 0.0);
    const double n[3] = {0, 1, 0}, a = 0.005;
    double s[3] = {0, 0, 0}, fprev = 0.0, uprev = 0.0, w = 0.0;
    for (int k = 0; k <= 400; k++) {
      const double ux = 2e-6 * std::sin(2.0 * M_PI * k / 400.0);
      const double u[3] = {ux, -1e-7, 0};
      double f[3], s1[3];
      face_contact(2, n, u, s, a, law, f, s1);
      for (int q = 0; q < 3; q++) s[q] = s1[q];
      if (mus[m] == 0.0) EXPECT_EQ(f[0], 0.0);
      // the work of the outside on the pair, -f . du (f is the face force on i)
      if (k > 0) w += -0.5 * (f[0] + fprev) * (ux - uprev);
      fprev = f[0];
      uprev = ux;
    }
    work[m] = w;
  }
  EXPECT_EQ(work[0], 0.0);
  EXPECT_GT(work[1], 0.0);
}

// the face-area weights of all pairs across a straight cut of a square lattice, per unit length
static double lattice_face_area(int kernel, double hfac, double angle_dummy = 0.0)
{
  (void) angle_dummy;
  const double dx = 1.0, h = hfac * dx, norm = kernel_norm(kernel, 2, h);
  double sum = 0.0;
  for (int a = 1; a <= 4; a++)
    for (int b = 1; b <= 4; b++)
      for (int c = -5; c <= 5; c++) {
        const double dy = (a - 0.5) + (b - 0.5), ddx = c, r = std::hypot(dy, ddx);
        double w, dw;
        kernel_eval(kernel, r / h, norm, 1.0 / h, w, dw);
        sum += face_area_weight(dx * dx, dx * dx, dw, r, dy);
      }
  return sum / dx;
}

TEST(FacePressure, ForceSumsToPressureTimesArea)
{
  const double kernels[2] = {KERNEL_CUBIC, KERNEL_WENDLAND};
  for (int kk = 0; kk < 2; kk++)
    for (double hfac : {1.2, 1.3, 1.5}) {
      const double area = lattice_face_area((int) kernels[kk], hfac);
      printf("[ measured ] face area weights of a straight cut, kernel %d, h = %.1f dx: %.4f of the length\n",
             (int) kernels[kk], hfac, area);
      // cubic spline within 1.1 %, Wendland C2 within 3.7 % (its lattice sums converge more slowly)
      EXPECT_NEAR(area, 1.0, kk == 0 ? 0.015 : 0.04);
    }
  // the pressure force of one pair: p a along n, and the sum over the pairs of a unit length p
  const double n[3] = {0, 1, 0};
  double f[3] = {0, 0, 0};
  face_pressure(2, n, 1e6, lattice_face_area(KERNEL_CUBIC, 1.2), f);
  EXPECT_NEAR(f[1], 1e6, 0.01 * 1e6);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(ramped(5.0, 0.5, 2.0), 1.25);
  EXPECT_EQ(ramped(5.0, 3.0, 2.0), 5.0);
  EXPECT_EQ(ramped(5.0, -1.0, 2.0), 0.0);
  EXPECT_EQ(ramped(5.0, 0.0, 0.0), 5.0);
}

TEST(FaceGeometry, OrientAlongReference)
{
  double seg[4] = {0, 0, 2, 0}, nraw[3], n[3];
  segment_normal(seg, nraw);
  const double x0[3] = {0.1, -0.004, 0};
  ASSERT_TRUE(face_orient(2, nraw, x0, n));
  EXPECT_EQ(n[1], -1.0);
  const double zero[3] = {0, 0, 0};
  EXPECT_FALSE(face_orient(2, zero, x0, n));
}

TEST(FaceGeometry, OpeningSinceTheInitialConfiguration)
{
  // a pair 2 spacings apart across a horizontal cut, stretched by 1e-6 since x0
  const double n[3] = {0, 1, 0}, d[3] = {0.001, 0.010001, 0};
  const double x0i[3] = {0.05, 0.005, 0}, x0j[3] = {0.049, -0.005, 0};
  const double prd[3] = {1.0, 1.0, 0.01};
  const int none[3] = {0, 0, 0}, all[3] = {1, 1, 1};
  EXPECT_NEAR(face_opening_since(2, n, d, x0i, x0j, prd, none), 1e-6, 1e-15);
  EXPECT_NEAR(face_opening_since(2, n, d, x0i, x0j, prd, all), 1e-6, 1e-15);
  // j is a periodic image across y: its x0 is its owner's, one period away
  const double x0j_image[3] = {0.049, -0.005 + 1.0, 0};
  EXPECT_NEAR(face_opening_since(2, n, d, x0i, x0j_image, prd, all), 1e-6, 1e-12);
  EXPECT_NEAR(face_opening_since(2, n, d, x0i, x0j_image, prd, none), 1.0 + 1e-6, 1e-12);
  // 3D: only the normal component counts
  const double n3[3] = {0, 0, 1}, d3[3] = {0.3, -0.2, 0.0102};
  const double a3[3] = {0.1, 0.1, 0.01}, b3[3] = {0.0, 0.2, 0.0};
  EXPECT_NEAR(face_opening_since(3, n3, d3, a3, b3, prd, none), 0.0002, 1e-15);
}

TEST(FaceGeometry, CrackCellAreaAndFaceScale)
{
  const double dp = 0.006;
  const double ny[3] = {0, 1, 0}, diag[3] = {M_SQRT1_2, M_SQRT1_2, 0};
  EXPECT_DOUBLE_EQ(crack_cell_area(2, ny, dp), dp);
  // a 45-degree crack crosses the square cell along its diagonal
  EXPECT_NEAR(crack_cell_area(2, diag, dp), std::sqrt(2.0) * dp, 1e-15);
  const double nz[3] = {0, 0, -1}, tilt[3] = {0.6, 0, 0.8};
  EXPECT_DOUBLE_EQ(crack_cell_area(3, nz, dp), dp * dp);
  // a plane tilted about y meets the cube in a rectangle dp x dp / 0.8
  EXPECT_NEAR(crack_cell_area(3, tilt, dp), dp * dp / 0.8, 1e-18);
  const double zero[3] = {0, 0, 0};
  EXPECT_EQ(crack_cell_area(2, zero, dp), 0.0);
  EXPECT_DOUBLE_EQ(crack_face_scale(dp, 0.25 * dp), 4.0);
  EXPECT_EQ(crack_face_scale(dp, 0.0), 0.0);
}

// the face-area weights of the pairs across a straight crack through a removed lattice row (the
// crack cut of a line of failed particles), per unit length
TEST(FacePressure, CutThroughAFailedRowHasAFractionOfTheArea)
{
  const double dx = 1.0, h = 1.2 * dx, norm = kernel_norm(KERNEL_CUBIC, 2, h);
  double sum = 0.0;
  for (int a = 1; a <= 4; a++)
    for (int b = 1; b <= 4; b++)
      for (int c = -5; c <= 5; c++) {
        const double dy = a + b, r = std::hypot(dy, (double) c);
        double w, dw;
        kernel_eval(KERNEL_CUBIC, r / h, norm, 1.0 / h, w, dw);
        sum += face_area_weight(dx * dx, dx * dx, dw, r, dy);
      }
  printf("[ measured ] face area weights across a failed row, cubic spline, h = 1.2 dx: %.4f of the length\n", sum);
  EXPECT_LT(sum, 0.1);
  EXPECT_GT(sum, 0.0);
  // scaled to the cell's crack area, the pressure force of each failed particle is p dx
  const double ny[3] = {0, 1, 0};
  EXPECT_NEAR(crack_face_scale(crack_cell_area(2, ny, dx), sum) * sum, dx, 1e-15);
}

// ---- decks -------------------------------------------------------------------------------

static std::string write_fissure(const std::string &name, const std::string &line)
{
  const std::string f = tmp_path(name);
  std::ofstream o(f);
  o << line << "\n";
  return f;
}

// mean grip stress after compressing the 12 x 16 plate (dx 5 mm) with a fissure across it
static double compressed_stress(const std::string &fissure, const std::string &pair_extra, const std::string &coeff_extra,
                                int steps = 600)
{
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, plate_commands(12, 16, 0.005, "failure no " + (fissure.empty() ? "" : "fissures " + fissure + " ") +
                                                      pair_extra, "2600 17e9 0.2 1e6 3e6 30" + coeff_extra) +
                        compression_commands(0.05, 2e-5) + "run " + std::to_string(steps) + "\n");
  const double s = evaluate(lmp, "v_s");
  close_lammps(lmp);
  return s;
}

TEST(FacesDeck, ClosedFissureCarriesCompression)
{
  const std::string across = write_fissure("faces_across.fissures", "-0.01 0.04 0.07 0.04");
  const double intact = compressed_stress("", "", "");
  const double cut = compressed_stress(across, "", "");
  const double faced = compressed_stress(across, "faces 1", "");
  std::remove(across.c_str());
  printf("[ measured ] grip stress in compression: intact %.4g Pa, fissure across without faces %.4g Pa, with "
         "faces 1 %.4g Pa\n", intact, cut, faced);
  ASSERT_LT(intact, -1e5);
  EXPECT_GT(cut, 0.05 * intact);       // (negative: compression) nearly nothing
  EXPECT_LT(faced, 0.8 * intact);      // most of the intact plate's stress
}

TEST(FacesDeck, FrictionCarriesShearOnInclinedFissure)
{
  // a 45-degree fissure from edge to edge: without friction the halves slide, with mu = 1 they
  // carry the load (more than without)
  const std::string incl = write_fissure("faces_incl.fissures", "-0.005 0.015 0.065 0.085");
  const double s0 = compressed_stress(incl, "faces 1", " friction 0");
  const double s1 = compressed_stress(incl, "faces 1", " friction 1.0");
  std::remove(incl.c_str());
  printf("[ measured ] grip stress, 45-degree fissure with faces: mu 0 %.4g Pa, mu 1 %.4g Pa\n", s0, s1);
  EXPECT_LT(s1, 1.3 * s0);    // (compression negative) at least 30 % more
}

TEST(FacesDeck, OpenFacesChangeNothingInTension)
{
  // pulled apart, the faces of a fissure across the plate stay open: faces 1 gives the results of
  // the cut without faces
  const std::string across = write_fissure("faces_open.fissures", "0.01 0.04 0.05 0.04");
  const std::string base = plate_commands(12, 16, 0.005, "failure no fissures " + across);
  const std::string pull = "fix nve all nve\nfix top top sphfrac/pull 0 0.05 0 ramp 2e-5\n"
                           "fix bot bot sphfrac/pull 0 -0.05 0 ramp 2e-5\nrun 300\n";
  const State off = run_deck({}, base + pull);
  std::string with = base;
  with.replace(with.find("fissures "), 9, "faces 1 fissures ");
  const State on = run_deck({}, with + pull);
  std::remove(across.c_str());
  expect_same(off, on, true, "faces off vs on, open");
}

// a free plate (no grips, no boundary) with a pressurised fissure: the forces sum to zero
static std::string fluid_plate(const std::string &fissure, const std::string &extra = "")
{
  return plate_commands(12, 16, 0.005, "failure no faces 1 fissures " + fissure + extra, "2600 17e9 0.2 1e6 3e6 30 friction 0.5") +
      "fix fluid all sphfrac/fluid pressure 1 2e6 ramp 2e-5\nfix nve all nve\n"
      "compute fsum all reduce sum fx fy\nvariable px equal 0\n"
      "thermo_style custom step f_fluid[1] f_fluid[2] c_fsum[1] c_fsum[2]\n";
}

TEST(FluidDeck, FreePlateKeepsZeroTotalForceAndOpens)
{
  const std::string fis = write_fissure("fluid_free.fissures", "0.02 0.04 0.04 0.04");
  LAMMPS *lmp = open_lammps();
  run_commands(lmp, fluid_plate(fis) + "run 400\n");
  const double p = evaluate(lmp, "f_fluid[1]"), V = evaluate(lmp, "f_fluid[2]");
  const double fx = evaluate(lmp, "c_fsum[1]"), fy = evaluate(lmp, "c_fsum[2]");
  // the pressure force on one face: p times the length 0.02 m
  const double fface = p * 0.02;
  const auto vy = gather(lmp, "v1");
  const auto y = gather(lmp, "x1");
  double py = 0.0;
  for (double v : vy) py += v;
  close_lammps(lmp);
  std::remove(fis.c_str());
  printf("[ measured ] pressurised fissure in a free plate: p %.4g Pa, V %.4g m^2, total force (%.3g, %.3g) N "
         "against %.3g N on a face, sum of vy %.3g m/s\n", p, V, fx, fy, fface, py);
  EXPECT_EQ(p, 2e6);
  EXPECT_GT(V, 0.0);
  EXPECT_LT(std::fabs(fx), 1e-9 * fface);
  EXPECT_LT(std::fabs(fy), 1e-9 * fface);
  EXPECT_LT(std::fabs(py), 1e-9 * max_abs(vy) * vy.size());
  (void) y;
}

TEST(FacesDeck, NewtonOnAndOffAgree)
{
  const std::string fis = write_fissure("faces_newton.fissures", "0.02 0.04 0.045 0.05");
  State st[2];
  for (int n = 0; n < 2; n++)
    st[n] = run_deck({}, std::string(n ? "newton on\n" : "newton off\n") + fluid_plate(fis) +
                              "fix top top sphfrac/pull 0 -0.05 0 ramp 2e-5\nfix bot bot sphfrac/pull 0 0.05 0 ramp 2e-5\n"
                              "run 400\n");
  std::remove(fis.c_str());
  expect_same(st[0], st[1], true, "newton off vs on, faces and fluid");
}

TEST(FacesDeck, RestartRoundTripMatches)
{
  // compressed plate with an inclined fissure, friction (sliding, so the slip history matters) and a
  // pressure: 300 steps against 150 + write_restart / read_restart + 150
  const std::string fis = write_fissure("faces_restart.fissures", "-0.005 0.02 0.065 0.06");
  const std::string deck = plate_commands(12, 16, 0.005, "failure no faces 1 fissures " + fis,
                                          "2600 17e9 0.2 1e6 3e6 30 friction 0.3 cohesion 1e4") +
      "fix fluid all sphfrac/fluid pressure 1 1e5 ramp 1e-5\n";
  const std::string fixes = "fix nve all nve\nfix top top sphfrac/pull NULL -0.1 0 ramp 2e-5\n"
                            "fix bot bot sphfrac/pull NULL 0.1 0 ramp 2e-5\n";
  State ref, got;
  run_split_at_restart(deck + fixes, 300, 150,
                       "comm_modify vel yes\nneighbor 0.0015 bin\n" + fixes +
                           "fix fluid all sphfrac/fluid pressure 1 1e5 ramp 1e-5\n",
                       tmp_path("faces.restart"), [&](LAMMPS *lmp, int part) {
                         if (part == 0) ref = snapshot(lmp);
                         if (part == 2) got = snapshot(lmp);
                       });
  std::remove(fis.c_str());
  // as the package's other restart tests: the same up to the order of the sums (a restart renumbers
  // the local atoms)
  ASSERT_GT(max_abs(ref.syy), 1e4);
  EXPECT_EQ(ref.mode, got.mode);
  EXPECT_LT(max_abs_diff(ref.y, got.y), 1e-15);
  EXPECT_LT(max_abs_diff(ref.x, got.x), 1e-15);
  EXPECT_LT(max_abs_diff(ref.syy, got.syy), 1e-12 * max_abs(ref.syy));
  EXPECT_LT(max_abs_diff(ref.vy, got.vy), 1e-12 * max_abs(ref.vy));
  printf("[ measured ] faces restart: largest differences y %.3g m, syy %.3g of %.3g Pa\n",
         max_abs_diff(ref.y, got.y), max_abs_diff(ref.syy, got.syy), max_abs(ref.syy));
}

struct BadFaces {
  std::string what, pair_extra, coeff_extra, fixes, expect;
};

class RejectedFaces : public ::testing::TestWithParam<BadFaces> {};

TEST_P(RejectedFaces, GivesClearError)
{
  const BadFaces &c = GetParam();
  const std::string fis = write_fissure("faces_bad.fissures", "0.02 0.04 0.04 0.04");
  std::string extra = c.pair_extra;
  const size_t p = extra.find("FIS");
  if (p != std::string::npos) extra.replace(p, 3, fis);
  LAMMPS *lmp = open_lammps();
  const std::string msg = error_of(lmp, plate_commands(6, 6, 0.01, extra, "2600 17e9 0.2 1e6 3e6 30" + c.coeff_extra) +
                                            c.fixes + "fix nve all nve\nrun 1\n");
  close_lammps(lmp);
  std::remove(fis.c_str());
  EXPECT_NE(msg.find(c.expect), std::string::npos) << c.what << ": " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Faces, RejectedFaces,
    ::testing::Values(
        BadFaces{"faces negative", "faces -1", "", "", "faces -1: expected no or a stiffness factor > 0"},
        BadFaces{"faces word", "faces maybe", "", "", "faces maybe: expected no"},
        BadFaces{"friction negative", "", " friction -0.2", "", "friction -0.2 must be a finite number >= 0"},
        BadFaces{"cohesion without value", "", " cohesion", "", "cohesion needs a value"},
        BadFaces{"fluid without fissures", "", "", "fix fl all sphfrac/fluid pressure 1 1e5\n",
                 "needs the fissures of pair_style sphfrac"},
        BadFaces{"fluid fissure not in file", "fissures FIS", "", "fix fl all sphfrac/fluid pressure 2 1e5\n",
                 "fissure 2 is not in pair sphfrac's fissure file (1 fissures)"},
        BadFaces{"fluid index 0", "fissures FIS", "", "fix fl all sphfrac/fluid pressure 0 1e5\n",
                 "counts the lines of the fissure file from 1"},
        BadFaces{"fluid no pressure", "fissures FIS", "", "fix fl all sphfrac/fluid ramp 1\n",
                 "expected 'pressure <fissure> <p>' or 'inject <fissure> <Q0>'"},
        BadFaces{"fluid negative ramp", "fissures FIS", "", "fix fl all sphfrac/fluid pressure 1 1e5 ramp -1\n",
                 "ramp -1: must be >= 0"},
        BadFaces{"fluid twice", "fissures FIS", "", "fix fl all sphfrac/fluid pressure 1 1e5 pressure 1 2e5\n",
                 "fissure 1 is given twice"},
        BadFaces{"fluid keyword", "fissures FIS", "", "fix fl all sphfrac/fluid volume 1\n",
                 "keyword 'volume': allowed pressure, ramp, inject"}));

// ---- 1 vs 2 MPI ranks (run under mpirun -np 2) ---------------------------------------------

TEST(MpiFaces, OneAndTwoRanksAgree)
{
  const std::string fis = tmp_path("faces_mpi.fissures");
  int me = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  if (me == 0) {
    std::ofstream o(fis);
    o << "-0.005 0.02 0.065 0.06\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  State serial, par;
  const std::string deck = plate_commands(12, 16, 0.005, "failure no faces 1 fissures " + fis,
                                          "2600 17e9 0.2 1e6 3e6 30 friction 0.3") +
      "fix fluid all sphfrac/fluid pressure 1 1e5 ramp 1e-5\nfix nve all nve\n"
      "fix top top sphfrac/pull NULL -0.1 0 ramp 2e-5\nfix bot bot sphfrac/pull NULL 0.1 0 ramp 2e-5\nrun 300\n";
  run_on_one_and_all_ranks(deck, [&](LAMMPS *lmp, bool one) { (one ? serial : par) = snapshot(lmp); });
  if (me == 0) {
    ASSERT_GT(max_abs(serial.syy), 1e3);
    expect_same(serial, par, true, "1 vs 2 ranks, faces and fluid");
    std::remove(fis.c_str());
  }
}
