#!/usr/bin/env bash
# scale-sim.sh - compositing at scale, simulated: the library and
# tests/smpi/scale_bench built with SimGrid's smpicc (static libraries),
# run under smpirun on the cluster of tests/smpi/platform/cluster.xml at
# P = 16, 64, 256 ranks (8 a node), classic, layered (late) and early
# (layered with exit depths, doc/layered.md "Early blending") compositing,
# radix-k, binary swap and tree, 1920x1080; then the calibration: the same
# configurations at P = 2 and 4 under smpirun on one node
# (tests/smpi/platform/one-node.xml) beside real mpiexec runs on this
# machine; then the tables, plots and the cost model of doc/scale.md.
#
#   scripts/scale-sim.sh [OUTDIR]            # everything, into OUTDIR [build/scale]
#   scripts/scale-sim.sh --report OUTDIR     # tables, plots and model again from OUTDIR
#
# Environment:
#   SCALE_RANKS      simulated rank counts ["16 64 256"]
#   SCALE_SIZE       image [1920x1080]
#   SCALE_ARGS       more scale_bench options for every run (e.g. "-b 8")
#   SCALE_FRAMES     timed frames a configuration, simulated [2] (+1 warm-up)
#   SCALE_PARTS      which runs ["main comm calib"]: main = the simulation;
#                    comm = the same with computation not simulated
#                    (smpi/simulate-computation:no: the network's share alone,
#                    deterministic; label cluster-comm); calib = calibration
#   SCALE_CALIB      0: no calibration runs even if SCALE_PARTS names them [1]
#   SCALE_CALIB_FRAMES  timed frames of the calibration runs [5]
#   SCALE_MEM_LIMIT_MB  a simulation whose memory (PSS, sampled every 2 s)
#                    passes this is stopped and recorded as such [12000]
#   ICET_SMPI_BUILD  build directory of the simulation build [build/smpi]
#   ICET_MPI_BUILD   build directory of the mpiexec build [build/smpi-mpi]
#
# One simulation runs at a time.  Each run's wall time, CPU time and peak
# memory (/usr/bin/time -v, and the sampled PSS, which counts the shared
# file of zeros behind the ranks' buffers once) go to OUTDIR/runs.csv.
# Needs smpicc/smpirun (Debian: libsimgrid-dev), mpicc/mpiexec (Open MPI),
# python3 for the model, gnuplot for the plots (optional).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
report_only=0
if [ "${1:-}" = "--report" ]; then
  report_only=1
  shift
fi
out=${1:-$root/build/scale}
mkdir -p "$out"
out=$(cd "$out" && pwd)

ranks_list=${SCALE_RANKS:-16 64 256}
size=${SCALE_SIZE:-1920x1080}
frames=${SCALE_FRAMES:-2}
calib=${SCALE_CALIB:-1}
parts=" ${SCALE_PARTS:-main comm calib} "
case "$parts" in *" calib "*) ;; *) calib=0 ;; esac
calib_frames=${SCALE_CALIB_FRAMES:-5}
mem_limit=${SCALE_MEM_LIMIT_MB:-12000}
sim_build=${ICET_SMPI_BUILD:-$root/build/smpi}
mpi_build=${ICET_MPI_BUILD:-$root/build/smpi-mpi}
extra=${SCALE_ARGS:-}
platform=$root/tests/smpi/platform/cluster.xml
one_node=$root/tests/smpi/platform/one-node.xml
# Collectives use the algorithms Open MPI would pick (SMPI's default
# allgather sends P^2 messages, which no real MPI does and which took
# minutes of wall time a frame at 256 ranks).  Links deliver their
# nominal bandwidth and latency (SMPI's default
# factors model another, older network); computation bursts replay at the
# speed measured on this machine.
smpi_cfg=(--cfg=smpi/host-speed:1Gf --cfg=smpi/bw-factor:0:1 --cfg=smpi/lat-factor:0:1
          --cfg=smpi/coll-selector:ompi --cfg=smpi/display-timing:yes)

report() {
  python3 "$here/smpi/scale-model.py" "$out"
  if command -v gnuplot >/dev/null 2>&1; then
    (cd "$out" && gnuplot "$here/smpi/scale.gp") || echo "scale-sim.sh: gnuplot failed" >&2
  else
    echo "scale-sim.sh: no gnuplot; plots skipped" >&2
  fi
}

if [ $report_only -eq 1 ]; then
  report
  exit 0
fi

for tool in smpicc smpirun cmake python3; do
  if ! command -v $tool >/dev/null 2>&1; then
    echo "scale-sim.sh: $tool not found (SimGrid: apt-get install -y libsimgrid-dev)" >&2
    exit 1
  fi
done

build() { # dir compiler
  cmake -S "$root/tests/smpi/sim" -B "$1" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_C_COMPILER="$2" -DMPI_C_COMPILER="$2" >"$1.configure.log" 2>&1 \
    || { cat "$1.configure.log" >&2; exit 1; }
  cmake --build "$1" -j2 --target scale_bench >"$1.build.log" 2>&1 \
    || { tail -30 "$1.build.log" >&2; exit 1; }
}
mkdir -p "$(dirname "$sim_build")"
echo "scale-sim.sh: building the simulation build in $sim_build (smpicc, static)"
build "$sim_build" smpicc
if [ "$calib" = 1 ]; then
  echo "scale-sim.sh: building the mpiexec build in $mpi_build (mpicc, static)"
  build "$mpi_build" mpicc
fi

# Host file: ranks $1, $2 a node.
hostfile() {
  local n=$1 per=$2 i
  for ((i = 0; i < n; i++)); do echo "node-$((i / per))"; done
}

# Every process below pid $1 (children first seen in /proc).
descendants() {
  local p c
  for p in $(cat /proc/"$1"/task/*/children 2>/dev/null); do
    echo "$p"
    descendants "$p"
  done
}

# Largest PSS (MB) of the processes below $1, sampled every 2 s while it
# runs, into file $2; stops the run (its own processes, by pid) past the limit.
watch_memory() {
  local top=$1 file=$2 peak=0 pss p
  echo 0 >"$file"
  while kill -0 "$top" 2>/dev/null; do
    pss=0
    for p in $(descendants "$top"); do
      v=$(awk '/^Pss:/ {print int($2/1024)}' /proc/"$p"/smaps_rollup 2>/dev/null || true)
      pss=$((pss + ${v:-0}))
    done
    if [ "$pss" -gt "$peak" ]; then peak=$pss; echo "$peak" >"$file"; fi
    if [ "$pss" -gt "$mem_limit" ]; then
      echo "scale-sim.sh: memory $pss MB > $mem_limit MB: stopping this run" >&2
      echo "$peak stopped" >"$file"
      for p in $(descendants "$top"); do kill "$p" 2>/dev/null || true; done
      return
    fi
    sleep 2
  done
}

runs=$out/runs.csv
[ -s "$runs" ] || echo "label,ranks,status,wall_s,user_s,sys_s,max_rss_mb,peak_pss_mb" >"$runs"

# run LABEL RANKS LOG command...: one run, timed and watched.
run() {
  local label=$1 p=$2 log=$3 status=ok pid peak rss wall user sys
  shift 3
  echo "scale-sim.sh: $label P=$p: $*" | cut -c1-300
  /usr/bin/time -v -o "$log.time" "$@" >"$log" 2>"$log.err" &
  pid=$!
  watch_memory "$pid" "$log.pss" &
  local watcher=$!
  wait "$pid" || status=failed
  wait "$watcher" 2>/dev/null || true
  peak=$(cat "$log.pss")
  case "$peak" in *stopped*) status=stopped-memory; peak=${peak% stopped} ;; esac
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s}' "$log.time")
  user=$(awk -F': ' '/User time/ {print $2}' "$log.time")
  sys=$(awk -F': ' '/System time/ {print $2}' "$log.time")
  rss=$(awk -F': ' '/Maximum resident/ {print int($2/1024)}' "$log.time")
  echo "$label,$p,$status,$wall,$user,$sys,$rss,$peak" >>"$runs"
  grep -v '^\[' "$log" | grep -v '^#' | sed 's/^/    /' || true
  echo "    -> $status, wall ${wall}s, user ${user}s, sys ${sys}s, max RSS ${rss} MB, peak PSS ${peak} MB"
  [ "$status" = ok ]
}

bench=$sim_build/bin/scale_bench
common=(-s "$size" -frames "$frames" -warmup 1 -csv "$out/sim.csv" -rounds "$out/rounds.csv" $extra)
done_ranks=""
if [[ "$parts" == *" main "* ]]; then
  for p in $ranks_list; do
    hostfile "$p" 8 >"$out/hosts.$p"
    if ! run cluster "$p" "$out/sim.$p.log" smpirun -np "$p" -platform "$platform" \
           -hostfile "$out/hosts.$p" "${smpi_cfg[@]}" "$bench" "${common[@]}" -label cluster -rpn 8; then
      echo "scale-sim.sh: P=$p did not finish (see $out/sim.$p.log*); larger P skipped"
      break
    fi
    done_ranks="$done_ranks $p"
  done
else
  done_ranks=$ranks_list
fi
if [[ "$parts" == *" comm "* ]]; then
  for p in $done_ranks; do
    hostfile "$p" 8 >"$out/hosts.$p"
    run cluster-comm "$p" "$out/comm.$p.log" smpirun -np "$p" -platform "$platform" \
        -hostfile "$out/hosts.$p" "${smpi_cfg[@]}" --cfg=smpi/simulate-computation:no "$bench" \
        -s "$size" -frames 1 -warmup 1 -check 0 -csv "$out/sim.csv" $extra -label cluster-comm -rpn 8 || break
  done
fi

if [ "$calib" = 1 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  cal=(-s "$size" -frames "$calib_frames" -warmup 1 -csv "$out/calib.csv" $extra)
  for p in 2 4; do
    hostfile "$p" "$p" >"$out/hosts.one.$p"
    run smpi-one-node "$p" "$out/calib.smpi.$p.log" smpirun -np "$p" -platform "$one_node" \
        -hostfile "$out/hosts.one.$p" "${smpi_cfg[@]}" "$bench" "${cal[@]}" -label smpi-one-node -rpn "$p" || true
    run mpiexec "$p" "$out/calib.mpiexec.$p.log" mpiexec -n "$p" --mca mpi_yield_when_idle 1 \
        "$mpi_build/bin/scale_bench" "${cal[@]}" -label mpiexec -rpn "$p" || true
  done
fi

echo "scale-sim.sh: load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
report
echo "scale-sim.sh: results in $out"
