// SPDX-License-Identifier: GPL-3.0-or-later
// Several models side by side on the bed: shelf packing of their boxes. A box is coarser than
// the shape CuraEngine and PrusaSlicer arrange by (a convex hull), but it is what a user checks
// by eye, and the layers are sliced from the merged mesh, so only the gaps depend on it.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "core/error.h"
#include "internal/setting_checks.h"
#include "pipeline/pipeline.h"

namespace hatch3d::pipeline {
namespace {

using detail::num;

struct Packing {
  std::vector<std::array<double, 2>> centre;  // of each part's box, the group's box from (0, 0)
  double width = 0, depth = 0;
};

// Parts in `order`, left to right in rows no wider than `row_limit` (a part wider than it gets a
// row of its own), rows front to back; each part centred on its row's middle line.
Packing shelves(const std::vector<PartBox>& boxes, const std::vector<std::size_t>& order, double row_limit, double spacing) {
  Packing p;
  p.centre.resize(boxes.size());
  double x = 0, y = 0, row_depth = 0;
  std::vector<std::size_t> row;
  const auto close_row = [&]() {
    for (const std::size_t i : row) p.centre[i][1] = y + row_depth / 2;
    y += row_depth + spacing;
    row.clear();
    x = row_depth = 0;
  };
  for (const std::size_t i : order) {
    const double w = boxes[i][1][0] - boxes[i][0][0], d = boxes[i][1][1] - boxes[i][0][1];
    if (!row.empty() && x + spacing + w > row_limit) close_row();
    const double left = row.empty() ? 0 : x + spacing;
    p.centre[i][0] = left + w / 2;
    x = left + w;
    p.width = std::max(p.width, x);
    row_depth = std::max(row_depth, d);
    row.push_back(i);
  }
  p.depth = y + row_depth;
  for (const std::size_t i : row) p.centre[i][1] = y + row_depth / 2;
  return p;
}

}  // namespace

std::vector<std::array<double, 2>> arrange_parts(const std::vector<PartBox>& boxes, const PrintSetup& setup,
                                                 const std::string& where) {
  if (boxes.size() < 2) return std::vector<std::array<double, 2>>(boxes.size(), {0.0, 0.0});
  const settings::Settings& s = setup.settings;
  const double spacing = s.number("part_spacing");
  const toolpath::ToolpathSettings& t = setup.planning;
  // Room for the skirt (and the shield) round the group, as the prime tower keeps.
  const double margin = prime_tower_clearance(t) + t.skirt_loops * t.line_width + t.line_width;
  // The bed in the layers' frame (bed minus the origin where a model's centre goes).
  const detail::BedRange bed = detail::bed_range(s);
  const double lo_x = bed.min_x - setup.printer.origin_x + margin, hi_x = bed.max_x - setup.printer.origin_x - margin;
  const double lo_y = bed.min_y - setup.printer.origin_y + margin, hi_y = bed.max_y - setup.printer.origin_y - margin;

  std::vector<std::size_t> order(boxes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto depth = [&](std::size_t i) { return boxes[i][1][1] - boxes[i][0][1]; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth(a) > depth(b); });

  // Every first-row break is a candidate row width: the first k parts side by side.
  const Packing* best = nullptr;
  std::vector<Packing> tried;
  tried.reserve(boxes.size());
  double best_score = std::numeric_limits<double>::infinity();
  double limit = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    limit += (k ? spacing : 0) + boxes[i][1][0] - boxes[i][0][0];
    tried.push_back(shelves(boxes, order, limit, spacing));
    const Packing& p = tried.back();
    // Centred on the origin, the group must lie inside the bed's room.
    if (-p.width / 2 < lo_x || p.width / 2 > hi_x || -p.depth / 2 < lo_y || p.depth / 2 > hi_y) continue;
    const double score = std::max(p.width / (hi_x - lo_x), p.depth / (hi_y - lo_y));
    if (score < best_score) best_score = score, best = &p;
  }
  if (!best) {
    const Packing& row = tried.back();  // all side by side: the narrowest in depth
    // Blame a setting the user changed (a wider gap, an object moved off the centre), else the files.
    std::string origin = where;
    for (const char* key : {"part_spacing", "object_x", "object_y", "machine_width", "machine_depth"}) {
      if (s.origins().count(key)) {
        origin = s.origin(key);
        break;
      }
    }
    throw InputError(origin,
                     "the " + std::to_string(boxes.size()) + " models do not fit on the bed side by side (in one row they take " +
                         num(std::round(row.width)) + " x " + num(std::round(row.depth)) + " mm with part_spacing " + num(spacing) +
                         " mm, and the bed leaves " + num(std::round(hi_x - lo_x)) + " x " + num(std::round(hi_y - lo_y)) +
                         " mm inside the skirt's room): slice fewer at once, scale them down, or set a smaller part_spacing");
  }
  std::vector<std::array<double, 2>> moves(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const double cx = 0.5 * boxes[i][0][0] + 0.5 * boxes[i][1][0], cy = 0.5 * boxes[i][0][1] + 0.5 * boxes[i][1][1];
    moves[i] = {best->centre[i][0] - best->width / 2 - cx, best->centre[i][1] - best->depth / 2 - cy};
  }
  return moves;
}

}  // namespace hatch3d::pipeline
