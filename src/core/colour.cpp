// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/colour.h"

#include <cctype>
#include <cmath>
#include <cstdio>

namespace hatch3d::colour {
namespace {

double clamp01(double c) { return clamp_unit(c); }

constexpr double kDelta = 6.0 / 29.0;

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  const char l = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (l >= 'a' && l <= 'f') return l - 'a' + 10;
  return -1;
}

}  // namespace

double srgb_to_linear(double c) {
  c = clamp01(c);
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linear_to_srgb(double y) {
  y = clamp01(y);
  return y <= 0.0031308 ? 12.92 * y : 1.055 * std::pow(y, 1 / 2.4) - 0.055;
}

double relative_luminance(const Srgb& c) {
  return 0.2126 * srgb_to_linear(c.r) + 0.7152 * srgb_to_linear(c.g) + 0.0722 * srgb_to_linear(c.b);
}

// The linear segment avoids the infinite slope of the cube root at black.
double lightness_of_luminance(double y) {
  y = clamp01(y);
  const double f = y > kDelta * kDelta * kDelta ? std::cbrt(y) : y / (3.0 * kDelta * kDelta) + 4.0 / 29.0;
  return clamp01((116.0 * f - 16.0) / 100.0);
}

double luminance_of_lightness(double lightness) {
  const double f = (100.0 * clamp01(lightness) + 16.0) / 116.0;
  return clamp01(f > kDelta ? f * f * f : 3.0 * kDelta * kDelta * (f - 4.0 / 29.0));
}

std::optional<Srgb> parse_hex(const std::string& text) {
  const std::size_t start = !text.empty() && text[0] == '#' ? 1 : 0;
  if (text.size() != start + 6) return std::nullopt;
  double v[3];
  for (int i = 0; i < 3; ++i) {
    const int hi = hex_digit(text[start + 2 * i]), lo = hex_digit(text[start + 2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    v[i] = (16 * hi + lo) / 255.0;
  }
  return Srgb{v[0], v[1], v[2]};
}

std::string to_hex(const Srgb& c) {
  const auto byte = [](double v) { return static_cast<int>(std::lround(clamp01(v) * 255.0)); };
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return text;
}

}  // namespace hatch3d::colour
