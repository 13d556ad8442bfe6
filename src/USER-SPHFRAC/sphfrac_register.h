/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: registration of all package styles through the LAMMPS
   plugin interface (used by the plugin and by the bundled executable).
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_REGISTER_H
#define LMP_SPHFRAC_REGISTER_H

#include "lammpsplugin.h"

namespace SPHFRAC_NS {
static constexpr const char *PACKAGE_VERSION = "0.1.0";
// calls regfunc(plugin, lmp) once per style of the package
void register_styles(void *lmp, void *handle, lammpsplugin_regfunc regfunc);
}    // namespace SPHFRAC_NS

#endif
