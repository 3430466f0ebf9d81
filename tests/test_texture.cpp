// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 2, texture sampling: tones of colours, images, and meshes.
#include <OpenImageIO/imageio.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "synthetic_images.h"
#include "test_paths.h"
#include "texture/internal/image_decoders.h"
#include "texture/texture.h"

namespace fs = std::filesystem;
using hatch3d::InputError;
using hatch3d::mesh::Rgba;
using hatch3d::mesh::TextureRef;
using hatch3d::mesh::TexturedMesh;
using namespace hatch3d::texture;

namespace {

// Reference CIE L*/100 written out from the definitions (IEC 61966-2-1 decode, Rec. 709 Y,
// CIE 1976 L* with the cube root / linear split at (6/29)^3, Yn = 1).
double reference_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double reference_y(double r, double g, double b) {
  return 0.2126 * reference_linear(r) + 0.7152 * reference_linear(g) + 0.0722 * reference_linear(b);
}
double reference_lightness(double r, double g, double b) {
  const double y = reference_y(r, g, b);
  const double f = y > 216.0 / 24389.0 ? std::cbrt(y) : (24389.0 / 27.0 * y + 16.0) / 116.0;
  return (116.0 * f - 16.0) / 100.0;
}

using hatch3d::test::file_texture;
using hatch3d::test::TempDir;
using hatch3d::test::write_bytes;

// Writes `pixels` (width * height * channels floats in [0, 1], row 0 at the top) with OIIO.
void write_image(const std::string& path, int width, int height, int channels,
                 const std::vector<float>& pixels, OIIO::TypeDesc type = OIIO::TypeDesc::UINT8) {
  ASSERT_EQ(pixels.size(), static_cast<std::size_t>(width) * height * channels);
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(width, height, channels, type);
  if (channels == 2 || channels == 4) {
    spec.alpha_channel = channels - 1;
    spec.attribute("oiio:UnassociatedAlpha", 1);  // write colours as given, not divided by alpha
  }
  ASSERT_TRUE(out->open(path, spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(OIIO::TypeFloat, pixels.data())) << out->geterror();
  ASSERT_TRUE(out->close());
}

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

double grey_level_tone(int level) {
  const double c = level / 255.0;
  return reference_lightness(c, c, c);
}

double tone_px(const ToneImage& image, int i, int j) {
  return pixel_tone(image, static_cast<std::size_t>(j) * image.width + i);
}

double mean_tone(const ToneImage& image) {
  double sum = 0.0;
  const std::vector<float> tones = pixel_tones(image);
  for (float t : tones) sum += t;
  return sum / static_cast<double>(tones.size());
}

// Expects load_tone_image to throw InputError naming `what`, with a one-line reason.
void expect_unreadable(const TextureRef& texture, const std::string& what) {
  try {
    load_tone_image(texture, ToneSource::lightness);
    ADD_FAILURE() << "no exception for " << what;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), what);
    EXPECT_EQ(e.reason().rfind("cannot read image: ", 0), 0u) << e.reason();
    EXPECT_GT(e.reason().size(), std::string("cannot read image: ").size());
    EXPECT_EQ(e.reason().find('\n'), std::string::npos) << e.reason();
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// tone_of_color

TEST(ToneOfColor, BlackAndWhite) {
  for (auto source : {ToneSource::lightness, ToneSource::luminance, ToneSource::red,
                      ToneSource::green, ToneSource::blue}) {
    EXPECT_DOUBLE_EQ(tone_of_color({0, 0, 0, 1}, source), 0.0) << to_string(source);
    EXPECT_NEAR(tone_of_color({1, 1, 1, 1}, source), 1.0, 1e-12) << to_string(source);
  }
}

TEST(ToneOfColor, MidGreyIsHalfLightness) {
  const double c = 119.0 / 255.0;
  const double tone = tone_of_color({c, c, c, 1}, ToneSource::lightness);
  EXPECT_NEAR(tone, reference_lightness(c, c, c), 1e-12);
  EXPECT_NEAR(tone, 0.5003, 5e-4);  // sRGB 119 is the usual "L* = 50" grey
  // Luminance of a grey is its linearised value (the coefficients sum to 1): about 0.1845.
  EXPECT_NEAR(tone_of_color({c, c, c, 1}, ToneSource::luminance), reference_linear(c), 1e-12);
  EXPECT_NEAR(tone_of_color({c, c, c, 1}, ToneSource::luminance), 0.1845, 5e-4);
}

TEST(ToneOfColor, PrimariesMatchCieValues) {
  EXPECT_NEAR(tone_of_color({1, 0, 0, 1}, ToneSource::lightness), 0.5324, 1e-4);
  EXPECT_NEAR(tone_of_color({0, 1, 0, 1}, ToneSource::lightness), 0.8773, 1e-4);
  EXPECT_NEAR(tone_of_color({0, 0, 1, 1}, ToneSource::lightness), 0.3230, 1e-4);
  EXPECT_NEAR(tone_of_color({1, 0, 0, 1}, ToneSource::luminance), 0.2126, 1e-12);
  EXPECT_NEAR(tone_of_color({0, 1, 0, 1}, ToneSource::luminance), 0.7152, 1e-12);
  EXPECT_NEAR(tone_of_color({0, 0, 1, 1}, ToneSource::luminance), 0.0722, 1e-12);
}

TEST(ToneOfColor, DarkColoursUseTheLinearSegment) {
  // Y = 0.001 is below (6/29)^3: L* = 903.3 * Y.
  const double c = 0.001 * 12.92;  // below 0.04045, so linear = c / 12.92 = 0.001
  EXPECT_NEAR(tone_of_color({c, c, c, 1}, ToneSource::lightness), 24389.0 / 27.0 * 0.001 / 100.0,
              1e-12);
}

TEST(ToneOfColor, ChannelsAndClamping) {
  const Rgba c{0.1, 0.3, 0.7, 0.25};
  EXPECT_DOUBLE_EQ(tone_of_color(c, ToneSource::red), 0.1);
  EXPECT_DOUBLE_EQ(tone_of_color(c, ToneSource::green), 0.3);
  EXPECT_DOUBLE_EQ(tone_of_color(c, ToneSource::blue), 0.7);
  EXPECT_DOUBLE_EQ(tone_of_color(c, ToneSource::alpha), 0.25);
  EXPECT_NEAR(tone_of_color(c, ToneSource::lightness), reference_lightness(0.1, 0.3, 0.7), 1e-12);
  EXPECT_DOUBLE_EQ(tone_of_color({2.0, 2.0, 2.0, 1}, ToneSource::lightness), 1.0);
  EXPECT_DOUBLE_EQ(tone_of_color({-1.0, -1.0, -1.0, 1}, ToneSource::lightness), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double t = tone_of_color({nan, nan, nan, nan}, ToneSource::lightness);
  EXPECT_TRUE(t >= 0.0 && t <= 1.0);
}

TEST(ToneSource, ParseAndName) {
  for (auto source : {ToneSource::lightness, ToneSource::luminance, ToneSource::red,
                      ToneSource::green, ToneSource::blue, ToneSource::alpha})
    EXPECT_EQ(parse_tone_source(to_string(source)), source);
  try {
    parse_tone_source("hue");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "--tone-source");
    EXPECT_EQ(e.reason(),
              "unknown tone source 'hue' (expected lightness, luminance, red, green, blue or alpha)");
  }
}

// ---------------------------------------------------------------------------------------------
// sample_bilinear

namespace {
// 4 x 3 image whose pixel (i, j) has tone (j * 4 + i) / 11: all distinct.
ToneImage ramp_image() {
  ToneImage image;
  image.width = 4;
  image.height = 3;
  for (int k = 0; k < 12; ++k) image.tone.push_back(static_cast<float>(k / 11.0));
  return image;
}
double centre_u(const ToneImage& im, int i) { return (i + 0.5) / im.width; }
double centre_v(const ToneImage& im, int j) { return 1.0 - (j + 0.5) / im.height; }
}  // namespace

TEST(SampleBilinear, ExactAtPixelCentres) {
  const ToneImage im = ramp_image();
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i)
      EXPECT_NEAR(sample_bilinear(im, centre_u(im, i), centre_v(im, j)), tone_px(im, i, j), 1e-12)
          << i << "," << j;
}

TEST(SampleBilinear, HalfwayIsTheMean) {
  const ToneImage im = ramp_image();
  // Horizontally between (1, 1) and (2, 1).
  EXPECT_NEAR(sample_bilinear(im, 2.0 / 4.0, centre_v(im, 1)),
              (tone_px(im, 1, 1) + tone_px(im, 2, 1)) / 2, 1e-12);
  // Vertically between (2, 0) and (2, 1).
  EXPECT_NEAR(sample_bilinear(im, centre_u(im, 2), 1.0 - 1.0 / 3.0),
              (tone_px(im, 2, 0) + tone_px(im, 2, 1)) / 2, 1e-12);
  // A quarter of the way from (0, 2) to (1, 2).
  EXPECT_NEAR(sample_bilinear(im, (0.5 + 0.25) / 4.0, centre_v(im, 2)),
              0.75 * tone_px(im, 0, 2) + 0.25 * tone_px(im, 1, 2), 1e-12);
}

TEST(SampleBilinear, VIsFlipped) {
  const ToneImage im = ramp_image();
  // v just below 1 is the top row (row 0), v just above 0 the bottom row.
  EXPECT_NEAR(sample_bilinear(im, centre_u(im, 1), 1.0 - 0.5 / 3.0), tone_px(im, 1, 0), 1e-12);
  EXPECT_NEAR(sample_bilinear(im, centre_u(im, 1), 0.5 / 3.0), tone_px(im, 1, 2), 1e-12);
  EXPECT_LT(sample_bilinear(im, 0.3, 0.9), sample_bilinear(im, 0.3, 0.1));  // tones grow downwards
}

TEST(SampleBilinear, RepeatWrapping) {
  const ToneImage im = ramp_image();
  for (double u : {0.0, 0.03, 0.37, 0.5, 0.81, 0.99, 1.0}) {
    for (double v : {0.0, 0.11, 0.5, 0.93, 1.0}) {
      const double s = sample_bilinear(im, u, v);
      EXPECT_NEAR(sample_bilinear(im, u + 3.0, v), s, 1e-9) << u << "," << v;
      EXPECT_NEAR(sample_bilinear(im, u - 2.0, v), s, 1e-9) << u << "," << v;
      EXPECT_NEAR(sample_bilinear(im, u, v + 5.0), s, 1e-9) << u << "," << v;
      EXPECT_NEAR(sample_bilinear(im, u - 7.0, v - 1.0), s, 1e-9) << u << "," << v;
    }
  }
  // Far away: the sub-pixel position survives.
  EXPECT_NEAR(sample_bilinear(im, centre_u(im, 2) + 1e6, centre_v(im, 1) - 1e6), tone_px(im, 2, 1),
              1e-6);
}

TEST(SampleBilinear, EdgesWrapToTheOppositeSide) {
  const ToneImage im = ramp_image();
  // u = 0 is halfway between the first and the last column.
  EXPECT_NEAR(sample_bilinear(im, 0.0, centre_v(im, 1)),
              (tone_px(im, 0, 1) + tone_px(im, 3, 1)) / 2, 1e-12);
  // v = 1 (top edge) is halfway between the top and the bottom row.
  EXPECT_NEAR(sample_bilinear(im, centre_u(im, 2), 1.0),
              (tone_px(im, 2, 0) + tone_px(im, 2, 2)) / 2, 1e-12);
  // (0, 0) is the mean of the four corner pixels.
  const double corners =
      (tone_px(im, 0, 0) + tone_px(im, 3, 0) + tone_px(im, 0, 2) + tone_px(im, 3, 2)) / 4;
  EXPECT_NEAR(sample_bilinear(im, 0.0, 0.0), corners, 1e-12);
  EXPECT_NEAR(sample_bilinear(im, 1.0, 1.0), corners, 1e-12);
  EXPECT_NEAR(sample_bilinear(im, -1e-18, -1e-18), corners, 1e-12);
}

TEST(SampleBilinear, NonFiniteReturnsFirstPixel) {
  const ToneImage im = ramp_image();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(sample_bilinear(im, nan, 0.5), tone_px(im, 0, 0));
  EXPECT_DOUBLE_EQ(sample_bilinear(im, 0.5, -inf), tone_px(im, 0, 0));
}

// A coded image samples as the float image of the same tones, bit for bit (the output of a
// slice must not depend on how the texture is held).
TEST(SampleBilinear, CodedImageSamplesAsItsFloats) {
  ToneImage floats, coded8, coded16;
  for (ToneImage* im : {&floats, &coded8, &coded16}) im->width = 5, im->height = 3;
  const std::vector<float> levels{0.0f, 0.125f, 1.0f / 3.0f, 0.7f, 1.0f};
  coded8.levels = coded16.levels = levels;
  for (int k = 0; k < 15; ++k) {
    const auto code = static_cast<std::uint8_t>((k * 3) % 5);
    floats.tone.push_back(levels[code]);
    coded8.code8.push_back(code);
    coded16.code16.push_back(code);
  }
  ASSERT_TRUE(has_pixels(coded8) && has_pixels(coded16) && has_pixels(floats));
  for (int i = -20; i <= 40; ++i) {
    const double u = i * 0.0731, v = 0.37 - i * 0.0519;
    const double want = sample_bilinear(floats, u, v);
    EXPECT_EQ(sample_bilinear(coded8, u, v), want) << u << " " << v;
    EXPECT_EQ(sample_bilinear(coded16, u, v), want) << u << " " << v;
  }
  EXPECT_EQ(pixel_tones(coded8), floats.tone);
  EXPECT_EQ(pixel_tones(coded16), floats.tone);
  coded8.code8.pop_back();  // a pixel short: no image
  EXPECT_FALSE(has_pixels(coded8));
  EXPECT_EQ(sample_bilinear(coded8, 0.5, 0.5), 0.5);
}

TEST(SampleBilinear, OnePixelImageIsConstant) {
  ToneImage im;
  im.width = im.height = 1;
  im.tone = {0.25f};
  for (double u : {-3.7, 0.0, 0.2, 0.5, 1.0, 12.3})
    EXPECT_NEAR(sample_bilinear(im, u, u * 0.7), 0.25, 1e-7);
}

// ---------------------------------------------------------------------------------------------
// load_tone_image: files written here

TEST(LoadToneImage, Grey8Bit) {
  TempDir dir;
  const std::string path = dir.file("grey.png");
  // 3 x 2, row 0 at the top; values are exact 8-bit levels.
  const std::vector<float> px{0.0f, 1.0f, 119 / 255.0f, 51 / 255.0f, 200 / 255.0f, 10 / 255.0f};
  write_image(path, 3, 2, 1, px);
  const ToneImage im = load_tone_image(file_texture(path), ToneSource::lightness);
  ASSERT_EQ(im.width, 3);
  ASSERT_EQ(im.height, 2);
  const std::vector<float> tones = pixel_tones(im);
  ASSERT_EQ(tones.size(), 6u);
  for (std::size_t k = 0; k < px.size(); ++k)
    EXPECT_NEAR(tones[k], reference_lightness(px[k], px[k], px[k]), 1e-6) << k;
  // The top row of the file is sampled at v near 1.
  EXPECT_NEAR(sample_bilinear(im, 0.5 / 3, 0.75), 0.0, 1e-6);
  EXPECT_NEAR(sample_bilinear(im, 0.5 / 3, 0.25), reference_lightness(0.2, 0.2, 0.2), 1e-6);
  EXPECT_NEAR(sample_bilinear(im, 1.5 / 3, 0.25), grey_level_tone(200), 1e-6);
  // Grey images have alpha 1.
  const ToneImage alpha = load_tone_image(file_texture(path), ToneSource::alpha);
  for (float t : pixel_tones(alpha)) EXPECT_FLOAT_EQ(t, 1.0f);
}

TEST(LoadToneImage, Rgb8BitPrimaries) {
  TempDir dir;
  const std::string path = dir.file("rgb.png");
  const std::vector<float> px{1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  write_image(path, 2, 2, 3, px);
  const ToneImage im = load_tone_image(file_texture(path), ToneSource::lightness);
  ASSERT_EQ(im.width, 2);
  ASSERT_EQ(im.height, 2);
  EXPECT_NEAR(tone_px(im, 0, 0), 0.5324, 1e-4);
  EXPECT_NEAR(tone_px(im, 1, 0), 0.8773, 1e-4);
  EXPECT_NEAR(tone_px(im, 0, 1), 0.3230, 1e-4);
  EXPECT_NEAR(tone_px(im, 1, 1), 1.0, 1e-6);
  const ToneImage green = load_tone_image(file_texture(path), ToneSource::green);
  EXPECT_FLOAT_EQ(tone_px(green, 0, 0), 0.0f);
  EXPECT_FLOAT_EQ(tone_px(green, 1, 0), 1.0f);
}

TEST(LoadToneImage, Rgba8BitKeepsStoredColour) {
  TempDir dir;
  const std::string path = dir.file("rgba.png");
  // A half-transparent red and an opaque grey: the red must not be premultiplied by alpha.
  const std::vector<float> px{1, 0, 0, 128 / 255.0f, 0.6f, 0.6f, 0.6f, 1};
  write_image(path, 2, 1, 4, px);
  const TextureRef ref = file_texture(path);
  const ToneImage red = load_tone_image(ref, ToneSource::red);
  EXPECT_NEAR(tone_px(red, 0, 0), 1.0, 1e-6);
  EXPECT_NEAR(tone_px(red, 1, 0), 153 / 255.0, 1e-6);
  const ToneImage alpha = load_tone_image(ref, ToneSource::alpha);
  EXPECT_NEAR(tone_px(alpha, 0, 0), 128 / 255.0, 1e-6);
  EXPECT_NEAR(tone_px(alpha, 1, 0), 1.0, 1e-6);
  const ToneImage light = load_tone_image(ref, ToneSource::lightness);
  EXPECT_NEAR(tone_px(light, 0, 0), 0.5324, 1e-4);
}

TEST(LoadToneImage, SixteenBitGreyAlphaAndRgb) {
  TempDir dir;
  // 16-bit levels that 8 bits cannot represent.
  const float a = 30000 / 65535.0f;
  const float b = 123 / 65535.0f;
  const std::string grey_alpha = dir.file("ga16.png");
  write_image(grey_alpha, 2, 1, 2, {a, 0.25f, b, 1.0f}, OIIO::TypeDesc::UINT16);
  const ToneImage ga = load_tone_image(file_texture(grey_alpha), ToneSource::lightness);
  ASSERT_EQ(ga.width, 2);
  ASSERT_EQ(ga.height, 1);
  EXPECT_NEAR(tone_px(ga, 0, 0), reference_lightness(a, a, a), 1e-6);
  EXPECT_NEAR(tone_px(ga, 1, 0), reference_lightness(b, b, b), 1e-6);
  const ToneImage ga_alpha = load_tone_image(file_texture(grey_alpha), ToneSource::alpha);
  EXPECT_NEAR(tone_px(ga_alpha, 0, 0), std::round(0.25 * 65535) / 65535, 1e-6);

  const std::string rgb = dir.file("rgb16.png");
  write_image(rgb, 1, 1, 3, {a, b, a}, OIIO::TypeDesc::UINT16);
  const ToneImage im = load_tone_image(file_texture(rgb), ToneSource::luminance);
  EXPECT_NEAR(tone_px(im, 0, 0), reference_y(a, b, a), 1e-6);
}

TEST(LoadToneImage, TintMultipliesTheColour) {
  TempDir dir;
  const std::string path = dir.file("white.png");
  write_image(path, 2, 2, 3, std::vector<float>(12, 1.0f));
  const TextureRef ref = file_texture(path);
  const ToneImage plain = load_tone_image(ref, ToneSource::lightness);
  const ToneImage tinted = load_tone_image(ref, ToneSource::lightness, {0.5, 0.25, 1.0, 1.0});
  EXPECT_NEAR(tone_px(plain, 0, 0), 1.0, 1e-6);
  EXPECT_NEAR(tone_px(tinted, 1, 1), reference_lightness(0.5, 0.25, 1.0), 1e-6);
  EXPECT_LT(tone_px(tinted, 1, 1), tone_px(plain, 1, 1));
  const ToneImage alpha = load_tone_image(ref, ToneSource::alpha, {1, 1, 1, 0.4});
  EXPECT_NEAR(tone_px(alpha, 0, 0), 0.4, 1e-6);
}

TEST(LoadToneImage, EmbeddedBytes) {
  TempDir dir;
  const std::string path = dir.file("src.png");
  const std::vector<float> px{0.0f, 51 / 255.0f, 1.0f, 119 / 255.0f};
  write_image(path, 2, 2, 1, px);
  const ToneImage from_file = load_tone_image(file_texture(path), ToneSource::lightness);
  for (const std::string hint : {"png", "", "image/png", ".PNG"}) {
    TextureRef ref;
    ref.name = "embedded #0";
    ref.bytes = read_bytes(path);
    ref.format_hint = hint;
    ref.exists = true;
    const ToneImage im = load_tone_image(ref, ToneSource::lightness);
    ASSERT_EQ(im.width, 2) << "hint '" << hint << "'";
    ASSERT_EQ(im.height, 2);
    EXPECT_EQ(pixel_tones(im), pixel_tones(from_file)) << "hint '" << hint << "'";
  }
}

TEST(LoadToneImage, EmbeddedRgbaKeepsStoredColour) {
  TempDir dir;
  const std::string path = dir.file("rgba.png");
  write_image(path, 1, 1, 4, {1, 0.4f, 0, 51 / 255.0f});
  TextureRef ref;
  ref.name = "embedded rgba";
  ref.bytes = read_bytes(path);
  ref.exists = true;
  EXPECT_NEAR(pixel_tone(load_tone_image(ref, ToneSource::red), 0), 1.0, 1e-6);
  EXPECT_NEAR(pixel_tone(load_tone_image(ref, ToneSource::green), 0), 102 / 255.0, 1e-6);
  EXPECT_NEAR(pixel_tone(load_tone_image(ref, ToneSource::alpha), 0), 0.2, 1e-6);
}

TEST(LoadToneImage, LargeImageKeepsEveryPixel) {
  TempDir dir;
  const std::string path = dir.file("large.png");
  const int w = 2048, h = 1024;
  std::vector<float> px(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t k = 0; k < px.size(); ++k) px[k] = static_cast<float>((k * 37 % 256) / 255.0);
  write_image(path, w, h, 3, px);
  const ToneImage im = load_tone_image(file_texture(path), ToneSource::lightness);
  ASSERT_EQ(im.width, w);
  ASSERT_EQ(im.height, h);
  const std::size_t k = 12345;
  EXPECT_NEAR(pixel_tone(im, k), reference_lightness(px[3 * k], px[3 * k + 1], px[3 * k + 2]), 1e-6);
  const std::size_t last = std::size_t(w) * h - 1;
  EXPECT_NEAR(pixel_tone(im, last), reference_lightness(px[3 * last], px[3 * last + 1], px[3 * last + 2]), 1e-6);
}

// ---------------------------------------------------------------------------------------------
// load_tone_image: real images from ../shared/data

namespace {
// Reads pixel (i, j) as stored, independently of load_tone_image.
Rgba stored_pixel(const std::string& path, int i, int j, int* width, int* height) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {0, 0, 0, 0};
  const OIIO::ImageSpec spec = in->spec();
  *width = spec.width;
  *height = spec.height;
  std::vector<float> px(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeFloat, px.data()));
  const float* p = px.data() + (static_cast<std::size_t>(j) * spec.width + i) * spec.nchannels;
  switch (spec.nchannels) {
    case 1: return {p[0], p[0], p[0], 1};
    case 2: return {p[0], p[0], p[0], p[1]};
    case 3: return {p[0], p[1], p[2], 1};
    default: return {p[0], p[1], p[2], p[3]};
  }
}

// Tones are held as a byte per pixel where an image has at most 256 of them, two bytes up to
// 65536, else a float: each the same floats as the colour conversion gives, pixel for pixel.
TEST(LoadToneImage, FewTonesAreHeldAsCodesAndManyAsFloats) {
  TempDir dir;
  auto expect_pixels = [](const ToneImage& im, const std::vector<float>& px, int channels) {
    const std::vector<float> tones = pixel_tones(im);
    ASSERT_EQ(tones.size(), px.size() / channels);
    std::size_t differ = 0;
    for (std::size_t k = 0; k < tones.size(); ++k) {
      const float* c = &px[k * channels];
      const double want = channels == 1 ? reference_lightness(c[0], c[0], c[0]) : reference_lightness(c[0], c[1], c[2]);
      differ += std::abs(tones[k] - want) > 1e-6;
    }
    EXPECT_EQ(differ, 0u);
  };
  // 8-bit grey: 256 levels at most, one byte per pixel.
  const int w = 300, h = 7;
  std::vector<float> grey(static_cast<std::size_t>(w) * h);
  for (std::size_t k = 0; k < grey.size(); ++k) grey[k] = static_cast<float>((k * 7 % 256) / 255.0);
  write_image(dir.file("grey.png"), w, h, 1, grey);
  const ToneImage g = load_tone_image(file_texture(dir.file("grey.png")), ToneSource::lightness);
  EXPECT_EQ(g.code8.size(), grey.size());
  EXPECT_TRUE(g.code16.empty() && g.tone.empty());
  EXPECT_EQ(g.levels.size(), 256u);
  expect_pixels(g, grey, 1);
  // 16-bit grey with 2100 levels: two bytes per pixel.
  std::vector<float> deep(static_cast<std::size_t>(w) * h);
  for (std::size_t k = 0; k < deep.size(); ++k) deep[k] = static_cast<float>(k * 31 % 65536 / 65535.0);
  write_image(dir.file("deep.png"), w, h, 1, deep, OIIO::TypeDesc::UINT16);
  const ToneImage d = load_tone_image(file_texture(dir.file("deep.png")), ToneSource::lightness);
  EXPECT_EQ(d.code16.size(), deep.size());
  EXPECT_TRUE(d.code8.empty() && d.tone.empty());
  EXPECT_EQ(d.levels.size(), deep.size());
  expect_pixels(d, deep, 1);
  // Random 8-bit colours, far more than 65536 tones: floats, the rows before the switch too.
  const int cw = 400, ch = 400;
  std::vector<float> colour(static_cast<std::size_t>(cw) * ch * 3);
  std::uint32_t state = 12345;
  for (float& c : colour) {
    state = state * 1664525u + 1013904223u;
    c = static_cast<float>((state >> 24) / 255.0);
  }
  write_image(dir.file("noise.png"), cw, ch, 3, colour);
  const ToneImage n = load_tone_image(file_texture(dir.file("noise.png")), ToneSource::lightness);
  EXPECT_EQ(n.tone.size(), colour.size() / 3);
  EXPECT_TRUE(n.code8.empty() && n.code16.empty() && n.levels.empty());
  expect_pixels(n, colour, 3);
}

void check_real_image(const std::string& path) {
  const ToneImage im = load_tone_image(file_texture(path), ToneSource::lightness);
  int w = 0, h = 0;
  const int i = 17, j = 23;
  const Rgba c = stored_pixel(path, i, j, &w, &h);
  ASSERT_EQ(im.width, w);
  ASSERT_EQ(im.height, h);
  const std::vector<float> tones = pixel_tones(im);
  ASSERT_EQ(tones.size(), static_cast<std::size_t>(w) * h);
  EXPECT_NEAR(tone_px(im, i, j), reference_lightness(c[0], c[1], c[2]), 1e-6);
  const auto [lo, hi] = std::minmax_element(tones.begin(), tones.end());
  EXPECT_GE(*lo, 0.0f);
  EXPECT_LE(*hi, 1.0f);
  EXPECT_LT(*lo, *hi);  // a real picture is not flat
}
}  // namespace

TEST(LoadToneImageShared, CameraPng) {
  const std::string path = hatch3d::test::shared_data("images/camera.png");
  HATCH3D_REQUIRE_SHARED(path);
  const ToneImage im = load_tone_image(file_texture(path), ToneSource::lightness);
  EXPECT_EQ(im.width, 512);
  EXPECT_EQ(im.height, 512);
  const double mean = mean_tone(im);
  EXPECT_GT(mean, 0.2);
  EXPECT_LT(mean, 0.8);
  check_real_image(path);
}

TEST(LoadToneImageShared, SpiderJpeg) {
  const std::string path = hatch3d::test::shared_data("textured/spider_obj/SpiderTex.jpg");
  HATCH3D_REQUIRE_SHARED(path);
  check_real_image(path);
  // The same JPEG as embedded bytes without a hint: detected from its magic bytes.
  TextureRef ref;
  ref.name = "spider embedded";
  ref.bytes = read_bytes(path);
  ref.exists = true;
  const ToneImage embedded = load_tone_image(ref, ToneSource::lightness);
  const ToneImage from_file = load_tone_image(file_texture(path), ToneSource::lightness);
  EXPECT_EQ(embedded.width, from_file.width);
  EXPECT_EQ(pixel_tones(embedded), pixel_tones(from_file));
}

TEST(LoadToneImageShared, DuckTga) {
  const std::string path = hatch3d::test::shared_data("textured/duck/duckCM.tga");
  HATCH3D_REQUIRE_SHARED(path);
  check_real_image(path);
}

// ---------------------------------------------------------------------------------------------
// load_tone_image: PNG, JPEG and PNM have decoders of their own (OpenImageIO is a plugin for the
// rest); every layout must read as OpenImageIO reads it.

namespace {

struct StoredImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> values;  // as stored (alpha not premultiplied), in [0, 1]
};

// The file's values as OpenImageIO reads them for the plugin (floats): the oracle.
StoredImage oiio_values(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  const OIIO::ImageSpec spec = in->spec();
  StoredImage image{spec.width, spec.height, spec.nchannels, {}};
  image.values.resize(std::size_t(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeFloat, image.values.data())) << in->geterror();
  return image;
}

// Tones of every pixel as OpenImageIO reads the file: the oracle for the decoders.
std::vector<float> oracle_tones(const std::string& path, int* width, int* height) {
  const StoredImage image = oiio_values(path);
  *width = image.width;
  *height = image.height;
  const int n = image.channels;
  std::vector<float> tones(static_cast<std::size_t>(image.width) * image.height);
  for (std::size_t k = 0; k < tones.size() && !image.values.empty(); ++k) {
    const float* p = image.values.data() + k * n;
    const double r = p[0], g = n >= 3 ? p[1] : p[0], b = n >= 3 ? p[2] : p[0];
    tones[k] = static_cast<float>(reference_lightness(r, g, b));
  }
  return tones;
}

void expect_same_as_oracle(const std::string& path) {
  int w = 0, h = 0;
  const std::vector<float> expected = oracle_tones(path, &w, &h);
  const ToneImage im = load_tone_image(file_texture(path), ToneSource::lightness);
  ASSERT_EQ(im.width, w) << path;
  ASSERT_EQ(im.height, h) << path;
  const std::vector<float> tones = pixel_tones(im);
  ASSERT_EQ(tones.size(), expected.size()) << path;
  std::size_t differ = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) differ += std::abs(tones[k] - expected[k]) > 1e-5f;
  EXPECT_EQ(differ, 0u) << path << ": pixels whose tone differs from OpenImageIO's reading";
}

// Writes a PNG with libpng in layouts OpenImageIO does not write: palette with transparency,
// 1, 2 and 4-bit grey, Adam7 interlacing. `index(i, j)` is the stored sample value.
void write_png_raw(const std::string& path, int width, int height, int color_type, int depth, bool interlaced,
                   const std::function<unsigned(int, int, int)>& sample, int palette_size = 0) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_TRUE(f);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  ASSERT_FALSE(setjmp(png_jmpbuf(png)));
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, depth, color_type, interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_color> colours;
  std::vector<png_byte> alphas;
  if (color_type == PNG_COLOR_TYPE_PALETTE) {
    for (int c = 0; c < palette_size; ++c) {
      colours.push_back({static_cast<png_byte>(c * 37 % 256), static_cast<png_byte>(c * 91 % 256),
                         static_cast<png_byte>(255 - c * 53 % 256)});
      alphas.push_back(static_cast<png_byte>(c * 29 % 256));
    }
    png_set_PLTE(png, info, colours.data(), palette_size);
    png_set_tRNS(png, info, alphas.data(), palette_size, nullptr);
  }
  png_write_info(png, info);
  const int channels = color_type == PNG_COLOR_TYPE_RGB ? 3 : color_type == PNG_COLOR_TYPE_RGB_ALPHA ? 4
                       : color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2 : 1;
  const std::size_t row_bytes = (std::size_t(width) * channels * depth + 7) / 8;
  std::vector<png_byte> image(row_bytes * height, 0);
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      for (int c = 0; c < channels; ++c) {
        const unsigned v = sample(i, j, c);
        const std::size_t bit = (std::size_t(i) * channels + c) * depth;
        png_byte* row = image.data() + std::size_t(j) * row_bytes;
        if (depth == 16) {
          row[bit / 8] = static_cast<png_byte>(v >> 8);
          row[bit / 8 + 1] = static_cast<png_byte>(v & 0xFF);
        } else {
          row[bit / 8] |= static_cast<png_byte>(v << (8 - depth - bit % 8));
        }
      }
    }
  }
  std::vector<png_bytep> rows(height);
  for (int j = 0; j < height; ++j) rows[j] = image.data() + std::size_t(j) * row_bytes;
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

}  // namespace

TEST(LoadToneImageDecoders, PngLayoutsReadAsOpenImageIOReadsThem) {
  TempDir dir;
  const int w = 37, h = 23;  // odd sizes, so Adam7's passes and sub-byte rows have partial ends
  auto pattern = [](unsigned modulus) {
    return [modulus](int i, int j, int c) { return unsigned(i * 7 + j * 13 + c * 5) % modulus; };
  };
  for (const bool interlaced : {false, true}) {
    const std::string tag = interlaced ? "_adam7" : "";
    for (const int depth : {1, 2, 4, 8, 16}) {
      const std::string grey = dir.file("grey" + std::to_string(depth) + tag + ".png");
      write_png_raw(grey, w, h, PNG_COLOR_TYPE_GRAY, depth, interlaced, pattern(1u << depth));
      expect_same_as_oracle(grey);
    }
    for (const int depth : {1, 2, 4, 8}) {
      const std::string palette = dir.file("palette" + std::to_string(depth) + tag + ".png");
      write_png_raw(palette, w, h, PNG_COLOR_TYPE_PALETTE, depth, interlaced, pattern(1u << depth), 1 << depth);
      expect_same_as_oracle(palette);
    }
    for (const int type : {PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA}) {
      for (const int depth : {8, 16}) {
        const std::string path = dir.file("type" + std::to_string(type) + "_" + std::to_string(depth) + tag + ".png");
        write_png_raw(path, w, h, type, depth, interlaced, pattern(depth == 8 ? 256u : 65536u - 7u));
        expect_same_as_oracle(path);
      }
    }
  }
  // Palette transparency becomes alpha, as stored (colour not premultiplied).
  const std::string palette = dir.file("palette8.png");
  const ToneImage alpha = load_tone_image(file_texture(palette), ToneSource::alpha);
  const unsigned index = (3 * 7 + 2 * 13) % 256;
  EXPECT_NEAR(tone_px(alpha, 3, 2), (index * 29 % 256) / 255.0, 1e-6);
  const ToneImage red = load_tone_image(file_texture(palette), ToneSource::red);
  EXPECT_NEAR(tone_px(red, 3, 2), (index * 37 % 256) / 255.0, 1e-6);
}

TEST(LoadToneImageDecoders, JpegAndPnmReadAsOpenImageIOReadsThem) {
  TempDir dir;
  const int w = 61, h = 33;
  for (const int channels : {1, 3}) {
    std::vector<float> px(std::size_t(w) * h * channels);
    for (std::size_t k = 0; k < px.size(); ++k) px[k] = static_cast<float>((k * 37 % 256) / 255.0);
    for (const std::string ext : {"jpg", "pnm"}) {
      for (const OIIO::TypeDesc& type : {OIIO::TypeDesc(OIIO::TypeDesc::UINT8), OIIO::TypeDesc(OIIO::TypeDesc::UINT16)}) {
        if (ext == "jpg" && type == OIIO::TypeDesc::UINT16) continue;
        const std::string path = dir.file("c" + std::to_string(channels) + "_" + std::to_string(type.size()) + "." + ext);
        write_image(path, w, h, channels, px, type);
        expect_same_as_oracle(path);
      }
    }
  }
}

TEST(LoadToneImageDecoders, OtherFormatsReadThroughTheOpenImageIOPlugin) {
  TempDir dir;
  const std::vector<float> px{0.0f, 51 / 255.0f, 1.0f, 119 / 255.0f, 200 / 255.0f, 10 / 255.0f};
  // (TGA and BMP, which OpenImageIO read before, are stb_image's now: see below.)
  for (const std::string ext : {"tif", "exr"}) {
    const std::string path = dir.file("grey." + ext);
    write_image(path, 3, 2, 1, px, ext == "exr" ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
    expect_same_as_oracle(path);
    const ToneImage im = load_tone_image(file_texture(path), ToneSource::lightness);
    ASSERT_EQ(pixel_tones(im).size(), 6u) << ext;
    EXPECT_NEAR(pixel_tone(im, 2), 1.0, 1e-3) << ext;
    EXPECT_NEAR(pixel_tone(im, 0), 0.0, 1e-3) << ext;
  }
}

// ---------------------------------------------------------------------------------------------
// TGA and BMP through stb_image (test_texture_native: the values written, bad files, and that the
// OpenImageIO plugin is not loaded): every layout reads as OpenImageIO reads it, value by value.

namespace {


// The texture stage's decoders (decode_image picks one).
StoredImage our_values(const TextureRef& texture) {
  hatch3d::test::RecordingSink sink;
  hatch3d::texture::detail::decode_image(texture, sink);
  return {sink.head.width, sink.head.height, sink.head.channels, sink.values};
}

// Every value the same float as OpenImageIO's, bit for bit (so that tones and G-code stay as they
// were). `alpha_dropped`: OpenImageIO leaves out the stored alpha channel that we keep (the last).
void expect_same_values_as_oiio(const std::string& path, bool alpha_dropped = false) {
  const StoredImage want = oiio_values(path);
  const StoredImage got = our_values(file_texture(path));
  ASSERT_EQ(got.width, want.width) << path;
  ASSERT_EQ(got.height, want.height) << path;
  ASSERT_EQ(got.channels, want.channels + (alpha_dropped ? 1 : 0)) << path;
  std::size_t differ = 0;
  for (std::size_t p = 0; p < std::size_t(want.width) * want.height; ++p)
    for (int c = 0; c < want.channels; ++c) differ += got.values[p * got.channels + c] != want.values[p * want.channels + c];
  EXPECT_EQ(differ, 0u) << path << ": values that differ from OpenImageIO's reading, of " << want.values.size();
}

}  // namespace

TEST(LoadToneImageDecoders, TgaLayoutsReadAsOpenImageIOReadsThem) {
  TempDir dir;
  using hatch3d::test::TgaOptions;
  for (const bool rle : {false, true})
    for (const bool top_left : {false, true})
      for (const bool right_to_left : {false, true}) {
        TgaOptions o;
        o.rle = rle;
        o.top_left = top_left;
        o.right_to_left = right_to_left;
        const std::string tag = std::string(rle ? "rle" : "raw") + (top_left ? "_tl" : "_bl") + (right_to_left ? "_rl" : "");
        for (const int channels : {1, 2, 3, 4}) {
          const std::string path = dir.file("c" + std::to_string(channels) + "_" + tag + ".tga");
          write_bytes(path, hatch3d::test::write_tga(hatch3d::test::pattern(9, 6, channels), o));
          expect_same_values_as_oiio(path);
        }
        // A 32-bit colour map's alpha: OpenImageIO leaves it out, stb keeps it (as stored).
        for (const int map_bits : {24, 32})
          for (const int index_bits : {8, 16}) {
            o.map_bits = map_bits;
            o.index_bits = index_bits;
            const std::string path = dir.file("map" + std::to_string(map_bits) + "_" + std::to_string(index_bits) + "_" + tag + ".tga");
            write_bytes(path, hatch3d::test::write_tga(hatch3d::test::pattern(9, 6, map_bits / 8, 3), o));
            expect_same_values_as_oiio(path, map_bits == 32);
          }
      }
  // No attribute bits: 32-bit keeps its fourth byte in both readers; 16-bit grey its second only
  // here (OpenImageIO then reads the grey alone).
  TgaOptions plain;
  plain.alpha_bits = 0;
  plain.footer = true;
  plain.id_length = 3;
  for (const int channels : {2, 4}) {
    const std::string path = dir.file("plain" + std::to_string(channels) + ".tga");
    write_bytes(path, hatch3d::test::write_tga(hatch3d::test::pattern(9, 6, channels), plain));
    expect_same_values_as_oiio(path, channels == 2);
  }
  // Written by OpenImageIO itself.
  std::vector<float> px(8 * 5 * 4);
  for (std::size_t k = 0; k < px.size(); ++k) px[k] = static_cast<float>((k * 37 % 256) / 255.0);
  for (const int channels : {1, 3, 4}) {
    const std::string path = dir.file("oiio" + std::to_string(channels) + ".tga");
    write_image(path, 8, 5, channels, std::vector<float>(px.begin(), px.begin() + 8 * 5 * channels));
    expect_same_values_as_oiio(path);
  }
  // 15/16-bit colour stays OpenImageIO's (stb would scale 5 bits to 8 otherwise): same reading.
  std::vector<unsigned char> tga16{0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 3, 0, 1, 0, 16, 0};
  tga16.insert(tga16.end(), {0x1F, 0x00, 0xE0, 0x03, 0xDE, 0x7B});  // blue, green, 30/30/30
  write_bytes(dir.file("c16.tga"), tga16);
  expect_same_values_as_oiio(dir.file("c16.tga"));
  EXPECT_EQ(std::lround(oiio_values(dir.file("c16.tga")).values[6] * 255), 247);  // 30 of 31, not stb's 246
}

TEST(LoadToneImageDecoders, BmpLayoutsReadAsOpenImageIOReadsThem) {
  TempDir dir;
  using hatch3d::test::BmpOptions;
  for (const int header_size : {40, 124})
    for (const bool top_down : {false, true})
      for (const int bits : {1, 4, 8, 16, 24, 32}) {
        BmpOptions o{bits, top_down, header_size};
        hatch3d::test::Raster r = hatch3d::test::pattern(9, 6, bits == 32 ? 4 : 3, unsigned(bits));
        if (bits <= 8) {  // few colours: 2, 16 or 54 (not grey, which OpenImageIO makes 1 channel)
          for (int j = 0; j < r.height; ++j)
            for (int i = 0; i < r.width; ++i) {
              const int k = bits == 1 ? (i + j) % 2 : bits == 4 ? (i + 2 * j) % 16 : i + 9 * j;
              r.at(i, j, 0) = static_cast<unsigned char>(k * 41 + 3);
              r.at(i, j, 1) = static_cast<unsigned char>(250 - k * 3);
              r.at(i, j, 2) = static_cast<unsigned char>(k * 97 + 60);
            }
        }
        const std::string path = dir.file("b" + std::to_string(bits) + "_" + std::to_string(header_size) + (top_down ? "_td" : "_bu") + ".bmp");
        write_bytes(path, hatch3d::test::write_bmp(r, o));
        expect_same_values_as_oiio(path);
      }
  // Written by OpenImageIO itself: 24-bit, and 8-bit grey (OpenImageIO reads it back as 1 channel,
  // stb as RGB: the same values thrice).
  std::vector<float> px(8 * 5 * 3);
  for (std::size_t k = 0; k < px.size(); ++k) px[k] = static_cast<float>((k * 37 % 256) / 255.0);
  write_image(dir.file("oiio3.bmp"), 8, 5, 3, px);
  expect_same_values_as_oiio(dir.file("oiio3.bmp"));
  write_image(dir.file("oiio1.bmp"), 8, 5, 1, std::vector<float>(px.begin(), px.begin() + 40));
  const StoredImage grey_want = oiio_values(dir.file("oiio1.bmp"));
  const StoredImage grey_got = our_values(file_texture(dir.file("oiio1.bmp")));
  ASSERT_EQ(grey_want.channels, 1);
  ASSERT_EQ(grey_got.channels, 3);
  for (std::size_t k = 0; k < 40; ++k) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(grey_got.values[3 * k + c], grey_want.values[k]) << k;
  }
  // Where the readers differ: a 32-bit BI_RGB whose fourth byte is 0 everywhere is opaque here
  // (Windows 3 calls that byte reserved), fully transparent to OpenImageIO; colours the same.
  hatch3d::test::Raster zero = hatch3d::test::pattern(9, 6, 4);
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 9; ++i) zero.at(i, j, 3) = 0;
  write_bytes(dir.file("zero_alpha.bmp"), hatch3d::test::write_bmp(zero, {32, false, 40}));
  const StoredImage want = oiio_values(dir.file("zero_alpha.bmp"));
  const StoredImage got = our_values(file_texture(dir.file("zero_alpha.bmp")));
  ASSERT_EQ(want.values.size(), got.values.size());
  for (std::size_t k = 0; k < want.values.size(); ++k) {
    if (k % 4 == 3) {
      EXPECT_EQ(want.values[k], 0.0f);
      EXPECT_EQ(got.values[k], 1.0f);
    } else {
      EXPECT_EQ(got.values[k], want.values[k]) << k;
    }
  }
}

TEST(LoadToneImageShared, BenchmarkTgasReadAsOpenImageIOReadsThem) {
  for (const std::string rel : {"textured/duck/duckCM.tga", "textured/holy_grail/holygrail.tga"}) {
    const std::string path = hatch3d::test::shared_data(rel);
    HATCH3D_REQUIRE_SHARED(path);
    expect_same_values_as_oiio(path);
    expect_same_as_oracle(path);
  }
}

TEST(LoadToneImageDecoders, EverySharedPngAndJpegReadsAsOpenImageIOReadsIt) {
  const std::string root = hatch3d::test::shared_data("");
  HATCH3D_REQUIRE_SHARED(root);
  std::size_t checked = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (!entry.is_regular_file() || (ext != ".png" && ext != ".jpg" && ext != ".jpeg")) continue;
    expect_same_as_oracle(entry.path().string());
    ++checked;
  }
  EXPECT_GE(checked, 10u);
}

TEST(LoadToneImageDecoders, TruncatedJpegAndPnmAreErrors) {
  TempDir dir;
  const int w = 64, h = 64;
  std::vector<float> px(std::size_t(w) * h * 3);
  for (std::size_t k = 0; k < px.size(); ++k) px[k] = static_cast<float>((k * 97 % 256) / 255.0);
  for (const std::string ext : {"jpg", "ppm"}) {
    const std::string full = dir.file("full." + ext);
    write_image(full, w, h, 3, px);
    std::vector<unsigned char> bytes = read_bytes(full);
    bytes.resize(bytes.size() / 2);
    const std::string cut = dir.file("cut." + ext);
    write_bytes(cut, bytes);
    expect_unreadable(file_texture(cut), cut);
  }
  // A PNM header that claims far more pixels than the file holds allocates nothing.
  TextureRef liar;
  liar.name = "liar";
  const std::string header = "P6\n60000 60000\n255\n";
  liar.bytes.assign(header.begin(), header.end());
  liar.bytes.resize(liar.bytes.size() + 100, 7);
  liar.exists = true;
  expect_unreadable(liar, "liar");
}

// ---------------------------------------------------------------------------------------------
// load_tone_image: bad inputs

TEST(LoadToneImageBad, MissingFile) {
  TempDir dir;
  const std::string path = dir.file("nope.png");
  expect_unreadable(file_texture(path), path);
  TextureRef nothing;
  nothing.name = "empty";
  expect_unreadable(nothing, "empty");
}

TEST(LoadToneImageBad, TextFileNamedPng) {
  TempDir dir;
  const std::string path = dir.file("text.png");
  std::ofstream(path) << "this is not an image\nat all\n";
  expect_unreadable(file_texture(path), path);
}

TEST(LoadToneImageBad, TruncatedPng) {
  TempDir dir;
  const std::string full = dir.file("full.png");
  std::vector<float> px(64 * 64);
  for (std::size_t k = 0; k < px.size(); ++k) px[k] = static_cast<float>((k * 97 % 256) / 255.0);
  write_image(full, 64, 64, 1, px);
  std::vector<unsigned char> bytes = read_bytes(full);
  ASSERT_GT(bytes.size(), 200u);
  bytes.resize(100);
  const std::string cut = dir.file("cut.png");
  write_bytes(cut, bytes);
  expect_unreadable(file_texture(cut), cut);

  TextureRef embedded;
  embedded.name = "cut embedded";
  embedded.bytes = bytes;
  embedded.format_hint = "png";
  embedded.exists = true;
  expect_unreadable(embedded, "cut embedded");
  embedded.format_hint = "";
  expect_unreadable(embedded, "cut embedded");
}

TEST(LoadToneImageBad, GarbageBytes) {
  TextureRef ref;
  ref.name = "garbage";
  ref.bytes = std::vector<unsigned char>(300, 0xAB);
  ref.exists = true;
  expect_unreadable(ref, "garbage");
  ref.format_hint = "jpg";
  expect_unreadable(ref, "garbage");
}

// ---------------------------------------------------------------------------------------------
// prepare_tones / tone_at

namespace {

// Two triangles sharing an edge over the unit square.
TexturedMesh two_triangles() {
  TexturedMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.corner_uv.resize(2);
  m.has_uv = {0, 0};
  m.triangle_material = {-1, -1};
  m.triangle_part = {0, 0};
  return m;
}

// A 2 x 2 grey texture: top row 0.2, 0.4; bottom row 0.6, 0.8 (sRGB values).
std::string write_2x2(const TempDir& dir, const std::string& name = "tex.png") {
  const std::string path = dir.file(name);
  write_image(path, 2, 2, 1, {51 / 255.0f, 102 / 255.0f, 153 / 255.0f, 204 / 255.0f});
  return path;
}
double grey_tone(double v) { return reference_lightness(v, v, v); }

}  // namespace

TEST(PrepareTones, TextureAndVertexColours) {
  TempDir dir;
  TexturedMesh m = two_triangles();
  m.textures = {file_texture(write_2x2(dir))};
  m.materials = {{"painted", {1, 1, 1, 1}, 0}};
  // Triangle 0 is textured; its corners sit on pixel centres (bottom-left, bottom-right, top-right).
  m.has_uv = {1, 0};
  m.triangle_material = {0, -1};
  m.corner_uv[0] = {{{0.25, 0.25}, {0.75, 0.25}, {0.75, 0.75}}};
  m.vertex_colors = {{0, 0, 0, 1}, {1, 1, 1, 1}, {1, 0, 0, 1}, {0, 0, 1, 1}};

  const MeshTones tones = prepare_tones(m);
  EXPECT_TRUE(tones.warnings.empty()) << tones.warnings.front();
  ASSERT_EQ(tones.origin.size(), 2u);
  EXPECT_EQ(tones.origin[0], ToneOrigin::texture);
  EXPECT_EQ(tones.origin[1], ToneOrigin::vertex_color);
  EXPECT_EQ(tones.stats.from_texture, 1u);
  EXPECT_EQ(tones.stats.from_vertex_color, 1u);
  EXPECT_EQ(tones.stats.from_base_color, 0u);
  EXPECT_EQ(tones.stats.from_default_grey, 0u);
  ASSERT_EQ(tones.textures.size(), 1u);
  EXPECT_TRUE(tones.textures[0].loaded);
  EXPECT_EQ(tones.textures[0].width, 2);
  EXPECT_EQ(tones.textures[0].height, 2);
  EXPECT_EQ(tones.textures[0].path, m.textures[0].path);
  EXPECT_EQ(tones.textures[0].name, "tex.png");

  // Texture: corners give the pixels, the centroid blends the three pixels bilinearly.
  EXPECT_NEAR(tone_at(tones, m, 0, {1, 0, 0}), grey_tone(0.6), 1e-6);
  EXPECT_NEAR(tone_at(tones, m, 0, {0, 1, 0}), grey_tone(0.8), 1e-6);
  EXPECT_NEAR(tone_at(tones, m, 0, {0, 0, 1}), grey_tone(0.4), 1e-6);
  EXPECT_NEAR(tone_at(tones, m, 0, {0.5, 0.5, 0}), (grey_tone(0.6) + grey_tone(0.8)) / 2, 1e-6);
  EXPECT_NEAR(tone_at_uv(tones, m, 0, {0.25, 0.75}), grey_tone(0.2), 1e-6);

  // Vertex colours: corners 0, 2, 3 are black, red, blue.
  const double red = reference_lightness(1, 0, 0);
  const double blue = reference_lightness(0, 0, 1);
  EXPECT_NEAR(tone_at(tones, m, 1, {1, 0, 0}), 0.0, 1e-9);
  EXPECT_NEAR(tone_at(tones, m, 1, {0, 1, 0}), red, 1e-9);
  EXPECT_NEAR(tone_at(tones, m, 1, {0, 0.5, 0.5}), (red + blue) / 2, 1e-9);
  EXPECT_NEAR(tone_at_uv(tones, m, 1, {0.9, 0.1}), (0.0 + red + blue) / 3, 1e-9);
  EXPECT_THROW(tone_at(tones, m, 2, {1, 0, 0}), std::out_of_range);
}

TEST(PrepareTones, BaseColourAndDefaultGrey) {
  TexturedMesh m = two_triangles();
  m.materials = {{"clay", {0.2, 0.4, 0.6, 1}, -1}};
  m.triangle_material = {0, -1};
  m.has_uv = {1, 1};  // UVs without a texture: the coloured face is as meant, the grey one is warned of
  ToneOptions options;
  options.default_grey = 0.3;
  const MeshTones tones = prepare_tones(m, options);
  ASSERT_EQ(tones.warnings.size(), 1u);
  EXPECT_EQ(tones.warnings[0].rfind("1 of 2 faces have UVs but no material or image to read", 0), 0u) << tones.warnings[0];
  m.has_uv = {1, 0};  // without UVs nothing was expected of the grey face
  EXPECT_TRUE(prepare_tones(m, options).warnings.empty());
  EXPECT_EQ(tones.origin[0], ToneOrigin::base_color);
  EXPECT_EQ(tones.origin[1], ToneOrigin::default_grey);
  EXPECT_EQ(tones.stats.from_base_color, 1u);
  EXPECT_EQ(tones.stats.from_default_grey, 1u);
  EXPECT_EQ(tones.stats.from_texture + tones.stats.from_vertex_color, 0u);
  ASSERT_EQ(tones.material_tone.size(), 1u);
  EXPECT_NEAR(tones.material_tone[0], reference_lightness(0.2, 0.4, 0.6), 1e-12);
  EXPECT_NEAR(tone_at(tones, m, 0, {0.2, 0.3, 0.5}), reference_lightness(0.2, 0.4, 0.6), 1e-12);
  EXPECT_NEAR(tone_at_uv(tones, m, 0, {0.5, 0.5}), reference_lightness(0.2, 0.4, 0.6), 1e-12);
  EXPECT_DOUBLE_EQ(tone_at(tones, m, 1, {0.2, 0.3, 0.5}), 0.3);
  EXPECT_DOUBLE_EQ(tone_at_uv(tones, m, 1, {0.5, 0.5}), 0.3);
  EXPECT_TRUE(tones.vertex_tone.empty());
}

TEST(PrepareTones, NothingAtAllIsDefaultGrey) {
  const TexturedMesh m = two_triangles();
  const MeshTones tones = prepare_tones(m);
  EXPECT_EQ(tones.stats.from_default_grey, 2u);
  EXPECT_DOUBLE_EQ(tone_at(tones, m, 0, {1, 0, 0}), 0.5);
  EXPECT_DOUBLE_EQ(tone_at(tones, m, 1, {0, 0, 1}), 0.5);
}

TEST(PrepareTones, PriorityTextureOverVertexColourOverBaseColour) {
  TempDir dir;
  TexturedMesh m = two_triangles();
  m.textures = {file_texture(write_2x2(dir))};
  m.materials = {{"textured", {1, 1, 1, 1}, 0}, {"plain", {0.1, 0.1, 0.1, 1}, -1}};
  m.has_uv = {1, 1};
  m.triangle_material = {0, 1};
  m.vertex_colors.assign(4, {1, 1, 1, 1});
  const MeshTones tones = prepare_tones(m);
  EXPECT_EQ(tones.origin[0], ToneOrigin::texture);
  EXPECT_EQ(tones.origin[1], ToneOrigin::vertex_color);  // material without texture
  EXPECT_NEAR(tone_at(tones, m, 1, {0.3, 0.3, 0.4}), 1.0, 1e-9);
}

TEST(PrepareTones, MissingTextureFallsBackToBaseColour) {
  TempDir dir;
  TexturedMesh m = two_triangles();
  TextureRef missing = file_texture(dir.file("gone.png"));
  ASSERT_FALSE(missing.exists);
  const std::string garbage_path = dir.file("garbage.png");
  std::ofstream(garbage_path) << "not a png";
  TextureRef garbage = file_texture(garbage_path);
  ASSERT_TRUE(garbage.exists);
  m.textures = {missing, garbage};
  m.materials = {{"wood", {0.8, 0.6, 0.4, 1}, 0}, {"stone", {0.3, 0.3, 0.3, 1}, 1}};
  m.has_uv = {1, 1};
  m.triangle_material = {0, 1};

  MeshTones tones;
  ASSERT_NO_THROW(tones = prepare_tones(m));
  EXPECT_EQ(tones.origin[0], ToneOrigin::base_color);
  EXPECT_EQ(tones.origin[1], ToneOrigin::base_color);
  EXPECT_EQ(tones.stats.from_base_color, 2u);
  EXPECT_FALSE(has_pixels(tones.material_images[0]));
  EXPECT_FALSE(has_pixels(tones.material_images[1]));
  EXPECT_NEAR(tone_at(tones, m, 0, {1, 0, 0}), reference_lightness(0.8, 0.6, 0.4), 1e-12);
  ASSERT_EQ(tones.warnings.size(), 2u);
  for (const auto& [w, texture, material] :
       {std::tuple{tones.warnings[0], "gone.png", "wood"},
        std::tuple{tones.warnings[1], "garbage.png", "stone"}}) {
    EXPECT_EQ(w.rfind(std::string("texture ") + texture + ": ", 0), 0u) << w;
    EXPECT_NE(w.find(std::string("; material ") + material + " uses its base colour"),
              std::string::npos)
        << w;
  }
  ASSERT_EQ(tones.textures.size(), 2u);
  EXPECT_FALSE(tones.textures[0].loaded);
  EXPECT_FALSE(tones.textures[1].loaded);
  EXPECT_EQ(tones.textures[0].width, 0);
}

TEST(PrepareTones, TintDarkensAndUnusedTexturesAreReported) {
  TempDir dir;
  TexturedMesh m = two_triangles();
  m.textures = {file_texture(write_2x2(dir)), file_texture(dir.file("other.png"))};
  write_image(m.textures[1].path, 3, 5, 3, std::vector<float>(45, 0.5f));
  m.textures[1].exists = true;
  // The tint is texture_tint (glTF's factor); base_color alone (OBJ's Kd) does not tint.
  m.materials = {{"white", {1, 1, 1, 1}, 0, {1, 1, 1, 1}}, {"dark", {0.2, 0.2, 0.2, 1}, 0, {0.5, 0.5, 0.5, 1}},
                 {"kd", {0.5, 0.5, 0.5, 1}, 0, {1, 1, 1, 1}}};
  m.has_uv = {1, 1};
  m.triangle_material = {0, 1};
  m.corner_uv[0] = m.corner_uv[1] = {{{0.25, 0.25}, {0.75, 0.25}, {0.75, 0.75}}};
  const MeshTones tones = prepare_tones(m);
  EXPECT_TRUE(tones.warnings.empty());
  EXPECT_EQ(tones.stats.from_texture, 2u);
  for (double b : {0.0, 0.3, 1.0}) {
    const std::array<double, 3> w{b, 1 - b, 0};
    EXPECT_LT(tone_at(tones, m, 1, w), tone_at(tones, m, 0, w) - 0.05);
  }
  // The tinted pixel is the tone of the stored colour times the tint.
  EXPECT_NEAR(tone_at(tones, m, 1, {1, 0, 0}), grey_tone(0.6 * 0.5), 1e-6);
  EXPECT_NEAR(tone_at(tones, m, 0, {1, 0, 0}), grey_tone(0.6), 1e-6);
  m.triangle_material = {2, 2};
  const MeshTones untinted = prepare_tones(m);
  EXPECT_NEAR(tone_at(untinted, m, 0, {1, 0, 0}), grey_tone(0.6), 1e-6);
  // The texture no material uses is still read, for its size.
  ASSERT_EQ(tones.textures.size(), 2u);
  EXPECT_TRUE(tones.textures[0].loaded);
  EXPECT_TRUE(tones.textures[1].loaded);
  EXPECT_EQ(tones.textures[1].width, 3);
  EXPECT_EQ(tones.textures[1].height, 5);
}

TEST(PrepareTones, EmbeddedTextureAndToneSource) {
  TempDir dir;
  TexturedMesh m = two_triangles();
  TextureRef embedded;
  embedded.name = "image 0";
  embedded.bytes = read_bytes(write_2x2(dir));
  embedded.format_hint = "png";
  embedded.exists = true;
  m.textures = {embedded};
  m.materials = {{"m", {1, 1, 1, 1}, 0}};
  m.has_uv = {1, 1};
  m.triangle_material = {0, 0};
  m.corner_uv[0] = m.corner_uv[1] = {{{0.25, 0.25}, {0.75, 0.25}, {0.75, 0.75}}};
  ToneOptions options;
  options.source = ToneSource::red;
  const MeshTones tones = prepare_tones(m, options);
  EXPECT_EQ(tones.stats.from_texture, 2u);
  EXPECT_TRUE(tones.textures[0].path.empty());
  EXPECT_EQ(tones.textures[0].name, "image 0");
  EXPECT_NEAR(tone_at(tones, m, 1, {0, 1, 0}), 204 / 255.0, 1e-6);  // red channel as stored
}

namespace hatch3d::texture {
namespace {

// Parts of a file without vertex colours get NaN colours from the loader: their faces take
// their material's colour, not white.
TEST(PrepareTones, UncolouredVerticesFallBackToTheMaterial) {
  mesh::TexturedMesh m = two_triangles();
  const double none = std::nan("");
  m.vertex_colors.assign(m.positions.size(), mesh::Rgba{none, none, none, none});
  m.vertex_colors[m.triangles[0][0]] = m.vertex_colors[m.triangles[0][1]] = m.vertex_colors[m.triangles[0][2]] =
      mesh::Rgba{0, 0, 0, 1};
  m.materials = {{"grey", {0.5, 0.5, 0.5, 1}, -1, {1, 1, 1, 1}}};
  m.triangle_material = {0, 0};
  m.has_uv = {0, 0};
  // Triangle 1 shares vertices with triangle 0 only where both are coloured black.
  bool shares_uncoloured = false;
  for (auto v : m.triangles[1]) shares_uncoloured |= std::isnan(m.vertex_colors[v][0]);
  ASSERT_TRUE(shares_uncoloured);
  const MeshTones tones = prepare_tones(m);
  EXPECT_EQ(tones.origin[0], ToneOrigin::vertex_color);
  EXPECT_EQ(tones.origin[1], ToneOrigin::base_color);
  EXPECT_NEAR(tone_at(tones, m, 0, {1.0 / 3, 1.0 / 3, 1.0 / 3}), 0.0, 1e-12);
  EXPECT_NEAR(tone_at(tones, m, 1, {1.0 / 3, 1.0 / 3, 1.0 / 3}), tone_of_color({0.5, 0.5, 0.5, 1}, ToneSource::lightness), 1e-12);
}

}  // namespace
}  // namespace hatch3d::texture

TEST(VerticalProbe, FacesAtTheRayStartAndSharedEdgesAreAlwaysMet) {
  // A flat top at a height made by sums (as layer tops are), split along its diagonal and
  // around a centre vertex; rays start exactly at that height, many exactly on shared edges.
  // Each must meet the top at distance 0 (it used to miss where the interpolated height rounded
  // a hair below, or where both faces' barycentrics rounded below 0 on their shared edge).
  double top = 0;
  for (int k = 0; k < 3; ++k) top += 0.1;  // 0.30000000000000004
  hatch3d::mesh::TexturedMesh m;
  m.positions = {{0, 0, top}, {7.3, 0, top}, {7.3, 7.3, top}, {0, 7.3, top}, {3.1, 4.7, top}, {0, 0, 0}};
  m.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  m.corner_uv.assign(4, {});
  m.has_uv.assign(4, 0);
  m.triangle_material.assign(4, -1);
  const VerticalProbe probe(m);
  std::size_t rays = 0, missed = 0;
  auto ray = [&](double x, double y, bool upward) {
    ++rays;
    const SurfaceHit hit = probe.first_hit(x, y, top, upward);
    if (hit.triangle == kNoTriangle || hit.z != top) ++missed;
  };
  for (int i = 0; i <= 200; ++i) {
    const double t = i / 200.0;
    for (bool up : {true, false}) {
      ray(3.1 * t, 4.7 * t, up);                          // on the edge 0-4
      ray(7.3 + (3.1 - 7.3) * t, 4.7 * t, up);            // on the edge 1-4
      ray(7.3 * t, 7.3 * (1 - t) + 0.0 * t, up);          // across the square
      ray(0.1 + 7.1 * t, 0.1 + 7.1 * std::fmod(t * 7.77, 1.0), up);
    }
  }
  EXPECT_EQ(missed, 0u) << "of " << rays << " rays";
  // A ray starting above the top looking up, or below it looking down, meets nothing.
  EXPECT_EQ(probe.first_hit(1, 1, top + 1e-9, true).triangle, kNoTriangle);
  EXPECT_EQ(probe.first_hit(1, 1, top - 1e-9, false).triangle, kNoTriangle);
  EXPECT_EQ(probe.first_hit(1, 1, top - 1e-9, true).triangle != kNoTriangle, true);
}

TEST(VerticalProbe, CoincidentFacesGoToTheFirstAtAnySize) {
  // A grid of squares at z = 1, every face twice (the copy N faces later), as a doubled scan
  // or a mesh welded from two shells gives: a ray meets both at the same distance, and the
  // answer must be the first face whatever the mesh's size (large meshes build the index in
  // parallel blocks of faces; each cell must still list its faces in index order).
  for (const int side : {8, 130}) {  // 128 and 33,800 faces: 256 and 67,600 with the copies
    hatch3d::mesh::TexturedMesh m;
    for (int j = 0; j <= side; ++j)
      for (int i = 0; i <= side; ++i) m.positions.push_back({0.5 * i, 0.5 * j, 1.0});
    auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (side + 1) + i); };
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    const std::size_t faces = m.triangles.size();
    for (std::size_t t = 0; t < faces; ++t) m.triangles.push_back(m.triangles[t]);
    m.corner_uv.assign(m.triangles.size(), {});
    m.has_uv.assign(m.triangles.size(), 0);
    m.triangle_material.assign(m.triangles.size(), -1);
    const VerticalProbe probe(m);
    std::size_t copies = 0, misses = 0, rays = 0;
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        const double x = 0.5 * i + 0.3, y = 0.5 * j + 0.1;  // inside the first face of the square
        const SurfaceHit hit = probe.first_hit(x, y, 0.0, true);
        ++rays;
        if (hit.triangle == kNoTriangle) ++misses;
        else if (hit.triangle >= faces) ++copies;
      }
    EXPECT_EQ(misses, 0u) << side;
    EXPECT_EQ(copies, 0u) << "of " << rays << " rays, side " << side;
  }
}
