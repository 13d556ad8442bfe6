/* ----------------------------------------------------------------------
   USER-SPHFRAC: registration of the package styles
------------------------------------------------------------------------- */

#include "sphfrac_register.h"

#include "compute_sphfrac_status.h"
#include "fix_sphfrac_fluid.h"
#include "fix_sphfrac_insitu.h"
#include "fix_sphfrac_print.h"
#include "fix_sphfrac_platen.h"
#include "fix_sphfrac_pull.h"
#include "fix_sphfrac_viscous.h"
#include "pair_sphfrac.h"
#if defined(SPHFRAC_HAVE_OMP)
#include "pair_sphfrac_omp.h"
#endif

#include "version.h"

using namespace LAMMPS_NS;


static Pair *pair_sphfrac_creator(LAMMPS *lmp)
{
  return new PairSPHFrac(lmp);
}

#if defined(SPHFRAC_HAVE_OMP)
static Pair *pair_sphfrac_omp_creator(LAMMPS *lmp)
{
  return new PairSPHFracOMP(lmp);
}
#endif

static Fix *fix_sphfrac_pull_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixSPHFracPull(lmp, argc, argv);
}

static Fix *fix_sphfrac_print_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixSPHFracPrint(lmp, argc, argv);
}

static Fix *fix_sphfrac_platen_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixSPHFracPlaten(lmp, argc, argv);
}

static Fix *fix_sphfrac_fluid_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixSPHFracFluid(lmp, argc, argv);
}

static Fix *fix_sphfrac_insitu_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixSPHFracInsitu(lmp, argc, argv);
}

static Fix *fix_sphfrac_viscous_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixSPHFracViscous(lmp, argc, argv);
}

static Compute *compute_sphfrac_status_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeSPHFracStatus(lmp, argc, argv);
}

void SPHFRAC_NS::register_styles(void *lmp, void *handle, lammpsplugin_regfunc regfunc)
{
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "USER-SPHFRAC developers";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "sphfrac";
  plugin.info = "USER-SPHFRAC pair style sphfrac v0.1.0";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &pair_sphfrac_creator;
  (*regfunc)(&plugin, lmp);

#if defined(SPHFRAC_HAVE_OMP)
  plugin.style = "pair";
  plugin.name = "sphfrac/omp";
  plugin.info = "USER-SPHFRAC pair style sphfrac/omp (OpenMP threads) v0.1.0";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &pair_sphfrac_omp_creator;
  (*regfunc)(&plugin, lmp);
#endif

  plugin.style = "fix";
  plugin.name = "sphfrac/pull";
  plugin.info = "USER-SPHFRAC fix style sphfrac/pull v0.1.0";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_sphfrac_pull_creator;
  (*regfunc)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "sphfrac/print";
  plugin.info = "USER-SPHFRAC fix style sphfrac/print v0.1.0";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_sphfrac_print_creator;
  (*regfunc)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "sphfrac/platen";
  plugin.info = "USER-SPHFRAC fix style sphfrac/platen v0.1.0";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_sphfrac_platen_creator;
  (*regfunc)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "sphfrac/fluid";
  plugin.info = "USER-SPHFRAC fix style sphfrac/fluid v0.1.0";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_sphfrac_fluid_creator;
  (*regfunc)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "sphfrac/insitu";
  plugin.info = "USER-SPHFRAC fix style sphfrac/insitu v0.1.0";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_sphfrac_insitu_creator;
  (*regfunc)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "sphfrac/viscous";
  plugin.info = "USER-SPHFRAC fix style sphfrac/viscous v0.1.0";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &fix_sphfrac_viscous_creator;
  (*regfunc)(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "sphfrac/status";
  plugin.info = "USER-SPHFRAC compute style sphfrac/status v0.1.0";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &compute_sphfrac_status_creator;
  (*regfunc)(&plugin, lmp);
}
