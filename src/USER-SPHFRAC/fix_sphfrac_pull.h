/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/pull
   Imposes a (ramped) velocity on a grip group and reports the reaction
   force, the nominal stress and the grip displacement.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphfrac/pull,FixSPHFracPull);
// clang-format on
#else

#ifndef LMP_FIX_SPHFRAC_PULL_H
#define LMP_FIX_SPHFRAC_PULL_H

#include "fix.h"
#include "sphfrac_loading.h"

namespace LAMMPS_NS {

class FixSPHFracPull : public Fix {
 public:
  FixSPHFracPull(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  // energy bookkeeping for the blow-up check of pair sphfrac: work done on the system by this
  // grip since the fix was defined (J) and the kinetic energy of the imposed grip motion (J)
  double work_done() const { return work; }
  double grip_kinetic() const;

 protected:
  double vel[3];       // target velocity
  int vset[3];         // 1 if the component is imposed
  double nvec[3];      // outward unit vector along the imposed velocity
  double speed;        // |imposed velocity|
  double vn;           // imposed velocity along nvec (> 0 pulling, < 0 pushing)
  double area;         // loaded cross-section (<= 0: auto from the box)
  SPHFRAC_NS::Motion motion;    // ramp, grip displacement along nvec, peak nominal stress, elapsed time
  double work;         // work done by the grip since the fix was defined (not in the restart)
  double gmass;        // mass of the group
  double vnow[3];      // velocity imposed at the last step
  double fsum[3], fall[3];    // internal force on the group: local, all ranks
  double fprev[3];            // fall of the previous step (or of the setup)

  void check_other_pulls();
  double cross_section() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
