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
   With 'inject', the fluid injected at a rate Q0 into one fissure fills
   the cluster of fissures and crack cuts connected to it, at the one
   pressure of the volume balance of sphfrac_fluid_balance.h; pair sphfrac
   finds the cluster (pair_sphfrac_cluster.cpp) with the per-atom marks
   kept here (wet: a cracked particle whose crack is in the cluster).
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
  ~FixSPHFracFluid() override;
  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // pair sphfrac's side: at init the number of fissures (errors for a fissure index beyond it);
  // each step the pressures at the pair style's time t (begin_step), the pressure of fissure k
  // (0-based; 0 where none is prescribed), the volumes measured (set_volumes, summed over ranks)
  void attach(int nfissures);
  void begin_step(double t, bool setup = false);
  double pressure_of(int k) const { return (k >= 0 && k < (int) p_now.size()) ? p_now[k] : 0.0; }
  const double *pressures() const { return p_now.data(); }
  void set_pressure(int k, double p) { p_now[k] = p; }
  void set_volumes(const std::vector<double> &v, bool setup);
  // work of the pressures on the faces since the fix was defined (sum over fissures of p dV)
  double work_done() const { return work; }
  double volume_of(int k) const { return (k >= 0 && k < (int) volume.size()) ? volume[k] : 0.0; }

  // injection (inject keyword): the cluster of the injected fissure. The pair style's sweep
  // (pair_sphfrac_cluster.cpp) reads and sets the marks: fissure_wet (global, the same on every
  // rank), wet (per local atom, forwarded to the ghosts), touched and near (work, local + ghost)
  bool injecting() const { return inject_fissure >= 0; }
  int injected_fissure() const { return inject_fissure; }
  double cluster_pressure() const { return p_cluster; }
  bool particle_wet(int c) const { return wet[c] > 0.0; }
  bool fissure_is_wet(int k) const { return k >= 0 && k < (int) fissure_wet.size() && fissure_wet[k]; }
  // the fluid pressure that the failure check adds to the stress of atom i (effective stress):
  // the cluster pressure on the particles on the faces of its cuts, 0 elsewhere
  double pore_pressure(int i) const
  {
    return (injecting() && i < (int) touched.size() && touched[i] > 0.0) ? p_cluster : 0.0;
  }
  std::vector<char> fissure_wet;
  double *wet;                    // per atom (grown with the atoms)
  std::vector<double> touched, near_mark;
  void cluster_work(int nall);    // touched, near_mark: nall zeros
  enum CommField { COMM_WET = 0, COMM_TOUCHED = 1, COMM_NEAR = 2 };
  void forward_marks(int which);
  void reverse_marks(int which);    // max onto the owners
  // the cluster's opening (summed over ranks, from the face pairs of its cuts), every step
  void set_cluster_volume(double v, bool setup);

 protected:
  std::vector<int> named;          // the fissures of the fix's 'pressure' keywords (0-based), in order
  std::vector<double> target;      // their prescribed pressures (Pa)
  double t_ramp;                   // ramp time (s)
  double t_start;                  // the pair style's time at the fix's first step (< 0: not yet)
  std::vector<double> p_now;       // pressure of every fissure this step
  std::vector<double> volume;      // volume of every fissure's opening (m^3; 2D m^2 per unit thickness)
  std::vector<double> p_last;      // pressures of the step the volumes were last measured
  double work;
  // injection
  int inject_fissure;    // 0-based; -1: none
  double q_inject;       // injection rate (m^3/s; 2D m^2/s per unit thickness)
  double k_fluid;        // bulk modulus (Pa)
  double v_storage;      // storage volume (m^3; 2D m^2)
  double p_cluster;      // pressure of the cluster this step
  double v_cluster;      // its opening, measured at the last force pass
  double v_injected;     // Q0 (t - t_start)
  int p_ready;           // p_cluster was set (a setup keeps it: restarts and split runs continue it)
  int comm_which;
  int count_wet() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
