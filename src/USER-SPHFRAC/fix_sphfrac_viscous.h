/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/viscous
   Viscous damping f = -gamma v of the atoms of the fix group (as LAMMPS'
   fix viscous, gamma in force/velocity units), for quasi-static runs with
   pair sphfrac, that a restarted or split run continues bit for bit: on a
   step the force uses the half-step velocity of the step (the velocity
   after the first half kick, as fix viscous); at setup it uses the
   half-step velocity of the last step that pair sphfrac keeps per atom
   (d_vhx d_vhy d_vhz, in restart files), not the full-step velocity, so the
   force at setup repeats the last step's.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphfrac/viscous,FixSPHFracViscous);
// clang-format on
#else

#ifndef LMP_FIX_SPHFRAC_VISCOUS_H
#define LMP_FIX_SPHFRAC_VISCOUS_H

#include "fix.h"

namespace LAMMPS_NS {

class FixSPHFracViscous : public Fix {
 public:
  FixSPHFracViscous(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;

 protected:
  double gamma;     // damping coefficient (force / velocity)
  int idx_vh[3];    // pair sphfrac's half-step velocities of the last step

  void apply(double **v);
};

}    // namespace LAMMPS_NS

#endif
#endif
