// Test helper: the derived parameters of a non-local failure model (nonlocal, nonlocal/shear,
// nonlocal/gmts, nonlocal/gmts/shear) for sigma_t, cohesion, friction angle (degrees) and K_Ic,
// plane stress, E = 17 GPa, nu = 0.2, as pair_coeff would give them.
#ifndef SPHFRAC_TEST_FAILURE_PARAMS_H
#define SPHFRAC_TEST_FAILURE_PARAMS_H

#include "sphfrac_failure_models.h"

inline SPHFRAC_NS::FailureParams nonlocal_params(const char *model, double sigt, double coh, double phideg,
                                                 double kic)
{
  using namespace SPHFRAC_NS;
  const FailureModel *m = find_failure_model(model);
  FailureParams p;
  p.model = m;
  p.coeff[FailureNonlocal::SIGT] = sigt;
  p.coeff[FailureNonlocal::COH] = coh;
  p.coeff[FailureNonlocal::PHI] = phideg * SPHFRAC_PI / 180.0;
  p.coeff[FailureNonlocal::KIC] = kic;
  const FailureMaterial mat{17e9, 0.2, PLANE_STRESS, 2};
  m->derive(p, mat);
  return p;
}

#endif
