#!/usr/bin/env bash
# Converged tau of one medium definition: the same geometry at dx, dx/2, ..., dx/2^(levels-1),
# steady solves (and the tensor where the medium is periodic along every axis), the observed
# order, the Richardson value and its grid convergence index, a plot of tau against dx.
#   examples/converge.sh [--out DIR] [--dx 0.2mm] [--levels 3] [--lateral L] -- <mkmedium args>
# Plates: the coarsest level draws to the target porosity; every finer level re-draws the same
# plates (same seed, `--count` fixed at the number drawn), so only the voxelisation changes.
# Spheres: the DEM packing does not depend on dx (same seed). Inline arrays are analytic.
# Images (--image) have no geometry beyond their voxels, so only coarsening applies: the finest
# level is the image itself, level k the image coarsened by 2^(levels-1-k) (mkmedium --coarsen).
# Writes DIR/converge.csv, DIR/converge.json, DIR/converge.md (also printed), DIR/figures/converge.*.
usage() {
  cat <<EOF
usage: converge.sh [--quick] [--out DIR] [--dx 0.2mm] [--levels 3] [--lateral walls|periodic|mirror]
       [common options] -- <mkmedium generator args: --plates ... | --inline ... | --spheres ... | --image ...>
Level k is solved at dx / 2^k (k = 0 .. levels-1, levels 2 to 5). Each level: mkmedium <args>
--size <the coarsest lattice's column> --dx D, then sphdiff --steady-only --lateral L, plus --tensor
when the args include --periodic all.
An image (--image F, with mkmedium's --dx for its voxel size when the file states none) is
refined by nothing: level levels-1 is the image itself and level k the image coarsened by
2^(levels-1-k) (mkmedium --coarsen: each block's majority, ties pore); --dx does not apply, and the
image's extents must be multiples of 2^(levels-1) (crop with mkmedium's --crop).
--dx: the coarsest spacing, in mm or um (default 0.2mm).
--lateral: default periodic when the args include --periodic lateral|all, else walls.
--quick: a 2-D in-line circle array (2 x 2 circles, 6 mm square) at 0.2/0.1/0.05 mm, seconds;
  takes no generator arguments.
Before anything is written, mkmedium builds the coarsest level in a temporary directory and the
finest level's memory is estimated from its lattice (x 2^(levels-1) per axis) and open porosity;
a ladder that would not fit in MemAvailable is refused (exit 2).
EOF
}
DX=0.2mm
LEVELS=3
LATERAL=""
GEN=()
SEEN_SEP=0
# Options of this pipeline, consumed by parse_common's hook; they were checked before it ran.
pipeline_option() {
  case "$1" in
    --dx|--levels|--lateral) SHIFT_BY=2 ;;
  esac
  return 0
}
source "$(dirname "$0")/lib/common.sh"

# The arguments before `--` are this pipeline's and the common ones, those after are mkmedium's.
PRE=()
for a in "$@"; do
  if ((SEEN_SEP)); then GEN+=("$a"); elif [[ $a == -- ]]; then SEEN_SEP=1; else PRE+=("$a"); fi
done
# A first pass over PRE for what must be known before parse_common creates DIR: this pipeline's
# options, the help, and the tool lookup for the probe.
PROBE_MKMEDIUM=""
JOBS_PRE=""
DX_GIVEN=0
for ((i = 0; i < ${#PRE[@]}; i++)); do
  case "${PRE[i]}" in
    -h|--help) usage; common_usage; exit 0 ;;
    --quick) QUICK=1 ;;
    --dx) DX=${PRE[i + 1]-}; DX_GIVEN=1; i=$((i + 1)) ;;
    --levels) LEVELS=${PRE[i + 1]-}; i=$((i + 1)) ;;
    --lateral) LATERAL=${PRE[i + 1]-}; i=$((i + 1)) ;;
    --build) BUILD_DIR=${PRE[i + 1]-}; i=$((i + 1)) ;;
    --mkmedium) PROBE_MKMEDIUM=${PRE[i + 1]-}; i=$((i + 1)) ;;
    --jobs) JOBS_PRE=${PRE[i + 1]-}; i=$((i + 1)) ;;
    --out|--threads|--mk-timeout|--sphdiff|--report-field|--powerfit) i=$((i + 1)) ;;
    --fresh|--keep-media) ;;
    *) echo "$PIPELINE: unknown option '${PRE[i]}' (mkmedium's arguments go after '--'; see --help)" >&2; exit 2 ;;
  esac
done
# Bad input: exit 2, before anything is written. A run that failed after starting: exit 1.
die() { echo "$PIPELINE: $*" >&2; exit 2; }
fail() { echo "$PIPELINE: $*" >&2; exit 1; }
if ((QUICK)); then
  ((${#GEN[@]} == 0)) || die "--quick takes no generator arguments (it runs its own 2-D circle array)"
  GEN=(--inline --dim 2 --size 6mm,6mm)
fi
[[ $LEVELS =~ ^[0-9]+$ ]] && ((LEVELS >= 2 && LEVELS <= 5)) || die "--levels takes 2 to 5, got '$LEVELS'"
[[ $DX =~ ^([0-9]+\.?[0-9]*|\.[0-9]+)(mm|um)$ ]] || die "--dx takes a length in mm or um (e.g. 0.2mm), got '$DX'"
DX_MM=$(awk -v v="${BASH_REMATCH[1]}" -v u="${BASH_REMATCH[2]}" 'BEGIN { printf "%.10g", u == "um" ? v / 1000 : v }')
awk -v d="$DX_MM" 'BEGIN { exit !(d > 0) }' || die "--dx must be positive, got '$DX'"
[[ -z $JOBS_PRE || $JOBS_PRE =~ ^[1-9][0-9]*$ ]] || die "--jobs takes a positive integer, got '$JOBS_PRE'"
[[ -z $LATERAL || $LATERAL =~ ^(walls|periodic|mirror)$ ]] || die "--lateral takes walls, periodic or mirror, got '$LATERAL'"
((${#GEN[@]})) || die "missing generator arguments after '--' (e.g. -- --plates --angle 45 --seed 1)"

# The generator arguments: one generator, nothing this pipeline sets itself, nothing that the
# case runner's space-split argument strings cannot carry.
GENERATOR=""
SEED=1
PERIODIC=none
HAS_COUNT=0
for ((i = 0; i < ${#GEN[@]}; i++)); do
  a=${GEN[i]}
  [[ $a != *[[:space:]\|\']* ]] || die "generator argument '$a' contains a space, a quote or '|'"
  case "$a" in
    --plates|--inline|--spheres|--image|--image=*)
      a=${a%%=*}
      [[ -z $GENERATOR ]] || die "generator arguments name two generators ($GENERATOR and ${a#--})"
      GENERATOR=${a#--} ;;
    --dx|--dx=*)
      [[ " ${GEN[*]} " == *" --image "* || " ${GEN[*]} " == *" --image="* ]] ||
        die "generator argument '$a' is set by $PIPELINE itself (or would write outside DIR); leave it out" ;;
    --coarsen|--coarsen=*|-o|--output|--output=*|-q|--quiet|--preview|--preview=*|--stl|--stl=*)
      die "generator argument '$a' is set by $PIPELINE itself (or would write outside DIR); leave it out" ;;
    --seed) SEED=${GEN[i + 1]-} ;;
    --seed=*) SEED=${a#--seed=} ;;
    --periodic) PERIODIC=${GEN[i + 1]-} ;;
    --periodic=*) PERIODIC=${a#--periodic=} ;;
    --count|--count=*) HAS_COUNT=1 ;;
  esac
done
[[ -n $GENERATOR ]] || die "generator arguments name no generator (--plates, --inline, --spheres or --image)"
IMAGE=0
[[ $GENERATOR == image ]] && IMAGE=1
if ((IMAGE && DX_GIVEN)); then
  die "--dx: an image has no geometry finer than its voxels, so only coarsening applies (the finest level is the image itself); leave --dx out (the image's voxel size goes to mkmedium after '--')"
fi
COARSEST=$((1 << (LEVELS - 1)))  # an image's coarsening at level 0
# mkmedium's arguments of level k.
level_args() {
  if ((IMAGE)); then echo "${LADDER_GEN[*]} --coarsen $((COARSEST >> $1))"; else echo "${LADDER_GEN[*]} --dx $(level_dx "$1")mm"; fi
}
[[ -n $LATERAL ]] || { [[ $PERIODIC == lateral || $PERIODIC == all ]] && LATERAL=periodic || LATERAL=walls; }
TENSOR=0
[[ $PERIODIC == all ]] && TENSOR=1

# Level k's spacing in mm.
level_dx() { awk -v d="$DX_MM" -v k="$1" 'BEGIN { printf "%.10g", d / 2 ^ k }'; }

# The probe: the coarsest medium in a temporary directory (DIR stays untouched until the ladder is
# accepted). Its lattice scaled by 2^(levels-1) per axis is the finest level's; its open porosity
# turns sites into open particles.
PROBE_MKMEDIUM=$(find_tool mkmedium "$PROBE_MKMEDIUM" "$BUILD_DIR/tools/mkmedium/mkmedium")
PROBE_DIR=$(mktemp -d)
trap 'rm -rf -- "$PROBE_DIR"' EXIT
PROBE_ARGS=(--dx "${DX_MM}mm")
((IMAGE)) && PROBE_ARGS=(--coarsen "$COARSEST")
if ! "$PROBE_MKMEDIUM" "${GEN[@]}" "${PROBE_ARGS[@]}" -o "$PROBE_DIR/medium.vdb" >"$PROBE_DIR/log" 2>&1; then
  die "mkmedium refused the coarsest level: $(grep -v '^\s*$' "$PROBE_DIR/log" | tail -1)"
fi
if ((IMAGE)); then  # the coarsest spacing is the image's voxel size x 2^(levels-1)
  DX_MM=$(sed -n 's/.*sites at dx = \([0-9.eE+-]*\) mm.*/\1/p' "$PROBE_DIR/log" | head -1)
  [[ -n $DX_MM ]] || die "could not read the coarsest level's dx from mkmedium's summary ($PROBE_DIR/log)"
fi
read -r PROBE_SITES PROBE_DIM PROBE_NOPEN PROBE_COLUMN < <(sed -n 's/.*Lattice \([0-9 x]*\) sites at dx.*open porosity \([0-9.]*\).*/\1 \2/p' "$PROBE_DIR/log" |
  awk -v dx="$DX_MM" '{ s = 1; d = 0; col = ""
    for (i = 1; i < NF; i++) if ($i != "x") { s *= $i; d++; col = col (d > 1 ? "," : "") sprintf("%.10gmm", $i * dx) }
    print s, d, $NF, col }') || true
[[ -n ${PROBE_COLUMN:-} ]] || die "could not read the lattice and open porosity from mkmedium's summary ($PROBE_DIR/log)"
# Every level gets the coarsest lattice's column (N_a dx, not the request): N_a = round(L_a / dx)
# at each dx separately would change the column length between levels (17.5 mm is 88 sites at
# 0.2 mm, 17.6 mm, but 350 at 0.05 mm), and with it the medium.
drop_option() {
  local name=$1 out=() skip=0 a
  shift
  for a in "$@"; do
    if ((skip)); then skip=0; continue; fi
    if [[ $a == "$name" ]]; then skip=1; elif [[ $a != "$name"=* ]]; then out+=("$a"); fi
  done
  echo "${out[*]}"
}
if ((IMAGE)); then LADDER_GEN=("${GEN[@]}"); else read -ra LADDER_GEN <<<"$(drop_option --size "${GEN[@]}") --size $PROBE_COLUMN"; fi
# Peak bytes per open particle (docs/PERFORMANCE.md): the steady solve or the tensor on the
# lattice, 372 with margin (measured 258 to 368); with --subvoxel on, the general operator and
# its multigrid, 1100 (measured 950 on a plate medium at 0.1 mm). With --jobs above 1 the levels run
# side by side (finest first), so the estimate sums the JOBS finest levels; mkmedium's 24 bytes a
# site is smaller at any open porosity above 0.07.
BPP=372
[[ " ${GEN[*]} " == *" --subvoxel on "* || " ${GEN[*]} " == *" --subvoxel=on "* ]] && BPP=1100
read -r NEED_GB HAVE_GB FINE_SITES FINE_OPEN FITS < <(awk -v s="$PROBE_SITES" -v d="$PROBE_DIM" -v n="$PROBE_NOPEN" -v L="$LEVELS" -v bpp="$BPP" \
  -v jobs="${JOBS_PRE:-$(nproc)}" -v avail="$(awk '/^MemAvailable:/ { print $2 * 1024 }' /proc/meminfo)" 'BEGIN {
    fine = s * 2 ^ (d * (L - 1)); need = 0
    for (k = L - 1; k >= 0 && k > L - 1 - jobs; k--) { sk = s * 2 ^ (d * k); b = bpp * n * sk; if (24 * sk > b) b = 24 * sk; need += b }
    printf "%.3g %.3g %.0f %.0f %d\n", need / 2^30, avail / 2^30, fine, fine * n, need < avail }') || true
ESTIMATE="finest level dx = $(level_dx $((LEVELS - 1))) mm: $FINE_SITES sites, about $FINE_OPEN open particles (open porosity $PROBE_NOPEN at the coarsest level); $LEVELS levels, up to ${JOBS_PRE:-$(nproc)} at once, need about $NEED_GB GiB ($BPP bytes per open particle), MemAvailable $HAVE_GB GiB"
((FITS)) || die "refused: $ESTIMATE"
echo "$PIPELINE: $ESTIMATE" >&2

parse_common "${PRE[@]}"
LADDER_KIND=refinement
((IMAGE)) && LADDER_KIND="coarsening (the image at 1x to ${COARSEST}x its voxel size; the finest level is the image itself)"
echo "generator: ${GEN[*]}; seed $SEED; dx $DX_MM mm, $LEVELS levels (ratio 2, $LADDER_KIND); lateral $LATERAL; tensor $( ((TENSOR)) && echo yes || echo no)" >>"$OUT/provenance.txt"
echo "memory estimate: $ESTIMATE" >>"$OUT/provenance.txt"
echo "column: $PROBE_COLUMN at every level (the coarsest lattice's); ladder generator args: ${LADDER_GEN[*]}" >>"$OUT/provenance.txt"

SPH_ARGS="--steady-only --lateral $LATERAL"
((!TENSOR)) || SPH_ARGS+=" --tensor"
case_id() { echo "level$1_dx$(level_dx "$1")"; }

# Finest level first in each phase, so that the longest case starts first.
if [[ $GENERATOR == plates ]] && ((!HAS_COUNT)); then
  add_case "$(case_id 0)" "0,$DX_MM" "${LADDER_GEN[*]} --dx ${DX_MM}mm" "$SPH_ARGS"
  run_cases || true
  COUNT=$(plate_count "$OUT/cases/$(case_id 0)") || fail "the coarsest level drew no plates to re-draw"
  echo "plates: $COUNT drawn at the coarsest level, re-drawn with --count $COUNT at every finer one" >>"$OUT/provenance.txt"
  # --count replaces the target porosity at the finer levels (mkmedium takes one or the other).
  for ((k = LEVELS - 1; k >= 1; k--)); do
    add_case "$(case_id $k)" "$k,$(level_dx $k)" "$(drop_option --porosity "${LADDER_GEN[@]}") --count $COUNT --dx $(level_dx $k)mm" "$SPH_ARGS"
  done
else
  for ((k = LEVELS - 1; k >= 0; k--)); do
    add_case "$(case_id $k)" "$k,$(level_dx $k)" "$(level_args $k)" "$SPH_ARGS"
  done
fi
run_cases || true
check_cases || fail "a level failed; nothing to extrapolate"

# One row per level, coarsest first; every number from the level's report.json.
DIM=$("$REPORT_FIELD" "$OUT/cases/$(case_id 0)/report.json" medium.generator_params.dim)
G=$((DIM - 1))  # the gradient axis (z in 3-D, y in 2-D)
GG=$( ((DIM == 3)) && echo zz || echo yy)
TENSOR_COLS=()
if ((TENSOR)); then
  for ((a = 0; a < DIM; a++)); do TENSOR_COLS+=("tensor.principal_tau.$a"); done
  TENSOR_COLS+=("tensor.open_sided_tau.$G" "tensor.confined_tau.$G")
fi
QUANTS=(tau_steady)
((TENSOR)) && for ((a = 1; a <= DIM; a++)); do QUANTS+=("principal_tau_$a"); done && QUANTS+=("open_sided_tau_$GG" "confined_tau_$GG")
{
  printf 'level,dx_mm,sites,n_open,porosity_open,tau_steady,steady_iterations,steady_wall_s,sphdiff_wall_s,mkmedium_s'
  for q in "${QUANTS[@]:1}"; do printf ',%s' "$q"; done
  echo
  for ((k = 0; k < LEVELS; k++)); do
    d=$OUT/cases/$(case_id $k)
    sites=$("$REPORT_FIELD" "$d/report.json" medium.generator_params.sites.0 medium.generator_params.sites.1 medium.generator_params.sites.2 |
      awk -F, '{ print $1 * $2 * $3 }')
    printf '%d,%s,%s,%s' "$k" "$(level_dx $k)" "$sites" \
      "$("$REPORT_FIELD" "$d/report.json" n_fluid_open porosity_open tau_steady steady.iterations steady.wall_seconds wall_seconds)"
    printf ',%s' "$(cut -d, -f1 "$d/times")"
    ((TENSOR)) && printf ',%s' "$("$REPORT_FIELD" "$d/report.json" "${TENSOR_COLS[@]}")"
    echo
  done
} >"$OUT/converge.csv"

# Richardson per quantity: DIR/richardson/<quantity>.txt (key=value, lib/richardson.awk).
mkdir -p "$OUT/richardson"
rich() { sed -n "s/^$2=//p" "$OUT/richardson/$1.txt"; }
for q in "${QUANTS[@]}"; do
  awk -F, -v q="$q" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == q) c = i; next } { print $2, $c }' "$OUT/converge.csv" |
    awk -f "$EXAMPLES_DIR/lib/richardson.awk" >"$OUT/richardson/$q.txt" || fail "Richardson for $q: $(cat "$OUT/richardson/$q.txt")"
done

# The record: the ladder, the extrapolations, the tools and every command line.
json_str() { local s=${1//\\/\\\\}; s=${s//\"/\\\"}; printf '"%s"' "$s"; }
json_num() { [[ $1 =~ ^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$ ]] && printf '%s' "$1" || printf null; }
{
  echo "{"
  echo "  \"pipeline\": $(json_str "$PIPELINE $(printf '%q ' "${PIPELINE_ARGS[@]}")"),"
  echo "  \"source\": $(json_str "$(git -C "$ROOT_DIR" rev-parse HEAD 2>/dev/null || echo unknown)"),"
  echo "  \"mkmedium\": {\"path\": $(json_str "$MKMEDIUM"), \"version\": $(json_str "$MKMEDIUM_VERSION")},"
  echo "  \"sphdiff\": {\"path\": $(json_str "$SPHDIFF"), \"version\": $(json_str "$SPHDIFF_VERSION")},"
  echo "  \"generator_args\": $(json_str "${GEN[*]}"), \"generator\": \"$GENERATOR\", \"seed\": $(json_num "$SEED"),"
  echo "  \"column\": \"$PROBE_COLUMN\", \"ladder_generator_args\": $(json_str "${LADDER_GEN[*]}"),"
  echo "  \"dx_mm\": $DX_MM, \"levels\": $LEVELS, \"ratio\": 2, \"ladder_kind\": \"$( ((IMAGE)) && echo coarsening || echo refinement)\", \"lateral\": \"$LATERAL\", \"tensor\": $( ((TENSOR)) && echo true || echo false),"
  echo "  \"plate_count\": $( [[ -n ${COUNT:-} ]] && echo "$COUNT" || echo null),"
  echo "  \"memory_estimate\": $(json_str "$ESTIMATE"),"
  echo "  \"uncertainty\": \"Roache's grid convergence index on the finest level, GCI = Fs |t3 - t2| / (2^p - 1): Fs = 1.25 with the observed order when the three finest levels converge monotonically with 0.5 <= p <= 4, else (and with two levels) p = 1 assumed and Fs = 3\","
  echo "  \"ladder\": ["
  for ((k = 0; k < LEVELS; k++)); do
    d=$OUT/cases/$(case_id $k)
    row=$(sed -n "$((k + 2))p" "$OUT/converge.csv")
    printf '    {'
    paste -d' ' <(head -1 "$OUT/converge.csv" | tr , '\n') <(echo "$row" | tr , '\n') |
      while read -r key val; do printf '"%s": %s, ' "$key" "$(json_num "$val")"; done
    printf '"mkmedium_command": %s, "sphdiff_command": %s}' "$(json_str "$(sed -n 3p "$d/commands.sh")")" "$(json_str "$(sed -n 4p "$d/commands.sh")")"
    ((k < LEVELS - 1)) && echo "," || echo
  done
  echo "  ],"
  echo "  \"richardson\": {"
  for ((i = 0; i < ${#QUANTS[@]}; i++)); do
    q=${QUANTS[i]}
    printf '    "%s": {"p_observed": %s, "asymptotic": %s, "p": %s, "safety_factor": %s, "t0": %s, "gci": %s, "note": %s}' "$q" \
      "$(json_num "$(rich "$q" p_observed)")" "$( [[ $(rich "$q" asymptotic) == yes ]] && echo true || echo false)" \
      "$(json_num "$(rich "$q" p)")" "$(rich "$q" fs)" "$(json_num "$(rich "$q" t0)")" "$(json_num "$(rich "$q" gci)")" "$(json_str "$(rich "$q" note)")"
    ((i < ${#QUANTS[@]} - 1)) && echo "," || echo
  done
  echo "  }"
  echo "}"
} >"$OUT/converge.json"

# tau against dx: the levels, t0 + c dx^p through the finest point, t0 +- GCI at dx = 0.
plot converge.gp "$OUT" "$OUT/figures" \
  "t0=$(rich tau_steady t0); gci=$(rich tau_steady gci); p=$(rich tau_steady p); c=$(rich tau_steady c); label='${GEN[*]}; lateral $LATERAL'"

# The summary (stdout and DIR/converge.md).
{
  echo "## Converged tau: ${GEN[*]}"
  echo
  echo "mkmedium: $MKMEDIUM_VERSION; sphdiff: $SPHDIFF_VERSION; seed $SEED; lateral $LATERAL; ratio 2; $(date -u +%Y-%m-%d)"
  ((IMAGE)) && echo && echo "From successive 2x coarsenings of the image, not refinements: the finest level is the image itself, and t0 estimates what the image's tau would converge to were its voxels the geometry; it cannot see structure finer than a voxel."
  echo
  awk -F, -v cols=level,dx_mm,sites,n_open,porosity_open,tau_steady,steady_iterations,sphdiff_wall_s -v digits=5 -f "$EXAMPLES_DIR/lib/md_table.awk" "$OUT/converge.csv"
  echo
  echo "| quantity | t (finest) | observed p | p used | t0 (Richardson) | GCI | t0 - GCI .. t0 + GCI |"
  echo "|---|---|---|---|---|---|---|"
  for q in "${QUANTS[@]}"; do
    awk -v q="$q" -v t3="$(rich "$q" t3)" -v po="$(rich "$q" p_observed)" -v p="$(rich "$q" p)" -v t0="$(rich "$q" t0)" -v g="$(rich "$q" gci)" \
      'BEGIN { printf "| %s | %.4f | %s | %.3g | %.4f | %.4f | %.4f .. %.4f |\n", q, t3, po == "nan" ? "-" : sprintf("%.3g", po), p, t0, g, t0 - g, t0 + g }'
  done
  echo
  for q in "${QUANTS[@]}"; do echo "- $q: $(rich "$q" note)."; done
  echo "- GCI: Roache's grid convergence index on the finest level, Fs |t3 - t2| / (2^p - 1) (Fs = 1.25 with an observed order, 3 with an assumed one); t3, t2: the finest two levels."
  ((TENSOR)) && echo "- Tensor (sphdiff --tensor): principal_tau_1.. ascending at each level (near-equal values may swap axes between levels); open_sided_tau_$GG and confined_tau_$GG along the gradient axis."
  echo "- Figure: $OUT/figures/converge.png (.svg); record: $OUT/converge.json, $OUT/provenance.txt."
} | tee "$OUT/converge.md"
finish
