# apps/scene - the main job's scene: procedural volume, non-convex block
# decomposition, layered CPU ray caster, EXR and PNG output.  A static
# library (icetScene) independent of IceT, and a demo that composites with
# plain MPI.  The top-level CMakeLists.txt adds this directory before tests/
# and apps/mainjob, which link icetScene.  Needs OpenEXR (found with
# pkg-config), libpng and pthreads; without them the library, its tests,
# the main job and layered_timing are left out.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(SCENE_OPENEXR QUIET IMPORTED_TARGET OpenEXR)
endif()
find_package(PNG QUIET)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads QUIET)
if(NOT SCENE_OPENEXR_FOUND OR NOT PNG_FOUND OR NOT Threads_FOUND)
  message(STATUS "icetScene not built: it needs OpenEXR (pkg-config), libpng and threads"
                 " (Debian: libopenexr-dev libpng-dev)")
  return()
endif()

add_library(icetScene STATIC
  volume.c decomposition.c camera.c raycast.c compare.c exr_io.c png_io.c store.c)
target_include_directories(icetScene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# clock_gettime and sysconf under -std=c99.
target_compile_definitions(icetScene PRIVATE _POSIX_C_SOURCE=200809L)
# The ray caster is the workload; keep it optimised in Debug builds too.
target_compile_options(icetScene PRIVATE ${ICET_WARNING_FLAGS} $<$<CONFIG:Debug>:-O2>)
target_link_libraries(icetScene PUBLIC PkgConfig::SCENE_OPENEXR PNG::PNG Threads::Threads m)

if(TARGET MPI::MPI_C)
  add_executable(scene_demo scene_demo.c)
  target_compile_definitions(scene_demo PRIVATE _POSIX_C_SOURCE=200809L)
  target_compile_options(scene_demo PRIVATE ${ICET_WARNING_FLAGS})
  target_link_libraries(scene_demo PRIVATE icetScene MPI::MPI_C)
endif()
