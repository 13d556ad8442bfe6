"""'sphfrac sweep' and 'sphfrac analyze': the command line is sphfraclib.cli.sweep, the engine it
runs (case directories, done or to run, the local pool, the tables) sphfraclib.engine; this
module offers both under the name ``sphfraclib.sweep``, which scripts and tests import."""

from .cli.sweep import *  # noqa: F401,F403
from .engine import *  # noqa: F401,F403
from .engine import _order_key  # noqa: F401
