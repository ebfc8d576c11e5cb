#!/usr/bin/env bash
# One case of a study pipeline: make the medium, solve it, extract the series. Called by
# run_cases (lib/common.sh) through xargs with one '|'-separated line:
#   ID|TAGS|MKMEDIUM ARGS|SPHDIFF ARGS|keep-or-empty
# Environment: MKMEDIUM, SPHDIFF, REPORT_FIELD, MKMEDIUM_VERSION, SPHDIFF_VERSION, OUT, THREADS,
# FRESH, KEEP_MEDIA, and MKMEDIUM_TIMEOUT (seconds; unset or 0: no limit) which stops a medium that
# takes too long (a DEM packing).
# status: ok | unconnected | mkmedium_failed | mkmedium_timeout | sphdiff_failed.
# Writes $OUT/cases/ID/: medium.vdb (removed afterwards unless kept), mkmedium.log, sphdiff.log,
# report.json (+ sphdiff's CSVs), series.csv (tv,tau,r2), times (mkmedium_s,sphdiff_s),
# commands.sh, status, and last, only when the status is ok, args: the cache key (the tools'
# paths and versions and the exact argument lists of both commands).
# Cache: without FRESH, a case whose status is ok and whose args file equals this call's key is
# left as it is; any other case (never run, failed, unconnected, interrupted, or run with other
# arguments, tools or tool versions) is cleared and run again.
set -uo pipefail
IFS='|' read -r id tags mk_args sph_args keep <<<"$1"
[[ -n $id && $id != */* && $id != . && $id != .. ]] || { echo "run_case: bad case id '$id'" >&2; exit 1; }
dir=$OUT/cases/$id

# The exact argument vectors (the argument strings are split on spaces by design: no value
# contains one, so joined by single spaces they are unambiguous) and the key they make with the
# tools' paths and versions, one item a line.
read -ra mk_argv <<<"$mk_args"
read -ra sph_argv <<<"$sph_args"
mk_cmd=("${mk_argv[@]}" -o medium.vdb)
sph_cmd=(medium.vdb --threads "$THREADS" --report report.json "${sph_argv[@]}")
key=$(
  echo "mkmedium_tool: $MKMEDIUM"
  echo "mkmedium_version: ${MKMEDIUM_VERSION:-unknown}"
  echo "sphdiff_tool: $SPHDIFF"
  echo "sphdiff_version: ${SPHDIFF_VERSION:-unknown}"
  echo "mkmedium: ${mk_cmd[*]}"
  echo "sphdiff: ${sph_cmd[*]}"
)

if ((!FRESH)) && [[ -f $dir/args && -f $dir/status && $(cat "$dir/status") == ok && -f $dir/report.json && -f $dir/series.csv && -f $dir/times ]]; then
  if [[ $(cat "$dir/args") == "$key" ]]; then
    echo "case $id: cached ($dir/args unchanged), tau $("$REPORT_FIELD" "$dir/report.json" tau 2>/dev/null || echo -)" >&2
    echo "$id" >>"$OUT/reused.list"  # one short line per append: safe from parallel cases
    exit 0
  fi
  echo "case $id: arguments or tools differ from the cached run ($dir/args); running again" >&2
fi
# Nothing of an earlier run may survive into this one (a stale report, snapshot or key).
rm -rf -- "$dir"
mkdir -p "$dir"
cd "$dir" || exit 1

now() { date +%s.%N; }
{
  echo "# case $id ($tags)"
  echo "cd $dir"
  echo "$MKMEDIUM ${mk_cmd[*]}"
  echo "$SPHDIFF ${sph_cmd[*]}"
} >commands.sh

t0=$(now)
mk_rc=0
timeout "${MKMEDIUM_TIMEOUT:-0}" "$MKMEDIUM" "${mk_cmd[@]}" >mkmedium.log 2>&1 || mk_rc=$?
if ((mk_rc != 0)); then
  if ((mk_rc == 124)); then echo mkmedium_timeout >status; else echo mkmedium_failed >status; fi
  echo "case $id: mkmedium failed: $(tail -1 mkmedium.log)" >&2
  exit 0
fi
t1=$(now)
"$SPHDIFF" "${sph_cmd[@]}" >sphdiff.log 2>&1
rc=$?
t2=$(now)
awk -v a="$t0" -v b="$t1" -v c="$t2" 'BEGIN { printf "%.2f,%.2f\n", b - a, c - b }' >times

if [[ -f report.json ]]; then
  "$REPORT_FIELD" --series report.json >series.csv
  tau=$("$REPORT_FIELD" report.json tau)
  if ((rc == 0)); then
    echo ok >status
  elif [[ $tau == nan || $tau == inf* || $tau == Infinity ]]; then
    echo unconnected >status
  else
    echo sphdiff_failed >status
  fi
else
  echo sphdiff_failed >status
fi
[[ $(cat status) == ok || $(cat status) == unconnected ]] || echo "case $id: sphdiff exit $rc: $(tail -1 sphdiff.log)" >&2
((KEEP_MEDIA)) || [[ ${keep:-} == keep ]] || rm -f medium.vdb
# The key last, and only for a finished case: a case stopped before this line is never reused.
if [[ $(cat status) == ok ]]; then
  printf '%s\n' "$key" >args.tmp && mv args.tmp args
fi
echo "case $id: $(cat status), tau $("$REPORT_FIELD" report.json tau 2>/dev/null || echo -), $(cut -d, -f2 times) s" >&2
exit 0
