#!/usr/bin/env bash
# test.sh - installs what a fresh Debian machine lacks, then builds and runs
# the whole test suite three times: a plain optimised build (gcc,
# RelWithDebInfo) and an AddressSanitizer + UndefinedBehaviorSanitizer build
# (clang, Debug), both against the default MPI (Open MPI), and a plain build
# against Debian's MPICH (mpicc.mpich, mpiexec.mpich).
# Warnings are errors in all three.
# Exits non-zero if any build or any suite fails.
#
#   scripts/test.sh                 build dirs: build/plain, build/sanitize, build/mpich
#   ICET_BUILD_ROOT=/tmp/b scripts/test.sh
#   ICET_PLAIN_CC=clang ICET_SANITIZE_CC=gcc ICET_MPICH_CC=clang scripts/test.sh
#
# The sanitized build's CTest files set ASAN_OPTIONS, LSAN_OPTIONS (with
# tests/sanitizers/lsan.supp) and UBSAN_OPTIONS themselves (see
# cmake/IceTTestEnvironment.cmake), so a plain `ctest` there behaves alike.
set -uo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_root=${ICET_BUILD_ROOT:-$root/build}
jobs=${ICET_JOBS:-$(nproc 2>/dev/null || echo 2)}

"$root/scripts/install-deps.sh" || exit 1

summaries=()
status=0
total_passed=0
total_failed=0

# suite NAME CC BUILD_TYPE [cmake args...] [-- ctest args...]
suite() {
  local name=$1 cc=$2 type=$3
  shift 3
  local cmake_args=() ctest_args=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do
    cmake_args+=("$1")
    shift
  done
  [ $# -gt 0 ] && shift
  ctest_args=("$@")
  local dir=$build_root/$name log=$build_root/$name-ctest.log
  echo "==== $name build ($cc, $type) in $dir"
  mkdir -p "$dir"
  if ! cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE="$type" \
         -DCMAKE_C_COMPILER="$cc" -DICET_WARNINGS_AS_ERRORS=ON "${cmake_args[@]}" \
     || ! cmake --build "$dir" -j "$jobs"; then
    summaries+=("$name: BUILD FAILED")
    total_failed=$((total_failed + 1))   # the build counts as one failure
    status=1
    return
  fi
  echo "==== $name tests"
  (cd "$dir" && ctest --output-on-failure --no-tests=error -j "$jobs" "${ctest_args[@]}") 2>&1 | tee "$log"
  local rc=${PIPESTATUS[0]}
  local summary
  summary=$(grep -E "tests passed|No tests were found" "$log" | tail -n 1)
  summaries+=("$name: ${summary:-no ctest summary}")
  # "97% tests passed, 1 tests failed out of 35" -> totals
  if [[ $summary =~ ([0-9]+)\ tests\ failed\ out\ of\ ([0-9]+) ]]; then
    total_failed=$((total_failed + BASH_REMATCH[1]))
    total_passed=$((total_passed + BASH_REMATCH[2] - BASH_REMATCH[1]))
  fi
  if [ "$rc" -ne 0 ] || [ -z "$summary" ]; then
    status=1
  fi
}

# Optimised code (and the warnings only the optimiser finds) in the plain
# build; DEBUG's internal checks in the sanitized one.
suite plain "${ICET_PLAIN_CC:-gcc}" RelWithDebInfo
suite sanitize "${ICET_SANITIZE_CC:-clang}" Debug -DICET_SANITIZE=ON
# MPICH, named explicitly; the two builds above take the Debian
# alternatives' default MPI (Open MPI, which outranks MPICH there).
# Debian's MPICH (ch4:ucx) busy-polls and has no setting that makes a
# waiting rank yield, so more ranks than cores crawl (t_layered_hard at 8
# ranks on 2 cores: 95 s against 1 s with Open MPI): this build runs the
# tests of up to 4 ranks only (labels np5..np8 left out; doc/build.md).
# t_corrupt_peer.np4 is left out too until the MPI layer copes with MPICH
# raising MPI_Wait's errors (a truncated receive from the corrupt peer) on
# MPI_COMM_WORLD's fatal handler instead of IceT's MPI_ERRORS_RETURN
# communicator (doc/build.md), and the SimGrid test (label smpi), which
# rebuilds the library with smpicc and has run in the plain build already.
# ICET_MPICH_CTEST_ARGS= (empty) runs them all.
mpich_default='-LE ^(np([5-9]|[1-9][0-9]+)|smpi)$ -E ^t_corrupt_peer\.np4$'
read -r -a mpich_ctest_args <<< "${ICET_MPICH_CTEST_ARGS-$mpich_default}"
suite mpich "${ICET_MPICH_CC:-gcc}" RelWithDebInfo \
  -DMPI_C_COMPILER=mpicc.mpich -DMPIEXEC_EXECUTABLE=/usr/bin/mpiexec.mpich \
  -- "${mpich_ctest_args[@]}"

echo "==== summary"
for s in "${summaries[@]}"; do
  echo "$s"
done
if [ $status -eq 0 ]; then
  echo "test.sh: all suites passed"
else
  echo "test.sh: FAILED"
fi
echo "total: $total_passed passed, $total_failed failed"
exit $status
