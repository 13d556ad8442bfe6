/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/platen
   A rigid platen (flat face or cylindrical roller) that pushes the group
   atoms through a compression-only penalty contact, moves at a ramped
   velocity and reports the contact force.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphfrac/platen,FixSPHFracPlaten);
// clang-format on
#else

#ifndef LMP_FIX_SPHFRAC_PLATEN_H
#define LMP_FIX_SPHFRAC_PLATEN_H

#include "fix.h"
#include "update.h"
#include "sphfrac_loading.h"

#include <vector>

namespace LAMMPS_NS {

class FixSPHFracPlaten : public Fix {
 public:
  FixSPHFracPlaten(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  // work done on the atoms by the contact force since the fix was defined, up to now (J; not in
  // the restart), for the blow-up check of pair sphfrac; 'work' includes the full weight of the
  // sample of work_step, of which half belongs to the step after it
  double work_done() const { return (work_step == update->ntimestep) ? work - 0.5 * work_last : work; }

 protected:
  enum class Shape { PLANE, CYLINDER };
  Shape shape;
  double kn;              // penalty stiffness (force/distance per atom)
  double zeta;            // fraction of critical damping of the contact
  double offset;          // contact distance from an atom centre
  double pos[3];          // current reference point: a point of the face, or the roller axis
  double normal[3];       // plane: unit normal pointing from the platen into the specimen
  double radius;          // cylinder: roller radius
  double vel[3];          // full platen velocity
  double speed;           // |vel|
  SPHFRAC_NS::Motion motion;    // ramp, travel, peak load, elapsed time
  double ftot[4];         // force on the group atoms (x y z) and atoms in contact, all ranks
  double width;           // extent of the contact along the face
  double work;            // work of the contact force on the atoms
  double work_last;       // the last sample dt F.v (end of step work_step)
  bigint work_step;       // the step whose coming displacement was counted last (-1: none)
  // the contact forces of this step on the local atoms (index, then fx fy fz), kept from
  // post_force to end_of_step, where the work over the coming step is taken with the complete
  // force on each atom (other fixes add theirs after this one)
  std::vector<int> cidx;
  std::vector<double> cforce;
  int overlap_checked;    // the start was checked for atoms inside the platen (or restored from a restart)

  int contact(const double *x, double *n, double &overlap) const;
  void check_initial_overlap();
  double contact_power() const;
  double atom_mass(int) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
