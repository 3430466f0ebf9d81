// SPDX-License-Identifier: GPL-3.0-or-later
// Thumbnails as hosts read them: `thumbnails = 300x300,32x32` puts one "; thumbnail begin WxH LEN"
// block per size into the header (after Griffin's header, which the printer reads first), each
// LEN base64 characters in "; " lines of at most 80 characters; decoded here with libpng's
// reader (not the project's writer), each is a PNG of its size that shows the part: transparent
// corners, an opaque part centred and as large as fits, both filaments' colours; the small one is
// the large one averaged. Bad sizes are one line, exit 2, no file; the generic profile has none.
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

struct Block {
  int width = 0, height = 0;
  std::size_t declared = 0;
  std::string base64;
  std::size_t first_line = 0;  // of "; thumbnail begin"
  bool lines_ok = true;        // every data line "; " and at most 80 characters
};

std::vector<Block> blocks_of(const std::string& gcode) {
  std::vector<Block> out;
  std::istringstream in(gcode);
  std::size_t number = 0;
  Block* open = nullptr;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.rfind("; thumbnail begin ", 0) == 0) {
      out.emplace_back();
      open = &out.back();
      open->first_line = number;
      std::istringstream words(line.substr(18));
      std::string size;
      words >> size >> open->declared;
      open->width = std::atoi(size.c_str());
      open->height = std::atoi(size.c_str() + size.find('x') + 1);
    } else if (line == "; thumbnail end") {
      open = nullptr;
    } else if (open) {
      open->lines_ok = open->lines_ok && line.rfind("; ", 0) == 0 && line.size() <= 80;
      open->base64 += line.substr(std::min<std::size_t>(2, line.size()));
    }
  }
  return out;
}

std::string decode_base64(const std::string& text) {
  std::string out;
  unsigned bits = 0;
  int have = 0;
  for (const char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    if (c >= '0' && c <= '9') v = c - '0' + 52;
    if (c == '+') v = 62;
    if (c == '/') v = 63;
    if (c == '=') break;
    if (v < 0) return {};  // not base64
    bits = (bits << 6) | static_cast<unsigned>(v);
    have += 6;
    if (have >= 8) {
      have -= 8;
      out += static_cast<char>((bits >> have) & 0xff);
    }
  }
  return out;
}

struct Rgba {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
  const std::uint8_t* at(int x, int y) const { return &pixels[4 * (static_cast<std::size_t>(y) * width + x)]; }
};

Rgba decode_png(const std::string& bytes) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Rgba out;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) return out;
  image.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) return out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.pixels = std::move(pixels);
  return out;
}

double linear(std::uint8_t c) {
  const double v = c / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

std::string slice_can(const std::string& dir, const std::string& more) {
  const std::string gcode = dir + "/can.gcode";
  const test::CliRun r = test::run_cli("slice -q " + test::quoted(test::project_data("samples/can/can.obj")) +
                                       " --set layer_height=0.2 " + more + " -o " + test::quoted(gcode));
  EXPECT_EQ(r.code, 0) << r.err;
  return test::slurp(gcode);
}

class Thumbnails : public ::testing::TestWithParam<std::string> {};

TEST_P(Thumbnails, EachSizeIsAPngOfThePartInTheHeaderAsHostsReadIt) {
  const std::string flavour = GetParam();
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string gcode = slice_can(dir, "--set gcode_flavour=" + flavour + " --set thumbnails=300x300,32x32");
  const std::vector<Block> blocks = blocks_of(gcode);
  ASSERT_EQ(blocks.size(), 2u);
  // In the header: before the first move, and for Griffin after its header, which must come first.
  const std::size_t first_move = gcode.find("\nG1 ");
  ASSERT_NE(first_move, std::string::npos);
  const std::size_t first_move_line = static_cast<std::size_t>(std::count(gcode.begin(), gcode.begin() + first_move, '\n')) + 2;
  if (flavour == "griffin") {
    EXPECT_EQ(gcode.rfind(";START_OF_HEADER", 0), 0u);
    const std::size_t end = gcode.find(";END_OF_HEADER");
    ASSERT_NE(end, std::string::npos);
    const std::size_t end_line = static_cast<std::size_t>(std::count(gcode.begin(), gcode.begin() + end, '\n')) + 1;
    EXPECT_GT(blocks[0].first_line, end_line);
  }
  Rgba pictures[2];
  for (std::size_t k = 0; k < 2; ++k) {
    const Block& b = blocks[k];
    SCOPED_TRACE(std::to_string(b.width) + "x" + std::to_string(b.height));
    EXPECT_LT(b.first_line, first_move_line);
    EXPECT_TRUE(b.lines_ok);
    EXPECT_EQ(b.base64.size(), b.declared) << "LEN is the base64 text's length";
    pictures[k] = decode_png(decode_base64(b.base64));
    const Rgba& p = pictures[k];
    ASSERT_EQ(p.width, b.width) << "not a PNG of the size it says";
    ASSERT_EQ(p.height, b.height);
    // Transparent around the part, opaque in the middle.
    for (const auto& [x, y] : {std::array<int, 2>{0, 0}, {p.width - 1, 0}, {0, p.height - 1}, {p.width - 1, p.height - 1}})
      EXPECT_EQ(p.at(x, y)[3], 0) << "corner " << x << "," << y;
    EXPECT_EQ(p.at(p.width / 2, p.height / 2)[3], 255);
    // The part's silhouette: centred, and filling the height (a can is taller than wide from iso).
    int x0 = p.width, x1 = -1, y0 = p.height, y1 = -1;
    std::size_t opaque = 0;
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x)
        if (p.at(x, y)[3] > 127) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y), ++opaque;
    EXPECT_GE(y1 - y0 + 1, p.height * 9 / 10);
    EXPECT_NEAR(0.5 * (x0 + x1), 0.5 * (p.width - 1), 0.05 * p.width);
    EXPECT_GT(opaque, static_cast<std::size_t>(0.3 * p.width * p.height));
    EXPECT_LT(opaque, static_cast<std::size_t>(0.9 * p.width * p.height));
  }
  // Both filaments show on the large one: pixels near the dark (#333333) and the light (#f0f0eb).
  std::size_t dark = 0, light = 0;
  const Rgba& big = pictures[0];
  for (int y = 0; y < big.height; ++y) {
    for (int x = 0; x < big.width; ++x) {
      const std::uint8_t* c = big.at(x, y);
      if (c[3] < 255) continue;
      dark += c[0] < 0x50 ? 1 : 0;
      light += c[0] > 0xc0 ? 1 : 0;
    }
  }
  EXPECT_GT(dark, 1000u);
  EXPECT_GT(light, 1000u);
  // The small one is the large one's light averaged: the same mean colour of the part.
  const auto mean = [](const Rgba& p) {
    double sum = 0, weight = 0;
    for (std::size_t i = 0; i < p.pixels.size(); i += 4) {
      const double a = p.pixels[i + 3] / 255.0;
      sum += a * linear(p.pixels[i + 1]);
      weight += a;
    }
    return sum / weight;
  };
  EXPECT_NEAR(mean(pictures[1]), mean(pictures[0]), 0.02);
}

INSTANTIATE_TEST_SUITE_P(Flavours, Thumbnails, ::testing::Values("marlin", "klipper", "reprapfirmware", "griffin"),
                         [](const auto& info) { return info.param; });

TEST(Thumbnails, NoneByDefaultAndBadSizesAreRefused) {
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  EXPECT_EQ(slice_can(dir, "").find("thumbnail begin"), std::string::npos);
  for (const char* bad : {"300", "300x", "0x0", "2000x2000", "300x300;32x32", "axb"}) {
    SCOPED_TRACE(bad);
    const std::string out = dir + "/bad.gcode";
    const test::CliRun r = test::run_cli("slice -q " + test::quoted(test::project_data("samples/can/can.obj")) + " --set 'thumbnails=" +
                                         bad + "' -o " + test::quoted(out));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind("error: thumbnails: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
}  // namespace hatch3d
