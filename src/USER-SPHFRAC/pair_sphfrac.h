/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: pair_style sphfrac
   Updated-Lagrangian solid SPH (Hooke + Jaumann) with a failure flag kappa
   multiplying the kernel (I = kappa W) and Mohr-Coulomb failure with a
   tension cut-off.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sphfrac,PairSPHFrac);
// clang-format on
#else

#ifndef LMP_PAIR_SPHFRAC_H
#define LMP_PAIR_SPHFRAC_H

#include "pair.h"

#include <functional>
#include <string>
#include <vector>

namespace SPHFRAC_NS {
struct FailureParams;
struct FailureModel;
enum KernelType : int;    // sphfrac_kernels.h
enum Planar : int;        // sphfrac_physics.h
struct HeteroField;
struct FaceLaw;
}    // namespace SPHFRAC_NS

namespace LAMMPS_NS {

// The class is defined over several files, by responsibility: pair_sphfrac.cpp (the core: init,
// the per-atom state, compute() and the drivers of its passes, communication, the clock),
// pair_sphfrac_settings.cpp (pair_style, pair_coeff, init_one, restart), pair_sphfrac_cuts.cpp
// (fissure file, fissure and crack cuts), pair_sphfrac_nearlist.cpp (the near list),
// pair_sphfrac_nonlocal.cpp (the non-local failure), pair_sphfrac_checks.cpp (input and stability
// checks) and the pair loops of pair_sphfrac_loops.h.
class PairSPHFrac : public Pair {
 public:
  PairSPHFrac(class LAMMPS *);
  ~PairSPHFrac() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // names of the per-atom fields kept in the internal fix property/atom
  static constexpr const char *STATE_FIX_ID = "SPHFRAC_STATE";
  // the per-atom strength factor of the heterogeneous material (keyword hetero), d_fstrength
  static constexpr const char *HETERO_FIX_ID = "SPHFRAC_HETERO";

  // the values of the pair_style keywords correct and dtcheck; restart files store them as these
  // integers, and the word tables of pair_sphfrac_settings.cpp are indexed by them
  enum class Correction : int {
    NONE = 0,        // correct no
    VELOCITY = 1,    // correct yes: the velocity gradient
    FULL = 2         // correct full: the velocity gradient and the momentum equation
  };
  enum class DtCheck : int {
    NONE = 0,    // dtcheck no
    WARN = 1,    // a time step above the stable estimate is a warning
    ERROR = 2    // ... an error
  };

 protected:
  // global settings
  double h;             // smoothing length (support radius is 2h)
  SPHFRAC_NS::KernelType kernel;
  SPHFRAC_NS::Planar planar;    // the stress state of the loops (from the dimension and plane)
  SPHFRAC_NS::Planar plane;     // the plane keyword: PLANE_STRESS or PLANE_STRAIN (2D only)
  double alpha, beta;   // Monaghan artificial viscosity
  double eps_as;        // artificial stress strength epsilon
  double npow;          // artificial stress exponent n
  Correction correct;   // kernel-gradient correction
  int failure_on;       // failure checks enabled
  const SPHFRAC_NS::FailureModel *fmodel;    // failure criterion (sphfrac_failure_models.h registry)
  double crackcut;      // half extent of the crack plane of a failed particle in spacings (0 = off)
  double contact;       // compression-only contact stiffness factor (0 = off)
  double faces;         // crack-face contact of cut pairs (sphfrac_crackface.h): stiffness factor (0 = off)
  double cfl;           // Courant number for the stable time step
  DtCheck dtcheck;      // what a time step above the stable estimate is
  int energycheck;      // stop when the kinetic energy exceeds what the grips put in
  // simulated time of this pair style (kept across restarts, independent of LAMMPS' 'time',
  // which restarts from 0 or from the run start in some LAMMPS versions):
  // time = clock_t0 + (step - clock_step0) * clock_dt, rebased whenever dt or the step count jumps
  double clock_t0;
  bigint clock_step0, clock_last;
  double clock_dt;
  std::string failgroup;
  int failbit;
  // heterogeneous strength (sphfrac_hetero.h): Weibull index m (0 = homogeneous), correlation
  // length of the field, its seed; the field, the per-atom factor's index and the smallest factor
  // of all atoms (the non-local pre-selection of candidates compares with sigma_t * fmin)
  double hetero_m, hetero_corr, hetero_seed;
  SPHFRAC_NS::HeteroField *hfield;
  int idx_fstr;
  double hetero_fmin;
  int comm_fstr;    // forward comm of the factors only
  void create_hetero_fix();
  void hetero_setup();
  // the factors of the local + ghost atoms, nullptr for the homogeneous material
  const double *strength_factors() const;
  std::vector<double> seg;    // fissures: segstride numbers each, 4 (x1 y1 x2 y2) or 7 (3D disc)
  int segstride;              // 4 = 2D segments, 7 = discs (cx cy cz nx ny nz R)

  // per-type material
  double *rho0, *youngs, *poisson;
  SPHFRAC_NS::FailureParams *fpar;    // failure coefficients per type, of the criterion fmodel
  int *prefailed;
  double *friction, *cohesion;    // crack faces: Coulomb friction coefficient and cohesion (Pa) per type
  double *lam, *shear, *cp, *dp;
  // per type pair: W at the initial spacing, its inverse, alpha x mean sound speed
  double **w_spacing, **inv_w_spacing, **alpha_c_mean;

  // derived
  double dt_stable, cpmax;
  int dim;

  // per-atom work arrays (local + ghost)
  int nmax;
  double *acc;    // per atom L (dim x dim), M (symmetric, dim (dim + 1) / 2), drho, contiguous, stride acc_stride()
  double **Bg;    // correct full: B = M^-1 where usable, else the identity, 9 per atom (local + ghost)
  double **vsetup;    // half-step velocities of the last step, used at setup
  int comm_vh;        // forward comm includes the half-step velocities
  int comm_corr;      // correct full: 1 = forward comm of Bg only, reverse comm of Mg only
  // 3D artificial stress of the local atoms, computed by the stress update of this step from the
  // eigenvalues of its failure check where it needs them (6 per atom, layout of s) and reused by
  // the force pass; rstore_ok[i] = 1 where stored for atom i, rstore_on = 1 once the update of this
  // step ran
  double *rstore;
  unsigned char *rstore_ok;
  int rstore_on;
  bool rstore_wanted() const { return dim == 3 && eps_as > 0.0; }

  // per-pair fissure cuts, aligned with the half neighbor list
  std::vector<int> pairoff;
  std::vector<unsigned char> paircut;
  // crack faces (pair_sphfrac_faces.cpp, sphfrac_crackface.h), where faces or fix sphfrac/fluid are
  // on: per list entry the cut that makes it a face pair (facewho: fissure index >= 0, a cracked
  // particle k as -(k + 2), FACE_NONE), the face pairs as a list (face_ii, face_jj: entry ii, list
  // position jj), the face law of each pair of types (type i * (ntypes + 1) + type j), the per-pair
  // history (fix NEIGH_HISTORY, FACE_HISTORY values per pair: the reference relative position
  // X_ij, the slip of the last step and of this one) and the fluid fix
  static constexpr int FACE_NONE = -1;
  static constexpr int FACE_HISTORY = 9;
  std::vector<int> facewho, face_ii, face_jj;
  std::vector<SPHFRAC_NS::FaceLaw> facelaw;
  std::vector<double> face_volume;
  class FixNeighHistory *face_history;
  class FixSPHFracFluid *fluid;
  bool faces_on() const { return faces > 0.0 || fluid != nullptr; }
  void faces_init();
  // the initial positions of the atoms (fix property/atom of its own, restored from a restart file;
  // set at the first init that finds an atom without them): the reference of the opening that
  // the volume of a wet crack cut counts (sphfrac_crackface.h); only with fix sphfrac/fluid
  // inject, failure and crack cuts (idx_x0[0] < 0 otherwise)
  static constexpr const char *INITIAL_FIX_ID = "SPHFRAC_INITIAL";
  int idx_x0[3], idx_x0set;
  void initial_positions_init();
  // per atom (local + ghost): the sum of the area shares of the face pairs of its crack cut, then
  // the factor crack_face_scale() of the fluid's force and volume on them (set by faces_prepare
  // with fix sphfrac/fluid inject and crack cuts, empty otherwise)
  std::vector<double> crack_scale;
  int comm_crackscale;    // forward / reverse comm of crack_scale only
  void crack_face_scales();
  bool face_pair_area(int i, int j, const double *d, double r2, const double *hv, const double *nraw, double *n,
                      double &a) const;
  void build_face_list();
  void faces_prepare(int setup);
  void faces_measure();
  // the unnormalised normal of the cut of a face pair: fissure segment/disc who >= 0, else the crack
  // normal of failed particle -(who + 2)
  void face_cut_normal(int who, double *nraw) const;
  void fluid_cluster(int setup);    // the cluster of fix sphfrac/fluid inject (pair_sphfrac_cluster.cpp)
  template <int DIM> void face_pair_force(int i, int j, int ii, int jj, const double *d, double r2, double Vi,
                                          double Vj, int itype, int jtype, double *fp);
  // the interacting (kernel) pairs of this step's rate loop, compacted per list entry ii at
  // pair_start[ii] .. pair_start[ii] + pair_count[ii] - 1 in list order (pair_start[ii] <=
  // pairoff[ii]: the pairs of a block of entries follow each other): neighbour index, list
  // position (kept only with cuts or contact), W, (dW/dr)/r
  std::vector<int> pair_count, pair_start, pair_j, pair_list_pos;
  std::vector<double> pair_w, pair_dw_over_r;
  // per-atom records (local + ghost) streamed by the pair loops, packed once per step:
  // rate loop x, v, m/rho, m; force loop x, v, rho, m, s/rho^2, artificial stress
  // (rate_records, force_records: the first 64-byte aligned element of each, where the records
  // start)
  std::vector<double> rate_record_store, force_record_store;
  double *rate_records, *force_records;
  // correct full: x, y, z, m/rho (0 where not intact) of every atom after the update
  std::vector<double> corr_rec;
  double *corr_pk;
  int cache_valid;                // pair_w/pair_dw_over_r hold this step's values
  int bonds_stale;                // a particle of the compacted pairs failed since the rate loop
  int list_epoch;                 // counts the rebuilds of the per-pair arrays (new neighbor list)
  // the list entries the rate loop looks at: those closer than the support 2h plus a margin at
  // the last build, near_j (index) and near_pos (list position) at near_off[ii] ..; built again
  // with the neighbor list and when an intact particle moved more than half the margin since
  // (then no entry left out can have come inside the support).  Where the margin leaves nothing
  // out (near_all) the positions are not watched.  The pairs cut by a fissure or crack are left
  // out too (the rate loop's test, once per build instead of every step; built again when the
  // crack cuts change); the whole list (SPHFRAC_NEARLIST=off) keeps them, and the rate loop
  // tests them there.
  std::vector<int> near_off, near_j, near_pos;
  std::vector<double> near_x0;
  int near_epoch, near_all, near_enabled;    // near_enabled 0: environment SPHFRAC_NEARLIST=off
  int near_cuts;                             // the near list leaves out the cut pairs
  double near_builds;    // (count; extract("near_builds"))
  // (pair_sphfrac_nearlist.cpp)
  void update_near_list();
  bool near_moved() const;

  // indices of custom per-atom fields
  int idx_rho, idx_s[6], idx_mode, idx_tfail, idx_kappa, idx_vh[3], idx_cn[3];

  // non-local failure (pair_sphfrac_nonlocal.cpp): per-atom principal stresses of the step, own
  // cell bins of local + ghost atoms
  double radius_max;      // largest averaging radius of all types
  double sigt_min;        // smallest tensile strength of all types
  std::vector<double> s1loc, s3loc;
  // intact atoms packed in bin order (CSR: bin b holds packed[binstart[b] .. binstart[b+1]-1])
  // s1 = largest principal stress, elig = may fail (failgroup), tag = tie-break of the localisation
  struct PackedAtom {
    double x[3], m, rho, s[6], s1;
    double q;     // failure nonlocal/shear: Mohr-Coulomb shear ratio relative to the strength (else 0)
    double pf;    // fluid pressure on the particle as a face of a pressurised cut (effective stress)
    tagint tag;
    int idx, elig;
  };
  std::vector<PackedAtom> packed;
  std::vector<int> binstart, candidate;
  std::vector<unsigned char> cand_thr;    // candidate marks of each work piece (pieces x nlocal)
  // localisation: local + ghost atoms chosen by a triggered particle (ghost marks are summed onto
  // their owners by a reverse comm while comm_chosen is set)
  std::vector<double> chosen;
  std::vector<std::vector<int>> chosen_thr;    // atoms chosen in each work piece (merged in order)
  // failure nonlocal/shear: the same for the choices of the shear triggers (comm_chosen = 2 sends both)
  std::vector<double> chosen_shear;
  std::vector<std::vector<int>> chosen_shear_thr;
  int comm_chosen;
  double binlo[3], binsize;
  int nbin[3];
  // crack cuts: number of cracked particles (local + ghost) when the cuts were last built
  int ncracked_built;
  int recheck_cuts;    // cuts may have changed since the rate loop (force loop re-reads them)
  // wall-clock seconds spent (this rank, since the pair style was defined): whole compute(), the
  // non-local failure checks, the crack cuts; see compute sphfrac/status
  double time_compute, time_nonlocal, time_crackcut;

  double elapsed_time() const;
  void sync_clock(bigint done_step);
  int clock_restored;    // the clock came from a restart file: a re-issued pair_style keeps it

  // resumed runs: every setting a restart file keeps, by name (key: exact value, shown: as the
  // input gives it), taken at read_restart and compared at the first init with the settings then
  // in force (pair_style / pair_coeff re-issued after read_restart): a changed material, failure
  // or discretisation setting is an error, a changed numerical control (cfl, dtcheck) is applied
  // and logged (pair_sphfrac_settings.cpp)
  struct NamedSetting {
    std::string name, key, shown;
  };
  std::vector<NamedSetting> restart_ref;
  int restart_check;
  int restart_format;    // format version of the restart file read (read_restart_settings)
  std::vector<NamedSetting> restart_settings() const;
  void check_resumed_settings();
  void restart_values(double *dvals, int *ivals) const;
  void type_values(int i, double *vals) const;
  void allocate();
  // (pair_sphfrac.cpp)
  void grow_work();
  void create_state_fix();
  void find_state_fields();
  void init_new_atoms();

  // input and stability checks (pair_sphfrac_checks.cpp, sphfrac_checks.h): kappa values and an all-failed start at init,
  // particle spacing vs h and mass at the first setup, energy balance every step
  int spacing_checked;
  double energy_ref, work_ref;
  // this step's energy sums (energy_sums of the local atoms), taken by the serial force pass on the
  // way; esum_ready says they are this step's
  double esum_pack[3];
  int esum_ready;
  std::vector<class FixSPHFracPull *> pulls;
  std::vector<class FixSPHFracPlaten *> platens;
  std::vector<class FixSPHFracInsitu *> insitu;    // initial stress of new atoms (fix sphfrac/insitu)
  void check_atoms();
  void check_spacing();
  void check_energy();
  void energy_sums(int from, int to, double loc[3]);
  virtual void energy_local(double loc[3]);
  double grip_energy(double &work) const;
  // fissure file, fissure and crack cuts (pair_sphfrac_cuts.cpp)
  void read_fissure_file(const std::string &);
  void build_pair_cuts();
  int count_cracked();
  void build_crack_cuts();
  // the non-local failure (pair_sphfrac_nonlocal.cpp; instances for DIM 2 and 3)
  void bin_atoms(double cut);
  template <int DIM> void nonlocal_failure();
  // (pair_sphfrac.cpp)
  void ensure_ghost_cutoff();
  void fail_atom(int i, int newmode, const double s[6], double time);

  // the step's three passes; the OpenMP style (pair_sphfrac_omp.cpp) overrides the drivers and
  // runs the range functions on per-thread pieces
  virtual void run_rate();
  virtual void run_update();
  virtual void run_force(double **v);
  // per-atom work split over threads (the OpenMP style overrides these): f(from, to, piece) on
  // contiguous pieces of 0 .. n-1, piece 0 first; here one piece, on this thread.  A loop body
  // that writes only its own atoms gives the same results for any split; sums are kept per
  // piece and added in piece order.
  virtual int work_pieces() const { return 1; }
  virtual void for_pieces(int n, const std::function<void(int, int, int)> &f) { f(0, n, 0); }
  // the sums pairs(iifrom, iito, a) over the list entries into the accumulators acc (zeroed first,
  // ntotal atoms); here all entries on this thread, directly into acc
  virtual void accumulate_pairs(const std::function<void(int, int, double *)> &pairs);
  int acc_stride() const;
  void rate_prepare();
  // the rate records of atoms from .. to-1; in the same pass the half-step velocities of those
  // below vh_to (d_vh*) and, with zero, the accumulator rows of those below zero_to
  void rate_pack_range(int from, int to, int vh_to = 0, double *zero = nullptr, int zero_to = 0);
  void rate_zero_range(double *a, int from, int to);
  void rate_range(int iifrom, int iito, double *a, bool accumulate);
  void update_begin();
  int update_range(int from, int to, double &lmax_bad);
  void update_finish();
  void blowup_error(int i, double lmax);
  // the force records' storage and the kernel cache; with find_stale also bonds_stale (else 0: the
  // caller finds it with stale_bonds_in() over all atoms)
  void force_prepare(bool find_stale = true);
  int stale_bonds_in(int from, int to) const;
  void ensure_kernel_cache();
  template <int DIM> void correction_pass();
  template <int DIM, int ISA> void correction_pairs(int iifrom, int iito, double *a);
  void correction_pack(int from, int to);
  // records of atoms from .. to-1; with esum also energy_sums() of those below esum_to, added to
  // esum in atom order (the same bits)
  void force_pack_range(int from, int to, double **v, double *esum = nullptr, int esum_to = 0);
  int force_range(int iifrom, int iito, double *f, void *thr);
  void nonfinite_error(int i);
  virtual void tally_pair(int i, int j, int nlocal, int newton, double fx, double fy, double fz, double dx,
                          double dy, double dz, void *thr);
  template <int DIM, int ISA> void rate_pack(int from, int to, int vh_to, double *zero, int zero_to);
  template <int DIM, int NEWTON, int CUTS, int ACC, int ISA> void rate_pairs(int iifrom, int iito, double *a);
  template <int DIM, int ISA> int update_state(int from, int to, double &lmax_bad);
  template <int DIM, int FULL, int ISA> void force_pack(int from, int to, double **v, double *esum, int esum_to);
  template <int DIM, int NEWTON, int AS, int FULL, int TALLY, int ISA>
  int force_pairs(int iifrom, int iito, double *f, void *thr);
  template <int DIM, int NEWTON, int AS, int FULL, int ISA> int force_pass(int iifrom, int iito, double *f, void *thr);
  // Instruction sets of the pair loops: the template argument of the loops in
  // pair_sphfrac_loops.h (which test it where an ISA has a body of its own)
  enum IsaId : int { ISA_GENERIC = 0, ISA_AVX2 = 1, ISA_AVX2FMA = 2, ISA_AVX512 = 3 };
  // the lanes of the rate sums per instruction set (RateLanes, sphfrac_pair_terms.h): two in the
  // default loops (any processor: SSE2 on x86-64, NEON on ARM64; one lane computes the same bits
  // in 1.14x the time), four with AVX2 (a rate record as two quadruples), eight in 3D
  // with AVX-512 (a 3D record as one octuple; the 2D record of 6 values stays on four)
  template <int DIM, int ISA> static constexpr int rate_lanes()
  {
    return (ISA == ISA_GENERIC) ? 2 : ((ISA == ISA_AVX512 && DIM == 3) ? 8 : 4);
  }
  // One set of pair loops: the range functions of pair_sphfrac_loops.h instantiated for one
  // instruction set, in a unit of its own (sphfrac_isa_unit.h) or, for the build's default
  // target, in pair_sphfrac.cpp.  The passes call the chosen set through these pointers; the
  // sets are listed once, in loop_sets() (pair_sphfrac.cpp), in order of preference.
  struct LoopSet {
    IsaId id;
    const char *name;       // value of the environment variable SPHFRAC_ISA
    const char *log;        // what the log says when the set is chosen
    const char *needs;      // what the processor must have (error messages)
    bool compiled;          // false: the unit compiled the default target (never chosen)
    bool (*cpu_has)();      // whether this processor runs the set
    void (PairSPHFrac::*rate_pack_range)(int, int, int, double *, int);
    void (PairSPHFrac::*rate_range)(int, int, double *, bool);
    int (PairSPHFrac::*update_range)(int, int, double &);
    void (PairSPHFrac::*force_pack_range)(int, int, double **, double *, int);
    int (PairSPHFrac::*force_range)(int, int, double *, void *);
    void (PairSPHFrac::*correction_range)(int, int, double *);
  };
  // the set of each unit (one function per unit, defined by it)
  static const LoopSet &loops_generic();
  static const LoopSet &loops_avx2();
  static const LoopSet &loops_fma();
  static const LoopSet &loops_avx512();
  // every set, least preferred first; SPHFRAC_ISA=auto takes the last one compiled and supported
  static const std::vector<const LoopSet *> &loop_sets();
  const LoopSet *loops;    // chosen at init (choose_isa)
  void choose_isa();
  template <int ISA> void rate_range_isa(int iifrom, int iito, double *a, bool accumulate);
  template <int ISA> int force_range_isa(int iifrom, int iito, double *f, void *thr);
  template <int ISA> void rate_pack_range_isa(int from, int to, int vh_to, double *zero, int zero_to);
  template <int ISA> int update_range_isa(int from, int to, double &lmax_bad);
  template <int ISA> void force_pack_range_isa(int from, int to, double **v, double *esum, int esum_to);
  template <int ISA> void correction_range_isa(int iifrom, int iito, double *a);
  // the LoopSet of the instances for ISA (pointers to the range functions of pair_sphfrac_loops.h).
  // Defined here, before any unit's target switch: it runs on every processor
  template <int ISA>
  static LoopSet make_loop_set(const char *name, const char *log, const char *needs, bool compiled,
                               bool (*cpu_has)())
  {
    return LoopSet{static_cast<IsaId>(ISA),
                   name,
                   log,
                   needs,
                   compiled,
                   cpu_has,
                   &PairSPHFrac::rate_pack_range_isa<ISA>,
                   &PairSPHFrac::rate_range_isa<ISA>,
                   &PairSPHFrac::update_range_isa<ISA>,
                   &PairSPHFrac::force_pack_range_isa<ISA>,
                   &PairSPHFrac::force_range_isa<ISA>,
                   &PairSPHFrac::correction_range_isa<ISA>};
  }
};

}    // namespace LAMMPS_NS

#endif
#endif
