# USER-SPHFRAC: solid SPH with kappa-kernel failure, as a LAMMPS package.
#
#   cmake -S . -B build [-D LAMMPS_SOURCE_DIR=/path/to/lammps] [-D LAMMPS_BUILD_DIR=/path/to/build]
#   cmake --build build
#
# Without LAMMPS_BUILD_DIR, scripts/build-lammps.sh builds (once, cached in
# ~/.cache/sphfrac) a LAMMPS shared library + executable with MPI, OPENMP,
# PLUGIN and MACHDYN from LAMMPS_SOURCE_DIR (default: the Debian source
# fetched by scripts/install-deps.sh).  Produces build/lmp (LAMMPS with
# this package built in), build/sphfracplugin.so (the package as a plugin),
# build/lmp_plain (the plain LAMMPS executable) and build/liblammps.so.
cmake_minimum_required(VERSION 3.16)
project(USER-SPHFRAC VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(SPHFRAC_ENABLE_TESTS "Build the test suite" ON)
set(SPHFRAC_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with numpy/matplotlib/pytest (Debian's)")

# ---- locate LAMMPS -------------------------------------------------------
if(NOT LAMMPS_SOURCE_DIR AND DEFINED ENV{SPHFRAC_LAMMPS_SOURCE_DIR})
  set(LAMMPS_SOURCE_DIR "$ENV{SPHFRAC_LAMMPS_SOURCE_DIR}")
endif()
if(NOT LAMMPS_BUILD_DIR AND DEFINED ENV{SPHFRAC_LAMMPS_BUILD_DIR})
  set(LAMMPS_BUILD_DIR "$ENV{SPHFRAC_LAMMPS_BUILD_DIR}")
endif()
if(NOT LAMMPS_BUILD_DIR)
  set(_env "")
  if(LAMMPS_SOURCE_DIR)
    set(_env "SPHFRAC_LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR}")
  endif()
  message(STATUS "Building or reusing the cached LAMMPS (scripts/build-lammps.sh)")
  execute_process(COMMAND env ${_env} bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/build-lammps.sh
                  OUTPUT_VARIABLE _out RESULT_VARIABLE _rc OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "LAMMPS build failed (scripts/build-lammps.sh); see the messages above")
  endif()
  string(REGEX REPLACE ".*\n" "" LAMMPS_BUILD_DIR "${_out}")
endif()
if(NOT IS_DIRECTORY "${LAMMPS_BUILD_DIR}")
  message(FATAL_ERROR "LAMMPS_BUILD_DIR='${LAMMPS_BUILD_DIR}' is not a directory")
endif()
if(NOT LAMMPS_SOURCE_DIR)
  # the source tree of a LAMMPS CMake build: its CMakeCache.txt names it (project 'lammps' is
  # configured from <source>/cmake); a build by scripts/build-lammps.sh also has a stamp file
  if(EXISTS "${LAMMPS_BUILD_DIR}/CMakeCache.txt")
    file(STRINGS "${LAMMPS_BUILD_DIR}/CMakeCache.txt" _src REGEX "^lammps_SOURCE_DIR:[A-Z]+=" LIMIT_COUNT 1)
    if(_src)
      string(REGEX REPLACE "^[^=]*=" "" _src "${_src}")
      get_filename_component(LAMMPS_SOURCE_DIR "${_src}/.." ABSOLUTE)
    endif()
  endif()
  if(NOT LAMMPS_SOURCE_DIR AND EXISTS "${LAMMPS_BUILD_DIR}/.sphfrac-complete")
    file(STRINGS "${LAMMPS_BUILD_DIR}/.sphfrac-complete" LAMMPS_SOURCE_DIR LIMIT_COUNT 1)
  endif()
  if(NOT LAMMPS_SOURCE_DIR)
    message(FATAL_ERROR "LAMMPS_BUILD_DIR='${LAMMPS_BUILD_DIR}' is not a LAMMPS CMake build directory "
      "(no CMakeCache.txt with lammps_SOURCE_DIR): give the LAMMPS source tree as well, "
      "-D LAMMPS_SOURCE_DIR=/path/to/lammps (the directory with src/version.h)")
  endif()
endif()
set(LAMMPS_SOURCE_DIR "${LAMMPS_SOURCE_DIR}" CACHE PATH "LAMMPS source tree (with src/version.h)")
set(LAMMPS_BUILD_DIR "${LAMMPS_BUILD_DIR}" CACHE PATH "LAMMPS CMake build with liblammps.so")
if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/version.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' has no src/version.h")
endif()
find_library(LAMMPS_LIBRARY NAMES lammps lammps_mpi PATHS "${LAMMPS_BUILD_DIR}" NO_DEFAULT_PATH)
if(NOT LAMMPS_LIBRARY)
  message(FATAL_ERROR "no liblammps in LAMMPS_BUILD_DIR='${LAMMPS_BUILD_DIR}' (build LAMMPS with -DBUILD_SHARED_LIBS=on)")
endif()
message(STATUS "LAMMPS source: ${LAMMPS_SOURCE_DIR}")
# LAMMPS before 2023 (PR #3736) throws C++ exceptions only when built with -D LAMMPS_EXCEPTIONS=on;
# the package's headers are compiled with it, so such a LAMMPS must have been built with it too
if(EXISTS "${LAMMPS_SOURCE_DIR}/cmake/CMakeLists.txt" AND EXISTS "${LAMMPS_BUILD_DIR}/CMakeCache.txt")
  file(STRINGS "${LAMMPS_SOURCE_DIR}/cmake/CMakeLists.txt" _has_opt REGEX "option\\(LAMMPS_EXCEPTIONS")
  file(STRINGS "${LAMMPS_BUILD_DIR}/CMakeCache.txt" _exc REGEX "^LAMMPS_EXCEPTIONS:BOOL=" LIMIT_COUNT 1)
  string(REGEX REPLACE "^[^=]*=" "" _exc "${_exc}")
  if(_has_opt AND NOT _exc)
    message(FATAL_ERROR "the LAMMPS in LAMMPS_BUILD_DIR='${LAMMPS_BUILD_DIR}' was built without "
      "exceptions: this LAMMPS version needs -D LAMMPS_EXCEPTIONS=on (reconfigure and rebuild it)")
  endif()
endif()
message(STATUS "LAMMPS library: ${LAMMPS_LIBRARY}")

# numeric version YYYYMMDD from version.h, for sphfrac_compat.h
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/LAMMPSVersionNumber.cmake)
sphfrac_lammps_version_number("${LAMMPS_SOURCE_DIR}/src/version.h" LAMMPS_VERSION_NUMBER)
message(STATUS "LAMMPS version number: ${LAMMPS_VERSION_NUMBER}")

find_package(MPI REQUIRED COMPONENTS CXX)
find_package(OpenMP COMPONENTS CXX)

# interface target with what the LAMMPS headers need (must match the library)
add_library(lammps_headers INTERFACE)
target_include_directories(lammps_headers INTERFACE "${LAMMPS_SOURCE_DIR}/src" "${LAMMPS_SOURCE_DIR}/src/PLUGIN")
target_compile_definitions(lammps_headers INTERFACE LAMMPS_SMALLBIG LAMMPS_EXCEPTIONS
  LAMMPS_VERSION_NUMBER=${LAMMPS_VERSION_NUMBER} OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
target_link_libraries(lammps_headers INTERFACE MPI::MPI_CXX)

# ---- the package ----------------------------------------------------------
set(PKG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/src/USER-SPHFRAC")
add_library(sphfrac_core STATIC
  ${PKG_DIR}/pair_sphfrac.cpp ${PKG_DIR}/pair_sphfrac_settings.cpp ${PKG_DIR}/pair_sphfrac_cuts.cpp
  ${PKG_DIR}/pair_sphfrac_nearlist.cpp ${PKG_DIR}/pair_sphfrac_nonlocal.cpp
  ${PKG_DIR}/fix_sphfrac_pull.cpp ${PKG_DIR}/fix_sphfrac_print.cpp
  ${PKG_DIR}/fix_sphfrac_platen.cpp ${PKG_DIR}/pair_sphfrac_checks.cpp
  ${PKG_DIR}/compute_sphfrac_status.cpp ${PKG_DIR}/pair_sphfrac_faces.cpp ${PKG_DIR}/fix_sphfrac_fluid.cpp
  ${PKG_DIR}/fix_sphfrac_insitu.cpp ${PKG_DIR}/fix_sphfrac_viscous.cpp ${PKG_DIR}/pair_sphfrac_cluster.cpp
  ${PKG_DIR}/sphfrac_register.cpp ${PKG_DIR}/pair_sphfrac_avx2.cpp
  ${PKG_DIR}/pair_sphfrac_fma.cpp ${PKG_DIR}/pair_sphfrac_avx512.cpp)
target_include_directories(sphfrac_core PUBLIC "${PKG_DIR}")
target_link_libraries(sphfrac_core PUBLIC lammps_headers)
target_compile_options(sphfrac_core PRIVATE -Wall -Wextra -Wno-unused-parameter)
# sqrt without the errno side effect and floating-point operations that may be evaluated
# speculatively (the package never reads errno or traps on FP exceptions; IEEE results and
# rounding unchanged): lets the compiler vectorise the pair loops' kernel stage with selects
# instead of branches.  Portable (GCC, Clang, Intel), no instruction-set flags.
target_compile_options(sphfrac_core PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang,IntelLLVM>:-fno-math-errno -fno-trapping-math>)
# the AVX2 + FMA and AVX-512 loops: multiplies and adds fused (GCC's default for C++, stated here
# so that it holds whatever flags come with the build), see pair_sphfrac_fma.cpp
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_property(SOURCE ${PKG_DIR}/pair_sphfrac_fma.cpp ${PKG_DIR}/pair_sphfrac_avx512.cpp APPEND PROPERTY
    COMPILE_OPTIONS -ffp-contract=fast)
  # GCC's note that 32-byte vectors would be passed differently with AVX: the loops pass none
  # out of line (sphfrac_simd.h)
  set_property(SOURCE ${PKG_DIR}/pair_sphfrac_avx2.cpp ${PKG_DIR}/pair_sphfrac_fma.cpp
    ${PKG_DIR}/pair_sphfrac_avx512.cpp APPEND PROPERTY COMPILE_OPTIONS -Wno-psabi)
endif()

# pair_style sphfrac/omp: only where LAMMPS was built with its OPENMP package (ThrOMP, FixOMP are
# part of that library) and this compiler supports OpenMP
set(SPHFRAC_HAVE_OMP OFF)
set(_lmp_openmp OFF)
if(EXISTS "${LAMMPS_BUILD_DIR}/CMakeCache.txt")
  file(STRINGS "${LAMMPS_BUILD_DIR}/CMakeCache.txt" _pkg_omp REGEX "^PKG_OPENMP:BOOL=" LIMIT_COUNT 1)
  string(REGEX REPLACE "^[^=]*=" "" _pkg_omp "${_pkg_omp}")
  if(_pkg_omp)
    set(_lmp_openmp ON)
  endif()
endif()
if(_lmp_openmp AND OpenMP_CXX_FOUND AND EXISTS "${LAMMPS_SOURCE_DIR}/src/OPENMP/thr_omp.h")
  set(SPHFRAC_HAVE_OMP ON)
  target_sources(sphfrac_core PRIVATE ${PKG_DIR}/pair_sphfrac_omp.cpp)
  target_include_directories(sphfrac_core PRIVATE "${LAMMPS_SOURCE_DIR}/src/OPENMP")
  target_compile_definitions(sphfrac_core PUBLIC SPHFRAC_HAVE_OMP)
  target_link_libraries(sphfrac_core PUBLIC OpenMP::OpenMP_CXX)
  message(STATUS "pair_style sphfrac/omp: enabled (LAMMPS has the OPENMP package)")
elseif(NOT _lmp_openmp)
  message(STATUS "pair_style sphfrac/omp: skipped, the LAMMPS in ${LAMMPS_BUILD_DIR} was built without the "
    "OPENMP package (PKG_OPENMP); sphfrac runs unthreaded")
else()
  message(STATUS "pair_style sphfrac/omp: skipped, the compiler has no OpenMP support (or no "
    "src/OPENMP/thr_omp.h in ${LAMMPS_SOURCE_DIR})")
endif()

# the package as a LAMMPS plugin
add_library(sphfracplugin MODULE ${PKG_DIR}/sphfrac_plugin.cpp)
target_link_libraries(sphfracplugin PRIVATE sphfrac_core)
set_target_properties(sphfracplugin PROPERTIES PREFIX "" SUFFIX ".so")

# LAMMPS executable with the package built in
add_executable(lmp src/main/main.cpp)
target_link_libraries(lmp PRIVATE sphfrac_core "${LAMMPS_LIBRARY}")
set_target_properties(lmp PROPERTIES BUILD_RPATH "${LAMMPS_BUILD_DIR}" ENABLE_EXPORTS ON)

# convenience links to the cached LAMMPS
add_custom_target(lammps_links ALL
  COMMAND ${CMAKE_COMMAND} -E create_symlink "${LAMMPS_BUILD_DIR}/lmp" "${CMAKE_BINARY_DIR}/lmp_plain"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "${LAMMPS_LIBRARY}" "${CMAKE_BINARY_DIR}/liblammps.so"
  VERBATIM)

# HTML documentation from doc/*.rst (Sphinx, warnings are errors): cmake --build build --target docs
add_custom_target(docs
  COMMAND env SPHFRAC_PYTHON=${SPHFRAC_PYTHON} bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/build-docs.sh
          ${CMAKE_BINARY_DIR}/doc/html
  COMMENT "Building the HTML documentation into ${CMAKE_BINARY_DIR}/doc/html" VERBATIM)

# cmake --install build --prefix DIR
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/SPHFRACInstall.cmake)
# LAMMPS' Python module bound to this build: build/python/lammps (doc/python.rst)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/SPHFRACPythonModule.cmake)

if(SPHFRAC_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
