/* ----------------------------------------------------------------------
   USER-SPHFRAC: LAMMPS executable with the package built in.
   Same command line as LAMMPS' lmp; the package styles are registered
   before the input is read.
------------------------------------------------------------------------- */

#include "sphfrac_register.h"

#include "input.h"
#include "lammps.h"
#include "plugin.h"

#include <mpi.h>
#include <dlfcn.h>
#include <cstdio>
#include <exception>

#if defined(LAMMPS_EXCEPTIONS)
#include "exceptions.h"
#endif

using namespace LAMMPS_NS;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  MPI_Comm comm = MPI_COMM_WORLD;
  int rc = 0;
#if defined(LAMMPS_EXCEPTIONS)
  try {
#endif
    auto lammps = new LAMMPS(argc, argv, comm);
    // registered through the plugin interface; the handle of the executable itself
    // keeps LAMMPS' plugin bookkeeping (dlclose at exit) valid
    SPHFRAC_NS::register_styles(lammps, dlopen(nullptr, RTLD_LAZY), &plugin_register);
    lammps->input->file();
    delete lammps;
#if defined(LAMMPS_EXCEPTIONS)
  } catch (LAMMPSAbortException &ae) {
    // the message is already in the screen buffer: flush it before the abort discards it
    fflush(stdout);
    fflush(stderr);
    (void) ae;    // its universe is MPI_COMM_WORLD here (the accessor differs between versions)
    MPI_Abort(comm, 1);
  } catch (LAMMPSException &e) {
    rc = 1;
  } catch (std::exception &e) {
    fprintf(stderr, "ERROR: %s\n", e.what());
    MPI_Abort(comm, 1);
  }
#endif
  MPI_Barrier(comm);
  MPI_Finalize();
  return rc;
}
