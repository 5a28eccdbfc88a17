# layered IceT - IceT-compatible sort-last compositing with layered images.
cmake_minimum_required(VERSION 3.20)
project(ICET VERSION 2.2.0 LANGUAGES C)

set(ICET_MAJOR_VERSION ${PROJECT_VERSION_MAJOR})
set(ICET_MINOR_VERSION ${PROJECT_VERSION_MINOR})
set(ICET_PATCH_VERSION ${PROJECT_VERSION_PATCH})
set(ICET_VERSION ${PROJECT_VERSION})

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(ICET_USE_MPI "Build the MPI communication layer (IceTMPI)" ON)
option(ICET_BUILD_TESTING "Build the IceT tests" ON)
set(ICET_MAGIC_K 8 CACHE STRING "Preferred group size of radix-k and radix-kr (> 1)")
set(ICET_MAX_IMAGE_SPLIT 500000 CACHE STRING "Upper bound on image partitions (> 0)")
set(ICET_LAYER_COUNT_T IceTUnsignedInt8 CACHE STRING
    "Integer type of per-pixel fragment counts in layered images")
if(BUILD_SHARED_LIBS)
  set(ICET_BUILD_SHARED_LIBS 1)
endif()

include(CheckTypeSize)
foreach(t char short int long "long long" __int64 float double "void *")
  string(TOUPPER "${t}" T)
  string(REPLACE " " "_" T "${T}")
  string(REPLACE "*" "P" T "${T}")
  check_type_size("${t}" ICET_SIZEOF_${T})
endforeach()

configure_file(src/include/IceTConfig.h.in
  ${CMAKE_CURRENT_BINARY_DIR}/src/include/IceTConfig.h @ONLY)

set(LIBRARY_OUTPUT_PATH ${CMAKE_BINARY_DIR}/lib)
set(EXECUTABLE_OUTPUT_PATH ${CMAKE_BINARY_DIR}/bin)

if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set(ICET_WARNING_FLAGS -Wall -Wextra -Wformat-security -Wshadow
      -Wpointer-arith -Wno-long-long)
endif()

file(GLOB ICET_CORE_SOURCES CONFIGURE_DEPENDS
  src/ice-t/*.c src/strategies/*.c)
add_library(IceTCore ${ICET_CORE_SOURCES})
target_include_directories(IceTCore PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/src/include>)
target_compile_options(IceTCore PRIVATE ${ICET_WARNING_FLAGS})
target_link_libraries(IceTCore PUBLIC m)

if(ICET_USE_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  add_library(IceTMPI src/communication/mpi.c)
  target_compile_options(IceTMPI PRIVATE ${ICET_WARNING_FLAGS})
  target_link_libraries(IceTMPI PUBLIC IceTCore MPI::MPI_C)
endif()

include(CTest)
if(BUILD_TESTING AND ICET_BUILD_TESTING AND ICET_USE_MPI)
  add_subdirectory(tests)
endif()
