#!/usr/bin/env bash
# main-job.sh - installs what a fresh Debian machine lacks, builds the
# library and the main job (apps/mainjob), and runs the main job on 4 ranks
# (doc/mainjob.md): every frame composited layered with late blending and
# with early blending (DEPTH_FLOAT_INTERVAL), and classic.  The pictures,
# the deep EXRs (Z and ZBack) and report.json land in ./out (or
# $ICET_OUTPUT_DIR); the report table goes to stdout.  The main job prints
# "mainjob: ok" only if both layered composites are within their rounding
# bounds of the ground truth and early blending left no more fragments to
# the last stage than late blending; otherwise it exits non-zero.
#
#   scripts/main-job.sh [main job options...]
#   e.g. scripts/main-job.sh -s 1024x768 -volume 384 -frames 8 -f ubyte
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ICET_BUILD_DIR:-$root/build/release}
out=${ICET_OUTPUT_DIR:-$PWD/out}
jobs=${ICET_JOBS:-$(nproc 2>/dev/null || echo 2)}

"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs" --target mainjob

# mpiexec and its flags as the build configured them (Open MPI needs extra
# flags as root and with more ranks than cores).
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
mpiexec=$(cache MPIEXEC_EXECUTABLE)
numproc_flag=$(cache MPIEXEC_NUMPROC_FLAG)
read -r -a preflags <<< "$(cache MPIEXEC_PREFLAGS | tr ';' ' ') $(cache ICET_TEST_MPIEXEC_PREFLAGS | tr ';' ' ')"

"$mpiexec" "${numproc_flag:--n}" 4 "${preflags[@]}" "$build/bin/mainjob" -o "$out" "$@"
echo "main-job.sh: the pictures are in $out" \
     "(side_by_side.png: ground truth | layered late | layered early | classic | classic error)"
ls -l "$out"
