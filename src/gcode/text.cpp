// SPDX-License-Identifier: GPL-3.0-or-later
// Small text helpers shared by the body and the header.
#include <cmath>
#include <string>

#include "internal/emit.h"

namespace hatch3d::gcode::detail {

void append_number(std::string& out, double value, int decimals) {
  double scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  append_fixed(out, std::llround(value * scale), decimals);
}

std::string one_line(const std::string& text) {
  std::string s = text;
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return s;
}

}  // namespace hatch3d::gcode::detail
