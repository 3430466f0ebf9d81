# One library per stage; each links only to the stages before it.
add_subdirectory(core)
add_subdirectory(mesh)
add_subdirectory(texture)
add_subdirectory(polygon)
add_subdirectory(slice)
add_subdirectory(hatch)
add_subdirectory(preview)
