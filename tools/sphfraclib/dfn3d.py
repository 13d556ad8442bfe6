"""The 3D disc fissures ('sphfrac fissures --dim 3'): the module is sphfraclib.specimen.discs3d;
this one keeps the old import path (``from sphfraclib import dfn3d``)."""

from .specimen.discs3d import *  # noqa: F401,F403
from .specimen.discs3d import (  # noqa: F401
    _canonical, _frame, _check, _given, _TABLE3D)
from .cli.fissures import add_disc_arguments as add_arguments  # noqa: F401
