// SPDX-License-Identifier: GPL-3.0-or-later
// Tone calibration: measured patches into curves, and the curves inverted. A printer whose
// surfaces distort tones by known transfer curves (dot gain on walls, less on slopes, more on
// tops) is "measured" with noise; the fit's shares then print the targets within a fraction of the
// error the uncalibrated model makes there.
#include <algorithm>
#include <utility>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibrate/calibrate.h"
#include "hatch/hatch.h"
#include "calibration_targets.h"
#include "cli_run.h"
#include "core/colour.h"
#include "core/error.h"
#include "obj_text.h"
#include "test_paths.h"
#include "tone/tone.h"

namespace hatch3d {
namespace {

constexpr double kDark = 0.21, kLight = 0.95;  // L*/100 of the shipped filaments

// The printer's truth: L*/100 printed with share f on a surface. Yule-Nielsen dot gain (the
// light's path through the beads mixes the filaments less than Murray-Davies: n > 1), stronger on
// walls than on slopes; overhangs sag (the share seen shifts); tops' beads spread (f^1.3). No
// surface is like another, and none is the tone model's Murray-Davies curve (n = 1).
double printed(double f, const tone::Surface& s) {
  const double y_dark = colour::luminance_of_lightness(kDark), y_light = colour::luminance_of_lightness(kLight);
  f = std::clamp(f, 0.0, 1.0);
  double n = 2.5, seen = f;
  if (s.slope_deg <= 0) n = 1.2, seen = std::pow(f, 1.3);
  else if (s.slope_deg < 90 && s.facing_up) n = 1.5 + s.slope_deg / 90;
  else if (s.slope_deg < 90) n = 1.8, seen = 0.05 + 0.9 * f;
  const double y = std::pow(seen * std::pow(y_light, 1 / n) + (1 - seen) * std::pow(y_dark, 1 / n), n);
  return colour::lightness_of_luminance(y);
}

// The printer's truth as curves, `steps` + 1 shares on each surface of the calibration print (the
// wall, 60, 45 and 30 degree slopes up and down, the top).
tone::Calibration printed_curves(int steps) {
  tone::Calibration c;
  for (const auto& [slope, up] : std::vector<std::pair<double, bool>>{
           {90, true}, {0, true}, {30, true}, {45, true}, {60, true}, {30, false}, {45, false}, {60, false}}) {
    tone::CalibrationCurve curve{slope, up, {}, {}};
    for (int k = 0; k <= steps; ++k)
      curve.share.push_back(k / double(steps)), curve.lightness.push_back(printed(k / double(steps), {slope, up}));
    c.curves.push_back(curve);
  }
  return c;
}

// A layout with 11 shares on walls, on 30, 45 and 60 degree slopes facing up and down, and on tops.
calibrate::Layout calibration_layout() {
  calibrate::Layout layout;
  const auto add = [&](const std::string& name, double slope, bool up) {
    for (int k = 0; k <= 10; ++k) layout.patches.push_back({name + "-" + std::to_string(k), slope, up, k / 10.0});
  };
  add("wall", 90, true);
  add("top", 0, true);
  for (const double slope : {30.0, 45.0, 60.0}) {
    add("up" + std::to_string(int(slope)), slope, true);
    add("down" + std::to_string(int(slope)), slope, false);
  }
  return layout;
}

// Each patch measured as the truth says, with a deterministic +-0.4 L* of noise.
std::vector<calibrate::Measurement> measure(const calibrate::Layout& layout) {
  std::vector<calibrate::Measurement> out;
  int k = 0;
  for (const calibrate::Patch& p : layout.patches) {
    const double noise = 0.004 * std::sin(12.9898 * ++k);
    out.push_back({p.id, printed(p.share, {p.slope_deg, p.facing_up}) + noise});
  }
  return out;
}

TEST(Calibration, TheFitsSharesPrintTheTargetsOnEverySurfaceAtLeastTwiceAsWellAsTheModel) {
  const calibrate::Layout layout = calibration_layout();
  const calibrate::Fit fit = calibrate::fit_calibration(layout, measure(layout), "m.csv");
  ASSERT_EQ(fit.calibration.curves.size(), 8u);
  tone::ToneSettings with;
  with.calibration = fit.calibration;
  const tone::ToneMap calibrated(with), model{tone::ToneSettings{}};
  // Surfaces measured and between them (52 degrees up, 75 down, 10 up).
  const std::vector<tone::Surface> surfaces = {{90, true}, {0, true}, {30, true}, {45, false}, {60, true},
                                               {52, true}, {75, false}, {10, true}};
  for (const tone::Surface& s : surfaces) {
    double before = 0, after = 0;
    int n = 0;
    for (double tone = 0.05; tone < 1; tone += 0.05, ++n) {
      // What each asks for, printed on this printer, against what each means to show.
      after += std::abs(printed(calibrated.white_share(tone, s), s) - calibrated.target_lightness(tone));
      before += std::abs(printed(model.white_share(tone, s), s) - model.target_lightness(tone));
    }
    after /= n, before /= n;
    EXPECT_LT(after, 0.5 * before) << "slope " << s.slope_deg << (s.facing_up ? " up" : " down");
    EXPECT_LT(after, s.slope_deg == 52 || s.slope_deg == 75 || s.slope_deg == 10 ? 0.02 : 0.01) << s.slope_deg;
  }
  // The targets are the texture in these filaments, with or without a calibration: the same map.
  for (double tone = 0; tone <= 1; tone += 0.25) EXPECT_EQ(calibrated.target_lightness(tone), model.target_lightness(tone));
}

TEST(Calibration, CurvesAreNonDecreasingThroughNoiseAndDips) {
  calibrate::Layout layout;
  std::vector<calibrate::Measurement> m;
  const double measured[] = {0.20, 0.35, 0.31, 0.50, 0.48, 0.47, 0.70, 0.69, 0.85, 0.90, 0.95};
  for (int k = 0; k <= 10; ++k) {
    layout.patches.push_back({"p" + std::to_string(k), 90, true, k / 10.0});
    m.push_back({"p" + std::to_string(k), measured[k]});
  }
  const calibrate::Fit fit = calibrate::fit_calibration(layout, m, "m.csv");
  ASSERT_EQ(fit.calibration.curves.size(), 1u);
  const auto& l = fit.calibration.curves[0].lightness;
  for (std::size_t i = 1; i < l.size(); ++i) EXPECT_GE(l[i], l[i - 1]) << i;
  // The least-squares monotone fit keeps the mean: pooling moves values, not their sum.
  double sum_measured = 0, sum_fitted = 0;
  for (const auto& r : fit.residuals) sum_measured += r.measured, sum_fitted += r.fitted;
  EXPECT_NEAR(sum_fitted, sum_measured, 0.05);
  // The inverse is monotone too, and hits a lightness within the curve.
  const tone::Surface wall{90, true};
  double last = -1;
  for (double target = 0.25; target < 0.95; target += 0.05) {
    const double f = tone::calibrated_share(fit.calibration, target, wall);
    EXPECT_GE(f, last);
    last = f;
    EXPECT_NEAR(tone::calibrated_lightness(fit.calibration, f, wall), target, 1e-6);
  }
}

// A colorimeter user who measured the walls and the tops only: two curves, the other surfaces
// warned of and following them (a 45 degree slope halfway between the two).
TEST(Calibration, SurfacesNotMeasuredFollowTheMeasuredOnes) {
  const calibrate::Layout layout = calibration_layout();
  std::vector<calibrate::Measurement> some;
  for (const auto& m : measure(layout))
    if (m.id.rfind("wall", 0) == 0 || m.id.rfind("top", 0) == 0) some.push_back(m);
  const calibrate::Fit fit = calibrate::fit_calibration(layout, some, "m.csv");
  ASSERT_EQ(fit.calibration.curves.size(), 2u);
  EXPECT_EQ(fit.warnings.size(), 1u + 6u);  // the patches not measured, then each surface without
  const tone::Surface wall{90, true}, top{0, true}, half{45, false};
  for (const double f : {0.2, 0.5, 0.8}) {
    EXPECT_NEAR(tone::calibrated_lightness(fit.calibration, f, half),
                0.5 * (tone::calibrated_lightness(fit.calibration, f, wall) + tone::calibrated_lightness(fit.calibration, f, top)),
                1e-12);
  }
  EXPECT_THROW(calibrate::fit_calibration(layout, {}, "m.csv"), InputError);
}

TEST(Calibration, TheFileReadsBackAndBadFilesAreInputErrors) {
  const calibrate::Layout layout = calibration_layout();
  const calibrate::Fit fit = calibrate::fit_calibration(layout, measure(layout), "m.csv");
  const std::string path = test::write_temp("tone.json", calibrate::fit_json(fit));
  const tone::Calibration back = tone::read_calibration(path);
  ASSERT_EQ(back.curves.size(), fit.calibration.curves.size());
  for (std::size_t c = 0; c < back.curves.size(); ++c) {
    EXPECT_EQ(back.curves[c].slope_deg, fit.calibration.curves[c].slope_deg);
    EXPECT_EQ(back.curves[c].facing_up, fit.calibration.curves[c].facing_up);
    EXPECT_EQ(back.curves[c].share, fit.calibration.curves[c].share);
    EXPECT_EQ(back.curves[c].lightness, fit.calibration.curves[c].lightness);
  }
  EXPECT_THROW(tone::read_calibration(test::write_temp("nope.json", "{\"format\": \"something else\"}")), InputError);
  EXPECT_THROW(tone::read_calibration(test::write_temp("falls.json",
                                                       "{\"format\": \"hatch3d-tone-calibration\", \"curves\": [{\"slope_deg\": 90, "
                                                       "\"share\": [0, 1], \"lightness\": [0.9, 0.2]}]}")),
               InputError);
  EXPECT_THROW(tone::read_calibration("/no/such/tone.json"), InputError);
  try {
    tone::read_calibration(::testing::TempDir());
    FAIL() << "a folder was read as a calibration";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), ::testing::TempDir());
    EXPECT_NE(e.reason().find("a folder"), std::string::npos) << e.reason();
  }
  EXPECT_THROW(calibrate::read_measurements(::testing::TempDir()), InputError);
}

TEST(Calibration, MeasurementsOfAnotherPrintAndBadLinesAreInputErrors) {
  const calibrate::Layout layout = calibration_layout();
  EXPECT_THROW(calibrate::fit_calibration(layout, {{"wall-0", 0.2}, {"not-a-patch", 0.5}}, "m.csv"), InputError);
  // One share measured on a surface is no curve.
  calibrate::Layout two;
  two.patches = {{"a", 90, true, 0.0}, {"b", 90, true, 1.0}};
  EXPECT_THROW(calibrate::fit_calibration(two, {{"a", 0.2}}, "m.csv"), InputError);
  EXPECT_THROW(calibrate::read_measurements(test::write_temp("bad.csv", "id,L*\nwall-0,21\nwall-1,lots\n")), InputError);
  EXPECT_THROW(calibrate::read_measurements(test::write_temp("range.csv", "wall-0,121\n")), InputError);
  const auto ok = calibrate::read_measurements(test::write_temp("ok.csv", "# from the colorimeter\nid,L*\nwall-0, 21.5\n\nwall-1,30\n"));
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_DOUBLE_EQ(ok[0].lightness, 0.215);
  EXPECT_THROW(calibrate::read_layout(test::write_temp("dup.json", "{\"format\": \"hatch3d-calibration-layout\", \"patches\": "
                                                                   "[{\"id\": \"a\", \"slope_deg\": 90, \"share\": 0}, "
                                                                   "{\"id\": \"a\", \"slope_deg\": 90, \"share\": 1}]}")),
               InputError);
}

// calibrate print: one compact object (under 60 x 60 mm of bed, under 2 hours at the paper's
// settings) whose 88 patches (11 shares on 8 surfaces) the layout names, and a G-code of it; an
// output folder that does not exist is one line and no file.
// The slope-aware blend has no seam: as a surface turns from facing straight down through a wall
// to facing straight up (through the 80 degree limit of eq. 2 and the wall where the facing
// changes), the offset it gets moves by little for a small turn, from every view the print can be
// made for; and so does the share a calibration asks for, between and beyond its measured slopes.
TEST(SlopeAwareBlend, NoSeamAsASurfaceTurnsThroughEverySlope) {
  hatch::HatchSettings s;
  for (const double view : {std::numeric_limits<double>::quiet_NaN(), 0.0, 35.0, 90.0, -60.0}) {
    s.view_elevation_deg = view;
    for (const double L : {0.1, 0.5, 0.9}) {
      double previous = 0, worst = 0, at = 0;
      for (int k = -1800; k <= 1800; ++k) {
        const double a = k * 0.05 * M_PI / 180;
        const double d = hatch::seen_offset(L, 0.1, {std::cos(a), 0, std::sin(a)}, hatch::Colour::white, s);
        if (k > -1800 && std::abs(d - previous) > worst) worst = std::abs(d - previous), at = k * 0.05;
        previous = d;
      }
      // 0.05 degrees: the steepest part (the sag's kink near a wall) moves it by micrometres.
      EXPECT_LT(worst, 0.004) << "L " << L << ", view " << view << ": a jump of " << worst << " mm at " << at << " deg";
    }
  }
  // A calibration measured at the paper's surfaces: the wall, 60, 45, 30 degrees and the top, up
  // and down, each its own curve.
  const tone::Calibration c = printed_curves(10);
  for (const double target : {0.35, 0.6, 0.85}) {
    double previous = 0, worst = 0, at = 0;
    for (int k = -1800; k <= 1800; ++k) {
      const double a = k * 0.05 * M_PI / 180;
      const double f = tone::calibrated_share(c, target, tone::surface_of_normal({std::cos(a), 0, std::sin(a)}));
      if (k > -1800 && std::abs(f - previous) > worst) worst = std::abs(f - previous), at = k * 0.05;
      previous = f;
    }
    EXPECT_LT(worst, 0.005) << "target " << target << ": the share jumps by " << worst << " at " << at << " deg";
  }
}

TEST(CalibrateCli, PrintWritesACompactObjectItsLayoutAndGcode) {
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string gcode = dir + "/calib.gcode";
  const test::CliRun run = test::run_cli("calibrate print --profile ultimaker3 -o " + test::quoted(gcode) + " --report " +
                                         test::quoted(dir + "/r.json"));
  ASSERT_EQ(run.code, 0) << run.err;
  for (const char* file : {"/calib.obj", "/calib.mtl", "/calib.layout.json"}) EXPECT_TRUE(std::filesystem::exists(dir + file)) << file;
  const calibrate::Layout layout = calibrate::read_layout(dir + "/calib.layout.json");
  ASSERT_EQ(layout.patches.size(), 88u);
  std::map<std::pair<double, bool>, std::set<double>> surfaces;
  for (const auto& p : layout.patches) surfaces[{p.slope_deg, p.facing_up}].insert(p.share);
  EXPECT_EQ(surfaces.size(), 8u);
  for (const auto& [surface, shares] : surfaces) EXPECT_EQ(shares.size(), 11u) << surface.first;
  const nlohmann::json r = nlohmann::json::parse(test::slurp(dir + "/r.json"));
  EXPECT_LT(r.at("estimated_time_s").get<double>(), 2 * 3600);
  const auto& lo = r.at("bounding_box_mm").at("min");
  const auto& hi = r.at("bounding_box_mm").at("max");
  // The part's box (the G-code's box holds the tower too): from the object's own size.
  const nlohmann::json info = nlohmann::json::parse(test::run_cli("info " + test::quoted(dir + "/calib.obj")).out);
  EXPECT_TRUE(info.at("closed").get<bool>());
  EXPECT_TRUE(info.at("manifold").get<bool>());
  const auto& size = info.at("bbox_mm").at("size");
  EXPECT_LT(size.at(0).get<double>(), 60);
  EXPECT_LT(size.at(1).get<double>(), 60);
  EXPECT_LE(hi.at(2).get<double>() - lo.at(2).get<double>(), size.at(2).get<double>() + 1e-6);
  // The fit reads the printed layout: a colorimeter's CSV of every patch makes 8 curves.
  {
    std::ofstream csv(dir + "/m.csv");
    for (const auto& p : layout.patches) csv << p.id << "," << 100 * printed(p.share, {p.slope_deg, p.facing_up}) << "\n";
  }
  const test::CliRun fit = test::run_cli("calibrate fit --layout " + test::quoted(dir + "/calib.layout.json") +
                                         " --measurements " + test::quoted(dir + "/m.csv") + " -o " + test::quoted(dir + "/tone.json"));
  ASSERT_EQ(fit.code, 0) << fit.err;
  EXPECT_EQ(tone::read_calibration(dir + "/tone.json").curves.size(), 8u);
  // The same measurements in two files (two photos, say) fit the same curves.
  {
    std::ifstream all(dir + "/m.csv");
    std::ofstream first(dir + "/m1.csv"), second(dir + "/m2.csv");
    int k = 0;
    for (std::string line; std::getline(all, line); ++k) (k % 2 ? first : second) << line << "\n";
  }
  const test::CliRun two = test::run_cli("calibrate fit --layout " + test::quoted(dir + "/calib.layout.json") + " --measurements " +
                                         test::quoted(dir + "/m1.csv") + " " + test::quoted(dir + "/m2.csv") + " -o " +
                                         test::quoted(dir + "/tone2.json") + " -q");
  ASSERT_EQ(two.code, 0) << two.err;
  const tone::Calibration one_file = tone::read_calibration(dir + "/tone.json"), two_files = tone::read_calibration(dir + "/tone2.json");
  ASSERT_EQ(two_files.curves.size(), one_file.curves.size());
  for (std::size_t c = 0; c < one_file.curves.size(); ++c) EXPECT_EQ(two_files.curves[c].lightness, one_file.curves[c].lightness);
  const test::CliRun nowhere = test::run_cli("calibrate print -o " + test::quoted(dir + "/no/such/calib.gcode"));
  EXPECT_EQ(nowhere.code, 2);
  EXPECT_EQ(std::count(nowhere.err.begin(), nowhere.err.end(), '\n'), 1) << nowhere.err;
}

// End to end: calibrate fit writes the curves; slice --calibration reads them, and its report's
// shares follow them; a missing calibration is one line, exit 2, no G-code.
TEST(CalibrateCli, FitThenSliceWithTheCalibration) {
  const calibrate::Layout layout = calibration_layout();
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string layout_path = dir + "/layout.json", csv = dir + "/m.csv", tone_json = dir + "/tone.json";
  std::ofstream(layout_path) << calibrate::layout_json(layout);
  {
    std::ofstream out(csv);
    out << "id,L*\n";
    for (const auto& m : measure(layout)) out << m.id << "," << 100 * m.lightness << "\n";
  }
  const test::CliRun fit = test::run_cli("calibrate fit --layout " + test::quoted(layout_path) + " --measurements " +
                                         test::quoted(csv) + " -o " + test::quoted(tone_json));
  ASSERT_EQ(fit.code, 0) << fit.err;
  EXPECT_NE(fit.err.find("8 curves from 88 measurements"), std::string::npos) << fit.err;
  const std::string cube = test::project_data("samples/cube/cube.obj");
  const std::string gcode = dir + "/cube.gcode", report = dir + "/cube.json";
  const test::CliRun slice = test::run_cli("slice " + test::quoted(cube) + " -o " + test::quoted(gcode) + " --report " +
                                           test::quoted(report) + " --calibration " + test::quoted(tone_json) + " -q");
  ASSERT_EQ(slice.code, 0) << slice.err;
  const std::string r = test::slurp(report);
  // The report's shares are the walls' calibrated ones: on this printer's walls (n = 2.5) the
  // share that prints a tone's target is found by the curve, not by Murray-Davies.
  const tone::Calibration cal = tone::read_calibration(tone_json);
  tone::ToneSettings with;
  with.calibration = cal;
  const tone::ToneMap calibrated(with);
  const nlohmann::json j = nlohmann::json::parse(r);
  for (const auto& row : j.at("tone").at("white_share_of_tone")) {
    const double tone = row.at("tone").get<double>(), share = row.at("white_share").get<double>();
    EXPECT_DOUBLE_EQ(share, calibrated.white_share(tone)) << tone;
    EXPECT_NEAR(printed(share, {90, true}), calibrated.target_lightness(tone), 0.01) << tone;
  }
  EXPECT_EQ(j.at("settings").at("calibration").get<std::string>(), tone_json);
  // The preview predicts the calibrated printer: its print lightness comes from the curves, and
  // the calibrated print lands within 5 L* of its target on average.
  const test::CliRun preview = test::run_cli("preview " + test::quoted(gcode) + " --compare --view front --px-per-mm 4 -o " +
                                             test::quoted(dir + "/cmp.png") + " -q");
  ASSERT_EQ(preview.code, 0) << preview.err;
  const nlohmann::json m = nlohmann::json::parse(test::slurp(dir + "/cmp.json"));
  EXPECT_EQ(m.at("print_lightness_from").get<std::string>(), "calibration " + tone_json);
  EXPECT_LT(m.at("mae").get<double>(), 0.05);
  // A profile names its calibration beside itself: found from anywhere, recorded with its path.
  const std::string profile_dir = dir + "/printer";
  std::filesystem::create_directories(profile_dir);
  std::filesystem::copy_file(tone_json, profile_dir + "/tone.json");
  std::ofstream(profile_dir + "/mine.json") << "{\"name\": \"mine\", \"settings\": {\"calibration\": \"tone.json\"}}\n";
  const test::CliRun from_profile = test::run_cli("slice " + test::quoted(cube) + " -o " + test::quoted(dir + "/p.gcode") +
                                                  " --profile " + test::quoted(profile_dir + "/mine.json") + " -q");
  ASSERT_EQ(from_profile.code, 0) << from_profile.err;
  EXPECT_NE(test::slurp(dir + "/p.gcode").find(";SETTING calibration = " + profile_dir + "/tone.json"), std::string::npos);
  const test::CliRun missing = test::run_cli("slice " + test::quoted(cube) + " -o " + test::quoted(dir + "/no.gcode") +
                                             " --calibration /no/such/tone.json");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.err.rfind("error: /no/such/tone.json: ", 0), 0u) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/no.gcode"));
}

// The round trip, simulated: a printer whose surfaces show tones by `printed` (its curves given to
// the preview with --printer-curves) prints the calibration object; each view that sees one kind
// of surface square on measures its patches (preview --measure); calibrate fit fits them. The
// object sliced again with the fit and measured the same way shows each patch's target (the
// lightness its tone means in these filaments) with at most half the mean error of the first
// print (8.8 -> 2.5 L* when written; the steep overhangs cannot reach the darkest and lightest
// targets on this printer, and stay at that floor). The sample sphere, seen from the front and from
// above, improves too (9.0 -> 6.0 and 20.9 -> 8.9 L*; asserted: by a fifth at least), less: the
// fit is measured square on, and a sphere seen from one side shows most of its surfaces at a slant.
TEST(CalibrationRoundTrip, ASimulatedPrinterIsMeasuredFittedAndPrintsItsTargetsWithAtMostHalfTheError) {
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string layers = " --set layer_height=0.2 --set first_layer_height=0.2 -q";
  // The printer's truth as curves (21 shares per surface).
  const tone::Calibration truth = printed_curves(20);
  const std::string truth_path = dir + "/truth.json";
  std::ofstream(truth_path) << tone::calibration_json(truth);
  const std::string calib = dir + "/calib.gcode", layout_path = dir + "/calib.layout.json";
  ASSERT_EQ(test::run_cli("calibrate print -o " + test::quoted(calib) + layers).code, 0);
  // Each surface square on: the wall from the front, the up-facing slopes from 30, 45 and 60
  // degrees up, the top from above, the overhangs from behind and below.
  const auto measure_all = [&](const std::string& gcode, const std::string& tag) {
    std::string all = "id,L*\n";
    for (const char* view : {"front", "0,30", "0,45", "0,60", "top", "180,-30", "180,-45", "180,-60"}) {
      std::string name = view;
      std::replace(name.begin(), name.end(), ',', '_');
      const std::string png = dir + "/" + tag + "_" + name + ".png";
      const test::CliRun run = test::run_cli("preview " + test::quoted(gcode) + " --compare --printer-curves " +
                                             test::quoted(truth_path) + " --measure " + test::quoted(layout_path) +
                                             " --view " + view + " --px-per-mm 8 -o " + test::quoted(png) + " -q");
      EXPECT_EQ(run.code, 0) << view << ": " << run.err;
      const std::string csv = test::slurp(dir + "/" + tag + "_" + name + ".patches.csv");
      EXPECT_EQ(test::count(csv, "\n"), 12u) << view << " should measure its surface's 11 patches:\n" << csv;
      all += csv.substr(csv.find('\n') + 1);
    }
    const std::string path = dir + "/" + tag + ".csv";
    std::ofstream(path) << all;
    return path;
  };
  const std::string first = measure_all(calib, "first");
  const test::CliRun fit = test::run_cli("calibrate fit --layout " + test::quoted(layout_path) + " --measurements " +
                                         test::quoted(first) + " -o " + test::quoted(dir + "/tone.json"));
  ASSERT_EQ(fit.code, 0) << fit.err;
  EXPECT_NE(fit.err.find("8 curves from 88 measurements"), std::string::npos) << fit.err;
  // The same object, sliced with the fit.
  ASSERT_EQ(test::run_cli("slice " + test::quoted(dir + "/calib.obj") + " -o " + test::quoted(dir + "/again.gcode") +
                          " --calibration " + test::quoted(dir + "/tone.json") + layers)
                .code,
            0);
  const std::string again = measure_all(dir + "/again.gcode", "again");
  const double before = test::mean_patch_error(layout_path, first, 88), after = test::mean_patch_error(layout_path, again, 88);
  EXPECT_LE(after, 0.5 * before) << 100 * before << " L* before, " << 100 * after << " after";
  // A model that is not the calibration object: better, not as much.
  const std::string sphere = test::project_data("samples/sphere/sphere.obj");
  ASSERT_EQ(test::run_cli("slice " + test::quoted(sphere) + " -o " + test::quoted(dir + "/before.gcode") + layers).code, 0);
  ASSERT_EQ(test::run_cli("slice " + test::quoted(sphere) + " -o " + test::quoted(dir + "/after.gcode") + " --calibration " +
                          test::quoted(dir + "/tone.json") + layers)
                .code,
            0);
  for (const char* view : {"front", "top"}) {
    double error[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const std::string name = std::string(k ? "after" : "before") + "_" + view;
      const test::CliRun run = test::run_cli("preview " + test::quoted(dir + "/" + (k ? "after" : "before") + ".gcode") +
                                             " --compare --printer-curves " + test::quoted(truth_path) + " --view " + view +
                                             " --px-per-mm 6 -o " + test::quoted(dir + "/" + name + ".png") + " -q");
      ASSERT_EQ(run.code, 0) << run.err;
      error[k] = nlohmann::json::parse(test::slurp(dir + "/" + name + ".json")).at("mae").get<double>();
    }
    EXPECT_LT(error[1], 0.8 * error[0]) << view << ": " << 100 * error[0] << " L* before, " << 100 * error[1] << " after";
  }
}

// The sag sweep, simulated: printed, seen from the front by a preview whose beads sag by
// min(overhang / 2, h) (--sag-ratio 2, not the 3.2 the sweep is sliced with), measured and fitted:
// the table says sag = overhang / 2 within 3 um up to a whole 0.1 mm layer, and slicing with it
// gives the hatching that table.
TEST(CalibrationSweep, AMeasuredSweepGivesTheSagTableItWasPrintedWith) {
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string gcode = dir + "/sweep.gcode", layout = dir + "/sweep.layout.json";
  const test::CliRun print = test::run_cli("calibrate print --sag-sweep -o " + test::quoted(gcode));
  ASSERT_EQ(print.code, 0) << print.err;
  EXPECT_NE(test::slurp(gcode).find(";SETTING hatch_blend = sum"), std::string::npos);
  const test::CliRun seen = test::run_cli("preview " + test::quoted(gcode) + " --compare --measure " + test::quoted(layout) +
                                          " --view front --px-per-mm 8 --sag-ratio 2 -o " + test::quoted(dir + "/front.png") + " -q");
  ASSERT_EQ(seen.code, 0) << seen.err;
  const test::CliRun fit = test::run_cli("calibrate fit --layout " + test::quoted(layout) + " --measurements " +
                                         test::quoted(dir + "/front.patches.csv") + " -o " + test::quoted(dir + "/sag.json"));
  ASSERT_EQ(fit.code, 0) << fit.err;
  EXPECT_NE(fit.err.find("sag_table=0:0,"), std::string::npos) << fit.err;
  const tone::Calibration sag = tone::read_calibration(dir + "/sag.json");
  ASSERT_GE(sag.sag_table.size(), 8u);
  EXPECT_TRUE(sag.curves.empty());
  for (const auto& [z, overhang] : sag.sag_table) EXPECT_NEAR(z, std::min(overhang / 2, 0.1), 0.003) << "overhang " << overhang;
  EXPECT_GE(sag.sag_table.back()[0], 0.095);
  // Slicing with it: the hatching's sag model is the table.
  const std::string cube = test::project_data("samples/cube/cube.obj");
  const test::CliRun hatched = test::run_cli("hatch-outlines " + test::quoted(cube) + " --calibration " + test::quoted(dir + "/sag.json") +
                                             " -o " + test::quoted(dir + "/hatched") + " -q");
  ASSERT_EQ(hatched.code, 0) << hatched.err;
  const nlohmann::json h = nlohmann::json::parse(test::slurp(dir + "/hatched/hatched.json"));
  EXPECT_EQ(h.at("settings").at("sag_table").size(), sag.sag_table.size());
  // The tone patches printed next keep that sag (as the setting sag_table), not the curves.
  const test::CliRun patches = test::run_cli("calibrate print -o " + test::quoted(dir + "/calib.gcode") + " --calibration " +
                                             test::quoted(dir + "/sag.json") + " -q");
  ASSERT_EQ(patches.code, 0) << patches.err;
  const std::string g = test::slurp(dir + "/calib.gcode");
  EXPECT_NE(g.find(";SETTING sag_table = " + calibrate::sag_table_setting(sag.sag_table) + "\n"), std::string::npos);
  EXPECT_NE(g.find(";SETTING calibration = \n"), std::string::npos);
}

}  // namespace
}  // namespace hatch3d
