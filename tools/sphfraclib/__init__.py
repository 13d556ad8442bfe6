"""Python helpers of the LAMMPS package USER-SPHFRAC (specimen/fissure generation, ...)."""

__version__ = "0.1.0"
