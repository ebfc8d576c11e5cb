#!/usr/bin/env bash
# Resolution study: the same media (plates at 0, 45, 90 deg and the DEM sphere column) voxelised
# at several lattice spacings; tau, R^2, the steady estimate and the closed-pore fraction vs dx.
#   examples/resolution_study.sh [--quick] [--out DIR] [--dx LIST] [--size X,Y,Z] [--seeds N]
# The plates are drawn once per seed at the coarsest dx with the target porosity; every finer dx
# re-draws the same plates (same seed, `--count` fixed at that number), so only the voxelisation
# changes. The sphere packing does not depend on dx (same seed, same DEM).
# Writes DIR/resolution_runs.csv, DIR/resolution_stats.csv, DIR/figures/resolution.*.
usage() {
  cat <<EOF
usage: resolution_study.sh [--quick] [--out DIR] [--dx LIST] [--size X,Y,Z] [--seeds N] [--tv LIST]
       [--steady-only] [--sphere-count N] [--no-spheres]
Default: dx = 0.2mm,0.1mm on the paper's 12 x 12 x 17.5 mm column, seed 1, T_v = 0.1,0.2.
--steady-only: only the steady-state tau matters (the transient runs to T_v = 0.001 only, so its
tau and R^2 mean nothing): a fine lattice on the full column at a fraction of the cost.
--sphere-count N: spheres for a smaller --size (the default suits the paper's column).
--no-spheres: plates only (a small box may not reach the spheres' target porosity).
EOF
}
DX_LIST=0.2mm,0.1mm
SIZE_ARG=""
SEEDS=1
TVS=0.1,0.2
SPHERE_COUNT=""
STEADY_ONLY=0
NO_SPHERES=0
pipeline_option() {
  case "$1" in
    --no-spheres) NO_SPHERES=1 SHIFT_BY=1 ;;
    --steady-only) STEADY_ONLY=1 SHIFT_BY=1 ;;
    --dx) DX_LIST=$2 SHIFT_BY=2 ;;
    --size) SIZE_ARG=$2 SHIFT_BY=2 ;;
    --seeds) SEEDS=$2 SHIFT_BY=2 ;;
    --tv) TVS=$2 SHIFT_BY=2 ;;
    --sphere-count) SPHERE_COUNT=$2 SHIFT_BY=2 ;;
  esac
  return 0
}
source "$(dirname "$0")/lib/common.sh"
parse_common "$@"

if ((QUICK)); then
  SIZE_ARG=4mm,4mm,5mm
  SPHERE_COUNT=40
  SPHERE_N=$QUICK_SPHERE_POROSITY
  DX_LIST=0.2mm,0.1mm
  TVS=0.1,0.2
fi
SPHERE_N=${SPHERE_N:-0.45}
((STEADY_ONLY)) && TVS=0.001
SIZE=${SIZE_ARG:+--size $SIZE_ARG}
SPH=${SPHERE_COUNT:+--sphere-count $SPHERE_COUNT}
COARSE=${DX_LIST%%,*}
echo "dx: $DX_LIST; size: ${SIZE_ARG:-default}; seeds 1..$SEEDS; T_v $TVS$( ((STEADY_ONLY)) && echo " (steady only)")" >>"$OUT/provenance.txt"
mm() { echo "${1%mm}"; }  # dx label in mm (the list is given in mm)
[[ $DX_LIST =~ ^[0-9.]+mm(,[0-9.]+mm)*$ ]] || { echo "resolution_study: --dx takes lengths in mm, e.g. 0.2mm,0.1mm" >&2; exit 2; }

# Phase 1: the coarsest lattice fixes each plate medium's plate count.
for s in $(seq 1 "$SEEDS"); do
  for a in 0 45 90; do
    add_case "plates_${a}_dx$(mm "$COARSE")_s$s" "plates_$a,$(mm "$COARSE"),$s" \
      "--plates --angle $a --porosity 0.45 --seed $s --dx $COARSE $SIZE" "$(sph_tv_args $TVS)"
  done
done
run_cases || true

# Phase 2: the finer lattices, same plates; then the spheres (a DEM each) at every dx.
for s in $(seq 1 "$SEEDS"); do
  for dx in ${DX_LIST//,/ }; do
    [[ $dx == "$COARSE" ]] && continue
    for a in 0 45 90; do
      count=$(plate_count "$OUT/cases/plates_${a}_dx$(mm "$COARSE")_s$s")
      add_case "plates_${a}_dx$(mm "$dx")_s$s" "plates_$a,$(mm "$dx"),$s" \
        "--plates --angle $a --count $count --seed $s --dx $dx $SIZE" "$(sph_tv_args $TVS)"
    done
  done
done
for s in $(seq 1 "$SEEDS"); do
  ((NO_SPHERES)) && break
  for dx in ${DX_LIST//,/ }; do
    add_case "spheres_dx$(mm "$dx")_s$s" "spheres,$(mm "$dx"),$s" \
      "--spheres --porosity $SPHERE_N --seed $s --dx $dx $SIZE $SPH" "$(sph_tv_args $TVS)"
  done
done
run_cases || true
collect_runs "$OUT/resolution_runs.csv" "medium,dx_mm,seed"
VALS=tau,tau_steady,r2,porosity,porosity_open,closed_percent,n_particles,sphdiff_s
[[ ,$TVS, == *,0.2,* ]] && VALS=$VALS,tau_tv0.2
awk -F, -v by=medium,dx_mm -v vals=$VALS \
  -f "$EXAMPLES_DIR/lib/stats.awk" "$OUT/resolution_runs.csv" | { IFS= read -r h; echo "$h"; sort -t, -k1,1 -k2,2n; } >"$OUT/resolution_stats.csv"
plot resolution.gp "$OUT" "$OUT/figures"
check_cases
finish
