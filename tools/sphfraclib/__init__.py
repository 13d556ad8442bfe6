"""Python library of the LAMMPS package USER-SPHFRAC, by stage: specimen/ (fissure generators,
rock-test specimens, the data-file writer), lammps (launching LAMMPS), the cases run and
rocktests on the sweep engine (engine), analysis and plotting, and the command line cli/.  The
Python API is sphfraclib.api (doc/python_api.rst); errors are those of sphfraclib.errors.

This __init__ imports no module of the package (so that none of them imports it back)."""

__version__ = "0.1.0"

#: the signals on which the tools stop cleanly (their temporaries removed, LAMMPS stopped)
STOP_SIGNALS = ("SIGTERM", "SIGHUP")


def catch_stop_signals(handler):
    """Install handler(signum, frame) for SIGTERM and SIGHUP where this thread may (the main
    thread); returns {signal: previous handler} for restore_signals."""
    import signal
    old = {}
    for name in STOP_SIGNALS:
        sig = getattr(signal, name)
        try:
            old[sig] = signal.signal(sig, handler)
        except (ValueError, OSError):
            pass
    return old


def restore_signals(old):
    import signal
    for sig, h in old.items():
        signal.signal(sig, h)
