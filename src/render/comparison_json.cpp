// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a Comparison (and entries to put first). Output: its metrics as a JSON object.
#include <string>

#include <nlohmann/json.hpp>

#include "render/render.h"

namespace hatch3d::render {
namespace {

using Json = nlohmann::ordered_json;

Json value(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

// A class no compared pixel falls in has pixels 0 and nulls.
void put_stats(Json& j, const ToneStats& s) {
  j["pixels"] = s.pixels;
  j["mae"] = value(s.mae);
  j["correlation"] = value(s.correlation);
  j["target_mean"] = value(s.target_mean);
  j["print_mean"] = value(s.print_mean);
}

}  // namespace

std::string comparison_json(const Comparison& c, const std::vector<std::pair<std::string, std::string>>& extra) {
  // ordered_json: the keys in the order written, the same every run.
  Json j;
  for (const auto& [key, text] : extra) j[key] = Json::parse(text);
  j["target_pixels"] = c.target_pixels;
  j["print_pixels"] = c.print_pixels;
  put_stats(j, c.all);
  put_stats(j["by_surface"]["vertical"], c.vertical);
  put_stats(j["by_surface"]["diagonal"], c.diagonal);
  put_stats(j["by_surface"]["horizontal"], c.horizontal);
  return j.dump(2) + "\n";
}

}  // namespace hatch3d::render
