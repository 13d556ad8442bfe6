/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/fluid
   The fluid pressure in the fissures of pair sphfrac's fissure file: a
   pressure per fissure, ramped in linearly, which pair sphfrac applies to
   the faces of the fissure's cut pairs (sphfrac_crackface.h), and the
   volume of each fissure's opening, which pair sphfrac measures from the
   same pairs and hands back every step.  The pressure of a step is
   pressure_of(k) for every fissure k: this fix sets it from the prescribed
   ramp (begin_step); a fluid model that follows the volume of a fissure
   or of a cluster of them sets it with set_pressure() instead.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphfrac/fluid,FixSPHFracFluid);
// clang-format on
#else

#ifndef LMP_FIX_SPHFRAC_FLUID_H
#define LMP_FIX_SPHFRAC_FLUID_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixSPHFracFluid : public Fix {
 public:
  FixSPHFracFluid(class LAMMPS *, int, char **);
  int setmask() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  // pair sphfrac's side: at init the number of fissures (errors for a fissure index beyond it);
  // each step the pressures at the pair style's time t (begin_step), the pressure of fissure k
  // (0-based; 0 where none is prescribed), the volumes measured (set_volumes, summed over ranks)
  void attach(int nfissures);
  void begin_step(double t);
  double pressure_of(int k) const { return (k >= 0 && k < (int) p_now.size()) ? p_now[k] : 0.0; }
  const double *pressures() const { return p_now.data(); }
  void set_pressure(int k, double p) { p_now[k] = p; }
  void set_volumes(const std::vector<double> &v, bool setup);
  // work of the pressures on the faces since the fix was defined (sum over fissures of p dV)
  double work_done() const { return work; }
  double volume_of(int k) const { return (k >= 0 && k < (int) volume.size()) ? volume[k] : 0.0; }

 protected:
  std::vector<int> named;          // the fissures of the fix's 'pressure' keywords (0-based), in order
  std::vector<double> target;      // their prescribed pressures (Pa)
  double t_ramp;                   // ramp time (s)
  double t_start;                  // the pair style's time at the fix's first step (< 0: not yet)
  std::vector<double> p_now;       // pressure of every fissure this step
  std::vector<double> volume;      // volume of every fissure's opening (m^3; 2D m^2 per unit thickness)
  std::vector<double> p_last;      // pressures of the step the volumes were last measured
  double work;
};

}    // namespace LAMMPS_NS

#endif
#endif
