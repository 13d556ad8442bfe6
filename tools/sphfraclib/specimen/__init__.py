"""Specimen stage of sphfraclib: pure functions and data, no command line.

* :mod:`.fissures2d` -- random or listed 2D fissure segments on a square lattice (and slabs of
  extruded segments); :mod:`.discs3d` -- 3D disc fissures in a cubic block;
  :mod:`.rocktest` -- the rock-test specimens (disc, prism, notched semi-disc);
* :mod:`.parameters` -- the generator's parameters without a command line
  (:func:`~.parameters.fissure_parameters`) and the random-number settings;
* :mod:`.datafile` -- the fixed number format, the atomic writer of the output files and the
  check of the share of fissure particles; :mod:`.placement` -- the attempt budget.

This __init__ imports nothing, so that every module may import its siblings.
"""
