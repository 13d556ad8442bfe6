"""Tiny ctypes wrapper around the LAMMPS C library interface (library.h).

Only what the tests need: open (no MPI communicator argument), run a command,
number of atoms, evaluate an equal-style variable, close.  The path of the
shared library comes from the environment variable SPHFRAC_LIBLAMMPS
(default: <repo>/build/liblammps.so).
"""

import ctypes
import os

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_LIB = os.path.join(REPO, "build", "liblammps.so")


def library_path():
    return os.environ.get("SPHFRAC_LIBLAMMPS", DEFAULT_LIB)


class LammpsError(RuntimeError):
    pass


class Lammps:
    """One LAMMPS instance: ``with Lammps() as lmp: lmp.command("...")``."""

    def __init__(self, path=None, args=("-log", "none", "-screen", "none", "-nocite")):
        self.path = path or library_path()
        # RTLD_GLOBAL so that an MPI library pulled in by liblammps can load its plugins
        self.lib = ctypes.CDLL(self.path, mode=ctypes.RTLD_GLOBAL)
        lib = self.lib
        lib.lammps_open_no_mpi.restype = ctypes.c_void_p
        lib.lammps_open_no_mpi.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_char_p),
                                           ctypes.POINTER(ctypes.c_void_p)]
        lib.lammps_close.argtypes = [ctypes.c_void_p]
        lib.lammps_command.restype = ctypes.c_char_p
        lib.lammps_command.argtypes = [ctypes.c_void_p, ctypes.c_char_p]
        lib.lammps_get_natoms.restype = ctypes.c_double
        lib.lammps_get_natoms.argtypes = [ctypes.c_void_p]
        lib.lammps_extract_variable.restype = ctypes.c_void_p
        lib.lammps_extract_variable.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p]
        lib.lammps_free.argtypes = [ctypes.c_void_p]
        self._has_error = getattr(lib, "lammps_has_error", None)
        if self._has_error is not None:
            self._has_error.restype = ctypes.c_int
            self._has_error.argtypes = [ctypes.c_void_p]
            lib.lammps_get_last_error_message.restype = ctypes.c_int
            lib.lammps_get_last_error_message.argtypes = [ctypes.c_void_p, ctypes.c_char_p,
                                                          ctypes.c_int]
        argv = [b"liblammps"] + [a.encode() for a in args]
        c_argv = (ctypes.c_char_p * (len(argv) + 1))(*argv, None)
        self.handle = lib.lammps_open_no_mpi(len(argv), c_argv, None)
        if not self.handle:
            raise LammpsError("lammps_open_no_mpi failed for %s" % self.path)
        self._check("lammps_open_no_mpi")

    def _check(self, what):
        if self._has_error is not None and self._has_error(self.handle):
            buf = ctypes.create_string_buffer(1024)
            self.lib.lammps_get_last_error_message(self.handle, buf, 1024)
            raise LammpsError("LAMMPS error in %r: %s" % (what, buf.value.decode(errors="replace").strip()))

    def command(self, cmd):
        self.lib.lammps_command(self.handle, cmd.encode())
        self._check(cmd)

    def commands(self, text):
        for line in text.splitlines():
            if line.strip():
                self.command(line)

    def natoms(self):
        return int(round(self.lib.lammps_get_natoms(self.handle)))

    def equal_variable(self, name):
        """Value of an equal-style variable (the library returns a malloc'ed double)."""
        ptr = self.lib.lammps_extract_variable(self.handle, name.encode(), None)
        self._check("extract_variable " + name)
        if not ptr:
            raise LammpsError("variable %s not found or not equal-style" % name)
        value = ctypes.cast(ptr, ctypes.POINTER(ctypes.c_double)).contents.value
        self.lib.lammps_free(ptr)
        return value

    def close(self):
        if self.handle:
            self.lib.lammps_close(self.handle)
            self.handle = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
