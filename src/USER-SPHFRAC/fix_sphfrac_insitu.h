/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: fix sphfrac/insitu
   An initial (in-situ) stress state in equilibrium: the atoms of the fix
   group start with the stress given (pair sphfrac takes it as the initial
   stress of its new atoms), and the atoms of the surface group carry, from
   the first step on, a constant force that balances what that stress state
   does to them at the start: f_bal = -f_int(sigma_0) measured at the first
   setup from the pair style's own force.  A body at rest under sigma_0
   stays at rest; the forces are dead loads (constant tractions sigma_0 . n
   on the faces of the specimen), so the specimen deforms freely under any
   further loading (injection, cracks).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sphfrac/insitu,FixSPHFracInsitu);
// clang-format on
#else

#ifndef LMP_FIX_SPHFRAC_INSITU_H
#define LMP_FIX_SPHFRAC_INSITU_H

#include "fix.h"

namespace LAMMPS_NS {

class FixSPHFracInsitu : public Fix {
 public:
  FixSPHFracInsitu(class LAMMPS *, int, char **);
  ~FixSPHFracInsitu() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  // pair sphfrac's side: the initial stress of atom i (xx yy zz xy xz yz, tension positive);
  // false where i is not in the fix group
  bool initial_stress(int i, double *s) const;

 protected:
  double sigma0[6];    // the in-situ stress (Pa, tension positive)
  int surface_bit;     // group bitmask of the atoms that carry the balancing forces (0: auto)
  int surface_auto;    // surface from the group's bounding box: atoms within 'depth' of its faces
  double depth;        // auto surface depth (default: the pair style's support 2h)
  int balanced;        // the balancing forces were measured (at the first setup; kept in restarts)
  double **fbal;       // per atom: the balancing force (0 off the surface)
  double ftot[3];      // the sum of the balancing forces over all atoms (check: ~0 in equilibrium)
  bool in_surface(int i, const double *lo, const double *hi) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
