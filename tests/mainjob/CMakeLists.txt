# tests/mainjob - the project's main job: `scripts/main-job.sh` builds the
# target `mainjob` and runs it on 4 ranks.  For now it shows the sparse
# image path end to end (render, compress, gather, decompress, picture);
# the target and test keep their names when the real main job replaces it.

find_package(PNG)
if(NOT PNG_FOUND)
  message(WARNING "libpng not found: the main job (target mainjob) is not built.")
  return()
endif()

add_executable(mainjob mainjob.c png_write.c)
target_compile_options(mainjob PRIVATE ${ICET_WARNING_FLAGS})
target_link_libraries(mainjob PRIVATE IceTMPI IceTCore PNG::PNG)

if(COMMAND icet_test_mpiexec)
  icet_test_mpiexec(mainjob_mpiexec 4)
  add_test(NAME mainjob.np4
    COMMAND ${mainjob_mpiexec} $<TARGET_FILE:mainjob>
            -o ${CMAKE_CURRENT_BINARY_DIR}/out ${ICET_TEST_MPIEXEC_POSTFLAGS})
  set_tests_properties(mainjob.np4 PROPERTIES
    LABELS "mainjob;np4" PROCESSORS 4 TIMEOUT 60
    FAIL_REGULAR_EXPRESSION "FAILED|ERROR")
endif()
