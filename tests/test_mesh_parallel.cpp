// SPDX-License-Identifier: GPL-3.0-or-later
// The loading steps that run on every core (weld, duplicate removal, edge sorting, corner
// pairing, the oriented-manifold test, components) must give what the sequential code they
// replaced gives, on any number of threads. The references below are that code (std::sort,
// one hash pass, union-find, flood fill), written again here; the soup is large enough to be
// cut into several slices and ranges (about 160k triangles) and has what loading meets:
// every corner its own vertex (as in STL), -0 beside +0, unused vertices, duplicate and
// back-to-back triangles, triangles with a repeated vertex, a non-manifold edge, flipped
// faces, pinched vertices, open and inside-out components, and triangles of all components
// interleaved.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"

#include "mesh/internal/edge_pairs.h"
#include "mesh/internal/import.h"
#include "mesh/internal/topology.h"

namespace hatch3d {
namespace {

using mesh::TexturedMesh;
using mesh::Vec3;
using Triangle = std::array<std::uint32_t, 3>;

// ---- sequential references ------------------------------------------------------------

// First occurrence (among vertices that faces use) represents each position; -0 == +0.
std::size_t reference_weld(TexturedMesh& m) {
  std::vector<std::uint8_t> used(m.positions.size(), 0);
  for (const Triangle& t : m.triangles)
    for (std::uint32_t v : t) used[v] = 1;
  std::map<std::array<double, 3>, std::uint32_t> first;
  std::vector<std::uint32_t> index(m.positions.size(), UINT32_MAX);
  std::vector<Vec3> kept;
  std::size_t used_count = 0;
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    if (!used[i]) continue;
    ++used_count;
    std::array<double, 3> key = m.positions[i];
    for (double& x : key) x = x == 0.0 ? 0.0 : x;
    const auto [it, inserted] = first.emplace(key, static_cast<std::uint32_t>(kept.size()));
    if (inserted) kept.push_back(m.positions[i]);
    index[i] = it->second;
  }
  for (Triangle& t : m.triangles)
    for (std::uint32_t& v : t) v = index[v];
  m.positions = kept;
  return used_count - kept.size();
}

// The corner sets sorted with std::sort by (sorted corners, triangle); per group, k copies one
// way and j the other leave |k - j| (one copy of them).
std::vector<std::uint8_t> reference_keep(const std::vector<Triangle>& triangles) {
  const std::size_t n = triangles.size();
  std::vector<std::uint8_t> keep(n, 1);
  for (std::size_t t = 0; t < n; ++t) {
    const Triangle& v = triangles[t];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) keep[t] = 0;
  }
  auto canonical = [](const Triangle& t) {
    const int k = (t[0] <= t[1] && t[0] <= t[2]) ? 0 : (t[1] <= t[2] ? 1 : 2);
    return Triangle{t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
  };
  std::vector<Triangle> key(triangles);
  for (Triangle& k : key) std::sort(k.begin(), k.end());
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&key](std::uint32_t a, std::uint32_t b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && key[order[j]] == key[order[i]]) ++j;
    if (j - i > 1 && keep[order[i]]) {
      std::vector<std::uint32_t> forward, backward;
      const Triangle reference = canonical(triangles[order[i]]);
      for (std::size_t k = i; k < j; ++k) (canonical(triangles[order[k]]) == reference ? forward : backward).push_back(order[k]);
      const std::size_t pairs = std::min(forward.size(), backward.size());
      for (std::size_t k = 0; k < pairs; ++k) keep[forward[k]] = keep[backward[k]] = 0;
      auto& rest = forward.size() > backward.size() ? forward : backward;
      for (std::size_t k = pairs + 1; k < rest.size(); ++k) keep[rest[k]] = 0;
    }
    i = j;
  }
  return keep;
}

std::vector<mesh::detail::EdgeUse> reference_uses(const std::vector<Triangle>& triangles) {
  std::vector<mesh::detail::EdgeUse> uses;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const std::uint64_t a = triangles[t][c], b = triangles[t][(c + 1) % 3];
      uses.push_back({a < b ? (a << 33 | b << 1) : (b << 33 | a << 1 | 1), static_cast<std::uint32_t>(3 * t + c)});
    }
  }
  std::sort(uses.begin(), uses.end(),
            [](const auto& x, const auto& y) { return x.key != y.key ? x.key < y.key : x.corner < y.corner; });
  return uses;
}

// The pairing of a valid mesh; false when an edge has two uses one way or three uses.
bool reference_opposite(const std::vector<Triangle>& triangles, std::vector<std::uint32_t>& opposite) {
  const auto uses = reference_uses(triangles);
  opposite.assign(uses.size(), mesh::kBorder);
  for (std::size_t i = 0; i < uses.size();) {
    const bool paired = i + 1 < uses.size() && uses[i + 1].same_edge(uses[i]);
    if (paired && (uses[i + 1].reversed() == uses[i].reversed() || (i + 2 < uses.size() && uses[i + 2].same_edge(uses[i])))) {
      return false;
    }
    if (paired) {
      opposite[uses[i].corner] = uses[i + 1].corner;
      opposite[uses[i + 1].corner] = uses[i].corner;
    }
    i += paired ? 2 : 1;
  }
  return true;
}

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Every edge once each way at most, and the corners of each vertex one set under union-find
// across paired edges.
bool reference_is_oriented_manifold(const TexturedMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  const auto uses = reference_uses(mesh.triangles);
  std::vector<std::uint32_t> parent(3 * n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto corner_of = [&mesh](std::uint32_t triangle, std::uint32_t vertex) {
    const auto& v = mesh.triangles[triangle];
    return 3 * triangle + (v[0] == vertex ? 0u : (v[1] == vertex ? 1u : 2u));
  };
  for (std::size_t i = 0; i < uses.size();) {
    const auto& e = uses[i];
    std::size_t j = i + 1;
    while (j < uses.size() && uses[j].same_edge(e)) ++j;
    if (j - i > 2) return false;
    if (j - i == 2 && uses[i + 1].reversed() == e.reversed()) return false;
    const std::size_t count = j - i;
    i = j;
    if (count == 1) continue;
    const std::uint32_t t = e.corner / 3, s = uses[i - 1].corner / 3;
    parent[find(parent, corner_of(t, e.from()))] = find(parent, corner_of(s, e.from()));
    parent[find(parent, corner_of(t, e.to()))] = find(parent, corner_of(s, e.to()));
  }
  std::vector<std::uint32_t> fan(mesh.positions.size(), UINT32_MAX);
  for (std::uint32_t corner = 0; corner < 3 * n; ++corner) {
    const std::uint32_t v = mesh.triangles[corner / 3][corner % 3];
    const std::uint32_t root = find(parent, corner);
    if (fan[v] == UINT32_MAX) fan[v] = root;
    else if (fan[v] != root) return false;
  }
  return true;
}

// Flood fill from the lowest unvisited triangle; border cycles followed vertex to vertex.
mesh::detail::Topology reference_topology(const TexturedMesh& mesh) {
  const auto& opposite = mesh.opposite_corner;
  const std::size_t n = mesh.triangles.size();
  mesh::detail::Topology t;
  std::vector<std::uint32_t> leaving(mesh.positions.size(), mesh::kBorder);
  for (std::size_t k = 0; k < opposite.size(); ++k) {
    if (opposite[k] != mesh::kBorder) continue;
    ++t.border_halfedges;
    leaving[mesh.triangles[k / 3][(k % 3 + 1) % 3]] = static_cast<std::uint32_t>(k);
  }
  std::vector<std::uint8_t> visited(opposite.size(), 0);
  for (std::size_t k = 0; k < opposite.size(); ++k) {
    if (opposite[k] != mesh::kBorder || visited[k]) continue;
    ++t.border_cycles;
    for (std::size_t b = k; !visited[b];) {
      visited[b] = 1;
      b = leaving[mesh.triangles[b / 3][b % 3]];
    }
  }
  constexpr std::uint32_t unset = UINT32_MAX;
  t.component.assign(n, unset);
  std::vector<std::uint32_t> stack;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (t.component[seed] != unset) continue;
    const auto id = static_cast<std::uint32_t>(t.components++);
    t.component_open.push_back(0);
    t.component[seed] = id;
    stack.push_back(static_cast<std::uint32_t>(seed));
    while (!stack.empty()) {
      const std::uint32_t f = stack.back();
      stack.pop_back();
      for (int c = 0; c < 3; ++c) {
        const std::uint32_t o = opposite[3 * f + c];
        if (o == mesh::kBorder) {
          t.component_open[id] = 1;
        } else if (t.component[o / 3] == unset) {
          t.component[o / 3] = id;
          stack.push_back(o / 3);
        }
      }
    }
  }
  return t;
}

// ---- the soup ---------------------------------------------------------------------------

struct Lcg {
  std::uint64_t s = 2026;
  std::uint32_t next(std::uint32_t n) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::uint32_t>((s >> 33) % n);
  }
};

// Triangles as corner positions; the same grid point always gives the same doubles.
using Corners = std::array<Vec3, 3>;

void add_torus(std::vector<Corners>& out, const Vec3& centre, int nu, int nv, bool inside_out) {
  auto point = [&](int i, int j) {
    const double a = 2 * M_PI * (i % nu) / nu, b = 2 * M_PI * (j % nv) / nv;
    const double ring = 10 + 3 * std::cos(b);
    return Vec3{centre[0] + ring * std::cos(a), centre[1] + ring * std::sin(a), centre[2] + 3 * std::sin(b)};
  };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      Corners first{point(i, j), point(i + 1, j), point(i + 1, j + 1)};
      Corners second{point(i, j), point(i + 1, j + 1), point(i, j + 1)};
      if (inside_out) {
        std::swap(first[1], first[2]);
        std::swap(second[1], second[2]);
      }
      out.push_back(first);
      out.push_back(second);
    }
  }
}

// An open square grid in the plane z = `z` (exact eighths); `signed_zero`: every other
// triangle writes z as -0.
void add_patch(std::vector<Corners>& out, const Vec3& origin, int cells, double z, bool signed_zero) {
  auto point = [&](int i, int j, bool negative) {
    return Vec3{origin[0] + i / 8.0, origin[1] + j / 8.0, negative ? -z : z};
  };
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      const bool negative = signed_zero && (i + j) % 2 == 1;
      out.push_back({point(i, j, negative), point(i + 1, j, negative), point(i + 1, j + 1, negative)});
      out.push_back({point(i, j, false), point(i + 1, j + 1, false), point(i, j + 1, false)});
    }
  }
}

TexturedMesh soup_of(std::vector<Corners> triangles, Lcg& rng, std::size_t unused_vertices) {
  for (std::size_t i = triangles.size(); i > 1; --i) {
    std::swap(triangles[i - 1], triangles[rng.next(static_cast<std::uint32_t>(i))]);
  }
  TexturedMesh m;
  for (const Corners& t : triangles) {
    Triangle v{};
    for (int c = 0; c < 3; ++c) {
      if (unused_vertices > 0 && rng.next(50) == 0) {
        m.positions.push_back({1000.0 + unused_vertices, 0, 0});
        --unused_vertices;
      }
      v[c] = static_cast<std::uint32_t>(m.positions.size());
      m.positions.push_back(t[c]);
    }
    m.triangles.push_back(v);
  }
  const std::size_t n = m.triangles.size();
  m.corner_uv.assign(n, {});
  m.has_uv.assign(n, 0);
  m.triangle_material.assign(n, -1);
  m.triangle_part.assign(n, 0);
  return m;
}

// Four tori, one inside out, and an open patch at z = 0 (with -0): a clean mesh once welded.
std::vector<Corners> clean_shapes() {
  std::vector<Corners> t;
  add_torus(t, {0, 0, 0}, 160, 80, false);
  add_torus(t, {40, 0, 0}, 160, 80, false);
  add_torus(t, {0, 40, 0}, 160, 80, true);
  add_torus(t, {40, 40, 0}, 160, 80, false);
  add_patch(t, {-60, -60, 0}, 120, 0.0, true);
  return t;
}

// The clean shapes plus copies, back-to-back copies, repeated corners and a fin.
std::vector<Corners> broken_shapes() {
  std::vector<Corners> t = clean_shapes();
  const std::size_t n = t.size();
  for (std::size_t i = 0; i < n; i += 997) t.push_back(t[i]);                                   // identical
  for (std::size_t i = 0; i < n; i += 1499) t.push_back({t[i][0], t[i][2], t[i][1]});            // back to back
  for (std::size_t i = 0; i < n; i += 1999) t.push_back({t[i][0], t[i][0], t[i][1]});            // repeated corner
  for (std::size_t i = 5; i < n; i += 1201) t.push_back({t[i][0], t[i][1], Vec3{0, 0, 99.0 + i}});  // third face on an edge
  t.push_back(t[7]);  // three copies of one triangle
  t.push_back(t[7]);
  return t;
}

TexturedMesh welded(std::vector<Corners> shapes, std::uint64_t seed) {
  Lcg rng{seed};
  TexturedMesh m = soup_of(std::move(shapes), rng, 500);
  reference_weld(m);
  return m;
}

// Runs `check` in arenas of 1, 2, 3 and 8 threads: every count of slices and ranges must agree.
template <class Check>
void on_any_thread_count(Check check) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  for (int threads : {1, 2, 3, 8}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    tbb::task_arena arena(threads);
    arena.execute(check);
  }
}

TEST(MeshParallel, WeldGivesTheFirstOccurrenceOfEachPosition) {
  Lcg rng;
  const TexturedMesh soup = soup_of(broken_shapes(), rng, 500);
  ASSERT_GT(soup.positions.size(), 390000u);
  TexturedMesh expected = soup;
  const std::size_t expected_merged = reference_weld(expected);
  on_any_thread_count([&] {
    TexturedMesh m = soup;
    EXPECT_EQ(mesh::detail::weld_exact(m), expected_merged);
    EXPECT_EQ(m.positions, expected.positions);
    EXPECT_EQ(m.triangles, expected.triangles);
  });
}

TEST(MeshParallel, DuplicateRemovalKeepsWhatTheSequentialSortKeeps) {
  const TexturedMesh soup = welded(broken_shapes(), 7);
  const std::vector<std::uint8_t> keep = reference_keep(soup.triangles);
  std::vector<Triangle> expected;
  for (std::size_t t = 0; t < keep.size(); ++t)
    if (keep[t]) expected.push_back(soup.triangles[t]);
  ASSERT_LT(expected.size(), soup.triangles.size());
  on_any_thread_count([&] {
    TexturedMesh m = soup;
    mesh::detail::remove_degenerate_and_duplicate_triangles(m, true);
    EXPECT_EQ(m.triangles, expected);
    EXPECT_EQ(m.report.repairs.size(), 3u);  // repeated corners, copies, back-to-back pairs
  });
}

TEST(MeshParallel, EdgeUsesComeInTheOrderOfOneSort) {
  const TexturedMesh soup = welded(broken_shapes(), 11);
  const auto expected = reference_uses(soup.triangles);
  on_any_thread_count([&] {
    const auto uses = mesh::detail::sorted_edge_uses(soup.triangles);
    ASSERT_EQ(uses.size(), expected.size());
    for (std::size_t i = 0; i < uses.size(); ++i) {
      ASSERT_EQ(uses[i].key, expected[i].key) << i;
      ASSERT_EQ(uses[i].corner, expected[i].corner) << i;
    }
  });
}

TEST(MeshParallel, CornersArePairedAsTheSortedEdgesPairThem) {
  TexturedMesh clean = welded(clean_shapes(), 13);
  // Triangles with a repeated vertex on vertices of their own: the edge v -> v is a border,
  // the other two pair with each other, as in a sort of the edges.
  for (std::uint32_t k = 0; k < 40; ++k) {
    const auto v = static_cast<std::uint32_t>(clean.positions.size());
    clean.positions.push_back({500.0 + k, 0, 0});
    clean.positions.push_back({500.0 + k, 1, 0});
    clean.triangles.push_back({v, v, v + 1});
  }
  std::vector<std::uint32_t> expected;
  ASSERT_TRUE(reference_opposite(clean.triangles, expected));
  const TexturedMesh broken = welded(broken_shapes(), 13);
  std::vector<std::uint32_t> ignored;
  ASSERT_FALSE(reference_opposite(broken.triangles, ignored));
  on_any_thread_count([&] {
    EXPECT_EQ(mesh::opposite_corners(clean), expected);
    EXPECT_THROW(mesh::opposite_corners(broken), std::logic_error);
  });
}

TEST(MeshParallel, OrientedManifoldTestAgreesWithUnionFind) {
  const TexturedMesh clean = welded(clean_shapes(), 17);
  std::vector<std::uint32_t> expected_pairing;
  ASSERT_TRUE(reference_opposite(clean.triangles, expected_pairing));
  // Variants that are no oriented manifold, each its own way.
  std::vector<std::pair<const char*, TexturedMesh>> variants;
  auto variant = [&](const char* name) -> TexturedMesh& { return variants.emplace_back(name, clean).second; };
  {
    TexturedMesh& m = variant("flipped faces");
    for (std::size_t t = 3; t < m.triangles.size(); t += 4099) std::swap(m.triangles[t][1], m.triangles[t][2]);
  }
  {
    TexturedMesh& m = variant("a third face on an edge");
    const auto v = static_cast<std::uint32_t>(m.positions.size());
    m.positions.push_back({0, 0, 77});
    m.triangles.push_back({m.triangles[100][0], m.triangles[100][1], v});
  }
  // A closed tetrahedron whose apex is a vertex of the meshes: two closed fans there.
  auto tetrahedron = [](TexturedMesh& m, std::uint32_t apex) {
    const auto v = static_cast<std::uint32_t>(m.positions.size());
    m.positions.push_back({200, 0, 0});
    m.positions.push_back({201, 0, 0});
    m.positions.push_back({200, 1, 0});
    m.triangles.push_back({apex, v, v + 1});
    m.triangles.push_back({apex, v + 1, v + 2});
    m.triangles.push_back({apex, v + 2, v});
    m.triangles.push_back({v, v + 2, v + 1});
  };
  tetrahedron(variant("two rings at a vertex"), clean.triangles[5000][1]);
  {
    TexturedMesh& m = variant("a ring and a chain at a vertex");
    const auto v = static_cast<std::uint32_t>(m.positions.size());
    m.positions.push_back({300, 0, 0});
    m.positions.push_back({301, 0, 0});
    m.triangles.push_back({m.triangles[9000][2], v, v + 1});
  }
  {
    // Two open chains at one vertex: a lone triangle touching another lone triangle.
    TexturedMesh& m = variant("two chains at a vertex");
    const auto v = static_cast<std::uint32_t>(m.positions.size());
    for (int k = 0; k < 5; ++k) m.positions.push_back({400.0 + k, k % 2 * 1.0, 0});
    m.triangles.push_back({v, v + 1, v + 2});
    m.triangles.push_back({v, v + 3, v + 4});
  }
  for (const auto& [name, m] : variants) ASSERT_FALSE(reference_is_oriented_manifold(m)) << name;
  ASSERT_TRUE(reference_is_oriented_manifold(clean));
  on_any_thread_count([&] {
    std::vector<std::uint32_t> pairing;
    EXPECT_TRUE(mesh::detail::is_oriented_manifold(clean, &pairing));
    EXPECT_EQ(pairing, expected_pairing);
    for (const auto& [name, m] : variants) EXPECT_FALSE(mesh::detail::is_oriented_manifold(m)) << name;
  });
}

TEST(MeshParallel, ComponentsAreNumberedByTheirLowestTriangle) {
  // Interleaved closed tori and an open patch, plus lone triangles (each its own component).
  std::vector<Corners> shapes = clean_shapes();
  for (int k = 0; k < 300; ++k) {
    shapes.push_back({Vec3{600.0 + 3 * k, 0, 0}, Vec3{601.0 + 3 * k, 0, 0}, Vec3{600.0 + 3 * k, 1, 0}});
  }
  TexturedMesh m = welded(std::move(shapes), 19);
  ASSERT_TRUE(reference_opposite(m.triangles, m.opposite_corner));
  const mesh::detail::Topology expected = reference_topology(m);
  ASSERT_EQ(expected.components, 305u);
  ASSERT_EQ(expected.border_cycles, 301u);
  ASSERT_NE(expected.component[0], expected.component[1]);  // the components interleave
  on_any_thread_count([&] {
    const mesh::detail::Topology t = mesh::detail::topology(m);
    EXPECT_EQ(t.components, expected.components);
    EXPECT_EQ(t.component, expected.component);
    EXPECT_EQ(t.component_open, expected.component_open);
    EXPECT_EQ(t.border_halfedges, expected.border_halfedges);
    EXPECT_EQ(t.border_cycles, expected.border_cycles);
  });
}

// orient_soup leaves the pairing it found for check_and_repair; a later change of the
// triangles (the needle repair) must drop it, so that check_and_repair pairs them anew.
TEST(MeshParallel, ThePairingOrientSoupLeavesIsDroppedWhenTrianglesChange) {
  // A unit cube, integer corners, with a needle (a, m, b) along one edge: m is its middle,
  // the face beside it split at m. Oriented and manifold as it stands.
  TexturedMesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 2}, {2, 0, 2}, {2, 2, 2}, {0, 2, 2}, {1, 0, 0}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5},
                 {3, 7, 6}, {3, 6, 2}, {0, 8, 5}, {8, 1, 5}, {0, 5, 4}, {0, 1, 8}};
  const std::size_t n = m.triangles.size();
  m.corner_uv.assign(n, {});
  m.has_uv.assign(n, 0);
  m.triangle_material.assign(n, -1);
  m.triangle_part.assign(n, 0);
  ASSERT_TRUE(reference_is_oriented_manifold(m));
  mesh::detail::orient_soup(m);
  EXPECT_EQ(m.opposite_corner, mesh::opposite_corners(m));
  EXPECT_EQ(mesh::detail::remove_collinear_triangles(m, true), 0u);
  EXPECT_TRUE(m.opposite_corner.empty());
  mesh::LoadOptions options;
  options.check_self_intersections = false;
  mesh::detail::check_and_repair(m, options);
  EXPECT_EQ(m.opposite_corner, mesh::opposite_corners(m));
  EXPECT_TRUE(m.report.closed);
  EXPECT_EQ(m.report.objects, 1u);
}

// A file with several bad coordinates: the error names the first bad face's first bad vertex,
// whichever core finds which, and unused bad vertices do not count.
TEST(MeshParallel, TheFirstNonFiniteVertexOfTheFirstBadFaceIsNamed) {
  TexturedMesh m;
  const std::uint32_t side = 300;  // 178,802 faces: many slices of the scan
  for (std::uint32_t j = 0; j < side; ++j)
    for (std::uint32_t i = 0; i < side; ++i) m.positions.push_back({double(i), double(j), 0.0});
  for (std::uint32_t j = 0; j + 1 < side; ++j)
    for (std::uint32_t i = 0; i + 1 < side; ++i) {
      const std::uint32_t a = j * side + i;
      m.triangles.push_back({a, a + 1, a + side + 1});
      m.triangles.push_back({a, a + side + 1, a + side});
    }
  m.positions.push_back({std::nan(""), 0, 0});  // used by no face
  const std::size_t late = 150000, early = 60001;
  m.positions[m.triangles[late][0]][2] = std::nan("");
  m.positions[m.triangles[early][2]][1] = INFINITY;  // the face's third corner
  m.positions[m.triangles[early + 7][0]][0] = std::nan("");
  // The sequential reference: faces in order, each face's corners in order.
  std::string want;
  for (std::size_t t = 0; t < m.triangles.size() && want.empty(); ++t)
    for (const std::uint32_t v : m.triangles[t]) {
      const Vec3& p = m.positions[v];
      if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) continue;
      want = "vertex " + std::to_string(v) + " has a coordinate that is " + (std::isnan(p[0] + p[1] + p[2]) ? "NaN" : "infinite");
      break;
    }
  ASSERT_FALSE(want.empty());
  on_any_thread_count([&] {
    try {
      mesh::detail::require_finite_positions(m);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  });
  m.positions[m.triangles[early][2]][1] = 0;
  m.positions[m.triangles[early + 7][0]][0] = 0;
  m.positions[m.triangles[late][0]][2] = 0;
  on_any_thread_count([&] { EXPECT_NO_THROW(mesh::detail::require_finite_positions(m)); });
}

}  // namespace
}  // namespace hatch3d
