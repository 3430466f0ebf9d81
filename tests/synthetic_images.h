// SPDX-License-Identifier: GPL-3.0-or-later
// TGA and BMP files written byte by byte from the formats' specifications (not by a library the
// decoders use), a sink that records what a decoder hands over, and a per-test folder to write
// them in: the texture tests' inputs.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "texture/internal/image_decoders.h"

namespace hatch3d::test {

// An image's values, row 0 at the top, channels as a decoder hands them over: grey; grey, alpha;
// R, G, B; R, G, B, A.
struct Raster {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<unsigned char> values;
  unsigned char at(int i, int j, int c) const { return values[(std::size_t(j) * width + i) * channels + c]; }
  unsigned char& at(int i, int j, int c) { return values[(std::size_t(j) * width + i) * channels + c]; }
};

// Values that differ between rows, columns and channels, with pairs of equal neighbours in every
// row (so that run-length encoding has runs as well as raw packets).
inline Raster pattern(int width, int height, int channels, unsigned seed = 0) {
  Raster r{width, height, channels, std::vector<unsigned char>(std::size_t(width) * height * channels)};
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      for (int c = 0; c < channels; ++c) r.at(i, j, c) = static_cast<unsigned char>((i / 2) * 53 + j * 97 + c * 31 + seed * 11 + 5);
  return r;
}

inline void put16(std::vector<unsigned char>& out, unsigned v) {
  out.push_back(static_cast<unsigned char>(v & 0xFF));
  out.push_back(static_cast<unsigned char>(v >> 8 & 0xFF));
}
inline void put32(std::vector<unsigned char>& out, std::uint32_t v) {
  put16(out, v & 0xFFFF);
  put16(out, v >> 16);
}

struct TgaOptions {
  bool rle = false;
  bool top_left = false;       // descriptor bit 5; else the first stored row is the bottom one
  bool right_to_left = false;  // descriptor bit 4
  int map_bits = 0;            // colour-mapped with 24 or 32-bit entries; 0: true colour or grey
  int index_bits = 8;          // colour-mapped: 8 or 16-bit indices
  int alpha_bits = -1;         // descriptor bits 0-3; -1: 8 when the pixels have alpha, else 0
  int id_length = 0;           // an image ID of this many bytes after the header
  bool footer = false;         // a TGA 2.0 footer (no extension area)
};

// A TGA of `r`: 1 channel is grey 8-bit, 2 grey + alpha 16-bit, 3 BGR 24-bit, 4 BGRA 32-bit;
// colour-mapped, the distinct pixels make the map (in order of first appearance).
inline std::vector<unsigned char> write_tga(const Raster& r, const TgaOptions& o) {
  const bool mapped = o.map_bits != 0;
  const int n = r.channels;
  // A pixel's stored bytes, as the file orders them (blue first).
  auto stored = [&](int i, int j) {
    std::vector<unsigned char> p;
    if (n <= 2) {
      for (int c = 0; c < n; ++c) p.push_back(r.at(i, j, c));
    } else {
      p = {r.at(i, j, 2), r.at(i, j, 1), r.at(i, j, 0)};
      if (n == 4) p.push_back(r.at(i, j, 3));
    }
    return p;
  };
  std::map<std::vector<unsigned char>, unsigned> index;
  std::vector<std::vector<unsigned char>> map;
  if (mapped) {
    if (n != o.map_bits / 8) throw std::invalid_argument("map entries must have the raster's channels");
    for (int j = 0; j < r.height; ++j)
      for (int i = 0; i < r.width; ++i)
        if (index.emplace(stored(i, j), unsigned(map.size())).second) map.push_back(stored(i, j));
    if (map.size() > (o.index_bits == 8 ? 256u : 65536u)) throw std::invalid_argument("too many colours");
  }
  const int bits = mapped ? o.index_bits : n * 8;
  const int alpha_bits = o.alpha_bits >= 0 ? o.alpha_bits : (n == 2 || n == 4 ? 8 : 0);
  std::vector<unsigned char> out{static_cast<unsigned char>(o.id_length), static_cast<unsigned char>(mapped ? 1 : 0),
                                 static_cast<unsigned char>((mapped ? 1 : n <= 2 ? 3 : 2) + (o.rle ? 8 : 0))};
  put16(out, 0);                                      // first colour-map entry
  put16(out, unsigned(map.size()));                   // colour-map length
  out.push_back(static_cast<unsigned char>(mapped ? o.map_bits : 0));
  put16(out, 0);                                      // x origin
  put16(out, 0);                                      // y origin
  put16(out, unsigned(r.width));
  put16(out, unsigned(r.height));
  out.push_back(static_cast<unsigned char>(bits));
  out.push_back(static_cast<unsigned char>(alpha_bits | (o.right_to_left ? 0x10 : 0) | (o.top_left ? 0x20 : 0)));
  for (int k = 0; k < o.id_length; ++k) out.push_back(static_cast<unsigned char>('a' + k % 26));
  for (const auto& entry : map) out.insert(out.end(), entry.begin(), entry.end());

  // The pixels in file order, each as its stored bytes (an index when colour-mapped).
  std::vector<std::vector<unsigned char>> pixels;
  for (int row = 0; row < r.height; ++row) {
    const int j = o.top_left ? row : r.height - 1 - row;
    for (int col = 0; col < r.width; ++col) {
      const int i = o.right_to_left ? r.width - 1 - col : col;
      if (!mapped) {
        pixels.push_back(stored(i, j));
      } else {
        std::vector<unsigned char> p;
        const unsigned k = index.at(stored(i, j));
        p.push_back(static_cast<unsigned char>(k & 0xFF));
        if (o.index_bits == 16) p.push_back(static_cast<unsigned char>(k >> 8));
        pixels.push_back(p);
      }
    }
  }
  if (!o.rle) {
    for (const auto& p : pixels) out.insert(out.end(), p.begin(), p.end());
  } else {
    // Runs of equal pixels (2 to 128) as run packets, the rest as raw packets of up to 128;
    // packets run on across rows, as the format allows.
    std::size_t k = 0;
    while (k < pixels.size()) {
      std::size_t run = 1;
      while (k + run < pixels.size() && run < 128 && pixels[k + run] == pixels[k]) ++run;
      if (run >= 2) {
        out.push_back(static_cast<unsigned char>(0x80 | (run - 1)));
        out.insert(out.end(), pixels[k].begin(), pixels[k].end());
        k += run;
        continue;
      }
      std::size_t raw = 1;
      while (k + raw < pixels.size() && raw < 128 &&
             (k + raw + 1 >= pixels.size() || pixels[k + raw + 1] != pixels[k + raw]))
        ++raw;
      out.push_back(static_cast<unsigned char>(raw - 1));
      for (std::size_t q = 0; q < raw; ++q) out.insert(out.end(), pixels[k + q].begin(), pixels[k + q].end());
      k += raw;
    }
  }
  if (o.footer) {
    put32(out, 0);  // no extension area
    put32(out, 0);  // no developer area
    const std::string signature = "TRUEVISION-XFILE.";
    out.insert(out.end(), signature.begin(), signature.end());
    out.push_back(0);
  }
  return out;
}

struct BmpOptions {
  int bits = 24;           // 1, 4, 8 (palette), 16 (5-5-5), 24, 32
  bool top_down = false;   // a negative height; else the first stored row is the bottom one
  int header_size = 40;    // 40 (Windows 3) or 124 (Windows 5, with masks: BGRA for 32-bit)
};

// A BMP of `r` (3 channels, or 4 for 32-bit; 16-bit keeps each value's top 5 bits). Palettes
// hold the distinct colours in order of first appearance.
inline std::vector<unsigned char> write_bmp(const Raster& r, const BmpOptions& o) {
  const int n = r.channels;
  std::map<std::vector<unsigned char>, unsigned> index;
  std::vector<std::vector<unsigned char>> palette;
  if (o.bits <= 8) {
    for (int j = 0; j < r.height; ++j)
      for (int i = 0; i < r.width; ++i) {
        std::vector<unsigned char> c{r.at(i, j, 0), r.at(i, j, 1), r.at(i, j, 2)};
        if (index.emplace(c, unsigned(palette.size())).second) palette.push_back(c);
      }
    if (palette.size() > (1u << o.bits)) throw std::invalid_argument("too many colours");
  }
  const std::size_t stride = (std::size_t(r.width) * o.bits + 31) / 32 * 4;
  const std::uint32_t offset = 14 + o.header_size + 4 * std::uint32_t(palette.size());
  std::vector<unsigned char> out{'B', 'M'};
  put32(out, offset + std::uint32_t(stride * r.height));
  put32(out, 0);
  put32(out, offset);
  put32(out, std::uint32_t(o.header_size));
  put32(out, std::uint32_t(r.width));
  put32(out, std::uint32_t(o.top_down ? -r.height : r.height));
  put16(out, 1);  // planes
  put16(out, unsigned(o.bits));
  const bool fields = o.header_size >= 108 && o.bits == 32;
  put32(out, fields ? 3 : 0);  // BI_BITFIELDS or BI_RGB
  put32(out, std::uint32_t(stride * r.height));
  put32(out, 2835);  // 72 dpi
  put32(out, 2835);
  put32(out, std::uint32_t(palette.size()));
  put32(out, 0);
  if (o.header_size >= 108) {
    put32(out, fields ? 0x00FF0000u : 0);
    put32(out, fields ? 0x0000FF00u : 0);
    put32(out, fields ? 0x000000FFu : 0);
    put32(out, fields ? 0xFF000000u : 0);
    put32(out, 0x73524742);  // 'sRGB'
    for (int k = 0; k < 12; ++k) put32(out, 0);
    if (o.header_size == 124)
      for (int k = 0; k < 4; ++k) put32(out, 0);
  }
  for (const auto& c : palette) out.insert(out.end(), {c[2], c[1], c[0], 0});
  for (int row = 0; row < r.height; ++row) {
    const int j = o.top_down ? row : r.height - 1 - row;
    std::vector<unsigned char> line(stride, 0);
    for (int i = 0; i < r.width; ++i) {
      if (o.bits <= 8) {
        const unsigned k = index.at({r.at(i, j, 0), r.at(i, j, 1), r.at(i, j, 2)});
        const std::size_t bit = std::size_t(i) * o.bits;
        line[bit / 8] |= static_cast<unsigned char>(k << (8 - o.bits - bit % 8));
      } else if (o.bits == 16) {
        const unsigned v = unsigned(r.at(i, j, 0) >> 3) << 10 | unsigned(r.at(i, j, 1) >> 3) << 5 | unsigned(r.at(i, j, 2) >> 3);
        line[2 * i] = static_cast<unsigned char>(v & 0xFF);
        line[2 * i + 1] = static_cast<unsigned char>(v >> 8);
      } else {
        unsigned char* p = line.data() + std::size_t(i) * (o.bits / 8);
        p[0] = r.at(i, j, 2);
        p[1] = r.at(i, j, 1);
        p[2] = r.at(i, j, 0);
        if (o.bits == 32) p[3] = n == 4 ? r.at(i, j, 3) : 0;
      }
    }
    out.insert(out.end(), line.begin(), line.end());
  }
  return out;
}

// What a decoder handed over: the header, and every value scaled back to 8 bits.
struct RecordingSink : texture::detail::ImageSink {
  texture::detail::ImageHeader head;
  std::vector<float> values;
  std::vector<int> rows;  // in the order they came
  void header(const texture::detail::ImageHeader& h) override {
    head = h;
    values.assign(std::size_t(h.width) * h.height * h.channels, -1.0f);
  }
  void row(int y, const float* v) override {
    rows.push_back(y);
    std::copy(v, v + std::size_t(head.width) * head.channels, values.begin() + std::size_t(y) * head.width * head.channels);
  }
  float at(int i, int j, int c) const { return values[(std::size_t(j) * head.width + i) * head.channels + c]; }
};

inline void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// A per-test temporary folder (named after the test), removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("hatch3d_test_" + std::string(info->test_suite_name()) + "_" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  // Writes `bytes` as file `name`; returns its path.
  std::string write(const std::string& name, const std::vector<unsigned char>& bytes) const {
    const std::string path = file(name);
    write_bytes(path, bytes);
    return path;
  }

 private:
  std::filesystem::path path_;
};

// A texture read from `path` (marked missing when there is no such file).
inline mesh::TextureRef file_texture(const std::string& path) {
  mesh::TextureRef t;
  t.name = std::filesystem::path(path).filename().string();
  t.path = path;
  t.exists = std::filesystem::exists(path);
  return t;
}

}  // namespace hatch3d::test
