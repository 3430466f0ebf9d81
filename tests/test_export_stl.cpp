// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d_export_stl (apps/tools): the STL the peer slicers read in scripts/bench-pipeline --real
// must be the mesh hatch3d slices. Round trip through `hatch3d info`: the STL gives the same
// triangle count and box as the original with --scale, within the rounding of STL's floats.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "obj_text.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

using test::CliRun;
using test::quoted;

CliRun run_export(const std::string& args) {
  const std::string stem = test::temp_root() + "export_" + test::test_name();
  const std::string out = stem + ".out", err = stem + ".err";
  const int status = std::system((quoted(HATCH3D_EXPORT_STL) + " " + args + " >" + out + " 2>" + err).c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = test::slurp(out);
  r.err = test::slurp(err);
  return r;
}

nlohmann::json info(const std::string& args) {
  const CliRun r = test::run_cli("info -q --no-self-intersections " + args);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

// Exports `mesh` at `scale` and compares what `hatch3d info` sees in both.
void expect_round_trip(const std::string& mesh, const std::string& scale) {
  const std::string stl = test::temp_root() + test::test_name() + ".stl";
  std::filesystem::remove(stl);
  const CliRun r = run_export(quoted(mesh) + " " + quoted(stl) + " --scale " + scale);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json original = info(quoted(mesh) + " --scale " + scale), exported = info(quoted(stl));
  ASSERT_TRUE(original.contains("faces") && exported.contains("faces"));
  EXPECT_EQ(exported["faces"], original["faces"]);
  EXPECT_EQ(exported["format"], "stl");
  // Binary STL: 80 bytes of header, the count, 50 bytes a triangle.
  const std::string bytes = test::slurp(stl);
  ASSERT_GE(bytes.size(), 84u);
  EXPECT_NE(bytes.substr(0, 5), "solid");  // else some readers take it for ASCII
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  EXPECT_EQ(n, original["faces"].get<std::uint32_t>());
  EXPECT_EQ(bytes.size(), 84u + 50u * n);
  // The corners as written (info places a mesh again, so its box alone would not show a file
  // written unplaced): the box of the placed model, centred on x = y = 0 and on z = 0.
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::uint32_t t = 0; t < n && bytes.size() == 84u + 50u * n; ++t) {
    for (int v = 1; v <= 3; ++v) {  // after the normal
      for (int k = 0; k < 3; ++k) {
        float x = 0;
        std::memcpy(&x, bytes.data() + 84 + 50 * t + 12 * v + 4 * k, 4);
        lo[k] = std::min(lo[k], double(x)), hi[k] = std::max(hi[k], double(x));
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    // Only the floats' rounding is left (a few 1e-6 mm at 50 mm).
    EXPECT_NEAR(lo[k], original["bbox_mm"]["min"][k].get<double>(), 1e-4) << k;
    EXPECT_NEAR(hi[k], original["bbox_mm"]["max"][k].get<double>(), 1e-4) << k;
    EXPECT_NEAR(exported["bbox_mm"]["min"][k].get<double>(), original["bbox_mm"]["min"][k].get<double>(), 1e-4) << k;
    EXPECT_NEAR(exported["bbox_mm"]["max"][k].get<double>(), original["bbox_mm"]["max"][k].get<double>(), 1e-4) << k;
  }
  EXPECT_NEAR(original["bbox_mm"]["min"][2].get<double>(), 0.0, 1e-9);  // on the plate, as slice places it
}

TEST(ExportStl, RoundTripKeepsTrianglesAndBoxAfterScale) { expect_round_trip(test::project_data("samples/can/can.obj"), "1.5"); }

// A model away from the origin in the file: the STL holds it where slice puts it (centred on
// x = y = 0, on z = 0), which info's box of the STL alone would not show (it places it again).
TEST(ExportStl, WritesTheModelPlaced) {
  const std::string obj = test::write_temp("off_centre.obj", test::cube_obj({30, -20, 5}, 4, 1));
  expect_round_trip(obj, "2");
  const nlohmann::json placed = info(quoted(obj) + " --scale 2");
  EXPECT_EQ(placed["bbox_mm"]["min"], nlohmann::json::array({-8.0, -8.0, 0.0}));
  EXPECT_EQ(placed["bbox_mm"]["max"], nlohmann::json::array({8.0, 8.0, 16.0}));
}

// A COLLADA file: y up turned to z, its unit and the scale, as in the benchmark (duck x0.025).
TEST(ExportStl, RoundTripOfTheBenchmarksDuck) {
  const std::string duck = test::shared_data("textured/duck/duck.dae");
  HATCH3D_REQUIRE_SHARED(duck);
  expect_round_trip(duck, "0.025");
}

TEST(ExportStl, ErrorsAreOneLineWithExitCode2) {
  const std::string stl = test::temp_root() + test::test_name() + ".stl";
  std::filesystem::remove(stl);
  const CliRun missing = run_export("/nonexistent/mesh.obj " + quoted(stl));
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.err.rfind("error: /nonexistent/mesh.obj: ", 0), 0u) << missing.err;
  EXPECT_EQ(test::count(missing.err, "\n"), 1u) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(stl));
  const CliRun scale = run_export(quoted(test::project_data("samples/cube/cube.obj")) + " " + quoted(stl) + " --scale -1");
  EXPECT_EQ(scale.code, 2);
  EXPECT_EQ(scale.err.rfind("error: --scale: ", 0), 0u) << scale.err;
  EXPECT_FALSE(std::filesystem::exists(stl));
  const CliRun folder = run_export(quoted(test::project_data("samples/cube/cube.obj")) + " /nonexistent/out.stl");
  EXPECT_EQ(folder.code, 2);
  EXPECT_EQ(folder.err.rfind("error: /nonexistent/out.stl: ", 0), 0u) << folder.err;
}

}  // namespace
}  // namespace hatch3d
