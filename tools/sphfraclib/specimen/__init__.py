"""Specimen stage of sphfraclib: what both fissure generators (fissures.py: 2D segments and
extruded slabs, dfn3d.py: 3D discs) and the rock-test specimens (specimens.py) share.

* :mod:`.parameters` -- the generator's parameters without a command line
  (:func:`~.parameters.fissure_parameters`) and the random-number settings;
* :mod:`.datafile` -- the fixed number format, the atomic writer of the output files and the
  check of the share of fissure particles;
* :mod:`.placement` -- the attempt budget (and progress line) of the random placement.

This package imports none of the generators, so they may all import it.
"""
