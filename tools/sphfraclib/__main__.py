"""``python3 -m sphfraclib ARGS`` = ``sphfrac ARGS`` (what a Slurm array task runs)."""
import sys

from .cli import main

sys.exit(main())
