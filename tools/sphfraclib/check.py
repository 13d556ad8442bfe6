"""``sphfrac check FILE``: check a specimen data file before LAMMPS reads it.

LAMMPS' ``read_data ... fix ID NULL Kappa`` trusts the Kappa section: a section
cut short or missing one line makes fix property/atom read past it (a crash,
exit 139, in LAMMPS 29Sep2021), and a file without the section leaves every
kappa at 0 (which pair sphfrac refuses).  This check reads the
whole file and reports every problem with its line number:

* header: atom count, atom types, box bounds (finite, lo < hi)
* Masses: one finite mass > 0 per type; with rho= and dx= in the header
  (files of ``sphfrac fissures``) the mass must equal rho dx^dim (rel. 1e-6)
* Atoms: as many lines as atoms, ids unique, types in range, finite
  coordinates inside the box
* Kappa: present, one line per atom, ids of the Atoms section, values 0 or 1
* FILE.fissures (if present): finite numbers, 4 per line (segments x1 y1 x2 y2) or, in 3D,
  7 per line (discs xc yc zc nx ny nz R), one kind per file

``sphfrac run`` runs the same check on the specimen before LAMMPS starts.
"""

import math
import os
import re

from . import fissurefile
from .errors import CheckError  # noqa: F401

PROG = "sphfrac check"
MAX_REPORTED = 20


def _num(tok):
    try:
        v = float(tok)
    except ValueError:
        return None
    return v


def header_fields(lines):
    """The key=value tokens of the '#' lines that follow a data file's title line (lines: the file
    from its second line on), up to the first line that is not a comment."""
    header = {}
    for ln in lines:
        if not ln.startswith("#"):
            break
        for tok in ln[1:].split():
            if "=" in tok:
                k, v = tok.split("=", 1)
                header[k] = v
    return header


def check_data(path):
    """Returns (info dict, list of problem strings)."""
    problems = []

    def bad(lineno, msg):
        problems.append("%s:%s: %s" % (path, lineno, msg) if lineno else "%s: %s" % (path, msg))

    try:
        with open(path, errors="replace") as fh:
            lines = fh.read().split("\n")
    except OSError as e:
        raise CheckError("cannot read %s: %s" % (path, e.strerror or e)) from None
    if lines and lines[-1] == "":
        lines.pop()

    header = header_fields(lines[1:])

    natoms = ntypes = None
    box = {}
    sections = {}      # name -> (first body line index, [(lineno, tokens)])
    k = 1
    n = len(lines)
    section_re = re.compile(r"^\s*([A-Z][A-Za-z]*)\s*(#.*)?$")
    # header block: until the first section keyword
    while k < n:
        raw = lines[k].split("#", 1)[0].strip()
        if raw and section_re.match(lines[k]):
            break
        tok = raw.split()
        if len(tok) >= 2 and tok[-1] == "atoms":
            try:
                natoms = int(tok[0])
            except ValueError:
                bad(k + 1, "atom count %r is not an integer" % tok[0])
        elif len(tok) >= 3 and tok[-2:] == ["atom", "types"]:
            try:
                ntypes = int(tok[0])
            except ValueError:
                bad(k + 1, "atom type count %r is not an integer" % tok[0])
        elif len(tok) == 4 and tok[2][1:] == "lo" and tok[3][1:] == "hi":
            lo, hi = _num(tok[0]), _num(tok[1])
            ax = tok[2][0]
            if lo is None or hi is None or not (math.isfinite(lo) and math.isfinite(hi)):
                bad(k + 1, "box bounds %s %s are not finite numbers" % (tok[0], tok[1]))
            elif not lo < hi:
                bad(k + 1, "box %slo %s must be smaller than %shi %s" % (ax, tok[0], ax, tok[1]))
            else:
                box[ax] = (lo, hi)
        k += 1
    if natoms is None:
        bad(None, "no 'N atoms' line in the header")
        natoms = 0
    if ntypes is None:
        bad(None, "no 'N atom types' line in the header")
        ntypes = 0
    for ax in "xyz":
        if ax not in box:
            bad(None, "no '%slo %shi' line in the header" % (ax, ax))

    # sections: keyword line, blank line, body lines until a blank line followed by a keyword or EOF
    while k < n:
        m = section_re.match(lines[k])
        if not m:
            if lines[k].strip():
                bad(k + 1, "unexpected line %r (expected a section keyword)" % lines[k][:60])
            k += 1
            continue
        name = m.group(1)
        k += 1
        if k < n and lines[k].strip():
            bad(k + 1, "the line after the section keyword %s must be blank" % name)
        k += 1
        body = []
        while k < n:
            if not lines[k].strip():
                # a blank line ends the section if a keyword (or nothing) follows
                j = k
                while j < n and not lines[j].strip():
                    j += 1
                if j >= n or section_re.match(lines[j]):
                    k = j
                    break
                bad(k + 1, "blank line inside section %s" % name)
                k += 1
                continue
            body.append((k + 1, lines[k].split("#", 1)[0].split()))
            k += 1
        if name in sections:
            bad(body[0][0] if body else None, "section %s appears twice" % name)
        sections[name] = body

    # Masses
    masses = {}
    if "Masses" not in sections:
        bad(None, "no Masses section")
    else:
        for lineno, tok in sections["Masses"]:
            if len(tok) < 2:
                bad(lineno, "Masses line needs 'type mass'")
                continue
            try:
                t = int(tok[0])
            except ValueError:
                bad(lineno, "mass type %r is not an integer" % tok[0])
                continue
            m = _num(tok[1])
            if m is None or not math.isfinite(m) or m <= 0.0:
                bad(lineno, "mass of type %d must be a finite number > 0, got %s" % (t, tok[1]))
                continue
            if not 1 <= t <= ntypes:
                bad(lineno, "mass for type %d outside 1..%d" % (t, ntypes))
            masses[t] = m
        for t in range(1, ntypes + 1):
            if t not in masses:
                bad(None, "Masses: no mass for type %d" % t)
    rho, dx = _num(header.get("rho", "")), _num(header.get("dx", ""))
    dim = 3 if header.get("dim") == "3" else 2
    if rho and dx:
        want = rho * dx ** dim
        for t, m in masses.items():
            if abs(m - want) > 1e-6 * want:
                bad(None, "mass of type %d is %.6g but the header's rho=%s and dx=%s give rho*dx^%d = %.6g"
                    % (t, m, header["rho"], header["dx"], dim, want))

    # Atoms
    ids = []
    if "Atoms" not in sections:
        bad(None, "no Atoms section")
    else:
        body = sections["Atoms"]
        if len(body) != natoms:
            bad(body[-1][0] if body else None, "Atoms section has %d lines but the header says %d atoms"
                % (len(body), natoms))
        seen = set()
        for lineno, tok in body:
            if len(tok) < 5:
                bad(lineno, "Atoms line needs 'id type x y z' (atom_style atomic), got %d fields" % len(tok))
                continue
            try:
                i, t = int(tok[0]), int(tok[1])
            except ValueError:
                bad(lineno, "atom id and type must be integers")
                continue
            if i in seen:
                bad(lineno, "atom id %d appears twice" % i)
            seen.add(i)
            ids.append(i)
            if not 1 <= t <= max(ntypes, 1):
                bad(lineno, "atom %d: type %d outside 1..%d" % (i, t, ntypes))
            for ax, v in zip("xyz", tok[2:5]):
                f = _num(v)
                if f is None or not math.isfinite(f):
                    bad(lineno, "atom %d: %s = %s is not a finite number" % (i, ax, v))
                elif ax in box and not box[ax][0] <= f <= box[ax][1]:
                    bad(lineno, "atom %d: %s = %s outside the box [%s, %s]" % (i, ax, v, box[ax][0], box[ax][1]))

    # Kappa
    nkappa = {0: 0, 1: 0}
    if "Kappa" not in sections:
        bad(None, "no Kappa section: every particle would start failed (kappa 0); the deck reads kappa "
                  "with 'read_data FILE fix kappa NULL Kappa'")
    else:
        body = sections["Kappa"]
        if len(body) != natoms:
            bad(body[-1][0] if body else None, "Kappa section has %d lines but the header says %d atoms "
                "(a cut or incomplete file crashes LAMMPS' read_data)" % (len(body), natoms))
        kid = set()
        for lineno, tok in body:
            if len(tok) != 2:
                bad(lineno, "Kappa line needs 'id kappa', got %d fields" % len(tok))
                continue
            try:
                i, v = int(tok[0]), int(tok[1])
            except ValueError:
                bad(lineno, "Kappa id and value must be integers, got %r" % " ".join(tok))
                continue
            if i in kid:
                bad(lineno, "Kappa: atom id %d appears twice" % i)
            kid.add(i)
            if v not in (0, 1):
                bad(lineno, "Kappa of atom %d is %d: allowed 0 (fissure) or 1 (intact)" % (i, v))
            else:
                nkappa[v] += 1
        missing = set(ids) - kid
        if missing:
            bad(None, "Kappa: no line for %d atom(s), e.g. id %d" % (len(missing), min(missing)))
        extra = kid - set(ids)
        if ids and extra:
            bad(None, "Kappa: %d id(s) not in the Atoms section, e.g. id %d" % (len(extra), min(extra)))
        if natoms and nkappa[1] == 0:
            bad(None, "no particle has kappa 1: the specimen would carry no load")

    # fissure segments next to the file
    fis = path + ".fissures"
    nseg = None
    kind = None
    if os.path.isfile(fis):
        # 3D data files may come with disc fissures: 7 numbers 'xc yc zc nx ny nz R' per line
        # (pair sphfrac reads both kinds, not mixed)
        try:
            kind, rows, fis_problems = fissurefile.read(fis, dim=3 if dim == 3 else 2)
            nseg = len(rows)
            problems.extend(fis_problems)
        except OSError as e:
            nseg = 0
            problems.append("cannot read %s: %s" % (fis, e.strerror or e))
    info = {"natoms": natoms, "ntypes": ntypes, "nkappa1": nkappa[1], "nkappa0": nkappa[0],
            "fissure_file": fis if nseg is not None else None, "nsegments": nseg,
            "fissure_kind": "discs" if nseg and kind == 7 else "segments"}
    return info, problems


def format_problems(problems):
    shown = problems[:MAX_REPORTED]
    more = len(problems) - len(shown)
    return "\n".join("  " + p for p in shown) + ("\n  ... and %d more" % more if more > 0 else "")
