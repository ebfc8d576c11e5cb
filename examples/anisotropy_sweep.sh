#!/usr/bin/env bash
# The angle sweep on periodic plate media (issue 13): plates that wrap across every face
# (mkmedium --periodic all) at 0-90 deg tilt, n = 0.45, several seeds, the paper's column. Each
# medium is solved twice:
#   periodic run: sphdiff --lateral periodic --tensor: tau by the paper's rule (transient, periodic
#                 sides), tau_ss with periodic sides, and the effective diffusivity tensor;
#   walls run:    sphdiff --lateral walls on the same medium (same mkmedium command): tau_ss
#                 between no-flux walls (by default the transient runs to T_v = 0.001 only, so
#                 only its steady value means anything; --tv-walls LIST runs the walled transient).
# Both with --integrator bdf2 (tau within about 1e-4 of Heun's, about 10 x cheaper).
#   examples/anisotropy_sweep.sh [--quick] [--out DIR] [--seeds N] [--angles LIST] [--tv LIST]
#                                [--tv-walls LIST] [common options]
# Writes DIR/runs.csv (one row per solve), DIR/anisotropy_runs.csv (one row per medium: the four
# readings, the tensor, the measured tilt, the model checks), DIR/anisotropy_stats.csv (per angle,
# with the transversely isotropic predictions), DIR/anisotropy_ratio.csv (tau_90 / tau_0 per
# reading), DIR/anisotropy_tables.md and DIR/figures/fig_anisotropy_tau_angle.{png,svg},
# fig_anisotropy_tensor.{png,svg}.
usage() {
  cat <<EOF
usage: anisotropy_sweep.sh [--quick] [--out DIR] [--seeds N] [--angles LIST] [--tv LIST]
                           [--tv-walls LIST] [options]
Periodic plates (mkmedium --periodic all) at each angle (default 0,45,90,15,30,60,75 deg: the
ends and the middle first), n = 0.45, seeds 1..N (default 3), the paper's column. Per medium:
sphdiff --integrator bdf2 --lateral periodic --tensor --tv LIST (default
0.02,0.05,0.1,0.15,0.2,0.25,0.3,0.4) and sphdiff --integrator bdf2 --lateral walls --tv LIST2
(--tv-walls, default 0.001: the walled transient is not needed for the walled steady tau).
EOF
}
SEEDS=3
ANGLES=0,45,90,15,30,60,75
TV_LIST=""
TV_WALLS=""
bad() { echo "anisotropy_sweep: $*" >&2; exit 2; }
tv_list_ok() { [[ $1 =~ ^[0-9]*\.?[0-9]+(,[0-9]*\.?[0-9]+)*$ ]]; }
pipeline_option() {
  case "$1" in
    --seeds)
      [[ $2 =~ ^[1-9][0-9]?$ ]] || bad "--seeds takes a whole number 1-99, not '$2'"
      SEEDS=$2 SHIFT_BY=2 ;;
    --angles)
      [[ $2 =~ ^[0-9]+(\.[0-9]+)?(,[0-9]+(\.[0-9]+)?)*$ ]] || bad "--angles takes a comma list of angles in degrees, not '$2'"
      local a
      for a in ${2//,/ }; do awk -v a="$a" 'BEGIN { exit !(a >= 0 && a <= 90) }' || bad "--angles: $a is outside 0-90 deg"; done
      ANGLES=$2 SHIFT_BY=2 ;;
    --tv)
      tv_list_ok "$2" || bad "--tv takes a comma list of output times T_v, not '$2'"
      TV_LIST=$2 SHIFT_BY=2 ;;
    --tv-walls)
      tv_list_ok "$2" || bad "--tv-walls takes a comma list of output times T_v, not '$2'"
      TV_WALLS=$2 SHIFT_BY=2 ;;
  esac
  return 0
}
source "$(dirname "$0")/lib/common.sh"
parse_common "$@"

if ((QUICK)); then
  # A 4 x 4 x 5 mm periodic box: the same plates, a few seconds per solve.
  SIZE="--size 4mm,4mm,5mm"
  ANGLES=0,45,90
  SEEDS=1
  [[ -n $TV_LIST ]] || TV_LIST=0.05,0.1,0.2,0.4
else
  SIZE=""
  [[ -n $TV_LIST ]] || TV_LIST=0.02,0.05,0.1,0.15,0.2,0.25,0.3,0.4
fi
[[ -n $TV_WALLS ]] || TV_WALLS=0.001
WALLS_TRANSIENT=1
[[ $TV_WALLS == *,* ]] || WALLS_TRANSIENT=0   # one output time: the walls run is there for its steady value
SPH="--integrator bdf2"
echo "seeds: 1..$SEEDS; angles: $ANGLES; periodic run: $SPH --lateral periodic --tensor --tv $TV_LIST; walls run: $SPH --lateral walls --tv $TV_WALLS" >>"$OUT/provenance.txt"

for a in ${ANGLES//,/ }; do
  for s in $(seq 1 "$SEEDS"); do
    mk="--plates --angle $a --porosity 0.45 --seed $s --periodic all $SIZE"
    add_case "pp_a${a}_s$s" "periodic,$a,$s" "$mk" "$SPH --lateral periodic --tensor --tv $TV_LIST"
    add_case "pp_a${a}_s${s}_walls" "walls,$a,$s" "$mk" "$SPH --lateral walls --tv $TV_WALLS"
  done
done
run_cases || true
collect_runs "$OUT/runs.csv" "lateral,angle,seed"

# One row per medium: the periodic run's rule tau and tensor, the walls run's steady tau.
#   tau_p1 <= tau_p2: the two in-plane principal values; tau_perp: the largest, the plate normal's.
#   tau_par = 2 / (1/tau_p1 + 1/tau_p2): the in-plane tau of the transversely isotropic model.
#   tilt_measured = 90 - (angle of the normal's axis from z): the plate tilt the tensor sees
#   (mkmedium: the normal makes 90 - A with z); normal_out_deg: the normal's angle out of the y-z
#   plane (the plates' strike is x).
#   identity_err: |open_zz - 1 / sum_k a_kz^2 / tau_k| and the same for confined, relative, max: the
#   principal decomposition reproduces the tensor's own readings (a check of the formulas below).
#   pred_open, pred_confined: the transversely isotropic model at the requested angle A,
#     d_zz = cos^2 A / tau_par + sin^2 A / tau_perp,   (d^-1)_zz = tau_par cos^2 A + tau_perp sin^2 A,
#   and their relative deviations from the tensor's open_sided_tau.2 and confined_tau.2.
TENSOR="tensor.principal_tau.0 tensor.principal_tau.1 tensor.principal_tau.2 tensor.axis_angle_deg.2 tensor.principal_axes.2.0
 tensor.principal_axes.0.2 tensor.principal_axes.1.2 tensor.principal_axes.2.2 tensor.open_sided_tau.2 tensor.confined_tau.2
 tensor.symmetry_defect tensor.wall_seconds"
{
  echo "angle,seed,porosity_open,tau,tv_chosen,r2,tau_tv0.2,tau_ss_periodic,tau_walls,tau_walls_tv0.2,tau_ss_walls,tau_p1,tau_p2,tau_perp,tau_par,perp_over_par,tilt_measured,tilt_error,normal_out_deg,open_zz,confined_zz,symmetry_defect,identity_err,pred_open,pred_confined,pred_open_dev,pred_confined_dev,tensor_s,status"
  for a in ${ANGLES//,/ }; do
    for s in $(seq 1 "$SEEDS"); do
      p=$OUT/cases/pp_a${a}_s$s w=$OUT/cases/pp_a${a}_s${s}_walls
      st_p=$(cat "$p/status" 2>/dev/null || echo missing) st_w=$(cat "$w/status" 2>/dev/null || echo missing)
      if [[ $st_p == ok && $st_w == ok ]]; then
        pv=$("$REPORT_FIELD" "$p/report.json" tau tv_chosen r2 tau_steady porosity_open $TENSOR)
        wv=$("$REPORT_FIELD" "$w/report.json" tau tau_steady)
        t2p=$(awk -F, '$1 == 0.2 { print $2; f = 1 } END { if (!f) print "nan" }' "$p/series.csv")
        t2w=$(awk -F, '$1 == 0.2 { print $2; f = 1 } END { if (!f) print "nan" }' "$w/series.csv")
        echo "$a,$s,$pv,$wv,$t2p,$t2w,$WALLS_TRANSIENT"
      else
        echo "$a,$s,missing,$st_p/$st_w"
      fi
    done
  done | awk -F, -v OFS=, '
    function abs(x) { return x < 0 ? -x : x }
    $3 == "missing" { line = $1 "," $2; for (i = 0; i < 26; i++) line = line ",nan"; print line, $4; next }
    {
      A = $1; s = $2; tau = $3; tv = $4; r2 = $5; ssp = $6; nopen = $7
      p1 = $8; p2 = $9; pn = $10; nang = $11; nx = $12; a0z = $13; a1z = $14; a2z = $15
      open = $16; conf = $17; sym = $18; tsec = $19; tw = $20; ssw = $21; t2p = $22; t2w = $23
      if (!$24) { tw = "nan"; t2w = "nan" }   # the walled transient ran to T_v = 0.001 only
      pi = atan2(0, -1); c2 = cos(A * pi / 180) ^ 2; s2 = 1 - c2
      par = 2 / (1 / p1 + 1 / p2)
      idopen = 1 / (a0z ^ 2 / p1 + a1z ^ 2 / p2 + a2z ^ 2 / pn)
      idconf = a0z ^ 2 * p1 + a1z ^ 2 * p2 + a2z ^ 2 * pn
      ide = abs(idopen / open - 1); if (abs(idconf / conf - 1) > ide) ide = abs(idconf / conf - 1)
      popen = 1 / (c2 / par + s2 / pn); pconf = par * c2 + pn * s2
      tilt = 90 - nang
      nout = atan2(abs(nx), sqrt(1 - nx * nx)) * 180 / pi
      printf "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.4f,%.4f,%.4f,%.6g,%.6g,%.3g,%.3g,%.6g,%.6g,%.5f,%.5f,%s,ok\n",
        A, s, nopen, tau, tv, r2, t2p, ssp, tw, t2w, ssw, p1, p2, pn, par, pn / par, tilt, tilt - A, nout,
        open, conf, sym, ide, popen, pconf, popen / open - 1, pconf / conf - 1, tsec
    }'
} >"$OUT/anisotropy_runs.csv"

# Per angle: mean and sample sd over the seeds, then the model curves from the means.
STATS="$EXAMPLES_DIR/lib/stats.awk"
VALS=tau,tau_tv0.2,tau_ss_periodic,tau_walls,tau_walls_tv0.2,tau_ss_walls,open_zz,confined_zz,tau_p1,tau_p2,tau_perp,tau_par,perp_over_par,tilt_measured,tilt_error,normal_out_deg,pred_open_dev,pred_confined_dev,identity_err,porosity_open,tv_chosen,r2
awk -F, -v by=angle -v vals=$VALS -f "$STATS" "$OUT/anisotropy_runs.csv" |
  { IFS= read -r h; echo "$h"; sort -t, -k1,1n; } |
  awk -F, -v OFS=, '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print $0, "model_open", "model_confined"; next }
    {
      pi = atan2(0, -1); c2 = cos($c["angle"] * pi / 180) ^ 2; s2 = 1 - c2
      par = $c["tau_par_mean"]; pn = $c["tau_perp_mean"]
      if (par == "nan" || pn == "nan") { print $0, "nan", "nan"; next }
      printf "%s,%.6g,%.6g\n", $0, 1 / (c2 / par + s2 / pn), par * c2 + pn * s2
    }' >"$OUT/anisotropy_stats.csv"

# The material's principal values over every medium of the sweep (one tensor per medium; the
# plates are the same Boolean model rotated, so tau_par and tau_perp should not depend on the angle).
read -r PAR_ALL PERP_ALL RATIO_ALL RATIO_SD N_ALL < <(awk -F, '
  NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  $c["status"] == "ok" { n++; a += $c["tau_par"]; b += $c["tau_perp"]; r += $c["perp_over_par"]; rr += $c["perp_over_par"] ^ 2 }
  END { if (!n) { print "nan nan nan nan 0"; exit }
        v = n > 1 ? (rr - r * r / n) / (n - 1) : 0; if (v < 0) v = 0
        printf "%.6g %.6g %.6g %.6g %d\n", a / n, b / n, r / n, sqrt(v), n }' "$OUT/anisotropy_runs.csv")
echo "sweep means over $N_ALL media: tau_par $PAR_ALL, tau_perp $PERP_ALL, tau_perp / tau_par $RATIO_ALL +- $RATIO_SD" >>"$OUT/provenance.txt"

# The paper's "tau_90 > 3 tau_0", per reading: the ratio of the angle means at 90 and 0 deg.
awk -F, -v OFS=, -v ratio="$RATIO_ALL" -v rsd="$RATIO_SD" -v nall="$N_ALL" '
  NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  $c["angle"] == 0 || $c["angle"] == 90 { for (k in c) v[$c["angle"], k] = $c[k]; have[$c["angle"]] = 1 }
  END {
    print "reading,a,b,b_over_a"
    if (!(0 in have) || !(90 in have)) exit
    n = split("tau:tau (rule; periodic sides),tau_tv0.2:tau at T_v = 0.2 (periodic sides),tau_walls:tau (rule; walls),tau_ss_periodic:tau_ss periodic sides,tau_ss_walls:tau_ss walls,open_zz:tensor open-sided tau_zz,confined_zz:tensor confined tau_zz", R, ",")
    for (i = 1; i <= n; i++) {
      split(R[i], kv, ":"); k = kv[1] "_mean"
      a = v[0, k]; b = v[90, k]
      if (a == "nan" || b == "nan" || a == "") continue
      printf "%s,%.4g,%.4g,%.4g\n", kv[2], a, b, b / a
    }
    printf "tensor tau_perp / tau_par (0 deg media),%.4g,%.4g,%.4g\n", v[0, "tau_par_mean"], v[0, "tau_perp_mean"], v[0, "tau_perp_mean"] / v[0, "tau_par_mean"]
    printf "tensor tau_perp / tau_par (90 deg media),%.4g,%.4g,%.4g\n", v[90, "tau_par_mean"], v[90, "tau_perp_mean"], v[90, "tau_perp_mean"] / v[90, "tau_par_mean"]
    printf "tensor tau_perp / tau_par (all %d media; ratio +- sd),nan,nan,%.4g +- %.2g\n", nall, ratio, rsd
  }' "$OUT/anisotropy_stats.csv" >"$OUT/anisotropy_ratio.csv"

MD="$EXAMPLES_DIR/lib/md_table.awk"
{
  echo "## Readings per angle (mean and sample sd over seeds)"
  awk -F, -v cols=angle,n,tau_mean,tau_sd,tau_tv0.2_mean,tau_walls_mean,tau_ss_periodic_mean,tau_ss_periodic_sd,tau_ss_walls_mean,tau_ss_walls_sd,open_zz_mean,open_zz_sd,confined_zz_mean,confined_zz_sd -f "$MD" "$OUT/anisotropy_stats.csv"
  echo
  echo "## Tensor per angle"
  awk -F, -v cols=angle,n,tau_p1_mean,tau_p2_mean,tau_perp_mean,tau_perp_sd,perp_over_par_mean,tilt_measured_mean,tilt_measured_sd,normal_out_deg_mean,model_open,model_confined,pred_open_dev_mean,pred_confined_dev_mean,identity_err_max -f "$MD" "$OUT/anisotropy_stats.csv"
  echo
  echo "## tau_90 / tau_0 (a, b: the angle means at 0 and 90 deg; tensor rows: tau_par and tau_perp)"
  awk -F, -v cols=reading,a,b,b_over_a -f "$MD" "$OUT/anisotropy_ratio.csv"
} >"$OUT/anisotropy_tables.md"

gp_num() { [[ $1 =~ ^[-+]?[0-9.]+([eE][-+]?[0-9]+)?$ ]] && echo "$1" || echo NaN; }
plot fig_anisotropy_tau_angle.gp "$OUT" "$OUT/figures" "tau_par_all=$(gp_num "$PAR_ALL"); tau_perp_all=$(gp_num "$PERP_ALL"); walls_transient=$WALLS_TRANSIENT"
plot fig_anisotropy_tensor.gp "$OUT" "$OUT/figures"
check_cases
finish
