// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a layout and measurements. Output: one monotone, smoothed curve of L* against the
// requested share per surface, and the residuals.
//
// Why monotone: more white can only make a patch lighter; a measured dip is noise (a speck of
// dust, a reflection), and slicing must invert the curve.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "calibrate/calibrate.h"
#include "core/colour.h"
#include "core/error.h"
#include "core/setting_table.h"

namespace hatch3d::calibrate {
namespace {

// The non-decreasing least-squares fit of `values` (at increasing `shares`, with `weights`) by
// pool-adjacent-violators, then smoothed: a pooled block is one point, at its mean share, and the
// curve runs linearly between the blocks' points (flat beyond the first and last). Where the
// measurements rise already, nothing moves; where noise made a dip, the steps PAV leaves are
// taken out. The blocks' points rise in share and do not fall in value, so the curve does not.
std::vector<double> monotone_fit(const std::vector<double>& shares, const std::vector<double>& values,
                                 const std::vector<double>& weights) {
  struct Block {
    double mean, weight, share_sum;
    std::size_t count;
  };
  std::vector<Block> blocks;
  for (std::size_t i = 0; i < values.size(); ++i) {
    blocks.push_back({values[i], weights[i], shares[i], 1});
    while (blocks.size() > 1 && blocks[blocks.size() - 2].mean > blocks.back().mean) {
      const Block b = blocks.back();
      blocks.pop_back();
      Block& a = blocks.back();
      a.mean = (a.mean * a.weight + b.mean * b.weight) / (a.weight + b.weight);
      a.weight += b.weight;
      a.share_sum += b.share_sum;
      a.count += b.count;
    }
  }
  std::vector<double> at, value;
  for (const Block& b : blocks) at.push_back(b.share_sum / static_cast<double>(b.count)), value.push_back(b.mean);
  std::vector<double> out;
  for (const double f : shares) {
    if (f <= at.front()) {
      out.push_back(value.front());
    } else if (f >= at.back()) {
      out.push_back(value.back());
    } else {
      const std::size_t i = static_cast<std::size_t>(std::upper_bound(at.begin(), at.end(), f) - at.begin());
      const double t = (f - at[i - 1]) / (at[i] - at[i - 1]);
      out.push_back(value[i - 1] + t * (value[i] - value[i - 1]));
    }
  }
  return out;
}

std::string surface_name(double slope, bool up) {
  if (slope >= 90) return "walls";
  if (slope <= 0) return up ? "tops" : "bottoms";
  return settings::format_number(slope) + " degree slopes facing " + (up ? "up" : "down");
}

// The sweep's bands into eq. 1's sag table. Seen from the front a pair of layers, the white one
// pushed out over the black one below by the overhang o = 2a, shows its white side h plus the sag
// z over the black's, of 2h: the share of white seen is f = (h + z) / (2h), and the eye mixes
// light, so f = (Y(L*) - Y_dark) / (Y_light - Y_dark) of the band's measured L*: z = (2f - 1) h.
// The sag cannot shrink as the overhang grows: non-decreasing by pool-adjacent-violators; then one
// row per sag, the least overhang that makes it, up to the first that sags 95 % of a layer (the
// blur of the band's edges keeps a measurement from reaching a whole layer; beyond, the rows
// would only follow that).
std::vector<std::array<double, 2>> sag_table(const Layout& layout, const std::map<std::string, std::vector<double>>& measured) {
  const double h = layout.layer_height_mm;
  const double y_dark = colour::luminance_of_lightness(layout.dark_lightness), y_light = colour::luminance_of_lightness(layout.light_lightness);
  std::vector<std::pair<double, double>> bands;  // (overhang, sag), by overhang
  for (const Patch& p : layout.patches) {
    const auto it = measured.find(p.id);
    // The band of amplitude 0 overhangs nothing: its sag is the table's first row, 0 by
    // definition (what it reads is the first millimetre's, the bed's layer and the blur of the
    // band above).
    if (it == measured.end() || p.amplitude_mm <= 0) continue;
    double y = 0;
    for (const double l : it->second) y += colour::luminance_of_lightness(l);
    y /= static_cast<double>(it->second.size());
    const double f = std::clamp((y - y_dark) / (y_light - y_dark), 0.5, 1.0);
    bands.emplace_back(2 * p.amplitude_mm, (2 * f - 1) * h);
  }
  std::sort(bands.begin(), bands.end());
  std::vector<double> overhangs, sags, ones;
  for (const auto& [o, z] : bands) overhangs.push_back(o), sags.push_back(z), ones.push_back(1);
  const std::vector<double> monotone = overhangs.empty() ? std::vector<double>{} : monotone_fit(overhangs, sags, ones);
  std::vector<std::array<double, 2>> table = {{0, 0}};
  for (std::size_t i = 0; i < monotone.size(); ++i) {
    if (monotone[i] > table.back()[0] + 1e-9) table.push_back({std::min(monotone[i], h), overhangs[i]});
    if (monotone[i] >= 0.95 * h) break;
  }
  return table;
}

}  // namespace

Fit fit_calibration(const Layout& layout, const std::vector<Measurement>& measurements, const std::string& where) {
  std::set<std::string> ids;
  for (const Patch& p : layout.patches) ids.insert(p.id);
  std::map<std::string, std::vector<double>> measured;  // per patch id (a patch measured twice: both)
  for (const Measurement& m : measurements) {
    if (!ids.count(m.id)) throw InputError(where, "patch '" + m.id + "' is not in the layout (is it the layout of this print?)");
    measured[m.id].push_back(m.lightness);
  }
  Fit fit;
  if (layout.layer_height_mm > 0) {  // a sag sweep
    if (measured.empty()) throw InputError(where, "no band of the sweep is measured");
    fit.calibration.sag_table = sag_table(layout, measured);
    if (fit.calibration.sag_table.size() < 2) {
      throw InputError(where, "no band measures any sag (are these the sweep's measurements, seen from the front?)");
    }
    return fit;
  }
  // Per surface (slope, facing): share -> the measurements of every patch asking for it.
  std::map<std::pair<double, bool>, std::map<double, std::vector<double>>> surfaces;
  std::size_t missing = 0;
  for (const Patch& p : layout.patches) {
    const auto it = measured.find(p.id);
    const bool flat = p.slope_deg >= 90 || p.slope_deg <= 0;  // walls and tops: one facing
    auto& curve = surfaces[{p.slope_deg, flat ? true : p.facing_up}];
    if (it == measured.end()) {
      ++missing;
      continue;
    }
    for (const double l : it->second) curve[p.share].push_back(l);
  }
  if (missing > 0) fit.warnings.push_back(std::to_string(missing) + " patches of the layout have no measurement: fitted without them");
  for (const auto& [surface, points] : surfaces) {
    const auto [slope, up] = surface;
    if (points.empty()) {
      // Not measured at all (a colorimeter user who measured the walls and tops only): such
      // surfaces follow the measured slopes around them.
      fit.warnings.push_back("the " + surface_name(slope, up) + " have no measurement: they follow the nearest measured surfaces");
      continue;
    }
    if (points.size() < 2) {
      throw InputError(where, "the " + surface_name(slope, up) + " have " + std::to_string(points.size()) +
                                  " measured shares: a curve needs at least two");
    }
    std::vector<double> shares, means, weights;
    for (const auto& [share, values] : points) {
      double sum = 0;
      for (const double v : values) sum += v;
      shares.push_back(share);
      means.push_back(sum / static_cast<double>(values.size()));
      weights.push_back(static_cast<double>(values.size()));
    }
    const std::vector<double> fitted = monotone_fit(shares, means, weights);
    if (!(fitted.back() > fitted.front())) {
      throw InputError(where, "the " + surface_name(slope, up) + " measure no lighter with more white (L* " +
                                  settings::format_number(std::round(1000 * fitted.front()) / 10) + " to " +
                                  settings::format_number(std::round(1000 * fitted.back()) / 10) +
                                  "): are the patch ids in the right order?");
    }
    fit.calibration.curves.push_back({slope, up, shares, fitted});
  }
  if (fit.calibration.curves.empty()) throw InputError(where, "no patch of the layout is measured");
  for (const Patch& p : layout.patches) {
    const auto it = measured.find(p.id);
    if (it == measured.end()) continue;
    const tone::Surface s{p.slope_deg, p.facing_up};
    for (const double l : it->second) fit.residuals.push_back({p.id, l, tone::calibrated_lightness(fit.calibration, p.share, s)});
  }
  return fit;
}

std::string sag_table_setting(const std::vector<std::array<double, 2>>& table) {
  hatch::HatchSettings h;
  h.sag_table = table;
  for (const auto& e : hatch::settings_table().entries())
    if (e.info.key == "sag_table") return e.text(h);
  throw std::logic_error("sag_table_setting: the hatch stage has no setting sag_table");
}

double residual_rms(const Fit& fit) {
  double sum2 = 0;
  for (const Residual& r : fit.residuals) sum2 += (r.measured - r.fitted) * (r.measured - r.fitted);
  return fit.residuals.empty() ? 0 : std::sqrt(sum2 / static_cast<double>(fit.residuals.size()));
}

std::string fit_json(const Fit& fit) {
  nlohmann::ordered_json residuals = nlohmann::ordered_json::array();
  for (const Residual& r : fit.residuals)
    residuals.push_back({{"id", r.id}, {"measured_lightness", r.measured}, {"fitted_lightness", r.fitted}});
  const double rms = residual_rms(fit);
  nlohmann::ordered_json warnings = fit.warnings;
  return tone::calibration_json(fit.calibration, {{"residual_rms_lightness", nlohmann::ordered_json(rms).dump()},
                                                  {"residuals", residuals.dump()},
                                                  {"warnings", warnings.dump()}});
}

}  // namespace hatch3d::calibrate
