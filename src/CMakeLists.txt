# One library per stage; each links only to the stages before it.
add_subdirectory(core)
add_subdirectory(mesh)
add_subdirectory(texture)
add_subdirectory(slice)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/preview/CMakeLists.txt)
  add_subdirectory(preview)
endif()
