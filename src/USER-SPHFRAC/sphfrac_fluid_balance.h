/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: the fluid of an injected crack cluster (fix sphfrac/fluid
   inject), pure functions

   Volume balance of a compressible fluid (zero viscosity: one pressure per
   cluster).  The fluid fills the cluster's opening V_c and a storage
   volume V_s (well bore, injection line) that does not deform.  Its density
   follows rho = rho_0 (1 + p / K_f) (bulk modulus K_f, linearised), its
   mass is rho_0 V_inj (V_inj = the volume injected at reference density,
   Q_0 t, on top of the storage filled at p = 0), so
     rho_0 (1 + p / K_f) (V_s + V_c) = rho_0 (V_s + V_inj)
     =>  p = K_f (V_inj - V_c) / (V_s + V_c),
   clamped at p >= 0 (the fluid cannot pull the faces together: a cluster
   that opens faster than it is filled has a dry, zero-pressure part).  For
   V_s = 0 this is p = K_f (V_inj / V_c - 1).

   Clusters: a crack cut of a failed particle or a fissure belongs to the
   cluster (is "wet") once it touches it; one sweep per step
   (pair_sphfrac_cluster.cpp) over
     touched  = the particles on either side of a wet cut (the ends of its
                face pairs) and the wet failed particles themselves,
     near     = touched, or within the adjacency distance of a touched one,
     wet      = a failed particle that is near, a fissure one of whose face
                pairs has a near end.
   Wetness never goes back (the fluid does not leave: no leak-off).
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_FLUID_BALANCE_H
#define LMP_SPHFRAC_FLUID_BALANCE_H

#include <cstddef>

namespace SPHFRAC_NS {

// cluster pressure of the volume balance (all volumes in m^3, per unit thickness in 2D)
inline double fluid_pressure(double v_injected, double v_crack, double v_storage, double k_fluid)
{
  const double vsys = v_storage + v_crack;
  if (!(vsys > 0.0)) return 0.0;
  const double p = k_fluid * (v_injected - v_crack) / vsys;
  return (p > 0.0) ? p : 0.0;
}

// the owner of a face pair: a fissure index k >= 0, or a cracked particle c encoded -(c + 2)
inline bool owner_is_fissure(int who) { return who >= 0; }
inline int owner_particle(int who) { return -(who + 2); }

// touched: ends of the face pairs (pi[m], pj[m], owner who[m]) whose owner is wet; a wet particle
// touches itself. fissure_wet[k], particle_wet[c] (nonzero: wet); touched is or-ed into
inline void cluster_touch(size_t npairs, const int *pi, const int *pj, const int *who, const char *fissure_wet,
                          const double *particle_wet, size_t nparticles, double *touched)
{
  for (size_t c = 0; c < nparticles; c++)
    if (particle_wet[c] > 0.0) touched[c] = 1.0;
  for (size_t m = 0; m < npairs; m++) {
    const int w = who[m];
    const bool wet = owner_is_fissure(w) ? fissure_wet[w] != 0 : particle_wet[owner_particle(w)] > 0.0;
    if (wet) touched[pi[m]] = touched[pj[m]] = 1.0;
  }
}

// near: touched, or one end of an adjacent pair (ai[m], aj[m]) touched
inline void cluster_near(size_t nparticles, const double *touched, size_t nadj, const int *ai, const int *aj,
                         double *near)
{
  for (size_t c = 0; c < nparticles; c++)
    if (touched[c] > 0.0) near[c] = 1.0;
  for (size_t m = 0; m < nadj; m++) {
    if (touched[aj[m]] > 0.0) near[ai[m]] = 1.0;
    if (touched[ai[m]] > 0.0) near[aj[m]] = 1.0;
  }
}

// wet: the cracked particles (cracked[c]) that are near; the fissures with a face pair that has a
// near end (fissure_wet is or-ed into; particle_wet of the first nown particles)
inline void cluster_wet(size_t npairs, const int *pi, const int *pj, const int *who, const double *near,
                        const char *cracked, size_t nown, double *particle_wet, char *fissure_wet)
{
  for (size_t c = 0; c < nown; c++)
    if (cracked[c] && near[c] > 0.0) particle_wet[c] = 1.0;
  for (size_t m = 0; m < npairs; m++)
    if (owner_is_fissure(who[m]) && (near[pi[m]] > 0.0 || near[pj[m]] > 0.0)) fissure_wet[who[m]] = 1;
}

}    // namespace SPHFRAC_NS

#endif
