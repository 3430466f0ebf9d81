add_subdirectory(hatch3d)
add_subdirectory(tools)
