// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to the calibrate stage: the OBJ text of the calibration prints, written as one closed
// surface (vertices shared by position, so neighbouring faces meet without T-junctions when they
// are split on the same lines).
#pragma once
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "calibrate/calibrate.h"
#include "core/setting_table.h"

namespace hatch3d::calibrate::detail {

// A number as the OBJ and MTL hold it: rounded to 1e-6 (a nanometre of a coordinate in mm).
inline std::string obj_number(double v) { return settings::format_number(std::round(v * 1e6) / 1e6); }

// The OBJ being written: vertices shared by position, faces with their material.
class ObjWriter {
 public:
  std::size_t vertex(const Point3& p) {
    const std::array<long long, 3> key = {std::llround(p[0] * 1e6), std::llround(p[1] * 1e6), std::llround(p[2] * 1e6)};
    const auto [it, added] = index_.emplace(key, index_.size() + 1);  // OBJ counts from 1
    if (added) vertices_ << "v " << obj_number(p[0]) << " " << obj_number(p[1]) << " " << obj_number(p[2]) << "\n";
    return it->second;
  }
  void face(const std::string& material, const std::vector<std::size_t>& corners) {
    if (material != material_) faces_ << "usemtl " << (material_ = material) << "\n";
    faces_ << "f";
    for (const std::size_t c : corners) faces_ << " " << c;
    faces_ << "\n";
  }
  std::string text_of(const std::string& head) const { return head + vertices_.str() + faces_.str(); }

 private:
  std::map<std::array<long long, 3>, std::size_t> index_;
  std::ostringstream vertices_, faces_;
  std::string material_;
};

}  // namespace hatch3d::calibrate::detail
