// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a Comparison (and entries to put first). Output: its metrics as a JSON object: the
// physical tone error (L*/100 of the blurred luminance) at the top level, where scripts have
// always read "mae" and "correlation", and the white share's beside it under "coverage".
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

void put_metrics(Json& j, const ToneMetrics& m) {
  put_stats(j, m.all);
  put_stats(j["by_surface"]["vertical"], m.vertical);
  put_stats(j["by_surface"]["diagonal"], m.diagonal);
  put_stats(j["by_surface"]["horizontal"], m.horizontal);
}

}  // namespace

std::string comparison_json(const Comparison& c, const std::vector<std::pair<std::string, std::string>>& extra) {
  // ordered_json: the keys in the order written, the same every run.
  Json j;
  for (const auto& [key, text] : extra) j[key] = Json::parse(text);
  j["metric"] = "lightness";
  j["units"] = "L*/100";
  j["target_pixels"] = c.target_pixels;
  j["print_pixels"] = c.print_pixels;
  put_metrics(j, c.lightness);
  Json& coverage = j["coverage"];
  coverage["metric"] = "white share";
  coverage["units"] = "share of the light filament";
  put_metrics(coverage, c.coverage);
  return j.dump(2) + "\n";
}

}  // namespace hatch3d::render
