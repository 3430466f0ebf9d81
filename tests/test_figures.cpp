// SPDX-License-Identifier: GPL-3.0-or-later
// scripts/figures --quick end to end: every figure's files exist and are valid pictures (PNG
// signature, IHDR with a size, IEND; SVG read by an XML parser with an <svg> root), the tone
// error table holds finite metrics in range for every row, the vertical-hatching gradient of
// figure 5 correlates positively with its target, and a second run writes the same bytes.
// No wall-clock assertions.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "test_paths.h"

namespace hatch3d::test {
namespace {

namespace fs = std::filesystem;

struct ScriptRun {
  int code = -1;
  std::string out, err;
};

// The repository's scripts/figures (HATCH3D_DATA_DIR is the repository's data/).
std::string script() { return (fs::path(HATCH3D_DATA_DIR).parent_path() / "scripts" / "figures").string(); }

// The build folder that holds apps/hatch3d/hatch3d (and apps/tools/hatch3d_figure_offsets).
std::string build_dir() { return fs::path(HATCH3D_CLI).parent_path().parent_path().parent_path().string(); }

ScriptRun run_figures(const std::string& out, const std::string& extra) {
  const std::string stem = out + ".run";
  const std::string command = quoted(script()) + " --quick --out " + quoted(out) + " --build-dir " +
                              quoted(build_dir()) + " " + extra + " >" + quoted(stem + ".out") + " 2>" +
                              quoted(stem + ".err");
  const int status = std::system(command.c_str());
  ScriptRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(stem + ".out");
  r.err = slurp(stem + ".err");
  return r;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) | (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

// Empty if `path` is a PNG with a signature, a first IHDR chunk of a positive size, and an IEND
// at its end; else what is wrong.
std::string png_problem(const std::string& path) {
  const std::string data = slurp(path);
  if (data.size() < 8 + 25 + 12) return "too short for a PNG";
  if (data.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) != 0) return "no PNG signature";
  if (be32(data, 8) != 13 || data.compare(12, 4, "IHDR") != 0) return "first chunk is not a 13-byte IHDR";
  if (be32(data, 16) == 0 || be32(data, 20) == 0) return "IHDR size is zero";
  if (data.compare(data.size() - 8, 4, "IEND") != 0) return "does not end with IEND";
  return "";
}

// The root element's tag as an XML parser (Python's ElementTree) reads it; empty if it fails.
std::string svg_root(const std::string& path) {
  const std::string out = path + ".root";
  const std::string command =
      "python3 -c 'import sys, xml.etree.ElementTree as E; print(E.parse(sys.argv[1]).getroot().tag)' " + quoted(path) +
      " >" + quoted(out) + " 2>/dev/null";
  if (std::system(command.c_str()) != 0) return "";
  std::string tag = slurp(out);
  while (!tag.empty() && (tag.back() == '\n' || tag.back() == '\r')) tag.pop_back();
  return tag;
}

std::vector<std::string> expected_files() {
  std::vector<std::string> files = {"fig1.png", "fig1.txt", "fig4.png", "fig4.txt", "fig4_skin_lines.svg",
                                    "fig4_skin_lines.png", "fig5.png", "fig5.txt", "fig6.png", "fig6.txt",
                                    "fig7.svg", "fig7.png", "fig7.txt", "fig8.png", "fig8.txt",
                                    "tone_error.md", "tone_error.json", "inputs/fig4/slab.obj",
                                    "inputs/fig4/slab.mtl", "inputs/fig4/gradient.png", "inputs/fig5/box.obj",
                                    "inputs/fig6/sphere.obj", "inputs/fig8/plate_vertical.obj",
                                    "inputs/fig8/plate_diagonal.obj", "inputs/fig8/plate_horizontal.obj",
                                    "inputs/fig8/camera.png", "samples.png", "samples.txt", "fig6_below_target.png"};
  const std::vector<std::string> cases = {"fig4",           "fig5",          "fig6",          "fig8_vertical",
                                          "fig8_diagonal",  "fig8_horizontal", "fig1_holy_grail", "fig1_earth",
                                          "sample_can",     "sample_cube",   "sample_plaque", "sample_sphere"};
  for (const auto& c : cases) {
    for (const char* panel : {"_print", "_luminance_print", "_seen_print", "_plain", "_target", "_compare",
                              "_compare_luminance", "_compare_seen", "_compare_plain"})
      files.push_back(c + panel + std::string(".png"));
  }
  for (const char* view : {"fig5_above", "fig5_rigid", "fig6_below"}) {
    for (const char* panel : {"_print", "_luminance_print", "_seen_print", "_compare", "_compare_luminance",
                              "_compare_seen", "_compare_plain"})
      files.push_back(view + std::string(panel) + ".png");
  }
  return files;
}

void check_lines(const std::string& out) {
  std::vector<std::string> lines;
  std::stringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  const std::vector<std::string> heads = {"fig4: ", "fig5: ", "fig6: ", "fig7: ", "fig8: ", "fig1: ", "samples: ",
                                          "tone_error: "};
  ASSERT_EQ(lines.size(), heads.size()) << out;
  for (std::size_t i = 0; i < heads.size(); ++i) EXPECT_EQ(lines[i].rfind(heads[i], 0), 0u) << lines[i];
}

void check_files(const std::string& dir) {
  for (const auto& name : expected_files()) {
    const std::string p = (fs::path(dir) / name).string();
    ASSERT_TRUE(fs::is_regular_file(p)) << name;
    EXPECT_GT(fs::file_size(p), 0u) << name;
    const std::string ext = fs::path(p).extension().string();
    if (ext == ".png") {
      EXPECT_EQ(png_problem(p), "") << name;
    } else if (ext == ".svg") {
      EXPECT_EQ(svg_root(p), "{http://www.w3.org/2000/svg}svg") << name;
    }
  }
  // Every PNG the script wrote is valid, not only the expected ones.
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() == ".png") {
      EXPECT_EQ(png_problem(entry.path().string()), "") << entry.path();
    }
  }
}

void check_captions(const std::string& dir) {
  for (const char* fig : {"fig1", "fig4", "fig5", "fig6", "fig7", "fig8"}) {
    const std::string text = slurp((fs::path(dir) / (std::string(fig) + ".txt")).string());
    EXPECT_NE(text.find("Figure"), std::string::npos) << fig;
    if (std::string(fig) != "fig7") {
      EXPECT_NE(text.find("layer height 0.2 mm"), std::string::npos) << fig;  // says its settings
    }
  }
  EXPECT_NE(slurp((fs::path(dir) / "fig8.txt").string()).find("CC0"), std::string::npos);  // the image's licence
}

void check_tone_error(const std::string& dir) {
  const nlohmann::json doc = nlohmann::json::parse(slurp((fs::path(dir) / "tone_error.json").string()));
  ASSERT_TRUE(doc["rows"].is_array());
  std::set<std::string> cases;
  for (const auto& row : doc["rows"]) {
    const std::string name = row["case"].get<std::string>();
    cases.insert(name);
    for (const char* which : {"paper", "luminance", "seen", "plain"}) {
      const auto& m = row[which];
      ASSERT_TRUE(m["mae"].is_number()) << name << " " << which;
      const double mae = m["mae"].get<double>();
      EXPECT_TRUE(std::isfinite(mae) && mae >= 0 && mae <= 1) << name << " " << which << " mae " << mae;
      // A print that does not vary at all has no correlation (null): allowed only for the print
      // without hatching, whose top skin can be one colour from edge to edge.
      if (std::string(which) == "plain" && m["correlation"].is_null()) continue;
      ASSERT_TRUE(m["correlation"].is_number()) << name << " " << which;
      const double r = m["correlation"].get<double>();
      EXPECT_TRUE(std::isfinite(r) && r >= -1 && r <= 1) << name << " " << which << " correlation " << r;
    }
    EXPECT_GT(row["time_hatched_s"].get<double>(), 0) << name;
    EXPECT_GT(row["time_plain_s"].get<double>(), 0) << name;
    // Where the physics holds even at --quick's coarse layers and pixels: hatch3d's print made for
    // the view (tone_model=luminance, hatch_blend=seen) at most halves the paper's tone error,
    // seen from the side, from above, from below and from iso.
    static const std::set<std::string> halved = {"fig5",       "fig5_above",     "fig6",       "fig6_below",
                                                 "fig8_vertical", "sample_can", "sample_can_iso", "sample_plaque_iso",
                                                 "sample_sphere", "sample_sphere_iso"};
    if (halved.count(name)) {
      EXPECT_LE(row["seen"]["mae"].get<double>(), 0.5 * row["paper"]["mae"].get<double>()) << name;
    }
    if (name == "fig5") {  // vertical hatching of a gradient follows it, on the whole view and its face
      for (const char* which : {"paper", "luminance", "seen"}) {
        EXPECT_GT(row[which]["correlation"].get<double>(), 0) << which;
        EXPECT_GT(row[which]["class_correlation"].get<double>(), 0) << which;
      }
    }
  }
  for (const char* c : {"fig4", "fig5", "fig5_above", "fig5_rigid", "fig6", "fig6_below", "fig8_vertical",
                        "fig8_diagonal", "fig8_horizontal", "fig1_holy_grail", "fig1_earth", "sample_can",
                        "sample_cube", "sample_plaque", "sample_sphere"}) {
    EXPECT_EQ(cases.count(c), 1u) << c;
  }
  const std::string md = slurp((fs::path(dir) / "tone_error.md").string());
  EXPECT_EQ(count(md, "\n| ") - count(md, "\n| figure |"), doc["rows"].size());  // rows under the header
}

// A second run of some figures writes the same bytes as the first.
void check_same_bytes(const std::string& first, const std::string& again) {
  std::size_t compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(again)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = fs::relative(entry.path(), again).string();
    if (name.rfind("tone_error", 0) == 0) continue;  // covers only the figures of that run
    const std::string other = (fs::path(first) / name).string();
    ASSERT_TRUE(fs::exists(other)) << name;
    EXPECT_TRUE(slurp(entry.path().string()) == slurp(other)) << name << " differs between runs";
    ++compared;
  }
  EXPECT_GT(compared, 10u);
}

// One test for the whole run (ctest runs each test in its own process: the script runs once).
TEST(Figures, QuickRunWritesEveryFigure) {
  HATCH3D_REQUIRE_SHARED(shared_data("images/camera.png"));
  HATCH3D_REQUIRE_SHARED(shared_data("textured/holy_grail"));
  const std::string dir = out_dir();
  const ScriptRun r = run_figures(dir, "");
  ASSERT_EQ(r.code, 0) << r.err;
  {
    SCOPED_TRACE("one line per figure");
    check_lines(r.out);
  }
  {
    SCOPED_TRACE("files");
    check_files(dir);
  }
  {
    SCOPED_TRACE("captions");
    check_captions(dir);
  }
  {
    SCOPED_TRACE("tone_error.json");
    check_tone_error(dir);
  }
  {
    SCOPED_TRACE("same bytes twice");
    const std::string again = out_dir("_again");
    const ScriptRun r2 = run_figures(again, "--only fig4,fig7");
    ASSERT_EQ(r2.code, 0) << r2.err;
    check_same_bytes(dir, again);
  }
}

TEST(Figures, UnknownFigureIsAClearError) {
  const ScriptRun r = run_figures(out_dir(), "--only fig9");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown figure fig9"), std::string::npos) << r.err;
}

TEST(Figures, MissingBinaryIsAClearError) {
  const std::string out = out_dir();
  const std::string command = quoted(script()) + " --quick --out " + quoted(out) + " --build-dir " +
                              quoted(out + "_no_build") + " >/dev/null 2>" + quoted(out + ".err");
  const int status = std::system(command.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1);
  EXPECT_NE(slurp(out + ".err").find("no hatch3d binary"), std::string::npos) << slurp(out + ".err");
}

}  // namespace
}  // namespace hatch3d::test
