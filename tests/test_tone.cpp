// SPDX-License-Identifier: GPL-3.0-or-later
// The colour science written once (core/colour.h) and the tone model (tone/tone.h): check values
// from the CIE and sRGB definitions and from the issue's worked numbers, and the property the
// model exists for: the light the eye mixes from the printed share is the target's.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/colour.h"
#include "core/error.h"
#include "tone/tone.h"

namespace hatch3d {
namespace {

using colour::Srgb;

TEST(Colour, CheckValuesOfTheDefinitions) {
  // sRGB: 0.5 encoded is 0.2140 linear; the linear segment below 0.04045.
  EXPECT_NEAR(colour::srgb_to_linear(0.5), 0.214041, 1e-6);
  EXPECT_DOUBLE_EQ(colour::srgb_to_linear(0.04), 0.04 / 12.92);
  // CIE: mid grey Y = 0.18 is L* 49.5; Y = 0.5 is L* 76.07; (6/29)^3 is where the segments meet.
  EXPECT_NEAR(colour::lightness_of_luminance(0.18), 0.49496, 1e-5);
  EXPECT_NEAR(colour::lightness_of_luminance(0.5), 0.76069, 1e-5);
  EXPECT_NEAR(colour::lightness_of_luminance(0.008856452), 0.08, 1e-6);
  EXPECT_DOUBLE_EQ(colour::lightness_of_luminance(0), 0);
  EXPECT_DOUBLE_EQ(colour::lightness_of_luminance(1), 1);
  // The filaments the preview has always drawn: #333333 is L* 21, #f0f0eb L* 95 (the issue's).
  EXPECT_NEAR(100 * colour::lightness_of_luminance(colour::relative_luminance(tone::kDefaultDark)), 21.2, 0.1);
  EXPECT_NEAR(100 * colour::lightness_of_luminance(colour::relative_luminance(tone::kDefaultLight)), 94.7, 0.1);
  // Rec. 709 weights.
  EXPECT_NEAR(colour::relative_luminance({0, 1, 0}), 0.7152, 1e-12);
  EXPECT_NEAR(colour::relative_luminance({1, 1, 1}), 1.0, 1e-12);
}

TEST(Colour, ConversionsAreInversesAndClampTheirInput) {
  for (int i = 0; i <= 1000; ++i) {
    const double x = i / 1000.0;
    EXPECT_NEAR(colour::linear_to_srgb(colour::srgb_to_linear(x)), x, 1e-12) << x;
    EXPECT_NEAR(colour::luminance_of_lightness(colour::lightness_of_luminance(x)), x, 1e-12) << x;
    EXPECT_NEAR(colour::lightness_of_luminance(colour::luminance_of_lightness(x)), x, 1e-12) << x;
  }
  EXPECT_EQ(colour::srgb_to_linear(std::nan("")), 0);
  EXPECT_EQ(colour::srgb_to_linear(-3), 0);
  EXPECT_EQ(colour::lightness_of_luminance(7), 1);
}

TEST(Colour, HexColours) {
  const auto c = colour::parse_hex("#F0f0eB");
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, tone::kDefaultLight);
  EXPECT_EQ(colour::to_hex(*c), "#f0f0eb");
  EXPECT_EQ(colour::parse_hex("333333"), tone::kDefaultDark);
  for (const char* bad : {"", "#", "#33333", "#3333333", "#33333g", "333 33", "##333333", "red"})
    EXPECT_FALSE(colour::parse_hex(bad)) << bad;
  EXPECT_EQ(colour::to_hex({1.2, -1, 0.5}), "#ff0080");
}

TEST(ToneModel, HalfWhiteLooksLikeLStar73AndLStar50NeedsAFifthOfWhite) {
  const tone::ToneMap map;  // #333333 and #f0f0eb, luminance model, filaments range
  // What the eye sees of half of each: the mean of the luminances, L* 73, not the 58 halfway.
  EXPECT_NEAR(100 * colour::lightness_of_luminance(map.luminance_of_share(0.5)), 72.9, 0.2);
  // Clip range: the texture's L* 50 itself, which needs about 18 % white.
  tone::ToneSettings clip;
  clip.range = tone::ToneRange::clip;
  EXPECT_NEAR(tone::ToneMap(clip).white_share(0.5), 0.18, 0.01);
  // Filaments range: 0..100 scaled onto L* 21..95, so 0.5 is L* 58, which needs 27 %.
  EXPECT_NEAR(100 * map.target_lightness(0.5), 0.5 * (21.2 + 94.7), 0.1);
  EXPECT_NEAR(map.white_share(0.5), 0.27, 0.01);
  EXPECT_DOUBLE_EQ(map.white_share(0), 0);
  EXPECT_DOUBLE_EQ(map.white_share(1), 1);
}

// The property: printing the share the model gives, the light the eye mixes (Murray-Davies) has
// the target's lightness, for every tone. The paper's model (share = lightness) misses it by up
// to 15 L* at mid-tones: the defect the luminance model fixes.
TEST(ToneModel, TheMixedLightOfTheShareIsTheTarget) {
  for (const auto range : {tone::ToneRange::filaments, tone::ToneRange::clip}) {
    for (const Srgb dark : {tone::kDefaultDark, Srgb{0.1, 0.05, 0.3}}) {
      tone::ToneSettings s;
      s.range = range;
      s.dark = dark;
      const tone::ToneMap luminance(s);
      s.model = tone::ToneModel::paper;
      const tone::ToneMap paper(s);
      double previous = -1, worst_paper = 0;
      for (int i = 0; i <= 200; ++i) {
        const double t = i / 200.0;
        const double f = luminance.white_share(t);
        EXPECT_GE(f, previous) << "monotone in the tone, at " << t;
        previous = f;
        const double seen = colour::lightness_of_luminance(luminance.luminance_of_share(f));
        EXPECT_NEAR(seen, luminance.target_lightness(t), 1e-9) << t;
        EXPECT_DOUBLE_EQ(paper.white_share(t), t);
        EXPECT_DOUBLE_EQ(paper.target_lightness(t), luminance.target_lightness(t));  // the same target
        worst_paper = std::max(worst_paper,
                               colour::lightness_of_luminance(paper.luminance_of_share(t)) - paper.target_lightness(t));
      }
      if (range == tone::ToneRange::filaments && dark == tone::kDefaultDark) {
        EXPECT_GT(worst_paper, 0.14);
      }
      EXPECT_GT(worst_paper, 0.08);  // always lighter than the target somewhere
    }
  }
}

TEST(ToneModel, RangesAndToneSources) {
  tone::ToneSettings s;
  const tone::ToneMap map(s);
  // Filaments: the whole 0..1 lands between the filaments' L*.
  EXPECT_NEAR(map.target_lightness(0), map.dark_lightness(), 1e-15);
  EXPECT_NEAR(map.target_lightness(1), map.light_lightness(), 1e-15);
  // Clip: L* kept where the filaments reach it.
  s.range = tone::ToneRange::clip;
  const tone::ToneMap clip(s);
  EXPECT_DOUBLE_EQ(clip.target_lightness(0.6), 0.6);
  EXPECT_DOUBLE_EQ(clip.target_lightness(0.05), clip.dark_lightness());
  EXPECT_DOUBLE_EQ(clip.white_share(0.05), 0);
  EXPECT_DOUBLE_EQ(clip.white_share(0.99), 1);
  // A luminance tone is a Y: its lightness first (Y 0.18 is L* 49.5); a channel is a grey value.
  EXPECT_NEAR(tone::lightness_of_tone(0.18, texture::ToneSource::luminance), 0.495, 1e-3);
  EXPECT_NEAR(tone::lightness_of_tone(0.5, texture::ToneSource::red), colour::lightness_of_luminance(0.214041), 1e-6);
  EXPECT_DOUBLE_EQ(tone::lightness_of_tone(0.3, texture::ToneSource::lightness), 0.3);
  EXPECT_DOUBLE_EQ(tone::lightness_of_tone(std::nan(""), texture::ToneSource::lightness), 0);
}

TEST(ToneModel, WhichFilamentIsLightFollowsFromTheColours) {
  EXPECT_EQ(tone::lighter_of(tone::kDefaultDark, tone::kDefaultLight), 1);
  EXPECT_EQ(tone::lighter_of(tone::kDefaultLight, tone::kDefaultDark), 0);
  EXPECT_FALSE(tone::lighter_of(Srgb{0.5, 0.5, 0.5}, Srgb{0.5, 0.5, 0.5}));
  tone::ToneSettings swapped;
  swapped.dark = tone::kDefaultLight;
  swapped.light = tone::kDefaultDark;
  EXPECT_THROW(tone::ToneMap{swapped}, std::invalid_argument);
  EXPECT_EQ(tone::parse_tone_model("paper"), tone::ToneModel::paper);
  EXPECT_EQ(tone::parse_tone_range("clip"), tone::ToneRange::clip);
  try {
    tone::parse_tone_model("Luminance", "--set tone_model=Luminance");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "--set tone_model=Luminance");
  }
}

}  // namespace
}  // namespace hatch3d
