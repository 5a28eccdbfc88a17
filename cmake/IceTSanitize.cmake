# IceTSanitize.cmake - ICET_SANITIZE=ON builds the library, the tests and
# the main job with AddressSanitizer and UndefinedBehaviorSanitizer.
#
# Every finding aborts (-fno-sanitize-recover), so a test that trips one
# fails instead of printing and passing.  tests/sanitizers/lsan.supp holds
# the suppressions for Open MPI's own leaks; cmake/IceTTestEnvironment.cmake
# puts it into the environment of every CTest test.

if(NOT ICET_SANITIZE)
  return()
endif()
if(NOT CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  message(FATAL_ERROR "ICET_SANITIZE needs gcc or clang (have ${CMAKE_C_COMPILER_ID}).")
endif()

set(ICET_SANITIZE_FLAGS
  -fsanitize=address,undefined -fno-sanitize-recover=all
  -fno-omit-frame-pointer)
add_compile_options(${ICET_SANITIZE_FLAGS})
add_link_options(${ICET_SANITIZE_FLAGS})

# With clang, the library's own code also carries libFuzzer's coverage
# counters (fuzzer-no-link: no fuzzer runtime is linked), so that the
# receive path's fuzz target (tests/fuzz) is guided by what it reaches in
# the library; the sanitizer runtimes define the counters' hooks for every
# other program.
if(CMAKE_C_COMPILER_ID MATCHES "Clang")
  set(ICET_FUZZ_COVERAGE_FLAGS -fsanitize=fuzzer-no-link)
endif()
