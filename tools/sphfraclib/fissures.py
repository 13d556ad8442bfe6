"""The 2D fissure generator ('sphfrac fissures'): the module is sphfraclib.specimen.fissures2d;
this one keeps the old import path (``from sphfraclib import fissures``)."""

from .specimen.fissures2d import *  # noqa: F401,F403
from .specimen.fissures2d import (  # noqa: F401
    _Signalled, _exit_on_signals, _text_writer, _write_png, _check, _finite, _human)
