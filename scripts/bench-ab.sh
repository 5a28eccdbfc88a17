#!/usr/bin/env bash
# bench-ab.sh - the 1-layer against classic ratio of two builds, measured in
# alternation so that a machine whose speed drifts between runs treats both
# alike.  Each round runs, for every build in turn, the synthetic case
# (layered_bench, every pixel active) and the built-in scene
# (layered_timing, one block per rank), 2 ranks, radix-k, 1920x1080; each
# run times classic and layered in the same process.  Prints one line per
# run and the median ratios per build.
#
#   scripts/bench-ab.sh BUILD_DIR [BUILD_DIR ...]
#
# BUILD_DIRs are Release builds with the benchmarks (layered_bench and
# layered_timing in bin/, as scripts/bench-layered.sh makes them).
# Environment: ICET_AB_ROUNDS (default 6).
set -euo pipefail

if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [BUILD_DIR ...]" >&2
  exit 2
fi
rounds=${ICET_AB_ROUNDS:-6}

for dir in "$@"; do
  for prog in layered_bench layered_timing; do
    if [ ! -x "$dir/bin/$prog" ]; then
      echo "bench-ab.sh: $dir/bin/$prog missing (cmake --build $dir --target $prog)" >&2
      exit 1
    fi
  done
done

cache() { sed -n "s/^$2:[A-Z]*=//p" "$1/CMakeCache.txt"; }
first=$1
mpiexec=$(cache "$first" MPIEXEC_EXECUTABLE)
numproc_flag=$(cache "$first" MPIEXEC_NUMPROC_FLAG)
read -r -a preflags <<< "$(cache "$first" MPIEXEC_PREFLAGS | tr ';' ' ') $(cache "$first" ICET_TEST_MPIEXEC_PREFLAGS | tr ';' ' ')"
launch() { "$mpiexec" "${numproc_flag:--n}" 2 "${preflags[@]}" "$@"; }

results=$(mktemp)
trap 'rm -f "$results"' EXIT

for round in $(seq "$rounds"); do
  for dir in "$@"; do
    synth=$(launch "$dir/bin/layered_bench" -layers 1 -si radixk -frames 30 \
      | awk '/^classic blend/ { c = $4 } /^layered, 1 layer/ { l = $4 }
             END { if (c > 0) printf "%.2f %.2f %.3f", c, l, l/c }')
    scene=$(launch "$dir/bin/layered_timing" -blocks 1 -si radixk -views 2 -repeat 10 -q \
      | awk '$1 == 2 && $7 == "classic" { c = $12 } $1 == 2 && $7 == "layered" { l = $12 }
             END { if (c > 0) printf "%.2f %.2f %.3f", c, l, l/c }')
    echo "$dir round $round: synthetic classic/layered/ratio $synth, scene $scene"
    echo "$dir ${synth##* } ${scene##* }" >> "$results"
  done
done

echo "median ratios (layered / classic) over $rounds rounds:"
for dir in "$@"; do
  awk -v d="$dir" 'BEGIN { n = 0 } $1 == d { s[n] = $2; t[n] = $3; n++ }
    function median(a, n,   i, j, x) {
      for (i = 1; i < n; i++) { x = a[i]; for (j = i - 1; j >= 0 && a[j] > x; j--) a[j + 1] = a[j]; a[j + 1] = x }
      return n % 2 ? a[(n - 1)/2] : (a[n/2 - 1] + a[n/2])/2
    }
    END { printf "%s: synthetic %.3f, scene %.3f\n", d, median(s, n), median(t, n) }' "$results"
done
