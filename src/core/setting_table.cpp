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

std::string accepted_values(const SettingInfo& info) {
  switch (info.type) {
    case Type::number: return "number, " + range_text(info);
    case Type::integer: return "whole number, " + range_text(info);
    case Type::boolean: return "true or false";
    case Type::choice: {
      std::string list;
      for (const auto& c : info.choices) list += (list.empty() ? "" : " | ") + c;
      return "one of " + list;
    }
    case Type::text:
      if (info.or_auto) return info.auto_word + " or a number, " + range_text(info);
      if (info.pairs) return "z:overhang,... pairs (" + info.unit + "), z increasing; empty: none";
      if (info.colour) return "an sRGB colour #rrggbb";
      if (info.direction) return "normal, an elevation EL or AZ,EL (degrees, EL in -90..90)";
      return "text";
  }
  return "text";
}

}  // namespace hatch3d::settings
