"""The rock-test specimens (disc, prism, notched semi-disc) under the name
``sphfraclib.specimens``, which scripts and tests import: the code is sphfraclib.specimen.rocktest."""

from .specimen.rocktest import *  # noqa: F401,F403
from .specimen.rocktest import (  # noqa: F401
    _check, _grid)
