// SPDX-License-Identifier: GPL-3.0-or-later
// The slicer: layer planes, the degenerate meshes that break slicers (faces, edges and vertices
// exactly on planes, zero-area and duplicate faces, T-junctions, holes, non-manifold edges,
// overlapping and inverted shells, far coordinates, thin features, no volume at all), the UV and
// normal provenance of every segment, and the real models of ../shared/data sliced whole.
// Expected areas are computed by hand or by an independent convex-section oracle; every loop is
// checked by slice_checks.h (closed, well formed, simple decided exactly, on its mesh edges).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest-spi.h>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/mesh.h"
#include "obj_text.h"
#include "slice/slice.h"
#include "slice_checks.h"
#include "test_paths.h"

namespace hatch3d {
namespace {

using mesh::Vec3;
using slice::kNone;
using slice::LayerStack;
using slice::SliceOptions;
using test::expect_clean;
using test::layer_area;
using test::signed_area;

// A polygon soup written as OBJ text with round-trip precision. Faces are 0-based corner
// lists, counter-clockwise seen from outside.
struct Soup {
  std::vector<Vec3> v;
  std::vector<std::vector<int>> f;
  int add(const Vec3& p) {
    v.push_back(p);
    return static_cast<int>(v.size()) - 1;
  }
  void face(std::vector<int> corners) { f.push_back(std::move(corners)); }
  void append(const Soup& o) {
    const int base = static_cast<int>(v.size());
    v.insert(v.end(), o.v.begin(), o.v.end());
    for (auto c : o.f) {
      for (int& i : c) i += base;
      f.push_back(c);
    }
  }
  std::string obj() const {
    std::string s;
    char line[128];
    for (const Vec3& p : v) {
      std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
      s += line;
    }
    for (const auto& c : f) {
      s += "f";
      for (int i : c) s += " " + std::to_string(i + 1);
      s += "\n";
    }
    return s;
  }
  // OFF text: read by hatch3d's OFF reader, which rounds decimals correctly (as its OBJ reader
  // does; tinyobjloader's parser did not: "0.75" became 0.75000000000000011).
  std::string off() const {
    std::string s = "OFF\n" + std::to_string(v.size()) + " " + std::to_string(f.size()) + " 0\n";
    char line[128];
    for (const Vec3& p : v) {
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", p[0], p[1], p[2]);
      s += line;
    }
    for (const auto& c : f) {
      s += std::to_string(c.size());
      for (int i : c) s += " " + std::to_string(i);
      s += "\n";
    }
    return s;
  }
};

// Vertex i of a box has x from bit 0, y from bit 1, z from bit 2 (as obj_text.h's cube_obj).
constexpr int kBoxQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
enum BoxFace { kBottom, kTop, kFront, kBack, kLeft, kRight };  // front: y = lo, left: x = lo

Soup box(const Vec3& lo, const Vec3& hi, int skip_face = -1) {
  Soup s;
  for (int i = 0; i < 8; ++i) s.add({(i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2]});
  for (int q = 0; q < 6; ++q) {
    if (q != skip_face) s.face({kBoxQuads[q][0], kBoxQuads[q][1], kBoxQuads[q][2], kBoxQuads[q][3]});
  }
  return s;
}

// Apexes at c -/+ r on the z axis, the four equator vertices at height c_z.
Soup octahedron(const Vec3& c, double r) {
  Soup s;
  const int bottom = s.add({c[0], c[1], c[2] - r});
  const int top = s.add({c[0], c[1], c[2] + r});
  const int e[4] = {s.add({c[0] + r, c[1], c[2]}), s.add({c[0], c[1] + r, c[2]}), s.add({c[0] - r, c[1], c[2]}),
                    s.add({c[0], c[1] - r, c[2]})};
  for (int i = 0; i < 4; ++i) {
    s.face({e[i], e[(i + 1) % 4], top});
    s.face({e[(i + 1) % 4], e[i], bottom});
  }
  return s;
}

// A UV sphere: poles on the z axis, `rings` bands of `segments` planar quads.
Soup uv_sphere(const Vec3& c, double r, int segments, int rings) {
  Soup s;
  const int south = s.add({c[0], c[1], c[2] - r});
  std::vector<std::vector<int>> ring(rings - 1);
  for (int k = 1; k < rings; ++k) {
    const double phi = M_PI * k / rings, z = c[2] - r * std::cos(phi), rho = r * std::sin(phi);
    for (int i = 0; i < segments; ++i) {
      const double theta = 2 * M_PI * i / segments;
      ring[k - 1].push_back(s.add({c[0] + rho * std::cos(theta), c[1] + rho * std::sin(theta), z}));
    }
  }
  const int north = s.add({c[0], c[1], c[2] + r});
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    s.face({south, ring[0][j], ring[0][i]});
    for (int k = 0; k + 1 < rings - 1; ++k) s.face({ring[k][i], ring[k][j], ring[k + 1][j], ring[k + 1][i]});
    s.face({north, ring[rings - 2][i], ring[rings - 2][j]});
  }
  return s;
}

// A tower of square antiprisms: level j at z0 + j * h is a square of circumradius radii[j],
// turned by 45 degrees from level j - 1. Every vertex lies on a level; the triangles between
// two levels touch the upper one either in an edge or in a single vertex.
Soup antiprism_tower(double z0, double h, const std::vector<double>& radii) {
  Soup s;
  const std::size_t levels = radii.size();
  std::vector<std::array<int, 4>> p(levels);
  for (std::size_t j = 0; j < levels; ++j) {
    const double r = radii[j], d = r * M_SQRT1_2, z = z0 + h * static_cast<double>(j);
    for (int i = 0; i < 4; ++i) {
      const int q = i % 4;  // angle 90 i (+ 45 on odd levels)
      Vec3 pt = j % 2 == 0 ? Vec3{q == 0 ? r : q == 2 ? -r : 0.0, q == 1 ? r : q == 3 ? -r : 0.0, z}
                           : Vec3{q == 0 || q == 3 ? d : -d, q <= 1 ? d : -d, z};
      p[j][i] = s.add(pt);
    }
  }
  for (std::size_t j = 0; j + 1 < levels; ++j) {
    for (int i = 0; i < 4; ++i) {
      const int k = (i + 1) % 4;
      s.face({p[j][i], p[j][k], p[j + 1][i]});
      s.face({p[j + 1][i], p[j][k], p[j + 1][k]});
    }
  }
  s.face({p[0][3], p[0][2], p[0][1], p[0][0]});
  s.face({p[levels - 1][0], p[levels - 1][1], p[levels - 1][2], p[levels - 1][3]});
  return s;
}

// A box [-1, 1]^2 x [0, 2] whose front face (y = -1) has a window x in [-w, w], z in
// [z0, z1]: an open mesh whose sections between z0 and z1 have a gap of 2 w.
Soup box_with_window(double w, double z0, double z1) {
  Soup s = box({-1, -1, 0}, {1, 1, 2}, kFront);
  const int A = 0, B = 1, C = 5, D = 4;  // front corners (x, z): (-1, 0) (1, 0) (1, 2) (-1, 2)
  const int a = s.add({-w, -1, z0}), b = s.add({w, -1, z0}), c = s.add({w, -1, z1}), d = s.add({-w, -1, z1});
  s.face({A, B, b, a});
  s.face({B, C, c, b});
  s.face({C, D, d, c});
  s.face({D, A, a, d});
  return s;
}

mesh::LoadOptions fast() {
  mesh::LoadOptions o;
  o.check_self_intersections = false;
  return o;
}

// Coordinates exactly as written: no centring, no placing on the plate.
mesh::LoadOptions as_written() {
  mesh::LoadOptions o = fast();
  o.center = false;
  o.place_on_plate = false;
  return o;
}

mesh::TexturedMesh load_text(const std::string& name, const std::string& text, const mesh::LoadOptions& o = fast()) {
  return mesh::load_mesh(test::write_temp(name, text), o);
}

SliceOptions planes(double first, double h, double position) {
  SliceOptions o;
  o.first_layer_height = first;
  o.layer_height = h;
  o.plane_position = position;
  return o;
}

// Independent oracle for convex solids: the section at `plane`, decided as the slicer does (a
// vertex is above when z >= plane), is the convex hull of the crossings of the mesh edges.
// Only triangles whose first corner satisfies `keep` count (to pick one of several solids).
std::vector<std::array<double, 2>> convex_section(const mesh::TexturedMesh& m, double plane,
                                                  const std::function<bool(const Vec3&)>& keep) {
  std::vector<std::array<double, 2>> pts;
  for (const auto& t : m.triangles) {
    if (!keep(m.positions[t[0]])) continue;
    for (int c = 0; c < 3; ++c) {
      const Vec3 &a = m.positions[t[c]], &b = m.positions[t[(c + 1) % 3]];
      const bool above_a = a[2] >= plane, above_b = b[2] >= plane;
      if (above_a == above_b) continue;
      const Vec3& lo = above_a ? b : a;
      const Vec3& hi = above_a ? a : b;
      const double s = (plane - lo[2]) / (hi[2] - lo[2]);
      pts.push_back({lo[0] + s * (hi[0] - lo[0]), lo[1] + s * (hi[1] - lo[1])});
    }
  }
  if (pts.size() < 3) return {};
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  auto cross = [](const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::vector<std::array<double, 2>> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, low = k + 1; i-- > 0;) {
    while (k >= low && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

double polygon_area(const std::vector<std::array<double, 2>>& p) {
  double twice = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % p.size()];
    twice += a[0] * b[1] - a[1] * b[0];
  }
  return twice / 2;
}

// A closed heightfield over unit cells: the top z = h[j][i] at (x, y) = (i, j), each cell split
// along its diagonal from (i, j) to (i + 1, j + 1); a flat bottom at z = 0 and vertical walls
// round the border. Heights must be > 0.
Soup heightfield(const std::vector<std::vector<double>>& h) {
  const int ny = static_cast<int>(h.size()), nx = static_cast<int>(h[0].size());
  Soup s;
  std::vector<std::vector<int>> top(ny, std::vector<int>(nx)), bottom(ny, std::vector<int>(nx));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      top[j][i] = s.add({double(i), double(j), h[j][i]});
      bottom[j][i] = s.add({double(i), double(j), 0.0});
    }
  }
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      s.face({top[j][i], top[j][i + 1], top[j + 1][i + 1]});
      s.face({top[j][i], top[j + 1][i + 1], top[j + 1][i]});
      s.face({bottom[j][i], bottom[j + 1][i + 1], bottom[j][i + 1]});
      s.face({bottom[j][i], bottom[j + 1][i], bottom[j + 1][i + 1]});
    }
  }
  std::vector<std::pair<int, int>> border;  // (i, j), counter-clockwise seen from above
  for (int i = 0; i + 1 < nx; ++i) border.emplace_back(i, 0);
  for (int j = 0; j + 1 < ny; ++j) border.emplace_back(nx - 1, j);
  for (int i = nx - 1; i > 0; --i) border.emplace_back(i, ny - 1);
  for (int j = ny - 1; j > 0; --j) border.emplace_back(0, j);
  for (std::size_t k = 0; k < border.size(); ++k) {
    const auto [ia, ja] = border[k];
    const auto [ib, jb] = border[(k + 1) % border.size()];
    s.face({bottom[ja][ia], bottom[jb][ib], top[jb][ib]});
    s.face({bottom[ja][ia], top[jb][ib], top[ja][ia]});
  }
  return s;
}

// The heightfield's section at `plane` from its geometry alone: in each top triangle, the area
// where the linear height is >= plane (the solid just below the plane), by clipping.
double heightfield_section_area(const std::vector<std::vector<double>>& h, double plane) {
  double area = 0;
  auto clipped = [plane](const std::array<std::array<double, 3>, 3>& t) {
    std::vector<std::array<double, 2>> p;
    for (int c = 0; c < 3; ++c) {
      const auto& a = t[c];
      const auto& b = t[(c + 1) % 3];
      const double da = a[2] - plane, db = b[2] - plane;
      if (da >= 0) p.push_back({a[0], a[1]});
      if ((da >= 0) != (db >= 0)) {
        const double s = da / (da - db);
        p.push_back({a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])});
      }
    }
    return p.size() < 3 ? 0.0 : polygon_area(p);
  };
  for (std::size_t j = 0; j + 1 < h.size(); ++j) {
    for (std::size_t i = 0; i + 1 < h[0].size(); ++i) {
      const double x = double(i), y = double(j);
      const std::array<double, 3> p00{x, y, h[j][i]}, p10{x + 1, y, h[j][i + 1]}, p11{x + 1, y + 1, h[j + 1][i + 1]},
          p01{x, y + 1, h[j + 1][i]};
      area += clipped({p00, p10, p11}) + clipped({p00, p11, p01});
    }
  }
  return area;
}

// Load options that keep the coordinates as written and check for self-intersections (a mesh
// found free of them takes the slicer's fast path).
mesh::LoadOptions as_written_checked() {
  mesh::LoadOptions o = as_written();
  o.check_self_intersections = true;
  return o;
}

// Every layer: loops clean (expect_clean), the exact boundary of a region (polygon.h's
// boundary_problem), none of zero area, and the layer's area the oracle's.
void expect_sections(const LayerStack& s, const mesh::TexturedMesh& m, const std::function<double(double)>& area,
                     double tolerance) {
  expect_clean(s, m);
  for (const auto& layer : s.layers) {
    SCOPED_TRACE("layer " + std::to_string(layer.index) + " z = " + std::to_string(layer.z));
    EXPECT_EQ(test::boundary_problem(layer), "");
    for (const auto& loop : layer.loops) EXPECT_GT(std::abs(signed_area(loop)), tolerance) << "a zero-area loop";
    EXPECT_NEAR(layer_area(layer), area(layer.z), tolerance);
  }
}

[[maybe_unused]] double convex_section_area(const mesh::TexturedMesh& m, double plane,
                                            const std::function<bool(const Vec3&)>& keep = [](const Vec3&) { return true; }) {
  return polygon_area(convex_section(m, plane, keep));
}

// Sutherland-Hodgman: the intersection of two counter-clockwise convex polygons.
std::vector<std::array<double, 2>> clip_convex(std::vector<std::array<double, 2>> subject,
                                               const std::vector<std::array<double, 2>>& clip) {
  for (std::size_t i = 0; i < clip.size() && !subject.empty(); ++i) {
    const auto a = clip[i], b = clip[(i + 1) % clip.size()];
    auto side = [&](const std::array<double, 2>& p) { return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]); };
    std::vector<std::array<double, 2>> out;
    for (std::size_t j = 0; j < subject.size(); ++j) {
      const auto p = subject[j], q = subject[(j + 1) % subject.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) {
        const double t = sp / (sp - sq);
        out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
      }
    }
    subject = std::move(out);
  }
  return subject;
}

// The index of the layer whose plane is exactly z (the tests that need planes through vertices
// assert that such a plane exists before relying on it).
std::size_t layer_at(const LayerStack& s, double z) {
  for (std::size_t k = 0; k < s.layers.size(); ++k)
    if (s.layers[k].z == z) return k;
  return kNone;
}

// ---------------------------------------------------------------------------------------------
// The checks themselves: each rejects what it is there to reject.

slice::Loop loop_of(const std::vector<slice::Vec2>& xy) {
  slice::Loop loop;
  for (const auto& p : xy) {
    slice::OutlinePoint q;
    q.xy = p;
    q.halfedge = 0;
    loop.points.push_back(q);
    loop.segments.push_back({});
    loop.segments.back().triangle = 0;
  }
  loop.area = signed_area(loop);
  return loop;
}

TEST(SliceChecks, RejectBrokenLoops) {
  const auto square = loop_of({{0, 0}, {2, 0}, {2, 2}, {0, 2}});
  EXPECT_TRUE(test::well_formed(square, 1));
  EXPECT_TRUE(test::simple(square));
  EXPECT_DOUBLE_EQ(signed_area(square), 4.0);
  EXPECT_FALSE(test::well_formed(loop_of({{0, 0}, {2, 0}}), 1));
  EXPECT_FALSE(test::well_formed(loop_of({{0, 0}, {2, 0}, {2, 0}, {0, 2}}), 1));
  EXPECT_FALSE(test::well_formed(loop_of({{0, 0}, {2, 0}, {2, 2}, {0, 0}}), 1));
  EXPECT_FALSE(test::well_formed(square, 0)) << "triangle 0 of none";
  auto gap = square;
  gap.segments[1].triangle = kNone;
  EXPECT_FALSE(test::well_formed(gap, 1)) << "no triangle without closed_gap";
  gap.closed_gap = true;
  EXPECT_TRUE(test::well_formed(gap, 1));
  EXPECT_FALSE(test::simple(loop_of({{0, 0}, {1, 1}, {1, 0}, {0, 1}}))) << "bow tie";
  EXPECT_FALSE(test::simple(loop_of({{0, 0}, {2, 0}, {1, 0}, {1, 1}}))) << "fold back";
  EXPECT_FALSE(test::simple(loop_of({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}}))) << "touches itself";
  // A non-adjacent touch by 1 ulp is decided exactly: apart is simple, on the edge is not.
  const double below = std::nextafter(1.0, 0.0);
  EXPECT_TRUE(test::simple(loop_of({{0, 0}, {2, 0}, {2, 1}, {1, below}, {0, 1}})));
  EXPECT_FALSE(test::simple(loop_of({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}})));

  slice::Layer layer;
  layer.loops = {square, loop_of({{0.5, 0.5}, {0.5, 1.5}, {1.5, 1.5}, {1.5, 0.5}})};
  layer.polygons = {{0, {1}}};
  EXPECT_TRUE(test::polygons_consistent(layer));
  layer.polygons = {{0, {}}};
  EXPECT_FALSE(test::polygons_consistent(layer)) << "a loop in no polygon";
  layer.polygons = {{1, {0}}};
  EXPECT_FALSE(test::polygons_consistent(layer)) << "outer clockwise";
  layer.loops[1] = loop_of({{3.5, 0.5}, {3.5, 1.5}, {4.5, 1.5}, {4.5, 0.5}});
  layer.polygons = {{0, {1}}};
  EXPECT_FALSE(test::polygons_consistent(layer)) << "hole outside its outer loop";
}

// The failures `f` reports, intercepted: their messages, one per line.
std::string failures_of(const std::function<void()>& f) {
  ::testing::TestPartResultArray results;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD,
                                                         &results);
    f();
  }
  std::string text;
  for (int i = 0; i < results.size(); ++i) {
    if (results.GetTestPartResult(i).failed()) text += std::string(results.GetTestPartResult(i).message()) + "\n";
  }
  return text;
}

TEST(SliceChecks, RejectWrongProvenance) {
  const auto m = mesh::load_mesh(test::project_data("samples/cube/cube.obj"), fast());  // with UVs
  ASSERT_EQ(m.triangle_count(), 12u);
  const LayerStack good = slice::slice_mesh(m);
  ASSERT_EQ(failures_of([&] { expect_clean(good, m); }), "");
  ASSERT_GT(good.layers.size(), 5u);
  ASSERT_FALSE(good.layers[5].loops.empty());
  auto rejects = [&](const char* what, const std::function<void(slice::Loop&)>& change, const std::string& words) {
    LayerStack s = good;
    change(s.layers[5].loops[0]);
    const std::string text = failures_of([&] { expect_clean(s, m); });
    EXPECT_NE(text.find(words), std::string::npos) << what << " not rejected; failures:\n" << text;
  };
  rejects("a point moved 1e-6 mm", [](slice::Loop& l) { l.points[0].xy[0] += 1e-6; }, "is not at t");
  rejects("a wrong area", [](slice::Loop& l) { l.area += 1e-6; }, "the points enclose");
  rejects("a flipped normal", [](slice::Loop& l) {
    for (double& c : l.segments[0].normal) c = -c;
  }, "normal");
  rejects("a wrong UV", [](slice::Loop& l) { l.segments[0].uv_begin[0] += 1e-6; }, "UV at end 0");
  rejects("the face across the cube", [&m](slice::Loop& l) {
    l.segments[0].triangle = (l.segments[0].triangle + 6) % std::uint32_t(m.triangle_count());
  }, "segment 0");
  rejects("a wrong edge", [](slice::Loop& l) { l.points[1].halfedge = (l.points[1].halfedge + 1) % 36; }, "point 1");
  rejects("a reversed loop", [](slice::Loop& l) {
    std::reverse(l.points.begin(), l.points.end());
    l.area = -l.area;
  }, "");
  rejects("a vertex crossing where no vertex is", [](slice::Loop& l) { l.points[2].vertex = 0; }, "vertex crossing");
}

// ---------------------------------------------------------------------------------------------
// Layer planes and options

TEST(SliceLayers, PlanesFollowTheDocumentedRule) {
  // First layer [0, 0.2], then 0.1 mm layers; the plane a quarter of the way up each layer.
  const auto o = planes(0.2, 0.1, 0.25);
  const auto layers = slice::layer_planes(2.0, o);
  ASSERT_EQ(layers.size(), 19u);  // 0.2 + 18 x 0.1 = 2.0: no layer above the top
  EXPECT_EQ(layers[0].z_bottom, 0.0);
  EXPECT_NEAR(layers[0].z_top, 0.2, 1e-12);
  EXPECT_NEAR(layers[0].z, 0.05, 1e-12);
  for (std::size_t k = 0; k < layers.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(layers[k].index, k);
    EXPECT_LT(layers[k].z_bottom, 2.0);
    if (k > 0) {
      EXPECT_EQ(layers[k].z_bottom, layers[k - 1].z_top);
      EXPECT_NEAR(layers[k].z_bottom, 0.2 + 0.1 * double(k - 1), 1e-12);
      EXPECT_NEAR(layers[k].z_top - layers[k].z_bottom, 0.1, 1e-12);
    }
    EXPECT_NEAR(layers[k].z, layers[k].z_bottom + 0.25 * (layers[k].z_top - layers[k].z_bottom), 1e-12);
    EXPECT_TRUE(layers[k].loops.empty());
  }
  EXPECT_NEAR(layers.back().z_top, 2.0, 1e-9);
  // A top inside a layer: that layer is the last.
  EXPECT_EQ(slice::layer_planes(1.95, o).size(), 19u);
  EXPECT_EQ(slice::layer_planes(2.05, o).size(), 20u);
  EXPECT_EQ(slice::layer_planes(0.05, o).size(), 1u);

  // slice_mesh uses the same planes for the mesh's top.
  const auto m = load_text("cube.obj", test::cube_obj({0, 0, 1}, 1, 1));
  const LayerStack s = slice::slice_mesh(m, o);
  const auto expected = slice::layer_planes(m.report.bbox_mm[1][2], o);
  ASSERT_EQ(s.layers.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(s.layers[k].z, expected[k].z);
    EXPECT_EQ(s.layers[k].z_bottom, expected[k].z_bottom);
    EXPECT_EQ(s.layers[k].z_top, expected[k].z_top);
  }
}

TEST(SliceLayers, AbsurdOptionsThrowInputError) {
  const auto m = load_text("cube.obj", test::cube_obj({0, 0, 1}, 1, 1));
  try {
    slice::slice_mesh(m, planes(0.1, 0.0, 0.5));
    ADD_FAILURE() << "layer height 0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "--layer-height");
  }
  const double nan = std::nan(""), inf = INFINITY;
  for (double h : {-0.1, nan, inf}) EXPECT_THROW(slice::slice_mesh(m, planes(0.1, h, 0.5)), InputError) << h;
  for (double first : {0.0, -0.1, nan, inf}) EXPECT_THROW(slice::slice_mesh(m, planes(first, 0.1, 0.5)), InputError) << first;
  for (double position : {-0.5, 1.5, nan}) EXPECT_THROW(slice::slice_mesh(m, planes(0.1, 0.1, position)), InputError) << position;
  SliceOptions gap;
  for (double g : {-1.0, nan}) {
    gap.max_gap_mm = g;
    EXPECT_THROW(slice::slice_mesh(m, gap), InputError) << g;
  }
}

// ---------------------------------------------------------------------------------------------
// Degenerate meshes

TEST(SliceDegenerate, CubeWithFacesExactlyOnPlanes) {
  // A 2 mm cube from z = 0 to 2; 0.1 mm layers with the plane at each layer's top, so planes
  // run through z = 0.1 ... 2.0, the last one through the top face. A vertex on the plane counts
  // as above it, so the top face's plane still cuts the full square.
  const auto m = load_text("cube.obj", test::cube_obj({0, 0, 1}, 1, 1));
  ASSERT_EQ(m.report.bbox_mm[1][2], 2.0);
  const LayerStack s = slice::slice_mesh(m, planes(0.1, 0.1, 1.0));
  ASSERT_EQ(s.layers.size(), 20u);  // none above the top
  for (const auto& layer : s.layers) {
    SCOPED_TRACE("layer " + std::to_string(layer.index) + " z = " + std::to_string(layer.z));
    EXPECT_LT(layer.z_bottom, 2.0);
    ASSERT_EQ(layer.loops.size(), 1u);
    EXPECT_NEAR(layer_area(layer), 4.0, 1e-12);
    EXPECT_NEAR(layer.loops[0].area, 4.0, 1e-12);
    EXPECT_FALSE(layer.loops[0].closed_gap);
    EXPECT_EQ(layer.polygons.size(), 1u);
    EXPECT_TRUE(layer.skipped.empty());
  }
  expect_clean(s, m);
  EXPECT_EQ(s.report.closed_gaps, 0u);
  EXPECT_EQ(s.report.skipped_open, 0u);
}

TEST(SliceDegenerate, CubeWithFacesOnExactlyRepresentablePlanes) {
  // 0.125 mm layers: every plane is exact in binary, so the top face at z = 2 lies in the last
  // plane exactly; its section is the four top vertices themselves, each once.
  const auto m = load_text("cube.obj", test::cube_obj({0, 0, 1}, 1, 1));
  const LayerStack s = slice::slice_mesh(m, planes(0.125, 0.125, 1.0));
  ASSERT_EQ(s.layers.size(), 16u);
  ASSERT_EQ(s.layers.back().z, 2.0);
  for (const auto& layer : s.layers) {
    SCOPED_TRACE(layer.index);
    ASSERT_EQ(layer.loops.size(), 1u);
    EXPECT_NEAR(layer_area(layer), 4.0, 1e-12);
  }
  const auto& top = s.layers.back().loops[0];
  EXPECT_EQ(top.points.size(), 4u);
  for (const auto& p : top.points) EXPECT_NE(p.vertex, kNone);
  EXPECT_GE(s.report.vertices_on_planes, 4u);
  expect_clean(s, m);
}

TEST(SliceDegenerate, OctahedronWithVerticesOnPlanes) {
  // Apexes at z = 0 and 2, equator (four vertices, four horizontal edges) at z = 1; planes at
  // 0.25 ... 2.0 (exact). The section at z is a square of half-diagonal d = 1 - |z - 1|, area
  // 2 d^2; at the equator d = 1 (the vertices themselves); at the top apex nothing is left.
  const auto m = load_text("octa.obj", octahedron({0, 0, 1}, 1).obj());
  const LayerStack s = slice::slice_mesh(m, planes(0.25, 0.25, 1.0));
  ASSERT_EQ(s.layers.size(), 8u);
  const std::size_t equator = layer_at(s, 1.0);
  ASSERT_NE(equator, kNone);
  ASSERT_EQ(layer_at(s, 2.0), 7u);
  for (const auto& layer : s.layers) {
    SCOPED_TRACE("z = " + std::to_string(layer.z));
    const double d = 1 - std::abs(layer.z - 1);
    if (layer.z == 2.0) {
      EXPECT_TRUE(layer.loops.empty()) << "the apex alone is no outline";
      continue;
    }
    ASSERT_EQ(layer.loops.size(), 1u);
    EXPECT_NEAR(layer_area(layer), 2 * d * d, 1e-12);
    EXPECT_EQ(layer.loops[0].points.size(), 4u);
  }
  for (const auto& p : s.layers[equator].loops.at(0).points) EXPECT_NE(p.vertex, kNone);
  EXPECT_GE(s.report.vertices_on_planes, 4u);
  expect_clean(s, m);

  // The same solid with mid-layer planes (no vertex on a plane) agrees with the formula too.
  const LayerStack mid = slice::slice_mesh(m, planes(0.25, 0.25, 0.5));
  for (const auto& layer : mid.layers) {
    const double d = 1 - std::abs(layer.z - 1);
    EXPECT_NEAR(layer_area(layer), 2 * d * d, 1e-12) << layer.z;
  }
  expect_clean(mid, m);
}

TEST(SliceDegenerate, EveryVertexOnAPlane) {
  // A tower of twisted square antiprisms, levels every 0.25 mm from z = 0.25 to 2.25, radii
  // alternating; planes at every level exactly. The bottom face lies in the first plane (all
  // of it counts as above: empty), and each later plane cuts exactly the square of its level:
  // four vertex crossings, area 2 r^2.
  const std::vector<double> radii = {2.0, 1.5, 2.0, 1.25, 1.75, 1.0, 2.0, 1.5, 1.0};
  const auto m = load_text("tower.off", antiprism_tower(0.25, 0.25, radii).off(), as_written());
  for (const auto& p : m.positions) ASSERT_EQ(std::fmod(p[2], 0.25), 0.0) << "not at a level: " << p[2];
  ASSERT_TRUE(m.report.closed);
  ASSERT_TRUE(m.report.outward);
  const LayerStack s = slice::slice_mesh(m, planes(0.25, 0.25, 1.0));
  ASSERT_EQ(s.layers.size(), 9u);
  for (std::size_t j = 0; j < radii.size(); ++j) {
    const double z = 0.25 + 0.25 * double(j);
    const std::size_t k = layer_at(s, z);
    ASSERT_NE(k, kNone) << "no plane at z = " << z;
    const auto& layer = s.layers[k];
    SCOPED_TRACE("level " + std::to_string(j));
    if (j == 0) {
      EXPECT_TRUE(layer.loops.empty());
      continue;
    }
    ASSERT_EQ(layer.loops.size(), 1u);
    EXPECT_NEAR(layer_area(layer), 2 * radii[j] * radii[j], 1e-12);
    EXPECT_EQ(layer.loops[0].points.size(), 4u);
    for (const auto& p : layer.loops[0].points) EXPECT_NE(p.vertex, kNone);
  }
  EXPECT_GE(s.report.vertices_on_planes, 4u * (radii.size() - 1));
  expect_clean(s, m);
}

TEST(SliceDegenerate, ObjDecimalVerticesLieOnTheirPlanes) {
  // The tower of EveryVertexOnAPlane written as OBJ: a user's file that says z = 0.75 means the
  // plane at 0.75 runs through those vertices. That needs the loader to read "0.75" as the
  // double nearest to 0.75 (as the planes are computed), which tinyobjloader's parser does not.
  const std::vector<double> radii = {2.0, 1.5, 2.0, 1.25, 1.75, 1.0, 2.0, 1.5, 1.0};
  const auto m = load_text("tower.obj", antiprism_tower(0.25, 0.25, radii).obj(), as_written());
  std::size_t off_level = 0;
  for (const auto& p : m.positions) off_level += std::fmod(p[2], 0.25) != 0.0 ? 1 : 0;
  EXPECT_EQ(off_level, 0u) << "vertices whose z is not the file's decimal";
  const LayerStack s = slice::slice_mesh(m, planes(0.25, 0.25, 1.0));
  EXPECT_EQ(s.report.vertices_on_planes, 4u * (radii.size() - 1));
  for (std::size_t j = 1; j < radii.size(); ++j) {
    const std::size_t k = layer_at(s, 0.25 + 0.25 * double(j));
    ASSERT_NE(k, kNone);
    ASSERT_EQ(s.layers[k].loops.size(), 1u);
    EXPECT_EQ(s.layers[k].loops[0].points.size(), 4u) << "level " << j;
    EXPECT_NEAR(layer_area(s.layers[k]), 2 * radii[j] * radii[j], 1e-12) << "level " << j;
  }
}

// A cube [-1, 1]^2 x [0, 2] whose vertical edge x = y = -1 has an extra vertex at z = 0.95:
// the front face is split at it; the left face is not. With `needle` the zero-area triangle
// (edge, extra vertex) closes the surface; without it the mesh has a T-junction: a border of
// three edges and zero width.
std::string cube_with_split_edge(bool needle) {
  Soup s = box({-1, -1, 0}, {1, 1, 2}, kFront);
  const int mid = s.add({-1, -1, 0.95});
  s.face({0, 1, mid});
  s.face({mid, 1, 5});
  s.face({mid, 5, 4});
  if (needle) s.face({4, 0, mid});
  return s.obj();
}

TEST(SliceDegenerate, NeedleTriangleKeptWithRepairOff) {
  mesh::LoadOptions keep = fast();
  keep.repair = false;
  // Plus a triangle with a repeated vertex (the loader drops it even now: no halfedge mesh holds it).
  const auto m = load_text("needle.obj", cube_with_split_edge(true) + "f 1 1 2\n", keep);
  ASSERT_EQ(m.report.degenerate_faces, 1u);
  ASSERT_TRUE(m.report.closed);
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 20u);
  for (const auto& layer : s.layers) {
    SCOPED_TRACE(layer.z);
    ASSERT_EQ(layer.loops.size(), 1u);
    EXPECT_NEAR(layer_area(layer), 4.0, 1e-12);
    EXPECT_FALSE(layer.loops[0].closed_gap);
  }
  expect_clean(s, m);
}

TEST(SliceDegenerate, NeedleTriangleRemovedWithRepairOn) {
  const auto m = load_text("needle.obj", cube_with_split_edge(true));
  ASSERT_EQ(m.report.degenerate_faces, 0u);
  ASSERT_TRUE(m.report.closed);
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 20u);
  for (const auto& layer : s.layers) {
    ASSERT_EQ(layer.loops.size(), 1u) << layer.z;
    EXPECT_NEAR(layer_area(layer), 4.0, 1e-12) << layer.z;
  }
  expect_clean(s, m);
}

TEST(SliceDegenerate, DuplicateFacesWithRepairOff) {
  // An identical copy of the front face and a back-to-back pair of triangles through the inside,
  // all kept (repair off): the solid is still the cube, so every layer's area is 4. load_mesh
  // splits the edges with three or more faces, which leaves open pieces whose ends coincide
  // (gaps of 0 mm, joined) and an open sheet 2 mm wide (skipped).
  mesh::LoadOptions keep = fast();
  keep.repair = false;
  const std::string obj = test::cube_obj({0, 0, 1}, 1, 1) + "f 1 2 6 5\nf 1 2 8\nf 1 8 2\n";
  mesh::TexturedMesh m;
  try {
    m = load_text("dups.obj", obj, keep);
  } catch (const InputError& e) {
    GTEST_SKIP() << "the loader refuses this input with repair off: " << e.what();
  }
  EXPECT_FALSE(m.report.warnings.empty());
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 20u);
  for (const auto& layer : s.layers) EXPECT_NEAR(layer_area(layer), 4.0, 1e-9) << layer.z;
  expect_clean(s, m);
  // And with repair on, the copies go and the cube slices as a cube.
  const auto repaired = load_text("dups2.obj", obj);
  const LayerStack r = slice::slice_mesh(repaired);
  for (const auto& layer : r.layers) {
    ASSERT_EQ(layer.loops.size(), 1u) << layer.z;
    EXPECT_NEAR(layer_area(layer), 4.0, 1e-12);
  }
  expect_clean(r, repaired);
}

TEST(SliceDegenerate, TJunctionIsClosedAcrossItsZeroWidthGap) {
  // After loading, the T-junction is a border of zero width along the whole edge: every section
  // is an open outline whose two ends coincide (gap 0 < max_gap_mm), so it is joined, marked
  // closed_gap and counted; the area is the cube's.
  const auto m = load_text("tjunction.obj", cube_with_split_edge(false));
  ASSERT_FALSE(m.report.closed);
  ASSERT_EQ(m.report.border_edges, 3u);
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 20u);
  for (const auto& layer : s.layers) {
    SCOPED_TRACE(layer.z);
    ASSERT_EQ(layer.loops.size(), 1u);
    EXPECT_TRUE(layer.loops[0].closed_gap);
    EXPECT_NEAR(layer_area(layer), 4.0, 1e-12);
    EXPECT_TRUE(layer.skipped.empty());
  }
  EXPECT_GE(s.report.closed_gaps, s.layers.size());
  EXPECT_EQ(s.report.skipped_open, 0u);
  expect_clean(s, m);
}

TEST(SliceDegenerate, SmallHoleIsClosedAcrossTheGap) {
  // A window 0.2 mm wide (x in [-0.1, 0.1]) from z = 0.5 to 1.5 in the front face: sections
  // through it are open with ends 0.2 mm apart, below max_gap_mm = 0.5, so they are joined by
  // one segment with no triangle, from (-0.1, -1) to (0.1, -1); the area stays 4.
  const auto m = load_text("small_hole.obj", box_with_window(0.1, 0.5, 1.5).obj());
  ASSERT_FALSE(m.report.closed);
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 20u);
  std::size_t through = 0;
  for (const auto& layer : s.layers) {
    SCOPED_TRACE(layer.z);
    ASSERT_EQ(layer.loops.size(), 1u);
    EXPECT_NEAR(layer_area(layer), 4.0, 1e-12);
    EXPECT_TRUE(layer.skipped.empty());
    const auto& loop = layer.loops[0];
    const bool in_window = layer.z > 0.5 && layer.z < 1.5;
    EXPECT_EQ(loop.closed_gap, in_window);
    if (!in_window) continue;
    ++through;
    std::size_t gaps = 0;
    for (std::size_t i = 0; i < loop.points.size(); ++i) {
      if (loop.segments[i].triangle != kNone) continue;
      ++gaps;
      const auto& a = loop.points[i].xy;
      const auto& b = loop.points[(i + 1) % loop.points.size()].xy;
      EXPECT_NEAR(a[0], -0.1, 1e-12);
      EXPECT_NEAR(b[0], 0.1, 1e-12);
      EXPECT_NEAR(a[1], -1.0, 1e-12);
      EXPECT_NEAR(b[1], -1.0, 1e-12);
    }
    EXPECT_EQ(gaps, 1u);
  }
  EXPECT_EQ(through, 10u);
  EXPECT_GE(s.report.closed_gaps, through);
  EXPECT_EQ(s.report.skipped_open, 0u);
  expect_clean(s, m);
}

TEST(SliceDegenerate, LargeHoleIsSkippedAndReported) {
  // A window 1.6 mm wide: the open outlines through it cannot be closed (1.6 > 0.5) and are
  // left out, each reported in its layer with its gap; the other layers are whole squares.
  const auto m = load_text("large_hole.obj", box_with_window(0.8, 0.5, 1.5).obj());
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 20u);
  std::size_t through = 0;
  for (const auto& layer : s.layers) {
    SCOPED_TRACE(layer.z);
    if (layer.z > 0.5 && layer.z < 1.5) {
      ++through;
      EXPECT_TRUE(layer.loops.empty());
      ASSERT_EQ(layer.skipped.size(), 1u);
      EXPECT_NEAR(layer.skipped[0].gap_mm, 1.6, 1e-12);
      EXPECT_GE(layer.skipped[0].points, 2u);
    } else {
      ASSERT_EQ(layer.loops.size(), 1u);
      EXPECT_NEAR(layer_area(layer), 4.0, 1e-12);
      EXPECT_TRUE(layer.skipped.empty());
      EXPECT_FALSE(layer.loops[0].closed_gap);
    }
  }
  EXPECT_EQ(through, 10u);
  EXPECT_EQ(s.report.skipped_open, through);
  EXPECT_EQ(s.report.closed_gaps, 0u);
  EXPECT_FALSE(s.report.diagnostics.empty()) << "skipped outlines are reported";
  expect_clean(s, m);

  // A larger max_gap_mm joins them instead.
  SliceOptions wide;
  wide.max_gap_mm = 2.0;
  const LayerStack w = slice::slice_mesh(m, wide);
  for (const auto& layer : w.layers) {
    ASSERT_EQ(layer.loops.size(), 1u) << layer.z;
    EXPECT_NEAR(layer_area(layer), 4.0, 1e-12) << layer.z;
  }
  EXPECT_EQ(w.report.skipped_open, 0u);
  EXPECT_GE(w.report.closed_gaps, through);
  expect_clean(w, m);
}

// A plateau (1.9 mm) with a ridge (1.0 mm, exactly on a plane) running out of it into low ground
// (0.3 mm): the edges of the ridge lie in the plane with both their faces below it. The walk
// runs out along the ridge to its free end and straight back: a fold of zero width, which must
// not remain in the layer (the section there is the plateau's part alone).
TEST(SliceDegenerate, RidgeInThePlaneFoldingOutOfASection) {
  const double L = 0.3, T = 1.9, R = 1.0;
  const std::vector<std::vector<double>> h = {{L, L, L, L, L, L, L},
                                              {L, T, T, L, L, L, L},
                                              {L, T, T, R, R, R, L},
                                              {L, T, T, L, L, L, L},
                                              {L, L, L, L, L, L, L}};
  const auto m = load_text("ridge.off", heightfield(h).off(), as_written_checked());
  ASSERT_TRUE(m.report.closed);
  ASSERT_EQ(m.report.self_intersecting, std::optional<bool>(false));
  const LayerStack s = slice::slice_mesh(m, planes(0.25, 0.25, 1.0));
  const std::size_t ridge = layer_at(s, 1.0);
  ASSERT_NE(ridge, kNone);
  EXPECT_FALSE(s.layers[ridge].loops.empty());
  expect_sections(s, m, [&h](double z) { return heightfield_section_area(h, z); }, 1e-12);
  for (const auto& layer : s.layers) EXPECT_NEAR(layer_area(layer), test::cut_area(m, layer.z), 1e-12) << layer.z;
  // The fold is gone, and with it the ridge's far end: every point left is a mesh crossing.
  EXPECT_TRUE(s.layers[ridge].resolved);
  for (const auto& loop : s.layers[ridge].loops) {
    for (const auto& p : loop.points) {
      EXPECT_NE(p.halfedge, kNone) << test::xy_text(p.xy);
      EXPECT_LT(p.xy[0], 4.0) << test::xy_text(p.xy);
    }
  }
}

// A frame of plateau bars (1.9 mm) round a low courtyard, its north side between the corner
// posts a ridge exactly on a plane: the frame's outer loop and its courtyard's hole loop both
// run along the ridge, in opposite directions. Their shared segments cancel: the section is one
// C-shaped outline, no hole.
TEST(SliceDegenerate, RidgeInThePlaneSharedByTwoLoops) {
  const double L = 0.3, T = 1.9, R = 1.0;
  const std::vector<std::vector<double>> h = {{L, L, L, L, L, L, L},
                                              {L, T, T, T, T, T, L},
                                              {L, T, L, L, L, T, L},
                                              {L, T, L, L, L, T, L},
                                              {L, T, L, L, L, T, L},
                                              {L, T, R, R, R, T, L},
                                              {L, L, L, L, L, L, L}};
  const auto m = load_text("frame.off", heightfield(h).off(), as_written_checked());
  ASSERT_TRUE(m.report.closed);
  ASSERT_EQ(m.report.self_intersecting, std::optional<bool>(false));
  const LayerStack s = slice::slice_mesh(m, planes(0.25, 0.25, 1.0));
  const std::size_t ridge = layer_at(s, 1.0);
  ASSERT_NE(ridge, kNone);
  expect_sections(s, m, [&h](double z) { return heightfield_section_area(h, z); }, 1e-12);
  for (const auto& layer : s.layers) EXPECT_NEAR(layer_area(layer), test::cut_area(m, layer.z), 1e-12) << layer.z;
  const auto& layer = s.layers[ridge];
  EXPECT_TRUE(layer.resolved);
  EXPECT_EQ(layer.loops.size(), 1u);
  ASSERT_EQ(layer.polygons.size(), 1u);
  EXPECT_TRUE(layer.polygons[0].holes.empty());
  // Every point of the united outline is a crossing of the mesh (no outlines cross here).
  for (const auto& loop : layer.loops)
    for (const auto& p : loop.points) EXPECT_NE(p.halfedge, kNone) << test::xy_text(p.xy);
}

TEST(SliceDegenerate, CubesSharingOnlyAnEdge) {
  // Two 2 mm cubes touching along the vertical edge x = y = 1 (four faces on it in the file):
  // every section is two squares of 4 mm^2, two polygons, each loop simple.
  const auto m = load_text("edge.obj", test::cube_obj({0, 0, 1}, 1, 1) + test::cube_obj({2, 2, 1}, 1, 9));
  ASSERT_FALSE(m.report.manifold);
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 20u);
  for (const auto& layer : s.layers) {
    SCOPED_TRACE(layer.z);
    ASSERT_EQ(layer.loops.size(), 2u);
    EXPECT_NEAR(layer.loops[0].area, 4.0, 1e-12);
    EXPECT_NEAR(layer.loops[1].area, 4.0, 1e-12);
    EXPECT_NEAR(layer_area(layer), 8.0, 1e-12);
    EXPECT_EQ(layer.polygons.size(), 2u);
    for (const auto& p : layer.polygons) EXPECT_TRUE(p.holes.empty());
  }
  expect_clean(s, m);
}

TEST(SliceDegenerate, OverlappingSpheresUnite) {
  // Two spheres of radius 5 whose centres are 4 mm apart: each section is two overlapping
  // convex polygons, and the layer is their union by the positive winding rule: one loop
  // whose area is A + B - |A n B| (the lens computed here by clipping, independently).
  Soup spheres = uv_sphere({0, 0, 5}, 5, 32, 16);
  spheres.append(uv_sphere({4, 0, 5}, 5, 32, 16));
  mesh::LoadOptions o = as_written();
  o.check_self_intersections = true;
  const auto m = load_text("spheres.obj", spheres.obj(), o);
  ASSERT_EQ(m.report.self_intersecting, std::optional<bool>(true));
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 100u);
  std::size_t overlapping = 0;
  for (const auto& layer : s.layers) {
    SCOPED_TRACE(layer.z);
    auto near_left = [](const Vec3& p) { return std::abs(std::hypot(p[0], p[1], p[2] - 5) - 5) < 1e-9; };
    const auto a = convex_section(m, layer.z, near_left);
    const auto b = convex_section(m, layer.z, [&](const Vec3& p) { return !near_left(p); });
    const double lens = polygon_area(clip_convex(a, b));
    const double expected = polygon_area(a) + polygon_area(b) - lens;
    EXPECT_NEAR(layer_area(layer), expected, 1e-9 * expected);
    // Near the poles the two sections are apart: two loops; elsewhere one.
    ASSERT_EQ(layer.loops.size(), lens > 0 ? 1u : 2u);
    if (lens == 0) continue;
    ++overlapping;
    // Points where the two outlines cross lie on no mesh edge; all others keep theirs.
    std::size_t crossings = 0;
    for (const auto& p : layer.loops[0].points) crossings += p.halfedge == slice::kNone ? 1 : 0;
    EXPECT_EQ(crossings, 2u);
  }
  EXPECT_GT(overlapping, 80u);
  EXPECT_EQ(s.report.resolved_layers, overlapping);
  expect_clean(s, m);
}

TEST(SliceDegenerate, CavityAndIslandNestIntoPolygons) {
  // A 4 mm cube (z 0..4) with a 2 mm cavity (z 1..3, its shell given outward: load_mesh turns it
  // inward) and a 1 mm solid island floating in the cavity (z 1.5..2.5). Through the island a
  // section is an outer square with a hole (16 - 4) and the island as a polygon of its own (+1).
  const std::string obj = test::cube_obj({0, 0, 2}, 2, 1) + test::cube_obj({0, 0, 2}, 1, 9) + test::cube_obj({0, 0, 2}, 0.5, 17);
  const auto m = load_text("nested.obj", obj);
  ASSERT_NEAR(*m.report.volume_mm3, 64.0 - 8.0 + 1.0, 1e-12);
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 40u);
  for (const auto& layer : s.layers) {
    SCOPED_TRACE(layer.z);
    const bool cavity = layer.z > 1 && layer.z < 3, island = layer.z > 1.5 && layer.z < 2.5;
    EXPECT_EQ(layer.loops.size(), 1u + cavity + island);
    EXPECT_NEAR(layer_area(layer), 16.0 - (cavity ? 4.0 : 0.0) + (island ? 1.0 : 0.0), 1e-12);
    ASSERT_EQ(layer.polygons.size(), island ? 2u : 1u);
    std::size_t holes = 0;
    for (const auto& p : layer.polygons) {
      holes += p.holes.size();
      const double outer = layer.loops[p.outer].area;
      EXPECT_TRUE(std::abs(outer - 16.0) < 1e-12 || (island && std::abs(outer - 1.0) < 1e-12)) << outer;
      for (std::size_t h : p.holes) EXPECT_NEAR(layer.loops[h].area, -4.0, 1e-12);
    }
    EXPECT_EQ(holes, cavity ? 1u : 0u);
  }
  expect_clean(s, m);
}

TEST(SliceDegenerate, InsideOutCubeIsSlicedOutward) {
  // load_mesh turns the inverted cube outward, so the loops are counter-clockwise with area +4.
  const auto m = load_text("inv.obj", test::cube_obj({0, 0, 1}, 1, 1, /*inverted=*/true));
  ASSERT_TRUE(m.report.outward);
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 20u);
  for (const auto& layer : s.layers) {
    ASSERT_EQ(layer.loops.size(), 1u);
    EXPECT_NEAR(layer.loops[0].area, 4.0, 1e-12) << layer.z;
    ASSERT_EQ(layer.polygons.size(), 1u);
    EXPECT_EQ(layer.polygons[0].outer, 0u);
  }
  expect_clean(s, m);
}

TEST(SliceDegenerate, FarFromTheOrigin) {
  // 1e5 mm from the origin in x and y, kept there (no centring, no placing): a box and an
  // octahedron (crossings inside slanted edges). Loops stay closed and simple, and areas are
  // exact to 1e-6 relative (a shoelace about the origin loses about that much).
  const double x = 1e5 + 0.3, y = 1e5 - 0.7;
  Soup shapes = box({x - 1, y - 1, 0}, {x + 1, y + 1, 2});
  shapes.append(octahedron({x + 5, y, 1}, 1));
  const auto m = load_text("far.obj", shapes.obj(), as_written());
  ASSERT_DOUBLE_EQ(m.report.bbox_mm[0][0], x - 1);
  const double box_area = ((x + 1) - (x - 1)) * ((y + 1) - (y - 1));
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 20u);
  for (const auto& layer : s.layers) {
    SCOPED_TRACE(layer.z);
    ASSERT_EQ(layer.loops.size(), 2u);
    const double d = 1 - std::abs(layer.z - 1);
    const double octa = 2 * d * d;
    double a = layer.loops[0].area, b = layer.loops[1].area;
    if (a < b) std::swap(a, b);
    EXPECT_NEAR(a, box_area, 1e-6 * box_area);
    EXPECT_NEAR(b, octa, 1e-6 * octa);
    EXPECT_NEAR(layer_area(layer), box_area + octa, 1e-6 * (box_area + octa));
  }
  expect_clean(s, m);
}

TEST(SliceDegenerate, PlatesThinnerThanALayer) {
  // 0.05 mm plates (2 x 2 mm), 0.1 mm layers with mid-layer planes at 0.05, 0.15, ...
  // A plate between two planes has no outline at all; a plate that a plane cuts has one, in
  // that layer only, exactly where its z-range contains the plane (min z < plane <= max z).
  for (const auto& [lo, hi] : {std::pair{0.56, 0.61}, std::pair{0.53, 0.58}}) {
    SCOPED_TRACE("plate from z = " + std::to_string(lo));
    const auto m = load_text("plate.obj", box({-1, -1, lo}, {1, 1, hi}).obj(), as_written());
    const LayerStack s = slice::slice_mesh(m);
    std::size_t cut = 0;
    for (const auto& layer : s.layers) {
      const bool cuts = lo < layer.z && layer.z <= hi;
      cut += cuts ? 1 : 0;
      if (cuts) {
        ASSERT_EQ(layer.loops.size(), 1u) << layer.z;
        EXPECT_NEAR(layer_area(layer), 4.0, 1e-12);
      } else {
        EXPECT_TRUE(layer.loops.empty()) << layer.z;
      }
      EXPECT_TRUE(layer.skipped.empty());
    }
    EXPECT_EQ(cut, lo == 0.56 ? 0u : 1u);
    expect_clean(s, m);
  }
}

TEST(SliceDegenerate, SingleTriangleHasNoLoops) {
  // An open surface without volume: its sections are segments (two ends, never a loop), even
  // near the top where the ends come closer than max_gap_mm. Reported as skipped, or absent.
  for (const char* obj : {"v 0 0 0\nv 10 0 0\nv 0 0 3\nf 1 2 3\n", "v 0 0 0\nv 10 0 0\nv 0 1 3\nf 1 2 3\n"}) {
    SCOPED_TRACE(obj);
    const auto m = load_text("triangle.obj", obj);
    const LayerStack s = slice::slice_mesh(m);
    EXPECT_EQ(s.layers.size(), 30u);
    EXPECT_EQ(test::loop_count(s), 0u);
    EXPECT_EQ(s.report.loops, 0u);
    EXPECT_EQ(s.report.closed_gaps, 0u);
    expect_clean(s, m);
  }
  // A horizontal square lying exactly in a plane: all of it counts as above, nothing is cut.
  const auto sheet = load_text("sheet.obj", "v -1 -1 0.25\nv 1 -1 0.25\nv 1 1 0.25\nv -1 1 0.25\nf 1 2 3 4\n", as_written());
  const LayerStack s = slice::slice_mesh(sheet, planes(0.25, 0.25, 1.0));
  EXPECT_LE(s.layers.size(), 1u);
  EXPECT_EQ(test::loop_count(s), 0u);
  EXPECT_EQ(s.report.skipped_open, 0u);
  // The same square on the plate: a mesh of height 0.
  const auto flat = load_text("flat.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n");
  const LayerStack f = slice::slice_mesh(flat);
  EXPECT_LE(f.layers.size(), 1u);
  EXPECT_EQ(test::loop_count(f), 0u);
}

TEST(SliceDegenerate, MeshBelowTheFirstPlane) {
  // 0.01 mm tall: entirely below the first plane (z = 0.05). Zero or one layer, no outline.
  const auto m = load_text("low.obj", box({-1, -1, 0}, {1, 1, 0.01}).obj());
  const LayerStack s = slice::slice_mesh(m);
  EXPECT_LE(s.layers.size(), 1u);
  EXPECT_EQ(test::loop_count(s), 0u);
  EXPECT_EQ(s.report.skipped_open, 0u);
  EXPECT_EQ(s.report.layers, s.layers.size());
  expect_clean(s, m);
}

// ---------------------------------------------------------------------------------------------
// UV and normal provenance on the samples

TEST(SliceProvenance, CubeSampleSidesHaveHorizontalNormalsAndAtlasUvs) {
  const auto m = mesh::load_mesh(test::project_data("samples/cube/cube.obj"), fast());
  ASSERT_EQ(m.uv_triangle_count(), m.triangle_count());
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 200u);
  for (const auto& layer : s.layers) {
    ASSERT_EQ(layer.loops.size(), 1u) << layer.z;
    EXPECT_NEAR(layer_area(layer), 400.0, 1e-9);
    const auto& loop = layer.loops[0];
    for (std::size_t i = 0; i < loop.points.size(); ++i) {
      const auto& seg = loop.segments[i];
      const auto& p = loop.points[i].xy;
      EXPECT_EQ(seg.normal[2], 0.0) << "a side of the cube";
      EXPECT_TRUE(seg.has_uv);
      // Outward: the normal points away from the axis at the segment's start.
      EXPECT_GT(seg.normal[0] * p[0] + seg.normal[1] * p[1], 0);
      for (const auto& uv : {seg.uv_begin, seg.uv_end}) {
        EXPECT_GE(uv[0], 0.0);
        EXPECT_LE(uv[0], 1.0);
        EXPECT_GE(uv[1], 0.0);
        EXPECT_LE(uv[1], 1.0);
      }
    }
  }
  expect_clean(s, m);  // every UV is the face's corner UVs interpolated at the point
}

TEST(SliceProvenance, SphereSampleNormalsAndUvsAcrossTheSeam) {
  const auto m = mesh::load_mesh(test::project_data("samples/sphere/sphere.obj"), fast());
  const LayerStack s = slice::slice_mesh(m);
  ASSERT_EQ(s.layers.size(), 300u);
  for (const auto& layer : s.layers) {
    ASSERT_EQ(layer.loops.size(), 1u) << layer.z;
    const auto& loop = layer.loops[0];
    for (const auto& seg : loop.segments) {
      // Above the equator (z = 15) the faces look up, below it down.
      if (layer.z > 15.5) {
        EXPECT_GT(seg.normal[2], 0) << layer.z;
      }
      if (layer.z < 14.5) {
        EXPECT_LT(seg.normal[2], 0) << layer.z;
      }
      ASSERT_TRUE(seg.has_uv);
      for (const auto& uv : {seg.uv_begin, seg.uv_end}) {
        EXPECT_GE(uv[0], 0.0);
        EXPECT_LE(uv[0], 1.0);
        EXPECT_GE(uv[1], 0.0);
        EXPECT_LE(uv[1], 1.0);
      }
      // Both ends interpolated in one face (1/64 of the turn): never across the seam at u = 0/1.
      EXPECT_LE(std::abs(seg.uv_end[0] - seg.uv_begin[0]), 1.0 / 64 + 1e-9);
    }
  }
  expect_clean(s, m);
}

// ---------------------------------------------------------------------------------------------
// Real models, sliced whole

struct RealResult {
  double seconds = 0;
  double volume_estimate = 0;  // sum of layer areas times layer thickness
};

RealResult slice_whole(const mesh::TexturedMesh& m, test::CheckOptions checks) {
  const auto start = std::chrono::steady_clock::now();
  const LayerStack s = slice::slice_mesh(m);
  RealResult r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(s.layers.size(), 10u);
  EXPECT_GT(test::loop_count(s), 0u);
  for (const auto& layer : s.layers) r.volume_estimate += layer_area(layer) * (layer.z_top - layer.z_bottom);
  EXPECT_EQ(s.report.skipped_open, 0u);
  EXPECT_EQ(s.report.closed_gaps, 0u);
  expect_clean(s, m, checks);
  return r;
}

// Closed, outward models: every loop clean, and the midpoint rule (planes at mid-layer) gives
// the mesh's volume within 0.5 %.
void expect_real_model(const std::string& relative, mesh::LoadOptions o, bool shared = true) {
  const std::string path = shared ? test::shared_data(relative) : test::project_data(relative);
  SCOPED_TRACE(path);
  const auto m = mesh::load_mesh(path, o);
  ASSERT_TRUE(m.report.closed);
  ASSERT_TRUE(m.report.volume_mm3.has_value());
  const RealResult r = slice_whole(m, {});
  EXPECT_NEAR(r.volume_estimate, *m.report.volume_mm3, 0.005 * *m.report.volume_mm3);
  std::printf("  %s: %zu triangles, height %.2f mm, sliced in %.3f s; volume %.1f, estimate %.1f mm^3\n", relative.c_str(),
              m.triangle_count(), m.report.bbox_mm[1][2], r.seconds, *m.report.volume_mm3, r.volume_estimate);
}

TEST(SliceRealModels, Phobos) {
  const std::string path = test::shared_data("textured/phobos/m1phobos.obj");
  HATCH3D_REQUIRE_SHARED(path);
  mesh::LoadOptions o = fast();
  o.scale = 2;  // 23 x 26 x 19 mm as read: twice that, a few centimetres
  expect_real_model("textured/phobos/m1phobos.obj", o);
}

TEST(SliceRealModels, Bunny) {
  const std::string path = test::shared_data("geometry/bunny00.off");
  HATCH3D_REQUIRE_SHARED(path);
  mesh::LoadOptions o = fast();
  o.scale = 50;  // a unit-sized bunny: 50 x 49 x 39 mm
  expect_real_model("geometry/bunny00.off", o);
}

TEST(SliceRealModels, Torus) {
  const std::string path = test::shared_data("geometry/prusa_torus.stl");
  HATCH3D_REQUIRE_SHARED(path);
  expect_real_model("geometry/prusa_torus.stl", fast());
  // Genus 1: the sections are rings, one polygon with one hole each.
  const auto m = mesh::load_mesh(path, fast());
  const LayerStack s = slice::slice_mesh(m);
  for (const auto& layer : s.layers) {
    ASSERT_EQ(layer.polygons.size(), 1u) << layer.z;
    EXPECT_EQ(layer.polygons[0].holes.size(), 1u) << layer.z;
  }
}

TEST(SliceRealModels, Cylinder) {
  const std::string path = test::shared_data("geometry/prusa_cylinder.stl");
  HATCH3D_REQUIRE_SHARED(path);
  expect_real_model("geometry/prusa_cylinder.stl", fast());
}

TEST(SliceRealModels, SphereSample) { expect_real_model("samples/sphere/sphere.obj", fast(), /*shared=*/false); }

TEST(SliceRealModels, TestsceneOfIntersectingParts) {
  // Twelve closed parts that intersect each other: the layers are their union, so every loop
  // is clean and the polygons are properly nested.
  const std::string path = test::shared_data("textured/testscene/Stellarium-Testscene.obj");
  HATCH3D_REQUIRE_SHARED(path);
  const auto m = mesh::load_mesh(path, fast());
  ASSERT_EQ(m.report.closed_objects, 12u);
  const RealResult r = slice_whole(m, {});
  std::printf("  testscene: %zu triangles, sliced in %.3f s\n", m.triangle_count(), r.seconds);
}

// The femur of ../shared/data with every vertex within 1/100 of a layer of a plane moved onto it
// (as `hatch3d study --perturb snap-to-planes` does: src/study/perturb.cpp), written out and
// loaded again as written: edges on ridges lie in planes, the outline folds back along them or
// two loops share them in opposite directions. Every layer must be the exact boundary of its
// section, of the area the unchained cuts give.
TEST(SliceRealModels, FemurSnappedOntoPlanes) {
  const std::string path = test::shared_data("geometry/femur.off");
  HATCH3D_REQUIRE_SHARED(path);
  mesh::TexturedMesh original = mesh::load_mesh(path);
  const SliceOptions options;
  double top = -INFINITY;
  for (const auto& p : original.positions) top = std::max(top, p[2]);
  std::vector<double> z;
  for (const auto& l : slice::layer_planes(top, options)) z.push_back(l.z);
  std::sort(z.begin(), z.end());
  const double tol = 0.01 * options.layer_height;
  std::size_t moved = 0;
  Soup soup;
  for (auto p : original.positions) {
    auto it = std::lower_bound(z.begin(), z.end(), p[2]);
    double best = INFINITY, at = 0;
    for (auto j : {it, it == z.begin() ? it : it - 1})
      if (j != z.end() && std::abs(*j - p[2]) < best) best = std::abs(*j - p[2]), at = *j;
    if (best <= tol && p[2] != at) {
      p[2] = at;
      ++moved;
    }
    soup.add(p);
  }
  for (const auto& t : original.triangles) soup.face({int(t[0]), int(t[1]), int(t[2])});
  ASSERT_GT(moved, 0u);
  mesh::LoadOptions raw = as_written_checked();
  raw.unit = mesh::Unit::mm;
  raw.up = mesh::UpAxis::z;
  const auto m = load_text("femur_snapped.obj", soup.obj(), raw);
  ASSERT_TRUE(m.report.closed);
  const LayerStack s = slice::slice_mesh(m, options);
  ASSERT_GT(s.layers.size(), 1u);
  std::size_t on_planes = 0;
  for (const auto& layer : s.layers) {
    for (const auto& loop : layer.loops)
      for (const auto& p : loop.points) on_planes += p.vertex != kNone ? 1 : 0;
  }
  EXPECT_GT(on_planes, 0u);
  // The mesh intersects itself nowhere: no outlines cross, so every point left after the
  // resolution of folds and shared pieces is a crossing of the mesh, with its provenance.
  ASSERT_EQ(m.report.self_intersecting, std::optional<bool>(false));
  std::size_t resolved = 0;
  for (const auto& layer : s.layers) {
    resolved += layer.resolved ? 1 : 0;
    for (const auto& loop : layer.loops)
      for (const auto& p : loop.points) EXPECT_NE(p.halfedge, kNone) << "layer " << layer.index << " " << test::xy_text(p.xy);
  }
  EXPECT_GT(resolved, 0u);
  const double scale = std::max(1e-3, std::abs(m.report.bbox_mm[1][0] - m.report.bbox_mm[0][0]));
  expect_sections(s, m, [&m](double plane) { return test::cut_area(m, plane); }, 1e-12 * scale * scale);
}

// Every model of ../shared/data that loads, scaled to 20 mm high: loops clean and properly
// nested in every layer; for closed, outward models free of self-intersections the layers'
// areas give the mesh's volume within 0.5 %.
TEST(SliceRealModels, EverySharedModel) {
  const std::string root = test::shared_data("");
  HATCH3D_REQUIRE_SHARED(root);
  std::size_t sliced = 0, volume_checked = 0;
  const std::vector<std::string> files = test::shared_mesh_files();
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    mesh::LoadOptions o;
    double height = 0;
    try {
      const auto probe = mesh::load_mesh(path, fast());
      height = probe.report.bbox_mm[1][2] - probe.report.bbox_mm[0][2];
    } catch (const InputError&) {
      continue;  // refused inputs have their own tests
    }
    if (!(height > 0)) continue;  // flat: nothing to slice
    o.scale = 20.0 / height;
    const auto m = mesh::load_mesh(path, o);
    const LayerStack s = slice::slice_mesh(m);
    // The broken files' slivers amplify a crossing point's rounding beyond the provenance
    // checks' 1e-9 barycentric tolerance; their loops must still be clean and nested.
    test::CheckOptions checks;
    checks.provenance = path.find("/degenerate/") == std::string::npos;
    expect_clean(s, m, checks);
    ++sliced;
    const bool exact_volume = m.report.closed && m.report.outward && m.report.self_intersecting == std::optional<bool>(false);
    if (exact_volume) {
      double estimate = 0;
      for (const auto& layer : s.layers) estimate += layer_area(layer) * (layer.z_top - layer.z_bottom);
      EXPECT_NEAR(estimate, *m.report.volume_mm3, 0.005 * *m.report.volume_mm3);
      ++volume_checked;
    }
  }
  EXPECT_GT(sliced, 35u);
  EXPECT_GT(volume_checked, 10u);
  std::printf("  %zu models sliced, %zu checked against their volume\n", sliced, volume_checked);
}

// The floating-point baseline of the robustness studies (SliceOptions::arithmetic): each
// triangle cut on its own with a tolerance, segments joined by their ends' proximity, every
// layer resolved in floating point. On meshes with no vertex near a plane it gives the face
// walk's sections (area and loop count), including overlapping shells that must be united, so
// a study compares a working implementation; its loops are simple and properly nested.
TEST(SliceFloatingPointBaseline, GenericMeshesGiveTheFaceWalksSections) {
  Soup spheres = uv_sphere({0, 0, 5}, 5, 32, 16);
  spheres.append(uv_sphere({4, 0, 5}, 5, 32, 16));
  Soup tilted = uv_sphere({20.3, -7.1, 6.1}, 6, 48, 24);
  for (const Soup* soup : {&spheres, &tilted}) {
    const auto m = load_text("generic.obj", soup->obj(), as_written());
    SliceOptions exact_options;
    SliceOptions floating_options;
    floating_options.arithmetic = Arithmetic::floating_point;
    const LayerStack exact = slice::slice_mesh(m, exact_options);
    const LayerStack floating = slice::slice_mesh(m, floating_options);
    ASSERT_EQ(floating.layers.size(), exact.layers.size());
    ASSERT_GT(exact.layers.size(), 90u);
    for (std::size_t k = 0; k < exact.layers.size(); ++k) {
      SCOPED_TRACE(exact.layers[k].z);
      const double area = layer_area(exact.layers[k]);
      EXPECT_NEAR(layer_area(floating.layers[k]), area, 1e-9 * area);
      EXPECT_EQ(floating.layers[k].loops.size(), exact.layers[k].loops.size());
      EXPECT_EQ(floating.layers[k].polygons.size(), exact.layers[k].polygons.size());
      EXPECT_EQ(test::boundary_problem(floating.layers[k]), "");
      for (const auto& loop : floating.layers[k].loops) {
        ASSERT_EQ(loop.segments.size(), loop.points.size());
        for (const auto& segment : loop.segments) EXPECT_LT(segment.triangle, m.triangles.size());
      }
    }
  }
}

}  // namespace
}  // namespace hatch3d
