"""The rock-test specimens (disc, prism, notched semi-disc): the module is
sphfraclib.specimen.rocktest; this one keeps the old import path (``from sphfraclib import specimens``)."""

from .specimen.rocktest import *  # noqa: F401,F403
from .specimen.rocktest import (  # noqa: F401
    _check, _grid)
