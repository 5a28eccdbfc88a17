# check_patch.cmake - CTest patches.layered (patches/README.md):
#   1. scripts/make-patch.sh, run now into WORK_DIR, makes exactly the
#      committed patches/layered.patch (it covers BASE .. patches/HEAD, so
#      the answer does not depend on where HEAD is);
#   2. the patch applies to BASE's tree (git archive BASE, unpacked into
#      WORK_DIR: git apply --check, then git apply);
#   3. the patched files are those of patches/HEAD, byte for byte.
# A checkout without the commits (a shallow clone) prints "skipped".  If
# the library changed after patches/HEAD, a note says so; that is no
# failure (the patch records a boundary, not the newest commit).
#
# cmake -DGIT=git -DBASH=bash -DSOURCE_DIR=<source> -DWORK_DIR=<dir>
#       -P check_patch.cmake

cmake_policy(VERSION 3.20)
foreach(v GIT BASH SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_patch.cmake needs -D${v}=...")
  endif()
endforeach()

# git -C dir ARGN: its output in out, its exit code in rc.
function(git_in dir out rc)
  execute_process(COMMAND ${GIT} -C ${dir} ${ARGN}
    OUTPUT_VARIABLE o ERROR_VARIABLE e RESULT_VARIABLE r
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(${out} "${o}${e}" PARENT_SCOPE)
  set(${rc} ${r} PARENT_SCOPE)
endfunction()

set(skip "")
git_in(${SOURCE_DIR} out rc rev-parse --git-dir)
if(NOT rc EQUAL 0)
  set(skip "${SOURCE_DIR} is not a git checkout")
else()
  foreach(f BASE HEAD)
    file(STRINGS ${SOURCE_DIR}/patches/${f} id LIMIT_COUNT 1)
    string(STRIP "${id}" id)
    git_in(${SOURCE_DIR} out rc cat-file -e "${id}^{commit}")
    if(NOT rc EQUAL 0)
      set(skip "patches/${f} names ${id}, which this clone does not have")
      break()
    endif()
    set(${f} ${id})
  endforeach()
endif()
if(skip)
  # CTest's SKIP_REGULAR_EXPRESSION reports the test as skipped.
  message("patches.layered: skipped: ${skip}")
  return()
endif()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# 1. The script's patch now is the committed one.
set(made ${WORK_DIR}/layered.patch)
execute_process(COMMAND ${BASH} ${SOURCE_DIR}/scripts/make-patch.sh -o ${made}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scripts/make-patch.sh -o ${made} failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files
  ${made} ${SOURCE_DIR}/patches/layered.patch RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "patches/layered.patch is not what scripts/make-patch.sh"
    " makes for BASE ${BASE} .. patches/HEAD ${HEAD} (it made ${made});"
    " run scripts/make-patch.sh and commit patches/layered.patch")
endif()

# 2. It applies to BASE's tree, which is made a repository of its own so
# that git apply there cannot reach the source checkout.
set(tree ${WORK_DIR}/base)
file(MAKE_DIRECTORY ${tree})
git_in(${SOURCE_DIR} out rc archive --format=tar -o ${WORK_DIR}/base.tar ${BASE})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "git archive ${BASE} failed: ${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E tar xf ${WORK_DIR}/base.tar
  WORKING_DIRECTORY ${tree} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "unpacking ${WORK_DIR}/base.tar failed")
endif()
git_in(${tree} out rc init -q)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "git init ${tree} failed: ${out}")
endif()
git_in(${tree} out rc apply --check ${made})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "patches/layered.patch does not apply to BASE's tree:\n${out}")
endif()
git_in(${tree} out rc apply ${made})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "git apply in ${tree} failed:\n${out}")
endif()

# 3. The patched tree's library files are patches/HEAD's.
set(want ${WORK_DIR}/head)
file(MAKE_DIRECTORY ${want})
execute_process(COMMAND ${BASH} ${SOURCE_DIR}/scripts/make-patch.sh --paths
  OUTPUT_VARIABLE paths RESULT_VARIABLE rc)
string(REGEX REPLACE "[\r\n]+" ";" paths "${paths}")
list(REMOVE_ITEM paths "")
if(NOT rc EQUAL 0 OR NOT paths)
  message(FATAL_ERROR "scripts/make-patch.sh --paths printed no paths")
endif()
git_in(${SOURCE_DIR} out rc archive --format=tar -o ${WORK_DIR}/head.tar
  ${HEAD} -- ${paths})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "git archive ${HEAD} failed: ${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E tar xf ${WORK_DIR}/head.tar
  WORKING_DIRECTORY ${want} RESULT_VARIABLE rc)
foreach(p IN LISTS paths)
  execute_process(COMMAND ${GIT} diff --no-index --stat ${want}/${p} ${tree}/${p}
    OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "BASE + patches/layered.patch differs from"
      " patches/HEAD in ${p}:\n${out}${err}")
  endif()
endforeach()
list(JOIN paths " " paths_text)
message("patches.layered: patches/layered.patch applies to BASE ${BASE} and"
  " gives ${paths_text} of patches/HEAD ${HEAD}")

# Informational: has the library moved on since the recorded boundary?
git_in(${SOURCE_DIR} out rc diff --quiet ${HEAD} HEAD -- ${paths})
if(NOT rc EQUAL 0)
  git_in(${SOURCE_DIR} n rc rev-list --count ${HEAD}..HEAD -- ${paths})
  message("patches.layered: note: ${n} commit(s) after patches/HEAD change"
    " ${paths_text}; scripts/make-patch.sh --advance refreshes the patch")
endif()
