// SPDX-License-Identifier: GPL-3.0-or-later
// thumbnail_sizes: the `thumbnails` setting's "WxH,WxH" read into sizes.
// thumbnail_blocks: PNG pictures as the header's comment blocks, PrusaSlicer's form, which hosts
// find by "; thumbnail begin WxH LEN" (LEN: the base64 text's length, without line breaks).
#include <array>
#include <cctype>
#include <cstddef>
#include <string>
#include <vector>

#include "core/error.h"
#include "internal/emit.h"

namespace hatch3d::gcode {

std::vector<std::array<int, 2>> thumbnail_sizes(const std::string& text) {
  std::vector<std::array<int, 2>> sizes;
  std::size_t at = 0;
  const auto refuse = [&](const std::string& why) {
    throw InputError("thumbnails", "'" + text + "': " + why + " (sizes WxH in pixels, separated by commas, e.g. 300x300,32x32)");
  };
  const auto skip_spaces = [&] {
    while (at < text.size() && (text[at] == ' ' || text[at] == '\t')) ++at;
  };
  const auto side = [&] {
    skip_spaces();
    long value = 0;
    std::size_t digits = 0;
    while (at < text.size() && std::isdigit(static_cast<unsigned char>(text[at])) && digits < 6) {
      value = 10 * value + (text[at++] - '0');
      ++digits;
    }
    if (digits == 0) refuse("a size needs a width and a height in whole pixels");
    if (value < 8 || value > 1024) refuse("each side must be 8 to 1024 pixels");
    skip_spaces();
    return static_cast<int>(value);
  };
  skip_spaces();
  if (at == text.size()) return sizes;
  for (;;) {
    const int w = side();
    if (at >= text.size() || (text[at] != 'x' && text[at] != 'X')) refuse("a size is WxH");
    ++at;
    const int h = side();
    sizes.push_back({w, h});
    if (at == text.size()) break;
    if (text[at] != ',') refuse("sizes are separated by commas");
    ++at;
  }
  if (sizes.size() > 8) refuse("at most 8 thumbnails");
  return sizes;
}

namespace detail {

namespace {

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = bytes.size() - i < 3 ? bytes.size() - i : 3;
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (n > 1) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (n > 2) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += n > 1 ? digits[(v >> 6) & 63] : '=';
    out += n > 2 ? digits[v & 63] : '=';
  }
  return out;
}

}  // namespace

std::string thumbnail_blocks(const std::vector<Thumbnail>& thumbnails) {
  std::string out;
  for (const Thumbnail& t : thumbnails) {
    const std::string text = base64(t.png);
    out += ";\n; thumbnail begin " + std::to_string(t.width) + "x" + std::to_string(t.height) + " " +
           std::to_string(text.size()) + "\n";
    for (std::size_t i = 0; i < text.size(); i += 78) out += "; " + text.substr(i, 78) + "\n";
    out += "; thumbnail end\n;\n";
  }
  return out;
}

}  // namespace detail
}  // namespace hatch3d::gcode
