// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d study (src/study and the CLI): each perturbation does what it says, each invariant
// catches a deliberately broken input, crashing and hanging children are recorded, shards merge
// into the unsharded run, and a small end-to-end run over real files has no crash or timeout.
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "cli_run.h"
#include "mesh/mesh.h"
#include "slice/slice.h"
#include "study/study.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using namespace hatch3d;
using hatch3d::test::quoted;
using hatch3d::test::run_cli;
using hatch3d::test::slurp;

namespace {

// A wavy open sheet of (n x n) vertices, 2 (n - 1)^2 triangles, heights spread over a few mm.
mesh::TexturedMesh sheet(int n) {
  mesh::TexturedMesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.positions.push_back({double(i), double(j), 0.0137 * (i * 7 + j * 3) + 0.001 * (i % 3)});
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const auto v = static_cast<std::uint32_t>(j * n + i), w = static_cast<std::uint32_t>(n);
      m.triangles.push_back({v, v + 1, v + w + 1});
      m.triangles.push_back({v, v + w + 1, v + w});
    }
  const std::size_t t = m.triangles.size();
  m.corner_uv.assign(t, {});
  m.has_uv.assign(t, 0);
  m.triangle_material.assign(t, -1);
  m.triangle_part.assign(t, 0);
  return m;
}

double ulp(double x) { return std::nextafter(std::abs(x), std::numeric_limits<double>::infinity()) - std::abs(x); }

std::array<std::uint32_t, 3> reversed(const std::array<std::uint32_t, 3>& t) { return {t[0], t[2], t[1]}; }

// The first nine columns of every line (those that do not vary from run to run).
std::string deterministic_columns(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    std::size_t commas = 0, cut = line.size();
    bool quoted_field = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '"') quoted_field = !quoted_field;
      if (line[i] == ',' && !quoted_field && ++commas == 9) {
        cut = i;
        break;
      }
    }
    out += line.substr(0, cut) + "\n";
  }
  return out;
}

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(hatch3d::test::temp_root()) / ("hatch3d_study_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// A small corpus: the project's cube (OBJ + MTL + texture), a degenerate OFF and an empty one.
std::string small_corpus(const std::string& name) {
  const std::string dir = fresh_dir(name);
  fs::create_directories(fs::path(dir) / "cube");
  for (const char* f : {"cube.obj", "cube.mtl", "cube.png"})
    fs::copy_file(test::project_data(std::string("samples/cube/") + f), fs::path(dir) / "cube" / f);
  std::ofstream(fs::path(dir) / "tetra.off") << "OFF\n4 4 0\n0 0 0\n10 0 0\n0 10 0\n0 0 10\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  std::ofstream(fs::path(dir) / "empty.off");
  std::ofstream(fs::path(dir) / "notes.txt") << "not a mesh\n";
  return dir;
}

std::vector<study::CaseResult> read_results(const std::string& path) {
  return study::read_csv(slurp(path), path);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Perturbations

TEST(StudyPerturb, JitterMovesEveryCoordinateWithinTheBoundAndChangesSomething) {
  const mesh::TexturedMesh before = sheet(12);
  mesh::TexturedMesh after = before;
  const study::PerturbSettings s;
  const auto rep = study::perturb(after, study::Perturbation::jitter, 7, s);
  ASSERT_EQ(after.positions.size(), before.positions.size());
  EXPECT_EQ(after.triangles, before.triangles);
  std::size_t changed = 0;
  for (std::size_t v = 0; v < before.positions.size(); ++v)
    for (int k = 0; k < 3; ++k) {
      const double a = before.positions[v][k], b = after.positions[v][k];
      const double bound = std::max(s.jitter_mm, 2.0 * s.jitter_ulps * std::max(ulp(a), ulp(b)));
      EXPECT_LE(std::abs(b - a), bound) << v << " " << k;
      changed += a != b;
    }
  EXPECT_GT(changed, before.positions.size());  // most of the 3 n coordinates
  EXPECT_GT(rep.vertices_moved, 0u);
  mesh::TexturedMesh again = before;
  study::perturb(again, study::Perturbation::jitter, 7, s);
  EXPECT_EQ(again.positions, after.positions);  // deterministic from the seed
  mesh::TexturedMesh other = before;
  study::perturb(other, study::Perturbation::jitter, 8, s);
  EXPECT_NE(other.positions, after.positions);
}

TEST(StudyPerturb, SnapToPlanesPutsNearbyVerticesExactlyOnTheSlicingPlanes) {
  mesh::TexturedMesh m = sheet(6);
  study::PerturbSettings s;  // planes at 0.05, 0.15, ... (first layer 0.1, plane mid-layer)
  const auto planes = slice::layer_planes(1.0, s.slicing);
  ASSERT_GT(planes.size(), 3u);
  m.positions[0][2] = planes[1].z + 0.0004;  // within 1 % of a layer
  m.positions[1][2] = planes[2].z - 0.0009;
  m.positions[2][2] = planes[2].z + 0.03;  // not near
  m.positions[3][2] = 1.0;                 // the top: keeps the planes of layer_planes(1.0)
  const mesh::TexturedMesh before = m;
  const auto rep = study::perturb(m, study::Perturbation::snap_to_planes, 1, s);
  EXPECT_EQ(m.positions[0][2], planes[1].z);
  EXPECT_EQ(m.positions[1][2], planes[2].z);
  EXPECT_EQ(m.positions[2][2], before.positions[2][2]);
  EXPECT_GE(rep.vertices_moved, 2u);
  const double tol = s.snap_distance_layers * s.slicing.layer_height;
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    EXPECT_EQ(m.positions[v][0], before.positions[v][0]);
    EXPECT_EQ(m.positions[v][1], before.positions[v][1]);
    for (const auto& p : planes) {
      const double d = std::abs(m.positions[v][2] - p.z);
      EXPECT_TRUE(d == 0 || d > tol) << "vertex " << v << " left " << d << " mm from the plane at " << p.z;
    }
  }
}

TEST(StudyPerturb, FlipReversesThatManyFacesAndDuplicateAddsThatMany) {
  const mesh::TexturedMesh before = sheet(21);  // 800 triangles: 1 % is 8
  const std::size_t n = before.triangles.size(), k = study::faces_to_change(n, 0.01);
  EXPECT_EQ(k, 8u);
  mesh::TexturedMesh flipped = before;
  const auto rep = study::perturb(flipped, study::Perturbation::flip_some_faces, 3, {});
  ASSERT_EQ(flipped.triangles.size(), n);
  std::size_t count = 0;
  for (std::size_t t = 0; t < n; ++t) {
    if (flipped.triangles[t] == before.triangles[t]) continue;
    EXPECT_EQ(flipped.triangles[t], reversed(before.triangles[t]));
    ++count;
  }
  EXPECT_EQ(count, k);
  EXPECT_EQ(rep.triangles_flipped, k);

  mesh::TexturedMesh doubled = before;
  const auto dup = study::perturb(doubled, study::Perturbation::duplicate_faces, 3, {});
  ASSERT_EQ(doubled.triangles.size(), n + k);
  EXPECT_EQ(dup.triangles_added, k);
  EXPECT_EQ(doubled.triangle_material.size(), n + k);
  EXPECT_EQ(doubled.corner_uv.size(), n + k);
  std::set<std::array<std::uint32_t, 3>> copies;
  for (std::size_t t = 0; t < n; ++t) EXPECT_EQ(doubled.triangles[t], before.triangles[t]);
  for (std::size_t t = n; t < n + k; ++t) {
    EXPECT_NE(std::find(before.triangles.begin(), before.triangles.end(), doubled.triangles[t]), before.triangles.end());
    copies.insert(doubled.triangles[t]);
  }
  EXPECT_EQ(copies.size(), k);  // distinct triangles copied
}

TEST(StudyPerturb, RotateKeepsDistancesAndScaleStaysWithinItsRange) {
  const mesh::TexturedMesh before = sheet(8);
  auto dist = [](const mesh::Vec3& a, const mesh::Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); };
  mesh::TexturedMesh turned = before;
  study::perturb(turned, study::Perturbation::rotate, 11, {});
  double min_z = 1e300;
  for (const auto& p : turned.positions) min_z = std::min(min_z, p[2]);
  EXPECT_EQ(min_z, 0.0);  // placed on the plate again
  EXPECT_NEAR(dist(turned.positions[0], turned.positions[63]), dist(before.positions[0], before.positions[63]), 1e-9);
  EXPECT_NEAR(dist(turned.positions[5], turned.positions[17]), dist(before.positions[5], before.positions[17]), 1e-9);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    mesh::TexturedMesh scaled = before;
    study::perturb(scaled, study::Perturbation::scale, seed, {});
    const double f = dist(scaled.positions[0], scaled.positions[63]) / dist(before.positions[0], before.positions[63]);
    EXPECT_GE(f, 0.5 - 1e-12);
    EXPECT_LE(f, 2.0 + 1e-12);
  }
}

TEST(StudyPerturb, AWrittenObjReloadsWithTheSameNumbers) {
  mesh::TexturedMesh m = sheet(5);
  study::perturb(m, study::Perturbation::jitter, 5, {});
  const std::string path = fresh_dir("obj") + "/sheet.obj";
  study::write_obj(m, path);
  mesh::LoadOptions raw;
  raw.unit = mesh::Unit::mm;
  raw.up = mesh::UpAxis::z;
  raw.center = false;
  raw.place_on_plate = false;
  const mesh::TexturedMesh back = mesh::load_mesh(path, raw);
  std::set<mesh::Vec3> a(m.positions.begin(), m.positions.end()), b(back.positions.begin(), back.positions.end());
  EXPECT_EQ(a, b);
}

// ---------------------------------------------------------------------------------------------
// Invariants

class StudyInvariants : public ::testing::Test {
 protected:
  void SetUp() override {
    cube = mesh::load_mesh(test::project_data("samples/cube/cube.obj"));
    stack = slice::slice_mesh(cube);
    ASSERT_GT(stack.layers.size(), 3u);
    ASSERT_FALSE(stack.layers[2].loops.empty());
  }
  mesh::TexturedMesh cube;
  slice::LayerStack stack;
};

TEST_F(StudyInvariants, ASliceOfTheCubeHoldsThemAll) { EXPECT_FALSE(study::check_slice(stack, cube)); }

TEST_F(StudyInvariants, ALoopLeftOpenIsCaught) {
  stack.layers[2].loops[0].segments.pop_back();
  const auto b = study::check_slice(stack, cube);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->invariant, "loop-closed");
}

TEST_F(StudyInvariants, ALoopThatSkipsAPointIsCaught) {
  auto& loop = stack.layers[2].loops[0];
  ASSERT_GT(loop.points.size(), 3u);
  // Drop point 1 and segment 1: segment 0's triangle now has to reach point 2.
  loop.points.erase(loop.points.begin() + 1);
  loop.segments.erase(loop.segments.begin() + 1);
  const auto b = study::check_slice(stack, cube);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->invariant, "loop-closed");
}

TEST_F(StudyInvariants, TwoCrossingSegmentsAreCaught) {
  slice::Loop copy = stack.layers[2].loops[0];
  for (auto& p : copy.points) p.xy = {p.xy[0] + 1.5, p.xy[1] + 0.7}, p.halfedge = slice::kNone, p.vertex = slice::kNone;
  stack.layers[2].loops.push_back(copy);
  const auto b = study::check_slice(stack, cube);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->invariant, "segments-cross");
}

TEST_F(StudyInvariants, ANaNPointAndAWrongVolumeAreCaught) {
  slice::LayerStack nan = stack;
  nan.layers[1].loops[0].points[0].xy[0] = std::numeric_limits<double>::quiet_NaN();
  const auto b = study::check_slice(nan, cube);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->invariant, "finite");
  ASSERT_TRUE(cube.report.closed);
  for (auto& layer : stack.layers)
    for (auto& loop : layer.loops) loop.area *= 1.1;
  const auto v = study::check_slice(stack, cube);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->invariant, "volume");
}

TEST(StudyCrossings, ExactTouchingIsAllowedCrossingAndOverlapAreNot) {
  using R = std::vector<std::array<double, 2>>;
  const R a{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_FALSE(study::find_crossing({a}));
  EXPECT_FALSE(study::find_crossing({a, R{{1, 1}, {2, 1}, {2, 2}, {1, 2}}}));  // corners touch
  EXPECT_TRUE(study::find_crossing({a, R{{0.5, 0.5}, {2, 0.5}, {2, 2}, {0.5, 2}}}));
  EXPECT_TRUE(study::find_crossing({R{{0, 0}, {1, 1}, {1, 0}, {0, 1}}}));           // a bow tie
  EXPECT_TRUE(study::find_crossing({a, R{{0.2, 0}, {0.8, 0}, {0.5, -1}}}));        // collinear overlap
  EXPECT_TRUE(study::find_crossing({R{{0, 0}, {2, 0}, {1, 0}, {1, 1}}}));           // folds back on itself
  // 1e-17 off: a double computation of the crossing would call both of these touching.
  EXPECT_TRUE(study::find_crossing({a, R{{0.5, 1e-17}, {0.6, -1}, {0.7, -1}}}));
  EXPECT_FALSE(study::find_crossing({a, R{{0.5, -1e-17}, {0.6, -1}, {0.7, -1}}}));
}

TEST(StudyHatchInvariants, AHoleOutsideItsOuterANaNAndAnOffsetBeyondTheBoundAreCaught) {
  hatch::HatchSettings s;
  hatch::HatchedLayer layer;
  layer.z_bottom = 0.1, layer.z_top = 0.2, layer.z = 0.15;
  hatch::Region r;
  r.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  r.holes = {{{2, 2}, {2, 4}, {4, 4}, {4, 2}}};  // clockwise, inside
  layer.regions = {r};
  layer.stats.offsets_seen = 2;
  layer.stats.min_offset = -0.05, layer.stats.max_offset = 0.15;
  EXPECT_FALSE(study::check_hatch({layer}, s));

  hatch::HatchedLayer outside = layer;
  outside.regions[0].holes = {{{12, 2}, {12, 4}, {14, 4}, {14, 2}}};
  auto b = study::check_hatch({outside}, s);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->invariant, "hole-inside-outer");

  hatch::HatchedLayer nan = layer;
  nan.regions[0].outer[2][1] = std::numeric_limits<double>::quiet_NaN();
  b = study::check_hatch({nan}, s);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->invariant, "finite");

  hatch::HatchedLayer wound = layer;
  std::reverse(wound.regions[0].outer.begin(), wound.regions[0].outer.end());
  b = study::check_hatch({wound}, s);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->invariant, "region-orientation");

  hatch::HatchedLayer far = layer;
  far.stats.max_offset = study::offset_bound(s, 0.1) * 1.01;
  b = study::check_hatch({far}, s);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->invariant, "offset-bound");
  // The defaults (hatch_blend seen): C + half of the search range, (2 (h tan 80 deg + h) + A h) / 2.
  EXPECT_NEAR(study::offset_bound(s, 0.1), 0.1 + 0.5 * (2 * (0.1 * std::tan(80 * M_PI / 180) + 0.1) + 0.16), 1e-12);
  // The paper's sum: C + a + k h/2 tan(80 deg).
  hatch::HatchSettings sum = s;
  sum.blend = hatch::Blend::sum;
  EXPECT_NEAR(study::offset_bound(sum, 0.1), 0.1 + 0.08 + 0.95 * 0.05 * std::tan(80 * M_PI / 180), 1e-12);
}

TEST(StudyToolpathInvariants, ANaNInAPathIsCaught) {
  toolpath::LayerPlan plan;
  plan.z = 0.2, plan.height = 0.1;
  toolpath::Path p;
  p.points = {{0, 0}, {1, 0}, {1, 1}};
  p.width = {0.4, 0.4};
  p.speed = {20, 20};
  plan.paths = {p};
  EXPECT_FALSE(study::check_toolpaths({plan}));
  plan.paths[0].points[1][0] = std::numeric_limits<double>::quiet_NaN();
  const auto b = study::check_toolpaths({plan});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->invariant, "finite");
}

TEST(StudyGcodeInvariants, OurOwnReaderFindsANaN) {
  const std::string dir = fresh_dir("gcode");
  std::ofstream(dir + "/ok.gcode") << ";FLAVOR:Marlin\nG1 Z0.2 F600\nG1 X1 Y2 E0.5 F1200 ; a comment with nan\n";
  std::ofstream(dir + "/nan.gcode") << "G1 Z0.2\nG1 X1 Y2 E0.5\nG1 Xnan Y2 E1\n";
  EXPECT_FALSE(study::check_gcode_text(dir + "/ok.gcode"));
  const auto b = study::check_gcode_text(dir + "/nan.gcode");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->invariant, "gcode-finite");
}

// ---------------------------------------------------------------------------------------------
// Child processes, CSV, shards

TEST(StudyChildren, ACrashAndAHangAreRecordedAndTheParentCarriesOn) {
  const std::string dir = fresh_dir("children");
  auto job = [&](const std::string& name, const std::string& flag) {
    study::ChildJob j;
    j.argv = {HATCH3D_CLI, "study-case", "--mesh", test::project_data("samples/cube/cube.obj"), "--stages", "load",
              "--result", dir + "/" + name + ".protocol", "--work", dir + "/" + name};
    if (!flag.empty()) j.argv.push_back(flag);
    j.stderr_path = dir + "/" + name + ".err";
    return j;
  };
  study::ChildLimits limits;
  limits.timeout_s = 2;
  limits.jobs = 3;
  const auto outcomes = study::run_children({job("crash", "--crash-for-test"), job("hang", "--hang-for-test"), job("ok", "")}, limits);
  ASSERT_EQ(outcomes.size(), 3u);
  EXPECT_FALSE(outcomes[0].exited);
  EXPECT_EQ(outcomes[0].signal, SIGSEGV);
  EXPECT_TRUE(outcomes[1].timed_out);
  EXPECT_TRUE(outcomes[2].exited);
  EXPECT_EQ(outcomes[2].exit_code, 0);
  EXPECT_GT(outcomes[2].peak_rss_mb, 1.0);
  const study::Case c{"cube.obj", study::Perturbation::none, 0, 1};
  const auto crash = study::classify(c, slurp(dir + "/crash.protocol"), outcomes[0], slurp(dir + "/crash.err"));
  EXPECT_EQ(crash.result, study::Result::crash);
  ASSERT_TRUE(crash.stage);
  EXPECT_EQ(*crash.stage, study::Stage::load);
  EXPECT_EQ(study::classify(c, slurp(dir + "/hang.protocol"), outcomes[1], "").result, study::Result::timeout);
  const auto ok = study::classify(c, slurp(dir + "/ok.protocol"), outcomes[2], "");
  EXPECT_EQ(ok.result, study::Result::ok);
  EXPECT_GE(ok.stage_s[0], 0.0);
}

TEST(StudyChildren, AMemoryLimitGivesOutOfMemory) {
  study::ChildOutcome o;
  o.exited = true;
  o.exit_code = 4;
  EXPECT_EQ(study::classify({}, "start slice\noom slice\tstd::bad_alloc\n", o, "").result, study::Result::out_of_memory);
  o.exited = false;
  o.signal = SIGABRT;
  EXPECT_EQ(study::classify({}, "start hatch\n", o, "terminate called after throwing an instance of 'std::bad_alloc'").result,
            study::Result::out_of_memory);
  EXPECT_EQ(study::classify({}, "start hatch\n", o, "").result, study::Result::crash);
}

TEST(StudyCases, BothArithmeticsArePairedAndSurviveTheCsv) {
  const auto cases = study::make_cases({"b.obj", "a.off"}, {study::Perturbation::jitter, study::Perturbation::none}, 2, 9,
                                       {Arithmetic::floating_point, Arithmetic::exact});
  ASSERT_EQ(cases.size(), 2u * 2u * 2u * 2u);
  std::vector<study::CaseResult> results;
  for (std::size_t k = 0; k < cases.size(); k += 2) {
    // Sorted with the exact twin first; both twins get the same perturbation seed.
    EXPECT_EQ(cases[k].arithmetic, Arithmetic::exact);
    EXPECT_EQ(cases[k + 1].arithmetic, Arithmetic::floating_point);
    EXPECT_EQ(cases[k].seed, cases[k + 1].seed);
    EXPECT_EQ(cases[k].mesh, cases[k + 1].mesh);
    for (const std::size_t i : {k, k + 1}) {
      study::CaseResult r;
      r.c = cases[i];
      r.result = cases[i].arithmetic == Arithmetic::floating_point && k % 4 == 0 ? study::Result::invariant_broken
                                                                                  : study::Result::ok;
      r.stage = study::Stage::slice;
      r.stage_s.fill(-1);
      results.push_back(r);
    }
  }
  const std::string csv = study::to_csv(results);
  const auto back = study::read_csv(csv, "s.csv");
  ASSERT_EQ(back.size(), results.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].c.arithmetic, results[i].c.arithmetic);
    EXPECT_EQ(back[i].result, results[i].result);
  }
  EXPECT_EQ(study::to_csv(back), csv);
  // The summary puts them side by side: half the double cases broke, none of the exact ones.
  const std::string md = study::summary_markdown(results, "t");
  EXPECT_NE(md.find("## Exact versus double"), std::string::npos) << md;
  EXPECT_NE(md.find("| **all** | 8 | 8 | 0.0 | 500.0 | 0.0 | 500.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| slice | 0 | 4 |"), std::string::npos) << md;
  // A merge refuses a case twice but takes the twins.
  EXPECT_EQ(study::merge_results({back}, {"s.csv"}).size(), results.size());
  EXPECT_THROW(study::merge_results({back, {back[1]}}, {"s.csv", "t.csv"}), InputError);
  // With one arithmetic there is no comparison.
  EXPECT_EQ(study::summary_markdown({results[0]}, "t").find("Exact versus double"), std::string::npos);
}

// The chart counts each non-ok case once by perturbation and once by stage: with the same
// cases in both panels the crash-coloured areas match, and an all-ok study has none.
TEST(StudyChart, EachFailureIsDrawnOnceByPerturbationAndOnceByStage) {
  std::vector<study::CaseResult> results;
  for (const auto& c : study::make_cases({"a.obj", "b.obj"}, {study::Perturbation::none, study::Perturbation::rotate}, 1, 3,
                                         {Arithmetic::exact, Arithmetic::floating_point})) {
    study::CaseResult r;
    r.c = c;
    r.stage = study::Stage::hatch;
    r.result = c.arithmetic == Arithmetic::floating_point && c.perturbation == study::Perturbation::rotate
                   ? study::Result::crash
                   : study::Result::ok;
    results.push_back(r);
  }
  auto crash_pixels = [](const study::Picture& p, int y_from, int y_to) {
    std::size_t n = 0;
    for (int y = y_from; y < y_to; ++y)
      for (int x = 0; x < p.width - 200; ++x) {  // left of the legend
        const std::size_t i = (std::size_t(y) * std::size_t(p.width) + std::size_t(x)) * 3;
        n += p.rgb[i] == 213 && p.rgb[i + 1] == 94 && p.rgb[i + 2] == 0;
      }
    return n;
  };
  const study::Picture chart = study::bar_chart(results);
  ASSERT_EQ(chart.rgb.size(), std::size_t(chart.width) * std::size_t(chart.height) * 3);
  const std::size_t upper = crash_pixels(chart, 0, chart.height / 2), lower = crash_pixels(chart, chart.height / 2, chart.height);
  EXPECT_GT(upper, 1000u);
  EXPECT_EQ(upper, lower);
  for (auto& r : results) r.result = study::Result::ok;
  const study::Picture clean = study::bar_chart(results);
  EXPECT_EQ(crash_pixels(clean, 0, clean.height), 0u);
}

TEST(StudyCli, CrashingChildrenAreRowsOfTheStudyNotItsEnd) {
  const std::string corpus = small_corpus("cli_crash"), out = fresh_dir("cli_crash_out") + "/s.csv";
  const auto r = run_cli("study --corpus " + quoted(corpus) + " --stages load -j 2 --quiet --inject-for-test crash -o " + quoted(out));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto results = read_results(out);
  ASSERT_EQ(results.size(), 3u);  // cube/cube.obj, empty.off, tetra.off; not notes.txt
  for (const auto& c : results) EXPECT_EQ(c.result, study::Result::crash) << c.c.mesh;
  EXPECT_TRUE(fs::exists(fs::path(out).parent_path() / "s.md"));
  EXPECT_TRUE(fs::exists(fs::path(out).parent_path() / "s.png"));
}

TEST(StudyCli, ShardsMergedEqualTheUnshardedRun) {
  const std::string corpus = small_corpus("shards"), out = fresh_dir("shards_out");
  const std::string common = "study --corpus " + quoted(corpus) +
                             " --perturb none,jitter,flip-some-faces --trials 2 --seed 5 --stages load,slice,hatch -j 2 --quiet";
  auto r = run_cli(common + " -o " + quoted(out + "/all.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_cli(common + " --shard 1/2 -o " + quoted(out + "/a.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_cli(common + " --shard 2/2 -o " + quoted(out + "/b.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_cli("study --quiet --merge " + quoted(out + "/b.csv") + " " + quoted(out + "/a.csv") + " -o " + quoted(out + "/merged.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string all = slurp(out + "/all.csv"), merged = slurp(out + "/merged.csv");
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 1 + 3 * 3 * 2);
  EXPECT_EQ(deterministic_columns(merged), deterministic_columns(all));
  EXPECT_EQ(slurp(out + "/merged.md"), slurp(out + "/all.md"));  // counts only: no timings
  EXPECT_NE(slurp(out + "/a.csv"), slurp(out + "/b.csv"));
  for (const auto& c : read_results(out + "/all.csv")) {
    EXPECT_NE(c.result, study::Result::crash) << c.c.mesh << " " << c.message;
    EXPECT_NE(c.result, study::Result::timeout) << c.c.mesh;
    if (c.c.mesh == "empty.off") {
      EXPECT_EQ(c.result, study::Result::diagnostic);
    }
  }
  // The same run again gives the same deterministic columns.
  r = run_cli(common + " -o " + quoted(out + "/again.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(deterministic_columns(slurp(out + "/again.csv")), deterministic_columns(all));
  // Duplicates are refused, and nothing is written.
  r = run_cli("study --quiet --merge " + quoted(out + "/a.csv") + " " + quoted(out + "/a.csv") + " -o " + quoted(out + "/dup.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out + "/dup.csv"));
  EXPECT_FALSE(fs::exists(out + "/dup.md"));
}

TEST(StudyCli, BadInputIsOneLineAndNoOutput) {
  const std::string out = fresh_dir("bad") + "/s.csv";
  for (const std::string args : {"--corpus /nonexistent/corpus", "--corpus . --perturb wobble", "--corpus . --shard 3/2",
                                 "--corpus . --stages load,hatch", "--corpus . --timeout 0",
                                 "--corpus . --arithmetic fuzzy", "--corpus . --arithmetic ,"}) {
    const auto r = run_cli("study " + args + " -o " + quoted(out));
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  const auto help = run_cli("study --help");
  EXPECT_EQ(help.code, 0);
  for (const char* option : {"--corpus", "--perturb", "--trials", "--seed", "--stages", "--arithmetic", "--shard", "--jobs", "--timeout",
                             "--memory", "--output", "--merge", "--quiet"})
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
}

TEST(StudyCli, ASmallRunOverRealFilesHasNoCrashAndNoTimeout) {
  const std::vector<std::string> files = {"geometry/prusa_cylinder.stl",
                                          "textured/boxuv/boxuv.lwo",
                                          "degenerate/cgal/tetra_intersected_by_triangle.off",
                                          "degenerate/cgal/open_cube.off",
                                          "degenerate/openscad/scad_bugs_issue1580-back-to-back.stl",
                                          "degenerate/openscad/scad_bugs_issue1580-zero-area-triangle.stl",
                                          "degenerate/assimp/invalid/empty.off"};
  const std::string corpus = fresh_dir("real");
  for (const auto& f : files) {
    if (!fs::exists(test::shared_data(f))) GTEST_SKIP() << "../shared/data is not there";
    fs::create_directories((fs::path(corpus) / f).parent_path());
    fs::copy_file(test::shared_data(f), fs::path(corpus) / f);
  }
  const std::string out = fresh_dir("real_out");
  auto r = run_cli("study --corpus " + quoted(corpus) +
                   " --perturb none,rotate,snap-to-planes,duplicate-faces --stages load,slice,hatch,toolpath -j 2 --quiet --timeout 240 -o " +
                   quoted(out + "/real.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  auto results = read_results(out + "/real.csv");
  EXPECT_EQ(results.size(), files.size() * 4);
  std::size_t ok = 0;
  for (const auto& c : results) {
    EXPECT_NE(c.result, study::Result::crash) << c.c.mesh << " " << study::to_string(c.c.perturbation) << ": " << c.message;
    EXPECT_NE(c.result, study::Result::timeout) << c.c.mesh << " " << study::to_string(c.c.perturbation);
    EXPECT_NE(c.result, study::Result::invariant_broken)
        << c.c.mesh << " " << study::to_string(c.c.perturbation) << ": " << c.invariant << ": " << c.message;
    ok += c.result == study::Result::ok;
  }
  EXPECT_GE(ok, 8u);
  EXPECT_TRUE(fs::exists(out + "/real.md"));
  EXPECT_GT(fs::file_size(out + "/real.png"), 1000u);
  // The whole pipeline, G-code read back (by printrun's gcoder when it is there), on one small mesh.
  const std::string one = fresh_dir("real_one");
  fs::copy_file(test::shared_data(files[2]), fs::path(one) / "tetra.off");
  r = run_cli("study --corpus " + quoted(one) + " --perturb none,jitter -j 2 --quiet -o " + quoted(out + "/gcode.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  results = read_results(out + "/gcode.csv");
  ASSERT_EQ(results.size(), 2u);
  for (const auto& c : results) {
    EXPECT_EQ(c.result, study::Result::ok) << c.invariant << ": " << c.message;
    ASSERT_TRUE(c.stage);
    EXPECT_EQ(*c.stage, study::Stage::gcode);
    EXPECT_GE(c.stage_s[4], 0.0);
  }
  // An open cube prints nothing of the part: a diagnostic at the G-code stage whose message
  // names the case, not the temporary file it was written to (the CSV is the same every run).
  const std::string open = fresh_dir("real_open");
  fs::copy_file(test::shared_data(files[3]), fs::path(open) / "open_cube.off");
  r = run_cli("study --corpus " + quoted(open) + " --quiet -o " + quoted(out + "/open.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  results = read_results(out + "/open.csv");
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].result, study::Result::diagnostic) << results[0].message;
  EXPECT_EQ(results[0].message.find("hatch3d-study-"), std::string::npos) << results[0].message;
  EXPECT_NE(results[0].message.find("open_cube.off (G-code)"), std::string::npos) << results[0].message;
}
