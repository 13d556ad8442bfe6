"""The exceptions of sphfraclib: one hierarchy under :class:`SphfracError`.

Each class carries the exit code that ``sphfrac`` returns for it (``exit_code``), so a caller of
the Python API can catch ``SphfracError`` for everything the library refuses or cannot do, or a
subclass for one stage::

    SphfracError
     +-- UsageError          bad input: options, parameters, files named by the user (exit 2)
     +-- SettingsConflict    finished cases of a sweep were run with other settings (exit 2)
     +-- GenerationError     valid input that cannot be generated (exit 1)
     |    +-- SpecimenError  impossible rock-test specimen geometry (also a ValueError)
     +-- CheckError          a data file has problems (exit 1)
     +-- RunError            a LAMMPS run could not be carried out (exit 1)
     |    +-- NoPeak         the run ended before the load passed its peak (exit 3)
     |    +-- Interrupted    stopped by SIGINT/SIGTERM (exit 130 / 143)
     +-- AnalysisError       result files missing or unusable (exit 1)
     +-- LockError           a directory is locked by another process (exit 1)
     +-- SlurmError          sbatch / squeue could not do what was asked (exit 1)

The stage modules export these classes under their own names as well (``fissures.UsageError``,
``run.RunError``, ``analysis.AnalysisError``, ...): the same classes, not copies, so that
``except fissures.UsageError`` catches every UsageError.
"""


class SphfracError(Exception):
    """Anything sphfraclib refuses or cannot carry out."""
    exit_code = 1


class UsageError(SphfracError):
    """Bad command-line input or API parameters (exit code 2)."""
    exit_code = 2


class SettingsConflict(SphfracError):
    """Finished cases of the sweep directory were run with other settings (exit code 2)."""
    exit_code = 2


class GenerationError(SphfracError):
    """Valid input that cannot be carried out (exit code 1)."""


class SpecimenError(GenerationError, ValueError):
    """Impossible specimen geometry."""


class CheckError(SphfracError):
    """The data file has problems (exit code 1)."""


class RunError(SphfracError):
    """The run could not be carried out (exit code 1)."""


class NoPeak(RunError):
    """The run ended (at its hard stop) before the load passed its peak: summary.json has
    status 'no_peak' and no strength (exit code 3)."""
    exit_code = 3


class Interrupted(RunError):
    """The run was stopped by SIGINT/SIGTERM (exit code 130 / 143)."""
    exit_code = 130


class AnalysisError(SphfracError):
    """Input files missing or unusable."""


class LockError(SphfracError):
    """The directory is locked by another process (or the lock file cannot be made)."""


class SlurmError(SphfracError):
    """sbatch / squeue could not do what was asked (exit code 1)."""
