#!/usr/bin/env bash
# test.sh - installs what a fresh Debian machine lacks, then builds and runs
# the whole test suite twice: a plain optimised build (gcc, RelWithDebInfo)
# and an AddressSanitizer + UndefinedBehaviorSanitizer build (clang, Debug).
# Warnings are errors in both.
# Exits non-zero if either build or either suite fails.
#
#   scripts/test.sh                 build dirs: build/plain, build/sanitize
#   ICET_BUILD_ROOT=/tmp/b scripts/test.sh
#   ICET_PLAIN_CC=clang ICET_SANITIZE_CC=gcc scripts/test.sh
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

# suite NAME CC BUILD_TYPE [cmake args...]
suite() {
  local name=$1 cc=$2 type=$3
  shift 3
  local dir=$build_root/$name log=$build_root/$name-ctest.log
  echo "==== $name build ($cc, $type) in $dir"
  mkdir -p "$dir"
  if ! cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE="$type" \
         -DCMAKE_C_COMPILER="$cc" -DICET_WARNINGS_AS_ERRORS=ON "$@" \
     || ! cmake --build "$dir" -j "$jobs"; then
    summaries+=("$name: BUILD FAILED")
    total_failed=$((total_failed + 1))   # the build counts as one failure
    status=1
    return
  fi
  echo "==== $name tests"
  (cd "$dir" && ctest --output-on-failure --no-tests=error -j "$jobs") 2>&1 | tee "$log"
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

echo "==== summary"
for s in "${summaries[@]}"; do
  echo "$s"
done
if [ $status -eq 0 ]; then
  echo "test.sh: both suites passed"
else
  echo "test.sh: FAILED"
fi
echo "total: $total_passed passed, $total_failed failed"
exit $status
