#!/usr/bin/env bash
# Compares builds of the solver library on one bench command, run alternately so that both see
# the same minutes of a shared host (docs/PERFORMANCE.md: one run is no figure there).
#   tools/bench/ab.sh N BENCH LIBDIR... -- bench arguments
# Each LIBDIR holds a libporesph_solver.so (copy build/solver/libporesph_solver.so* there before
# and after a change); BENCH is a bench binary linked to that library by name. Prints each
# library's minimum and median of the run's "wall" or "in X s" figure over N rounds.
#   tools/bench/ab.sh 8 build/tools/bench/bench /tmp/before /tmp/after -- ops particles=142000 steps=2000 threads=1
set -euo pipefail
usage() { echo "usage: ab.sh N BENCH LIBDIR... -- bench arguments" >&2; exit 2; }
[ $# -ge 4 ] || usage
rounds=$1 bench=$2; shift 2
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "ab.sh: N must be a positive integer, not '$rounds'" >&2; exit 2; }
[ -x "$bench" ] || { echo "ab.sh: BENCH '$bench' is not an executable" >&2; exit 2; }
libs=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  [ -f "$1/libporesph_solver.so" ] || { echo "ab.sh: no libporesph_solver.so in '$1'" >&2; exit 2; }
  libs+=("$1"); shift
done
[ $# -gt 1 ] && [ ${#libs[@]} -gt 0 ] || usage
shift
declare -A times
for ((k = 0; k < rounds; ++k)); do
  for lib in "${libs[@]}"; do
    t=$(LD_LIBRARY_PATH="$lib" "$bench" "$@" | grep -oE '(wall|in) [0-9.]+ s' | head -1 | grep -oE '[0-9.]+')
    [ -n "$t" ] || { echo "ab.sh: no time in the output of '$bench $*' with $lib" >&2; exit 1; }
    times[$lib]+="$t "
  done
done
for lib in "${libs[@]}"; do
  echo "${times[$lib]}" | tr ' ' '\n' | grep . | sort -n |
    awk -v lib="$lib" '{ t[NR] = $1 } END { printf "%s: min %.3f s, median %.3f s over %d runs\n", lib, t[1], t[int((NR + 1) / 2)], NR }'
done
