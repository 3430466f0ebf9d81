// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/setting_table.h"

#include <charconv>
#include <stdexcept>
#include <system_error>

namespace hatch3d::settings {

std::string format_number(double value) {
  if (value == 0) return "0";  // also for -0
  char buffer[400];  // fixed notation of the largest double is 309 digits
  // Fixed notation: "100000", not the shorter "1e+05", for a value a person typed.
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed);
  if (error != std::errc()) throw std::logic_error("cannot format a number");
  return std::string(buffer, end);
}

std::string range_text(const SettingInfo& info) {
  return format_number(info.min) + ".." + format_number(info.max) + (info.unit.empty() ? "" : " " + info.unit);
}

}  // namespace hatch3d::settings
