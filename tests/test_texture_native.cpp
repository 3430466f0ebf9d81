// SPDX-License-Identifier: GPL-3.0-or-later
// TGA and BMP textures without OpenImageIO: decoded values against the values the test wrote,
// bad files as one-line errors, and the OpenImageIO plugin never loaded for them. This executable
// does not link OpenImageIO (test_texture compares the same files with it), so /proc/self/maps
// shows whether the plugin was loaded; only the last test loads it, on purpose, at its end.
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "synthetic_images.h"
#include "test_paths.h"
#include "texture/internal/image_decoders.h"
#include "texture/texture.h"

namespace fs = std::filesystem;
using hatch3d::InputError;
using hatch3d::mesh::TextureRef;
using hatch3d::test::BmpOptions;
using hatch3d::test::file_texture;
using hatch3d::test::pattern;
using hatch3d::test::Raster;
using hatch3d::test::RecordingSink;
using hatch3d::test::TempDir;
using hatch3d::test::TgaOptions;
using hatch3d::test::write_bmp;
using hatch3d::test::write_tga;
namespace detail = hatch3d::texture::detail;

namespace {

TextureRef embedded_texture(const std::string& name, const std::vector<unsigned char>& bytes, const std::string& hint) {
  TextureRef t;
  t.name = name;
  t.bytes = bytes;
  t.format_hint = hint;
  t.exists = true;
  return t;
}

// Decodes as the texture stage does (decode_image picks the decoder).
RecordingSink decode(const TextureRef& texture) {
  RecordingSink sink;
  detail::decode_image(texture, sink);
  return sink;
}

// Every value the decoder handed over is the written 8-bit value / 255, as OpenImageIO makes it
// (times the float nearest 1/255, bit for bit), rows from the top, in order.
void expect_values(const RecordingSink& got, const Raster& want, const std::string& what) {
  ASSERT_EQ(got.head.width, want.width) << what;
  ASSERT_EQ(got.head.height, want.height) << what;
  ASSERT_EQ(got.head.channels, want.channels) << what;
  EXPECT_FALSE(got.head.linear) << what;
  ASSERT_EQ(got.rows.size(), std::size_t(want.height)) << what;
  for (int j = 0; j < want.height; ++j) EXPECT_EQ(got.rows[j], j) << what;
  std::size_t differ = 0;
  for (int j = 0; j < want.height; ++j)
    for (int i = 0; i < want.width; ++i)
      for (int c = 0; c < want.channels; ++c) {
        if (got.at(i, j, c) != want.at(i, j, c) * (1.0f / 255.0f)) {
          if (differ++ < 3) ADD_FAILURE() << what << ": (" << i << ", " << j << ") channel " << c << " is " << got.at(i, j, c) * 255.0f << ", written " << int(want.at(i, j, c));
        }
      }
  EXPECT_EQ(differ, 0u) << what;
}

bool oiio_plugin_loaded() {
  std::ifstream maps("/proc/self/maps");
  const std::string text((std::istreambuf_iterator<char>(maps)), std::istreambuf_iterator<char>());
  EXPECT_FALSE(text.empty());
  return text.find("hatch3d_oiio.so") != std::string::npos || text.find("libOpenImageIO") != std::string::npos;
}

// Expects load_tone_image to refuse `texture` with one line that names it and says why.
void expect_unreadable(const TextureRef& texture, const std::string& reason_part = "") {
  try {
    hatch3d::texture::load_tone_image(texture, hatch3d::texture::ToneSource::lightness);
    ADD_FAILURE() << "no exception for " << texture.name;
  } catch (const InputError& e) {
    EXPECT_EQ(e.reason().rfind("cannot read image: ", 0), 0u) << e.reason();
    EXPECT_EQ(e.reason().find('\n'), std::string::npos) << e.reason();
    EXPECT_NE(e.reason().find(reason_part), std::string::npos) << texture.name << ": " << e.reason();
  }
}

// A palette image's raster: `colours` distinct RGB colours (not grey) spread over the pixels.
Raster palette_pattern(int width, int height, int colours) {
  Raster r{width, height, 3, std::vector<unsigned char>(std::size_t(width) * height * 3)};
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const int k = (i + 3 * j) % colours;
      r.at(i, j, 0) = static_cast<unsigned char>(k * 41 + 3);
      r.at(i, j, 1) = static_cast<unsigned char>(250 - k * 13);
      r.at(i, j, 2) = static_cast<unsigned char>(k * 97 + 60);
    }
  return r;
}

}  // namespace

TEST(NativeTga, EveryLayoutDecodesToTheValuesWritten) {
  TempDir dir;
  const int w = 7, h = 5;  // odd: a mirrored row has a middle pixel
  int files = 0;
  for (const bool rle : {false, true})
    for (const bool top_left : {false, true})
      for (const bool right_to_left : {false, true}) {
        const std::string tag = std::string(rle ? "rle" : "raw") + (top_left ? "_tl" : "_bl") + (right_to_left ? "_rl" : "");
        // True colour and grey: 32-bit BGRA, 24-bit BGR, 8-bit grey, 16-bit grey + alpha.
        for (const int channels : {1, 2, 3, 4}) {
          const Raster r = pattern(w, h, channels, unsigned(channels));
          TgaOptions o;
          o.rle = rle;
          o.top_left = top_left;
          o.right_to_left = right_to_left;
          const std::string name = "c" + std::to_string(channels) + "_" + tag + ".tga";
          expect_values(decode(file_texture(dir.write(name, write_tga(r, o)))), r, name);
          ++files;
        }
        // Colour-mapped: 24 and 32-bit entries, 8 and 16-bit indices.
        for (const int map_bits : {24, 32})
          for (const int index_bits : {8, 16}) {
            const Raster r = pattern(w, h, map_bits / 8, 2);
            TgaOptions o;
            o.rle = rle;
            o.top_left = top_left;
            o.right_to_left = right_to_left;
            o.map_bits = map_bits;
            o.index_bits = index_bits;
            const std::string name = "map" + std::to_string(map_bits) + "_i" + std::to_string(index_bits) + "_" + tag + ".tga";
            expect_values(decode(file_texture(dir.write(name, write_tga(r, o)))), r, name);
            ++files;
          }
      }
  EXPECT_EQ(files, 64);
}

TEST(NativeTga, HeaderVariantsAndEmbeddedBytes) {
  TempDir dir;
  const Raster rgba = pattern(6, 4, 4, 9);
  // An image ID before the pixels, a TGA 2.0 footer after them, an upper-case extension.
  TgaOptions o;
  o.id_length = 11;
  o.footer = true;
  const std::vector<unsigned char> bytes = write_tga(rgba, o);
  expect_values(decode(file_texture(dir.write("ID.TGA", bytes))), rgba, "id and footer");
  // 32-bit with no attribute bits in the descriptor (the shared holy grail's layout): the fourth
  // byte is still handed over as stored.
  o.alpha_bits = 0;
  expect_values(decode(file_texture(dir.write("noattr.tga", write_tga(rgba, o)))), rgba, "32-bit, 0 attribute bits");
  // So is 16-bit grey's second byte, and a 32-bit colour map's fourth.
  const Raster grey_alpha = pattern(6, 4, 2, 4);
  TgaOptions plain;
  plain.alpha_bits = 0;
  expect_values(decode(file_texture(dir.write("grey16.tga", write_tga(grey_alpha, plain)))), grey_alpha, "16-bit grey, 0 attribute bits");
  plain.map_bits = 32;
  expect_values(decode(file_texture(dir.write("map32.tga", write_tga(rgba, plain)))), rgba, "32-bit map, 0 attribute bits");
  // Run-length packets that run on across rows (a flat 300-pixel-wide image: 128-pixel runs).
  Raster flat{300, 3, 3, std::vector<unsigned char>(300 * 3 * 3)};
  for (std::size_t k = 0; k < flat.values.size(); ++k) flat.values[k] = static_cast<unsigned char>(k % 3 == 0 ? 200 : 17);
  flat.at(299, 1, 1) = 99;  // one odd pixel at a row's end
  TgaOptions rle;
  rle.rle = true;
  const std::vector<unsigned char> flat_rle = write_tga(flat, rle);
  EXPECT_LT(flat_rle.size(), 100u);
  expect_values(decode(file_texture(dir.write("flat.tga", flat_rle))), flat, "runs across rows");
  // Embedded bytes named by their hint ("tga", as assimp gives it), as the file reads.
  expect_values(decode(embedded_texture("embedded", bytes, "tga")), rgba, "embedded, hint tga");
  expect_values(decode(embedded_texture("embedded", bytes, ".TGA")), rgba, "embedded, hint .TGA");
}

TEST(NativeBmp, EveryLayoutDecodesToTheValuesWritten) {
  TempDir dir;
  const int w = 7, h = 5;  // 7 pixels: every depth's rows need padding to 4 bytes
  int files = 0;
  for (const int header_size : {40, 124})
    for (const bool top_down : {false, true}) {
      const std::string tag = "v" + std::to_string(header_size) + (top_down ? "_td" : "_bu");
      BmpOptions o;
      o.header_size = header_size;
      o.top_down = top_down;
      // 24-bit; 32-bit with alpha (BI_RGB under Windows 3, BGRA bit fields under Windows 5).
      o.bits = 24;
      const Raster rgb = pattern(w, h, 3, 1);
      expect_values(decode(file_texture(dir.write("b24_" + tag + ".bmp", write_bmp(rgb, o)))), rgb, "24-bit " + tag);
      o.bits = 32;
      const Raster rgba = pattern(w, h, 4, 3);
      expect_values(decode(file_texture(dir.write("b32_" + tag + ".bmp", write_bmp(rgba, o)))), rgba, "32-bit " + tag);
      // 32-bit whose fourth byte is 0 everywhere: opaque in BI_RGB (Windows 3 calls that byte
      // reserved); transparent where an alpha mask says it is alpha (Windows 5 bit fields).
      Raster zero = rgba;
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) zero.at(i, j, 3) = 0;
      const std::vector<unsigned char> zero_alpha = write_bmp(zero, o);
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) zero.at(i, j, 3) = header_size == 40 ? 255 : 0;
      expect_values(decode(file_texture(dir.write("b32z_" + tag + ".bmp", zero_alpha))), zero, "32-bit, alpha 0 " + tag);
      // Palettes of 1, 4 and 8 bits, handed over as RGB.
      for (const int bits : {1, 4, 8}) {
        o.bits = bits;
        const Raster r = palette_pattern(w, h, bits == 1 ? 2 : bits == 4 ? 11 : 35);
        expect_values(decode(file_texture(dir.write("p" + std::to_string(bits) + "_" + tag + ".bmp", write_bmp(r, o)))), r,
                      std::to_string(bits) + "-bit palette " + tag);
      }
      // 16-bit 5-5-5: each 5-bit value widened by repeating its top bits (31 -> 255, 30 -> 247).
      o.bits = 16;
      Raster wide = pattern(w, h, 3, 5);
      for (auto& v : wide.values) v = static_cast<unsigned char>((v & 0xF8) | (v >> 5));
      expect_values(decode(file_texture(dir.write("b16_" + tag + ".bmp", write_bmp(wide, o)))), wide, "16-bit " + tag);
      files += 7;
    }
  EXPECT_EQ(files, 28);
  // BMP has a magic number: embedded bytes need no hint, and a misnamed file reads too.
  const Raster rgb = pattern(w, h, 3, 8);
  const std::vector<unsigned char> bytes = write_bmp(rgb, {});
  expect_values(decode(embedded_texture("embedded bmp", bytes, "")), rgb, "embedded bmp");
  expect_values(decode(file_texture(dir.write("misnamed.tga", bytes))), rgb, "bmp named .tga");
}

TEST(NativeDecoders, WhatTheyDoNotReadIsLeftAlone) {
  const Raster rgb = pattern(4, 3, 3);
  const std::vector<unsigned char> tga = write_tga(rgb, {});
  auto untouched = [](const RecordingSink& sink) { return sink.head.width == 0 && sink.rows.empty(); };
  const detail::ImageBytes tga_bytes{tga.data(), tga.size()};
  RecordingSink sink;
  // TGA only by its name.
  EXPECT_FALSE(detail::decode_tga(tga_bytes, "texture.png", sink));
  EXPECT_FALSE(detail::decode_tga(tga_bytes, "tga", sink));
  EXPECT_TRUE(untouched(sink));
  // Headers that fail the strict check, or variants stb_image reads otherwise than OpenImageIO.
  auto tga_with = [&](std::size_t at, unsigned char value) {
    std::vector<unsigned char> b = tga;
    b[at] = value;
    return b;
  };
  for (const auto& [what, bytes] : std::vector<std::pair<std::string, std::vector<unsigned char>>>{
           {"colour-map type 2", tga_with(1, 2)},
           {"image type 0 (no data)", tga_with(2, 0)},
           {"image type 4", tga_with(2, 4)},
           {"colour-mapped without a map", tga_with(2, 1)},
           {"true colour with a map", tga_with(1, 1)},
           {"zero width", tga_with(12, 0)},
           {"15-bit colour", tga_with(16, 15)},
           {"16-bit colour", tga_with(16, 16)},
           {"12-bit", tga_with(16, 12)},
       }) {
    RecordingSink s;
    EXPECT_FALSE(detail::decode_tga({bytes.data(), bytes.size()}, "x.tga", s)) << what;
    EXPECT_TRUE(untouched(s)) << what;
  }
  TgaOptions mapped;
  mapped.map_bits = 24;
  std::vector<unsigned char> offset_map = write_tga(rgb, mapped);
  offset_map[3] = 1;  // first colour-map entry index 1
  EXPECT_FALSE(detail::decode_tga({offset_map.data(), offset_map.size()}, "x.tga", sink));
  EXPECT_TRUE(untouched(sink));

  // BMP: not "BM", RLE, a header size stb_image does not read right, a gap before the pixels.
  std::vector<unsigned char> bmp = write_bmp(rgb, {});
  auto bmp_with = [&](std::size_t at, std::vector<unsigned char> value) {
    std::vector<unsigned char> b = bmp;
    std::copy(value.begin(), value.end(), b.begin() + static_cast<std::ptrdiff_t>(at));
    return b;
  };
  for (const auto& [what, bytes] : std::vector<std::pair<std::string, std::vector<unsigned char>>>{
           {"not BM", bmp_with(0, {'B', 'A'})},
           {"RLE8", bmp_with(30, {1})},
           {"RLE4", bmp_with(30, {2})},
           {"JPEG", bmp_with(30, {4})},
           {"56-byte header", bmp_with(14, {56})},
           {"64-byte header", bmp_with(14, {64})},
           {"gap before the pixels", bmp_with(10, {58})},
       }) {
    RecordingSink s;
    EXPECT_FALSE(detail::decode_bmp({bytes.data(), bytes.size()}, s)) << what;
    EXPECT_TRUE(untouched(s)) << what;
  }
  EXPECT_FALSE(detail::decode_bmp(tga_bytes, sink));
  EXPECT_TRUE(untouched(sink));
}

TEST(NativeDecoders, TruncatedCorruptAndLyingFilesAreOneLineErrors) {
  TempDir dir;
  const Raster rgba = pattern(16, 16, 4);
  auto cut = [](std::vector<unsigned char> bytes, std::size_t size) {
    bytes.resize(size);
    return bytes;
  };
  TgaOptions rle;
  rle.rle = true;
  TgaOptions mapped;
  mapped.map_bits = 32;
  const std::vector<unsigned char> tga = write_tga(rgba, {}), tga_rle = write_tga(rgba, rle), tga_map = write_tga(rgba, mapped);
  const std::vector<unsigned char> bmp = write_bmp(rgba, {32, false, 40});
  const std::vector<unsigned char> bmp8 = write_bmp(palette_pattern(16, 16, 20), {8, false, 40});
  expect_unreadable(file_texture(dir.write("cut.tga", cut(tga, tga.size() / 2))), "truncated");
  expect_unreadable(file_texture(dir.write("cut_last_byte.tga", cut(tga, tga.size() - 1))), "truncated");
  expect_unreadable(file_texture(dir.write("cut_rle.tga", cut(tga_rle, tga_rle.size() * 2 / 3))), "truncated");
  expect_unreadable(file_texture(dir.write("cut_map.tga", cut(tga_map, 18 + 10))), "truncated");
  expect_unreadable(embedded_texture("cut embedded tga", cut(tga, 100), "tga"), "truncated");
  expect_unreadable(file_texture(dir.write("cut.bmp", cut(bmp, bmp.size() - 1))), "truncated");
  expect_unreadable(file_texture(dir.write("cut_header.bmp", cut(bmp, 30))), "truncated");
  expect_unreadable(embedded_texture("cut embedded bmp", cut(bmp8, 14 + 40 + 30), ""), "");
  // An 8-bit index beyond the 20-entry palette.
  std::vector<unsigned char> bad_index = bmp8;
  bad_index[14 + 40 + 20 * 4 + 5] = 200;
  expect_unreadable(file_texture(dir.write("index.bmp", bad_index)), "palette");
  // A BMP of 0 x 5, and 17 bits per pixel.
  std::vector<unsigned char> zero = bmp;
  zero[18] = zero[19] = zero[20] = zero[21] = 0;
  expect_unreadable(file_texture(dir.write("zero.bmp", zero)), "size");
  std::vector<unsigned char> odd_depth = bmp;
  odd_depth[28] = 17;
  expect_unreadable(file_texture(dir.write("depth.bmp", odd_depth)), "bits per pixel");

  // Headers that claim far more pixels than the file holds allocate nothing for them.
  std::vector<unsigned char> liar = cut(tga, 18 + 400);
  liar[12] = liar[13] = liar[14] = liar[15] = 0xEA;  // 60138 x 60138
  expect_unreadable(file_texture(dir.write("liar.tga", liar)), "truncated");
  std::vector<unsigned char> bmp_liar = cut(bmp, 54 + 400);
  bmp_liar[18] = bmp_liar[22] = 0x00;
  bmp_liar[19] = bmp_liar[23] = 0x00;
  bmp_liar[20] = bmp_liar[24] = 0x01;  // 65536 x 65536
  expect_unreadable(file_texture(dir.write("liar.bmp", bmp_liar)), "truncated");
  // 12000 x 12000 grey as runs of 128 (2.2 MB): the pixels are all there, but more than the 134
  // megapixels a texture may have, refused (by check_header, through the sink) before stb decodes.
  std::vector<unsigned char> big{0, 0, 11, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xE0, 0x2E, 0xE0, 0x2E, 8, 0x20};
  for (std::size_t n = 0; n < std::size_t(12000) * 12000 / 128; ++n) big.insert(big.end(), {0xFF, 0x80});
  expect_unreadable(file_texture(dir.write("big.tga", big)), "megapixels");
  EXPECT_FALSE(oiio_plugin_loaded());
}

// Every truncation and thousands of corrupted bytes of small TGAs and BMPs: each decoder reads the
// file, says it is not its own, or throws ImageError; nothing else (run under ASan and UBSan by
// scripts/test-sanitizers). The decoders are called directly, so nothing reaches OpenImageIO.
TEST(NativeDecoders, CorruptedBytesGiveAnErrorOrAnImageNeverACrash) {
  TgaOptions rle, mapped, mapped_rle;
  rle.rle = true;
  mapped.map_bits = 24;
  mapped_rle = mapped;
  mapped_rle.rle = true;
  mapped_rle.top_left = true;
  mapped_rle.map_bits = 32;
  const Raster rgb = pattern(6, 5, 3), rgba = pattern(6, 5, 4, 1);
  const std::vector<std::vector<unsigned char>> files{
      write_tga(rgba, {}), write_tga(rgb, rle), write_tga(rgb, mapped), write_tga(rgba, mapped_rle),
      write_bmp(rgb, {}), write_bmp(rgba, {32, true, 124}), write_bmp(palette_pattern(6, 5, 7), {4, false, 40}),
      write_bmp(palette_pattern(6, 5, 30), {8, true, 40})};
  // A sink that checks the header as the texture stage's do.
  struct CheckingSink : RecordingSink {
    void header(const detail::ImageHeader& h) override {
      detail::check_header(h, "a texture");
      RecordingSink::header(h);
    }
  };
  std::size_t decoded = 0, refused = 0, errors = 0;
  auto attempt = [&](const std::vector<unsigned char>& bytes, bool tga) {
    CheckingSink sink;
    try {
      const detail::ImageBytes b{bytes.data(), bytes.size()};
      const bool read = tga ? detail::decode_tga(b, "x.tga", sink) : detail::decode_bmp(b, sink);
      if (read) {
        ++decoded;
        EXPECT_EQ(sink.rows.size(), std::size_t(sink.head.height));
      } else {
        ++refused;
        EXPECT_TRUE(sink.rows.empty());
      }
    } catch (const detail::ImageError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  };
  unsigned state = 12345;
  auto next = [&state] { return state = state * 1103515245u + 12345u, state >> 8; };
  for (std::size_t f = 0; f < files.size(); ++f) {
    const bool tga = f < 4;
    for (std::size_t n = 0; n < files[f].size(); ++n) attempt({files[f].begin(), files[f].begin() + std::ptrdiff_t(n)}, tga);
    for (int k = 0; k < 500; ++k) {
      std::vector<unsigned char> bytes = files[f];
      const int flips = 1 + int(next() % 4);
      // Mostly in the header, where a wrong byte matters most.
      for (int q = 0; q < flips; ++q) bytes[next() % (next() % 2 ? std::min<std::size_t>(bytes.size(), 70) : bytes.size())] = static_cast<unsigned char>(next());
      attempt(bytes, tga);
    }
  }
  EXPECT_GT(decoded, 1000u);
  EXPECT_GT(errors, 500u);
  EXPECT_GT(refused, 100u);
  EXPECT_FALSE(oiio_plugin_loaded());
}

// Last: it loads the plugin on purpose, after checking that TGA and BMP did not.
TEST(NativeDecoders, TgaAndBmpDoNotLoadTheOpenImageIOPlugin) {
  TempDir dir;
  ASSERT_FALSE(oiio_plugin_loaded()) << "an earlier test loaded OpenImageIO";
  const Raster rgba = pattern(5, 4, 4);
  TgaOptions rle;
  rle.rle = true;
  for (const auto& path : {dir.write("a.tga", write_tga(rgba, {})), dir.write("b.tga", write_tga(rgba, rle)),
                           dir.write("c.bmp", write_bmp(rgba, {32, false, 124}))}) {
    const auto image = hatch3d::texture::load_tone_image(file_texture(path), hatch3d::texture::ToneSource::lightness);
    EXPECT_EQ(image.width, 5);
  }
  // The benchmark's TGA textures, as `hatch3d slice` loads them.
  for (const std::string rel : {"textured/duck/duckCM.tga", "textured/holy_grail/holygrail.tga"}) {
    const std::string path = hatch3d::test::shared_data(rel);
    if (!fs::exists(path)) continue;
    const auto image = hatch3d::texture::load_tone_image(file_texture(path), hatch3d::texture::ToneSource::lightness);
    EXPECT_GT(image.width, 0);
  }
  EXPECT_FALSE(oiio_plugin_loaded());

  // The check sees the plugin when a format needs it: a 16-bit (5-5-5) TGA is still OpenImageIO's.
  std::vector<unsigned char> tga16{0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 1, 0, 16, 0};
  tga16.insert(tga16.end(), {0x1F, 0x00, 0x00, 0x7C});  // blue, red
  const auto image = hatch3d::texture::load_tone_image(file_texture(dir.write("c16.tga", tga16)), hatch3d::texture::ToneSource::red);
  ASSERT_EQ(hatch3d::texture::pixel_tones(image).size(), 2u);
  EXPECT_NEAR(hatch3d::texture::pixel_tone(image, 0), 0.0, 1e-6);
  EXPECT_NEAR(hatch3d::texture::pixel_tone(image, 1), 1.0, 1e-6);
  EXPECT_TRUE(oiio_plugin_loaded());
}
