# 'cmake --install build [--prefix DIR]': what a user needs, in the usual layout
#   bin/lmp                                  LAMMPS with the package built in (finds lib/liblammps)
#   bin/sphfrac                              the Python tool (finds bin/lmp and the example deck)
#   lib/liblammps.so*                        the LAMMPS library lmp was linked with
#   lib/lammps/plugins/sphfracplugin.so      the package as a plugin for a LAMMPS of your own
#   lib/pythonX.Y/site-packages/sphfraclib   the tool's Python package
#   share/USER-SPHFRAC/examples              example decks and results
#   share/USER-SPHFRAC/{src,cmake}           package sources and the static CMake include
#   share/doc/USER-SPHFRAC                   README, doc/*.rst and the HTML pages (html/)
# Included by the top-level CMakeLists.txt after the targets are defined.
include(GNUInstallDirs)

execute_process(COMMAND ${SPHFRAC_PYTHON} -c "import sys; print('%d.%d' % sys.version_info[:2])"
                OUTPUT_VARIABLE _sphfrac_pyver OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0 OR NOT _sphfrac_pyver)
  set(_sphfrac_pyver 3)
endif()
set(SPHFRAC_INSTALL_PYTHONDIR "${CMAKE_INSTALL_LIBDIR}/python${_sphfrac_pyver}/site-packages"
    CACHE STRING "where 'cmake --install' puts the sphfraclib Python package (relative to the prefix)")
set(SPHFRAC_INSTALL_PLUGINDIR "${CMAKE_INSTALL_LIBDIR}/lammps/plugins"
    CACHE STRING "where 'cmake --install' puts sphfracplugin.so (relative to the prefix)")
set(SPHFRAC_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/USER-SPHFRAC")
set(SPHFRAC_INSTALL_DOCDIR "${CMAKE_INSTALL_DATADIR}/doc/USER-SPHFRAC")
foreach(_d SPHFRAC_INSTALL_PYTHONDIR CMAKE_INSTALL_BINDIR CMAKE_INSTALL_LIBDIR)
  if(IS_ABSOLUTE "${${_d}}")
    message(FATAL_ERROR "${_d}='${${_d}}' must be relative to the install prefix (the installed "
                        "tree finds its parts by relative paths, so it can be moved)")
  endif()
endforeach()

# lmp: runs from the prefix, with the liblammps installed next to it (and the MPI of the build)
set(_rpath "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
foreach(_lib ${MPI_CXX_LIBRARIES})
  get_filename_component(_dir "${_lib}" DIRECTORY)
  list(APPEND _rpath "${_dir}")
endforeach()
list(REMOVE_DUPLICATES _rpath)
set_target_properties(lmp PROPERTIES INSTALL_RPATH "${_rpath}")
install(TARGETS lmp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS sphfracplugin LIBRARY DESTINATION ${SPHFRAC_INSTALL_PLUGINDIR})
# liblammps.so and its versioned names (symbolic links stay links)
file(GLOB _lammps_libs "${LAMMPS_BUILD_DIR}/liblammps*.so*")
install(FILES ${_lammps_libs} DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Python tool: the package, a launcher that finds it, and _installed.py with the paths of the
# installed lmp and deck relative to the package (read by sphfraclib/lammps.py)
install(DIRECTORY tools/sphfraclib DESTINATION ${SPHFRAC_INSTALL_PYTHONDIR}
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE PATTERN "_installed.py" EXCLUDE)
file(RELATIVE_PATH SPHFRAC_PKG_TO_PREFIX "/prefix/${SPHFRAC_INSTALL_PYTHONDIR}/sphfraclib" "/prefix")
file(RELATIVE_PATH SPHFRAC_BIN_TO_PYTHONDIR "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${SPHFRAC_INSTALL_PYTHONDIR}")
configure_file(cmake/sphfrac_installed.py.in ${CMAKE_BINARY_DIR}/install/_installed.py @ONLY)
configure_file(cmake/sphfrac_launcher.py.in ${CMAKE_BINARY_DIR}/install/sphfrac @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/install/_installed.py DESTINATION ${SPHFRAC_INSTALL_PYTHONDIR}/sphfraclib)
install(PROGRAMS ${CMAKE_BINARY_DIR}/install/sphfrac DESTINATION ${CMAKE_INSTALL_BINDIR})

# examples, package sources (for the static make / CMake routes), docs
install(DIRECTORY examples DESTINATION ${SPHFRAC_INSTALL_DATADIR})
install(DIRECTORY src/USER-SPHFRAC DESTINATION ${SPHFRAC_INSTALL_DATADIR}/src)
install(FILES cmake/USER-SPHFRAC.cmake cmake/LAMMPSVersionNumber.cmake DESTINATION ${SPHFRAC_INSTALL_DATADIR}/cmake)
install(FILES README.md DESTINATION ${SPHFRAC_INSTALL_DOCDIR})
install(DIRECTORY doc/ DESTINATION ${SPHFRAC_INSTALL_DOCDIR}/rst
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
# the HTML pages are built at install time (a few seconds; needs python3-sphinx)
install(CODE "
  set(_html \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${SPHFRAC_INSTALL_DOCDIR}/html\")
  execute_process(COMMAND env SPHFRAC_PYTHON=${SPHFRAC_PYTHON} SPHFRAC_DOCS_STRICT=0
                          bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/build-docs.sh \"\${_html}\"
                  RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(WARNING \"HTML docs not installed (scripts/build-docs.sh failed; install python3-sphinx); the .rst sources are in ${SPHFRAC_INSTALL_DOCDIR}/rst\")
  endif()")
