// SPDX-License-Identifier: GPL-3.0-or-later
// A calibration as a file: {"format": "hatch3d-tone-calibration", "version": 1, "curves": [{"slope_deg": 90,
// "facing": "up"|"down", "share": [...], "lightness": [...]}, ...], ...}, lightness in L*/100.
#include <cmath>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_file.h"
#include "tone/tone.h"

namespace hatch3d::tone {
namespace {

constexpr const char* kFormat = "hatch3d-tone-calibration";

std::vector<double> numbers(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_array()) throw InputError(where, std::string("a curve without a list '") + key + "'");
  std::vector<double> out;
  for (const auto& v : j[key]) {
    if (!v.is_number()) throw InputError(where, std::string("'") + key + "' holds something that is not a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < 0 || x > 1) throw InputError(where, std::string("'") + key + "' holds " + v.dump() + ", outside 0..1");
    out.push_back(x);
  }
  return out;
}

}  // namespace

Calibration read_calibration(const std::string& path) {
  const nlohmann::json j = read_json_file(path, kFormat, "tone calibration", "make one with hatch3d calibrate fit");
  const bool curves = j.contains("curves") && j["curves"].is_array() && !j["curves"].empty();
  const bool sag = j.contains("sag_table") && j["sag_table"].is_array() && !j["sag_table"].empty();
  if (!curves && !sag) throw InputError(path, "no curves and no sag table");
  Calibration cal;
  cal.source = path;
  if (sag) {
    for (const auto& row : j["sag_table"]) {
      if (!row.is_array() || row.size() != 2 || !row[0].is_number() || !row[1].is_number()) {
        throw InputError(path, "a sag_table row is not [sag z mm, overhang mm]");
      }
      const double z = row[0].get<double>(), overhang = row[1].get<double>();
      if (!(z >= 0 && z <= 10 && overhang >= 0 && overhang <= 10) || (!cal.sag_table.empty() && !(z > cal.sag_table.back()[0]))) {
        throw InputError(path, "sag_table rows must have sag z increasing, both in 0..10 mm");
      }
      cal.sag_table.push_back({z, overhang});
    }
  }
  for (const auto& c : curves ? j["curves"] : nlohmann::json::array()) {
    if (!c.is_object()) throw InputError(path, "a curve is not an object");
    CalibrationCurve curve;
    if (!c.contains("slope_deg") || !c["slope_deg"].is_number()) throw InputError(path, "a curve without slope_deg");
    curve.slope_deg = c["slope_deg"].get<double>();
    if (!(curve.slope_deg >= 0 && curve.slope_deg <= 90)) throw InputError(path, "slope_deg " + c["slope_deg"].dump() + " is outside 0..90");
    const std::string facing = c.value("facing", "up");
    if (facing != "up" && facing != "down") throw InputError(path, "facing '" + facing + "' (expected up or down)");
    curve.facing_up = facing == "up";
    curve.share = numbers(c, "share", path);
    curve.lightness = numbers(c, "lightness", path);
    if (curve.share.empty() || curve.share.size() != curve.lightness.size()) {
      throw InputError(path, "a curve needs as many lightness values as shares, at least one");
    }
    for (std::size_t i = 1; i < curve.share.size(); ++i) {
      if (!(curve.share[i] > curve.share[i - 1])) throw InputError(path, "a curve's shares are not increasing");
      if (curve.lightness[i] < curve.lightness[i - 1]) {
        throw InputError(path, "a curve's lightness falls where the share rises (the fit makes it non-decreasing)");
      }
    }
    cal.curves.push_back(std::move(curve));
  }
  return cal;
}

std::string calibration_json(const Calibration& cal, const std::vector<std::pair<std::string, std::string>>& extra) {
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["lightness_is"] = "CIE L*/100 of what each requested white share printed";
  nlohmann::ordered_json curves = nlohmann::ordered_json::array();
  for (const CalibrationCurve& c : cal.curves) {
    curves.push_back({{"slope_deg", c.slope_deg}, {"facing", c.facing_up ? "up" : "down"}, {"share", c.share}, {"lightness", c.lightness}});
  }
  j["curves"] = curves;
  if (!cal.sag_table.empty()) j["sag_table"] = cal.sag_table;
  for (const auto& [key, value] : extra) j[key] = nlohmann::ordered_json::parse(value);
  return j.dump(2) + "\n";
}

}  // namespace hatch3d::tone
