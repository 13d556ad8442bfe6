# Build USER-SPHFRAC into a LAMMPS CMake build (static styles, no plugin):
#   echo "include(/path/to/USER-SPHFRAC/cmake/USER-SPHFRAC.cmake)" >> /path/to/lammps/cmake/CMakeLists.txt
#   cmake -S /path/to/lammps/cmake -B build-lammps ... && cmake --build build-lammps
# The file adds the package sources to the 'lammps' target, registers the styles and regenerates
# LAMMPS' style headers (so it must come after the lammps target and LAMMPS' own style registration).
set(SPHFRAC_PKG_DIR "${CMAKE_CURRENT_LIST_DIR}/../src/USER-SPHFRAC")
get_filename_component(SPHFRAC_PKG_DIR "${SPHFRAC_PKG_DIR}" ABSOLUTE)

target_sources(lammps PRIVATE
  ${SPHFRAC_PKG_DIR}/pair_sphfrac.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_settings.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_cuts.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_nearlist.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_nonlocal.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_avx2.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_fma.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_avx512.cpp
  ${SPHFRAC_PKG_DIR}/fix_sphfrac_pull.cpp
  ${SPHFRAC_PKG_DIR}/fix_sphfrac_print.cpp
  ${SPHFRAC_PKG_DIR}/fix_sphfrac_platen.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_checks.cpp
  ${SPHFRAC_PKG_DIR}/compute_sphfrac_status.cpp)
target_include_directories(lammps PRIVATE ${SPHFRAC_PKG_DIR})
# pair_style sphfrac/omp with LAMMPS' OPENMP package (its header registers the style only when
# LMP_OPENMP is defined, which PKG_OPENMP does)
if(PKG_OPENMP)
  target_sources(lammps PRIVATE ${SPHFRAC_PKG_DIR}/pair_sphfrac_omp.cpp)
  message(STATUS "USER-SPHFRAC: pair_style sphfrac/omp enabled (PKG_OPENMP)")
else()
  message(STATUS "USER-SPHFRAC: pair_style sphfrac/omp skipped (LAMMPS is configured without PKG_OPENMP)")
endif()

# numeric LAMMPS version for sphfrac_compat.h
include(${CMAKE_CURRENT_LIST_DIR}/LAMMPSVersionNumber.cmake)
sphfrac_lammps_version_number("${LAMMPS_SOURCE_DIR}/version.h" _sphfrac_num)
set_property(SOURCE ${SPHFRAC_PKG_DIR}/pair_sphfrac.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_settings.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_cuts.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_nearlist.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_nonlocal.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_avx2.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_fma.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_avx512.cpp
  ${SPHFRAC_PKG_DIR}/fix_sphfrac_pull.cpp
  ${SPHFRAC_PKG_DIR}/fix_sphfrac_print.cpp ${SPHFRAC_PKG_DIR}/fix_sphfrac_platen.cpp
  ${SPHFRAC_PKG_DIR}/pair_sphfrac_checks.cpp
  ${SPHFRAC_PKG_DIR}/compute_sphfrac_status.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_omp.cpp
  APPEND PROPERTY COMPILE_DEFINITIONS LAMMPS_VERSION_NUMBER=${_sphfrac_num})
# as in this project's own build: no errno from sqrt, no trapping FP (vectorised kernel stage)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang|IntelLLVM")
  set_property(SOURCE ${SPHFRAC_PKG_DIR}/pair_sphfrac.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_settings.cpp
    ${SPHFRAC_PKG_DIR}/pair_sphfrac_cuts.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_nearlist.cpp
    ${SPHFRAC_PKG_DIR}/pair_sphfrac_nonlocal.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_avx2.cpp
    ${SPHFRAC_PKG_DIR}/pair_sphfrac_fma.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_avx512.cpp
    ${SPHFRAC_PKG_DIR}/pair_sphfrac_omp.cpp APPEND
    PROPERTY COMPILE_OPTIONS -fno-math-errno -fno-trapping-math)
endif()
# the AVX2 + FMA and AVX-512 loops: multiplies and adds fused (GCC's default for C++, stated here
# so that it holds whatever flags come with the build), see pair_sphfrac_fma.cpp
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_property(SOURCE ${SPHFRAC_PKG_DIR}/pair_sphfrac_fma.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_avx512.cpp APPEND
    PROPERTY COMPILE_OPTIONS -ffp-contract=fast)
  # GCC's note that 32-byte vectors would be passed differently with AVX: the loops pass none
  # out of line (sphfrac_simd.h)
  set_property(SOURCE ${SPHFRAC_PKG_DIR}/pair_sphfrac_avx2.cpp ${SPHFRAC_PKG_DIR}/pair_sphfrac_fma.cpp
    ${SPHFRAC_PKG_DIR}/pair_sphfrac_avx512.cpp APPEND PROPERTY COMPILE_OPTIONS -Wno-psabi)
endif()

RegisterStyles(${SPHFRAC_PKG_DIR})
GenerateStyleHeaders(${LAMMPS_STYLE_HEADERS_DIR})
