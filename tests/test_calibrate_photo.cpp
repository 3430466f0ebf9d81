// SPDX-License-Identifier: GPL-3.0-or-later
// Calibration from photos: the calibration print's markers found, each face rectified, its
// patches averaged. A flat "scan" drawn here with known greys checks the measurement itself; the
// round trip photographs a simulated printer's calibration print in perspective (preview --seen,
// then hatch3d_simulate_photo), fits it, and re-slices with the fit; and every bad photo is one
// line, exit 2, nothing written.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "calibrate/calibrate.h"
#include "calibration_targets.h"
#include "cli_run.h"
#include "core/colour.h"
#include "core/error.h"
#include "render/render.h"
#include "test_paths.h"
#include "texture/texture.h"
#include "tone/tone.h"

namespace hatch3d {
namespace {

// The sRGB byte whose lightness is `l` (L*/100).
std::uint8_t byte_of_lightness(double l) {
  return static_cast<std::uint8_t>(std::lround(255 * colour::linear_to_srgb(colour::luminance_of_lightness(l))));
}

// A flat face "wall" in the plane z = 0 (x right, y down, seen from +z... the markers' corners
// run right and down seen from outside, so outside is -z): two markers 40 mm apart and three
// patches between them, drawn at `ppm` pixels per mm on white with each patch in its grey.
struct Scan {
  calibrate::Layout layout;
  texture::Photo photo;
  std::map<std::string, double> grey;  // each patch's L*/100 as drawn
};

Scan flat_scan(double ppm, bool draw_second_marker = true) {
  Scan s;
  const double margin = 5, side = 6;  // mm; cells of 1 mm
  const int width = static_cast<int>(std::lround((2 * margin + 46) * ppm)), height = static_cast<int>(std::lround((2 * margin + 10) * ppm));
  s.photo.width = width;
  s.photo.height = height;
  s.photo.lightness.assign(static_cast<std::size_t>(width * height), 0.95f);
  s.photo.clipped.assign(s.photo.lightness.size(), 0);
  const auto fill = [&](double x0, double y0, double x1, double y1, double l) {
    for (int j = static_cast<int>(std::lround(y0 * ppm)); j < static_cast<int>(std::lround(y1 * ppm)); ++j)
      for (int i = static_cast<int>(std::lround(x0 * ppm)); i < static_cast<int>(std::lround(x1 * ppm)); ++i)
        s.photo.lightness[static_cast<std::size_t>(j * width + i)] = static_cast<float>(l);
  };
  for (int m = 0; m < 2; ++m) {
    const double x0 = margin + m * 40, y0 = margin + 2;
    calibrate::Marker marker{m, "wall", {{{x0, y0, 0}, {x0 + side, y0, 0}, {x0 + side, y0 + side, 0}, {x0, y0 + side, 0}}}};
    s.layout.markers.push_back(marker);
    if (m == 1 && !draw_second_marker) continue;
    const calibrate::MarkerCells cells = calibrate::marker_cells(m);
    for (int r = 0; r < cells.side; ++r)
      for (int c = 0; c < cells.side; ++c)
        if (!cells.cells[static_cast<std::size_t>(r * cells.side + c)]) fill(x0 + c, y0 + r, x0 + c + 1, y0 + r + 1, 0.1);
  }
  const double greys[] = {0.3, 0.55, 0.8};
  for (int k = 0; k < 3; ++k) {
    const double x0 = margin + 10 + 9 * k, y0 = margin, x1 = x0 + 8, y1 = y0 + 10;
    calibrate::Patch p;
    p.id = "p" + std::to_string(k);
    p.share = k / 2.0;
    p.placed = true;
    p.centre = {(x0 + x1) / 2, (y0 + y1) / 2, 0};
    p.normal = {0, 0, -1};
    p.face = "wall";
    p.corners = {{{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}}};
    s.layout.patches.push_back(p);
    fill(x0, y0, x1, y1, greys[k]);
    s.grey[p.id] = greys[k];
  }
  return s;
}

TEST(CalibrationPhoto, AFlatScanIsRectifiedByItsMarkersAndEachPatchReadsItsGrey) {
  const Scan scan = flat_scan(8);
  const calibrate::PhotoMeasurement m = calibrate::measure_photo(scan.layout, scan.photo, "scan.png");
  ASSERT_EQ(m.markers.size(), 2u);
  ASSERT_EQ(m.measurements.size(), 3u);
  for (const auto& p : m.measurements) EXPECT_NEAR(p.lightness, scan.grey.at(p.id), 1e-6) << p.id;
  ASSERT_EQ(m.faces.size(), 1u);
  EXPECT_TRUE(m.faces[0].measured);
  EXPECT_NEAR(m.faces[0].px_per_mm, 8, 0.2);
  EXPECT_LT(m.faces[0].angle_deg, 10);
  // The regions averaged lie inside their patches, away from the edges: the middle half.
  for (const auto& p : m.patches) {
    const double width = std::hypot(p.region[1][0] - p.region[0][0], p.region[1][1] - p.region[0][1]);
    EXPECT_NEAR(width, 4 * 8, 2) << p.id;
  }
  // The picture of what was measured: the scan's size, the regions drawn in orange.
  const render::Image picture = calibrate::measured_photo_picture(scan.photo, m);
  EXPECT_EQ(picture.width, scan.photo.width);
  bool orange = false;
  for (std::size_t i = 0; i + 2 < picture.pixels.size(); i += 3) orange = orange || (picture.pixels[i] == 255 && picture.pixels[i + 1] == 140);
  EXPECT_TRUE(orange);
}

TEST(CalibrationPhoto, AScanWithAMarkerMissingTooSmallOrOverexposedIsRefusedWithItsReason) {
  const auto reason = [](const calibrate::Layout& layout, const texture::Photo& photo) -> std::string {
    try {
      calibrate::measure_photo(layout, photo, "scan.png");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  {
    const Scan scan = flat_scan(8, false);
    EXPECT_NE(reason(scan.layout, scan.photo).find("marker 1 on the wall face is not found"), std::string::npos)
        << reason(scan.layout, scan.photo);
  }
  {
    // Markers of 6 mm at 4.5 px/mm are found, but the patches have too few pixels.
    const Scan scan = flat_scan(4.5);
    EXPECT_NE(reason(scan.layout, scan.photo).find("too small"), std::string::npos) << reason(scan.layout, scan.photo);
  }
  {
    Scan scan = flat_scan(8);
    for (std::size_t i = 0; i < scan.photo.clipped.size(); ++i) scan.photo.clipped[i] = scan.photo.lightness[i] > 0.7f;
    EXPECT_NE(reason(scan.layout, scan.photo).find("overexposed"), std::string::npos) << reason(scan.layout, scan.photo);
  }
  {
    Scan scan = flat_scan(8);
    std::fill(scan.photo.lightness.begin(), scan.photo.lightness.end(), 0.5f);
    EXPECT_NE(reason(scan.layout, scan.photo).find("no marker found"), std::string::npos) << reason(scan.layout, scan.photo);
  }
  {
    // The layout of another print: its second marker 12 mm from where this one is.
    Scan scan = flat_scan(8);
    for (auto& c : scan.layout.markers[1].corners) c[0] -= 12;
    EXPECT_NE(reason(scan.layout, scan.photo).find("do not lie where the layout puts them"), std::string::npos)
        << reason(scan.layout, scan.photo);
    scan.layout.markers.pop_back();
    EXPECT_NE(reason(scan.layout, scan.photo).find("marker 1 is not on this layout's print"), std::string::npos)
        << reason(scan.layout, scan.photo);
    scan.layout.markers.clear();
    EXPECT_NE(reason(scan.layout, scan.photo).find("no markers"), std::string::npos) << reason(scan.layout, scan.photo);
  }
}

TEST(CalibrationPhoto, LoadPhotoGivesLightnessOfTheSrgbValuesAndMarksClippedPixels) {
  const std::string path = test::out_dir() + "/photo_levels.png";
  std::filesystem::create_directories(test::out_dir());
  render::Image image{3, 1, 3, {byte_of_lightness(0.5), byte_of_lightness(0.5), byte_of_lightness(0.5), 0, 0, 0, 255, 255, 200}};
  render::write_png(path, image);
  const texture::Photo photo = texture::load_photo(path);
  ASSERT_EQ(photo.width, 3);
  EXPECT_FALSE(photo.linear);
  EXPECT_NEAR(photo.lightness[0], 0.5, 0.005);
  EXPECT_NEAR(photo.lightness[1], 0.0, 1e-6);
  EXPECT_EQ(photo.clipped[0], 0);
  EXPECT_EQ(photo.clipped[2], 1);  // red and green at the top of their range
  EXPECT_THROW(texture::load_photo(test::out_dir() + "/no such photo.png"), InputError);
}

// The calibration print at the paper's settings in `dir`, rendered square on to each of its
// eight kinds of surface on a simulated printer, photographed in perspective.
struct PhotoShoot {
  std::string dir;
  static std::string printer() { return test::project_data("calibration/simulated-printer.json"); }
  static std::string simulate_photo() {
    return (std::filesystem::path(HATCH3D_CLI).parent_path().parent_path() / "tools" / "hatch3d_simulate_photo").string();
  }
  static std::string name_of(std::string view) {
    std::replace(view.begin(), view.end(), ',', '_');
    return view;
  }
  std::string layout() const { return dir + "/calib.layout.json"; }

  explicit PhotoShoot(std::string where) : dir(std::move(where)) {
    std::filesystem::create_directories(dir);
    const test::CliRun run = test::run_cli("calibrate print -o " + test::quoted(dir + "/calib.gcode") + " -q");
    EXPECT_EQ(run.code, 0) << run.err;
  }

  // Renders `gcode` from `view` (also measuring each patch straight from the render into
  // BASE.patches.csv); returns BASE (BASE.seen.png the print as seen).
  std::string render(const std::string& gcode, const std::string& tag, const std::string& view) const {
    const std::string base = dir + "/" + tag + "_" + name_of(view);
    const test::CliRun run = test::run_cli("preview " + test::quoted(gcode) + " --compare --printer-curves " + test::quoted(printer()) +
                                           " --measure " + test::quoted(layout()) + " --view " + view + " --px-per-mm 10 -o " +
                                           test::quoted(base + ".png") + " --seen " + test::quoted(base + ".seen.png") + " -q");
    EXPECT_EQ(run.code, 0) << view << ": " << run.err;
    return base;
  }
  // `picture` seen by hatch3d_simulate_photo with `how` (its options) into `photo`.
  static void photo_of(const std::string& picture, const std::string& photo, const std::string& how) {
    EXPECT_EQ(std::system((test::quoted(simulate_photo()) + " " + test::quoted(picture) + " " + test::quoted(photo) + " " + how).c_str()), 0);
  }
  // Every view, each photographed with the camera turned a little and the picture scaled; the
  // render's own measurements of all patches into TAG.csv.
  std::vector<std::string> photograph(const std::string& gcode, const std::string& tag) const {
    std::vector<std::string> photos;
    std::string all = "id,L*\n";
    int k = 0;
    for (const std::string view : {"front", "0,30", "0,45", "0,60", "top", "180,-30", "180,-45", "180,-60"}) {
      const std::string base = render(gcode, tag, view);
      const std::string csv = test::slurp(base + ".patches.csv");
      all += csv.substr(csv.find('\n') + 1);
      photo_of(base + ".seen.png", base + ".photo.png",
               "--tilt-x " + std::to_string(3 * k - 10) + " --tilt-y " + std::to_string(7 - 2 * k) + " --scale 1.2");
      photos.push_back(base + ".photo.png");
      ++k;
    }
    std::ofstream(dir + "/" + tag + ".csv") << all;
    return photos;
  }
  std::string fit_command(const std::vector<std::string>& photos, const std::string& out) const {
    std::string command = "calibrate fit --layout " + test::quoted(layout()) + " -o " + test::quoted(out);
    for (const std::string& p : photos) command += " --photo " + test::quoted(p);
    return command;
  }
};

TEST(PhotoRoundTrip, EightPhotosInPerspectiveAreFittedAndTheFitPrintsTheTargetsWithAtMostHalfTheError) {
  const PhotoShoot shoot(test::out_dir());
  const std::vector<std::string> photos = shoot.photograph(shoot.dir + "/calib.gcode", "first");
  const std::string tone_json = shoot.dir + "/tone.json";
  const test::CliRun fit = test::run_cli(shoot.fit_command(photos, tone_json));
  ASSERT_EQ(fit.code, 0) << fit.err;
  EXPECT_NE(fit.err.find("8 curves from 88 measurements"), std::string::npos) << fit.err;
  // Each photo measured the one face its view sees square on, and shows it in its picture.
  for (const std::string& photo : photos) {
    const std::string picture = shoot.dir + "/tone." + std::filesystem::path(photo).stem().string() + ".png";
    EXPECT_TRUE(std::filesystem::exists(picture)) << picture;
    EXPECT_NE(fit.err.find(photo + ": 11 patches on"), std::string::npos) << fit.err;
  }
  // The photos' patches are the render's, through 8 bits, a perspective and its resampling.
  std::map<std::string, double> straight;
  for (const auto& m : calibrate::read_measurements(shoot.dir + "/first.csv")) straight[m.id] = m.lightness;
  const nlohmann::json j = nlohmann::json::parse(test::slurp(tone_json));
  ASSERT_EQ(j.at("residuals").size(), 88u);
  double worst = 0;
  for (const auto& r : j.at("residuals"))
    worst = std::max(worst, std::abs(r.at("measured_lightness").get<double>() - straight.at(r.at("id").get<std::string>())));
  EXPECT_LT(worst, 0.01) << "L*/100";

  // Sliced again with the fit and measured again: each patch against its target.
  ASSERT_EQ(test::run_cli("slice " + test::quoted(shoot.dir + "/calib.obj") + " -o " + test::quoted(shoot.dir + "/again.gcode") +
                          " --calibration " + test::quoted(tone_json) + " -q")
                .code,
            0);
  shoot.photograph(shoot.dir + "/again.gcode", "again");
  const double before = test::mean_patch_error(shoot.layout(), shoot.dir + "/first.csv", 88),
               after = test::mean_patch_error(shoot.layout(), shoot.dir + "/again.csv", 88);
  EXPECT_LE(after, 0.5 * before) << 100 * before << " L* before, " << 100 * after << " after";
}

TEST(PhotoRoundTrip, APhotoOfTheSagSweepGivesTheSagTableItWasPrintedWith) {
  const std::string dir = test::out_dir();
  std::filesystem::create_directories(dir);
  const std::string gcode = dir + "/sweep.gcode", layout = dir + "/sweep.layout.json";
  ASSERT_EQ(test::run_cli("calibrate print --sag-sweep -o " + test::quoted(gcode) + " -q").code, 0);
  // A printer whose beads sag by half their overhang (up to a layer), seen from the front.
  const test::CliRun seen = test::run_cli("preview " + test::quoted(gcode) + " --compare --view front --px-per-mm 10 --sag-ratio 2 -o " +
                                          test::quoted(dir + "/front.png") + " --seen " + test::quoted(dir + "/front.seen.png") + " -q");
  ASSERT_EQ(seen.code, 0) << seen.err;
  PhotoShoot::photo_of(dir + "/front.seen.png", dir + "/front.photo.png", "--tilt-x 6 --tilt-y -5 --scale 1.2");
  const test::CliRun fit = test::run_cli("calibrate fit --layout " + test::quoted(layout) + " --photo " + test::quoted(dir + "/front.photo.png") +
                                         " -o " + test::quoted(dir + "/sag.json"));
  ASSERT_EQ(fit.code, 0) << fit.err;
  EXPECT_NE(fit.err.find("17 patches on front"), std::string::npos) << fit.err;
  const tone::Calibration sag = tone::read_calibration(dir + "/sag.json");
  ASSERT_GE(sag.sag_table.size(), 8u);
  // Within 5 um: the photo reads each band over its middle half, 0.5 mm tall, which the blur of
  // the next bands reaches.
  for (const auto& [z, overhang] : sag.sag_table) EXPECT_NEAR(z, std::min(overhang / 2, 0.1), 0.005) << "overhang " << overhang;
  EXPECT_GE(sag.sag_table.back()[0], 0.095);
}

// A phone's photo: the print some 5800 pixels across, its markers hundreds of pixels (the
// detector's windows are sized for tens: it looks at a smaller copy and refines the corners in the
// whole picture).
TEST(PhotoRoundTrip, APhoneSizedPhotoIsMeasuredAsTheSmallOne) {
  const PhotoShoot shoot(test::out_dir());
  const std::string seen = shoot.render(shoot.dir + "/calib.gcode", "first", "front") + ".seen.png";
  PhotoShoot::photo_of(seen, shoot.dir + "/small.png", "--tilt-x 5 --scale 1.2");
  PhotoShoot::photo_of(seen, shoot.dir + "/large.png", "--tilt-x 5 --scale 8");
  std::map<std::string, std::map<std::string, double>> lightness;
  std::map<std::string, int> markers;
  for (const char* name : {"small", "large"}) {
    const std::string out = shoot.dir + "/" + name + ".json";
    const test::CliRun fit = test::run_cli(shoot.fit_command({shoot.dir + "/" + name + ".png"}, out));
    ASSERT_EQ(fit.code, 0) << name << ": " << fit.err;
    EXPECT_NE(fit.err.find(": 11 patches on wall"), std::string::npos) << fit.err;
    // The front view shows the markers of the wall and of the 60 and 45 degree slopes: at least 6.
    const std::size_t by = fit.err.find(" by ");
    ASSERT_NE(by, std::string::npos) << fit.err;
    markers[name] = std::atoi(fit.err.c_str() + by + 4);
    EXPECT_GE(markers[name], 6) << name << ": " << fit.err;
    const nlohmann::json fitted = nlohmann::json::parse(test::slurp(out));
    for (const auto& r : fitted.at("residuals")) lightness[name][r.at("id").get<std::string>()] = r.at("measured_lightness").get<double>();
  }
  // Markers are found in a copy at most 1600 px across, so the two photos are searched at about
  // the same scale, not the same pixels: one marker at the detector's threshold may go either way
  // (before the copy, the large photo found 2 of 6).
  EXPECT_GE(markers["large"] + 1, markers["small"]);
  ASSERT_EQ(lightness["large"].size(), 11u);
  for (const auto& [id, l] : lightness["small"]) EXPECT_NEAR(lightness["large"].at(id), l, 0.005) << id;
}

TEST(PhotoRoundTrip, BadPhotosAreOneLineExitTwoAndNothingWritten) {
  const PhotoShoot shoot(test::out_dir());
  const auto dir = [&]() { return shoot.dir; };
  const auto printer = []() { return PhotoShoot::printer(); };
  const std::string seen = shoot.render(shoot.dir + "/calib.gcode", "first", "front") + ".seen.png";
  const auto refused = [&](const std::string& photo, const std::string& layout, const std::string& words) {
    const std::string out = dir() + "/bad.json";
    std::filesystem::remove(out);
    const test::CliRun run = test::run_cli("calibrate fit --layout " + test::quoted(layout) + " --photo " + test::quoted(photo) + " -o " +
                                           test::quoted(out));
    EXPECT_EQ(run.code, 2) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_EQ(run.err.rfind("error: " + photo + ": ", 0), 0u) << run.err;
    EXPECT_NE(run.err.find(words), std::string::npos) << run.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_FALSE(std::filesystem::exists(dir() + "/bad." + std::filesystem::path(photo).stem().string() + ".png"));
  };
  const std::string layout = shoot.layout();
  const auto photo_of = [&](const std::string& name, const std::string& how) {
    const std::string path = dir() + "/" + name;
    PhotoShoot::photo_of(seen, path, how);
    return path;
  };
  refused(photo_of("small.png", "--scale 0.25"), layout, "too small");
  refused(photo_of("bright.png", "--gain 3"), layout, "overexposed");
  // A layout whose markers are not where this print has them: the wall's markers moved 3 mm up.
  nlohmann::json other = nlohmann::json::parse(test::slurp(layout));
  for (auto& m : other["markers"])
    if (m["face"] == "wall")
      for (auto& c : m["corners_mm"]) c[2] = c[2].get<double>() + 3;
  std::ofstream(dir() + "/other.layout.json") << other.dump();
  refused(seen, dir() + "/other.layout.json", "do not lie where the layout puts them");
  // A layout without markers (an older file); a picture without the print has none found.
  nlohmann::json bare = nlohmann::json::parse(test::slurp(layout));
  bare.erase("markers");
  std::ofstream(dir() + "/bare.layout.json") << bare.dump();
  refused(seen, dir() + "/bare.layout.json", "no markers");
  render::Image blank{400, 300, 1, std::vector<std::uint8_t>(400 * 300, 128)};
  render::write_png(dir() + "/blank.png", blank);
  refused(dir() + "/blank.png", layout, "no marker found");
  // Seen from 15 degrees up, halfway between the wall and the 60 degree slope: no face square on.
  const std::string oblique = dir() + "/oblique";
  ASSERT_EQ(test::run_cli("preview " + test::quoted(dir() + "/calib.gcode") + " --compare --printer-curves " + test::quoted(printer()) +
                          " --view 0,15 --px-per-mm 10 -o " + test::quoted(oblique + ".png") + " --seen " + test::quoted(oblique + ".seen.png") + " -q")
                .code,
            0);
  refused(oblique + ".seen.png", layout, "no face is seen square on");
}

}  // namespace
}  // namespace hatch3d
