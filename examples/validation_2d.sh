#!/usr/bin/env bash
# The paper's 2-D checks (section 1.4): the n = 1 control (Fig. 3) and the in-line circle array
# over porosity (Fig. 4), beside Maxwell's bound tau = 2 - n and the Perrins-McKenzie-McPhedran
# formula for square arrays of cylinders (METHOD.md section 7).
#   examples/validation_2d.sh [--quick] [--out DIR] [--fine-dx DX] [--fine-porosities LIST] [common options]
# Writes DIR/validation_2d.csv (one row per medium), DIR/n1_profiles.csv, DIR/figures/fig3_*, fig4_*.
usage() {
  cat <<EOF
usage: validation_2d.sh [--quick] [--out DIR] [--fine-dx DX] [--fine-porosities LIST] [options]
The n = 1 control (paper Fig. 3) and the 2-D in-line circle array (12 mm square, 4 x 4 circles on a
3 mm pitch) over porosity (paper Fig. 4), with the paper's own case (radius 1 mm, dx = 0.1 mm).
A few porosities (--fine-porosities, default "0.36 0.45 0.65") are also run on a finer lattice
(--fine-dx, default 0.05mm; "" to skip) to show how much of the gap to the reference is resolution.
EOF
}
FINE_DX=0.05mm
FINE_POROSITIES="0.36 0.45 0.65"
pipeline_option() {
  case "$1" in
    --fine-dx) FINE_DX=$2 SHIFT_BY=2 ;;
    --fine-porosities) FINE_POROSITIES=$2 SHIFT_BY=2 ;;
  esac
  return 0
}
source "$(dirname "$0")/lib/common.sh"
parse_common "$@"

if ((QUICK)); then
  DX=0.2mm
  POROSITIES="0.45 0.65 0.85"
  TVS=0.005,0.05,0.1,0.2
  FINE_DX=0.1mm
  FINE_POROSITIES=0.65
else
  DX=0.1mm
  POROSITIES="0.32 0.36 0.40 0.45 0.50 0.55 0.60 0.65 0.70 0.75 0.80 0.85 0.90 0.95"
  TVS=0.005,0.02,0.05,0.1,0.15,0.2,0.3,0.4
fi

# The paper's case: radius 1.0 mm (n = 0.649, 9,344 fluid particles at dx = 0.1 mm).
add_case paper "paper,${DX%mm},1" "--inline --dim 2 --dx $DX --radius 1mm --seed 1" "$(sph_tv_args $TVS)"
for n in $POROSITIES; do
  add_case "n$n" "sweep,${DX%mm},1" "--inline --dim 2 --dx $DX --porosity $n --seed 1" "$(sph_tv_args $TVS)"
done
if [[ -n $FINE_DX ]]; then
  for n in $FINE_POROSITIES; do
    add_case "fine_n${n}_dx${FINE_DX%mm}" "fine,${FINE_DX%mm},1" "--inline --dim 2 --dx $FINE_DX --porosity $n --seed 1" \
      "$(sph_tv_args 0.1,0.2)"
  done
fi
run_cases || true
collect_runs "$OUT/validation_2d.csv" "set,dx_mm,seed"

# The n = 1 control (sphdiff --n1-check: the paper's 120 x 120 square with no solid) and, beside it in
# Fig. 3, the profiles of the paper's n = 0.65 case.
N1_STATUS=0
run_n1_check "$OUT/n1" 2 || N1_STATUS=$?
cp "$OUT/n1/n1_profiles.csv" "$OUT/n1_profiles.csv"
# Its summary from sphdiff's CSVs (not its log): per T_v, max |C_SPH - C_eq11| over the profile
# (C_free is eq. 11, the slab solution at tau = 1) and the fitted tau and R^2.
awk -F, 'BEGIN { print "tv,max_abs_error,tau,r2" }
  FNR == 1 { next }
  NR == FNR { d = $3 - $5; if (d < 0) d = -d; if (!($1 in e) || d > e[$1]) e[$1] = d; next }
  { printf "%s,%s,%s,%s\n", $1, ($1 in e) ? sprintf("%.6g", e[$1]) : "nan", $2, $3 }' \
  "$OUT/n1/n1_profiles.csv" "$OUT/n1/n1_series.csv" >"$OUT/n1_summary.csv"
cp "$OUT/cases/paper/report_profiles.csv" "$OUT/paper_profiles.csv" 2>/dev/null || true

# References at each medium's porosity, for the table: Maxwell (2 - n) and PMM (n / sigma).
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print "set,dx_mm,porosity,tau,tau_tv0.2,tau_steady,r2,tau_maxwell,tau_pmm"; next }
  { n = $c["porosity"]; f = 1 - n
    s = 1 - 2 * f / (1 + f - 0.305828 * f^4 / (1 - 1.402960 * f^8) - 0.013362 * f^8)
    printf "%s,%s,%s,%s,%s,%s,%s,%.4f,%.4f\n", $c["set"], $c["dx_mm"], n, $c["tau"], $c["tau_tv0.2"], $c["tau_steady"], $c["r2"], 2 - n, n / s }' \
  "$OUT/validation_2d.csv" >"$OUT/validation_2d_refs.csv"

plot fig3_n1.gp "$OUT" "$OUT/figures"
plot fig4_2d.gp "$OUT" "$OUT/figures"
check_cases
((N1_STATUS == 0)) || { echo "validation_2d: the n = 1 check failed (status $N1_STATUS, see $OUT/n1/n1_check.log)" >&2; exit 1; }
finish
