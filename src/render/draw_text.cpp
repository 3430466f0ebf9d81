// SPDX-License-Identifier: GPL-3.0-or-later
// Input: an RGB image, a place, a text. Output: the text drawn in, in a 3 x 5 pixel font of our
// own (scaled): labels for the comparison picture and the study's chart, with no font library.
#include <algorithm>
#include <cctype>
#include <string>

#include "render/render.h"

namespace hatch3d::render {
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
    {')', {4, 2, 2, 2, 4}}, {',', {0, 0, 0, 2, 4}}, {':', {0, 2, 0, 2, 0}}, {'+', {0, 2, 7, 2, 0}},
    {'*', {5, 2, 5, 0, 0}}, {'=', {0, 7, 0, 7, 0}}, {'%', {5, 1, 2, 4, 5}},
};

}  // namespace

int text_width(const std::string& text, int scale) {
  // 4 font pixels per character, the last one's gap not counted.
  return text.empty() ? 0 : (4 * static_cast<int>(text.size()) - 1) * scale;
}

void fill_rect(Image& image, int x0, int y0, int x1, int y1, const std::array<std::uint8_t, 3>& rgb) {
  if (image.channels != 3) return;
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) {
      const std::size_t at = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) * 3;
      std::copy(rgb.begin(), rgb.end(), image.pixels.begin() + static_cast<long>(at));
    }
  }
}

void draw_text(Image& image, int x, int y, const std::string& text, int scale, const std::array<std::uint8_t, 3>& rgb) {
  for (const char raw : text) {
    const char ch = static_cast<char>(std::toupper(static_cast<unsigned char>(raw)));
    for (const Glyph& g : kFont) {
      if (g.c != ch) continue;
      for (int row = 0; row < 5; ++row)
        for (int col = 0; col < 3; ++col)
          if (g.rows[row] & (4 >> col))
            fill_rect(image, x + col * scale, y + row * scale, x + (col + 1) * scale, y + (row + 1) * scale, rgb);
    }
    x += 4 * scale;
  }
}

}  // namespace hatch3d::render
