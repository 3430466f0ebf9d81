# SPDX-License-Identifier: GPL-3.0-or-later
# Robustness studies: case lists, perturbations, invariants, child processes, CSV, summary, plot.
add_library(hatch3d_study STATIC
  internal/random.h
  names.cpp
  cases.cpp
  corpus_meshes.cpp
  perturb.cpp
  write_obj.cpp
  find_crossing.cpp
  check_mesh.cpp
  check_slice.cpp
  check_hatch.cpp
  check_toolpaths.cpp
  check_gcode.cpp
  run_children.cpp
  classify.cpp
  csv.cpp
  summary_markdown.cpp
  bar_chart.cpp)
hatch3d_public_headers(hatch3d_study study study.h)
target_link_libraries(hatch3d_study
  PUBLIC hatch3d_toolpath hatch3d_hatch hatch3d_slice hatch3d_mesh hatch3d_core
  PRIVATE hatch3d_render CGAL::CGAL hatch3d_warnings)
