// SPDX-License-Identifier: GPL-3.0-or-later
// The calibration print's layout file: what each patch asked for.
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "calibrate/calibrate.h"
#include "core/error.h"
#include "core/json_file.h"

namespace hatch3d::calibrate {
namespace {
constexpr const char* kFormat = "hatch3d-calibration-layout";

// [x, y, z], or throws InputError(path, "WHAT: KEY is not [x, y, z]").
Point3 read_point(const nlohmann::json& v, const std::string& path, const std::string& what) {
  if (!v.is_array() || v.size() != 3) throw InputError(path, what + " is not [x, y, z]");
  Point3 out{};
  for (std::size_t k = 0; k < 3; ++k) {
    if (!v[k].is_number()) throw InputError(path, what + " holds something that is not a number");
    out[k] = v[k].get<double>();
    if (!std::isfinite(out[k])) throw InputError(path, what + " is not finite");
  }
  return out;
}

// Four corners [[x, y, z] x 4].
std::array<Point3, 4> read_corners(const nlohmann::json& v, const std::string& path, const std::string& what) {
  if (!v.is_array() || v.size() != 4) throw InputError(path, what + ": corners_mm is not four [x, y, z]");
  std::array<Point3, 4> out{};
  for (std::size_t k = 0; k < 4; ++k) out[k] = read_point(v[k], path, what + ": corners_mm");
  return out;
}
}  // namespace

Layout read_layout(const std::string& path) {
  const nlohmann::json j = read_json_file(path, kFormat, "calibration layout", "hatch3d calibrate print writes one beside its G-code");
  if (!j.contains("patches") || !j["patches"].is_array() || j["patches"].empty()) throw InputError(path, "no patches");
  Layout layout;
  std::set<std::string> ids;
  for (const auto& p : j["patches"]) {
    Patch patch;
    if (!p.is_object() || !p.contains("id") || !p["id"].is_string()) throw InputError(path, "a patch without an id");
    patch.id = p["id"].get<std::string>();
    if (!ids.insert(patch.id).second) throw InputError(path, "patch '" + patch.id + "' appears twice");
    const auto number = [&](const char* key, double lo, double hi) {
      if (!p.contains(key) || !p[key].is_number()) throw InputError(path, "patch '" + patch.id + "' has no number " + key);
      const double v = p[key].get<double>();
      if (!(v >= lo && v <= hi)) throw InputError(path, "patch '" + patch.id + "': " + key + " " + p[key].dump() + " is outside its range");
      return v;
    };
    patch.slope_deg = number("slope_deg", 0, 90);
    patch.share = number("share", 0, 1);
    const std::string facing = p.value("facing", "up");
    if (facing != "up" && facing != "down") throw InputError(path, "patch '" + patch.id + "': facing '" + facing + "' (expected up or down)");
    patch.facing_up = facing == "up";
    if (p.contains("centre_mm") || p.contains("normal")) {
      patch.centre = read_point(p.value("centre_mm", nlohmann::json()), path, "patch '" + patch.id + "': centre_mm");
      patch.normal = read_point(p.value("normal", nlohmann::json()), path, "patch '" + patch.id + "': normal");
      patch.placed = true;
    }
    if (p.contains("face") || p.contains("corners_mm")) {
      if (!p.contains("face") || !p["face"].is_string() || p["face"].get<std::string>().empty())
        throw InputError(path, "patch '" + patch.id + "' has corners but no face");
      patch.face = p["face"].get<std::string>();
      patch.corners = read_corners(p.value("corners_mm", nlohmann::json()), path, "patch '" + patch.id + "'");
    }
    if (p.contains("amplitude_mm")) patch.amplitude_mm = number("amplitude_mm", 0, 1);
    layout.patches.push_back(std::move(patch));
  }
  if (j.contains("markers")) {
    if (!j["markers"].is_array()) throw InputError(path, "markers is not a list");
    std::set<int> marker_ids;
    for (const auto& m : j["markers"]) {
      Marker marker;
      if (!m.is_object() || !m.contains("id") || !m["id"].is_number_integer()) throw InputError(path, "a marker without an id");
      marker.id = m["id"].get<int>();
      const std::string what = "marker " + std::to_string(marker.id);
      if (marker.id < 0 || marker.id >= 50) throw InputError(path, what + ": ids of the 4 x 4 dictionary are 0 .. 49");
      if (!marker_ids.insert(marker.id).second) throw InputError(path, what + " appears twice");
      if (!m.contains("face") || !m["face"].is_string()) throw InputError(path, what + " has no face");
      marker.face = m["face"].get<std::string>();
      marker.corners = read_corners(m.value("corners_mm", nlohmann::json()), path, what);
      layout.markers.push_back(std::move(marker));
    }
  }
  if (j.contains("sweep")) {
    const auto& w = j["sweep"];
    const auto get = [&](const char* key) {
      if (!w.is_object() || !w.contains(key) || !w[key].is_number()) throw InputError(path, std::string("sweep without ") + key);
      return w[key].get<double>();
    };
    layout.layer_height_mm = get("layer_height_mm");
    layout.dark_lightness = get("dark_lightness");
    layout.light_lightness = get("light_lightness");
    if (!(layout.layer_height_mm > 0 && layout.light_lightness > layout.dark_lightness)) throw InputError(path, "the sweep's values do not fit");
  }
  return layout;
}

std::string layout_json(const Layout& layout) {
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["version"] = 1;
  nlohmann::ordered_json patches = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < layout.patches.size(); ++i) {
    const Patch& p = layout.patches[i];
    nlohmann::ordered_json e = {{"id", p.id}, {"slope_deg", p.slope_deg}, {"facing", p.facing_up ? "up" : "down"}, {"share", p.share}};
    if (p.placed) {
      e["centre_mm"] = p.centre;
      e["normal"] = p.normal;
    }
    if (!p.face.empty()) {
      e["face"] = p.face;
      e["corners_mm"] = p.corners;
    }
    if (layout.layer_height_mm > 0) e["amplitude_mm"] = p.amplitude_mm;
    patches.push_back(e);
  }
  j["patches"] = patches;
  if (!layout.markers.empty()) {
    // ArUco's 4 x 4 dictionary of 50 markers (OpenCV's DICT_4X4_50).
    j["marker_dictionary"] = "DICT_4X4_50";
    nlohmann::ordered_json markers = nlohmann::ordered_json::array();
    for (const Marker& m : layout.markers) markers.push_back({{"id", m.id}, {"face", m.face}, {"corners_mm", m.corners}});
    j["markers"] = markers;
  }
  if (layout.layer_height_mm > 0) {
    j["sweep"] = {{"layer_height_mm", layout.layer_height_mm}, {"dark_lightness", layout.dark_lightness},
                  {"light_lightness", layout.light_lightness}};
  }
  return j.dump(2) + "\n";
}

}  // namespace hatch3d::calibrate
