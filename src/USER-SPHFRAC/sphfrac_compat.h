/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: the one place for LAMMPS API differences between the
   29Sep2021 release and current releases.

   LAMMPS_VERSION_NUMBER (YYYYMMDD) is derived from the LAMMPS version.h
   at configure time (CMake) or by Install.sh (make); without it, the
   29Sep2021 API is assumed.
------------------------------------------------------------------------- */

#ifndef LMP_SPHFRAC_COMPAT_H
#define LMP_SPHFRAC_COMPAT_H

#include "comm.h"
#include "domain.h"
#include "modify.h"
#include "neighbor.h"

// the make build (Install.sh) writes sphfrac_version.h into LAMMPS' src/
#if !defined(LAMMPS_VERSION_NUMBER) && defined(__has_include)
#if __has_include("sphfrac_version.h")
#include "sphfrac_version.h"
#endif
#endif
#ifndef LAMMPS_VERSION_NUMBER
#define LAMMPS_VERSION_NUMBER 20210929
#endif

namespace SPHFRAC_NS {

// default (half, newton per newton_pair) pair neighbor list request
template <class PairT>
inline void request_half_list(LAMMPS_NS::Neighbor *neighbor, PairT *pair, int instance_me)
{
#if LAMMPS_VERSION_NUMBER >= 20220324
  (void) instance_me;
  neighbor->add_request(pair);
#else
  neighbor->request(pair, instance_me);
#endif
}

// forward / reverse communication of pair and fix per-atom data
template <class PairT> inline void forward_comm_pair(LAMMPS_NS::Comm *comm, PairT *pair)
{
#if LAMMPS_VERSION_NUMBER >= 20220324
  comm->forward_comm(pair);
#else
  comm->forward_comm_pair(pair);
#endif
}

template <class PairT> inline void reverse_comm_pair(LAMMPS_NS::Comm *comm, PairT *pair)
{
#if LAMMPS_VERSION_NUMBER >= 20220324
  comm->reverse_comm(pair);
#else
  comm->reverse_comm_pair(pair);
#endif
}

template <class FixT> inline void forward_comm_fix(LAMMPS_NS::Comm *comm, FixT *fix)
{
#if LAMMPS_VERSION_NUMBER >= 20220324
  comm->forward_comm(fix);
#else
  comm->forward_comm_fix(fix);
#endif
}

template <class FixT> inline void reverse_comm_fix(LAMMPS_NS::Comm *comm, FixT *fix)
{
#if LAMMPS_VERSION_NUMBER >= 20220324
  comm->reverse_comm(fix);
#else
  comm->reverse_comm_fix(fix);
#endif
}

// minimum image convention (FLERR argument required since 12Jun2025)
#if LAMMPS_VERSION_NUMBER >= 20250612
#define SPHFRAC_MINIMUM_IMAGE(domain, dx, dy, dz) (domain)->minimum_image(FLERR, dx, dy, dz)
#else
#define SPHFRAC_MINIMUM_IMAGE(domain, dx, dy, dz) (domain)->minimum_image(dx, dy, dz)
#endif

// fix lookup by ID: returns nullptr if absent (get_fix_by_id() from the 2022 Modify API on;
// find_fix() is deprecated and later removed)
inline LAMMPS_NS::Fix *find_fix(LAMMPS_NS::Modify *modify, const std::string &id)
{
#if LAMMPS_VERSION_NUMBER >= 20220623
  return modify->get_fix_by_id(id);
#else
  const int ifix = modify->find_fix(id);
  return (ifix < 0) ? nullptr : modify->fix[ifix];
#endif
}

}    // namespace SPHFRAC_NS

#endif
