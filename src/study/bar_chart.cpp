// SPDX-License-Identifier: GPL-3.0-or-later
// A raster bar chart of non-ok results by perturbation, stacked by result, with a legend and a
// 3 x 5 pixel font of our own (scaled), written with the render stage's PNG writer.
#include <algorithm>
#include <cctype>
#include <cmath>

#include "render/render.h"
#include "study/study.h"

namespace hatch3d::study {
namespace {

// Rows top to bottom, 3 bits each (bit 2 the left column).
struct Glyph {
  char c;
  std::uint8_t rows[5];
};
constexpr Glyph kFont[] = {
    {'A', {2, 5, 7, 5, 5}}, {'B', {6, 5, 6, 5, 6}}, {'C', {3, 4, 4, 4, 3}}, {'D', {6, 5, 5, 5, 6}},
    {'E', {7, 4, 6, 4, 7}}, {'F', {7, 4, 6, 4, 4}}, {'G', {3, 4, 5, 5, 3}}, {'H', {5, 5, 7, 5, 5}},
    {'I', {7, 2, 2, 2, 7}}, {'J', {1, 1, 1, 5, 2}}, {'K', {5, 5, 6, 5, 5}}, {'L', {4, 4, 4, 4, 7}},
    {'M', {5, 7, 7, 5, 5}}, {'N', {6, 5, 5, 5, 5}}, {'O', {2, 5, 5, 5, 2}}, {'P', {6, 5, 6, 4, 4}},
    {'Q', {2, 5, 5, 6, 3}}, {'R', {6, 5, 6, 5, 5}}, {'S', {3, 4, 2, 1, 6}}, {'T', {7, 2, 2, 2, 2}},
    {'U', {5, 5, 5, 5, 7}}, {'V', {5, 5, 5, 5, 2}}, {'W', {5, 5, 7, 7, 5}}, {'X', {5, 5, 2, 5, 5}},
    {'Y', {5, 5, 2, 2, 2}}, {'Z', {7, 1, 2, 4, 7}}, {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}},
    {'2', {6, 1, 2, 4, 7}}, {'3', {6, 1, 2, 1, 6}}, {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 6, 1, 6}},
    {'6', {3, 4, 7, 5, 7}}, {'7', {7, 1, 2, 2, 2}}, {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 6}},
    {'-', {0, 0, 7, 0, 0}}, {'/', {1, 1, 2, 4, 4}}, {'.', {0, 0, 0, 0, 2}}, {'(', {1, 2, 2, 2, 1}},
    {')', {4, 2, 2, 2, 4}},
};
constexpr int kScale = 2, kAdvance = 4 * kScale;

using Rgb = std::array<std::uint8_t, 3>;
// Colours of the non-ok results, diagnostic .. out-of-memory.
constexpr Rgb kColours[kResultCount] = {{0, 0, 0}, {150, 150, 150}, {230, 159, 0}, {213, 94, 0}, {0, 114, 178}, {204, 121, 167}};

struct Canvas {
  Picture p;
  void fill(int x0, int y0, int x1, int y1, const Rgb& c) {
    for (int y = std::max(0, y0); y < std::min(p.height, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(p.width, x1); ++x)
        for (int k = 0; k < 3; ++k) p.rgb[(std::size_t(y) * std::size_t(p.width) + std::size_t(x)) * 3 + std::size_t(k)] = c[std::size_t(k)];
  }
  void text(int x, int y, const std::string& s, const Rgb& c) {
    for (const char raw : s) {
      const char ch = static_cast<char>(std::toupper(static_cast<unsigned char>(raw)));
      for (const Glyph& g : kFont) {
        if (g.c != ch) continue;
        for (int row = 0; row < 5; ++row)
          for (int col = 0; col < 3; ++col)
            if (g.rows[row] & (4 >> col)) fill(x + col * kScale, y + row * kScale, x + (col + 1) * kScale, y + (row + 1) * kScale, c);
      }
      x += kAdvance;
    }
  }
};

int text_width(const std::string& s) { return static_cast<int>(s.size()) * kAdvance; }

}  // namespace

Picture bar_chart(const std::vector<CaseResult>& results) {
  std::array<std::array<std::size_t, kResultCount>, kPerturbationCount> counts{};
  std::array<bool, kPerturbationCount> present{};
  for (const auto& r : results) {
    ++counts[static_cast<std::size_t>(r.c.perturbation)][static_cast<std::size_t>(r.result)];
    present[static_cast<std::size_t>(r.c.perturbation)] = true;
  }
  std::vector<std::size_t> shown;
  std::size_t highest = 0;
  for (std::size_t p = 0; p < kPerturbationCount; ++p) {
    if (!present[p]) continue;
    shown.push_back(p);
    std::size_t failures = 0;
    for (std::size_t r = 1; r < kResultCount; ++r) failures += counts[p][r];
    highest = std::max(highest, failures);
  }
  const int slot = 140, left = 70, right = 190, top = 50, plot_h = 300, bottom = 40;
  Canvas c;
  c.p.width = left + slot * std::max<int>(1, static_cast<int>(shown.size())) + right;
  c.p.height = top + plot_h + bottom;
  c.p.rgb.assign(std::size_t(c.p.width) * std::size_t(c.p.height) * 3, 255);
  const Rgb ink{0, 0, 0}, grid{220, 220, 220};
  c.text(left, 15, "non-ok results by perturbation (" + std::to_string(results.size()) + " cases)", ink);
  // A scale with about five steps of 1, 2 or 5 times a power of ten.
  const double top_value = std::max<double>(1, double(highest));
  const double raw_step = top_value / 5, power = std::pow(10.0, std::floor(std::log10(raw_step)));
  double step = power;
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw_step) {
      step = std::max(1.0, m * power);
      break;
    }
  const double axis_max = std::ceil(top_value / step) * step;
  const int y0 = top + plot_h;
  auto y_of = [&](double v) { return y0 - static_cast<int>(std::lround(v / axis_max * plot_h)); };
  for (double v = 0; v <= axis_max + 0.5 * step; v += step) {
    c.fill(left, y_of(v), c.p.width - right, y_of(v) + 1, grid);
    const std::string label = std::to_string(static_cast<long long>(std::llround(v)));
    c.text(left - 8 - text_width(label), y_of(v) - 5, label, ink);
  }
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const std::size_t p = shown[i];
    const int x = left + slot * static_cast<int>(i), bar_x0 = x + 30, bar_x1 = x + slot - 30;
    double base = 0;
    for (std::size_t r = 1; r < kResultCount; ++r) {
      if (counts[p][r] == 0) continue;
      c.fill(bar_x0, y_of(base + double(counts[p][r])), bar_x1, y_of(base), kColours[r]);
      base += double(counts[p][r]);
    }
    const std::string total = std::to_string(static_cast<long long>(base));
    c.text((bar_x0 + bar_x1 - text_width(total)) / 2, y_of(base) - 14, total, ink);
    const std::string name = to_string(static_cast<Perturbation>(p));
    c.text(x + (slot - text_width(name)) / 2, y0 + 12, name, ink);
  }
  c.fill(left, top, left + 1, y0 + 1, ink);
  c.fill(left, y0, c.p.width - right, y0 + 1, ink);
  int ly = top;
  for (std::size_t r = 1; r < kResultCount; ++r) {
    c.fill(c.p.width - right + 20, ly, c.p.width - right + 34, ly + 10, kColours[r]);
    c.text(c.p.width - right + 40, ly, to_string(static_cast<Result>(r)), ink);
    ly += 20;
  }
  return c.p;
}

void write_bar_chart(const std::vector<CaseResult>& results, const std::string& path) {
  const Picture p = bar_chart(results);
  render::Image image;
  image.width = p.width;
  image.height = p.height;
  image.channels = 3;
  image.pixels = p.rgb;
  render::write_png(path, image);
}

}  // namespace hatch3d::study
