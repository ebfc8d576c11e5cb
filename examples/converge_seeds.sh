#!/usr/bin/env bash
# Several converge.sh ladders (seeds, packings) of each medium side by side: per medium the
# levels of every seed and the mean Richardson t0 with its seed sd and mean GCI, as tables and a
# figure (RESULTS.md section 5.1).
#   examples/converge_seeds.sh --out DIR MEDIUM=DIR1,DIR2,... [MEDIUM=...]
# Each DIR is a converge.sh output (its converge.csv and richardson/tau_steady.txt are read).
# Writes DIR/seeds.csv (medium, seed, dx_mm, tau_steady), DIR/t0.csv (medium, index, t0_mean,
# t0_sd, gci_mean, seeds) and DIR/figures/converge_seeds.{png,svg}.
set -euo pipefail
EXAMPLES_DIR=$(cd "$(dirname "$0")" && pwd)
usage() { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; }
out=""
specs=()
while (($#)); do
  case "$1" in
    --out) out=${2:?--out needs a directory}; shift ;;
    -h|--help) usage; exit 0 ;;
    *=*) specs+=("$1") ;;
    *) echo "converge_seeds: '$1' is neither --out nor MEDIUM=DIR,... (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[[ -n $out ]] || { echo "converge_seeds: --out DIR is required" >&2; exit 2; }
((${#specs[@]})) || { echo "converge_seeds: no MEDIUM=DIR,... given" >&2; exit 2; }
for spec in "${specs[@]}"; do
  IFS=, read -ra dirs <<<"${spec#*=}"
  for d in "${dirs[@]}"; do
    [[ -f $d/converge.csv && -f $d/richardson/tau_steady.txt ]] ||
      { echo "converge_seeds: $d is not a finished converge.sh output (no converge.csv or richardson/)" >&2; exit 2; }
  done
done
command -v gnuplot >/dev/null || { echo "converge_seeds: gnuplot not found (tools/install-deps.sh installs it)" >&2; exit 2; }

mkdir -p "$out/figures"
echo "medium,seed,dx_mm,tau_steady" >"$out/seeds.csv.tmp"
echo "medium,index,t0_mean,t0_sd,gci_mean,seeds" >"$out/t0.csv.tmp"
media=""
index=0
for spec in "${specs[@]}"; do
  medium=${spec%%=*}
  media+="$medium "
  IFS=, read -ra dirs <<<"${spec#*=}"
  k=0
  for d in "${dirs[@]}"; do
    k=$((k + 1))
    # converge.csv's columns by name: dx_mm and tau_steady.
    awk -F, -v m="$medium" -v s="$k" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
      { print m "," s "," $c["dx_mm"] "," $c["tau_steady"] }' "$d/converge.csv" >>"$out/seeds.csv.tmp"
    sed -n 's/^\(t0\|gci\)=//p' "$d/richardson/tau_steady.txt" | paste -sd, -
  done | awk -F, -v m="$medium" -v i="$index" '{ t[NR] = $1; g[NR] = $2; st += $1; sg += $2 }
    END { mean = st / NR; for (k = 1; k <= NR; k++) ss += (t[k] - mean) ^ 2
          sd = (NR > 1) ? sprintf("%.4f", sqrt(ss / (NR - 1))) : "nan"
          printf "%s,%d,%.4f,%s,%.4f,%d\n", m, i, mean, sd, sg / NR, NR }' \
    >>"$out/t0.csv.tmp"
  index=$((index + 1))
done
mv "$out/seeds.csv.tmp" "$out/seeds.csv"
mv "$out/t0.csv.tmp" "$out/t0.csv"
gnuplot -e "datadir='$out'; figdir='$out/figures'; media='${media% }'" "$EXAMPLES_DIR/plots/common.gp" \
  "$EXAMPLES_DIR/plots/converge_seeds.gp"
column -ts, "$out/t0.csv"
