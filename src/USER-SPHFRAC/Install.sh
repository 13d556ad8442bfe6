# Install/uninstall USER-SPHFRAC into a LAMMPS source tree for the traditional make build:
#   cp -r src/USER-SPHFRAC /path/to/lammps/src/ && cd /path/to/lammps/src && make yes-user-sphfrac && make mpi
# (called by LAMMPS' make as: sh Install.sh 1|0|2 from inside src/)

mode=$1
# (sphfrac_failure*.h: the interface, the registry and one header per failure criterion)
files="pair_sphfrac.cpp pair_sphfrac.h pair_sphfrac_settings.cpp pair_sphfrac_cuts.cpp pair_sphfrac_nearlist.cpp
       pair_sphfrac_nonlocal.cpp pair_sphfrac_avx2.cpp pair_sphfrac_fma.cpp pair_sphfrac_avx512.cpp sphfrac_isa_unit.h pair_sphfrac_loops.h fix_sphfrac_pull.cpp fix_sphfrac_pull.h
       fix_sphfrac_print.cpp fix_sphfrac_print.h pair_sphfrac_checks.cpp sphfrac_checks.h
       fix_sphfrac_platen.cpp fix_sphfrac_platen.h fix_sphfrac_fluid.cpp fix_sphfrac_fluid.h
       fix_sphfrac_insitu.cpp fix_sphfrac_insitu.h fix_sphfrac_viscous.cpp fix_sphfrac_viscous.h pair_sphfrac_cluster.cpp sphfrac_fluid_balance.h
       pair_sphfrac_faces.cpp pair_sphfrac_faces.h sphfrac_crackface.h
       compute_sphfrac_status.cpp compute_sphfrac_status.h
       sphfrac_compat.h sphfrac_kernels.h sphfrac_physics.h sphfrac_loading.h
       sphfrac_failure*.h sphfrac_geometry.h sphfrac_simd.h sphfrac_records.h sphfrac_pair_terms.h"

action () {
  if [ "$mode" = "0" ]; then
    rm -f ../$1
  elif ! cmp -s $1 ../$1; then
    if [ "$mode" = "2" ]; then
      if [ -e ../$1 ]; then cp $1 ..; fi
    else
      cp $1 ..
    fi
  fi
}

for f in $files; do action $f; done

# pair_style sphfrac/omp only with the OPENMP package installed (it uses its thr_omp.h)
for f in pair_sphfrac_omp.cpp pair_sphfrac_omp.h; do
  if [ "$mode" = "0" ] || [ ! -e ../thr_omp.h ]; then
    rm -f ../$f
  else
    action $f
  fi
done

# numeric LAMMPS version for sphfrac_compat.h, from version.h (e.g. "29 Sep 2021" -> 20210929)
if [ "$mode" = "0" ]; then
  rm -f ../sphfrac_version.h
else
  v=$(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' ../version.h)
  set -- $v
  m=$(echo "JanFebMarAprMayJunJulAugSepOctNovDec" | awk -v m="$2" '{print (index($0,m)+2)/3}')
  printf '#define LAMMPS_VERSION_NUMBER %04d%02d%02d\n' "$3" "$m" "$1" > ../sphfrac_version.h.new
  cmp -s ../sphfrac_version.h.new ../sphfrac_version.h || mv ../sphfrac_version.h.new ../sphfrac_version.h
  rm -f ../sphfrac_version.h.new
fi
