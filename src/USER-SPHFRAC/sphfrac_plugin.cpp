/* ----------------------------------------------------------------------
   USER-SPHFRAC: entry point of the LAMMPS plugin (plugin load sphfracplugin.so)
------------------------------------------------------------------------- */

#include "sphfrac_register.h"

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  SPHFRAC_NS::register_styles(lmp, handle, (lammpsplugin_regfunc) regfunc);
}
