# One library per stage; each links only to the stages before it.
#
# What a stage may include is what it links: each stage's public headers (and only those) are put on
# the include path of the stage and of whatever links it, through a folder of symbolic links
# ${PROJECT_BINARY_DIR}/public/<stage>/<stage>/<header> -> src/<stage>/<header>. So `#include
# "slice/slice.h"` compiles only in a target that links hatch3d_slice, and a stage's internal/ headers
# (included as "internal/name.h" from the stage's own files, relative to them) are on nobody's path:
# a stage cannot reach a later stage, nor another stage's internals, without the build saying so.
# White-box tests that need internals say so in tests/CMakeLists.txt.
#
# hatch3d_public_headers(<target> <stage> <header>...)
function(hatch3d_public_headers target stage)
  set(root "${PROJECT_BINARY_DIR}/public/${stage}")
  file(REMOVE_RECURSE "${root}")
  file(MAKE_DIRECTORY "${root}/${stage}")
  foreach(header IN LISTS ARGN)
    if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${header}")
      message(FATAL_ERROR "hatch3d_public_headers: no ${stage}/${header}")
    endif()
    file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}/${header}" "${root}/${stage}/${header}" SYMBOLIC)
  endforeach()
  target_include_directories(${target} PUBLIC "${root}")
  target_sources(${target} PRIVATE ${ARGN})
endfunction()

add_subdirectory(core)
add_subdirectory(polygon)
add_subdirectory(mesh)
add_subdirectory(texture)
add_subdirectory(tone)
add_subdirectory(slice)
add_subdirectory(hatch)
add_subdirectory(preview)
add_subdirectory(toolpath)
add_subdirectory(gcode)
add_subdirectory(settings)
add_subdirectory(pipeline)
add_subdirectory(render)
add_subdirectory(study)
add_subdirectory(calibrate)
