// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

#include "preview/outlines.h"

namespace hatch3d::preview {

std::string outlines_json(const slice::LayerStack& stack, LayerRange range, const SummaryInfo& info) {
  using nlohmann::ordered_json;
  const std::size_t end = std::min(range.end, stack.layers.size());
  const std::size_t begin = std::min(range.begin, end);
  ordered_json j;
  j["file"] = info.mesh_path;
  j["settings"] = {{"first_layer_height_mm", info.settings.first_layer_height},
                   {"layer_height_mm", info.settings.layer_height},
                   {"plane_position", info.settings.plane_position},
                   {"max_gap_mm", info.settings.max_gap_mm}};
  j["layer_count"] = stack.layers.size();
  j["range"] = {{"first", begin}, {"last", end > begin ? ordered_json(end - 1) : ordered_json(nullptr)}};

  std::size_t loops = 0, points = 0, polygons = 0, holes = 0, closed_gaps = 0, skipped = 0, empty = 0;
  double area = 0, volume = 0;
  ordered_json layers = ordered_json::array();
  for (std::size_t i = begin; i < end; ++i) {
    const auto& layer = stack.layers[i];
    std::size_t n_points = 0, n_holes = 0, n_gaps = 0;
    double n_area = 0;
    for (const auto& loop : layer.loops) {
      n_points += loop.points.size();
      n_area += loop.area;
      n_gaps += loop.closed_gap ? 1 : 0;
    }
    for (const auto& poly : layer.polygons) n_holes += poly.holes.size();
    ordered_json skipped_json = ordered_json::array();
    for (const auto& open : layer.skipped) skipped_json.push_back({{"points", open.points}, {"gap_mm", open.gap_mm}});
    ordered_json e;
    e["index"] = layer.index;
    e["z"] = layer.z;
    e["z_bottom"] = layer.z_bottom;
    e["z_top"] = layer.z_top;
    e["loops"] = layer.loops.size();
    e["points"] = n_points;
    e["area_mm2"] = n_area;
    e["polygons"] = layer.polygons.size();
    e["holes"] = n_holes;
    e["closed_gaps"] = n_gaps;
    e["skipped_open"] = skipped_json;
    layers.push_back(e);
    loops += layer.loops.size();
    points += n_points;
    polygons += layer.polygons.size();
    holes += n_holes;
    closed_gaps += n_gaps;
    skipped += layer.skipped.size();
    empty += layer.loops.empty() ? 1 : 0;
    area += n_area;
    // Each layer's area stands for its whole thickness: the volume a printer would deposit.
    volume += n_area * (layer.z_top - layer.z_bottom);
  }
  j["totals"] = {{"layers", end - begin},
                 {"empty_layers", empty},
                 {"loops", loops},
                 {"points", points},
                 {"polygons", polygons},
                 {"holes", holes},
                 {"closed_gaps", closed_gaps},
                 {"skipped_open", skipped},
                 {"area_mm2", area},
                 {"volume_from_layers_mm3", volume},
                 {"mesh_volume_mm3", info.mesh_volume_mm3 ? ordered_json(*info.mesh_volume_mm3) : ordered_json(nullptr)}};
  const slice::SliceReport& r = stack.report;
  // Timings are left out on purpose: the file must not change from one run to the next.
  j["report"] = {{"layers", r.layers},
                 {"loops", r.loops},
                 {"points", r.points},
                 {"closed_gaps", r.closed_gaps},
                 {"skipped_open", r.skipped_open},
                 {"vertices_on_planes", r.vertices_on_planes},
                 {"diagnostics", r.diagnostics}};
  j["layers"] = layers;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace hatch3d::preview
