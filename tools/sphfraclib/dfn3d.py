"""The 3D disc fissures ('sphfrac fissures --dim 3') under the name ``sphfraclib.dfn3d``, which
scripts and tests import: the code is sphfraclib.specimen.discs3d (and its options
sphfraclib.cli.fissures)."""

from .specimen.discs3d import *  # noqa: F401,F403
from .specimen.discs3d import (  # noqa: F401
    _canonical, _frame, _check, _given, _TABLE3D)
from .cli.fissures import add_disc_arguments as add_arguments  # noqa: F401
