#!/usr/bin/env bash
# The paper's section 2.2: plate media at 0, 15, ..., 90 deg tilt and the sphere column, all at
# n = 0.45, several seeds each, solved to a series of time factors.
#   examples/angle_sweep.sh [--quick] [--out DIR] [--seeds N] [--tv LIST] [common options]
# Writes DIR/runs.csv (one row per run), DIR/runs-series.csv (tau, R^2 at every T_v), the group
# statistics, the figures (paper Figs. 8, 9, 10, media and concentration mid-slices) in DIR/figures.
usage() {
  cat <<EOF
usage: angle_sweep.sh [--quick] [--out DIR] [--seeds N] [--tv LIST] [--tv-long LIST] [--angles LIST]
                      [--plates-only] [options]
Plates at each angle (default 0,15,30,45,60,75,90 deg) and the DEM sphere column, n = 0.45,
seeds 1..N (default 3), each solved by sphdiff to the output times LIST (comma-separated T_v).
One extra run (plates at 0 deg, seed 1) keeps its closed pores (mkmedium --keep-closed) to show
their effect (paper Fig. 7b, Fig. 9). --tv-long: the output times of the picture cases (seed 1
at 0, 45, 90 deg and of the spheres). --plates-only: no sphere column and no --keep-closed run.
EOF
}
SEEDS=3
ANGLES=0,45,90,15,30,60,75   # the angles of Figs. 8-9 first
TV_LIST=""
TV_LONG=""
PLATES_ONLY=0
pipeline_option() {
  case "$1" in
    --plates-only) PLATES_ONLY=1 SHIFT_BY=1 ;;
    --seeds) SEEDS=$2 SHIFT_BY=2 ;;
    --tv) TV_LIST=$2 SHIFT_BY=2 ;;
    --tv-long) TV_LONG=$2 SHIFT_BY=2 ;;
    --angles) ANGLES=$2 SHIFT_BY=2 ;;
  esac
  return 0
}
source "$(dirname "$0")/lib/common.sh"
parse_common "$@"

if ((QUICK)); then
  # A 4 x 4 x 5 mm column: the same plates and spheres, a few hundred steps.
  SIZE="--size 4mm,4mm,5mm"
  SPHERES=$QUICK_SPHERES
  SPHERE_N=$QUICK_SPHERE_POROSITY
  ANGLES=0,45,90
  SEEDS=1
  [[ -n $TV_LIST ]] || TV_LIST=0.05,0.1,0.2,0.4
  [[ -n $TV_LONG ]] || TV_LONG=$TV_LIST,0.5
else
  SIZE=""
  SPHERES=""
  SPHERE_N=0.45
  [[ -n $TV_LIST ]] || TV_LIST=0.02,0.05,0.1,0.15,0.2,0.25,0.3,0.4
  [[ -n $TV_LONG ]] || TV_LONG=$TV_LIST,0.5,0.6,0.7,0.8,0.9,1.0
fi
echo "seeds: 1..$SEEDS; angles: $ANGLES; output T_v: $TV_LIST (picture cases: $TV_LONG)" >>"$OUT/provenance.txt"

# Pictures: keep seed 1 at 0, 45, 90 deg and of the spheres, with a mid-slice preview and the
# particle concentrations at T_v = 0.2.
pic() { if [[ $1 == 1 ]]; then echo keep; fi; }
PREVIEW="--preview preview.png"
SNAP=$(sph_snapshot_args 0.2)

for a in ${ANGLES//,/ }; do
  for s in $(seq 1 "$SEEDS"); do
    keep=""
    [[ $a == 0 || $a == 45 || $a == 90 ]] && keep=$(pic $s)
    add_case "plates_a${a}_s$s" "plates,$a,$s" "--plates --angle $a --porosity 0.45 --seed $s $SIZE $PREVIEW" \
      "$(sph_tv_args $( [[ -n $keep ]] && echo $TV_LONG || echo $TV_LIST)) $( [[ -n $keep ]] && echo "$SNAP")" "$keep"
  done
done
# The sphere packings (a DEM each, the slowest media) after the plates.
if ((!PLATES_ONLY)); then
  for s in $(seq 1 "$SEEDS"); do
    add_case "spheres_s$s" "spheres,nan,$s" "--spheres --porosity $SPHERE_N --seed $s $SPHERES $PREVIEW" \
      "$(sph_tv_args $( [[ $s == 1 ]] && echo $TV_LONG || echo $TV_LIST)) $( [[ $s == 1 ]] && echo "$SNAP")" "$(pic $s)"
  done
  add_case "plates_a0_s1_keepclosed" "plates_keepclosed,0,1" \
    "--plates --angle 0 --porosity 0.45 --seed 1 --keep-closed $SIZE $PREVIEW" \
    "$(sph_tv_args 0.1,0.2) $SNAP" keep  # only for its picture: sphdiff drops closed pores itself
fi
run_cases || true
collect_runs "$OUT/runs.csv" "kind,angle,seed"

# Group statistics: per angle (plates), the spheres, and per group and T_v for Figs. 8-9.
STATS="$EXAMPLES_DIR/lib/stats.awk"
awk -F, -v by=angle -v vals=tau,tau_tv0.2,tau_tv0.4,tau_steady,r2,tv_chosen,porosity,porosity_open,closed_percent,sphdiff_s -v where=kind=plates \
  -f "$STATS" "$OUT/runs.csv" | { IFS= read -r h; echo "$h"; sort -t, -k1,1n; } >"$OUT/angle_stats.csv"
awk -F, -v by=kind -v vals=tau,tau_tv0.2,tau_tv0.4,tau_steady,r2,tv_chosen,porosity,porosity_open,closed_percent,sphdiff_s -v where=kind=spheres \
  -f "$STATS" "$OUT/runs.csv" >"$OUT/sphere_stats.csv"
for g in plates_0 plates_45 plates_90 spheres plates_keepclosed_0; do
  kind=${g%_*}; angle=${g##*_}
  [[ $g == spheres ]] && kind=spheres angle=nan
  awk -F, -v k="$kind" -v a="$angle" 'NR == 1 || ($1 == k && $2 == a)' "$OUT/runs-series.csv" |
    awk -F, -v by=tv -v vals=tau,r2 -f "$STATS" >"$OUT/series_$g.csv"
done

read -r SPH_MEAN SPH_SD < <(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } { print $c["tau_mean"], $c["tau_sd"] }' "$OUT/sphere_stats.csv") || true
[[ ${SPH_MEAN:-nan} == nan ]] && SPH_MEAN=NaN SPH_SD=0
plot fig8_tau_tv.gp "$OUT" "$OUT/figures"
plot fig9_r2_tv.gp "$OUT" "$OUT/figures"
plot fig10_tau_angle.gp "$OUT" "$OUT/figures" "sph_mean=${SPH_MEAN:-NaN}; sph_sd=${SPH_SD:-0}"
for id in spheres_s1 plates_a0_s1 plates_a45_s1 plates_a90_s1 plates_a0_s1_keepclosed; do
  [[ -f $OUT/cases/$id/preview.png ]] && cp "$OUT/cases/$id/preview.png" "$OUT/figures/media_$id.png"
  concentration_slice "$OUT/cases/$id" "$OUT/figures/conc_$id" 0.2 || echo "angle_sweep: no concentration slice for $id" >&2
done
check_cases
finish
