add_subdirectory(hatch3d)
