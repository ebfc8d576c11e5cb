#!/usr/bin/env bash
# One case of a study pipeline: make the medium, solve it, extract the series. Called by
# run_cases (lib/common.sh) through xargs with one '|'-separated line:
#   ID|TAGS|MKMEDIUM ARGS|SPHDIFF ARGS|keep-or-empty
# Environment: MKMEDIUM, SPHDIFF, REPORT_FIELD, OUT, THREADS, FRESH, KEEP_MEDIA, and MKMEDIUM_TIMEOUT
# (seconds; unset or 0: no limit) which stops a medium that takes too long (a DEM packing).
# status: ok | unconnected | mkmedium_failed | mkmedium_timeout | sphdiff_failed.
# Writes $OUT/cases/ID/: medium.vdb (removed afterwards unless kept), mkmedium.log, sphdiff.log,
# report.json (+ sphdiff's CSVs), series.csv (tv,tau,r2), times (mkmedium_s,sphdiff_s),
# commands.sh, status.
set -uo pipefail
IFS='|' read -r id tags mk_args sph_args keep <<<"$1"
dir=$OUT/cases/$id
mkdir -p "$dir"
cd "$dir" || exit 1

now() { date +%s.%N; }
if ((!FRESH)) && [[ -f status && $(cat status) == ok && -f report.json ]]; then
  exit 0  # already done
fi
rm -f status series.csv report.json

# shellcheck disable=SC2086  # the argument strings are split on spaces by design
{
  echo "# case $id ($tags)"
  echo "cd $dir"
  echo "$MKMEDIUM $mk_args -o medium.vdb"
  echo "$SPHDIFF medium.vdb --threads $THREADS --report report.json $sph_args"
} >commands.sh

t0=$(now)
mk_rc=0
# shellcheck disable=SC2086
timeout "${MKMEDIUM_TIMEOUT:-0}" "$MKMEDIUM" $mk_args -o medium.vdb >mkmedium.log 2>&1 || mk_rc=$?
if ((mk_rc != 0)); then
  if ((mk_rc == 124)); then echo mkmedium_timeout >status; else echo mkmedium_failed >status; fi
  echo "case $id: mkmedium failed: $(tail -1 mkmedium.log)" >&2
  exit 0
fi
t1=$(now)
# shellcheck disable=SC2086
"$SPHDIFF" medium.vdb --threads "$THREADS" --report report.json $sph_args >sphdiff.log 2>&1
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
echo "case $id: $(cat status), tau $("$REPORT_FIELD" report.json tau 2>/dev/null || echo -), $(cut -d, -f2 times) s" >&2
exit 0
