# SPDX-License-Identifier: GPL-3.0-or-later
# Small tools behind the scripts (not installed): scripts/figures' pictures from the project's own
# engine, and the benchmark's inputs for the peer slicers.

# Figure 7: the variable offset of a hand-made polygon (sample points, offsets, a shortcut and a
# bevelled corner, the displaced loop and its positive-winding region), as an SVG.
add_executable(hatch3d_figure_offsets figure_offsets.cpp)
target_link_libraries(hatch3d_figure_offsets PRIVATE hatch3d_hatch hatch3d_polygon hatch3d_warnings)

# The calibration round trip's synthetic photos: a picture (preview --seen) seen in perspective,
# scaled, its exposure changed (tests/test_calibrate_photo.cpp, scripts/calibration-demo).
add_executable(hatch3d_simulate_photo simulate_photo.cpp)
target_link_libraries(hatch3d_simulate_photo PRIVATE hatch3d_render hatch3d_texture Eigen3::Eigen hatch3d_warnings)

# A mesh as `hatch3d slice MESH --scale S` loads and places it, written as binary STL: the peer
# slicers read STL, the benchmark's real textured models are OBJ, SMD and COLLADA
# (scripts/bench-pipeline --real; tests/test_export_stl.cpp).
add_executable(hatch3d_export_stl export_stl.cpp)
target_link_libraries(hatch3d_export_stl PRIVATE hatch3d_mesh hatch3d_core hatch3d_warnings)
