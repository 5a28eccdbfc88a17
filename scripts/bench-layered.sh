#!/usr/bin/env bash
# bench-layered.sh - builds Release and runs tests/bench/layered_timing:
# the seed paper's Figure 3 sweep (ranks x blocks per rank x single-image
# strategy; classic, layered with late and with early blending), accuracy
# against time, bytes and fragments per frame and per round, and scaling
# with work; then writes CSV files, PNG plots (gnuplot) and markdown tables
# into one folder.
#
#   scripts/bench-layered.sh [OUTDIR]          (default build/bench)
#   scripts/bench-layered.sh --report OUTDIR   tables and plots from its CSVs
#
# Environment (defaults in brackets):
#   ICET_BUILD_DIR     build folder [build/release]
#   ICET_BENCH_RANKS   rank counts of the sweep ["1 2 4 8"]
#   ICET_BENCH_BLOCKS  blocks per rank [1,2,4,8,16]
#   ICET_BENCH_SI      single-image strategies [radixk,bswap,tree,radixkr,automatic]
#   ICET_BENCH_VIEWS   orbit views rendered per configuration [2]
#   ICET_BENCH_REPEAT  composites per view [3]
#   ICET_BENCH_METHODS methods of the sweep [classic,layered,early] (layered = late blending)
#   ICET_BENCH_PARTS   what to run ["sweep work"]: sweep = Figure 3 sweep (sweep.csv and
#                      its per-round traffic rounds.csv), work = work.csv and empty.csv,
#                      radixk2 = late and early with radix-k in rounds of k = 2
#                      (ICET_MAGIC_K=2) at the sweep's rank counts above 2, float
#                      (radixk2.csv, rounds_radixk2.csv)
#   ICET_BENCH_ARGS    extra layered_timing options for every run, e.g. "-volume 96 -step 0.5"
#   ICET_BENCH_QUICK=1 a short smoke run (960x540, 1 view, ranks 1 2 4, blocks 1,2,4,8)
#
# Rank counts above the core count are oversubscribed (ranks time-share
# cores); the output and the tables say so.  Timings on a shared machine
# are noisy: compare rows of one run, not across runs.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
plot=$root/scripts/plot

# report DIR: gnuplot data, PNG plots and tables.md from DIR's CSV files.
report() {
  local dir=$1 s m f r si_list blocks_list cores_csv ranks_list series has_early=0
  local A=(awk -f "$plot/bench-layered.awk")
  gnuplot() {
    if command -v gnuplot > /dev/null; then command gnuplot "$@"
    else echo "bench-layered.sh: gnuplot not found (Debian: gnuplot-nox), no plots" >&2; fi
  }
  if [ -s "$dir/sweep.csv" ] && grep -q ',early,' "$dir/sweep.csv"; then has_early=1; fi
  if [ -s "$dir/sweep.csv" ]; then
    blocks_list=$("${A[@]}" -v mode=blocks "$dir/sweep.csv")
    si_list=$("${A[@]}" -v mode=strategies "$dir/sweep.csv")
    cores_csv=$(awk -F, 'NR == 2 { print $2 }' "$dir/sweep.csv")
    for s in $si_list; do
      "${A[@]}" -v mode=fig3 -v si="$s" "$dir/sweep.csv" > "$dir/fig3_$s.dat"
      "${A[@]}" -v mode=bytes -v si="$s" "$dir/sweep.csv" > "$dir/bytes_$s.dat"
    done
    gnuplot -e "dir='$dir'; strategies='$si_list'; blocks='$blocks_list'; cores=$cores_csv; \
                size='$(awk -F, 'NR == 2 { print $4 }' "$dir/sweep.csv")'; \
                maxranks=$(awk -F, 'NR > 1 && $1 > m { m = $1 } END { print m }' "$dir/sweep.csv"); \
                early=$has_early" \
      "$plot/fig3.gp"
  fi
  if [ -s "$dir/sweep.csv" ]; then
    series=
    for m in classic layered early; do
      for f in float ubyte; do
        "${A[@]}" -v mode=acc -v si=radixk -v method=$m -v format=$f "$dir/sweep.csv" \
          > "$dir/acc_${m}_$f.dat"
        if [ "$(wc -l < "$dir/acc_${m}_$f.dat")" -gt 1 ]; then series="$series ${m}_$f"
        else rm -f "$dir/acc_${m}_$f.dat"; fi
      done
    done
    gnuplot -e "dir='$dir'; series='${series# }'" "$plot/accuracy.gp"
  fi
  if [ "$has_early" = 1 ]; then
    ranks_list=$("${A[@]}" -v mode=ranklist "$dir/sweep.csv")
    for s in $si_list; do
      for r in $ranks_list; do
        "${A[@]}" -v mode=early_ratio -v si="$s" -v ranks="$r" "$dir/sweep.csv" > "$dir/early_${s}_$r.dat"
      done
    done
    gnuplot -e "dir='$dir'; strategies='$si_list'; ranks='$ranks_list'; cores=$cores_csv; \
                size='$(awk -F, 'NR == 2 { print $4 }' "$dir/sweep.csv")'" "$plot/early.gp"
  fi
  if [ -s "$dir/work.csv" ] && [ -s "$dir/empty.csv" ]; then
    "${A[@]}" -v mode=work "$dir/work.csv" > "$dir/work.dat"
    "${A[@]}" -v mode=empty "$dir/empty.csv" > "$dir/empty.dat"
    gnuplot -e "dir='$dir'; ranks=$(awk -F, 'NR == 2 { print $1 }' "$dir/work.csv")" "$plot/work.gp"
  fi
  {
    echo "<!-- written by scripts/bench-layered.sh; $(head -n 2 "$dir/log.txt" 2>/dev/null | tr '\n' ' ') -->"
    echo
    echo "Rank counts marked * are oversubscribed (more ranks than cores). Times in ms,"
    echo "mean ± sd over frames of the slowest rank's ICET_TOTAL_DRAW_TIME."
    if [ -s "$dir/sweep.csv" ]; then
      echo; echo "#### Figure 3 sweep: layered (one layer per block, float) and classic (mean over block counts)"; echo
      "${A[@]}" -v mode=md_fig3 "$dir/sweep.csv"
      echo; echo "#### Reference points (compare: 1.5-2.5x, 1.7-2.5x, 1.5x at 8 ranks)"; echo
      "${A[@]}" -v mode=md_ref "$dir/sweep.csv"
      echo; echo "#### Phases with radix-k (ms; largest over ranks, mean over frames)"; echo
      "${A[@]}" -v mode=md_phases -v si=radixk "$dir/sweep.csv"
      echo; echo "#### Accuracy against time (radix-k): mean time, RMSE / max error against the ground truth"; echo
      "${A[@]}" -v mode=md_acc -v si=radixk "$dir/sweep.csv"
    fi
    if [ "$has_early" = 1 ]; then
      echo; echo "#### Early blending: Figure 3 sweep, late and early (float, one layer per block)"; echo
      "${A[@]}" -v mode=md_early_fig3 "$dir/sweep.csv"
      echo; echo "#### Early blending: bytes sent and fragments (float; MB summed over ranks, fragments summed over ranks, means over frames)"; echo
      "${A[@]}" -v mode=md_early_bytes "$dir/sweep.csv"
      if [ -s "$dir/rounds.csv" ]; then
        echo; echo "#### Early blending: per round with radix-k (float; MB and fragments summed over ranks, mean over frames)"; echo
        "${A[@]}" -v mode=md_early_rounds -v si=radixk "$dir/sweep.csv" "$dir/rounds.csv"
        for s in $si_list; do
          [ "$s" = radixk ] && continue
          echo; echo "#### Early blending: per round with $s at ${blocks_list##* } blocks per rank"; echo
          "${A[@]}" -v mode=md_early_rounds -v si="$s" -v blocks="${blocks_list##* }" "$dir/sweep.csv" "$dir/rounds.csv"
        done
      fi
      if [ -s "$dir/radixk2.csv" ]; then
        echo; echo "#### Early blending with radix-k in rounds of k = 2 (ICET_MAGIC_K=2): time"; echo
        "${A[@]}" -v mode=md_early_fig3 "$dir/radixk2.csv"
        echo; echo "#### Early blending with radix-k in rounds of k = 2: bytes and fragments"; echo
        "${A[@]}" -v mode=md_early_bytes "$dir/radixk2.csv"
        if [ -s "$dir/rounds_radixk2.csv" ]; then
          echo; echo "#### Early blending with radix-k in rounds of k = 2: per round at ${blocks_list##* } blocks per rank"; echo
          "${A[@]}" -v mode=md_early_rounds -v si=radixk -v blocks="${blocks_list##* }" \
            "$dir/radixk2.csv" "$dir/rounds_radixk2.csv"
        fi
      fi
      echo; echo "#### Early blending: accuracy against time (radix-k): mean time, RMSE / max error against the ground truth"; echo
      "${A[@]}" -v mode=md_early_acc -v si=radixk "$dir/sweep.csv"
      echo; echo "#### Early blending: the accuracy bound (largest over the sweep; error against the exact double-precision blend of the same fragments)"; echo
      "${A[@]}" -v mode=md_early_bound "$dir/sweep.csv"
    fi
    if [ -s "$dir/work.csv" ]; then
      echo; echo "#### Time against active fragments (zoom and transfer-function band varied)"; echo
      "${A[@]}" -v mode=md_work "$dir/work.csv"
    fi
    if [ -s "$dir/empty.csv" ]; then
      echo; echo "#### Allocated-but-empty layers"; echo
      "${A[@]}" -v mode=md_empty "$dir/empty.csv"
    fi
  } > "$dir/tables.md"
}

if [ "${1:-}" = --report ]; then
  report "$(cd "${2:?usage: $0 --report OUTDIR}" && pwd)"
  exit 0
fi
build=${ICET_BUILD_DIR:-$root/build/release}
out=${1:-$root/build/bench}
jobs=${ICET_JOBS:-$(nproc 2>/dev/null || echo 2)}
ranks=${ICET_BENCH_RANKS:-1 2 4 8}
blocks=${ICET_BENCH_BLOCKS:-1,2,4,8,16}
si=${ICET_BENCH_SI:-radixk,bswap,tree,radixkr,automatic}
views=${ICET_BENCH_VIEWS:-2}
methods=${ICET_BENCH_METHODS:-classic,layered,early}
parts=" ${ICET_BENCH_PARTS:-sweep work} "
repeat=${ICET_BENCH_REPEAT:-3}
read -r -a common <<< "${ICET_BENCH_ARGS:-}"
work_ranks=4
if [ "${ICET_BENCH_QUICK:-0}" = 1 ]; then
  common+=(-size 960x540)
  views=1; repeat=2; ranks="1 2 4"; blocks=1,2,4,8; work_ranks=2
fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j "$jobs" --target layered_timing > /dev/null
mkdir -p "$out"
out=$(cd "$out" && pwd)

cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
mpiexec=$(cache MPIEXEC_EXECUTABLE)
numproc_flag=$(cache MPIEXEC_NUMPROC_FLAG)
read -r -a preflags <<< "$(cache MPIEXEC_PREFLAGS | tr ';' ' ') $(cache ICET_TEST_MPIEXEC_PREFLAGS | tr ';' ' ')"
cores=$(nproc 2>/dev/null || echo 1)
load() { cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?'; }

# run N CSV ARGS...: one layered_timing run, its table appended to log.txt.
run() {
  local n=$1 csv=$2
  shift 2
  if [ "$n" -gt "$cores" ]; then
    echo "# note: $n ranks on $cores cores: oversubscribed, ranks time-share cores" | tee -a "$out/log.txt"
  fi
  local rc=0
  # Progress lines as they come; with pipefail a failing run sets rc.
  "$mpiexec" "${numproc_flag:--n}" "$n" "${preflags[@]}" "$build/bin/layered_timing" \
      "${common[@]}" -views "$views" -repeat "$repeat" -csv "$out/$csv" "$@" \
    | tee -a "$out/log.txt" \
    | { grep --line-buffered -E '^# ([0-9]+ ranks|skipped|IceT)' || true; } || rc=$?
  if [ "$rc" != 0 ]; then
    echo "bench-layered.sh: layered_timing failed at $n ranks (status $rc, see $out/log.txt)" >&2
    exit 1
  fi
}

start=$(date +%s)
rm -f "$out"/{sweep,rounds,radixk2,rounds_radixk2,work,empty}.csv "$out"/log.txt
{
  echo "# bench-layered.sh: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?')," \
       "$cores cores, $(uname -srm), load average $(load)"
  echo "# options: ${common[*]} -views $views -repeat $repeat; ranks $ranks; blocks $blocks;" \
       "strategies $si; methods $methods; parts${parts% }"
} | tee "$out/log.txt"

# 1. Figure 3: time against ranks, one line per blocks (= layers) per rank,
#    late and early blending of the same fragments beside classic;
# 2. with radix-k also ubyte colour, and every row's error: accuracy
#    against time from the same renders; bytes and fragments per round.
if [[ $parts == *" sweep "* ]]; then
  for n in $ranks; do
    run "$n" sweep.csv -blocks "$blocks" -si "$si" -formats float,ubyte -formats-si radixk \
      -layers blocks -methods "$methods" -rounds "$out/rounds.csv"
  done
fi
# 2b. Radix-k split into rounds of k = 2 (the default magic k of 8 makes
#    one round at up to 8 ranks): what early blending saves when merged
#    lists are sent again.
if [[ $parts == *" radixk2 "* ]]; then
  for n in $ranks; do
    [ "$n" -gt 2 ] || continue
    ICET_MAGIC_K=2 run "$n" radixk2.csv -blocks "$blocks" -si radixk -formats float \
      -layers blocks -methods layered,early -rounds "$out/rounds_radixk2.csv"
  done
fi
# 3. Work: coverage (zoom) and visible densities (transfer function band),
#    then allocated-but-empty layers (classic and late blending).
if [[ $parts == *" work "* ]]; then
  run "$work_ranks" work.csv -blocks 4 -si radixk -formats float -layers tight -zoom 0.7,1.2,2,3,4.5 \
    -methods classic,layered -no-accuracy
  for band in 0.3:0.7 0.42:0.58; do
    run "$work_ranks" work.csv -blocks 4 -si radixk -formats float -layers tight -band "$band" \
      -methods classic,layered -no-accuracy
  done
  run "$work_ranks" empty.csv -blocks 4 -si radixk -formats float -layers tight,+1,+4,+12 \
    -methods classic,layered -no-accuracy
fi

echo "# load average after the runs: $(load); $(( $(date +%s) - start )) s" | tee -a "$out/log.txt"
report "$out"
echo "bench-layered.sh: results in $out (tables.md, *.png, *.csv, log.txt)"
