// SPDX-License-Identifier: GPL-3.0-or-later
// hatched.json, and the set of hatched files written together.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "preview/hatched.h"
#include "internal/page.h"

namespace hatch3d::preview {
namespace {

using nlohmann::ordered_json;

const char* colour_name(hatch::Colour c) { return c == hatch::Colour::black ? "black" : "white"; }

double ring_area(const std::vector<hatch::Vec2>& ring) {
  double a = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& p = ring[i];
    const auto& q = ring[(i + 1) % ring.size()];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * a;
}

ordered_json offset_or_null(const hatch::DisplaceStats& s, double v) { return s.offsets_seen ? ordered_json(v) : ordered_json(nullptr); }

}  // namespace

double regions_area(const std::vector<hatch::Region>& regions) {
  double area = 0;
  for (const auto& r : regions) {
    area += ring_area(r.outer);
    for (const auto& hole : r.holes) area += ring_area(hole);  // clockwise: negative
  }
  return area;
}

std::string hatched_json(const slice::LayerStack& stack, const std::vector<hatch::HatchedLayer>& hatched,
                         LayerRange range, const HatchedInfo& info) {
  range = hatched_range(stack, hatched, range);
  const hatch::HatchSettings& h = info.hatch;
  ordered_json j;
  j["file"] = info.mesh_path;
  ordered_json sag = ordered_json::array();
  for (const auto& row : h.sag_table) sag.push_back({row[0], row[1]});
  j["settings"] = {{"first_layer_height_mm", info.slice.first_layer_height},
                   {"layer_height_mm", info.slice.layer_height},
                   {"plane_position", info.slice.plane_position},
                   {"max_gap_mm", info.slice.max_gap_mm},
                   {"sampling_mm", h.sampling_mm},
                   {"static_offset_mm", h.static_offset_mm},
                   {"sag_ratio", h.sag_ratio},
                   {"amplitude_mm", 0.5 * h.sag_ratio * info.slice.layer_height},
                   {"sag_table", sag},
                   {"diagonal_weight", h.diagonal_weight},
                   {"max_slope_deg", h.max_slope_deg},
                   {"bevel_ratio", h.bevel_ratio},
                   {"even_layers", h.even_layers_black ? "black" : "white"},
                   {"vertical", h.vertical},
                   {"diagonal", h.diagonal}};
  j["layer_count"] = stack.layers.size();
  j["range"] = {{"first", range.begin},
                {"last", range.end > range.begin ? ordered_json(range.end - 1) : ordered_json(nullptr)}};

  hatch::DisplaceStats all;
  std::size_t black = 0, empty = 0, displaced = 0, displaced_points = 0, rings = 0, crossings = 0, regions = 0, holes = 0, points = 0;
  double area = 0, slice_area = 0, volume = 0, slice_volume = 0;
  ordered_json layers = ordered_json::array();
  for (std::size_t k = 0; k < hatched.size(); ++k) {
    const hatch::HatchedLayer& layer = hatched[k];
    const slice::Layer& s = stack.layers[range.begin + k];
    const hatch::DisplaceStats& st = layer.stats;
    std::size_t n_displaced_points = 0, n_holes = 0, n_points = 0;
    for (const auto& loop : layer.displaced) n_displaced_points += loop.points.size();
    for (const auto& r : layer.regions) {
      n_holes += r.holes.size();
      n_points += r.outer.size();
      for (const auto& hole : r.holes) n_points += hole.size();
    }
    double n_slice_area = 0;
    for (const auto& loop : s.loops) n_slice_area += loop.area;
    const double n_area = regions_area(layer.regions);
    const double thickness = layer.z_top - layer.z_bottom;
    ordered_json e;
    e["index"] = layer.index;
    e["z"] = layer.z;
    e["z_bottom"] = layer.z_bottom;
    e["z_top"] = layer.z_top;
    e["colour"] = colour_name(layer.colour);
    e["samples"] = st.samples;
    e["shortcut_corners"] = st.shortcut_corners;
    e["bevelled_corners"] = st.bevelled_corners;
    e["mean_offset_corners"] = st.mean_offset_corners;
    e["dropped_samples"] = st.dropped_samples;
    e["collapsed_loops"] = st.collapsed_loops;
    e["min_offset_mm"] = offset_or_null(st, st.min_offset);
    e["max_offset_mm"] = offset_or_null(st, st.max_offset);
    e["slice_loops"] = s.loops.size();
    e["displaced_loops"] = layer.displaced.size();
    e["displaced_points"] = n_displaced_points;
    e["resolved_rings"] = layer.resolved_rings;
    e["crossings_resolved"] = layer.crossings;
    e["regions"] = layer.regions.size();
    e["holes"] = n_holes;
    e["region_points"] = n_points;
    e["area_mm2"] = n_area;
    e["slice_area_mm2"] = n_slice_area;
    layers.push_back(e);
    hatch::accumulate(all, st);
    black += layer.colour == hatch::Colour::black ? 1 : 0;
    empty += layer.regions.empty() ? 1 : 0;
    displaced += layer.displaced.size();
    displaced_points += n_displaced_points;
    rings += layer.resolved_rings;
    crossings += layer.crossings;
    regions += layer.regions.size();
    holes += n_holes;
    points += n_points;
    area += n_area;
    slice_area += n_slice_area;
    volume += n_area * thickness;
    slice_volume += n_slice_area * thickness;
  }
  j["totals"] = {{"layers", hatched.size()},
                 {"black_layers", black},
                 {"white_layers", hatched.size() - black},
                 {"empty_layers", empty},
                 {"samples", all.samples},
                 {"shortcut_corners", all.shortcut_corners},
                 {"bevelled_corners", all.bevelled_corners},
                 {"mean_offset_corners", all.mean_offset_corners},
                 {"dropped_samples", all.dropped_samples},
                 {"collapsed_loops", all.collapsed_loops},
                 {"min_offset_mm", offset_or_null(all, all.min_offset)},
                 {"max_offset_mm", offset_or_null(all, all.max_offset)},
                 {"displaced_loops", displaced},
                 {"displaced_points", displaced_points},
                 {"resolved_rings", rings},
                 {"crossings_resolved", crossings},
                 {"regions", regions},
                 {"holes", holes},
                 {"region_points", points},
                 {"area_mm2", area},
                 {"slice_area_mm2", slice_area},
                 {"volume_from_layers_mm3", volume},
                 {"slice_volume_from_layers_mm3", slice_volume}};
  // The slicer's diagnostics concern the hatched layers too (open outlines skipped); its timings
  // are left out on purpose: the file must not change from one run to the next.
  j["slice_diagnostics"] = stack.report.diagnostics;
  j["layers"] = layers;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void write_hatched(const std::string& dir, const slice::LayerStack& stack, const std::vector<hatch::HatchedLayer>& hatched,
                   LayerRange range, const HatchedInfo& info, const WriteOptions& options) {
  range = hatched_range(stack, hatched, range);
  // The summary first: layers that do not match the range fail before the folder is touched.
  const std::string json = hatched_json(stack, hatched, range, info);
  page::prepare_folder(dir);
  const std::filesystem::path folder(dir);
  if (options.svg_per_layer) {
    const Frame frame = hatched_frame(stack, hatched, range);
    for (std::size_t k = 0; k < hatched.size(); ++k) {
      if (options.progress) options.progress("writing layer pictures", double(k) / double(hatched.size()));
      char name[40];
      std::snprintf(name, sizeof name, "hatched_%04zu.svg", hatched[k].index);
      page::write_text((folder / name).string(), "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" +
                                                     hatched_layer_svg(hatched[k], &stack.layers[range.begin + k], frame));
    }
  }
  if (options.progress) options.progress("writing hatched.html", 1.0);
  page::write_text((folder / "hatched.html").string(), hatched_html(stack, hatched, range, info.mesh_path));
  // Last: a reader (or a script) that finds hatched.json can trust the pictures beside it.
  page::write_text((folder / "hatched.json").string(), json);
}

}  // namespace hatch3d::preview
