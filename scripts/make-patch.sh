#!/usr/bin/env bash
# make-patch.sh - writes patches/layered.patch: what the layered extension
# (and the classic work that came after it) changes in the library, as one
# `git diff --binary` from the classic tree at patches/BASE to the commit
# recorded in patches/HEAD, over the files the installed library is made
# of (src, cmake, CMakeLists.txt, doc/man).  patches/README.md says what
# the patch is for and how to apply it; CTest patches.layered checks it.
#
#   scripts/make-patch.sh             rewrite patches/layered.patch for the
#                                     recorded patches/HEAD (the same bytes
#                                     every time, whatever HEAD is now)
#   scripts/make-patch.sh --advance   first record the current commit in
#                                     patches/HEAD (the library files must
#                                     be committed), then rewrite the patch
#   scripts/make-patch.sh -o FILE     write the patch to FILE instead
#   scripts/make-patch.sh --paths     print the paths it covers, one a line
#
# Then commit patches/HEAD and patches/layered.patch.  Needs git and the
# commits of patches/BASE and patches/HEAD (not a shallow clone).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=$root/patches/layered.patch
advance=no

# The library: what the top-level build compiles and installs.
paths=(src cmake CMakeLists.txt doc/man)

while [ $# -gt 0 ]; do
  case $1 in
    --advance) advance=yes ;;
    -o) [ $# -ge 2 ] || { echo "make-patch.sh: -o needs a file" >&2; exit 2; }
        out=$2; shift ;;
    --paths) printf '%s\n' "${paths[@]}"; exit 0 ;;
    -h|--help) sed -n '2,19p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "make-patch.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done

# No pager, no external diff; the two settings that change a diff and have
# no command-line option are fixed here, the others below.
export GIT_PAGER=cat
unset GIT_EXTERNAL_DIFF GIT_DIFF_OPTS
g() { git -C "$root" -c diff.suppressBlankEmpty=false -c core.quotePath=true "$@"; }

commit_of() {   # commit_of FILE: the commit id FILE holds, checked
  local id
  id=$(tr -d ' \t\r\n' < "$root/patches/$1")
  if ! g cat-file -e "$id^{commit}" 2>/dev/null; then
    echo "make-patch.sh: patches/$1 names $id, which is not a commit of this" \
         "repository (a shallow clone?)" >&2
    exit 1
  fi
  echo "$id"
}

base=$(commit_of BASE)

if [ $advance = yes ]; then
  if ! g diff --quiet HEAD -- "${paths[@]}" \
     || [ -n "$(g ls-files --others --exclude-standard -- "${paths[@]}")" ]; then
    echo "make-patch.sh: ${paths[*]} differ from HEAD; commit them first" >&2
    exit 1
  fi
  g rev-parse HEAD > "$root/patches/HEAD"
fi
head=$(commit_of HEAD)
if ! g merge-base --is-ancestor "$base" "$head"; then
  echo "make-patch.sh: patches/HEAD ($head) does not descend from BASE" >&2
  exit 1
fi

# Every option that a user's configuration could change is spelled out,
# so the bytes depend only on the two commits: full blob ids (abbreviated
# ones grow with the repository), no rename detection (its pairing is a
# heuristic), git's default algorithm, context and prefixes.
g diff --binary --full-index --no-color --no-ext-diff --no-textconv \
  --no-renames --no-relative --diff-algorithm=myers --indent-heuristic \
  -U3 --inter-hunk-context=0 --src-prefix=a/ --dst-prefix=b/ -O/dev/null \
  "$base" "$head" -- "${paths[@]}" > "$out.tmp"
mv "$out.tmp" "$out"
echo "make-patch.sh: $out: BASE ${base:0:12} .. HEAD ${head:0:12}," \
     "$(grep -c '^diff --git ' "$out") files"
