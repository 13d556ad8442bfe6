/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: compute sphfrac/status
   Global counts of particles per failure mode and the stable time step.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(sphfrac/status,ComputeSPHFracStatus);
// clang-format on
#else

#ifndef LMP_COMPUTE_SPHFRAC_STATUS_H
#define LMP_COMPUTE_SPHFRAC_STATUS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeSPHFracStatus : public Compute {
 public:
  ComputeSPHFracStatus(class LAMMPS *, int, char **);
  ~ComputeSPHFracStatus() override;
  void init() override;
  void compute_vector() override;

 protected:
  class Pair *pair;
};

}    // namespace LAMMPS_NS

#endif
#endif
