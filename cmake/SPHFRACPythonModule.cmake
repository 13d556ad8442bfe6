# LAMMPS' own Python module ('from lammps import lammps'), from the python/lammps directory of the
# LAMMPS source this project builds against, bound to this build (doc/python.rst):
#   build/python/lammps/                         the module, copied from LAMMPS_SOURCE_DIR/python/lammps
#   build/python/lammps/liblammps.so             -> the LAMMPS library (plain: lammps(), then 'plugin load')
#   build/python/lammps/liblammps_sphfrac.so     the LAMMPS library with the package built in:
#                                                lammps(name="sphfrac") (src/library/library_sphfrac.cpp)
# Use: PYTHONPATH=build/python /usr/bin/python3 -c 'from lammps import lammps; lammps(name="sphfrac")'.
# 'cmake --install' puts the same three into <prefix>/${SPHFRAC_INSTALL_PYTHONDIR}/lammps.
# Included by the top-level CMakeLists.txt after SPHFRACInstall.cmake.
set(SPHFRAC_PYTHON_MODULE_SRC "${LAMMPS_SOURCE_DIR}/python/lammps")
set(SPHFRAC_PYTHON_MODULE_DIR "${CMAKE_BINARY_DIR}/python/lammps")

add_library(lammps_sphfrac SHARED ${CMAKE_CURRENT_SOURCE_DIR}/src/library/library_sphfrac.cpp)
target_link_libraries(lammps_sphfrac PRIVATE sphfrac_core "${LAMMPS_LIBRARY}" ${CMAKE_DL_LIBS})
set_target_properties(lammps_sphfrac PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${SPHFRAC_PYTHON_MODULE_DIR}" BUILD_RPATH "${LAMMPS_BUILD_DIR}")

if(EXISTS "${SPHFRAC_PYTHON_MODULE_SRC}/core.py")
  set(SPHFRAC_HAVE_PYTHON_MODULE ON)
  # copied at every build (a few files), so that it follows the LAMMPS source
  add_custom_target(lammps_python_module ALL
    COMMAND ${CMAKE_COMMAND} -E copy_directory "${SPHFRAC_PYTHON_MODULE_SRC}" "${SPHFRAC_PYTHON_MODULE_DIR}"
    COMMAND ${CMAKE_COMMAND} -E create_symlink "${LAMMPS_LIBRARY}" "${SPHFRAC_PYTHON_MODULE_DIR}/liblammps.so"
    COMMENT "LAMMPS Python module in ${CMAKE_BINARY_DIR}/python (from ${SPHFRAC_PYTHON_MODULE_SRC})" VERBATIM)
  add_dependencies(lammps_python_module lammps_sphfrac)
  message(STATUS "LAMMPS Python module: ${CMAKE_BINARY_DIR}/python/lammps (from ${SPHFRAC_PYTHON_MODULE_SRC})")
else()
  set(SPHFRAC_HAVE_PYTHON_MODULE OFF)
  message(STATUS "LAMMPS Python module: skipped, no python/lammps/core.py in ${LAMMPS_SOURCE_DIR}")
endif()

# ---- cmake --install: the module in the site-packages directory of sphfraclib ----------------
if(SPHFRAC_HAVE_PYTHON_MODULE)
  install(DIRECTORY "${SPHFRAC_PYTHON_MODULE_SRC}/" DESTINATION ${SPHFRAC_INSTALL_PYTHONDIR}/lammps
          PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
  # liblammps_sphfrac.so next to the module, finding the installed liblammps (and the MPI of the build)
  file(RELATIVE_PATH _to_libdir "/prefix/${SPHFRAC_INSTALL_PYTHONDIR}/lammps" "/prefix/${CMAKE_INSTALL_LIBDIR}")
  string(REGEX REPLACE "/+$" "" _to_libdir "${_to_libdir}")
  set(_rpath "$ORIGIN/${_to_libdir}")
  foreach(_lib ${MPI_CXX_LIBRARIES})
    get_filename_component(_dir "${_lib}" DIRECTORY)
    list(APPEND _rpath "${_dir}")
  endforeach()
  list(REMOVE_DUPLICATES _rpath)
  set_target_properties(lammps_sphfrac PROPERTIES INSTALL_RPATH "${_rpath}")
  install(TARGETS lammps_sphfrac LIBRARY DESTINATION ${SPHFRAC_INSTALL_PYTHONDIR}/lammps)
  # the plain library: a relative link to the one installed in lib/ (the tree stays movable)
  get_filename_component(_libname "${LAMMPS_LIBRARY}" NAME)
  install(CODE "
    set(_dir \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${SPHFRAC_INSTALL_PYTHONDIR}/lammps\")
    message(STATUS \"Installing: \${_dir}/liblammps.so -> ${_to_libdir}/${_libname}\")
    file(CREATE_LINK \"${_to_libdir}/${_libname}\" \"\${_dir}/liblammps.so\" SYMBOLIC)")
endif()
