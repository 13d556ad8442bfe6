"""Writing a specimen: the fixed number format of the data files (byte-identical across
machines), the atomic writer of a set of output files, and the check of the share of fissure
particles."""

import os
import tempfile

from ..errors import GenerationError


def fmt(value):
    """'%.10g' with a trailing '.0' for integral values (0 -> '0.0')."""
    s = "%.10g" % value
    if s == "-0":
        s = "0"
    if not any(ch in s for ch in ".eEn"):
        s += ".0"
    return s


def fmt_exact(value):
    """Shortest representation that reads back to the same double (the CSV table, so that
    --fissure-list FILE.csv reproduces the fissures bit for bit)."""
    s = repr(float(value))
    return "0.0" if s == "-0.0" else s


#: a specimen with more than this fraction of fissure particles gets a warning
FISSURE_FRACTION_WARN = 0.5


def comment_lines(tokens, width=100):
    """'#' comment lines of the data-file header holding the tokens, a line at most `width`
    characters unless one token alone is longer."""
    lines, cur = [], "#"
    for tok in tokens:
        if len(cur) + 1 + len(tok) > width and cur != "#":
            lines.append(cur)
            cur = "#"
        cur += " " + tok
    lines.append(cur)
    return lines


def intact_problem(natoms, nfissure, width):
    """(error, warning) about the share of fissure particles (pre-failed, kappa 0) of a specimen:
    an error when no intact particle is left (the specimen would carry no load; LAMMPS refuses
    it), a warning above FISSURE_FRACTION_WARN; None where there is nothing to say."""
    if natoms > 0 and nfissure >= natoms:
        return ("all %d particles lie within the fissure width %s m of a fissure: no intact particle "
                "is left and the specimen would carry no load; use fewer or shorter fissures (or a "
                "smaller --fissure-width where the tool takes one)" % (natoms, fmt(width)), None)
    if natoms > 0 and nfissure > FISSURE_FRACTION_WARN * natoms:
        return (None, "%d of %d particles (%.0f %%) are fissure particles (within %s m of a "
                      "fissure): more than %.0f %% of the specimen starts failed"
                      % (nfissure, natoms, 100.0 * nfissure / natoms, fmt(width),
                         100 * FISSURE_FRACTION_WARN))
    return None, None


def text_writer(text):
    """A writer for write_atomically: writes text (ASCII, '\\n' line ends) to its path."""
    def w(path):
        with open(path, "w", encoding="ascii", newline="\n") as fh:
            fh.write(text)
    return w


def _umask():
    m = os.umask(0)
    os.umask(m)
    return m


def write_atomically(outputs):
    """outputs: list of (final path, writer(fileobj_path)).  All files are first
    written as temporaries in the target directories and renamed at the end;
    on any error the temporaries are removed and nothing is left behind."""
    temps = []
    try:
        for final, writer in outputs:
            d = os.path.dirname(os.path.abspath(final))
            if os.path.isdir(final):
                raise GenerationError("output path %s is a directory" % final)
            try:
                fd, tmp = tempfile.mkstemp(dir=d, prefix="." + os.path.basename(final) + ".",
                                           suffix=".tmp")
            except OSError as e:
                raise GenerationError("cannot write output %s: %s" % (final, e.strerror or e)) from None
            os.close(fd)
            temps.append((tmp, final))
            writer(tmp)
        for tmp, final in temps:
            os.chmod(tmp, 0o644 & ~_umask())
            os.replace(tmp, final)
        temps = []
    except OSError as e:
        raise GenerationError("cannot write output: %s" % e) from None
    finally:
        for tmp, _ in temps:
            try:
                os.unlink(tmp)
            except OSError:
                pass


def write_texts(path, texts):
    """Write {suffix: text} (a generator's build() output) as path + suffix, atomically."""
    write_atomically([(path + suffix, text_writer(text)) for suffix, text in texts.items()])
