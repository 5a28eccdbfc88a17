#!/usr/bin/env bash
# bench-classic.sh - builds Release and times classic one-tile compositing
# (tests/bench/bench_classic.c) at 1, 2 and 4 ranks, printing one table.
# Defaults: 1920x1080 RGBA float, Z-buffer, sequential + radix-k, 10 frames.
# Extra arguments go to every run, e.g.
#
#   scripts/bench-classic.sh -m blend -f ubyte -n 20
#   ICET_BENCH_RANKS="1 2 3 4 8" scripts/bench-classic.sh
#
# With more ranks than cores the ranks share cores (Open MPI's
# --oversubscribe); such rows measure time-sharing as well as compositing,
# and the output says so.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ICET_BUILD_DIR:-$root/build/release}
jobs=${ICET_JOBS:-$(nproc 2>/dev/null || echo 2)}
ranks=${ICET_BENCH_RANKS:-1 2 4}

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j "$jobs" --target bench_classic > /dev/null

cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
mpiexec=$(cache MPIEXEC_EXECUTABLE)
numproc_flag=$(cache MPIEXEC_NUMPROC_FLAG)
read -r -a preflags <<< "$(cache MPIEXEC_PREFLAGS | tr ';' ' ') $(cache ICET_TEST_MPIEXEC_PREFLAGS | tr ';' ' ')"
cores=$(nproc 2>/dev/null || echo 1)

run() { "$mpiexec" "${numproc_flag:--n}" "$1" "${preflags[@]}" "$build/bin/bench_classic" "${@:2}"; }

# The load average shows whether other work shared the cores.
load() { cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?'; }
echo "# bench-classic.sh: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?')," \
     "$cores cores, $(uname -srm), load average $(load)"
first=1
for n in $ranks; do
  if [ "$n" -gt "$cores" ]; then
    echo "# note: $n ranks on $cores cores: oversubscribed, ranks time-share cores"
  fi
  if [ $first = 1 ]; then
    run "$n" "$@" | grep -v '^# note:'
    first=0
  else
    run "$n" -q "$@"
  fi
done
echo "# load average after the runs: $(load)"
