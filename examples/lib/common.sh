# Shared by the study pipelines (sourced, not run). Parses the common flags, finds the tools,
# records provenance, and runs a list of independent cases in parallel.
#
#   source "$(dirname "$0")/lib/common.sh"
#   parse_common "$@"            # --quick --out DIR --jobs N --threads N --mkmedium P --sphdiff P ...
#   add_case ID "tags,csv" "mkmedium args" "sphdiff args"   # queue one medium + solve
#   run_cases                    # xargs -P $JOBS over the queue; each case in $OUT/cases/ID
#   collect_runs runs.csv        # one row per case: tags, report fields, times
#
# Cases are independent processes, so the pipeline runs JOBS of them at once with THREADS solver
# threads each (default: one per core, one thread each).
#
# Case cache: a case that finished (status ok) is reused, not re-run, only when the file
# $OUT/cases/ID/args that its run wrote last equals what this run would do: the tools' paths and
# versions and the exact mkmedium and sphdiff argument lists (--threads included). A case with
# changed arguments or tools, a failed, unconnected or interrupted case, and a case from before
# this key existed run again (--fresh re-runs every case). The tables' numbers come from each
# case's report.json (report_field), never from the tools' logs.

set -euo pipefail

EXAMPLES_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ROOT_DIR=$(cd "$EXAMPLES_DIR/.." && pwd)
PIPELINE=$(basename "$0" .sh)
PIPELINE_ARGS=("$@")

QUICK=0
OUT=""
JOBS=""
THREADS=""
FRESH=0
KEEP_MEDIA=0
MKMEDIUM_TIMEOUT=${MKMEDIUM_TIMEOUT:-0}
BUILD_DIR=${PORESPH_BUILD_DIR:-$ROOT_DIR/build}
MKMEDIUM=${MKMEDIUM:-}
SPHDIFF=${SPHDIFF:-}
REPORT_FIELD=${REPORT_FIELD:-}
POWERFIT=${POWERFIT:-}

common_usage() {
  cat <<EOF
Common options:
  --quick            small media and few output times (minutes; what ctest runs)
  --out DIR          output directory (default: ./$PIPELINE or ./${PIPELINE}-quick)
  --jobs N           cases run at once (default: number of cores)
  --threads N        solver threads per case (default: 1)
  --fresh            re-run cases whose results already exist in DIR
  --keep-media       keep every medium.vdb (default: only those the figures need)
  --mk-timeout S     stop a mkmedium run after S seconds (status mkmedium_timeout; default: none)
  --build DIR        build tree holding the tools (default: \$PORESPH_BUILD_DIR or ./build)
  --mkmedium P, --sphdiff P, --report-field P, --powerfit P
                     explicit tool paths (default: from the build tree, else PATH)
EOF
}

parse_common() {
  EXTRA_ARGS=()
  while (($#)); do
    case "$1" in
      --quick) QUICK=1 ;;
      --out) OUT=$2; shift ;;
      --jobs) JOBS=$2; shift ;;
      --threads) THREADS=$2; shift ;;
      --fresh) FRESH=1 ;;
      --keep-media) KEEP_MEDIA=1 ;;
      --mk-timeout) MKMEDIUM_TIMEOUT=$2; shift ;;
      --build) BUILD_DIR=$2; shift ;;
      --mkmedium) MKMEDIUM=$2; shift ;;
      --sphdiff) SPHDIFF=$2; shift ;;
      --report-field) REPORT_FIELD=$2; shift ;;
      --powerfit) POWERFIT=$2; shift ;;
      -h|--help) usage; common_usage; exit 0 ;;
      *)
        SHIFT_BY=0
        declare -F pipeline_option >/dev/null && pipeline_option "$1" "${2-}"
        if ((SHIFT_BY == 0)); then EXTRA_ARGS+=("$1"); else shift $((SHIFT_BY - 1)); fi
        ;;
    esac
    shift
  done
  if ((${#EXTRA_ARGS[@]})); then
    echo "$PIPELINE: unknown option '${EXTRA_ARGS[0]}' (see --help)" >&2
    exit 2
  fi
  [[ -n $OUT ]] || OUT=$PWD/$PIPELINE$( ((QUICK)) && echo -quick)
  mkdir -p "$OUT"
  OUT=$(cd "$OUT" && pwd)
  [[ -n $JOBS ]] || JOBS=$(nproc)
  [[ -n $THREADS ]] || THREADS=1
  MKMEDIUM=$(find_tool mkmedium "$MKMEDIUM" "$BUILD_DIR/tools/mkmedium/mkmedium")
  SPHDIFF=$(find_tool sphdiff "$SPHDIFF" "$BUILD_DIR/tools/sphdiff/sphdiff")
  MKMEDIUM_VERSION=$(tool_version "$MKMEDIUM")
  SPHDIFF_VERSION=$(tool_version "$SPHDIFF")
  REPORT_FIELD=$(find_tool report_field "$REPORT_FIELD" "$BUILD_DIR/examples/report_field")
  POWERFIT=$(find_tool tau_powerfit "$POWERFIT" "$BUILD_DIR/examples/tau_powerfit")
  command -v gnuplot >/dev/null || { echo "$PIPELINE: gnuplot not found (tools/install-deps.sh installs it)" >&2; exit 2; }
  export MKMEDIUM SPHDIFF REPORT_FIELD MKMEDIUM_VERSION SPHDIFF_VERSION OUT THREADS FRESH KEEP_MEDIA MKMEDIUM_TIMEOUT
  : >"$OUT/cases.list"
  rm -f "$OUT/reused.list"
  CASES_RUN=0
  write_provenance
}

# find_tool NAME EXPLICIT DEFAULT: the explicit path, else the build tree's, else PATH; made
# absolute, because every case runs in its own directory.
find_tool() {
  local name=$1 explicit=$2 default=$3
  if [[ -n $explicit ]]; then
    [[ -x $explicit && ! -d $explicit ]] || { echo "$PIPELINE: --$name '$explicit' is not an executable" >&2; exit 2; }
    realpath -s -- "$explicit"
  elif [[ -x $default ]]; then
    realpath -s -- "$default"
  elif command -v "$name" >/dev/null; then
    command -v "$name"
  else
    echo "$PIPELINE: $name not found; build it (cmake --build build --target $name) or pass its path" >&2
    exit 2
  fi
}

# tool_version TOOL: one line naming the tool's version, part of every case's cache key: its
# --version output, else the first line of its --help (mkmedium's names the poresph version).
tool_version() {
  local v
  if v=$("$1" --version 2>/dev/null) && [[ -n $v ]]; then
    echo "${v%%$'\n'*}"
  else
    v=$("$1" --help 2>&1) || true
    echo "${v%%$'\n'*}"
  fi
}

# The machine, the source revision, the tools and the exact pipeline command.
write_provenance() {
  {
    echo "pipeline: $PIPELINE $(printf '%q ' "${PIPELINE_ARGS[@]}")"
    echo "started: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "host: $(uname -srm), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
    echo "source: $(git -C "$ROOT_DIR" rev-parse HEAD 2>/dev/null || echo unknown)$(git -C "$ROOT_DIR" diff --quiet HEAD -- 2>/dev/null || echo ' (modified)')"
    echo "mkmedium: $MKMEDIUM: $MKMEDIUM_VERSION"
    echo "sphdiff: $SPHDIFF: $SPHDIFF_VERSION"
    echo "gnuplot: $(gnuplot --version)"
    echo "jobs: $JOBS at once, $THREADS solver thread(s) each; mode: $( ((QUICK)) && echo quick || echo full)"
  } >"$OUT/provenance.txt"
}

# add_case ID TAGS MKMEDIUM_ARGS SPHDIFF_ARGS [keep]: "keep" keeps the case's medium.vdb. TAGS is the case's leading CSV columns (no commas
# inside values); the argument strings are split on spaces (no value contains one). The split
# argument lists, with the tools' paths and versions, are the case's cache key (TAGS and "keep"
# are not).
add_case() {
  printf '%s|%s|%s|%s|%s\n' "$1" "$2" "$3" "$4" "${5:-}" >>"$OUT/cases.list"
}

# run_cases: runs the cases queued since the last run_cases (a pipeline in phases runs each case
# once per invocation, also with --fresh).
run_cases() {
  local n t0 total
  total=$(wc -l <"$OUT/cases.list")
  n=$((total - CASES_RUN))
  t0=$(date +%s)
  echo "$PIPELINE: $n case(s), $JOBS at once, $THREADS thread(s) each -> $OUT" >&2
  local rc=0
  tail -n +$((CASES_RUN + 1)) "$OUT/cases.list" | tr '\n' '\0' | xargs -0 -r -P "$JOBS" -n 1 "$EXAMPLES_DIR/lib/run_case.sh" || rc=$?
  CASES_RUN=$total
  {
    echo "pipeline_cases_seconds: $(($(date +%s) - t0))"
    # A reused case was made by an earlier run: its own args file names the tools and arguments.
    [[ -s $OUT/reused.list ]] && echo "reused from earlier runs (see cases/ID/args): $(sort "$OUT/reused.list" | tr '\n' ' ')"
  } >>"$OUT/provenance.txt"
  rm -f "$OUT/reused.list"
  # Every command that ran, in case order, for the record.
  cut -d'|' -f1 "$OUT/cases.list" | while read -r id; do cat "$OUT/cases/$id/commands.sh"; done >"$OUT/commands.sh"
  return $rc
}

# The report fields every runs table carries, in this order, then the times.
RUN_FIELDS="porosity porosity_open tau r2 tv_chosen tau_steady d_p d_eff_total n_particles"

# collect_runs FILE TAGS_HEADER: one row per case (tags, closed-pore %, report fields, tau at every
# output time, runtimes, status) and a long table FILE%.csv-series.csv (tags, tv, tau, r2). Every
# number is from the case's report.json (closed_percent = 100 x medium.closed_pore_fraction, the
# share of the pore space in closed pores) or its series.csv (report_field --series); nan for a
# case without a report.
collect_runs() {
  local file=$1 header=$2 series=${1%.csv}-series.csv first id tags rest tvs
  # The output times: those of the first case that has a series.
  first=$(cut -d"|" -f1 "$OUT/cases.list" | while read -r id; do [[ -s $OUT/cases/$id/series.csv ]] && echo "$id" && break; done || true)
  tvs=""
  [[ -n $first ]] && tvs=$(cut -d, -f1 "$OUT/cases/$first/series.csv" | tr "\n" " ")
  {
    printf '%s,closed_percent,%s' "$header" "${RUN_FIELDS// /,}"
    for tv in $tvs; do printf ',tau_tv%s' "$tv"; done
    echo ",mkmedium_s,sphdiff_s,sphdiff_wall_s,status"
  } >"$file.tmp"
  echo "$header,tv,tau,r2" >"$series.tmp"
  while IFS='|' read -r id tags rest; do
    local dir=$OUT/cases/$id
    local status=missing
    [[ -f $dir/status ]] && status=$(cat "$dir/status")
    local closed=nan fields times=",nan,nan,nan" taus=""
    if [[ -f $dir/report.json ]]; then
      closed=$("$REPORT_FIELD" "$dir/report.json" medium.closed_pore_fraction |
        awk '$1 ~ /^[-+]?[0-9.]+([eE][-+]?[0-9]+)?$/ { printf "%.6g\n", 100 * $1; next } { print "nan" }')
      fields=$("$REPORT_FIELD" "$dir/report.json" $RUN_FIELDS)
      times=",$(cat "$dir/times"),$("$REPORT_FIELD" "$dir/report.json" wall_seconds)"
      for tv in $tvs; do
        taus+=,$(awk -F, -v tv="$tv" '$1 == tv { print $2; found = 1 } END { if (!found) print "nan" }' "$dir/series.csv")
      done
      sed "s/^/$tags,/" "$dir/series.csv" >>"$series.tmp"
    else
      fields=$(echo "$RUN_FIELDS" | sed 's/[^ ]*/nan/g; s/ /,/g')
      for tv in $tvs; do taus+=,nan; done
    fi
    echo "$tags,${closed:-nan},$fields$taus$times,$status"
  done <"$OUT/cases.list" >>"$file.tmp"
  mv "$file.tmp" "$file"
  mv "$series.tmp" "$series"
}

# Exit non-zero when a case failed for a reason other than "no open path" (which is a result).
check_cases() {
  local bad
  bad=$(cut -d'|' -f1 "$OUT/cases.list" | while read -r id; do
    s=$(cat "$OUT/cases/$id/status" 2>/dev/null || echo missing)
    [[ $s == ok || $s == unconnected ]] || echo "$id:$s"
  done)
  if [[ -n $bad ]]; then
    echo "$PIPELINE: failed cases: $bad (see $OUT/cases/<id>/*.log)" >&2
    return 1
  fi
}

# plot FIGURE_SCRIPT DATA_DIR FIG_DIR [extra gnuplot -e assignments]: PNG + SVG from one script.
plot() {
  local script=$1 data=$2 figs=$3
  mkdir -p "$figs"
  gnuplot -e "datadir='$data'; figdir='$figs'; ${4:-}" "$EXAMPLES_DIR/plots/common.gp" "$EXAMPLES_DIR/plots/$script"
}

finish() {
  echo "finished: $(date -u +%Y-%m-%dT%H:%M:%SZ), $SECONDS s wall" >>"$OUT/provenance.txt"
  echo "$PIPELINE: done in $SECONDS s; results in $OUT" >&2
}

# The number of plates a plate case drew (its report's medium.generator_params.plates.plates_drawn,
# which sphdiff copies from the medium file), for re-drawing the same plates at another dx with --count.
plate_count() {
  local n
  n=$("$REPORT_FIELD" "$1/report.json" medium.generator_params.plates.plates_drawn 2>/dev/null) || n=""
  [[ $n =~ ^[0-9]+$ ]] || { echo "$PIPELINE: no plate count in $1/report.json" >&2; return 1; }
  echo "$n"
}

# sphdiff flags for a comma-separated list of output times.
sph_tv_args() { echo "--tv $1"; }
# sphdiff flags for particle-concentration snapshots (legacy VTK beside the report).
sph_snapshot_args() { echo "--snapshot-tv $1"; }

# run_n1_check DIR DIM: the paper's n = 1 control (sphdiff --n1-check) into DIR/n1_check.log and
# DIR/n1_profiles.csv, DIR/n1_series.csv; its exit status says whether every fitted tau at
# T_v >= 0.05 is within 1.5 % of 1.
run_n1_check() {
  local dir=$1 dim=$2
  mkdir -p "$dir"
  echo "$SPHDIFF --n1-check --dim $dim --threads $THREADS --csv-prefix $dir/n1" >"$dir/commands.sh"
  "$SPHDIFF" --n1-check --dim "$dim" --threads "$THREADS" --csv-prefix "$dir/n1" >"$dir/n1_check.log" 2>&1
}

# concentration_slice CASE_DIR FIG_BASENAME TV: the mid-plane normal to x (the plane in which the
# plates tilt: their strike is along x) of the case's particle
# snapshot at TV as a picture: C of open fluid particles, closed fluid particles marked (they hold
# their initial C), solid blank. Needs CASE_DIR/report_C_tv<TV>.vtk.
concentration_slice() {
  local dir=$1 base=$2 tv=$3 vtk=$1/report_C_tv$3.vtk
  [[ -f $vtk ]] || return 1
  awk -v out="$dir/slice_tv$tv.csv" '
    /^POINTS/ { n = $2; mode = "p"; i = 0; next }
    /^SCALARS/ { mode = $2; i = 0; getline; next }
    /^(VERTICES|POINT_DATA)/ { mode = ""; next }
    mode == "p" && i < n { x[i] = $1; y[i] = $2; z[i] = $3; if (i == 0 || $1 < xmin) xmin = $1; if (i == 0 || $1 > xmax) xmax = $1; i++; next }
    mode == "C" && i < n { c[i++] = $1; next }
    mode == "kind" && i < n { k[i++] = $1; next }
    mode == "open" && i < n { o[i++] = $1; next }
    END {
      # the lattice plane nearest the middle of the x extent
      mid = (xmin + xmax) / 2; best = -1
      for (j = 0; j < n; j++) if (k[j] == 0) { d = x[j] - mid; if (d < 0) d = -d; if (best < 0 || d < best) { best = d; xs = x[j] } }
      print "y_mm,z_mm,C,open" > out
      for (j = 0; j < n; j++) if (k[j] == 0 && x[j] == xs) printf "%.4f,%.4f,%s,%d\n", y[j] * 1e3, z[j] * 1e3, c[j], o[j] > out
    }' "$vtk"
  local half
  half=$("$REPORT_FIELD" "$dir/report.json" medium.dx | awk '{ print $1 * 500 }')  # dx / 2 in mm
  gnuplot -e "datafile='$dir/slice_tv$tv.csv'; outbase='$base'; tv='$tv'; label='$(basename "$dir")'; half=$half" \
    "$EXAMPLES_DIR/plots/common.gp" "$EXAMPLES_DIR/plots/concentration_slice.gp"
}

# Quick mode's sphere column: a 4 x 4 x 5 mm box of 40 spheres (the paper's diameters), at a
# porosity this small bed reaches (it settles at about 0.501 and compresses only to about 0.493).
QUICK_SPHERES="--sphere-count 40 --size 4mm,4mm,5mm"
QUICK_SPHERE_POROSITY=0.495
