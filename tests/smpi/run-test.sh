#!/usr/bin/env bash
# run-test.sh SOURCE_DIR WORK_DIR - the smpi CTest test: builds the library
# and scale_bench with SimGrid's smpicc as static libraries (tests/smpi/sim)
# in WORK_DIR, then composites a 96x64 image of a 64^3 volume in 32 blocks
# at 16 simulated ranks on two nodes of tests/smpi/platform/cluster.xml,
# classic, layered and early (exit depths), with every single-image
# strategy, every pixel
# checked against the serial double-precision reference (scale_bench
# -check all; exit 1 on any difference beyond (n+1)*2^-22 or any IceT
# error).  Exit 77 (CTest: skipped) when smpicc or smpirun is missing.
set -euo pipefail
src=$1
work=$2
for tool in smpicc smpirun; do
  if ! command -v $tool >/dev/null 2>&1; then
    echo "smpi test: $tool not found (SimGrid: Debian package libsimgrid-dev): skipped"
    exit 77
  fi
done
mkdir -p "$work"
cmake -S "$src/tests/smpi/sim" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_C_COMPILER=smpicc -DMPI_C_COMPILER=smpicc >"$work/configure.log" 2>&1 \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j2 --target scale_bench >"$work/build.log" 2>&1 \
  || { tail -40 "$work/build.log"; exit 1; }
for i in $(seq 0 15); do echo "node-$((i / 8))"; done >"$work/hosts"
smpirun -np 16 -platform "$src/tests/smpi/platform/cluster.xml" -hostfile "$work/hosts" \
        --cfg=smpi/host-speed:1Gf --cfg=smpi/bw-factor:0:1 --cfg=smpi/lat-factor:0:1 --cfg=smpi/coll-selector:ompi \
        "$work/build/bin/scale_bench" -s 96x64 -vol 64 -b 2 -frames 1 -warmup 1 -check all \
        -modes classic,layered,early -si radixk,bswap,tree,radixkr,automatic 2>&1 \
  | grep -v '^\[[0-9.]*\] \[\(xbt_cfg\|smpi_config\)/INFO\]'
