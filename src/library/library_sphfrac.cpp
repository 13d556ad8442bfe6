/* ----------------------------------------------------------------------
   USER-SPHFRAC: liblammps_sphfrac.so, the LAMMPS C library with the package
   built in.

   A thin library on top of the project's liblammps.so: it defines the three
   functions of the LAMMPS library interface that create an instance
   (lammps_open, lammps_open_no_mpi, lammps_open_fortran); each calls the
   function of that name in liblammps.so and then adds the package's styles
   to the style tables of the new instance, as a package compiled into LAMMPS
   has them. Every other lammps_* function resolves to liblammps.so, a
   dependency of this library. LAMMPS' Python module loads it with
   lammps(name="sphfrac") when it lies next to the module as
   liblammps_sphfrac.so (CMakeLists.txt puts it there); a C program may link
   it instead of liblammps.so.

   The styles go into the tables of the instance only, not into LAMMPS'
   process-wide plugin list: any number of instances, one after the other or
   at the same time, have them, and 'plugin load sphfracplugin.so' still
   works on top (it overrides them, with LAMMPS' warning).
------------------------------------------------------------------------- */

#include "sphfrac_register.h"

#include "force.h"
#include "lammps.h"
#include "modify.h"

#include <mpi.h>
#include <dlfcn.h>
#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace LAMMPS_NS;

namespace {

// regfunc for SPHFRAC_NS::register_styles: the style into the tables of one instance
void add_to_instance(lammpsplugin_t *plugin, void *ptr)
{
  auto lmp = static_cast<LAMMPS *>(ptr);
  if (strcmp(plugin->style, "pair") == 0) {
    (*lmp->force->pair_map)[plugin->name] = (Force::PairCreator) plugin->creator.v1;
  } else if (strcmp(plugin->style, "fix") == 0) {
    (*lmp->modify->fix_map)[plugin->name] = (Modify::FixCreator) plugin->creator.v2;
  } else if (strcmp(plugin->style, "compute") == 0) {
    (*lmp->modify->compute_map)[plugin->name] = (Modify::ComputeCreator) plugin->creator.v2;
  } else {
    // register_styles has only these three kinds: a new kind must be added here
    fprintf(stderr, "liblammps_sphfrac: no table for %s style %s\n", plugin->style, plugin->name);
    abort();
  }
}

// the function of that name in liblammps.so (the next definition after this library)
template <typename F> F next_definition(const char *name)
{
  dlerror();
  void *sym = dlsym(RTLD_NEXT, name);
  if (sym == nullptr) {
    const char *why = dlerror();
    fprintf(stderr, "liblammps_sphfrac: %s not found in the LAMMPS library: %s\n", name,
            why ? why : "no definition after liblammps_sphfrac");
    abort();
  }
  return reinterpret_cast<F>(sym);
}

// LAMMPS' lammps_open_no_mpi and lammps_open_fortran call lammps_open, which may resolve to the
// definition below: the styles are added once, by the outermost call
thread_local int depth = 0;

void *with_styles(void *handle)
{
  if (handle != nullptr && depth == 0) SPHFRAC_NS::register_styles(handle, nullptr, &add_to_instance);
  return handle;
}

}    // namespace

extern "C" {

void *lammps_open(int argc, char **argv, MPI_Comm comm, void **ptr)
{
  static auto real = next_definition<void *(*) (int, char **, MPI_Comm, void **)>("lammps_open");
  ++depth;
  void *handle = real(argc, argv, comm, ptr);
  --depth;
  return with_styles(handle);
}

void *lammps_open_no_mpi(int argc, char **argv, void **ptr)
{
  static auto real = next_definition<void *(*) (int, char **, void **)>("lammps_open_no_mpi");
  ++depth;
  void *handle = real(argc, argv, ptr);
  --depth;
  return with_styles(handle);
}

void *lammps_open_fortran(int argc, char **argv, int f_comm)
{
  static auto real = next_definition<void *(*) (int, char **, int)>("lammps_open_fortran");
  ++depth;
  void *handle = real(argc, argv, f_comm);
  --depth;
  return with_styles(handle);
}
}
