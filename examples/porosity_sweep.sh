#!/usr/bin/env bash
# The paper's section 2.3 (Fig. 11): plate media over a porosity range, tau taken at T_v = 0.2,
# fitted with tau = n^(1-b) by GSL (tau_powerfit); and the DEM sphere column at several porosities.
#   examples/porosity_sweep.sh [--quick] [--out DIR] [--angle A] [--porosities LIST] [--seeds N]
# Writes DIR/porosity_runs.csv, DIR/fit.gp (b, its standard error, R^2), DIR/figures/fig11_*.
usage() {
  cat <<EOF
usage: porosity_sweep.sh [--quick] [--out DIR] [--angle A] [--porosities LIST] [--seeds N]
                         [--sphere-porosities LIST] [--size X,Y,Z] [options]
Plate media (tilt A deg, default 45) at each target porosity of LIST (default 15 values from
0.30 to 0.86) and seeds 1..N (default 3): 45 media by default. Sphere columns at each porosity of
the sphere list (default 0.40,0.42,0.45). tau is taken at T_v = 0.2 as in the paper.
--size gives the plate media a smaller column than the paper's 12 x 12 x 17.5 mm (the sphere
columns keep the paper's size), to fit a 45-medium sweep into less time.
EOF
}
ANGLE=45
POROSITIES=0.30,0.34,0.38,0.42,0.46,0.50,0.54,0.58,0.62,0.66,0.70,0.74,0.78,0.82,0.86
SPHERE_POROSITIES=0.40,0.42,0.45
SEEDS=3
PLATE_SIZE=""
pipeline_option() {
  case "$1" in
    --size) PLATE_SIZE=$2 SHIFT_BY=2 ;;
    --angle) ANGLE=$2 SHIFT_BY=2 ;;
    --porosities) POROSITIES=$2 SHIFT_BY=2 ;;
    --sphere-porosities) SPHERE_POROSITIES=$2 SHIFT_BY=2 ;;
    --seeds) SEEDS=$2 SHIFT_BY=2 ;;
  esac
  return 0
}
source "$(dirname "$0")/lib/common.sh"
parse_common "$@"

TVS=0.1,0.2
if ((QUICK)); then
  SIZE="--size 4mm,4mm,5mm"
  SPHERES=$QUICK_SPHERES
  POROSITIES=0.40,0.55,0.70,0.85
  SPHERE_POROSITIES=$QUICK_SPHERE_POROSITY
  SEEDS=1
else
  SIZE=${PLATE_SIZE:+--size $PLATE_SIZE}
  SPHERES=""
fi
echo "plates at $ANGLE deg in a ${PLATE_SIZE:-12mm,12mm,17.5mm} column, porosities $POROSITIES, seeds 1..$SEEDS; spheres at $SPHERE_POROSITIES; T_v $TVS" >>"$OUT/provenance.txt"

for n in ${POROSITIES//,/ }; do
  for s in $(seq 1 "$SEEDS"); do
    add_case "plates_n${n}_s$s" "plates,$ANGLE,$n,$s" "--plates --angle $ANGLE --porosity $n --seed $s $SIZE" \
      "$(sph_tv_args $TVS) --tau-at 0.2"
  done
done
# The sphere columns (a DEM each, the slowest media) after the plates.
for n in ${SPHERE_POROSITIES//,/ }; do
  add_case "spheres_n${n}" "spheres,nan,$n,1" "--spheres --porosity $n --seed 1 $SPHERES" "$(sph_tv_args $TVS) --tau-at 0.2"
done
run_cases || true
collect_runs "$OUT/porosity_runs.csv" "kind,angle,target,seed"

# The fit over the plate media: (porosity, tau at T_v = 0.2).
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  $c["kind"] == "plates" { print $c["porosity"] "," $c["tau_tv0.2"] }' "$OUT/porosity_runs.csv" |
  "$POWERFIT" >"$OUT/fit.gp"
# The same on the steady-state estimate, which does not depend on the chosen time.
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  $c["kind"] == "plates" { print $c["porosity"] "," $c["tau_steady"] }' "$OUT/porosity_runs.csv" |
  "$POWERFIT" >"$OUT/fit_steady.gp" || true
cat "$OUT/fit.gp" >&2
plot fig11_tau_n.gp "$OUT" "$OUT/figures"
check_cases
finish
