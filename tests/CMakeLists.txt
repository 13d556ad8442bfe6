# USER-SPHFRAC test suite (CTest): GoogleTest unit tests, deck tests through
# the LAMMPS library interface (serial and 2 MPI ranks), plugin smoke tests,
# and pytest for tools/ under Debian's /usr/bin/python3.
find_package(GTest REQUIRED)
find_program(MPIEXEC_EXE NAMES mpirun mpiexec REQUIRED)
set(MPIRUN ${MPIEXEC_EXE} --oversubscribe -np 2)
execute_process(COMMAND id -u OUTPUT_VARIABLE _uid OUTPUT_STRIP_TRAILING_WHITESPACE)
if(_uid STREQUAL "0")
  set(MPIRUN ${MPIEXEC_EXE} --allow-run-as-root --oversubscribe -np 2)
endif()

# a GoogleTest program that drives LAMMPS decks through the library interface (lmp_fixture)
# (further sources after the first: ARGN)
function(sphfrac_deck_test_program name source)
  add_executable(${name} ${source} ${ARGN} unit/lmp_fixture.cpp unit/mpi_gtest_main.cpp)
  target_link_libraries(${name} PRIVATE sphfrac_core "${LAMMPS_LIBRARY}" GTest::gtest)
  target_compile_definitions(${name} PRIVATE SPHFRAC_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES BUILD_RPATH "${LAMMPS_BUILD_DIR}")
endfunction()

add_executable(test_physics unit/test_physics.cpp unit/test_failure.cpp unit/test_pair_terms.cpp unit/test_failure_gmts.cpp
  unit/test_nonlocal_bound.cpp unit/test_failure_nonlocal_shear.cpp unit/test_failure_gmts_shear.cpp)
target_link_libraries(test_physics PRIVATE sphfrac_core GTest::gtest_main)
add_test(NAME unit.physics COMMAND test_physics)

sphfrac_deck_test_program(test_styles unit/test_styles.cpp)
add_test(NAME styles.serial COMMAND test_styles)
add_test(NAME styles.mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:test_styles> --gtest_filter=Mpi*:Smoke*)

sphfrac_deck_test_program(test_hydrofrac unit/test_hydrofrac.cpp)
add_test(NAME hydrofrac.serial COMMAND test_hydrofrac --gtest_filter=-Mpi*)
add_test(NAME hydrofrac.mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:test_hydrofrac> --gtest_filter=Mpi*)
sphfrac_deck_test_program(test_crackface unit/test_crackface.cpp unit/pair_decks.cpp)
add_test(NAME crackface.serial COMMAND test_crackface --gtest_filter=-Mpi*)
add_test(NAME crackface.mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:test_crackface> --gtest_filter=Mpi*)

sphfrac_deck_test_program(test_validation unit/test_validation.cpp)
add_test(NAME validation COMMAND test_validation)

# plugin smoke tests: the built-in executable and the plugin in plain LAMMPS, serial and MPI
add_test(NAME smoke.builtin COMMAND $<TARGET_FILE:lmp> -log none -in ${CMAKE_CURRENT_SOURCE_DIR}/decks/in.smoke)
add_test(NAME smoke.builtin_mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:lmp> -log none -in ${CMAKE_CURRENT_SOURCE_DIR}/decks/in.smoke)
add_test(NAME smoke.plugin COMMAND ${LAMMPS_BUILD_DIR}/lmp -log none
  -var plugin $<TARGET_FILE:sphfracplugin> -in ${CMAKE_CURRENT_SOURCE_DIR}/decks/in.smoke_plugin)
add_test(NAME smoke.plugin_mpi2 COMMAND ${MPIRUN} ${LAMMPS_BUILD_DIR}/lmp -log none
  -var plugin $<TARGET_FILE:sphfracplugin> -in ${CMAKE_CURRENT_SOURCE_DIR}/decks/in.smoke_plugin)
set_tests_properties(smoke.builtin smoke.builtin_mpi2 smoke.plugin smoke.plugin_mpi2 PROPERTIES
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/decks
  PASS_REGULAR_EXPRESSION "SMOKE OK: pair sphfrac fix sphfrac/pull compute sphfrac/status"
  FAIL_REGULAR_EXPRESSION "ERROR")

# Python tools
add_test(NAME python.tools COMMAND ${SPHFRAC_PYTHON} -m pytest -q -p no:cacheprovider
  --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/test_slurm.py ${CMAKE_CURRENT_SOURCE_DIR}/python)
# sweeps on a single-node Slurm that the test starts (1-2.5 min on 2 cores; beside python.tools under -j)
add_test(NAME python.slurm COMMAND ${SPHFRAC_PYTHON} -m pytest -q -p no:cacheprovider
  ${CMAKE_CURRENT_SOURCE_DIR}/python/test_slurm.py)
set_tests_properties(python.tools python.slurm PROPERTIES
  ENVIRONMENT "SPHFRAC_BUILD_DIR=${CMAKE_BINARY_DIR};SPHFRAC_LMP=$<TARGET_FILE:lmp>")

# toughness mode and crack cuts (failure nonlocal, crackcut): deck tests, serial and 2 MPI ranks
sphfrac_deck_test_program(test_toughness unit/test_toughness.cpp)
add_test(NAME toughness.serial COMMAND test_toughness)
add_test(NAME toughness.mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:test_toughness> --gtest_filter=Mpi*)

# heterogeneous strength (keyword hetero): the random field, deck tests, serial and 2 MPI ranks
sphfrac_deck_test_program(test_hetero unit/test_hetero.cpp)
add_test(NAME hetero.serial COMMAND test_hetero)
add_test(NAME hetero.mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:test_hetero> --gtest_filter=Mpi*)

# reliability: restarts, bad input, blow-ups
sphfrac_deck_test_program(test_reliability unit/test_reliability.cpp)
add_test(NAME reliability COMMAND test_reliability)
add_test(NAME reliability.mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:test_reliability> --gtest_filter=Resume.*:Print*)

# HTML docs: every doc/*.rst through Sphinx with warnings as errors, listed by the index, math
# with a MathJax that exists (scripts/build-docs.sh)
add_test(NAME docs.html COMMAND env SPHFRAC_PYTHON=${SPHFRAC_PYTHON}
  bash ${CMAKE_SOURCE_DIR}/scripts/build-docs.sh ${CMAKE_CURRENT_BINARY_DIR}/docs-html)
set_tests_properties(docs.html PROPERTIES PASS_REGULAR_EXPRESSION "build-docs: [0-9]+ pages")

# cmake --install into a temporary prefix; the installed tool runs a tiny case with the installed lmp
add_test(NAME install.prefix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh
  ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test)
set_tests_properties(install.prefix PROPERTIES PASS_REGULAR_EXPRESSION "INSTALL OK")

# LAMMPS_BUILD_DIR alone: a user's CMake build (source from its CMakeCache.txt), clear errors otherwise
add_test(NAME configure.lammps_dirs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake/test_lammps_dirs.sh
  ${CMAKE_SOURCE_DIR} ${LAMMPS_BUILD_DIR} ${LAMMPS_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lammps-dirs-test)
set_tests_properties(configure.lammps_dirs PROPERTIES PASS_REGULAR_EXPRESSION "LAMMPS DIRS OK")

# 3D disc fissures: geometry, pair cuts, errors, restart, 1 vs 2 ranks
sphfrac_deck_test_program(test_dfn3d unit/test_dfn3d.cpp)
add_test(NAME dfn3d.serial COMMAND test_dfn3d --gtest_filter=-MpiDisc*)
add_test(NAME dfn3d.mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:test_dfn3d> --gtest_filter=MpiDisc*)

sphfrac_deck_test_program(test_correct unit/test_correct.cpp)
add_test(NAME correct.serial COMMAND test_correct --gtest_filter=-MpiCorrect*)
add_test(NAME correct.mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:test_correct> --gtest_filter=MpiCorrect*)

# every set of pair loops against the generic one, the near list against the whole list, the virial
# against the forces (with or without OpenMP; the threaded style too where it is built)
sphfrac_deck_test_program(test_loops unit/test_loops.cpp unit/pair_decks.cpp)
add_test(NAME loops COMMAND test_loops)
set_tests_properties(loops PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")

# pair_style sphfrac/omp against the serial style (only where it is built: LAMMPS with OPENMP)
if(SPHFRAC_HAVE_OMP)
  sphfrac_deck_test_program(test_omp unit/test_omp.cpp unit/pair_decks.cpp)
  add_test(NAME omp.serial COMMAND test_omp)
  add_test(NAME omp.mpi2 COMMAND ${MPIRUN} $<TARGET_FILE:test_omp> --gtest_filter=Mpi*)
  # passive waiting: threads that sleep instead of spinning at barriers, so that these tests (3 threads,
  # 2 ranks x 2 threads) stay fast on a machine with fewer free cores; results do not depend on it
  set_tests_properties(omp.serial omp.mpi2 PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
endif()
