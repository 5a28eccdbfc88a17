# check_symbols.cmake - every function that a header of HEADER_DIR declares
# is defined by one of LIBRARIES (nm), and is listed in COVERED (the names
# scripts/gen_conformance.py saw, so its prototype checks are current).
#
# cmake -DNM=nm -DHEADER_DIR=src/include -DCOVERED=covered_functions.txt
#       -DLIBRARIES="libIceTCore.so;libIceTMPI.so" -P check_symbols.cmake

cmake_policy(VERSION 3.20)

foreach(v NM HEADER_DIR COVERED LIBRARIES)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_symbols.cmake needs -D${v}=...")
  endif()
endforeach()

# Function declarations of one header: comments, preprocessor lines (with
# their continuations) and inline function bodies removed, then every
# "icetName(" that follows a space or '*'.
function(declared_functions file out)
  file(READ ${file} text)
  string(REGEX REPLACE "/\\*([^*]|\\*+[^*/])*\\*+/" " " text "${text}")
  string(REGEX REPLACE "\\\\\n" " " text "${text}")
  string(REGEX REPLACE "(^|\n)[ \t]*#[^\n]*" "\n" text "${text}")
  string(REGEX REPLACE "static[ \t\n]+inline[^;{]*{[^}]*}" " " text "${text}")
  string(REGEX MATCHALL "[ \t\n*]icet[A-Za-z0-9_]*[ \t\n]*\\(" calls "${text}")
  set(names)
  foreach(c IN LISTS calls)
    string(REGEX MATCH "icet[A-Za-z0-9_]*" name "${c}")
    list(APPEND names ${name})
  endforeach()
  set(${out} ${names} PARENT_SCOPE)
endfunction()

file(GLOB headers ${HEADER_DIR}/*.h)
set(declared)
foreach(h IN LISTS headers)
  declared_functions(${h} names)
  list(APPEND declared ${names})
endforeach()
list(REMOVE_DUPLICATES declared)
list(SORT declared)
list(LENGTH declared num_declared)
if(num_declared LESS 1)
  message(FATAL_ERROR "No function declarations found in ${HEADER_DIR}")
endif()

# Defined text symbols of the libraries (dynamic table of shared ones).
set(defined "")
foreach(lib IN LISTS LIBRARIES)
  if(lib MATCHES "\\.a$")
    set(flags --defined-only)
  else()
    set(flags -D --defined-only)
  endif()
  execute_process(COMMAND ${NM} ${flags} ${lib}
    OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} ${flags} ${lib} failed")
  endif()
  string(APPEND defined "${out}")
endforeach()

file(STRINGS ${COVERED} covered REGEX "^icet")

set(missing)
set(uncovered)
foreach(name IN LISTS declared)
  if(NOT defined MATCHES "[ \t][TW] ${name}\n")
    list(APPEND missing ${name})
  endif()
  if(NOT name IN_LIST covered)
    list(APPEND uncovered ${name})
  endif()
endforeach()

foreach(name IN LISTS missing)
  message("MISSING SYMBOL: ${name} is declared but not exported")
endforeach()
foreach(name IN LISTS uncovered)
  message("NOT COVERED: ${name} is declared but unknown to the generated conformance checks; rerun scripts/gen_conformance.py")
endforeach()
list(LENGTH missing num_missing)
list(LENGTH uncovered num_uncovered)
message("symbols: ${num_declared} declared functions, ${num_missing} not exported, ${num_uncovered} not covered")
if(missing OR uncovered)
  message(FATAL_ERROR "symbol check failed")
endif()
