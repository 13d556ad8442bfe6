"""The 2D fissure generator ('sphfrac fissures') under the name ``sphfraclib.fissures``, which
scripts and tests import: the code is sphfraclib.specimen.fissures2d and its command line
sphfraclib.cli.fissures."""

from .specimen.fissures2d import *  # noqa: F401,F403
from .specimen.fissures2d import (  # noqa: F401
    _text_writer, _write_png, _check, _finite, _human)
from .cli.fissures import (  # noqa: F401
    add_parser, add_disc_arguments, handle, _Signalled, _exit_on_signals)
