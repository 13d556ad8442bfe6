#!/usr/bin/env bash
# install.prefix test: 'cmake --install BUILD --prefix TMP', check the layout, that the installed
# lmp loads the installed liblammps, then move the tree and run the installed 'sphfrac run' on a
# tiny case from outside the repository: it must use the installed lmp and example deck.
#   test_install.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
work=$(cd "$work" && pwd)
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1 || {
  cat "$work/install.log"; echo "FAIL: cmake --install"; exit 1; }

fail=0
check() { if [ -e "$prefix/$1" ]; then echo "installed: $1"; else echo "FAIL: missing $1"; fail=1; fi; }
check bin/lmp
check bin/sphfrac
check lib/liblammps.so
check lib/lammps/plugins/sphfracplugin.so
pydir=$(cd "$prefix" && ls -d lib/python3*/site-packages/sphfraclib 2>/dev/null | head -n 1)
check "${pydir:-lib/python3.X/site-packages/sphfraclib}/run.py"
check "${pydir:-lib/python3.X/site-packages/sphfraclib}/_installed.py"
# LAMMPS' Python module next to sphfraclib, with the library with the package built in and a link to
# the plain library in lib/
check "${pydir:-lib/python3.X/site-packages/sphfraclib}/../lammps/core.py"
check "${pydir:-lib/python3.X/site-packages/sphfraclib}/../lammps/liblammps_sphfrac.so"
check "${pydir:-lib/python3.X/site-packages/sphfraclib}/../lammps/liblammps.so"
check share/USER-SPHFRAC/examples/tension/in.tension
check share/USER-SPHFRAC/src/USER-SPHFRAC/pair_sphfrac.cpp
check share/USER-SPHFRAC/cmake/USER-SPHFRAC.cmake
check share/doc/USER-SPHFRAC/README.md
check share/doc/USER-SPHFRAC/rst/pair_sphfrac.rst
check share/doc/USER-SPHFRAC/html/pair_sphfrac.html
[ "$fail" = 0 ] || exit 1

# the tree is relocatable: move it, then everything must still be found from the new place
mv "$prefix" "$work/moved"
prefix="$work/moved"
lib=$(ldd "$prefix/bin/lmp" | awk '/liblammps/ {print $3}')
case "$lib" in
  "$prefix"/*) echo "installed lmp loads $lib" ;;
  *) echo "FAIL: installed lmp loads liblammps from '$lib', not from $prefix/lib"; exit 1 ;;
esac

unset SPHFRAC_LMP   # no override: the installed tool must find the installed lmp by itself
cd "$work"        # outside the source and build trees
"$prefix/bin/sphfrac" run --scheme A1 --seed 1 --nx 16 --out case -q
SPHFRAC_PREFIX="$prefix" /usr/bin/python3 - <<'PY'
import json, os, sys
prefix = os.environ["SPHFRAC_PREFIX"]
s = json.load(open("case/summary.json"))
lmp = os.path.normpath(os.path.join("case", s["lammps"]["executable"]))
deck = os.path.normpath(os.path.join("case", s["lammps"]["deck"]))
want_lmp = os.path.join(prefix, "bin", "lmp")
want_deck = os.path.join(prefix, "share", "USER-SPHFRAC", "examples", "tension", "in.tension")
ok = os.path.samefile(lmp, want_lmp) and os.path.samefile(deck, want_deck)
ok = ok and s["status"] == "ok" and s["E_GPa"] > 1 and s["peak_stress_MPa"] > 0
print("installed sphfrac run: lmp %s, deck %s, E %.3f GPa, peak %.4f MPa, %d tensile failures"
      % (lmp, deck, s["E_GPa"], s["peak_stress_MPa"], s["n_tensile"]))
sys.exit(0 if ok else "FAIL: the installed tool did not use the installed lmp and deck")
PY
# the installed LAMMPS Python module: a tiny deck with the package built in (lammps(name="sphfrac"))
# and with the plain library and the installed plugin, each in a fresh interpreter
lib=$(ldd "$prefix/$(dirname "$pydir")/lammps/liblammps_sphfrac.so" | awk '/liblammps/ {print $3}')
case "$lib" in
  "$prefix"/*) echo "installed liblammps_sphfrac.so loads $lib" ;;
  *) echo "FAIL: installed liblammps_sphfrac.so loads liblammps from '$lib', not from $prefix/lib"; exit 1 ;;
esac
for how in builtin plugin; do
  SPHFRAC_PREFIX="$prefix" SPHFRAC_HOW="$how" PYTHONPATH="$prefix/$(dirname "$pydir")" /usr/bin/python3 - <<'PY'
import os, sys
import lammps
prefix, how = os.environ["SPHFRAC_PREFIX"], os.environ["SPHFRAC_HOW"]
if not os.path.realpath(lammps.__file__).startswith(os.path.realpath(prefix) + os.sep):
    sys.exit("FAIL: imported the LAMMPS module %s, not the installed one" % lammps.__file__)
args = ["-log", "none", "-screen", "none", "-nocite"]
if how == "builtin":
    lmp = lammps.lammps(name="sphfrac", cmdargs=args)
else:
    lmp = lammps.lammps(cmdargs=args)
    lmp.command("plugin load %s" % os.path.join(prefix, "lib", "lammps", "plugins", "sphfracplugin.so"))
lib = os.path.realpath(lmp.lib._name)
if not lib.startswith(os.path.realpath(prefix) + os.sep):
    sys.exit("FAIL: the installed module loaded %s, not a library of %s" % (lib, prefix))
lmp.commands_string("""
units si
dimension 2
boundary s s p
atom_style atomic
atom_modify map array
comm_modify vel yes
lattice sq 0.01
region box block 0 10 0 10 -0.5 0.5
create_box 1 box
create_atoms 1 box
mass 1 0.26
pair_style sphfrac h 0.012
pair_coeff * * 2600 17e9 0.2 1e6 3e6 30
region rtop block INF INF 9 INF INF INF
group top region rtop
fix nve all nve
fix top top sphfrac/pull 0 0.005 0 ramp 1e-5
compute st all sphfrac/status
timestep 1e-7
run 20
""")
st = lmp.numpy.extract_compute("st", lammps.LMP_STYLE_GLOBAL, lammps.LMP_TYPE_VECTOR)
mode = lmp.numpy.extract_atom("i_mode")
ok = lmp.get_natoms() == 121 and int(st[0]) == 121 and int((mode == 1).sum()) == 121
print("installed LAMMPS Python module (%s): %s, LAMMPS %d, %d atoms, %d intact"
      % (how, os.path.relpath(lib, prefix), lmp.version(), lmp.get_natoms(), int(st[0])))
lmp.close()
sys.exit(0 if ok else "FAIL: the tiny deck through the installed LAMMPS Python module")
PY
done
echo "INSTALL OK"
